"""Every transition rule of the soaring state machine, on hand-built situations."""

from __future__ import annotations

from dataclasses import replace

import pytest

from skysurf.agent.rules import Situation, Thresholds, next_state
from skysurf.agent.states import SoarState as S

TH = Thresholds()
BASE = Situation(
    state=S.FOLLOW_COVERAGE,
    time_in_state_s=10.0,
    alt_m=600.0,
    battery_remaining_frac=0.9,
    inside_roi=True,
    well_inside_roi=True,
)


def sit(**kw) -> Situation:
    return replace(BASE, **kw)


CASES = [
    # (situation, expected next state or None, words in the reason)
    (sit(battery_remaining_frac=0.19), S.MISSION_ENDED, "battery reserve"),
    (sit(state=S.EXPLOIT, battery_remaining_frac=0.2), S.MISSION_ENDED, "battery reserve"),
    (sit(state=S.MISSION_ENDED, battery_remaining_frac=0.1), None, ""),
    (sit(inside_roi=False, well_inside_roi=False), S.MAINTAIN_SAFETY, "left the RoI"),
    (sit(state=S.MAINTAIN_SAFETY, inside_roi=True, well_inside_roi=False), None, ""),
    (sit(state=S.MAINTAIN_SAFETY, well_inside_roi=True), S.FOLLOW_COVERAGE, "back inside"),
    (sit(state=S.MAINTAIN_SAFETY, lift_onset=True, well_inside_roi=False), None, ""),
    (sit(alt_m=199.0), S.ENGINE, "Z_min"),
    (sit(state=S.EXPLORE, alt_m=200.0), S.ENGINE, "Z_min"),
    (sit(state=S.ENGINE, alt_m=399.0), None, ""),
    (sit(state=S.ENGINE, alt_m=400.0), S.FOLLOW_COVERAGE, "motor off"),
    (sit(state=S.ENGINE, alt_m=300.0, lift_onset=True), None, ""),
    (sit(state=S.EXPLOIT, alt_m=190.0, climb_window_full=True, climb_avg_mps=1.0), None, ""),
    (
        sit(state=S.EXPLOIT, alt_m=190.0, climb_window_full=True, climb_avg_mps=0.0),
        S.ENGINE,
        "Z_min",
    ),
    (sit(lift_onset=True), S.FIRST_TURN, "lift met"),
    (sit(state=S.EXPLORE, lift_onset=True), S.FIRST_TURN, "lift met"),
    (sit(state=S.SEARCHING_ORBIT, lift_onset=True), S.FIRST_TURN, "lift met"),
    # a searching orbit flown in lift has met it without a new onset (it arrived in the lift,
    # or the onset came while a passing glider held the turn back); elsewhere only an onset
    (sit(state=S.SEARCHING_ORBIT, in_lift=True), S.FIRST_TURN, "lift met"),
    (sit(state=S.SEARCHING_ORBIT, in_lift=True, crowded=True), None, ""),
    (sit(in_lift=True), None, ""),
    (sit(state=S.EXPLORE, in_lift=True), None, ""),
    (sit(lift_onset=True, near_rejected_lift=True), None, ""),
    (sit(lift_onset=True, alt_m=1000.0), None, ""),
    (sit(state=S.FIRST_TURN, orbit_complete=False, time_in_state_s=20.0), None, ""),
    (sit(state=S.FIRST_TURN, orbit_complete=True, w_c_mps=1.2), S.EXPLOIT, "w_c +1.20"),
    (sit(state=S.FIRST_TURN, time_in_state_s=61.0, w_c_mps=0.8), S.EXPLOIT, "evaluation"),
    (sit(state=S.FIRST_TURN, orbit_complete=True, w_c_mps=0.2), S.FOLLOW_COVERAGE, "lift rejected"),
    (
        sit(state=S.FIRST_TURN, orbit_complete=True, w_c_mps=0.2, alt_m=350.0),
        S.CHASE_LIFT,
        "lift needed",
    ),
    (
        sit(state=S.FIRST_TURN, orbit_complete=True, w_c_mps=-1.0, alt_m=350.0),
        S.FOLLOW_COVERAGE,
        "lift rejected",
    ),
    (
        sit(state=S.FIRST_TURN, orbit_complete=True, w_c_mps=2.0, alt_m=1000.0),
        S.FOLLOW_COVERAGE,
        "Z_max",
    ),
    (sit(state=S.EXPLOIT, alt_m=1000.0), S.FOLLOW_COVERAGE, "reached Z_max"),
    (sit(state=S.EXPLOIT, climb_window_full=True, climb_avg_mps=1.0), None, ""),
    (
        sit(state=S.EXPLOIT, climb_window_full=True, climb_avg_mps=0.3),
        S.FOLLOW_COVERAGE,
        "lift weakened",
    ),
    (
        sit(state=S.EXPLOIT, climb_window_full=True, climb_avg_mps=0.3, alt_m=350.0),
        S.CHASE_LIFT,
        "weakened",
    ),
    (
        sit(state=S.EXPLOIT, climb_window_full=True, climb_avg_mps=-0.5),
        S.FOLLOW_COVERAGE,
        "lift died",
    ),
    (sit(state=S.EXPLOIT, climb_window_full=False, climb_avg_mps=-0.5), None, ""),
    (sit(state=S.CHASE_LIFT, alt_m=350.0, climb_window_full=True, climb_avg_mps=0.1), None, ""),
    (sit(state=S.CHASE_LIFT, alt_m=401.0), S.FOLLOW_COVERAGE, "no longer needed"),
    (
        sit(state=S.CHASE_LIFT, alt_m=350.0, climb_window_full=True, climb_avg_mps=-0.5),
        S.FOLLOW_COVERAGE,
        "lost",
    ),
    (sit(state=S.CHASE_LIFT, alt_m=350.0, time_in_state_s=181.0), S.FOLLOW_COVERAGE, "time limit"),
    (sit(alt_m=390.0, mapped_lift_dist_m=900.0), S.GO_TO_MAPPED_LIFT, "mapped lift 900 m"),
    (sit(alt_m=390.0, mapped_lift_dist_m=1600.0), None, ""),
    (sit(alt_m=500.0, mapped_lift_dist_m=900.0), None, ""),  # above Z, no gain given
    # above Z a mapped lift is flown to when its expected altitude gain is worth it (Alg. 1)
    (
        sit(alt_m=700.0, mapped_lift_dist_m=900.0, mapped_lift_gain_m=345.0),
        S.GO_TO_MAPPED_LIFT,
        "345 m to gain",
    ),
    (sit(alt_m=900.0, mapped_lift_dist_m=900.0, mapped_lift_gain_m=145.0), None, ""),
    (sit(alt_m=700.0, mapped_lift_dist_m=1600.0, mapped_lift_gain_m=380.0), None, ""),
    (
        sit(alt_m=700.0, mapped_lift_dist_m=900.0, mapped_lift_gain_m=345.0, uses_maps=False),
        None,
        "",
    ),
    (sit(alt_m=390.0, mapped_lift_dist_m=900.0, uses_maps=False), None, ""),
    (
        sit(state=S.GO_TO_MAPPED_LIFT, alt_m=390.0, mapped_lift_dist_m=40.0, at_mapped_lift=True),
        S.SEARCHING_ORBIT,
        "not found",
    ),
    (sit(state=S.GO_TO_MAPPED_LIFT, alt_m=390.0, mapped_lift_dist_m=400.0), None, ""),
    (sit(state=S.SEARCHING_ORBIT, orbit_complete=True), S.FOLLOW_COVERAGE, "no lift"),
    (sit(state=S.SEARCHING_ORBIT, orbit_complete=False), None, ""),
]


@pytest.mark.parametrize(("situation", "expected", "words"), CASES)
def test_transition_rule(situation, expected, words):
    d = next_state(situation, TH, resume=S.FOLLOW_COVERAGE)
    if expected is None:
        assert d is None
    else:
        assert d is not None
        assert d[0] is expected
        assert words in d[1]


def test_resume_state_is_the_one_given():
    d = next_state(sit(state=S.EXPLOIT, alt_m=1000.0), TH, resume=S.EXPLORE)
    assert d[0] is S.EXPLORE
