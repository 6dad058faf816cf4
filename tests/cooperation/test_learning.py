"""proposed-recurrence: the paper's proposed strategy whose lift source offers a recurring
place when it is due, and only then."""

from __future__ import annotations

import pytest

from skysurf.agent.lift_source import MappedLift
from skysurf.agent.memory import MissionMemory
from skysurf.cooperation.strategies import STRATEGIES, check_strategy
from skysurf.guidance.polar_model import PolarModel
from skysurf.interfaces.state import SensedState
from skysurf.interfaces.thresholds import Thresholds

pytestmark = pytest.mark.unit

POLAR = PolarModel((7.0, 8.0, 10.0, 12.0, 16.0), (0.48, 0.50, 0.68, 1.05, 2.1), 6.8)
TH = Thresholds()


def _memory(name: str) -> MissionMemory:
    return MissionMemory(
        STRATEGIES[name],
        (0.0, 0.0, 6000.0, 6000.0),
        grid_cell_m=200.0,
        c_max_s=600.0,
        tau_t_s=600.0,
        delta_t_s=60.0,
    )


def _at(t_s: float, alt_m: float = 350.0) -> SensedState:
    return SensedState(t_s, 0.0, 0.0, alt_m, 9.0, *([0.0] * 15), 1.0)


def test_registered_conforming_and_beyond_the_campaign():
    s = STRATEGIES["proposed-recurrence"]
    check_strategy(s)
    assert s.lift_rules.recurrence and not s.campaign
    rho1 = STRATEGIES["proposed-rho1"]
    for flag in ("shares", "lift_source", "coordinated", "coverage", "keeps_maps"):
        assert getattr(s, flag) == getattr(rho1, flag)
    assert not rho1.lift_rules.recurrence  # the paper's strategies keep the paper's rules
    assert _memory("proposed-rho1").recurrence is None


def test_a_place_met_at_two_releases_is_flown_to_when_due_and_only_then():
    mem = _memory("proposed-recurrence")
    # two thermals met 800 m east of the glider's spot, 1000 s apart, and a lift heard of
    for t in (0.0, 1000.0):
        fid = mem.first_turn_done(800.0, 0.0, 1.8, 70.0, t, kept=True)
        mem.lift_map.remove(fid)  # the map forgot it (decayed): only the log remembers
    src = MappedLift(
        STRATEGIES["proposed-recurrence"],
        mem.lift_map,
        TH,
        POLAR,
        lambda *a: False,
        lambda *a: None,
        recurrence=mem.recurrence,
    )
    assert src.find(_at(1500.0), False, None) is None  # mid-cycle: not due
    fix = src.find(_at(1880.0), False, None)  # arrives about 1970 s: the release at 2000 s
    assert fix is not None and not fix.arrived
    assert fix.distance_m == pytest.approx(800.0)
    f = mem.lift_map.get(fix.feature_id)
    assert (f.x_m, f.y_m, f.strength_mps) == pytest.approx((800.0, 0.0, 1.8))
    # a mapped lift from now on, until the visit's window closes (240 s after the release)
    again = src.find(_at(1890.0), False, None)
    assert again.feature_id == fix.feature_id and len(mem.lift_map) == 1
    assert mem.lift_map.weight(f, 2235.0) > 0.0 >= mem.lift_map.weight(f, 2245.0)
    mem.lift_map.mark_rejected(fix.feature_id, 1990.0)  # searched for, not found
    assert src.find(_at(2000.0), False, None) is None  # the map's rejection holds it off
    # without the rule the same memory offers nothing
    rho1 = MappedLift(
        STRATEGIES["proposed-rho1"], mem.lift_map, TH, POLAR, lambda *a: False, lambda *a: None
    )
    assert rho1.find(_at(1880.0), False, None) is None


def test_the_go_no_go_rule_still_applies():
    mem = _memory("proposed-recurrence")
    for t in (0.0, 1000.0):  # weak lift, below w_c_min
        mem.lift_map.remove(mem.first_turn_done(800.0, 0.0, 0.2, 70.0, t, kept=True))
    src = MappedLift(
        STRATEGIES["proposed-recurrence"],
        mem.lift_map,
        TH,
        POLAR,
        lambda *a: False,
        lambda *a: None,
        recurrence=mem.recurrence,
    )
    assert src.find(_at(1880.0, alt_m=TH.z_m + 50.0), False, None) is None  # above Z: too weak
    assert src.find(_at(1880.0, alt_m=TH.z_m - 50.0), False, None) is not None  # lift needed
