"""Unit and determinism tests of skysurf.world.thermals (simulated time only)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from scipy.integrate import quad

from skysurf.world.thermals import (
    PHASE_FRACTIONS,
    HeldField,
    Thermal,
    ThermalField,
    ThermalPhase,
    ThermalSpawnConfig,
    gedeon_updraft_mps,
    lifecycle_tau,
    mature_thermal,
    spawn_thermals,
    thermal_phase,
)

SIX_HOURS_S = 6 * 3600.0
GEDEON_CASES = [(50.0, 0.1), (75.0, 2.0), (100.0, 4.0), (1.0, 1.0)]


# --------------------------------------------------------------------------------------------
# Gedeon updraft
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(("radius_m", "core_mps"), GEDEON_CASES)
def test_gedeon_core_edge_and_sink_ring(radius_m: float, core_mps: float) -> None:
    assert_allclose(gedeon_updraft_mps(0.0, radius_m, core_mps), core_mps, rtol=1e-15)
    assert_allclose(gedeon_updraft_mps(radius_m, radius_m, core_mps), 0.0, atol=1e-15)
    r_m = np.linspace(0.0, 4.0 * radius_m, 400_001)
    w_mps = gedeon_updraft_mps(r_m, radius_m, core_mps)
    i = int(np.argmin(w_mps))
    assert_allclose(r_m[i], math.sqrt(2.0) * radius_m, rtol=5e-3)
    assert_allclose(w_mps[i], -core_mps * math.exp(-2.0), rtol=1e-6)
    assert_allclose(w_mps[i] / core_mps, -0.135, atol=5e-4)


@pytest.mark.parametrize(("radius_m", "core_mps"), GEDEON_CASES)
def test_gedeon_zero_net_flux(radius_m: float, core_mps: float) -> None:
    def ring(r: float) -> float:
        return 2.0 * math.pi * float(gedeon_updraft_mps(r, radius_m, core_mps)) * r

    core_flux, _ = quad(ring, 0.0, radius_m, epsabs=0.0, epsrel=1e-13)
    sink_flux, _ = quad(ring, radius_m, 6.0 * radius_m, epsabs=0.0, epsrel=1e-13, limit=200)
    assert core_flux > 0.0 > sink_flux
    assert abs(core_flux + sink_flux) < 1e-6 * core_flux


def test_gedeon_broadcasts() -> None:
    r_m = np.array([[0.0], [50.0]])
    out = gedeon_updraft_mps(r_m, np.array([50.0, 100.0]), np.array([1.0, 2.0]))
    assert out.shape == (2, 2)
    assert_allclose(out[0], [1.0, 2.0])
    assert_allclose(out[1, 0], 0.0, atol=1e-15)


# --------------------------------------------------------------------------------------------
# Lifecycle
# --------------------------------------------------------------------------------------------


def test_phase_fractions() -> None:
    assert list(PHASE_FRACTIONS) == [
        ThermalPhase.FORMATION,
        ThermalPhase.GROWING,
        ThermalPhase.MATURITY,
        ThermalPhase.FADE_OFF,
    ]
    assert_allclose(list(PHASE_FRACTIONS.values()), [0.1, 0.2, 0.5, 0.2])
    assert_allclose(sum(PHASE_FRACTIONS.values()), 1.0)


@pytest.mark.parametrize("life_s", [360.0, 480.0, 600.0, 1.0])
@pytest.mark.parametrize(
    ("frac", "tau"),
    [
        # phase boundaries
        (0.0, 0.0),
        (0.1, 0.2),
        (0.3, 1.0),
        (0.8, 1.0),
        (1.0, 0.0),
        # midpoints
        (0.05, 0.1),
        (0.2, 0.6),
        (0.55, 1.0),
        (0.9, 0.5),
        # outside the life
        (-0.5, 0.0),
        (-1e-9, 0.0),
        (1.0 + 1e-9, 0.0),
        (3.0, 0.0),
    ],
)
def test_lifecycle_tau_table(life_s: float, frac: float, tau: float) -> None:
    assert_allclose(lifecycle_tau(frac * life_s, life_s), tau, atol=1e-12)


@pytest.mark.parametrize(
    ("frac", "phase"),
    [
        (-0.01, ThermalPhase.UNBORN),
        (0.0, ThermalPhase.FORMATION),
        (0.05, ThermalPhase.FORMATION),
        (0.15, ThermalPhase.GROWING),
        (0.5, ThermalPhase.MATURITY),
        (0.85, ThermalPhase.FADE_OFF),
        (0.999, ThermalPhase.FADE_OFF),
        (1.0, ThermalPhase.DEAD),
        (2.0, ThermalPhase.DEAD),
    ],
)
def test_thermal_phase_table(frac: float, phase: ThermalPhase) -> None:
    assert thermal_phase(frac * 500.0, 500.0) is phase


def test_lifecycle_tau_continuous_and_bounded() -> None:
    life_s = 480.0
    age_s = np.linspace(-100.0, 600.0, 700_001)
    tau = lifecycle_tau(age_s, life_s)
    assert tau.min() >= 0.0 and tau.max() <= 1.0
    # Largest slope is the fade-off's 1 / (0.2 life) = 5 / life per second: no jumps anywhere.
    step_s = age_s[1] - age_s[0]
    assert np.max(np.abs(np.diff(tau))) <= 5.0 / life_s * step_s * (1 + 1e-6)


def test_lifecycle_tau_matches_phases() -> None:
    life_s = 400.0
    for age_s in np.linspace(-10.0, 410.0, 2101):
        tau = float(lifecycle_tau(age_s, life_s))
        phase = thermal_phase(age_s, life_s)
        if phase in (ThermalPhase.UNBORN, ThermalPhase.DEAD):
            assert tau == 0.0
        elif phase is ThermalPhase.FORMATION:
            assert 0.0 <= tau <= 0.2
        elif phase is ThermalPhase.GROWING:
            assert 0.2 <= tau <= 1.0
        elif phase is ThermalPhase.MATURITY:
            assert tau == 1.0
        else:
            assert 0.0 < tau <= 1.0


def test_lifecycle_tau_broadcasts_over_lives() -> None:
    out = lifecycle_tau(np.array([[30.0], [150.0]]), np.array([300.0, 600.0]))
    assert_allclose(out, [[0.2, 0.1], [1.0, 0.8]])


# --------------------------------------------------------------------------------------------
# Thermal
# --------------------------------------------------------------------------------------------


def make_thermal(**overrides: float) -> Thermal:
    values = {
        "id": 1,
        "x_m": 100.0,
        "y_m": 200.0,
        "radius_m": 60.0,
        "core_mps": 2.0,
        "birth_s": 10.0,
        "life_s": 400.0,
    }
    values.update(overrides)
    return Thermal(**values)  # type: ignore[arg-type]


def test_thermal_centre_drift_and_alive() -> None:
    th = make_thermal()
    assert th.centre_at(10.0) == (100.0, 200.0)
    assert_allclose(th.centre_at(110.0, (2.0, -1.0)), (300.0, 100.0))
    assert_allclose(th.centre_at(0.0, (2.0, -1.0)), (80.0, 210.0))
    assert th.death_s == 410.0
    assert [th.is_alive(t) for t in (9.999, 10.0, 200.0, 409.999, 410.0)] == [
        False,
        True,
        True,
        True,
        False,
    ]
    assert th.tau_at(10.0 + 0.55 * 400.0) == 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        th.x_m = 0.0  # type: ignore[misc]


@pytest.mark.parametrize(
    ("field", "value"),
    [("radius_m", 0.0), ("radius_m", -5.0), ("life_s", 0.0), ("x_m", math.nan)],
)
def test_thermal_validation(field: str, value: float) -> None:
    with pytest.raises(ValueError, match=field):
        make_thermal(**{field: value})


@pytest.mark.parametrize("duration_s", [60.0, 3600.0, SIX_HOURS_S])
@pytest.mark.parametrize("wind_en_mps", [(0.0, 0.0), (3.0, -2.0)])
def test_mature_thermal_is_full_strength_over_window(
    duration_s: float, wind_en_mps: tuple[float, float]
) -> None:
    th = mature_thermal(7, 1000.0, 2000.0, 80.0, 3.0, duration_s, wind_en_mps=wind_en_mps)
    assert th.id == 7
    t_s = np.linspace(0.0, duration_s, 10_001)
    assert np.all(lifecycle_tau(t_s - th.birth_s, th.life_s) == 1.0)
    assert all(thermal_phase(t - th.birth_s, th.life_s) is ThermalPhase.MATURITY for t in t_s)
    assert_allclose(th.centre_at(0.0, wind_en_mps), (1000.0, 2000.0))
    field = ThermalField([th], wind_en_mps)
    assert_allclose(field.updraft_mps(np.array([1000.0]), np.array([2000.0]), 0.0), [3.0])


# --------------------------------------------------------------------------------------------
# ThermalField
# --------------------------------------------------------------------------------------------


def overlapping_thermals(rng: np.random.Generator, n: int = 12) -> list[Thermal]:
    """Thermals crowded in 400 m x 400 m with staggered, overlapping lives."""
    return [
        Thermal(
            id=i + 1,
            x_m=float(rng.uniform(0.0, 400.0)),
            y_m=float(rng.uniform(0.0, 400.0)),
            radius_m=float(rng.uniform(50.0, 100.0)),
            core_mps=float(rng.uniform(0.1, 4.0)),
            birth_s=float(rng.uniform(-300.0, 900.0)),
            life_s=float(rng.uniform(360.0, 600.0)),
        )
        for i in range(n)
    ]


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("wind_en_mps", [(0.0, 0.0), (4.0, 1.5), (-2.0, -3.0)])
def test_field_vectorised_equals_scalar_loop(seed: int, wind_en_mps: tuple[float, float]) -> None:
    rng = np.random.default_rng(seed)
    field = ThermalField(overlapping_thermals(rng), wind_en_mps)
    times_s = np.concatenate(
        [rng.uniform(-400.0, 1600.0, 60), [th.birth_s for th in field.thermals]]
    )
    n_live_max = 0
    for t_s in times_s:
        x_m = rng.uniform(-200.0, 600.0, 7)
        y_m = rng.uniform(-200.0, 600.0, 7)
        got = field.updraft_mps(x_m, y_m, float(t_s))
        want = [field.updraft_scalar_mps(x, y, float(t_s)) for x, y in zip(x_m, y_m, strict=True)]
        assert got.shape == (7,)
        assert_allclose(got, want, rtol=1e-9, atol=1e-12)
        n_live_max = max(n_live_max, len(field.live(float(t_s))))
    assert n_live_max >= 4  # the thermals really overlap


def test_field_non_monotonic_times_and_shapes() -> None:
    field = ThermalField(overlapping_thermals(np.random.default_rng(5)), (1.0, 2.0))
    x_m = np.linspace(0.0, 400.0, 12).reshape(3, 4)
    y_m = np.linspace(400.0, 0.0, 12).reshape(3, 4)
    for t_s in (500.0, 100.0, 800.0, 100.0, -1000.0, 5000.0):
        got = field.updraft_mps(x_m, y_m, t_s)
        assert got.shape == (3, 4)
        want = np.vectorize(lambda x, y, t=t_s: field.updraft_scalar_mps(x, y, t))(x_m, y_m)
        assert_allclose(got, want, rtol=1e-9, atol=1e-12)
    scalar = field.updraft_mps(200.0, 200.0, 500.0)
    assert scalar.shape == ()
    assert_allclose(scalar, field.updraft_scalar_mps(200.0, 200.0, 500.0), rtol=1e-9)
    broadcast = field.updraft_mps(np.array([100.0, 200.0]), 150.0, 500.0)
    assert broadcast.shape == (2,)


def test_field_live_sorted_and_container() -> None:
    thermals = overlapping_thermals(np.random.default_rng(3))
    field = ThermalField(list(reversed(thermals)))
    assert len(field) == len(thermals)
    births = [th.birth_s for th in field.thermals]
    assert births == sorted(births)
    for t_s in np.linspace(-400.0, 1600.0, 201):
        assert field.live(float(t_s)) == [th for th in field.thermals if th.is_alive(float(t_s))]


def test_field_empty_and_dead() -> None:
    empty = ThermalField([])
    assert len(empty) == 0
    assert_array_equal(empty.updraft_mps(np.zeros(3), np.zeros(3), 0.0), np.zeros(3))
    field = ThermalField([make_thermal()])
    assert_array_equal(field.updraft_mps(np.array([100.0]), np.array([200.0]), 1e4), [0.0])
    assert field.live(1e4) == []


def test_field_rejects_duplicate_ids() -> None:
    with pytest.raises(ValueError, match="unique"):
        ThermalField([make_thermal(), make_thermal(x_m=0.0)])


def test_field_drift_moves_the_core() -> None:
    th = mature_thermal(1, 0.0, 0.0, 50.0, 2.0, 1000.0)
    field = ThermalField([th], (5.0, 0.0))
    at_t_s = 100.0
    core_now = th.centre_at(at_t_s, field.wind_en_mps)
    got = field.updraft_mps(np.array([core_now[0], 0.0]), np.array([core_now[1], 0.0]), at_t_s)
    assert_allclose(got[0], 2.0)
    assert abs(got[1]) < 1e-12  # the birth position is now 500 m = 10 r_w upwind


# --------------------------------------------------------------------------------------------
# HeldField
# --------------------------------------------------------------------------------------------


def test_held_field_holds_between_ticks_and_refreshes_on_tick() -> None:
    th = mature_thermal(1, 0.0, 0.0, 50.0, 2.0, 100.0)
    field = ThermalField([th], (10.0, 0.0))  # fast drift: every re-evaluation changes values
    held = HeldField(field, wind_hz=10.0)
    x_m = np.array([0.0, 20.0])
    y_m = np.array([0.0, 0.0])
    dt_s = 1.0 / 40.0  # the sim steps 4x faster than the wind is evaluated
    values = [held.sample(x_m, y_m, k * dt_s).copy() for k in range(12)]
    ticks = [k // 4 for k in range(12)]
    for k in range(12):
        want = field.updraft_mps(x_m, y_m, (k - k % 4) * dt_s)  # value at the tick's start
        assert_array_equal(values[k], want)
        if k > 0 and ticks[k] == ticks[k - 1]:
            assert_array_equal(values[k], values[k - 1])
        elif k > 0:
            assert not np.array_equal(values[k], values[k - 1])
    assert held.evaluated_tick == 2


def test_held_field_tick_rounding_and_readonly() -> None:
    held = HeldField(ThermalField([make_thermal()]), wind_hz=30.0)
    # Times computed as step * dt sit on the boundaries despite round-off.
    assert [held.tick_index(k * (1.0 / 30.0)) for k in range(0, 91, 10)] == list(range(0, 91, 10))
    assert [held.tick_index(k * (1.0 / 120.0)) for k in range(8)] == [0, 0, 0, 0, 1, 1, 1, 1]
    out = held.sample(np.array([100.0]), np.array([200.0]), 100.0)
    with pytest.raises(ValueError):
        out[0] = 1.0
    # A change in the number of positions forces a fresh evaluation within the tick.
    assert held.sample(np.zeros(3), np.zeros(3), 100.0).shape == (3,)


@pytest.mark.parametrize("wind_hz", [0.0, -30.0, math.inf, math.nan])
def test_held_field_rejects_bad_rate(wind_hz: float) -> None:
    with pytest.raises(ValueError, match="wind_hz"):
        HeldField(ThermalField([]), wind_hz)


# --------------------------------------------------------------------------------------------
# Spawner
# --------------------------------------------------------------------------------------------

SPAWN_SEEDS = [0, 1, 2, 3, 4, 5, 6, 7]


@pytest.fixture(scope="module")
def paper_spawns() -> dict[int, list[Thermal]]:
    return {
        s: spawn_thermals(ThermalSpawnConfig(), SIX_HOURS_S, np.random.default_rng(s))
        for s in SPAWN_SEEDS
    }


def test_spawn_config_defaults_are_the_paper() -> None:
    c = ThermalSpawnConfig()
    assert c.area_km2 == 36.0
    assert_allclose(c.expected_count(SIX_HOURS_S), 598.0)
    assert_allclose(c.mean_alive, 13.0, atol=0.05)


@pytest.mark.parametrize("seed", SPAWN_SEEDS)
def test_spawn_paper_count_and_ranges(paper_spawns: dict[int, list[Thermal]], seed: int) -> None:
    thermals = paper_spawns[seed]
    c = ThermalSpawnConfig()
    assert 598 * 0.85 <= len(thermals) <= 598 * 1.15
    assert [th.id for th in thermals] == list(range(1, len(thermals) + 1))
    births = [th.birth_s for th in thermals]
    assert births == sorted(births)
    for th in thermals:
        assert c.radius_min_m <= th.radius_m <= c.radius_max_m
        assert c.core_min_mps <= th.core_mps <= c.core_max_mps
        assert c.life_min_s <= th.life_s <= c.life_max_s
        assert c.x_min_m <= th.x_m <= c.x_max_m and c.y_min_m <= th.y_m <= c.y_max_m
        assert th.birth_s >= -c.life_max_s and th.birth_s < SIX_HOURS_S
        assert th.death_s > 0.0  # life overlaps [0, duration]


@pytest.mark.parametrize("seed", SPAWN_SEEDS)
def test_spawn_mean_alive(paper_spawns: dict[int, list[Thermal]], seed: int) -> None:
    field = ThermalField(paper_spawns[seed])
    counts = [len(field.live(float(t))) for t in np.arange(0.0, SIX_HOURS_S, 10.0)]
    assert 11.0 <= float(np.mean(counts)) <= 15.0


def test_spawn_is_stationary_at_start(paper_spawns: dict[int, list[Thermal]]) -> None:
    """Pre-warming: about as many thermals are alive at t = 0 as on average later."""
    at_start = [len(ThermalField(ths).live(0.0)) for ths in paper_spawns.values()]
    more = [
        len(spawn_thermals(ThermalSpawnConfig(), 600.0, np.random.default_rng(100 + s)))
        for s in range(40)
    ]
    assert 9.0 <= float(np.mean(at_start)) <= 17.0
    # Over 600 s the expected count is 13 at t = 0 plus the births in 600 s (16.3).
    assert 26.0 <= float(np.mean(more)) <= 33.0


def test_spawn_same_seed_identical_different_seed_differs() -> None:
    c = ThermalSpawnConfig()
    a = spawn_thermals(c, SIX_HOURS_S, np.random.default_rng(42))
    b = spawn_thermals(c, SIX_HOURS_S, np.random.default_rng(42))
    d = spawn_thermals(c, SIX_HOURS_S, np.random.default_rng(43))
    assert a == b  # dataclass equality of floats: bit-identical
    assert a != d
    seq = np.random.SeedSequence(7)
    e = spawn_thermals(c, 3600.0, np.random.default_rng(seq.spawn(1)[0]))
    f = spawn_thermals(c, 3600.0, np.random.default_rng(np.random.SeedSequence(7).spawn(1)[0]))
    assert e == f


@pytest.mark.parametrize("wind_en_mps", [(0.0, 0.0), (2.0, 1.0)])
def test_spawn_min_separation(wind_en_mps: tuple[float, float]) -> None:
    c = ThermalSpawnConfig(min_separation_m=600.0)
    thermals = spawn_thermals(c, 2 * 3600.0, np.random.default_rng(9), wind_en_mps=wind_en_mps)
    assert len(thermals) > 0
    for th in thermals:
        for other in thermals:
            if other.birth_s < th.birth_s and other.is_alive(th.birth_s):
                ox, oy = other.centre_at(th.birth_s, wind_en_mps)
                assert math.hypot(th.x_m - ox, th.y_m - oy) >= 600.0
    again = spawn_thermals(c, 2 * 3600.0, np.random.default_rng(9), wind_en_mps=wind_en_mps)
    assert thermals == again


def test_spawn_min_separation_impossible_drops_candidates() -> None:
    c = ThermalSpawnConfig(
        x_max_m=100.0, y_max_m=100.0, rate_per_km2_h=2000.0, min_separation_m=1000.0
    )
    thermals = spawn_thermals(c, 3600.0, np.random.default_rng(0))
    field = ThermalField(thermals)
    # No two thermals ever overlap in time: every candidate during a life is dropped.
    assert max(len(field.live(float(t))) for t in np.arange(0.0, 3600.0, 1.0)) == 1


def test_spawn_zero_rate_and_argument_checks() -> None:
    assert (
        spawn_thermals(ThermalSpawnConfig(rate_per_km2_h=0.0), 3600.0, np.random.default_rng(0))
        == []
    )
    with pytest.raises(TypeError, match="Generator"):
        spawn_thermals(ThermalSpawnConfig(), 3600.0, None)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="duration_s"):
        spawn_thermals(ThermalSpawnConfig(), 0.0, np.random.default_rng(0))


@pytest.mark.parametrize(
    ("overrides", "field"),
    [
        ({"x_min_m": 6000.0}, "x_min_m"),
        ({"y_max_m": -1.0}, "y_min_m"),
        ({"life_min_s": 700.0}, "life_min_s"),
        ({"life_min_s": 0.0}, "life_min_s"),
        ({"life_min_s": -10.0, "life_max_s": -5.0}, "life_min_s"),
        ({"radius_min_m": 120.0}, "radius_min_m"),
        ({"radius_min_m": 0.0}, "radius_min_m"),
        ({"core_min_mps": 5.0}, "core_min_mps"),
        ({"core_min_mps": -1.0}, "core_min_mps"),
        ({"rate_per_km2_h": -0.1}, "rate_per_km2_h"),
        ({"rate_per_km2_h": math.nan}, "rate_per_km2_h"),
        ({"min_separation_m": -1.0}, "min_separation_m"),
        ({"max_placement_tries": 0}, "max_placement_tries"),
        ({"max_placement_tries": 2.5}, "max_placement_tries"),
        ({"x_max_m": math.inf}, "x_max_m"),
        ({"core_max_mps": "fast"}, "core_max_mps"),
    ],
)
def test_spawn_config_validation(overrides: dict[str, object], field: str) -> None:
    with pytest.raises(ValueError, match=field):
        ThermalSpawnConfig(**overrides)  # type: ignore[arg-type]
