"""Issue #6 in a whole mission: five gliders crossing each other's lanes around four no-fly
zones for 30 min (scenarios/no_fly.toml). Checked at the guidance rate (10 Hz) by the
mission itself: no glider inside a zone, no two gliders closer than R_safe in 3-D."""

from __future__ import annotations

from pathlib import Path

import pytest
from shapely.geometry import Point

from skysurf.config.loader import load_scenario
from skysurf.sim.mission import Mission

SCENARIO = Path(__file__).resolve().parents[2] / "scenarios" / "no_fly.toml"


@pytest.fixture(scope="module")
def flown():
    m = Mission(load_scenario(SCENARIO))
    return m, m.run()


def test_no_glider_enters_a_zone_and_none_comes_within_r_safe(flown):
    m, r = flown
    c = r.summary.constraints
    r_safe = m.scenario.soaring.r_safe_m
    assert c.no_fly_glider_s == 0.0
    assert c.separation_violations == 0
    assert c.min_separation_m >= r_safe
    ev = r.frames["events"]
    assert not ev.kind.isin(["no_fly", "separation"]).any()
    # the 1 Hz telemetry agrees with the 10 Hz monitor
    tel = r.frames["telemetry"]
    for zone in m.scenario.no_fly:
        poly = zone.polygon
        assert not any(poly.contains(Point(x, y)) for x, y in zip(tel.x_m, tel.y_m, strict=True))


def test_the_test_is_not_vacuous(flown):
    """The gliders really met each other and the zones: HwH was called many times, planned
    routes around zones and evaded, and gliders passed within a few R_safe of each other."""
    m, r = flown
    assert all(gr.status == "ok" or gr.status == "battery_reserve" for gr in m.runs)
    assert sum(gr.pilot.hwh_calls for gr in m.runs) > 1000
    assert r.summary.constraints.min_separation_m < 3.0 * m.scenario.soaring.r_safe_m
    tel = r.frames["telemetry"]
    near_zone = min(
        zone.polygon.exterior.distance(Point(x, y))
        for zone in m.scenario.no_fly
        for x, y in zip(tel.x_m[::10], tel.y_m[::10], strict=True)
    )
    assert near_zone < 150.0
