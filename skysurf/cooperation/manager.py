"""The global manager (the paper's Sec. 4.1, three levels of coordination): pure logic.

The manager knows each glider only through what it broadcast (:class:`GliderStatus`) and
issues :class:`Assignment` s (an area, a sub-mission and a *pattern*). Everything here is
deterministic: gliders are always processed in increasing id order and ties go to the lowest
id. No simulation, no ``skysurf.world``.

Patterns are typed (:class:`~skysurf.cooperation.patterns.Pattern`; their text form is described
there).

Level-1 rules (:func:`assign_level1`, also used after a loss and by level 3):

1. Areas: :func:`~skysurf.cooperation.areas.assign_areas` on the positions (ids in order).
2. Gliders working the *same* sub-area (the same polygon: with RoI_rho = 0 every area is the
   whole RoI) and the same mode never share a pattern. By default each sub-area's gliders take,
   in id order, the patterns of :data:`LEVEL1_CYCLE` (sweep+1, expand_sweep+1, sweep+1@90,
   expand_sweep-1, sweep+1@45, ...: lane angles first), then exploration patterns. With
   RoI_rho = 1 every glider has its own area and sweeps it (``"sweep+1"``).
3. At least one glider is on surveillance (sweep / expand_sweep). If none is (only possible
   with preferred exploration tasks), the lowest-id glider is put on the first free
   surveillance pattern of its area.

Level 2 (:func:`takeover`, :func:`restore`), level 3 (:func:`reassign_level3`), a loss
(:func:`on_glider_lost`) and leader election (:func:`elect_leader`): see their docstrings.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Collection, Iterable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from shapely.geometry import Point
from shapely.geometry.base import BaseGeometry

from skysurf.cooperation.areas import area_of_roi, assign_areas, reassign_after_loss
from skysurf.cooperation.decision import Criterion, DecisionMatrix, choose, critical
from skysurf.cooperation.patterns import LEVEL1_CYCLE, Pattern, all_patterns
from skysurf.interfaces.states import CIRCLING, SoarState, Task
from skysurf.interfaces.thresholds import Thresholds

__all__ = [
    "SURVEILLANCE",
    "Assignment",
    "GliderStatus",
    "area_groups",
    "assign_level1",
    "elect_leader",
    "level1_from_roi",
    "on_glider_lost",
    "on_glider_lost_with_areas",
    "reassign_level3",
    "restore",
    "takeover",
]

SURVEILLANCE = frozenset({Task.SWEEP, Task.EXPAND_SWEEP})
EXPLORATION = frozenset({Task.EXPLORE_GLOBAL, Task.EXPLORE_LOCAL})

# defaults: Alg. 1's Z and B_d (interfaces.thresholds) and decision.critical's margin
Z_M = Thresholds.z_m
RESERVE_FRAC = Thresholds.reserve_frac
CRITICAL_MARGIN = 0.05
# states in which a glider cannot take over another's sub-mission (climbing, powered climb,
# back to safety, done)
_BUSY = frozenset(CIRCLING | {SoarState.ENGINE, SoarState.MAINTAIN_SAFETY})
_UNAVAILABLE = frozenset(_BUSY | {SoarState.MISSION_ENDED})


@dataclass(frozen=True)
class GliderStatus:
    """What the manager knows of a glider (from its messages)."""

    id: int
    x_m: float
    y_m: float
    alt_m: float
    battery_frac: float
    state: SoarState
    task: Task
    area_index: int
    targets_detected: int
    updrafts_detected: int
    sub_mission_done: bool


@dataclass(frozen=True)
class Assignment:
    """A glider's sub-mission: its area (index into the manager's area list), task, pattern.

    A temporary assignment (level 2) covers the sub-mission of glider ``covers_for`` while it
    exploits a thermal; ``resume`` holds the assignment to go back to (:func:`restore`).
    """

    glider_id: int
    area_index: int
    task: Task
    pattern: Pattern | None
    temporary: bool = False
    covers_for: int | None = None
    resume: Assignment | None = dataclasses.field(default=None, compare=False, repr=False)


# --------------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------------


def area_groups(areas: Sequence[BaseGeometry]) -> list[int]:
    """``out[i]``: the lowest index of an area that is the same polygon as ``areas[i]`` (with
    RoI_rho = 0 every area is the whole RoI: one group)."""
    out: list[int] = []
    for i, a in enumerate(areas):
        g = i
        for j in range(i):
            if out[j] == j and (areas[j] is a or areas[j].equals(a)):
                g = j
                break
        out.append(g)
    return out


def _by_id(statuses: Iterable[GliderStatus]) -> list[GliderStatus]:
    ss = sorted(statuses, key=lambda s: s.id)
    ids = [s.id for s in ss]
    if len(set(ids)) != len(ids):
        raise ValueError(f"duplicate glider ids: {ids}")
    return ss


def _assign_patterns(
    order: Sequence[int],
    area_of: Mapping[int, int],
    groups: Sequence[int],
    wanted: Mapping[int, Pattern | Task | None],
) -> dict[int, Pattern]:
    """Patterns for the gliders ``order`` (processed in that order) keeping the level-1 rules.

    ``wanted[g]``: a pattern to keep if still free in g's area, a mode to take the first free
    pattern of, or None for the next free pattern of :data:`LEVEL1_CYCLE` (then exploration).
    A mode whose patterns are all taken falls back to the cycle.
    """
    used: dict[int, set[Pattern]] = {}
    out: dict[int, Pattern] = {}
    pending = []
    # first pass: kept patterns (so that a glider keeping its pattern is not displaced)
    for g in order:
        w = wanted.get(g)
        taken = used.setdefault(groups[area_of[g]], set())
        if isinstance(w, Pattern) and w not in taken:
            out[g] = w
            taken.add(w)
        else:
            pending.append(g)
    for g in pending:
        w = wanted.get(g)
        taken = used[groups[area_of[g]]]
        mode = w.task if isinstance(w, Pattern) else w
        pick = None
        if mode is not None:
            pick = next((p for p in all_patterns(mode) if p not in taken), None)
        if pick is None:
            pick = next((p for p in LEVEL1_CYCLE if p not in taken), None)
        if pick is None:
            pick = next(p for p in all_patterns(Task.EXPLORE_GLOBAL) if p not in taken)
        out[g] = pick
        taken.add(pick)
    if out and not any(p.task in SURVEILLANCE for p in out.values()):
        g = min(out)
        taken = used[groups[area_of[g]]]
        taken.discard(out[g])
        out[g] = next(p for p in LEVEL1_CYCLE if p not in taken)
        taken.add(out[g])
    return out


def _assignments(
    order: Sequence[int], area_of: Mapping[int, int], patterns: Mapping[int, Pattern]
) -> dict[int, Assignment]:
    return {g: Assignment(g, area_of[g], patterns[g].task, patterns[g]) for g in sorted(order)}


def _is_critical(s: GliderStatus, z_m: float, reserve_frac: float, margin: float, conflicts):
    return critical(s.alt_m, z_m, s.battery_frac, reserve_frac, s.id in conflicts, margin)


# --------------------------------------------------------------------------------------------
# level 1
# --------------------------------------------------------------------------------------------


def assign_level1(
    statuses: Sequence[GliderStatus],
    areas: Sequence[BaseGeometry],
    rho: int,
    *,
    use_status_task: bool = False,
) -> dict[int, Assignment]:
    """Level 1, at the start of the mission: an area, a task and a pattern for every glider.

    ``areas``: :func:`~skysurf.cooperation.areas.area_of_roi` (``rho``, RoI, N). Areas go to
    the gliders by :func:`~skysurf.cooperation.areas.assign_areas` (positions, ids in order);
    patterns by the level-1 rules of the module docstring. ``use_status_task``: each glider's
    reported ``task`` is taken as its preferred mode (first free pattern of that mode).
    """
    if rho not in (0, 1):
        raise ValueError(f"rho must be 0 or 1, got {rho!r}")
    ss = _by_id(statuses)
    if not ss:
        return {}
    groups = area_groups(areas)
    if rho == 0 and len(set(groups)) != 1:
        raise ValueError("rho = 0: every area must be the whole RoI")
    idx = assign_areas(areas, [(s.x_m, s.y_m) for s in ss])
    area_of = {s.id: idx[k] for k, s in enumerate(ss)}
    order = [s.id for s in ss]
    wanted = {s.id: (s.task if use_status_task else None) for s in ss}
    return _assignments(order, area_of, _assign_patterns(order, area_of, groups, wanted))


def level1_from_roi(
    statuses: Sequence[GliderStatus], roi: BaseGeometry, rho: int, **kw
) -> tuple[list[BaseGeometry], dict[int, Assignment]]:
    """The areas (``area_of_roi``) and :func:`assign_level1` in one call."""
    areas = area_of_roi(rho, roi, len(statuses))
    return areas, assign_level1(statuses, areas, rho, **kw)


# --------------------------------------------------------------------------------------------
# level 2
# --------------------------------------------------------------------------------------------

TAKEOVER_CRITERIA = (
    Criterion("distance_to_area_m", benefit=False),
    Criterion("altitude_margin_m", benefit=True),
    Criterion("battery_frac", benefit=True),
    Criterion("surveillance_gap", benefit=False),
)


def takeover(
    statuses: Sequence[GliderStatus],
    assignments: Mapping[int, Assignment],
    soaring_id: int,
    *,
    areas: Sequence[BaseGeometry] | None = None,
    z_m: float = Z_M,
    reserve_frac: float = RESERVE_FRAC,
    margin: float = CRITICAL_MARGIN,
    conflicts: Collection[int] = (),
    weights=None,
) -> dict[int, Assignment]:
    """Level 2: glider ``soaring_id`` starts exploiting a thermal; maybe another glider takes
    over its sub-mission with temporary waypoints.

    Candidates: every other glider that is not critical (:func:`decision.critical` with
    ``z_m``, ``reserve_frac``, ``margin``, ``conflicts``), not circling / on the motor / in
    maintain_safety / ended, and not already covering someone. Actions: ``"nobody"`` (the
    status quo: the area waits for the soaring glider to resume after its climb) and
    ``"take_over_<id>"``, scored by

    - distance to the soaring glider's area (cost; to the area's polygon if ``areas`` is
      given, 0 inside it, else to the soaring glider); status quo 0;
    - altitude margin above Z (benefit) and battery (benefit); status quo: the soaring
      glider's own (in the status quo it alone carries its sub-mission, after the climb);
    - the surveillance gap it leaves (cost): for the status quo 1 (the soaring glider's area
      is left uncovered); for a candidate, whether it leaves its own area uncovered by being
      on surveillance there: 1, 0.5 if its sweep of it is done, 0 if it explores or another
      available glider works that same area (taking over then only moves the gap),

    and chosen by :func:`decision.choose` (``weights`` passed on). The chosen glider gets
    ``Assignment(id, soaring area, soaring task, soaring pattern, temporary=True,
    covers_for=soaring_id, resume=<its assignment>)``. Nothing changes when the soaring
    glider's area is still worked by another available glider (RoI_rho = 0), when it is itself
    on a temporary assignment, when it is already covered, or when there is no candidate.
    """
    ss = {s.id: s for s in _by_id(statuses)}
    if soaring_id not in ss or soaring_id not in assignments:
        raise KeyError(f"unknown soaring glider {soaring_id}")
    out = dict(assignments)
    mine = assignments[soaring_id]
    if mine.temporary or any(a.covers_for == soaring_id for a in assignments.values()):
        return out
    groups = area_groups(areas) if areas is not None else None

    def group(i: int) -> int:
        return groups[i] if groups is not None else i

    def available(s: GliderStatus) -> bool:
        a = assignments.get(s.id)
        return (
            a is not None
            and not a.temporary
            and s.state not in _UNAVAILABLE
            and not _is_critical(s, z_m, reserve_frac, margin, conflicts)
        )

    others = [s for g, s in ss.items() if g != soaring_id]
    if any(
        available(s) and group(assignments[s.id].area_index) == group(mine.area_index)
        for s in others
    ):
        return out  # the area is still worked by someone (shared area)
    cands = [s for s in others if available(s)]
    if not cands:
        return out

    def distance(s: GliderStatus) -> float:
        if areas is not None:
            return float(areas[mine.area_index].distance(Point(s.x_m, s.y_m)))
        me = ss[soaring_id]
        return math.hypot(s.x_m - me.x_m, s.y_m - me.y_m)

    def leaves_surveillance(s: GliderStatus) -> float:
        a = assignments[s.id]
        if a.task not in SURVEILLANCE:
            return 0.0
        if s.sub_mission_done:
            return 0.5  # its area was just swept
        shared = any(
            o.id != s.id
            and available(o)
            and group(assignments[o.id].area_index) == group(a.area_index)
            for o in others
        )
        return 0.0 if shared else 1.0

    me = ss[soaring_id]
    rows = [[0.0, me.alt_m - z_m, me.battery_frac, 1.0]]
    rows += [[distance(s), s.alt_m - z_m, s.battery_frac, leaves_surveillance(s)] for s in cands]
    actions = ("nobody", *(f"take_over_{s.id}" for s in cands))
    dm = DecisionMatrix(actions, TAKEOVER_CRITERIA, np.array(rows), reference=0)
    c = choose(dm, weights)
    if c.index == 0:
        return out
    g = cands[c.index - 1].id
    out[g] = Assignment(
        g,
        mine.area_index,
        mine.task,
        mine.pattern,
        temporary=True,
        covers_for=soaring_id,
        resume=assignments[g],
    )
    return out


def restore(assignments: Mapping[int, Assignment], soaring_id: int) -> dict[int, Assignment]:
    """Level 2 ends: glider ``soaring_id`` finished its climb; whoever covered for it resumes
    its own assignment (``Assignment.resume``)."""
    return {
        g: (a.resume if a.temporary and a.covers_for == soaring_id and a.resume else a)
        for g, a in assignments.items()
    }


# --------------------------------------------------------------------------------------------
# level 3
# --------------------------------------------------------------------------------------------

LEVEL3_CRITERIA = (
    Criterion("targets_expected", benefit=True),
    Criterion("updrafts_expected", benefit=True),
    Criterion("repeats_last", benefit=False),
    Criterion("battery_after", benefit=True),
)


def _family(t: Task) -> frozenset[Task]:
    return SURVEILLANCE if t in SURVEILLANCE else EXPLORATION


def reassign_level3(
    statuses: Sequence[GliderStatus],
    assignments: Mapping[int, Assignment],
    areas: Sequence[BaseGeometry],
    *,
    z_m: float = Z_M,
    reserve_frac: float = RESERVE_FRAC,
    margin: float = CRITICAL_MARGIN,
    conflicts: Collection[int] = (),
    battery_per_km: float = 0.01,
    weights=None,
) -> dict[int, Assignment]:
    """Level 3: gliders whose sub-mission is done get a new one.

    Each glider with ``sub_mission_done`` that is not critical, not on a temporary
    assignment and not busy (circling, motor, maintain_safety, ended) is handled in id order.
    Actions:

    - ``"continue"`` (status quo): the same task and area again;
    - ``"switch"``: the other family in the same area (surveillance -> explore_global,
      exploration -> sweep / expand_sweep, whichever has a free pattern there);
    - ``"swap_<j>"``: exchange areas with another done, available glider ``j`` working a
      different sub-area (RoI_rho = 1 only); each keeps its task.

    Criteria, per area ``a`` with ``T_a`` / ``U_a`` the targets / updrafts reported by the
    gliders now assigned to ``a`` (a proxy for its target and lift density), ``+1`` smoothed:
    targets expected (benefit) ``T_a + 1`` for surveillance, half that for exploration;
    updrafts expected (benefit) ``U_a + 1`` for exploration, half that for surveillance;
    repeats last (cost) 1 when the glider would redo, in an area, the family of sub-mission
    just completed there (continue; a swap with a partner of the same family), else 0;
    battery after (benefit) its battery minus ``battery_per_km`` per km to the new area's
    centroid (0 in the same area). Chosen by :func:`decision.choose`. An action that would
    leave no glider on surveillance is not offered. After every change the patterns of the
    affected gliders are re-picked to keep the level-1 rules (a kept pattern stays if free).
    """
    ss = {s.id: s for s in _by_id(statuses)}
    out = dict(assignments)
    groups = area_groups(areas)
    area_tgt: dict[int, int] = {}
    area_upd: dict[int, int] = {}
    for g, a in assignments.items():
        if g in ss:
            k = groups[a.area_index]
            area_tgt[k] = area_tgt.get(k, 0) + ss[g].targets_detected
            area_upd[k] = area_upd.get(k, 0) + ss[g].updrafts_detected
    cent = [a.centroid for a in areas]

    def eligible(g: int) -> bool:
        s = ss.get(g)
        a = out.get(g)
        return (
            s is not None
            and a is not None
            and s.sub_mission_done
            and not a.temporary
            and s.state not in _UNAVAILABLE
            and not _is_critical(s, z_m, reserve_frac, margin, conflicts)
        )

    def scores(g: int, area: int, task: Task, repeats: float) -> list[float]:
        s = ss[g]
        k = groups[area]
        t, u = area_tgt.get(k, 0) + 1.0, area_upd.get(k, 0) + 1.0
        surv = task in SURVEILLANCE
        same = groups[area] == groups[out[g].area_index]
        dist_km = 0.0 if same else cent[area].distance(Point(s.x_m, s.y_m)) / 1000.0
        return [
            t if surv else t / 2,
            u / 2 if surv else u,
            repeats,
            s.battery_frac - battery_per_km * dist_km,
        ]

    def n_surveillance(asg: Mapping[int, Assignment]) -> int:
        return sum(1 for g, a in asg.items() if g in ss and a.task in SURVEILLANCE)

    handled: set[int] = set()
    for g in sorted(ss):
        if g in handled or not eligible(g):
            continue
        cur = out[g]
        other = Task.EXPLORE_GLOBAL if cur.task in SURVEILLANCE else Task.SWEEP
        actions = ["continue"]
        rows = [scores(g, cur.area_index, cur.task, 1.0)]
        options: list[tuple[str, int | None]] = [("continue", None)]
        trial = {**out, g: dataclasses.replace(cur, task=other)}
        if n_surveillance(trial) >= 1:
            actions.append("switch")
            rows.append(scores(g, cur.area_index, other, 0.0))
            options.append(("switch", None))
        for j in sorted(ss):
            if j == g or j in handled or not eligible(j):
                continue
            aj = out[j]
            if groups[aj.area_index] == groups[cur.area_index]:
                continue
            rep = 1.0 if _family(aj.task) == _family(cur.task) else 0.0
            actions.append(f"swap_{j}")
            rows.append(scores(g, aj.area_index, cur.task, rep))
            options.append(("swap", j))
        dm = DecisionMatrix(tuple(actions), LEVEL3_CRITERIA, np.array(rows), reference=0)
        kind, j = options[choose(dm, weights).index]
        handled.add(g)
        if kind == "continue":
            continue
        if kind == "switch":
            wanted: dict[int, Pattern | Task | None] = {g: other}
            if other is Task.SWEEP:  # the surveillance mode with a free pattern in the area
                wanted = {g: None}
            out = _repick(out, {g: cur.area_index}, wanted, groups)
        else:
            assert j is not None
            handled.add(j)
            aj = out[j]
            out = _repick(
                out,
                {g: aj.area_index, j: cur.area_index},
                {g: cur.task, j: aj.task},
                groups,
            )
    return out


def _repick(
    asg: Mapping[int, Assignment],
    new_area: Mapping[int, int],
    wanted_new: Mapping[int, Pattern | Task | None],
    groups: Sequence[int],
) -> dict[int, Assignment]:
    """``asg`` with the gliders of ``new_area`` moved and given ``wanted_new``; every other
    glider keeps its pattern (if still free: the moved ones are placed after the others)."""
    base = {g: a for g, a in asg.items() if not a.temporary}
    area_of = {g: new_area.get(g, a.area_index) for g, a in base.items()}
    stay = [g for g in sorted(base) if g not in new_area]
    moved = [g for g in sorted(base) if g in new_area]
    wanted: dict[int, Pattern | Task | None] = {g: base[g].pattern or base[g].task for g in stay}
    wanted.update({g: wanted_new.get(g) for g in moved})
    pats = _assign_patterns(stay + moved, area_of, groups, wanted)
    out = dict(asg)
    for g in base:
        a = base[g]
        if area_of[g] != a.area_index or pats[g] != a.pattern:
            out[g] = Assignment(g, area_of[g], pats[g].task, pats[g])
    return out


# --------------------------------------------------------------------------------------------
# loss of a glider
# --------------------------------------------------------------------------------------------


def on_glider_lost_with_areas(
    statuses: Sequence[GliderStatus],
    assignments: Mapping[int, Assignment],
    lost_id: int,
    roi: BaseGeometry,
    rho: int,
    *,
    areas: Sequence[BaseGeometry] | None = None,
) -> tuple[list[BaseGeometry], dict[int, Assignment]]:
    """:func:`on_glider_lost` and the new areas its ``area_index`` refer to."""
    ss = _by_id(statuses)
    ids = [s.id for s in ss]
    if lost_id not in ids:
        raise KeyError(f"unknown lost glider {lost_id}")
    remaining = [s for s in ss if s.id != lost_id]
    if not remaining:
        return [], {}
    if areas is None or len(areas) != len(ss):
        areas = area_of_roi(rho, roi, len(ss))
    new_areas = reassign_after_loss(
        list(areas), ids.index(lost_id), [(s.x_m, s.y_m) for s in remaining], roi=roi
    )
    area_of = {s.id: k for k, s in enumerate(remaining)}
    order = [s.id for s in remaining]
    wanted: dict[int, Pattern | Task | None] = {}
    for s in remaining:
        a = assignments.get(s.id)
        if a is not None and a.temporary and a.resume is not None:
            a = a.resume  # covers end: the areas are new
        wanted[s.id] = a.task if a is not None else None
    pats = _assign_patterns(order, area_of, area_groups(new_areas), wanted)
    return new_areas, _assignments(order, area_of, pats)


def on_glider_lost(
    statuses: Sequence[GliderStatus],
    assignments: Mapping[int, Assignment],
    lost_id: int,
    roi: BaseGeometry,
    rho: int,
    *,
    areas: Sequence[BaseGeometry] | None = None,
) -> dict[int, Assignment]:
    """A glider is lost: the RoI is divided again among the others
    (:func:`~skysurf.cooperation.areas.reassign_after_loss`; with RoI_rho = 0 each keeps the
    whole RoI) and every remaining glider keeps its task (temporary covers end) with patterns
    re-picked under the level-1 rules; if the lost glider was the last on surveillance, the
    lowest-id remaining glider takes it up. ``area_index`` ``k`` is the ``k``-th remaining
    glider's new area (:func:`on_glider_lost_with_areas` returns those areas too).
    ``areas``: the areas before the loss (default ``area_of_roi(rho, roi, N)``)."""
    return on_glider_lost_with_areas(statuses, assignments, lost_id, roi, rho, areas=areas)[1]


# --------------------------------------------------------------------------------------------
# leader election
# --------------------------------------------------------------------------------------------


def elect_leader(
    alive_ids: Iterable[int],
    component_labels: Mapping[int, int],
    previous_leader: int | None,
) -> dict[int, int]:
    """One leader (the glider whose manager is active) per radio component: the previous
    leader if alive in that component, else the component's lowest id. Alive gliders missing
    from ``component_labels`` are ignored."""
    comps: dict[int, list[int]] = {}
    for g in sorted(set(alive_ids)):
        if g in component_labels:
            comps.setdefault(component_labels[g], []).append(g)
    return {
        label: (previous_leader if previous_leader in members else members[0])
        for label, members in sorted(comps.items())
    }
