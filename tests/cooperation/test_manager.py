"""Unit tests of skysurf.cooperation.manager: the global manager's three levels, a loss and
leader election, on hand-built statuses over the 6 km square."""

from __future__ import annotations

import dataclasses
import itertools

import pytest
import shapely
from shapely.geometry import box

from skysurf.agent.states import SoarState, Task
from skysurf.cooperation.areas import area_of_roi
from skysurf.cooperation.manager import (
    SURVEILLANCE,
    Assignment,
    GliderStatus,
    area_groups,
    assign_level1,
    elect_leader,
    on_glider_lost,
    on_glider_lost_with_areas,
    reassign_level3,
    restore,
    takeover,
)
from skysurf.cooperation.patterns import Pattern

S = 6000.0
EXPLORE = Pattern(Task.EXPLORE_GLOBAL)
ROI = box(0.0, 0.0, S, S)
# spread start positions (the first n are used)
STARTS = [(500, 500), (5500, 500), (500, 5500), (5500, 5500), (3000, 3000), (3000, 500)]


def st(gid, x, y, *, alt=700.0, bat=0.8, state=SoarState.FOLLOW_COVERAGE, task=Task.SWEEP,
       area=0, targets=0, updrafts=0, done=False):  # fmt: skip
    return GliderStatus(gid, x, y, alt, bat, state, task, area, targets, updrafts, done)


def fleet(n):
    return [st(10 + i, *STARTS[i]) for i in range(n)]


def check_level1(asg, statuses, areas):
    ids = {s.id for s in statuses}
    assert set(asg) == ids  # every glider assigned
    assert any(a.task in SURVEILLANCE for a in asg.values())  # at least one surveillance
    groups = area_groups(areas)
    seen = set()
    for a in asg.values():
        assert a.pattern is not None
        assert isinstance(a.pattern, Pattern) and a.pattern.task is a.task
        key = (groups[a.area_index], a.task, a.pattern)
        assert key not in seen, f"shared pattern {key}"
        seen.add(key)


# ------------------------------------------------------------------------------------------
# level 1
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize(("n", "rho"), list(itertools.product(range(1, 7), (0, 1))))
def test_level1_rules(n, rho):
    statuses = fleet(n)
    areas = area_of_roi(rho, ROI, n)
    asg = assign_level1(statuses, areas, rho)
    check_level1(asg, statuses, areas)
    if rho == 1:
        assert sorted(a.area_index for a in asg.values()) == list(range(n))
        for s in statuses:  # each glider gets an area it starts in (the squares's corners)
            if n == 4:
                assert areas[asg[s.id].area_index].covers(shapely.Point(s.x_m, s.y_m))
    # deterministic, independent of the order the statuses come in
    assert assign_level1(list(reversed(statuses)), areas, rho) == asg


def test_level1_rho0_mixes_modes():
    areas = area_of_roi(0, ROI, 2)
    asg = assign_level1(fleet(2), areas, 0)
    assert {str(a.pattern) for a in asg.values()} == {"sweep+1", "expand_sweep+1"}


def test_level1_preferred_exploration_keeps_one_on_surveillance():
    statuses = [dataclasses.replace(s, task=Task.EXPLORE_GLOBAL) for s in fleet(3)]
    for rho in (0, 1):
        areas = area_of_roi(rho, ROI, 3)
        asg = assign_level1(statuses, areas, rho, use_status_task=True)
        check_level1(asg, statuses, areas)
        assert asg[10].task in SURVEILLANCE  # the lowest id
        assert asg[11].task is Task.EXPLORE_GLOBAL


def test_level1_same_mode_on_shared_area_distinct_patterns():
    statuses = fleet(5)  # all want to sweep the whole RoI
    areas = area_of_roi(0, ROI, 5)
    asg = assign_level1(statuses, areas, 0, use_status_task=True)
    check_level1(asg, statuses, areas)
    assert all(a.task is Task.SWEEP for a in asg.values())
    assert len({a.pattern for a in asg.values()}) == 5


# ------------------------------------------------------------------------------------------
# level 2
# ------------------------------------------------------------------------------------------


def quad():
    """Four gliders, one per quadrant (areas 0..3: SW, SE, NW, NE), glider 10 soaring."""
    areas = area_of_roi(1, ROI, 4)
    statuses = [
        st(10, 1500, 1500, alt=350, bat=0.6, state=SoarState.EXPLOIT),
        st(11, 4500, 1500, alt=800),
        st(12, 1500, 4500, alt=500, bat=0.5),
        st(13, 4500, 4500, alt=900),
    ]
    asg = assign_level1(statuses, areas, 1)
    return areas, statuses, asg


def test_takeover_picks_near_high_glider_and_restore():
    areas, statuses, asg = quad()
    new = takeover(statuses, asg, 10, areas=areas)
    temp = {g: a for g, a in new.items() if a.temporary}
    assert list(temp) == [11]  # adjacent, high and charged (13 is as good but farther)
    t = temp[11]
    assert (t.area_index, t.task, t.pattern) == (
        asg[10].area_index,
        asg[10].task,
        asg[10].pattern,
    )
    assert t.covers_for == 10
    assert all(new[g] == asg[g] for g in (10, 12, 13))
    # a second call while covered changes nothing; restore gives the originals back
    assert takeover(statuses, new, 10, areas=areas) == new
    back = restore(new, 10)
    assert back == asg
    assert all(not a.temporary for a in back.values())


def test_takeover_prefers_an_explorer_and_never_a_critical_glider():
    areas, statuses, asg = quad()
    asg = {
        **asg,
        12: dataclasses.replace(
            asg[12], task=Task.EXPLORE_GLOBAL, pattern=Pattern(Task.EXPLORE_GLOBAL)
        ),
    }
    statuses = [dataclasses.replace(s, alt_m=800.0, battery_frac=0.8) if s.id == 12 else s
                for s in statuses]  # fmt: skip
    new = takeover(statuses, asg, 10, areas=areas)
    assert [g for g, a in new.items() if a.temporary] == [12]  # no surveillance gap left
    # 12 critical (below Z), 11 critical (battery near the reserve): 13 is left
    crit = [dataclasses.replace(s, alt_m=380.0) if s.id == 12 else s for s in statuses]
    crit = [dataclasses.replace(s, battery_frac=0.22) if s.id == 11 else s for s in crit]
    new = takeover(crit, asg, 10, areas=areas)
    assert [g for g, a in new.items() if a.temporary] == [13]
    # a predicted conflict is critical too; and with every candidate critical, nobody
    new = takeover(crit, asg, 10, areas=areas, conflicts={13})
    assert new == asg


def test_takeover_skips_busy_gliders():
    areas, statuses, asg = quad()
    statuses = [dataclasses.replace(s, state=SoarState.ENGINE) if s.id == 11 else s
                for s in statuses]  # fmt: skip
    new = takeover(statuses, asg, 10, areas=areas)
    assert all(not new[g].temporary for g in (10, 11))


def test_takeover_shared_area_needs_nobody():
    areas = area_of_roi(0, ROI, 3)
    statuses = fleet(3)
    asg = assign_level1(statuses, areas, 0)
    statuses[0] = dataclasses.replace(statuses[0], state=SoarState.EXPLOIT)
    assert takeover(statuses, asg, 10, areas=areas) == asg


# ------------------------------------------------------------------------------------------
# level 3
# ------------------------------------------------------------------------------------------


def test_level3_done_glider_changes_task():
    areas = area_of_roi(0, ROI, 2)
    statuses = fleet(2)
    asg = assign_level1(statuses, areas, 0)
    done = [
        dataclasses.replace(
            statuses[0], sub_mission_done=True, updrafts_detected=3, targets_detected=2
        )
    ]
    done.append(statuses[1])
    new = reassign_level3(done, asg, areas)
    assert new[10].task != asg[10].task
    assert new[10].task is Task.EXPLORE_GLOBAL
    assert new[11] == asg[11]  # not done: untouched
    check_level1(new, done, areas)


def test_level3_keeps_someone_on_surveillance():
    areas = area_of_roi(1, ROI, 2)
    statuses = [st(10, 1500, 3000), st(11, 4500, 3000)]
    asg = assign_level1(statuses, areas, 1)
    asg = {
        **asg,
        11: dataclasses.replace(
            asg[11], task=Task.EXPLORE_GLOBAL, pattern=Pattern(Task.EXPLORE_GLOBAL)
        ),
    }
    done = [dataclasses.replace(statuses[0], sub_mission_done=True)]
    new = reassign_level3(done + statuses[1:], asg, areas)
    check_level1(new, statuses, areas)


def test_level3_both_done_rho1():
    areas = area_of_roi(1, ROI, 4)
    statuses = [dataclasses.replace(s, sub_mission_done=True) for s in fleet(4)]
    asg = assign_level1(statuses, areas, 1)
    new = reassign_level3(statuses, asg, areas)
    check_level1(new, statuses, areas)
    assert new != asg  # done sub-missions are not all simply repeated
    assert reassign_level3(statuses, asg, areas) == new  # deterministic
    # a critical glider keeps its assignment
    low = [dataclasses.replace(s, alt_m=300.0) for s in statuses]
    assert reassign_level3(low, asg, areas) == asg


# ------------------------------------------------------------------------------------------
# loss
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("rho", [0, 1])
@pytest.mark.parametrize("n", [2, 3, 4, 5, 6])
def test_loss_reassigns_the_area(n, rho):
    statuses = fleet(n)
    areas = area_of_roi(rho, ROI, n)
    asg = assign_level1(statuses, areas, rho)
    lost = 10 + n // 2
    new_areas, new = on_glider_lost_with_areas(statuses, asg, lost, ROI, rho, areas=areas)
    rest = [s for s in statuses if s.id != lost]
    assert set(new) == {s.id for s in rest}
    assert on_glider_lost(statuses, asg, lost, ROI, rho) == new
    check_level1(new, rest, new_areas)
    used = [new_areas[a.area_index] for a in new.values()]
    union = shapely.unary_union(used)
    assert abs(union.area - ROI.area) < 1e-6 * ROI.area  # the remaining areas cover the RoI
    assert union.buffer(1e-3).covers(ROI)
    if rho == 1:
        assert sorted(a.area_index for a in new.values()) == list(range(n - 1))


def test_loss_of_the_only_surveillance_glider():
    statuses = fleet(3)
    areas = area_of_roi(1, ROI, 3)
    asg = assign_level1(statuses, areas, 1)
    asg = {g: dataclasses.replace(a, task=Task.EXPLORE_GLOBAL, pattern=EXPLORE)
           if g != 10 else a for g, a in asg.items()}  # fmt: skip
    new = on_glider_lost(statuses, asg, 10, ROI, 1)
    assert new[11].task in SURVEILLANCE
    assert new[12].task is Task.EXPLORE_GLOBAL


def test_loss_ends_a_cover():
    areas, statuses, asg = quad()
    covered = takeover(statuses, asg, 10, areas=areas)
    new = on_glider_lost(statuses, covered, 10, ROI, 1, areas=areas)
    assert all(not a.temporary for a in new.values())


# ------------------------------------------------------------------------------------------
# leader election
# ------------------------------------------------------------------------------------------


def test_leader_kept_while_alive():
    assert elect_leader([1, 2, 3], {1: 0, 2: 0, 3: 0}, previous_leader=3) == {0: 3}


def test_leader_reelected_when_lost():
    assert elect_leader([1, 2], {1: 0, 2: 0}, previous_leader=3) == {0: 1}
    assert elect_leader([4, 2], {4: 0, 2: 0}, previous_leader=None) == {0: 2}


def test_one_leader_per_component():
    labels = {1: 0, 2: 0, 3: 1, 4: 1, 5: 2}
    leaders = elect_leader([1, 2, 3, 4, 5], labels, previous_leader=4)
    assert leaders == {0: 1, 1: 4, 2: 5}
    for label, leader in leaders.items():
        assert labels[leader] == label


def test_assignment_is_frozen():
    a = Assignment(1, 0, Task.SWEEP, Pattern.parse("sweep+1"))
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.area_index = 2  # type: ignore[misc]


def test_gliders_sharing_an_area_sweep_distinct_lanes_first():
    """sweep+1 and sweep-1 of one area are the same lanes from neighbouring starts (with
    RoI_rho = 0 the old order put them on gliders 1 and 3, 29 % of the time within 400 m, and
    the fleet saw each target 1.63 times). The first six patterns of a shared area: no two
    sweeps on one lane angle."""
    from skysurf.cooperation.patterns import LEVEL1_CYCLE, LEVEL1_REPERTOIRE

    assert len(LEVEL1_CYCLE) == len(set(LEVEL1_CYCLE)) and set(LEVEL1_CYCLE) == set(
        LEVEL1_REPERTOIRE
    )
    first = LEVEL1_CYCLE[:6]
    angles = [p.angle_offset_deg for p in first if p.task.value == "sweep"]
    assert len(angles) == len(set(angles)) == 4
    expands = [p.direction for p in first if p.task.value == "expand_sweep"]
    assert sorted(expands) == [-1, 1]
