"""The Gaussian and Allen updraft models against their papers' equations, the drift common to
every model, and the scenario keys that configure them (bad values: one line, exit 2).

Expected values are derived here from the published equations (ArduPilot SITL's Gaussian,
Allen NASA/TM-2006-214382), never read back from the code under test."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from skysurf.config.loader import parse_scenario
from skysurf.config.scenario import thermal_model_of, thermal_spawn_config
from skysurf.errors import InputError
from skysurf.seeds import stream
from skysurf.world.thermals import (
    GAUSSIAN,
    THERMAL_MODELS,
    AllenModel,
    ThermalField,
    ThermalSite,
    mature_thermal,
    spawn_thermals,
)
from skysurf.world.thermals.allen import SHAPE_TABLE

# Allen 2006, Table 1: r1/r2, k1, k2, k3, k4
ALLEN_TABLE_1 = [
    (0.14, 1.5352, 2.5826, -0.0113, -0.1950),
    (0.25, 1.5265, 3.6054, -0.0176, -0.1265),
    (0.36, 1.4866, 4.8356, -0.0320, -0.0818),
    (0.47, 1.2042, 7.7904, 0.0848, -0.0445),
    (0.58, 0.8816, 13.9720, 0.3404, -0.0216),
    (0.69, 0.7067, 23.9940, 0.5689, -0.0099),
    (0.80, 0.6189, 42.7965, 0.7157, -0.0033),
]


def _paper_heights(z_over_zi: float, zi_m: float, w_star: float):
    """r2, r1 and w_bar from Allen's equations, and w_c from the rotated trapezoid: flat w_c
    to r1, linear to 0 at r2, whose mean over pi r2^2 is w_bar, i.e. w_c (r1^2 + r1 r2 +
    r2^2) / (3 r2^2) = w_bar."""
    x = z_over_zi
    r2 = max(10.0, 0.102 * x ** (1 / 3) * (1 - 0.25 * x) * zi_m)
    r1 = (0.0011 * r2 + 0.14) * r2
    w_bar = w_star * x ** (1 / 3) * (1 - 1.1 * x)
    w_c = w_bar * 3 * r2**2 / (r1**2 + r1 * r2 + r2**2)
    return r2, r1, w_bar, w_c


def test_gaussian_is_its_formula_with_no_sink_ring():
    th = mature_thermal(1, 1000.0, 2000.0, 80.0, 2.0, 600.0)
    field = ThermalField([th], model=GAUSSIAN)
    r = np.linspace(0.0, 400.0, 41)
    w = field.updraft_mps(1000.0 + r, np.full_like(r, 2000.0), 100.0)
    assert w == pytest.approx([2.0 * math.exp(-((v / 80.0) ** 2)) for v in r], abs=1e-12)
    assert field.updraft_at_mps(1080.0, 2000.0, 100.0) == pytest.approx(2.0 / math.e)
    assert np.all(w >= 0.0)


def test_allen_shape_table_is_the_papers_and_each_bell_falls_between_r1_and_r2():
    assert [tuple(row) for row in SHAPE_TABLE] == ALLEN_TABLE_1
    for ratio, k1, k2, k3, k4 in ALLEN_TABLE_1:
        rho = np.linspace(0.0, 2.0, 20001)
        ws = np.maximum(1 / (1 + (k1 * np.abs(rho + k3)) ** k2) + k4 * rho, 0.0)
        assert ws[0] == pytest.approx(1.0, abs=0.03)
        half = rho[np.argmax(ws < 0.5)]
        # the bell stands for the trapezoid flat to r1 and 0 at r2: half height in between
        assert ratio < half < 1.0


@pytest.mark.parametrize("z_over_zi", [0.1, 0.3, 0.5, 0.7, 0.85])
def test_allen_radius_and_strength_follow_the_papers_profiles(z_over_zi):
    zi_m, w_star = 1500.0, 2.3
    model = AllenModel(zi_m=zi_m, w_star_mps=w_star, site=ThermalSite(ground_alt_m=200.0))
    z_m = 200.0 + z_over_zi * zi_m
    r2, r1, w_bar, w_c = _paper_heights(z_over_zi, zi_m, w_star)
    h = model.heights(np.array([z_m]))
    assert h["r2"][0] == pytest.approx(r2, rel=1e-12)
    assert h["ratio"][0] * h["r2"][0] == pytest.approx(r1, rel=1e-12)
    assert h["wbar"][0] * w_star == pytest.approx(w_bar, rel=1e-12)
    # at the core the updraft is w_c times the bell's value there
    ratio = r1 / r2
    _, k1, k2, k3, _ = min(ALLEN_TABLE_1, key=lambda row: abs(row[0] - ratio))
    core = w_c / (1 + (k1 * abs(k3)) ** k2)
    s_core = 0.0
    assert model.contribution_mps(w_star, s_core, z_m) == pytest.approx(core, rel=1e-9)
    # at r2 a trapezoid is zero; the bell is small, and beyond 2 r2 there is nothing
    s_at = (r2 / model.reach_m) ** 2
    assert abs(model.contribution_mps(w_star, s_at, z_m)) < 0.2 * w_c
    s_far = (2.01 * r2 / model.reach_m) ** 2
    assert model.contribution_mps(w_star, s_far, z_m) == 0.0


def test_allen_downdraft_ring_only_between_half_and_nine_tenths_of_zi():
    model = AllenModel(zi_m=1000.0, w_star_mps=2.0)
    for x, ring in ((0.3, False), (0.45, False), (0.6, True), (0.85, True), (0.95, False)):
        r2 = _paper_heights(x, 1000.0, 2.0)[0]
        s = (1.5 * r2 / model.reach_m) ** 2  # mid-ring, where sin(pi r / r2) = -1
        w = model.contribution_mps(2.0, s, 1000.0 * x)
        if ring:
            w_bar = _paper_heights(x, 1000.0, 2.0)[2]
            assert w == pytest.approx(-2.5 * (x - 0.5) * math.pi / 6 * w_bar, rel=0.02)
        else:
            assert w >= 0.0


def _allen_field(zi_m: float, side_m: float, seed: int = 3):
    sc = parse_scenario(
        {
            "name": "allen-test",
            "duration_h": 2.0,
            "region": {"polygon_m": [[0, 0], [side_m, 0], [side_m, side_m], [0, side_m]]},
            "thermals": {"model": "allen", "allen": {"zi_m": zi_m, "w_star_mps": 2.0}},
        }
    )
    cfg = thermal_spawn_config(sc)
    thermals = spawn_thermals(cfg, sc.duration_s, stream(seed, "thermals"))
    return sc, cfg, ThermalField(thermals, (0.0, 0.0), thermal_model_of(sc))


def test_allen_mass_flux_over_the_region_balances_at_20_times_and_3_heights():
    zi_m, side_m = 800.0, 800.0  # about 8 thermals at once (N = 0.6 A / (z_i r2))
    sc, _, field = _allen_field(zi_m, side_m)
    margin = 2.0 * 0.0765 * zi_m + 10.0
    step = 4.0
    axis = np.arange(-margin, side_m + margin, step) + step / 2
    gx, gy = np.meshgrid(axis, axis)
    for t_s in np.linspace(0.0, sc.duration_s, 20, endpoint=False) + 37.0:
        assert len(field.live(t_s)) > 0
        for z_m in (200.0, 480.0, 680.0):
            w = field.updraft_mps(gx, gy, t_s, np.full_like(gx, z_m))
            net = w.sum() * step**2
            up = np.clip(w, 0.0, None).sum() * step**2
            assert abs(net) < 0.01 * up, (t_s, z_m, net, up)


def test_allen_gives_no_lift_at_or_above_zi():
    _, _, field = _allen_field(1000.0, 1000.0)
    axis = np.linspace(-200.0, 1200.0, 141)
    gx, gy = np.meshgrid(axis, axis)
    for t_s in (100.0, 2000.0, 5000.0):
        for z_m in (1000.0, 1100.0, 3000.0):
            assert np.all(field.updraft_mps(gx, gy, t_s, np.full_like(gx, z_m)) == 0.0)


@pytest.mark.parametrize("zi_m", [1000.0, 2000.0])
def test_allen_thermal_count_follows_the_relation(zi_m):
    side_m = 6000.0
    sc, cfg, field = _allen_field(zi_m, side_m, seed=5)
    r2_top = 0.102 * 0.9 ** (1 / 3) * (1 - 0.25 * 0.9) * zi_m  # r2 at 0.9 z_i
    n_expected = 0.6 * side_m**2 / (zi_m * r2_top)
    assert cfg.mean_alive == pytest.approx(n_expected, rel=1e-9)
    counts = [len(field.live(t)) for t in np.arange(0.0, sc.duration_s, 60.0)]
    assert np.mean(counts) == pytest.approx(n_expected, rel=0.06)


@pytest.mark.parametrize("name", THERMAL_MODELS.names())
def test_a_thermal_core_moves_with_the_wind_in_every_model(name):
    sc = parse_scenario({"name": "w", "thermals": {"model": name}})
    model = thermal_model_of(sc)
    wind = (3.0, -2.0)
    th = mature_thermal(1, 2000.0, 3000.0, 80.0, 2.0, 1200.0, wind_en_mps=wind)
    field = ThermalField([th], wind, model)
    z = 500.0
    offsets = np.linspace(-60.0, 60.0, 13)
    for t_s in (0.0, 300.0, 900.0):
        cx, cy = 2000.0 + wind[0] * t_s, 3000.0 + wind[1] * t_s
        here = field.updraft_mps(cx + offsets, np.full_like(offsets, cy), t_s, np.full(13, z))
        at_start = field.updraft_mps(2000.0 + offsets, np.full(13, 3000.0), 0.0, np.full(13, z))
        assert here == pytest.approx(at_start, abs=1e-12)
        assert int(np.argmax(here)) == 6  # the core is where the wind has carried it


@pytest.mark.parametrize(
    ("thermals", "key"),
    [
        ({"model": "allen", "allen": {"zi_m": 0.0}}, "thermals.allen.zi_m"),
        ({"model": "allen", "allen": {"w_star_mps": -1.0}}, "thermals.allen.w_star_mps"),
        ({"births": "sources"}, "thermals.sources.period_min_s"),
        ({"sources": {"period_min_s": 600.0}}, "thermals.sources.period_max_s"),
        ({"model": "lenschow"}, "thermals.model"),
    ],
)
def test_bad_model_parameters_name_the_file_and_the_key(thermals, key):
    with pytest.raises(InputError) as err:
        parse_scenario({"name": "x", "thermals": thermals}, "s.toml")
    assert str(err.value).startswith(f"s.toml: {key}: ")
    assert "\n" not in str(err.value)


def test_bad_allen_parameters_through_the_cli_are_one_line_exit_2(tmp_path):
    scenario = tmp_path / "bad.toml"
    scenario.write_text('name = "bad"\n[thermals]\nmodel = "allen"\n[thermals.allen]\nzi_m = -5\n')
    r = subprocess.run(
        [sys.executable, "-m", "skysurf", "validate", str(scenario)],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and str(scenario) in lines[0] and "thermals.allen.zi_m" in lines[0]


def test_a_listed_thermal_under_allen_takes_the_models_reach_and_keeps_its_w_star():
    from skysurf.config.scenario import fixed_thermals

    fixed = {"x_m": 3000.0, "y_m": 3000.0, "radius_m": 80.0, "core_mps": 2.5, "mature": True}
    sc = parse_scenario({"name": "x", "thermals": {"model": "allen", "fixed": [fixed]}})
    (th,) = fixed_thermals(sc)
    assert th.radius_m == pytest.approx(2 * 0.102 * 0.75 * 1500.0) and th.core_mps == 2.5
    gedeon = parse_scenario({"name": "x", "thermals": {"fixed": [fixed]}})
    assert fixed_thermals(gedeon)[0].radius_m == 80.0


@pytest.mark.parametrize("name", THERMAL_MODELS.names())
def test_with_lean_the_core_sits_downwind_by_wind_times_height_over_rise_in_every_model(name):
    sc = parse_scenario(
        {
            "name": "w",
            "region": {"ground_alt_m": 100.0},
            "soaring": {"z_min_m": 300.0, "z_m": 500.0, "z_max_m": 1100.0},
            "gliders": {"start_alt_m": 600.0},
            "thermals": {"model": name},
            "wind": {"east_mps": 3.0, "north_mps": -2.0, "lean_rise_mps": 2.5},
        }
    )
    from skysurf.config.scenario import thermal_field_options

    wind = sc.wind_en_mps
    th = mature_thermal(1, 2000.0, 3000.0, 80.0, 2.0, 1200.0, wind_en_mps=wind)
    leaned = ThermalField([th], wind, thermal_model_of(sc), **thermal_field_options(sc))
    upright = ThermalField([th], wind, thermal_model_of(sc))
    t_s, z_m = 300.0, 600.0
    ox, oy = 3.0 * 500.0 / 2.5, -2.0 * 500.0 / 2.5  # wind * (z - ground) / rise
    assert leaned.lean_offset_m(z_m) == pytest.approx((ox, oy))
    # around the leaned core: the drifted foot (2900, 2400) plus the lean
    xs = 2900.0 + ox + np.linspace(-150.0, 150.0, 31)
    ys = np.full_like(xs, 2400.0 + oy)
    zs = np.full_like(xs, z_m)
    want = upright.updraft_mps(xs - ox, ys - oy, t_s, zs)
    assert want.max() > 0.5 and int(np.argmax(want)) == 15  # the leaned core is there
    assert leaned.updraft_mps(xs, ys, t_s, zs) == pytest.approx(want, abs=1e-12)
    assert upright.updraft_mps(xs, ys, t_s, zs).max() < 0.5 * want.max()  # not upright
    for x, w in zip(xs, want, strict=True):
        rows = leaned.near_rows(float(x), float(ys[0]), t_s, 50.0, z_m)
        assert leaned.updraft_rows_mps(rows, float(x), float(ys[0]), t_s, z_m) == (
            pytest.approx(w, abs=1e-12)
        )
        assert leaned.updraft_scalar_mps(float(x), float(ys[0]), t_s, z_m) == (
            pytest.approx(w, abs=1e-12)
        )
    # at the ground the core stands at its foot
    assert leaned.lean_offset_m(100.0) == (0.0, 0.0)
