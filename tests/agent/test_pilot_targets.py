"""Alg. 1's target rules in the pilot: update every delta_t, only within tau_t of first sight."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from shapely.geometry import box

from skysurf.agent.messages import FootprintMessage, TargetMessage
from skysurf.agent.pilot import Pilot, PilotConfig
from skysurf.cooperation.strategies import MISSION_KINDS, STRATEGIES
from skysurf.guidance.polar_model import PolarModel
from skysurf.interfaces.state import SensedState
from skysurf.interfaces.traffic import Track
from skysurf.sensors.camera import CameraObservation

SHARES_MISSION = replace(STRATEGIES["non-cooperative"], shares=MISSION_KINDS)
POLAR = PolarModel((7.0, 8.0, 10.0, 12.0), (0.48, 0.50, 0.68, 1.05), 6.8)


def state(t_s: float) -> SensedState:
    return SensedState(t_s, 500.0, 500.0, 500.0, 9.0, 0.0, 9.0, -0.5, *([0.0] * 11), 0.0, 1.0)


def test_target_updates_follow_delta_t_and_tau_t():
    p = Pilot(
        1,
        PilotConfig(tau_t_s=30.0, delta_t_s=10.0),
        POLAR,
        box(0, 0, 2000, 2000),
        np.random.default_rng(0),
    )
    updates = []
    for t in range(1, 61):
        cam = CameraObservation(float(t), 280.0, (7,), ((520.0, 510.0),))
        p.memory.sense_targets(state(float(t)), cam)
        updates.append(p.mission_map_updates(7)[1])
    assert sorted(set(updates)) == [1.0, 11.0, 21.0, 31.0]  # every 10 s, none after tau_t
    assert p.mission_map.monitored_s(7) == 31.0
    assert 7 in p.mission_map.detected_ids


def test_shared_mission_updates_merge_into_another_pilots_map():
    region = box(0, 0, 2000, 2000)
    a = Pilot(1, PilotConfig(strategy=SHARES_MISSION), POLAR, region, np.random.default_rng(0))
    b = Pilot(2, PilotConfig(strategy=SHARES_MISSION), POLAR, region, np.random.default_rng(1))
    cam = CameraObservation(5.0, 280.0, (7,), ((520.0, 510.0),))
    a.memory.sense_targets(state(5.0), cam)
    items = a.take_mission_outbox()
    assert items == [
        FootprintMessage(500.0, 500.0, 280.0, 5.0),
        TargetMessage(7, 520.0, 510.0, 5.0),
    ]
    assert a.take_mission_outbox() == []
    assert 7 not in b.mission_map.detected_ids
    idle_before = b.mission_map.idleness_s(10.0).copy()
    b.receive_mission(items, sender=1)
    assert 7 in b.mission_map.detected_ids and b.mission_map_updates(7) == (5.0, 5.0)
    assert (b.mission_map.idleness_s(10.0) <= idle_before).all()
    assert (b.mission_map.idleness_s(10.0) < idle_before).any()  # a's footprint counts for b


def test_a_pilot_that_does_not_share_sends_nothing():
    p = Pilot(1, PilotConfig(), POLAR, box(0, 0, 2000, 2000), np.random.default_rng(0))
    p.memory.sense_targets(state(5.0), CameraObservation(5.0, 280.0, (7,), ((520.0, 510.0),)))
    assert p.take_mission_outbox() == [] and p.take_outbox() == []


def _low(t_s: float) -> SensedState:
    return SensedState(t_s, 500.0, 500.0, 300.0, 9.0, 0.0, 9.0, -0.5, *([0.0] * 11), 0.0, 1.0)


def test_the_local_decision_weighs_mapped_lifts_with_the_xi_metrics():
    """Lift needed (below Z), three mapped lifts: the nearest (weak, old) is the status quo,
    one 100 m farther is much stronger and fresher, one far, weak and old is dominated. The
    Sec. 4.2 choice takes the strong one and drops the dominated one; a lone candidate needs
    no choice."""
    region = box(0, 0, 3000, 3000)
    p = Pilot(1, PilotConfig(), POLAR, region, np.random.default_rng(0))
    t = 500.0
    near = p.lift_map.add(900.0, 500.0, 0.8, 60.0, t - 300.0, last_entered_s=t - 300.0)
    strong = p.lift_map.add(500.0, 1000.0, 3.0, 60.0, t - 100.0, last_entered_s=t - 200.0)
    p.lift_map.add(1500.0, 500.0, 0.6, 60.0, t - 400.0, last_entered_s=t - 400.0)
    d, at = p._mapped_lift(_low(t))
    assert p._target_feature == strong and not at and d == pytest.approx(500.0)
    choice = p.lift_source.last_choice
    assert choice.action == f"lift {strong}" and choice.xi.shape == (3, 5)
    assert choice.dominated.tolist() == [False, False, True]
    assert "status quo 'lift 1'" in choice.reason and near == 1
    p2 = Pilot(1, PilotConfig(), POLAR, region, np.random.default_rng(0))
    only = p2.lift_map.add(900.0, 500.0, 0.6, 60.0, t - 300.0, last_entered_s=t - 300.0)
    p2._mapped_lift(_low(t))
    assert p2._target_feature == only and p2.lift_source.last_choice is None


def test_a_mapped_lift_another_glider_circles_in_at_this_height_is_taken():
    p = Pilot(1, PilotConfig(), POLAR, box(0, 0, 3000, 3000), np.random.default_rng(0))
    t = 500.0
    fid = p.lift_map.add(900.0, 500.0, 2.0, 60.0, t - 100.0, last_entered_s=t - 300.0)
    assert p._mapped_lift(_low(t))[0] is not None and p._target_feature == fid
    circling = Track(910.0, 520.0, 310.0, 0.0, 8.0, 1.0, 0.5, 2, t, True, t - 60.0)
    p.receive_traffic([circling])
    assert p._mapped_lift(_low(t)) == (None, False)
    p.receive_traffic([circling._replace(z_m=380.0)])  # 80 m above: room to stack below
    assert p._mapped_lift(_low(t))[0] is not None


def test_above_z_only_a_lift_expected_worth_a_climb_is_a_candidate():
    """Above Z a glider heads for a mapped lift only if its expected strength reaches w_c_min
    (Alg. 1's V_w != 0 read as "worth a climb"); below Z (lift needed) a weak one will do. The
    situation carries the expected altitude gain (Z_max less the arrival altitude)."""
    p = Pilot(1, PilotConfig(), POLAR, box(0, 0, 3000, 3000), np.random.default_rng(0))
    t = 500.0
    p.lift_map.add(900.0, 500.0, 0.3, 60.0, t - 60.0, last_entered_s=t - 300.0)
    assert p._mapped_lift(state(t)) == (None, False)  # 500 m: above Z, too weak
    assert p._mapped_lift(_low(t))[0] == pytest.approx(400.0)  # 300 m: needed, taken
    p.lift_map.add(500.0, 1100.0, 2.5, 60.0, t - 60.0, last_entered_s=t - 300.0)
    sit = p._situation(state(t))
    assert sit.mapped_lift_dist_m == pytest.approx(600.0)
    v = POLAR.best_glide_mps
    expected = 1000.0 - (500.0 - 600.0 * POLAR.sink_mps_at(v) / v)
    assert sit.mapped_lift_gain_m == pytest.approx(expected) and 500.0 < expected < 560.0


def test_no_lift_is_headed_for_that_could_not_be_circled_clear_of_a_zone():
    """A thermal over (or beside) a no-fly zone is no candidate: neither for the oracle, told
    of it by the sim, nor as a mapped lift; a clear one farther away is taken instead."""
    zone = box(800.0, 400.0, 1000.0, 600.0)
    region = box(0, 0, 3000, 3000)
    t = 500.0
    oracle = Pilot(
        1,
        PilotConfig(strategy=STRATEGIES["oracle"], no_fly=(zone,)),
        POLAR,
        region,
        np.random.default_rng(0),
    )
    oracle.set_truth(((900.0, 500.0, 80.0, 3.5, 500.0), (500.0, 1300.0, 80.0, 2.0, 500.0)))
    d, _ = oracle._mapped_lift(_low(t))
    f = oracle.lift_map.get(oracle._target_feature)
    assert (f.x_m, f.y_m) == (500.0, 1300.0) and d == pytest.approx(800.0)
    p = Pilot(1, PilotConfig(no_fly=(zone,)), POLAR, region, np.random.default_rng(0))
    p.lift_map.add(790.0, 500.0, 2.5, 60.0, t - 60.0, last_entered_s=t - 300.0)  # at the edge
    assert p._mapped_lift(_low(t)) == (None, False)
    clear = p.lift_map.add(500.0, 1300.0, 1.0, 60.0, t - 60.0, last_entered_s=t - 300.0)
    assert p._mapped_lift(_low(t))[0] == pytest.approx(800.0) and p._target_feature == clear


def test_a_searching_orbit_circles_inside_the_mapped_lift():
    """Arrived at a mapped lift without meeting it, the glider orbits the mapped centre at
    half the lift's radius (inside its core: w > 0 only within r_w), never tighter than a
    turn at the circling bank."""
    from skysurf.agent.states import SoarState
    from skysurf.guidance.centring import turn_radius_m

    p = Pilot(1, PilotConfig(), POLAR, box(0, 0, 3000, 3000), np.random.default_rng(0))
    t = 500.0
    fid = p.lift_map.add(900.0, 500.0, 2.0, 80.0, t - 60.0, last_entered_s=t - 300.0)
    p._mapped_lift(_low(t))
    assert p._target_feature == fid
    p._switch(_low(t), SoarState.SEARCHING_ORBIT, "test")
    assert p._orbit.centre_xy == (900.0, 500.0) and p._orbit.radius_m == pytest.approx(40.0)
    small = p.lift_map.add(2000.0, 2000.0, 2.0, 10.0, t - 60.0, last_entered_s=t - 300.0)
    p._target_feature = small
    p._switch(_low(t), SoarState.FOLLOW_COVERAGE, "test")
    p._switch(_low(t), SoarState.SEARCHING_ORBIT, "test")
    floor = turn_radius_m(POLAR.best_glide_mps, p.cfg.circle_bank_rad)
    assert p._orbit.radius_m == pytest.approx(floor) and floor > 5.0


def test_the_oracle_leaves_a_thermal_to_a_glider_circling_there_at_its_height():
    """Told of every thermal, the oracle still keeps the stacking rule: a thermal another
    glider circles in within the band of this height is no candidate (it churned between
    going there and being told there was no room, 10 m from the other glider)."""
    p = Pilot(
        1,
        PilotConfig(strategy=STRATEGIES["oracle"]),
        POLAR,
        box(0, 0, 3000, 3000),
        np.random.default_rng(0),
    )
    t = 500.0
    p.set_truth(((900.0, 500.0, 80.0, 3.5, 500.0), (500.0, 1300.0, 80.0, 2.0, 500.0)))
    p._mapped_lift(_low(t))
    f = p.lift_map.get(p._target_feature)
    assert (f.x_m, f.y_m) == (900.0, 500.0)  # the strongest
    circling = Track(910.0, 520.0, 310.0, 0.0, 8.0, 1.0, 0.5, 2, t, True, t - 60.0)
    p.receive_traffic([circling])
    p._mapped_lift(_low(t))
    f = p.lift_map.get(p._target_feature)
    assert (f.x_m, f.y_m) == (500.0, 1300.0)  # the other one
