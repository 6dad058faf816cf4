"""The thermal-stacking rules on hand-built traffic, and the clearance rule they feed."""

from __future__ import annotations

import math

import numpy as np
import pytest
from shapely.geometry import box

from skysurf.agent.pilot import Pilot, PilotConfig
from skysurf.agent.rules import Situation, Thresholds, next_state
from skysurf.agent.states import SoarState
from skysurf.agent.traffic import StackingRules, crowded, must_yield
from skysurf.guidance.polar_model import PolarModel
from skysurf.interfaces.state import SensedState
from skysurf.interfaces.traffic import Track

RULES = StackingRules(r_safe_m=30.0)


def _report(gid, x, y, z, circling=True, since=100.0):
    return Track(x, y, z, 0.0, 9.0, 1.0, 0.5, gid, 200.0, circling, since)


@pytest.mark.parametrize(
    ("dx", "dz", "circling", "expected"),
    [
        (0.0, 0.0, True, True),  # same place, same height
        (100.0, 49.0, True, True),  # same thermal, inside the 50 m entry band
        (100.0, 51.0, True, False),  # room to stack above
        (100.0, -51.0, True, False),  # ... or below
        (160.0, 0.0, True, False),  # another thermal
        (0.0, 0.0, False, True),  # a glider passing right here: no circle next to it
        (130.0, 0.0, False, False),  # ... but one passing 130 m away is HwH's business
        (100.0, 0.0, False, True),
    ],
)
def test_crowded(dx, dz, circling, expected):
    others = [_report(2, 1000.0 + dx, 1000.0, 500.0 + dz, circling)]
    assert (crowded(1, (1000.0, 1000.0, 500.0), others, RULES) is not None) is expected


def test_own_report_is_never_traffic():
    assert crowded(1, (0.0, 0.0, 500.0), [_report(1, 0.0, 0.0, 500.0)], RULES) is None


@pytest.mark.parametrize(
    ("own_since", "other_since", "own_id", "dz", "yields"),
    [
        (150.0, 100.0, 1, 35.0, True),  # the later one leaves
        (50.0, 100.0, 1, 35.0, False),  # the earlier one stays
        (100.0, 100.0, 3, 35.0, True),  # a tie: the higher id leaves
        (100.0, 100.0, 1, 35.0, False),
        (150.0, 100.0, 1, 41.0, False),  # vertical gap beyond R_safe + 10 m
    ],
)
def test_must_yield(own_since, other_since, own_id, dz, yields):
    other_id = 2
    others = [_report(other_id, 1020.0, 1000.0, 500.0 + dz, since=other_since)]
    got = must_yield(own_id, (1000.0, 1000.0, 500.0), own_since, others, RULES)
    assert (got is not None) is yields


def _sit(state, **kw):
    base = dict(
        state=state,
        time_in_state_s=20.0,
        alt_m=500.0,
        battery_remaining_frac=0.9,
        inside_roi=True,
        well_inside_roi=True,
    )
    base.update(kw)
    return Situation(**base)


def test_lift_is_not_entered_when_crowded_or_near_a_zone():
    th = Thresholds()
    nav = SoarState.FOLLOW_COVERAGE
    assert next_state(_sit(nav, lift_onset=True), th, nav)[0] is SoarState.FIRST_TURN
    assert next_state(_sit(nav, lift_onset=True, crowded=True), th, nav) is None
    assert next_state(_sit(nav, lift_onset=True, zone_near=True), th, nav) is None


@pytest.mark.parametrize("state", [SoarState.FIRST_TURN, SoarState.EXPLOIT, SoarState.CHASE_LIFT])
def test_a_circling_glider_that_must_yield_resumes_navigation(state):
    th = Thresholds()
    d = next_state(_sit(state, must_yield=True, alt_m=350.0), th, SoarState.EXPLORE)
    assert d is not None and d[0] is SoarState.EXPLORE and "stack" in d[1]
    d = next_state(_sit(state, zone_near=True, alt_m=350.0), th, SoarState.EXPLORE)
    assert d is not None and "no-fly" in d[1]


def test_the_floor_still_wins_over_clearance():
    th = Thresholds()
    d = next_state(_sit(SoarState.EXPLOIT, must_yield=True, alt_m=150.0), th, SoarState.EXPLORE)
    assert d[0] is SoarState.ENGINE
    assert math.isfinite(th.z_min_m)


def test_an_evading_powered_climb_pauses_under_anyone_just_above_and_level_with_a_lower_id():
    from skysurf.agent.separation import motor_pause

    own = (0.0, 0.0, 300.0)
    above = Track(80.0, 0.0, 320.0, 0.0, 9.0)  # 20 m above, 80 m away
    below = Track(80.0, 0.0, 280.0, 0.0, 9.0)
    level = Track(80.0, 0.0, 301.0, 0.0, 9.0)
    far_above = Track(400.0, 0.0, 320.0, 0.0, 9.0)
    high_above = Track(80.0, 0.0, 360.0, 0.0, 9.0)  # 60 m above: beyond the band
    assert motor_pause(own, [above], [], 40.0)  # any id: climbing into it
    assert not motor_pause(own, [below], [], 40.0)  # below: climb away from it
    assert not motor_pause(own, [below], [below], 40.0)  # a lower id below, too
    assert motor_pause(own, [level], [level], 40.0)  # level with a lower id: give way
    assert not motor_pause(own, [level], [], 40.0)  # level with a higher id: it gives way
    assert not motor_pause(own, [far_above, high_above], [far_above, high_above], 40.0)
    assert not motor_pause(own, [], [], 40.0)


@pytest.mark.parametrize("dz_m", [-45.0, -20.0, -2.0, -1.0, 0.0, 0.5, 1.9, 2.5, 20.0, 45.0])
def test_of_two_powered_gliders_in_the_band_exactly_one_pauses(dz_m):
    """Glider 3 at 300 m, glider 4 dz above it, 50 m apart: one and only one pauses (both
    pausing sank both on while they dodged each other, zero-knowledge seed 12)."""
    from skysurf.agent.separation import motor_pause

    g3 = Track(0.0, 0.0, 300.0, 0.0, 9.0)
    g4 = Track(50.0, 0.0, 300.0 + dz_m, 0.0, 9.0)
    p3 = motor_pause(g3[:3], [g4], [], 50.0)
    p4 = motor_pause(g4[:3], [g3], [g3], 50.0)
    assert p3 != p4
    assert p3 == (dz_m > 2.0)  # the lower id pauses only under the other, not level with it


@pytest.mark.parametrize(
    ("state", "crowded_expected"),
    [
        (SoarState.FOLLOW_COVERAGE, True),
        (SoarState.SEARCHING_ORBIT, True),  # a first turn out of it starts a circle too
        (SoarState.EXPLOIT, False),  # already circling here: the yield rule's business
    ],
)
def test_a_glider_passing_by_keeps_a_circle_from_starting_from_any_state(state, crowded_expected):
    """A searching orbit broadcasts "circling" but a first turn out of it starts a circle at
    the lift met: it is refused next to a glider passing by in the band, as it is from
    navigation (paper.toml's flock, 6 gliders, seed 1: a first turn out of a searching orbit
    84 m from a passing glider came within 15.7 m of it)."""
    polar = PolarModel((7.0, 8.0, 10.0, 12.0), (0.48, 0.50, 0.68, 1.05), 6.8)
    p = Pilot(1, PilotConfig(), polar, box(0, 0, 2000, 2000), np.random.default_rng(0))
    p.state = state
    p.receive_traffic([_report(2, 1070.0, 1050.0, 510.0, circling=False)])  # 86 m, 10 m up
    s = SensedState(10.0, 1000.0, 1000.0, 500.0, 9.0, 0.0, 9.0, -0.5, *([0.0] * 11), 0.0, 0.9)
    assert p._situation(s).crowded is crowded_expected
