"""The transition rules of the soaring state machine, as pure functions of a `Situation`.

Each rule returns (next state, reason) or None. `next_state` applies them in priority
order: battery reserve, RoI safety, the altitude floor, then the soaring and navigation
rules of Alg. 1. Keeping them pure makes every rule testable on its own.
"""

from __future__ import annotations

from dataclasses import dataclass

from skysurf.agent.states import CIRCLING, NAVIGATION, SOARING, SoarState
from skysurf.interfaces.thresholds import Thresholds

Decision = tuple[SoarState, str] | None


@dataclass(frozen=True)
class Situation:
    """What the glider knows at a decision tick (its own state, sensing, maps)."""

    state: SoarState
    time_in_state_s: float
    alt_m: float
    battery_remaining_frac: float
    inside_roi: bool
    well_inside_roi: bool
    lift_onset: bool = False  # the vario detector just fired
    in_lift: bool = False  # the detector holds lift now (the level of which an onset is the edge)
    near_rejected_lift: bool = False
    orbit_complete: bool = False  # 360 deg of heading accumulated in the circling state
    w_c_mps: float | None = None  # climb estimate of the evaluation orbit (first_turn)
    climb_avg_mps: float = 0.0  # mean vertical speed over the weak-lift window
    climb_window_full: bool = False
    mapped_lift_dist_m: float | None = None  # nearest usable mapped lift (criteria 1, 2)
    mapped_lift_gain_m: float = 0.0  # expected altitude gain there: Z_max - arrival altitude
    at_mapped_lift: bool = False
    route_done: bool = False
    uses_maps: bool = True
    crowded: bool = False  # another glider circles here within the stacking band
    must_yield: bool = False  # circling with an earlier glider too close above or below
    zone_near: bool = False  # the circle would come within the margin of a no-fly zone
    motor_failed: bool = False  # the brain's verdict: its motor gave no climb (it stays so)


def lift_needed(s: Situation, th: Thresholds) -> bool:
    return s.alt_m <= th.z_m


def rule_battery(s: Situation, th: Thresholds) -> Decision:
    if s.state is not SoarState.MISSION_ENDED and s.battery_remaining_frac <= th.reserve_frac:
        return SoarState.MISSION_ENDED, (
            f"battery reserve reached ({100 * s.battery_remaining_frac:.0f} % left, "
            f"B_d {100 * th.reserve_frac:.0f} %)"
        )
    return None


def rule_safety(s: Situation, th: Thresholds, resume: SoarState) -> Decision:
    if s.state is SoarState.MAINTAIN_SAFETY:
        if s.well_inside_roi:
            return resume, "back inside the RoI"
        return None
    if not s.inside_roi and s.state is not SoarState.ENGINE:
        return SoarState.MAINTAIN_SAFETY, "left the RoI"
    return None


def rule_floor(s: Situation, th: Thresholds, resume: SoarState) -> Decision:
    """Engine from Z_min to Z with hysteresis (Alg. 1 lines for <engine>); a motor that gave
    no climb is failed: the glider leaves the engine and never starts it again."""
    if s.state is SoarState.ENGINE:
        if s.motor_failed:
            return resume, (
                f"motor failed: no climb on the motor ({s.climb_avg_mps:+.2f} m/s over "
                f"{th.weak_window_s:.0f} s)"
            )
        if s.alt_m >= th.z_m:
            return resume, f"reached Z ({th.z_m:.0f} m): motor off"
        return None
    if s.alt_m <= th.z_min_m and not s.motor_failed:
        climbing = s.state in SOARING and s.climb_window_full and s.climb_avg_mps > 0.2
        if not climbing:
            return SoarState.ENGINE, f"altitude {s.alt_m:.0f} m at Z_min ({th.z_min_m:.0f} m)"
    return None


def lift_met(s: Situation) -> bool:
    """An onset of the detector; in a searching orbit, lift held now as well: the orbit looks
    for lift at a mapped place, and a glider that is already in it there (it arrived in it,
    or its onset came while a passing glider held the first turn back) has met it."""
    return s.lift_onset or (s.state is SoarState.SEARCHING_ORBIT and s.in_lift)


def rule_lift_met(s: Situation, th: Thresholds) -> Decision:
    """eta_lift: unmapped lift met while navigating (or while searching for a mapped one)."""
    searching = s.state in NAVIGATION or s.state is SoarState.SEARCHING_ORBIT
    free = not (s.near_rejected_lift or s.crowded or s.zone_near)
    if searching and lift_met(s) and free and s.alt_m < th.z_max_m:
        return SoarState.FIRST_TURN, "lift met (vario above expected sink)"
    return None


def rule_clearance(s: Situation, th: Thresholds, resume: SoarState) -> Decision:
    """Leave a circle that another glider (stacking) or a no-fly zone leaves no room for."""
    if s.state not in CIRCLING:
        return None
    if s.must_yield:
        return resume, "lift rejected: no room to stack (R_safe to a glider circling here)"
    if s.zone_near:
        return resume, "lift rejected: circling too near a no-fly zone"
    return None


def rule_first_turn(s: Situation, th: Thresholds, resume: SoarState) -> Decision:
    if s.state is not SoarState.FIRST_TURN:
        return None
    if not s.orbit_complete and s.time_in_state_s < th.first_turn_timeout_s:
        return None
    w_c = s.w_c_mps if s.w_c_mps is not None else float("-inf")
    if s.alt_m >= th.z_max_m:
        return resume, f"lift rejected: at Z_max ({th.z_max_m:.0f} m)"
    if w_c >= th.w_c_min_mps:
        return SoarState.EXPLOIT, f"evaluation done: w_c {w_c:+.2f} m/s >= w_c_min"
    if lift_needed(s, th) and w_c > -0.3:
        return SoarState.CHASE_LIFT, f"weak lift w_c {w_c:+.2f} m/s but lift needed"
    return resume, f"lift rejected: w_c {w_c:+.2f} m/s < w_c_min {th.w_c_min_mps:.2f}"


def rule_exploit(s: Situation, th: Thresholds, resume: SoarState) -> Decision:
    if s.state is not SoarState.EXPLOIT:
        return None
    if s.alt_m >= th.z_max_m:
        return resume, f"reached Z_max ({th.z_max_m:.0f} m)"
    if s.climb_window_full and s.climb_avg_mps < 0.0:
        return resume, f"lift died (climb {s.climb_avg_mps:+.2f} m/s)"
    if s.climb_window_full and s.climb_avg_mps < th.w_c_min_mps:
        if lift_needed(s, th):
            return SoarState.CHASE_LIFT, f"lift weakened ({s.climb_avg_mps:+.2f} m/s), needed"
        return resume, f"lift weakened (climb {s.climb_avg_mps:+.2f} m/s < w_c_min)"
    return None


def rule_chase(s: Situation, th: Thresholds, resume: SoarState) -> Decision:
    if s.state is not SoarState.CHASE_LIFT:
        return None
    if s.alt_m > th.z_m:
        return resume, "lift no longer needed (above Z)"
    if s.climb_window_full and s.climb_avg_mps < -0.2:
        return resume, f"weak lift lost (climb {s.climb_avg_mps:+.2f} m/s)"
    if s.time_in_state_s >= th.chase_timeout_s:
        return resume, "chase_lift time limit"
    return None


def rule_mapped_lift(s: Situation, th: Thresholds) -> Decision:
    """go_to_mapped_lift (Alg. 1): a live mapped lift within Delta_map, not entered for delta_l,
    and either lift is needed (below Z) or it is worth the detour at any height: its expected
    altitude gain (Z_max less the arrival altitude) is at least mapped_lift_min_gain_m."""
    near = (
        s.uses_maps and s.mapped_lift_dist_m is not None and s.mapped_lift_dist_m <= th.delta_map_m
    )
    worth = lift_needed(s, th) or s.mapped_lift_gain_m >= th.mapped_lift_min_gain_m
    if s.state in (SoarState.FOLLOW_COVERAGE, SoarState.EXPLORE) and near and worth:
        why = "lift needed" if lift_needed(s, th) else f"{s.mapped_lift_gain_m:.0f} m to gain"
        return SoarState.GO_TO_MAPPED_LIFT, f"{why}; mapped lift {s.mapped_lift_dist_m:.0f} m away"
    if s.state is SoarState.GO_TO_MAPPED_LIFT:
        if s.at_mapped_lift:
            return SoarState.SEARCHING_ORBIT, "mapped lift not found at its position"
        if s.mapped_lift_dist_m is None:
            return None  # the pilot resumes navigation itself when the feature decays
    return None


def rule_searching(s: Situation, th: Thresholds, resume: SoarState) -> Decision:
    if s.state is SoarState.SEARCHING_ORBIT and s.orbit_complete:
        return resume, "searching orbit done: no lift"
    return None


def next_state(s: Situation, th: Thresholds, resume: SoarState) -> Decision:
    """The first rule that fires, in priority order; None keeps the state."""
    if s.state is SoarState.MISSION_ENDED:
        return None
    for rule in (rule_battery,):
        d = rule(s, th)
        if d:
            return d
    for rule in (rule_safety, rule_floor, rule_clearance):
        d = rule(s, th, resume)
        if d:
            return d
    if s.state is SoarState.MAINTAIN_SAFETY:
        return None
    for rule in (rule_lift_met, rule_mapped_lift):
        d = rule(s, th)
        if d:
            return d
    for rule in (rule_first_turn, rule_exploit, rule_chase, rule_searching):
        d = rule(s, th, resume)
        if d:
            return d
    return None
