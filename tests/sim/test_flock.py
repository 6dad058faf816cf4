"""The flock strategy in closed loop with the real airframe: sharing a thermal stacked at
R_safe, and dropping one that dies on the way when its "gone" report arrives."""

from __future__ import annotations

import numpy as np

from skysurf.config.loader import bundled_scenarios_dir, load_scenario, parse_scenario
from skysurf.sim.mission import Mission

SCEN = bundled_scenarios_dir()


def _two_gliders(thermal: dict, second: dict, duration_h: float):
    data = load_scenario(SCEN / "one_thermal.toml").model_dump()
    data["region"]["polygon_m"] = [[0.0, 0.0], [3000.0, 0.0], [3000.0, 3000.0], [0.0, 3000.0]]
    data["gliders"]["count"] = 2
    data["gliders"]["start"] = [
        {"x_m": 1500.0, "y_m": 1500.0, "alt_m": 450.0, "heading_deg": 0.0},
        second,
    ]
    data["thermals"]["fixed"] = [{"x_m": 1500.0, "y_m": 1560.0, "radius_m": 90.0, **thermal}]
    data["strategy"] = "flock"
    data["duration_h"] = duration_h
    return Mission(parse_scenario(data, "flock-two"))


def _states(ev, gid):
    return ev[(ev.kind == "state") & (ev.glider_id == gid)]


def _distance_3d_m(tel) -> np.ndarray:
    xyz = tel.pivot_table(index="t_s", columns="glider_id", values=["x_m", "y_m", "alt_m"])
    return np.sqrt(sum((xyz[k][1] - xyz[k][2]) ** 2 for k in ("x_m", "y_m", "alt_m")))


def test_a_second_glider_low_and_1_km_away_joins_the_climb_stacked_at_r_safe():
    """Glider 1 starts over a strong mature thermal; glider 2, 1 km away and low (300 m,
    below Z), hears of it, flies there, keeps R_safe from glider 1 and climbs."""
    m = _two_gliders(
        {"core_mps": 3.5, "mature": True},
        {"x_m": 2500.0, "y_m": 1560.0, "alt_m": 300.0, "heading_deg": 270.0},
        0.15,
    )
    r = m.run()
    ev, tel = r.frames["events"], r.frames["telemetry"]
    s2 = _states(ev, 2)
    went = s2[s2.to_state == "go_to_mapped_lift"]
    assert not went.empty, "glider 2 should head for the thermal glider 1 shared"
    climbs = s2[(s2.to_state == "exploit") & (s2.t_s > went.t_s.min())]
    assert not climbs.empty, "glider 2 should climb in the shared thermal"
    g2 = tel[(tel.glider_id == 2) & (tel.t_s >= climbs.t_s.min())]
    assert g2.alt_m.max() - g2.alt_m.iloc[0] > 100.0  # a real climb, not a circle in sink
    near = tel[tel.glider_id == 2]
    near = near[np.hypot(near.x_m - 1500.0, near.y_m - 1560.0) < 150.0]
    assert not near.empty, "glider 2 should reach the thermal"
    c = r.summary.constraints
    assert c.separation_violations == 0 and c.min_separation_m >= 30.0
    assert _distance_3d_m(tel).min() >= 30.0
    assert r.summary.glider(2).thermal_gain_m > 100.0


def test_a_thermal_that_dies_on_the_way_is_dropped_when_its_gone_report_arrives():
    """Glider 1 meets a short-lived thermal (200 s: mature from 60 s, decaying from 160 s)
    on its lane and climbs; glider 2, about 1.1 km away and low, sets off when it hears of
    it; when the thermal decays glider 1 reports it gone and glider 2 turns back before it
    arrives (it would have arrived after the thermal died)."""
    data = load_scenario(SCEN / "one_thermal.toml").model_dump()
    data["region"]["polygon_m"] = [[0.0, 0.0], [3000.0, 0.0], [3000.0, 3000.0], [0.0, 3000.0]]
    data["gliders"]["count"] = 2
    data["gliders"]["start"] = [
        {"x_m": 115.0, "y_m": 100.0, "alt_m": 450.0, "heading_deg": 0.0},
        {"x_m": 1565.0, "y_m": 1800.0, "alt_m": 330.0, "heading_deg": 270.0},
    ]
    data["thermals"]["fixed"] = [
        {"x_m": 115.0, "y_m": 760.0, "radius_m": 90.0, "core_mps": 4.0, "life_s": 200.0}
    ]
    data.update(strategy="flock", duration_h=0.07)
    r = Mission(parse_scenario(data, "flock-gone")).run()
    ev, tel = r.frames["events"], r.frames["telemetry"]
    s1, s2 = _states(ev, 1), _states(ev, 2)
    went = s2[s2.to_state == "go_to_mapped_lift"]
    assert not went.empty, "glider 2 should set off for the shared thermal"
    dropped = s2[
        (s2.from_state == "go_to_mapped_lift") & s2.reason.str.contains("reported gone by glider 1")
    ]
    assert not dropped.empty, s2[["t_s", "from_state", "to_state", "reason"]].to_string()
    t_drop = dropped.t_s.min()
    left = s1[(s1.from_state == "exploit") & (s1.t_s <= t_drop)]
    assert not left.empty and t_drop - left.t_s.max() <= 2.0  # heard at the next tick
    at = tel[(tel.glider_id == 2) & (tel.t_s == t_drop)].iloc[0]
    assert np.hypot(at.x_m - 115.0, at.y_m - 760.0) > 150.0  # well before arriving
    later = s2[s2.t_s > t_drop]
    assert later[later.to_state.isin(["go_to_mapped_lift", "searching_orbit"])].empty
