"""The lift source: which lift a glider heads for, from where its strategy says lift comes.

- `NoLift`: no candidates (the zero-knowledge baseline climbs only in lift it flies into);
- `MappedLift`: its lift map (its own finds, and with shared maps the others' too), weighed
  by the local decision of Sec. 4.2; with ``LiftRules.recurrence``, when the map offers
  nothing, a place where lift recurs and is due (`skysurf.maps.recurrence`);
- `TruthLift`: every live thermal, handed over by the sim (the oracle bound only).

Each candidate passes the strategy's go / no-go rule (`accepts_lift`) and must be free: a
lift that cannot be circled clear of the zones, or where another glider circles within the
stacking band, is no candidate (`blocked`). `find` answers with a `LiftFix` (or None).

With ``LiftRules.wait_for_room_s`` a glider that reaches a lift taken within the stacking
band holds clear of it (`LiftFix.hold_radius_m`) while the band is forecast to clear in
time (the circler climbing, this glider sinking), and then enters below the circler.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from skysurf.agent.rules import Thresholds
from skysurf.agent.traffic import StackingRules
from skysurf.cooperation.decision import Criterion
from skysurf.cooperation.strategies import LiftCandidate, LiftContext, LiftSource, Strategy
from skysurf.guidance.polar_model import PolarModel
from skysurf.guidance.waypoints import distance_m
from skysurf.interfaces.state import SensedState
from skysurf.interfaces.traffic import Track
from skysurf.maps.lift import LiftMap
from skysurf.maps.recurrence import RecurrenceLog

LIFT_CHOICES = 5  # the nearest mapped lifts the local decision weighs
LIFT_CRITERIA = (
    Criterion("distance_m", benefit=False),
    Criterion("expected_strength_mps", benefit=True),
    Criterion("map_confidence", benefit=True),
)

STACK_JUDGED_M = 300.0  # with stack_at_arrival: closer than this, a taken lift is dropped
LIFE_CRITERION = Criterion("life_margin_s", benefit=True)  # with LiftRules.remaining_life

# x, y, radius, altitude (at arrival), seconds until arrival
Blocked = Callable[[float, float, float, float, float], bool]
Taken = Callable[[float, float, float, float], "Track | None"]  # x, y, altitude, lead s


@dataclass(frozen=True)
class LiftFix:
    """The lift to head for: its distance, whether the glider is there, its map feature and,
    when the source knows it better than the pilot's guess, its core radius."""

    distance_m: float
    arrived: bool
    feature_id: int | None
    core_radius_m: float | None = None
    hold_radius_m: float | None = None  # hold on a circle this far round the lift, clear of it


class NoLift:
    """No lift candidates at all."""

    taken_by: int | None = None

    def find(self, s: SensedState, going: bool, target_id: int | None) -> LiftFix | None:
        return None


class MappedLift:
    """Lift from the glider's lift map, within Delta_map and not entered for delta_l."""

    def __init__(
        self,
        strategy: Strategy,
        lift_map: LiftMap,
        thresholds: Thresholds,
        polar: PolarModel,
        blocked: Blocked,
        taken: Taken,
        stacking: StackingRules | None = None,
        recurrence: RecurrenceLog | None = None,
    ):
        self.strategy = strategy
        self.lift_map = lift_map
        self.th = thresholds
        self.polar = polar
        self.blocked = blocked
        self.taken = taken
        self.stacking = stacking or StackingRules()
        self.recurrence = recurrence  # with LiftRules.recurrence: where lift recurs, and when
        self.taken_by: int | None = None  # who circles at the lift this glider gave up
        self._hold: tuple[int, float] | None = None  # (feature, since when) while holding
        self.last_choice = None  # the last local decision between several lifts
        self.rules = strategy.lift_rules
        v = polar.best_glide_mps
        self.glide_ratio = v / max(polar.sink_mps_at(v, 0.0), 1e-6)

    def _arrival(self, s: SensedState, d_m: float) -> tuple[float, float]:
        """(height, seconds) at which this glider would reach a lift ``d_m`` away: now, for
        the paper's rules; at best glide in still air, with ``stack_at_arrival``."""
        if not self.rules.stack_at_arrival:
            return s.alt_m, 0.0
        return s.alt_m - d_m / self.glide_ratio, d_m / self.polar.best_glide_mps

    def find(self, s: SensedState, going: bool, target_id: int | None) -> LiftFix | None:
        """The lift flown to while `going` (dropped once faded or taken), or else the best
        candidate of the map."""
        th = self.th
        self.taken_by = None
        if not going:
            self._hold = None
        if going and target_id is not None:
            f = self.lift_map.get(target_id)
            if f is None or self.lift_map.weight(f, s.t_s) <= 0.0:
                return None
            d = distance_m((s.x_m, s.y_m), (f.x_m, f.y_m))
            # stacking on arrival: the heights of the circlers then are a forecast (their
            # vario swings round a circle), so a glider on its way keeps going until it is
            # close enough to judge the stack as it is
            far = self.rules.stack_at_arrival and d > STACK_JUDGED_M
            taken = None if far else self.taken(f.x_m, f.y_m, s.alt_m, 0.0)
            if taken is not None and self._waits(s, taken, target_id):
                hold_m = self.stacking.same_thermal_m + self.stacking.r_safe_m
                return LiftFix(d, False, target_id, hold_radius_m=hold_m)
            self._hold = None
            if taken is not None:
                self.taken_by = taken.glider_id
                return None
            return LiftFix(d, d <= th.arrive_m, target_id)
        cands = self.lift_map.candidates(
            s.x_m,
            s.y_m,
            s.t_s,
            th.delta_map_m,
            th.delta_l_s,
            own_entries_only=self.rules.holdoff_own_entries_only,
        )
        cands = [
            c
            for c in cands
            if not self.blocked(c[0].x_m, c[0].y_m, c[0].radius_m, *self._arrival(s, c[1]))
        ]
        if cands:  # the strategy's go / no-go rule
            accepts = self.strategy.accepts_lift
            ctx = LiftContext(s.t_s, s.alt_m, self.polar.best_glide_mps, th, self.glide_ratio)
            cands = [c for c in cands if accepts(self._candidate(c, s.t_s), ctx)]
        if not cands:
            return self._due_site(s) if self.recurrence is not None else None
        weigh = len(cands) > 1
        f, d, _w = cands[self._choose(cands, s.t_s)] if weigh else cands[0]
        return LiftFix(d, d <= th.arrive_m, f.id)

    def _due_site(self, s: SensedState) -> LiftFix | None:
        """With no mapped lift to go to: the nearest recurring place within Delta_map that is
        due when this glider would get there, that its map does not hold already (then the
        map's rules apply), free, and accepted by the go / no-go rule. It goes into the lift
        map as a feature that lives until the visit's window closes, not held off by delta_l,
        so that from then on it is a mapped lift like any other (flown to when the state
        machine wants lift, searched for on arrival, rejected if not found)."""
        th, v, lm = self.th, self.polar.best_glide_mps, self.lift_map
        due = self.recurrence.due_sites(s.x_m, s.y_m, s.t_s, th.delta_map_m, v)
        ctx = LiftContext(s.t_s, s.alt_m, v, th, self.glide_ratio)
        for c in due:
            if lm.nearest(c.x_m, c.y_m, s.t_s, lm.merge_radius_m) is not None:
                continue
            if self.blocked(c.x_m, c.y_m, c.radius_m, *self._arrival(s, c.distance_m)):
                continue
            lift = LiftCandidate(
                c.x_m, c.y_m, c.radius_m, c.distance_m, c.strength_mps, c.window_left_s
            )
            if not self.strategy.accepts_lift(lift, ctx):
                continue
            ends_s = s.t_s + c.distance_m / v + c.window_left_s
            fid = lm.add(
                c.x_m,
                c.y_m,
                c.strength_mps,
                c.radius_m,
                s.t_s,
                first_seen_s=min(s.t_s, ends_s - lm.c_max_s),
                last_entered_s=s.t_s - th.delta_l_s,
            )
            if fid is not None:
                return LiftFix(c.distance_m, c.distance_m <= th.arrive_m, fid)
        return None

    def _waits(self, s: SensedState, taken: Track, target_id: int) -> bool:
        """Whether to hold for room at a lift ``taken`` circles in within the stacking band:
        decided once, when the glider first finds it taken (the band must be forecast to
        clear within ``wait_for_room_s``: the circler's climb now plus this glider's minimum
        sink), then kept until the band clears or that time is up."""
        wait_s = self.rules.wait_for_room_s
        if wait_s is None:
            return False
        if self._hold is not None and self._hold[0] == target_id:
            return s.t_s - self._hold[1] <= wait_s
        rules = self.stacking
        gap_m = rules.r_safe_m + rules.entry_margin_m - (taken.z_m - s.alt_m)
        opening_mps = max(taken.climb_mps, 0.0) + self.polar.sink_mps_at(
            self.polar.min_sink_speed_mps
        )
        if gap_m / opening_mps > wait_s:
            return False
        self._hold = (target_id, s.t_s)
        return True

    def _candidate(self, cand, t_s: float) -> LiftCandidate:
        """A map query's answer (feature, distance, weight) as the go / no-go rule's."""
        f, d, _w = cand
        remaining = self.lift_map.remaining_s(f, t_s) if self.rules.remaining_life else None
        return LiftCandidate(
            f.x_m, f.y_m, f.radius_m, d, self.lift_map.expected_strength_mps(f, t_s), remaining
        )

    def _choose(self, cands, t_s: float) -> int:
        """The local decision of Sec. 4.2 between mapped lifts: the decision matrix (distance,
        expected strength, map confidence), the nearest as the status quo, Xi_1..Xi_5."""
        from skysurf.cooperation.decision import DecisionMatrix, choose

        lm, v = self.lift_map, self.polar.best_glide_mps
        rows = [(d, lm.expected_strength_mps(f, t_s), w) for f, d, w in cands[:LIFT_CHOICES]]
        criteria = LIFT_CRITERIA
        if self.rules.remaining_life:  # the margin of its life over the time to get there
            criteria = (*LIFT_CRITERIA, LIFE_CRITERION)
            rows = [
                (*row, lm.remaining_s(f, t_s) - d / v)
                for row, (f, d, _w) in zip(rows, cands, strict=False)
            ]
        matrix = DecisionMatrix(
            tuple(f"lift {f.id}" for f, _, _ in cands[:LIFT_CHOICES]), criteria, rows, 0
        )
        self.last_choice = choose(matrix)
        return self.last_choice.index


class TruthLift:
    """The oracle's lift: the live thermal with the best climb it can reach while it lives,
    kept in the lift map (as the one feature it flies to) so guidance can fly to it."""

    taken_by: int | None = None

    def __init__(
        self,
        strategy: Strategy,
        lift_map: LiftMap,
        thresholds: Thresholds,
        polar: PolarModel,
        blocked: Blocked,
    ):
        self.strategy = strategy
        self.lift_map = lift_map
        self.th = thresholds
        self.polar = polar
        self.blocked = blocked
        self.truth: tuple = ()  # (x, y, radius, strength now, remaining s) per live thermal

    def find(self, s: SensedState, going: bool, target_id: int | None) -> LiftFix | None:
        accepts = self.strategy.accepts_lift
        ctx = LiftContext(s.t_s, s.alt_m, self.polar.best_glide_mps, self.th)
        best, best_d, best_w = None, None, -1.0
        for x, y, radius, strength, remaining in self.truth:
            d = distance_m((s.x_m, s.y_m), (x, y))
            if not accepts(LiftCandidate(x, y, radius, d, strength, remaining), ctx):
                continue
            if self.blocked(x, y, radius, s.alt_m, 0.0):
                continue
            if strength > best_w:
                best, best_d, best_w = (x, y, radius, strength), d, strength
        if best is None:
            return None
        if target_id is not None and self.lift_map.get(target_id) is not None:
            self.lift_map.remove(target_id)
        x, y, radius, strength = best
        fid = self.lift_map.add(x, y, strength, radius, s.t_s)
        return LiftFix(best_d, best_d <= self.th.arrive_m, fid, radius)


def lift_source_for(
    strategy: Strategy,
    lift_map: LiftMap,
    thresholds: Thresholds,
    polar: PolarModel,
    blocked: Blocked,
    taken: Taken,
    stacking: StackingRules | None = None,
    recurrence: RecurrenceLog | None = None,
) -> NoLift | MappedLift | TruthLift:
    """The lift source the strategy names."""
    if strategy.lift_source is LiftSource.TRUTH:
        return TruthLift(strategy, lift_map, thresholds, polar, blocked)
    if strategy.lift_source is LiftSource.NONE:
        return NoLift()
    return MappedLift(strategy, lift_map, thresholds, polar, blocked, taken, stacking, recurrence)
