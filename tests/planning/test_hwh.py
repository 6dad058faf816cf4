"""HwH (Alg. 3): visibility, predicted occupancy, conflicts, evasions, zones never entered.

The zones are handed to the planner as the world's NoFlyZones (as skysurf.sim will); the test
may import both sides.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from skysurf.interfaces.traffic import Track
from skysurf.planning.hwh import HwHConfig, HwHPlanner, TimedPath, predict
from skysurf.world.nofly import NoFlyZones, random_irregular_zones

V = 12.0


def cfg(**kw) -> HwHConfig:
    base = dict(bank_max_rad=math.radians(30.0), v_min_mps=9.0, v_max_mps=16.0, v_cruise_mps=V)
    base.update(kw)
    return HwHConfig.from_bank(**base)


def square(cx: float, cy: float, half: float) -> list[tuple[float, float]]:
    return [
        (cx - half, cy - half),
        (cx + half, cy - half),
        (cx + half, cy + half),
        (cx - half, cy + half),
    ]


# ----------------------------------------------------------------------------- configuration


def test_turn_rate_from_bank():
    c = cfg()
    assert c.turn_rate_max_rad_s == pytest.approx(9.80665 * math.tan(math.radians(30)) / V)
    assert c.visibility == c.horizon_m == 500.0
    assert c.margin_m == c.r_safe_m == 30.0
    assert c.speeds()[0] == V and c.speeds().min() == 9.0 and c.speeds().max() == 16.0


@pytest.mark.parametrize(
    "bad",
    [dict(v_min_mps=20.0), dict(hop_s=0.7), dict(r_safe_m=-1.0), dict(visibility_m=0.0)],
)
def test_config_rejects_impossible_values(bad):
    with pytest.raises(ValueError):
        cfg(**bad)


# ----------------------------------------------------------------------------- prediction


def test_straight_prediction():
    occ = Track(0.0, 0.0, 100.0, math.pi / 2, 10.0, climb_mps=1.0)
    p = predict(occ, np.array([0.0, 5.0]))
    np.testing.assert_allclose(p, [[0, 0, 100], [50, 0, 105]], atol=1e-9)


def test_circling_occupant_is_predicted_on_its_circle():
    w = 0.3  # right turn, rad/s
    occ = Track(100.0, 200.0, 500.0, 0.0, 12.0, climb_mps=0.5, turn_rate_rad_s=w)
    radius = 12.0 / w
    centre = np.array([100.0 + radius, 200.0])  # heading north, turning right: centre east
    t = np.linspace(0.0, 60.0, 121)
    p = predict(occ, t)
    np.testing.assert_allclose(np.hypot(*(p[:, :2] - centre).T), radius, rtol=1e-9)
    np.testing.assert_allclose(predict(occ, [2 * math.pi / w])[0, :2], [100.0, 200.0], atol=1e-9)
    np.testing.assert_allclose(p[:, 2], 500.0 + 0.5 * t)


# ----------------------------------------------------------------------------- visibility


def test_visibility_of_destination_and_zones():
    zones = NoFlyZones([square(0.0, 300.0, 50.0), square(0.0, 3000.0, 50.0)])
    pl = HwHPlanner(cfg(), zones)
    assert pl.visible_zones(0.0, 0.0) == (0,)  # the far zone is beyond the 500 m range
    assert not pl.destination_visible((0.0, 0.0), (0.0, 600.0))  # the near zone blocks it
    assert pl.destination_visible((200.0, 0.0), (200.0, 600.0))  # 150 m beside it: clear
    # the far zone blocks the leg but is not perceived from here
    assert pl.destination_visible((0.0, 1500.0), (0.0, 4000.0))
    assert not pl.destination_visible((0.0, 2600.0), (0.0, 4000.0))


def test_free_hop_goes_straight():
    pl = HwHPlanner(cfg(), None)
    own = Track(0.0, 0.0, 300.0, 0.0, V)
    hop = pl.next_hop(own, (0.0, 2000.0, 300.0), [])
    assert hop.reason == "free" and not hop.conflict
    assert hop.heading_rad == pytest.approx(0.0, abs=1e-9)
    assert hop.airspeed_mps == V


def test_hop_heading_is_turn_rate_limited():
    c = cfg()
    pl = HwHPlanner(c, None)
    own = Track(0.0, 0.0, 300.0, 0.0, V)
    hop = pl.next_hop(own, (0.0, -2000.0, 300.0), [])  # behind: a full turn is needed
    assert abs(hop.heading_rad) == pytest.approx(c.turn_rate_max_rad_s * c.hop_s, rel=1e-9)


def test_route_around_a_zone_takes_a_corner():
    zones = NoFlyZones([square(0.0, 300.0, 100.0)])
    pl = HwHPlanner(cfg(), zones)
    hop = pl.next_hop(Track(0.0, 0.0, 300.0, 0.0, V), (0.0, 800.0, 300.0), [])
    assert hop.reason == "route" and not hop.conflict
    tx, ty, _ = hop.target_xyz
    assert abs(tx) > 100.0  # a corner of the inflated zone, beside it
    assert zones.distance(tx, ty) >= 30.0


# ----------------------------------------------------------------------------- conflicts


def test_head_on_conflict_is_detected_and_evaded():
    """An intruder that holds its course straight at us: the first hop turns away (within the
    turn-rate limit), and replanning every hop keeps R_safe from it all the way past."""
    c = cfg()
    pl = HwHPlanner(c, None)
    own = Track(0.0, 0.0, 300.0, 0.0, V)
    other = Track(0.0, 400.0, 300.0, math.pi, V)  # coming straight at us
    hop = pl.next_hop(own, (0.0, 2000.0, 300.0), [other])
    assert hop.conflict and hop.reason == "evade"
    assert 0.1 < abs(hop.heading_rad) <= c.turn_rate_max_rad_s * c.hop_s + 1e-9
    closest = math.inf
    for _ in range(round(40.0 / c.hop_s)):  # 40 s: the intruder is long past
        hop = pl.next_hop(own, (0.0, 2000.0, 300.0), [other])
        for s in np.linspace(0.0, c.hop_s, 11):
            mine = (
                own.x_m + s * hop.airspeed_mps * math.sin(hop.heading_rad),
                own.y_m + s * hop.airspeed_mps * math.cos(hop.heading_rad),
            )
            theirs = predict(other, [s])[0]
            closest = min(closest, math.hypot(mine[0] - theirs[0], mine[1] - theirs[1]))
        own, other = _fly(own, hop, c.hop_s), predict_occupant(other, c.hop_s)
    assert closest >= c.r_safe_m
    assert own.y_m > other.y_m + 100.0  # and we went on past it


def test_no_conflict_when_separated_in_altitude_or_far():
    pl = HwHPlanner(cfg(), None)
    own = Track(0.0, 0.0, 300.0, 0.0, V)
    above = Track(0.0, 400.0, 400.0, math.pi, V)  # 100 m above: 3-D distance > R_safe
    far = Track(3000.0, 0.0, 300.0, 0.0, V)
    for other in (above, far):
        hop = pl.next_hop(own, (0.0, 2000.0, 300.0), [other])
        assert not hop.conflict and hop.reason == "free"


def test_the_gate_says_when_next_hop_could_see_a_conflict():
    """may_conflict is next_hop's own reach test: when it is False, next_hop flies the free
    straight leg (the pilot skips the call); head-on within reach it is True."""
    pl = HwHPlanner(cfg(), None)
    own = Track(0.0, 0.0, 300.0, 0.0, V)
    dest = (0.0, 2000.0, 300.0)
    head_on = Track(0.0, 400.0, 300.0, math.pi, V)
    far = Track(3000.0, 0.0, 300.0, 0.0, V)
    leaving = Track(0.0, -1200.0, 300.0, math.pi, V)  # behind and flying away
    assert not pl.may_conflict(own, [])
    assert pl.may_conflict(own, [head_on]) and pl.may_conflict(own, [far, head_on])
    for others in ([far], [leaving], [far, leaving]):
        assert not pl.may_conflict(own, others)
        assert pl.next_hop(own, dest, others) == pl.next_hop(own, dest, [])


def test_recorded_track_on_the_route_is_a_conflict():
    pl = HwHPlanner(cfg(), None)
    own = Track(0.0, 0.0, 300.0, 0.0, V)
    track = np.array([[x, 150.0, 300.0] for x in np.linspace(-20.0, 20.0, 5)])
    hop = pl.next_hop(own, (0.0, 2000.0, 300.0), [], recorded=[track])
    assert hop.conflict


def predict_occupant(occ: Track, dt: float) -> Track:
    """The occupant dt later on its predicted (straight or circling) track."""
    x, y, z = predict(occ, [dt])[0]
    return occ._replace(
        x_m=float(x),
        y_m=float(y),
        z_m=float(z),
        heading_rad=occ.heading_rad + occ.turn_rate_rad_s * dt,
    )


def _fly(occ: Track, hop, dt: float) -> Track:
    """Kinematic step: turn to the hop's heading (it is already turn-rate limited), fly dt."""
    psi = hop.heading_rad
    v = hop.airspeed_mps
    return Track(
        occ.x_m + v * dt * math.sin(psi),
        occ.y_m + v * dt * math.cos(psi),
        occ.z_m,
        psi,
        v,
        0.0,
        (psi - occ.heading_rad) / dt,
    )


def test_head_on_encounter_resolved_with_safe_separation():
    c = cfg()
    pl = HwHPlanner(c, None)
    a = Track(0.0, 0.0, 300.0, 0.0, V)
    b = Track(0.0, 1200.0, 300.0, math.pi, V)
    dest_a, dest_b = (0.0, 2400.0, 300.0), (0.0, -1200.0, 300.0)
    closest = math.inf
    conflicts = 0
    for _ in range(200):
        ha = pl.next_hop(a, dest_a, [b])
        hb = pl.next_hop(b, dest_b, [a])
        conflicts += ha.conflict + hb.conflict
        # check separation finely within the step (both fly straight over it)
        for s in np.linspace(0.0, 1.0, 11):
            pa = np.array(
                [
                    a.x_m + s * ha.airspeed_mps * math.sin(ha.heading_rad),
                    a.y_m + s * ha.airspeed_mps * math.cos(ha.heading_rad),
                ]
            )
            pb = np.array(
                [
                    b.x_m + s * hb.airspeed_mps * math.sin(hb.heading_rad),
                    b.y_m + s * hb.airspeed_mps * math.cos(hb.heading_rad),
                ]
            )
            closest = min(closest, float(np.hypot(*(pa - pb))))
        a, b = _fly(a, ha, c.hop_s), _fly(b, hb, c.hop_s)
    assert conflicts > 0
    assert closest >= c.r_safe_m
    assert a.y_m > 1200.0 and b.y_m < 0.0  # both went on past each other


def test_plan_path_avoids_an_earlier_timed_path():
    c = cfg(v_min_mps=V, v_max_mps=V)  # the benchmark's one airspeed
    pl = HwHPlanner(c, None)
    first = TimedPath.from_xyz([[0.0, 2000.0, 300.0], [0.0, -500.0, 300.0]], V)  # head-on
    p = pl.plan_path((0.0, 0.0, 300.0), 0.0, (0.0, 2000.0, 300.0), 100.0, [first])
    assert p.reached and p.conflicts > 0
    q = first.positions_at(p.t_s)
    d = np.linalg.norm(p.xyz_m - q, axis=1)
    assert np.nanmin(d) >= c.r_safe_m


# ----------------------------------------------------------------------------- zones


def test_paths_never_enter_a_zone_or_its_margin():
    rng = np.random.default_rng(5)
    zones = random_irregular_zones(rng, 10, (800.0, 1400.0, 5200.0, 4600.0), gap_m=20.0)
    c = cfg(v_min_mps=V, v_max_mps=V)
    for vis in (None, 1e5):
        pl = HwHPlanner(HwHConfig(**{**c.__dict__, "visibility_m": vis}), zones)
        for start in ((1000.0, 400.0, 300.0), (3000.0, 400.0, 300.0), (5000.0, 400.0, 300.0)):
            heading = math.atan2(3000.0 - start[0], 5600.0 - start[1])
            p = pl.plan_path(start, heading, (3000.0, 5600.0, 300.0), 100.0)
            assert p.reached, p.reason
            assert zones.length_inside(p.xyz_m) == 0.0
            assert zones.length_inside(p.xyz_m, c.margin_m - 1e-6) == 0.0
            steps = np.linalg.norm(np.diff(p.xyz_m[:, :2], axis=0), axis=1)
            assert steps.max() <= V * c.step_s + 1e-9


def test_a_destination_inside_a_zone_is_replaced_by_the_nearest_clear_point():
    """A goal inside a zone (a thermal someone reported over it) must not pull the glider
    in: HwH heads for the nearest point clear of the margin instead."""
    zones = NoFlyZones([square(0.0, 400.0, 100.0)])
    pl = HwHPlanner(cfg(), zones)
    assert pl.clear_destination(300.0, 0.0) == (300.0, 0.0)  # clear: kept
    x, y = pl.clear_destination(0.0, 330.0)  # inside: the nearest clear point, south of it
    assert 30.0 <= zones.distance(x, y) < 32.0 and y < 300.0 - 29.0
    own = Track(0.0, 0.0, 300.0, 0.0, V)
    hop = pl.next_hop(own, (0.0, 330.0, 300.0), [])
    assert zones.distance(*hop.target_xyz[:2]) >= 30.0
    assert pl.next_hop(own, (x, y, 300.0), []) == hop


def test_inside_a_margin_the_glider_escapes():
    zones = NoFlyZones([square(0.0, 0.0, 50.0)])
    pl = HwHPlanner(cfg(), zones)
    own = Track(0.0, 60.0, 300.0, 0.0, V)  # 10 m north of the zone: inside the margin
    hop = pl.next_hop(own, (0.0, -1000.0, 300.0), [])
    assert hop.reason == "escape"
    assert abs(hop.heading_rad) < 1e-9  # straight on north, away from the zone
