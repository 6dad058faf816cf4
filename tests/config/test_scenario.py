"""Scenario schema and loading: bundled files, round trip, one-line errors with their keys."""

from __future__ import annotations

import math
import textwrap
import tomllib
from pathlib import Path

import pytest

from skysurf.config import (
    Scenario,
    bundled_scenarios_dir,
    default_scenario,
    dump_scenario,
    fixed_thermals,
    glider_starts,
    load_scenario,
    parse_scenario,
    resolve_aircraft_folder,
    scenario_with,
    thermal_spawn_config,
)
from skysurf.config.scenario import heading_vector
from skysurf.cooperation.strategies import campaign_strategies
from skysurf.errors import InputError
from skysurf.fdm.airframe import bundled_aircraft_dir, resolve_airframe
from skysurf.world.thermals import ThermalSpawnConfig

BUNDLED = ["paper", "quick", "one_thermal", "no_thermals"]
SCENARIOS = bundled_scenarios_dir()


def write(tmp_path: Path, text: str, name: str = "s.toml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def load_error(tmp_path: Path, text: str) -> InputError:
    path = write(tmp_path, text)
    with pytest.raises(InputError) as info:
        load_scenario(path)
    err = info.value
    assert err.path == str(path)
    assert "\n" not in str(err)
    return err


# --------------------------------------------------------------------------------------------
# Bundled scenarios
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", BUNDLED)
def test_bundled_scenario_loads_and_round_trips(name, tmp_path):
    s = load_scenario(SCENARIOS / f"{name}.toml")
    assert s.name == name
    text = dump_scenario(s)
    assert parse_scenario(tomllib.loads(text)) == s
    again = write(tmp_path, text, "resolved.toml")
    assert load_scenario(again) == s
    starts = glider_starts(s)
    assert len(starts) == s.gliders.count
    assert all(s.region.contains(p.x_m, p.y_m) for p in starts)
    assert resolve_aircraft_folder(s, SCENARIOS / f"{name}.toml").is_dir()


def test_paper_scenario_is_the_code_defaults():
    paper = load_scenario(SCENARIOS / "paper.toml")
    defaults = Scenario(name="paper", description=paper.description)
    # paper.toml also writes out the airframe's battery and camera (the airframe's defaults).
    meta = resolve_airframe(None).metadata
    assert paper.aircraft.effective_battery_wh(meta) == meta.battery.capacity_wh == 50.0
    assert paper.aircraft.effective_camera_fov_deg(meta) == meta.camera.fov_deg
    assert paper.model_copy(update={"aircraft": defaults.aircraft}) == defaults


def test_paper_world_counts():
    s = load_scenario(SCENARIOS / "paper.toml")
    assert s.duration_s == 6 * 3600.0
    assert s.region.area_km2 == pytest.approx(36.0)
    spawn = thermal_spawn_config(s)
    assert isinstance(spawn, ThermalSpawnConfig)
    assert (spawn.x_min_m, spawn.y_min_m, spawn.x_max_m, spawn.y_max_m) == (0, 0, 6000, 6000)
    assert spawn.expected_count(s.duration_s) == pytest.approx(598, rel=2e-3)
    assert spawn.mean_alive == pytest.approx(13.0, rel=1e-2)
    assert s.targets.expected_count(s.region.area_km2, s.duration_s) == pytest.approx(
        1790, rel=2e-3
    )


def test_quick_uses_the_paper_densities():
    paper = load_scenario(SCENARIOS / "paper.toml")
    quick = load_scenario(SCENARIOS / "quick.toml")
    assert quick.region.bounds_m == (0, 0, 2000, 2000)
    assert quick.duration_s == 900.0
    assert quick.gliders.count == 2
    assert quick.thermals.rate_per_km2_h == paper.thermals.rate_per_km2_h
    assert quick.targets.rate_per_km2_h == paper.targets.rate_per_km2_h


def test_one_thermal_is_on_the_first_leg_and_mature():
    s = load_scenario(SCENARIOS / "one_thermal.toml")
    assert s.duration_s == 1200.0
    assert s.gliders.count == 1
    assert not s.targets.enabled
    assert thermal_spawn_config(s).rate_per_km2_h == 0.0
    (start,) = glider_starts(s)
    (th,) = fixed_thermals(s)
    east, north = heading_vector(start.heading_deg)
    ahead = (th.x_m - start.x_m) * east + (th.y_m - start.y_m) * north
    across = abs((th.x_m - start.x_m) * north - (th.y_m - start.y_m) * east)
    assert 100.0 <= ahead <= 300.0 and across < th.radius_m / 2
    assert (th.core_mps, th.radius_m) == (3.0, 90.0)
    for t_s in (0.0, 0.5 * s.duration_s, s.duration_s):
        assert th.tau_at(t_s) == 1.0


def test_no_thermals_starts_between_z_min_and_z():
    s = load_scenario(SCENARIOS / "no_thermals.toml")
    assert s.duration_s == 1800.0
    assert not s.thermals.enabled
    assert thermal_spawn_config(s).rate_per_km2_h == 0.0
    assert fixed_thermals(s) == []
    assert s.targets.enabled
    assert 1.0 < s.targets.expected_count(s.region.area_km2, s.duration_s) < 15.0
    (start,) = glider_starts(s)
    assert s.soaring.z_min_m < start.alt_m == 350.0 < s.soaring.z_m


def test_default_scenario_is_the_paper_for_one_hour():
    d = default_scenario()
    paper = load_scenario(SCENARIOS / "paper.toml")
    assert d.duration_h == 1.0
    assert d.gliders.count == 4
    assert d.region == paper.region
    assert d.thermals == paper.thermals
    assert d.targets == paper.targets


# --------------------------------------------------------------------------------------------
# Defaults and derived values
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("count", [1, 2, 3, 4, 5, 6])
def test_default_starts_inside_and_distinct(count):
    s = Scenario.model_validate({"name": "x", "gliders": {"count": count}})
    starts = glider_starts(s)
    assert len(starts) == count
    assert len({(p.x_m, p.y_m) for p in starts}) == count
    for p in starts:
        assert s.region.contains(p.x_m, p.y_m)
        assert p.y_m == 200.0
        assert p.heading_deg == 0.0
        assert p.alt_m == s.gliders.start_alt_m


def test_default_starts_in_a_non_convex_region():
    # A U shape: the line 200 m north of the southern edge crosses it twice.
    u = [[0, 0], [3000, 0], [3000, 3000], [2000, 3000], [2000, 1000], [1000, 1000],
         [1000, 3000], [0, 3000]]  # fmt: skip
    s = Scenario.model_validate({"name": "u", "region": {"polygon_m": u}, "gliders": {"count": 5}})
    starts = glider_starts(s)
    assert len({(p.x_m, p.y_m) for p in starts}) == 5
    assert all(s.region.contains(p.x_m, p.y_m) for p in starts)


def test_listed_starts_fill_in_altitude_and_use_the_first_count():
    s = Scenario.model_validate(
        {
            "name": "x",
            "gliders": {
                "count": 2,
                "start_alt_m": 450,
                "start": [
                    {"x_m": 100, "y_m": 100, "alt_m": 300, "heading_deg": 90},
                    {"x_m": 200, "y_m": 100},
                    {"x_m": 300, "y_m": 100},
                ],
            },
        }
    )
    a, b = glider_starts(s)
    assert (a.alt_m, a.heading_deg) == (300.0, 90.0)
    assert (b.x_m, b.alt_m, b.heading_deg) == (200.0, 450.0, 0.0)


def test_strategy_alias_and_rates():
    s = Scenario.model_validate({"name": "x", "strategy": "proposed"})
    assert s.strategy == "proposed-rho1"
    assert "proposed" not in campaign_strategies()
    rates = s.rates.as_rates()
    assert (rates.fdm_hz, rates.wind_hz, rates.guidance_hz, rates.decision_hz) == (120, 30, 10, 1)


def test_closed_polygon_ring_equals_open_one():
    square = [[0, 0], [1000, 0], [1000, 1000], [0, 1000]]
    a = Scenario.model_validate({"name": "x", "region": {"polygon_m": square}})
    b = Scenario.model_validate({"name": "x", "region": {"polygon_m": [*square, [0, 0]]}})
    assert a == b


def test_fixed_thermal_with_a_life():
    s = Scenario.model_validate(
        {
            "name": "x",
            "thermals": {
                "fixed": [{"x_m": 10, "y_m": 20, "radius_m": 60, "core_mps": 2, "life_s": 300}]
            },
        }
    )
    (th,) = fixed_thermals(s, first_id=7)
    assert (th.id, th.birth_s, th.life_s) == (7, 0.0, 300.0)


# --------------------------------------------------------------------------------------------
# Errors: one line, the file, the key
# --------------------------------------------------------------------------------------------

BAD_CASES = {
    "unknown top-level key": ('name = "x"\ncolour = "red"\n', "colour", "unknown key"),
    "unknown nested key": (
        'name = "x"\n[soaring]\nz_mn_m = 100.0\n',
        "soaring.z_mn_m",
        "did you mean 'z_min_m'",
    ),
    "unknown key in a listed thermal": (
        'name = "x"\n[[thermals.fixed]]\nx_m = 1\ny_m = 1\nradius_m = 60\ncore_mps = 1\n'
        "mature = true\ncolour = 1\n",
        "thermals.fixed.0.colour",
        "unknown key",
    ),
    "z_min above z_max": (
        'name = "x"\n[soaring]\nz_min_m = 1200.0\n',
        "soaring.z_min_m",
        "must be below z_max_m",
    ),
    "z outside z_min..z_max": (
        'name = "x"\n[soaring]\nz_m = 150.0\n',
        "soaring.z_m",
        "strictly between",
    ),
    "negative radius in a fixed thermal": (
        'name = "x"\n[[thermals.fixed]]\nx_m = 1\ny_m = 1\nradius_m = -5\ncore_mps = 1\n'
        "mature = true\n",
        "thermals.fixed.0.radius_m",
        "should be greater than 0, got -5",
    ),
    "string where a number belongs": (
        'name = "x"\nduration_h = "six"\n',
        "duration_h",
        "should be a number, got 'six'",
    ),
    "string where an integer belongs": (
        'name = "x"\n[gliders]\ncount = "4"\n',
        "gliders.count",
        "should be an integer",
    ),
    "bool where a number belongs": (
        'name = "x"\n[wind]\neast_mps = true\n',
        "wind.east_mps",
        "should be a number",
    ),
    "table where a number belongs": (
        'name = "x"\nseed = { a = 1 }\n',
        "seed",
        "should be an integer",
    ),
    "glider start outside the RoI": (
        'name = "x"\n[gliders]\ncount = 2\nstart = [{x_m = 100, y_m = 100}, '
        "{x_m = 7000, y_m = 100}]\n",
        "gliders.start.1",
        "outside the region polygon",
    ),
    "too few starts": (
        'name = "x"\n[gliders]\ncount = 3\nstart = [{x_m = 100, y_m = 100}]\n',
        "gliders.start",
        "fewer than count",
    ),
    "start above z_max": (
        'name = "x"\n[gliders]\ncount = 1\nstart = [{x_m = 100, y_m = 100, alt_m = 1500}]\n',
        "gliders.start.0.alt_m",
        "at most soaring.z_max_m",
    ),
    "start altitude below the ground": (
        'name = "x"\n[gliders]\nstart_alt_m = -10\n',
        "gliders.start_alt_m",
        "above the ground",
    ),
    "rates that don't divide": (
        'name = "x"\n[rates]\nwind_hz = 25\n',
        "rates.wind_hz",
        "must divide fdm_hz=120",
    ),
    "telemetry not dividing guidance": (
        'name = "x"\n[rates]\ntelemetry_hz = 3\n',
        "rates.telemetry_hz",
        "must divide guidance_hz=10",
    ),
    "no gliders": (
        'name = "x"\n[gliders]\ncount = 0\n',
        "gliders.count",
        "greater than or equal to 1",
    ),
    "unknown strategy": (
        'name = "x"\nstrategy = "greedy"\n',
        "strategy",
        "unknown strategy 'greedy'; registered: proposed-rho1,",
    ),
    "negative seed": ('name = "x"\nseed = -1\n', "seed", "greater than or equal to 0"),
    "life_min above life_max": (
        'name = "x"\n[thermals]\nlife_min_s = 700\n',
        "thermals.life_min_s",
        "must not exceed life_max_s",
    ),
    "radius_min above radius_max": (
        'name = "x"\n[thermals]\nradius_min_m = 150\n',
        "thermals.radius_min_m",
        "must not exceed radius_max_m",
    ),
    "core_min above core_max": (
        'name = "x"\n[thermals]\ncore_min_mps = 5\n',
        "thermals.core_min_mps",
        "must not exceed core_max_mps",
    ),
    "target life_min above life_max": (
        'name = "x"\n[targets]\nlife_min_s = 2000\n',
        "targets.life_min_s",
        "must not exceed life_max_s",
    ),
    "fixed thermal outside the RoI box": (
        'name = "x"\n[[thermals.fixed]]\nx_m = 1\ny_m = 6500\nradius_m = 60\ncore_mps = 1\n'
        "mature = true\n",
        "thermals.fixed.0.y_m",
        "outside the region",
    ),
    "fixed target outside the RoI box": (
        'name = "x"\n[[targets.fixed]]\nx_m = -1\ny_m = 10\nlife_s = 60\n',
        "targets.fixed.0.x_m",
        "outside the region",
    ),
    "fixed target without a life": (
        'name = "x"\n[[targets.fixed]]\nx_m = 1\ny_m = 10\n',
        "targets.fixed.0.life_s",
        "missing key",
    ),
    "fixed thermal neither mature nor with a life": (
        'name = "x"\n[[thermals.fixed]]\nx_m = 1\ny_m = 1\nradius_m = 60\ncore_mps = 1\n',
        "thermals.fixed.0.life_s",
        "required unless mature",
    ),
    "mature thermal with a life": (
        'name = "x"\n[[thermals.fixed]]\nx_m = 1\ny_m = 1\nradius_m = 60\ncore_mps = 1\n'
        "mature = true\nlife_s = 100\n",
        "thermals.fixed.0.life_s",
        "drop life_s",
    ),
    "self-intersecting polygon": (
        'name = "x"\n[region]\npolygon_m = [[0, 0], [10, 10], [10, 0], [0, 10]]\n',
        "region.polygon_m",
        "not a simple polygon",
    ),
    "polygon with two vertices": (
        'name = "x"\n[region]\npolygon_m = [[0, 0], [10, 10]]\n',
        "region.polygon_m",
        "at least 3 vertices",
    ),
    "polygon vertex with three numbers": (
        'name = "x"\n[region]\npolygon_m = [[0, 0, 0], [10, 0], [0, 10]]\n',
        "region.polygon_m.0",
        "should have at most 2 items, got 3",
    ),
    "z_min below the ground": (
        'name = "x"\n[region]\nground_alt_m = 250\n',
        "soaring.z_min_m",
        "above region.ground_alt_m",
    ),
    "camera angle out of range": (
        'name = "x"\n[aircraft]\ncamera_fov_deg = 180\n',
        "aircraft.camera_fov_deg",
        "less than 180",
    ),
    "reserve fraction out of range": (
        'name = "x"\n[soaring]\nreserve_frac = 1.5\n',
        "soaring.reserve_frac",
        "less than 1",
    ),
    "not-a-number": ('name = "x"\nduration_h = nan\n', "duration_h", "finite number"),
    "section that is not a table": ('name = "x"\nwind = 3\n', "wind", "should be a table"),
    "missing name": ("seed = 3\n", "name", "missing key"),
    "no-fly zone with two vertices": (
        'name = "x"\n[[no_fly]]\npolygon_m = [[0, 0], [1, 1]]\n',
        "no_fly.0.polygon_m",
        "at least 3 vertices",
    ),
    "no-fly zone outside the region": (
        'name = "x"\n[[no_fly]]\npolygon_m = [[7000, 0], [8000, 0], [8000, 900]]\n',
        "no_fly.0.polygon_m",
        "outside the region",
    ),
    "a default start inside a no-fly zone": (
        'name = "x"\n[[no_fly]]\npolygon_m = [[600, 100], [900, 100], [900, 300]]\n',
        "no_fly.0.polygon_m",
        "within r_safe_m of no-fly zone 0",
    ),
    "fault on a glider that does not exist": (
        'name = "x"\n[[faults]]\nglider = 5\nat_s = 60\n',
        "faults.0.glider",
        "does not exist",
    ),
    "fault of an unknown kind": (
        'name = "x"\n[[faults]]\nglider = 1\nat_s = 60\nkind = "fire"\n',
        "faults.0.kind",
        "lost",
    ),
    "fault after the end": (
        'name = "x"\nduration_h = 1\n[[faults]]\nglider = 1\nat_s = 4000\n',
        "faults.0.at_s",
        "after the mission's end",
    ),
}


@pytest.mark.parametrize("case", list(BAD_CASES), ids=list(BAD_CASES))
def test_bad_scenario_names_the_key(case, tmp_path):
    text, key, fragment = BAD_CASES[case]
    err = load_error(tmp_path, text)
    assert err.key == key, str(err)
    assert fragment in err.detail, str(err)
    assert str(err).startswith(f"{tmp_path / 's.toml'}: {key}: ")


def test_missing_file(tmp_path):
    path = tmp_path / "nope.toml"
    with pytest.raises(InputError) as info:
        load_scenario(path)
    assert info.value.key is None
    assert str(info.value) == f"{path}: scenario file not found"


def test_folder_instead_of_file(tmp_path):
    with pytest.raises(InputError, match="is a folder"):
        load_scenario(tmp_path)


@pytest.mark.parametrize(
    "text",
    ['name = "x"\nseed = \n', 'name = "x"\n[soaring\nz_m = 1\n', 'name = "x"\nname = "y"\n'],
)
def test_malformed_toml_gives_its_line(text, tmp_path):
    err = load_error(tmp_path, text)
    assert err.key is None
    assert err.detail.startswith("malformed TOML: ")
    assert "line 2" in err.detail


def test_several_errors_are_counted_on_one_line(tmp_path):
    err = load_error(tmp_path, 'name = "x"\nseed = "a"\nduration_h = "b"\n')
    assert err.key == "seed"
    assert err.detail.endswith("(and 1 more error)")


# --------------------------------------------------------------------------------------------
# Overrides
# --------------------------------------------------------------------------------------------


def test_overrides_apply_and_revalidate():
    s = load_scenario(SCENARIOS / "quick.toml")
    t = scenario_with(s, gliders=3, strategy="semi-cooperative", seed=7, duration_h=0.5)
    assert (t.gliders.count, t.strategy, t.seed, t.duration_h) == (3, "semi-cooperative", 7, 0.5)
    assert t.region == s.region
    assert scenario_with(s) == s


@pytest.mark.parametrize(
    ("overrides", "key"),
    [
        ({"gliders": -1}, "gliders.count"),
        ({"gliders": 0}, "gliders.count"),
        ({"strategy": "greedy"}, "strategy"),
        ({"seed": -3}, "seed"),
        ({"duration_h": 0.0}, "duration_h"),
    ],
)
def test_bad_overrides_are_rejected(overrides, key):
    s = load_scenario(SCENARIOS / "quick.toml")
    with pytest.raises(InputError) as info:
        scenario_with(s, **overrides)
    assert info.value.key == key
    assert info.value.path == "command line"
    assert "\n" not in str(info.value)


def test_count_override_needs_enough_listed_starts():
    s = load_scenario(SCENARIOS / "one_thermal.toml")
    with pytest.raises(InputError) as info:
        scenario_with(s, gliders=2)
    assert info.value.key == "gliders.start"


def test_aircraft_override_and_resolution(tmp_path, airframe_copy, monkeypatch):
    s = load_scenario(SCENARIOS / "quick.toml")
    bundled = bundled_aircraft_dir() / "phoenix2400"
    assert resolve_aircraft_folder(s, None) == bundled
    # A folder beside the scenario file wins over the bundled airframe of that name.
    copy = airframe_copy("phoenix2400")  # tmp_path/aircraft/phoenix2400
    scen = write(tmp_path, 'name = "x"\n[aircraft]\nfolder = "aircraft/phoenix2400"\n')
    assert resolve_aircraft_folder(load_scenario(scen), scen) == copy
    # An override given relative to the current directory is stored absolute.
    monkeypatch.chdir(tmp_path)
    t = scenario_with(s, aircraft="aircraft/phoenix2400")
    assert Path(t.aircraft.folder) == copy.resolve()
    assert resolve_aircraft_folder(t, SCENARIOS / "quick.toml") == copy.resolve()
    # A bundled name stays a name.
    assert scenario_with(s, aircraft="phoenix2400").aircraft.folder == "phoenix2400"


@pytest.mark.parametrize("folder", ["no_such_airframe", "/no/such/airframe"])
def test_unknown_aircraft_folder(folder, tmp_path):
    scen = write(tmp_path, f'name = "x"\n[aircraft]\nfolder = "{folder}"\n')
    with pytest.raises(InputError) as info:
        resolve_aircraft_folder(load_scenario(scen), scen)
    assert info.value.key == "aircraft.folder"
    assert info.value.path == str(scen)
    assert "\n" not in str(info.value)


def test_round_trip_of_a_scenario_with_everything(tmp_path):
    s = Scenario.model_validate(
        {
            "name": "full",
            "description": 'quotes " and\nnewlines',
            "seed": 0,
            "duration_h": 1 / 3,
            "strategy": "oracle",
            "region": {"polygon_m": [[0, 0], [3000, 0], [1500, 2500]], "ground_alt_m": 10},
            "aircraft": {"folder": "/abs/folder", "battery_wh": 40.5, "camera_fov_deg": 75},
            "gliders": {
                "count": 2,
                "start": [{"x_m": 1500, "y_m": 300, "alt_m": 600}, {"x_m": 1400, "y_m": 500}],
            },
            "thermals": {
                "min_separation_m": 250,
                "fixed": [
                    {"x_m": 1500, "y_m": 900, "radius_m": 80, "core_mps": 2.5, "mature": True},
                    {"x_m": 9, "y_m": 9, "radius_m": 50, "core_mps": 1, "life_s": 50, "birth_s": 6},
                ],
            },
            "targets": {"fixed": [{"x_m": 10, "y_m": 20, "life_s": 90.0}]},
            "wind": {"east_mps": 2.5, "north_mps": -1},
            "output": {"progress": False, "map_snapshot_s": 30},
        }
    )
    text = dump_scenario(s)
    assert load_scenario(write(tmp_path, text)) == s
    assert math.isclose(s.duration_s, 1200.0)
