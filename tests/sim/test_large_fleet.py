"""A fleet of 48 over scenarios/large.toml: the manager divides the RoI into 48 balanced
sub-areas and elects one leader; the flock's formation is 48 lanes wide; every glider flies."""

from __future__ import annotations

import pytest
from shapely.geometry import Polygon

from skysurf.config.loader import bundled_scenarios_dir, load_scenario, scenario_with
from skysurf.cooperation.areas import assign_areas, divide_area
from skysurf.sim.mission import Mission

LARGE = bundled_scenarios_dir() / "large.toml"


@pytest.mark.unit
def test_large_scenario_is_48_gliders_at_the_paper_densities():
    sc = load_scenario(LARGE)
    paper = load_scenario(bundled_scenarios_dir() / "paper.toml")
    assert sc.gliders.count == 48
    assert Polygon(sc.region.polygon_m).area == pytest.approx(400e6)
    assert sc.thermals.rate_per_km2_h == paper.thermals.rate_per_km2_h
    assert sc.targets.rate_per_km2_h == paper.targets.rate_per_km2_h


@pytest.mark.unit
def test_48_balanced_sub_areas_one_per_glider():
    roi = Polygon(load_scenario(LARGE).region.polygon_m)
    areas = divide_area(roi, 48)
    assert len(areas) == 48
    sizes = [a.area for a in areas]
    assert max(sizes) == pytest.approx(min(sizes), rel=1e-9)
    assert sum(sizes) == pytest.approx(roi.area, rel=1e-9)
    starts = [((i + 0.5) * 20000.0 / 48, 200.0) for i in range(48)]
    assert sorted(assign_areas(areas, starts)) == list(range(48))


@pytest.mark.parametrize("strategy", ["proposed-rho1", "flock"])
def test_48_gliders_fly(strategy):
    sc = scenario_with(load_scenario(LARGE), strategy=strategy, duration_h=10.0 / 3600.0)
    r = Mission(sc, LARGE).run()
    s = r.summary
    assert s.status == "ok" and s.n_gliders == 48
    assert all(g.status == "ok" for g in s.gliders)
    ev = r.frames["events"]
    if strategy == "proposed-rho1":
        assigned = ev[ev.kind == "assignment"]
        assert sorted(assigned.glider_id) == list(range(1, 49))
        areas = {reason.split("area ")[1].split(",")[0] for reason in assigned.reason}
        assert len(areas) == 48  # each glider its own sub-area
        assert (ev.kind == "leader").sum() == 1
