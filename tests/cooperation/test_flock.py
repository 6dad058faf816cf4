"""The flock strategy's rules, each on its own: lanes, go / no-go, search speed, and the lift
map's status reports and own-entry hold-off."""

from __future__ import annotations

import itertools
import math

import pytest

from skysurf.cooperation.flock import FlockStrategy, SearchSpeed, formation_lanes
from skysurf.cooperation.strategies import (
    STRATEGIES,
    LiftCandidate,
    LiftContext,
    SpeedContext,
    check_strategy,
)
from skysurf.guidance.polar_model import PolarModel
from skysurf.interfaces.states import SoarState
from skysurf.interfaces.thresholds import Thresholds
from skysurf.maps.lift import LiftMap

POLAR = PolarModel((7.0, 8.0, 10.0, 12.0, 16.0), (0.48, 0.50, 0.68, 1.05, 2.1), 6.8)
TH = Thresholds()


def test_every_flock_variant_is_registered_and_conforms():
    for name in ("flock", "flock-maccready", "flock-slowest"):
        check_strategy(STRATEGIES[name])
    assert STRATEGIES["flock"].campaign and not STRATEGIES["flock-slowest"].campaign
    assert STRATEGIES["flock"].search_speed is SearchSpeed.BEST_GLIDE


@pytest.mark.parametrize("n", [1, 2, 4, 6])
def test_lanes_are_adjacent_swaths_that_never_cross(n):
    bounds, swath = (0.0, 0.0, 6000.0, 6000.0), 231.0
    lanes = [formation_lanes(bounds, swath, k, n) for k in range(n)]
    assert len({len(lane) for lane in lanes}) == 1  # same shape for every glider
    for lane in lanes:
        assert all(0.0 <= x <= 6000.0 and 0.0 <= y <= 6000.0 for x, y in lane)
    for a, b in itertools.pairwise(lanes):
        for (xa, ya), (xb, yb) in zip(a, b, strict=True):
            assert ya == yb  # abreast: the same end of the lane at the same waypoint
            assert 0.0 <= xb - xa <= swath + 1e-9  # one swath apart, in rank order
    # the first pass of the formation covers its width: ranks at (k + 1/2) swaths
    assert [lane[0][0] for lane in lanes] == pytest.approx([(k + 0.5) * swath for k in range(n)])
    xs = sorted({x for x, _ in lanes[0]})
    assert xs[0] < 1000.0 and xs[-1] > 5000.0  # the sweep spans the region


def test_go_no_go_weighs_remaining_life_against_the_trip():
    flock = STRATEGIES["flock"]
    ctx = LiftContext(0.0, 350.0, 10.0, TH)  # below Z: lift needed
    # 1 km at 10 m/s is 100 s; worth it only with min_climb_s (60 s) to spare
    assert flock.accepts_lift(LiftCandidate(0, 0, 75, 1000.0, 1.0, 170.0), ctx)
    assert not flock.accepts_lift(LiftCandidate(0, 0, 75, 1000.0, 1.0, 150.0), ctx)
    # weak lift: half of w_c_min when lift is needed, w_c_min above Z
    weak = LiftCandidate(0, 0, 75, 300.0, 0.3, 600.0)
    assert flock.accepts_lift(weak, ctx)
    assert not flock.accepts_lift(weak, LiftContext(0.0, 600.0, 10.0, TH))


def test_search_speeds_are_the_measured_alternatives():
    ctx = SpeedContext(SoarState.FOLLOW_COVERAGE, 600.0, 0.0, 0.5, TH, airspeed_min_mps=7.5)
    slowest = SearchSpeed.SLOWEST_SAFE
    slow = FlockStrategy("f1", "#000000", search_speed=slowest).search_airspeed_mps(POLAR, ctx)
    best = FlockStrategy("f2", "#000000")
    mc = FlockStrategy("f3", "#000000", search_speed=SearchSpeed.MACCREADY)
    assert slow == pytest.approx(max(7.5, POLAR.min_sink_speed_mps))
    assert best.search_airspeed_mps(POLAR, ctx) == pytest.approx(POLAR.best_glide_mps)
    assert mc.search_airspeed_mps(POLAR, ctx) == pytest.approx(POLAR.speed_to_fly_mps(0.5))
    # never below the airframe's airspeed_min_mps
    ctx_fast_min = SpeedContext(SoarState.FOLLOW_COVERAGE, 600.0, 0.0, 0.5, TH, 9.0)
    f4 = FlockStrategy("f4", "#000000", search_speed=slowest)
    assert f4.search_airspeed_mps(POLAR, ctx_fast_min) == 9.0
    # on the way to a lift: best glide whatever the search speed
    going = SpeedContext(SoarState.GO_TO_MAPPED_LIFT, 600.0, 0.0, 0.5, TH, 7.5)
    f5 = FlockStrategy("f5", "#000000", search_speed=slowest)
    assert f5.search_airspeed_mps(POLAR, going) == pytest.approx(POLAR.best_glide_mps)


def test_status_reports_keep_a_lift_alive_or_drop_it():
    lm = LiftMap(c_max_s=600.0, status_life_s=150.0)
    fid = lm.add(100.0, 100.0, 1.0, 75.0, 0.0, source="2")
    f = lm.get(fid)
    assert lm.remaining_s(f, 500.0) == pytest.approx(100.0)  # the paper's decay
    assert lm.apply_status(120.0, 90.0, 1.8, True, 500.0, sender="2") == fid
    f = lm.get(fid)
    assert f.strength_mps == 1.8 and f.last_status_s == 500.0
    assert lm.remaining_s(f, 600.0) == pytest.approx(50.0)  # 500 + 150 - 600, not 0
    assert lm.weight(f, 640.0) > 0.0 and lm.decay(640.0) == ()
    assert lm.apply_status(100.0, 100.0, 0.0, False, 641.0, sender="3") == fid
    assert lm.get(fid) is None
    assert lm.apply_status(100.0, 100.0, 0.0, False, 642.0) is None  # gone of nothing mapped
    # without status reports (the paper's map) a report changes nothing of the decay
    paper = LiftMap(c_max_s=600.0)
    pid = paper.add(0.0, 0.0, 1.0, 75.0, 0.0)
    assert math.isclose(paper.weight(paper.get(pid), 300.0), 0.5)


def test_the_hold_off_counts_own_entries_only_when_asked():
    lm = LiftMap(c_max_s=600.0)
    fid = lm.add(0.0, 0.0, 1.0, 75.0, 100.0, source="2", last_entered_s=100.0)
    # another glider entered it at 100 s: the paper's map holds it off for delta_l
    assert lm.candidates(0.0, 300.0, 110.0, 1500.0, 120.0) == []
    assert [h[0].id for h in lm.candidates(0.0, 300.0, 110.0, 1500.0, 120.0, own_entries_only=True)]
    lm.mark_entered(fid, 110.0)  # now this glider entered it
    assert lm.candidates(0.0, 300.0, 150.0, 1500.0, 120.0, own_entries_only=True) == []


def test_the_flock_stacks_in_height_only():
    """No level sharing: a circler at this height takes the level wherever it is round the
    thermal (a rule that shared levels 60-80 m apart broke R_safe twice)."""
    from skysurf.agent.traffic import StackingRules, crowded, must_yield
    from skysurf.interfaces.traffic import Track

    rules = StackingRules()
    circler = Track(0.0, 0.0, 500.0, 0.0, 10.0, glider_id=2, circling=True, circling_since_s=0.0)
    across = (90.0, 0.0, 505.0)  # the other side of the circle, same level: 90 m in 3-D
    assert crowded(1, across, [circler], rules) is circler
    assert must_yield(1, across, 10.0, [circler], rules) is circler
    assert crowded(1, (90.0, 0.0, 560.0), [circler], rules) is None  # stacked above: room
    assert not hasattr(STRATEGIES["flock"].lift_rules, "join_level_m")


def _going_to_a_taken_lift(circler_dz_m: float, circler_climb_mps: float, wait_s=90.0):
    """A MappedLift on its way to a lift 200 m off, circled by glider 2 ``dz`` above."""
    from dataclasses import replace

    from skysurf.agent.lift_source import MappedLift
    from skysurf.agent.traffic import StackingRules
    from skysurf.interfaces.state import SensedState
    from skysurf.interfaces.traffic import Track

    flock = STRATEGIES["flock"]
    strategy = replace(flock, lift_rules=replace(flock.lift_rules, wait_for_room_s=wait_s))
    lm = LiftMap(c_max_s=600.0)
    fid = lm.add(200.0, 0.0, 1.5, 75.0, 0.0, source="2")
    circler = Track(200.0, 0.0, 400.0 + circler_dz_m, 0.0, 9.0, circler_climb_mps, 0.5, 2)
    circler = circler._replace(circling=True, circling_since_s=0.0)
    rules = StackingRules()

    def taken(x, y, alt, lead):
        near = math.hypot(x - circler.x_m, y - circler.y_m) < rules.same_thermal_m
        return circler if near and abs(circler.z_m - alt) < 50.0 else None

    src = MappedLift(strategy, lm, TH, POLAR, lambda *a: False, taken, rules)
    return src, fid, lambda t: SensedState(t, 0.0, 0.0, 400.0, 9.0, *([0.0] * 15), 1.0)


def test_a_glider_holds_clear_of_a_taken_lift_while_the_band_clears_in_time():
    src, fid, at = _going_to_a_taken_lift(circler_dz_m=10.0, circler_climb_mps=1.5)
    fix = src.find(at(10.0), True, fid)  # 40 m to clear at 2 m/s: 20 s, within 90 s
    assert fix is not None and fix.hold_radius_m == 180.0 and not fix.arrived
    assert src.find(at(90.0), True, fid).hold_radius_m == 180.0  # held since 10 s
    assert src.find(at(101.0), True, fid) is None  # 91 s: the time is up, the lift taken
    assert src.taken_by == 2


def test_a_glider_gives_up_a_taken_lift_whose_band_will_not_clear_in_time():
    # the circler 20 m below and sinking: 70 m to open at this glider's 0.5 m/s sink
    src, fid, at = _going_to_a_taken_lift(circler_dz_m=-20.0, circler_climb_mps=-0.5)
    assert src.find(at(10.0), True, fid) is None and src.taken_by == 2
    # the paper's rule (no wait) gives up a lift that would clear soon too
    src, fid, at = _going_to_a_taken_lift(10.0, 1.5, wait_s=None)
    assert src.find(at(10.0), True, fid) is None
