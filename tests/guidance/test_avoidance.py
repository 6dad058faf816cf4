"""The short-horizon separation check on hand-built encounters."""

from __future__ import annotations

import math

import numpy as np
import pytest
from shapely.geometry import box

from skysurf.guidance.avoidance import (
    AvoidanceConfig,
    min_distances,
    own_tracks,
    predictions,
    resolve,
)
from skysurf.interfaces.traffic import Track

CFG = AvoidanceConfig(r_safe_m=30.0, turn_rate_rad_s=0.35, speeds_mps=(7.5, 8.3, 11.0))


def test_a_straight_track_and_a_circle_are_predicted_exactly():
    t = np.array([0.0, 10.0])
    (line,) = predictions([Track(0.0, 0.0, 500.0, math.pi / 2, 10.0, -1.0)], t)
    np.testing.assert_allclose(line[-1], [100.0, 0.0, 490.0], atol=1e-9)
    w = 0.5  # a right turn: both hypotheses (the turn, and straight on)
    circ, straight = predictions([Track(0.0, 0.0, 500.0, 0.0, 10.0, 0.0, w)], t)
    centre = np.array([10.0 / w, 0.0])  # turning right from north: the centre lies east
    assert np.hypot(*(circ[-1, :2] - centre)) == pytest.approx(10.0 / w)
    np.testing.assert_allclose(straight[-1], [0.0, 100.0, 500.0], atol=1e-9)


def test_own_tracks_turn_onto_the_heading_then_fly_straight():
    cfg = AvoidanceConfig(turn_rate_rad_s=0.5, lag_s=0.0, horizon_s=20.0)
    (tr,) = own_tracks(
        Track(0.0, 0.0, 500.0, 0.0, 10.0, 0.0), np.array([math.pi / 2]), np.array([10.0]), cfg
    )
    # a quarter turn at 0.5 rad/s takes pi s; afterwards the track runs due east
    assert tr[-1, 1] == pytest.approx(tr[10, 1], abs=1e-9)
    assert tr[-1, 0] - tr[10, 0] == pytest.approx(10.0 * (20.0 - 10.0), rel=1e-9)


def test_the_preferred_heading_is_kept_when_it_is_safe():
    own = Track(0.0, 0.0, 500.0, 0.0, 8.3, -0.6)
    far = Track(2000.0, 0.0, 500.0, math.pi, 8.3, -0.6)
    r = resolve(own, [far], 0.0, 8.3, CFG)
    assert r.safe and r.heading_rad == 0.0 and r.airspeed_mps == 8.3


def test_a_head_on_encounter_is_resolved_to_the_right_with_r_safe():
    own = Track(0.0, 0.0, 500.0, 0.0, 8.3, -0.6)
    other = Track(0.0, 300.0, 500.0, math.pi, 8.3, -0.6)
    straight = own_tracks(own, np.array([0.0]), np.array([8.3]), CFG)
    assert min_distances(straight, predictions([other], np.arange(0.0, 31.0)))[0] < 5.0
    r = resolve(own, [other], 0.0, 8.3, CFG)
    assert r.safe and r.min_distance_m >= CFG.separation_m
    assert 0.0 < r.heading_rad < math.pi  # a turn to the right (east)


def test_the_stand_on_glider_holds_its_course_until_the_last_moment():
    """Head-on, 300 m apart (closing at 16.6 m/s, 18 s to the meeting): the glider that gives
    way turns; the one with right of way holds its heading for it beyond ``stand_on_s`` and
    acts once the conflict is within it."""
    own = Track(0.0, 0.0, 500.0, 0.0, 8.3, -0.6)
    other = Track(0.0, 300.0, 500.0, math.pi, 8.3, -0.6)
    yielding = resolve(own, [other], 0.0, 8.3, CFG)  # ``other`` has right of way
    assert yielding.heading_rad != 0.0
    standing = resolve(own, [], 0.0, 8.3, CFG, give_way=[other])
    assert standing.heading_rad == 0.0 and standing.airspeed_mps == 8.3
    close = other._replace(y_m=120.0)  # 7 s to the meeting
    last = resolve(own, [], 0.0, 8.3, CFG, give_way=[close])
    assert last.heading_rad != 0.0  # the last moment: it acts too
    assert predictions([other], np.arange(0.0, 31.0), until_s=10.0)[0, 11:].max() == np.inf


def test_an_escape_into_a_keep_out_is_refused():
    own = Track(0.0, 0.0, 500.0, 0.0, 8.3, -0.6)
    other = Track(0.0, 300.0, 500.0, math.pi, 8.3, -0.6)
    east = box(20.0, -500.0, 1000.0, 500.0)  # everything to the right is a zone
    r = resolve(own, [other], 0.0, 8.3, CFG, no_go=east)
    tr = own_tracks(own, np.array([r.heading_rad]), np.array([r.airspeed_mps]), CFG)[0]
    assert r.safe and (tr[:, 0] < 20.0).all()


def test_inside_a_keep_out_margin_the_escape_leads_out_not_in():
    """Already 10 m inside a zone's 60 m keep-out margin (zone: x > 50): every candidate
    starts in the margin, none may enter the zone, and the one chosen leaves the margin."""
    from shapely.geometry import box as _box

    own = Track(0.0, 0.0, 500.0, 0.0, 8.3, -0.6)
    other = Track(0.0, 300.0, 500.0, math.pi, 8.3, -0.6)
    zone = _box(50.0, -2000.0, 3000.0, 2000.0)
    r = resolve(own, [other], 0.0, 8.3, CFG, keep_out=zone.buffer(60.0), no_go=zone.buffer(12.0))
    tr = own_tracks(own, np.array([r.heading_rad]), np.array([r.airspeed_mps]), CFG)[0]
    assert r.safe and (tr[:, 0] < 38.0).all() and tr[-1, 0] < -10.0


def test_the_previous_evasion_is_kept_while_it_stays_safe():
    own = Track(0.0, 0.0, 500.0, 0.0, 8.3, -0.6)
    other = Track(0.0, 300.0, 500.0, math.pi, 8.3, -0.6)
    first = resolve(own, [other], 0.0, 8.3, CFG)
    left = first._replace(heading_rad=(-first.heading_rad) % (2 * math.pi))
    again = resolve(own, [other], 0.0, 8.3, CFG, previous=left)
    assert again.heading_rad == pytest.approx(left.heading_rad)


@pytest.mark.parametrize(
    "other",
    [
        Track(17.0, 0.0, 500.0, 0.0, 8.3, -0.6),  # side by side, 17 m to the east
        Track(0.0, 16.0, 504.0, 0.0, 8.3, -0.6),  # in trail, 16 m ahead and 4 m higher
    ],
    ids=["abreast", "in-trail"],
)
def test_inside_the_separation_the_escape_opens_the_gap_not_a_parallel_track(other):
    """Already inside R_safe on a parallel co-altitude track (the no_fly sweep's
    non-cooperative seed 8): every candidate shares the closest point now, so a minimum over
    the horizon ranks them all equal. The escape must turn away and open the gap beyond the
    separation within the horizon, not stay parallel at the preferred heading."""
    own = Track(0.0, 0.0, 500.0, 0.0, 8.3, -0.6)
    r = resolve(own, [other], 0.0, 8.3, CFG)
    assert not r.safe
    heading_off = abs((r.heading_rad + math.pi) % (2 * math.pi) - math.pi)
    assert heading_off > math.radians(30.0)
    tr = own_tracks(own, np.array([r.heading_rad]), np.array([r.airspeed_mps]), CFG)
    d = np.hypot(*(tr[0, -1, :2] - predictions([other], np.arange(0.0, 31.0))[0, -1, :2]))
    assert d > CFG.separation_m
    parallel = own_tracks(own, np.array([0.0]), np.array([8.3]), CFG)
    d_par = np.hypot(*(parallel[0, -1, :2] - predictions([other], np.arange(0.0, 31.0))[0, -1, :2]))
    assert d_par < CFG.r_safe_m  # the track it must not keep


def test_an_evasion_is_given_up_only_when_the_preferred_heading_clears_with_room():
    """Hysteresis (the no_fly sweep's semi-cooperative seed 2: two gliders head-on, each
    dropping its evasion the moment the preferred heading looked safe and taking one up again
    a second later, closed to 7.6 m). A parallel track 55 m off clears the separation (50 m)
    but not by release_m (15 m): the evasion under way is kept; 70 m off, it is released."""
    own = Track(0.0, 0.0, 500.0, 0.0, 8.3, -0.6)
    evasion = resolve(own, [], 0.0, 8.3, CFG)._replace(heading_rad=math.radians(330.0))
    near = Track(55.0, 0.0, 500.0, 0.0, 8.3, -0.6)
    assert resolve(own, [near], 0.0, 8.3, CFG).heading_rad == 0.0  # no evasion under way
    kept = resolve(own, [near], 0.0, 8.3, CFG, previous=evasion)
    assert kept.safe and kept.heading_rad == pytest.approx(evasion.heading_rad)
    clear = Track(70.0, 0.0, 500.0, 0.0, 8.3, -0.6)
    assert resolve(own, [clear], 0.0, 8.3, CFG, previous=evasion).heading_rad == 0.0
