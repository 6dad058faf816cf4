"""Unit tests of skysurf.maps: the lift map, the grids, the priority map and the roulette wheel."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from shapely.geometry import Polygon, box

from skysurf.maps.grids import (
    DEFAULT_PRIOR,
    Grid,
    LiftProbabilityGrid,
    MissionMap,
    priority_map,
    roulette_select,
)
from skysurf.maps.lift import LiftMap, decay_weight

C_MAX = 600.0

# --------------------------------------------------------------------------------------------
# decay weight
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("age_s", "expected"),
    [
        (0.0, 1.0),
        (C_MAX / 4, 0.75),
        (C_MAX / 2, 0.5),
        (C_MAX, 0.0),
        (1.5 * C_MAX, 0.0),
        (10 * C_MAX, 0.0),
        (-30.0, 1.0),
    ],
)
def test_decay_weight_values(age_s: float, expected: float) -> None:
    assert_allclose(decay_weight(age_s, C_MAX), expected, atol=1e-15)
    assert isinstance(decay_weight(age_s, C_MAX), float)


def test_decay_weight_broadcasts() -> None:
    ages = np.array([0.0, 150.0, 300.0, 600.0, 900.0])
    assert_allclose(decay_weight(ages, C_MAX), [1.0, 0.75, 0.5, 0.0, 0.0])


@pytest.mark.parametrize("c_max", [0.0, -1.0, math.inf, math.nan])
def test_decay_weight_rejects_bad_horizon(c_max: float) -> None:
    with pytest.raises(ValueError, match="c_max"):
        decay_weight(1.0, c_max)


# --------------------------------------------------------------------------------------------
# lift map
# --------------------------------------------------------------------------------------------


def test_lift_map_merge_updates_feature() -> None:
    m = LiftMap(c_max_s=C_MAX, merge_radius_m=150.0)
    a = m.add(1000.0, 1000.0, 1.5, 60.0, t_s=100.0)
    b = m.add(1100.0, 1000.0, 2.5, 80.0, t_s=160.0)  # 100 m away: the same updraft
    assert a == b == 1
    assert len(m) == 1
    f = m.get(a)
    assert_allclose([f.x_m, f.y_m, f.radius_m], [1050.0, 1000.0, 70.0])
    assert f.strength_mps == 2.5  # the newer estimate
    assert f.first_seen_s == 100.0  # the older detection keeps the decay clock
    assert f.last_entered_s == 160.0
    assert f.n_obs == 2
    # a third report is weighted 1 against the 2 merged ones
    m.add(1200.0, 1000.0, 2.0, 70.0, t_s=200.0)
    assert_allclose(m.get(a).x_m, (2 * 1050.0 + 1200.0) / 3)


def test_lift_map_far_report_is_new_and_merge_takes_nearest() -> None:
    m = LiftMap(merge_radius_m=150.0)
    a = m.add(0.0, 0.0, 1.0, 50.0, t_s=0.0)
    b = m.add(250.0, 0.0, 1.0, 50.0, t_s=0.0)  # 250 m: another updraft
    assert (a, b) == (1, 2)
    c = m.add(140.0, 0.0, 1.0, 50.0, t_s=10.0)  # within 150 m of both, nearer to b
    assert c == b
    assert m.get(a).x_m == 0.0


def test_lift_map_does_not_merge_into_decayed_feature() -> None:
    m = LiftMap(c_max_s=C_MAX)
    a = m.add(0.0, 0.0, 1.0, 50.0, t_s=0.0)
    b = m.add(10.0, 0.0, 1.0, 50.0, t_s=C_MAX)  # the old one has weight 0 now
    assert a != b
    assert m.decay(C_MAX) == (a,)
    assert m.get(a) is None


def test_lift_map_decay_removes_only_dead_features() -> None:
    m = LiftMap(c_max_s=C_MAX)
    ids = [m.add(1000.0 * k, 0.0, 1.0, 50.0, t_s=100.0 * k) for k in range(4)]  # t0 0..300
    assert m.decay(650.0) == (ids[0],)  # age 650 >= c_max
    live = m.live(650.0)
    assert [f.id for f, _ in live] == ids[1:]
    assert_allclose([w for _, w in live], [1 - 550 / C_MAX, 1 - 450 / C_MAX, 1 - 350 / C_MAX])
    assert m.decay(899.0) == (ids[1], ids[2])
    assert m.decay(899.0) == ()
    assert len(m) == 1


def test_lift_map_nearest() -> None:
    m = LiftMap()
    m.add(0.0, 0.0, 1.0, 50.0, t_s=0.0)
    m.add(1000.0, 0.0, 2.0, 50.0, t_s=0.0)
    m.add(-1000.0, 0.0, 3.0, 50.0, t_s=0.0)
    f, d, w = m.nearest(900.0, 0.0, t_s=300.0)
    assert (f.id, d, w) == (2, 100.0, 0.5)
    assert m.nearest(500.0, 0.0, t_s=0.0)[0].id == 1  # equidistant: the lower id
    assert m.nearest(500.0, 0.0, t_s=0.0, max_dist_m=499.0) is None
    assert m.nearest(500.0, 0.0, t_s=0.0, max_dist_m=500.0) is not None
    assert m.nearest(0.0, 0.0, t_s=C_MAX) is None  # all decayed
    assert LiftMap().nearest(0.0, 0.0, 0.0) is None


def test_lift_map_candidates() -> None:
    m = LiftMap(c_max_s=C_MAX)
    near = m.add(500.0, 0.0, 2.0, 50.0, t_s=0.0)
    nearer = m.add(-300.0, 0.0, 2.0, 50.0, t_s=0.0)
    far = m.add(3000.0, 0.0, 2.0, 50.0, t_s=0.0)
    recent = m.add(0.0, 700.0, 2.0, 50.0, t_s=0.0)
    m.mark_entered(recent, 100.0)

    def ids(t_s: float, min_age_s: float = 120.0) -> list[int]:
        return [f.id for f, _, _ in m.candidates(0.0, 0.0, t_s, 1500.0, min_age_s)]

    assert ids(150.0) == [nearer, near]  # nearest first; far too far, recent entered 50 s ago
    assert ids(220.0) == [nearer, near, recent]
    m.mark_rejected(nearer, 220.0, holdoff_s=100.0)
    assert m.is_rejected(nearer, 250.0)
    assert m.is_rejected_near(-250.0, 0.0, 250.0)
    assert not m.is_rejected_near(500.0, 0.0, 250.0)
    assert ids(250.0) == [near, recent]
    assert ids(320.0) == [nearer, near, recent]  # hold-off over
    m.mark_rejected(near, 320.0)  # default hold-off: c_max
    assert ids(500.0) == [nearer, recent]
    assert far not in ids(500.0)
    assert ids(C_MAX) == []


def test_lift_map_expected_strength_and_updates() -> None:
    m = LiftMap(c_max_s=C_MAX)
    a = m.add(0.0, 0.0, 2.0, 50.0, t_s=0.0)
    assert_allclose(m.expected_strength_mps(m.get(a), 150.0), 1.5)
    m.update_strength(a, 3.0, 200.0)
    assert m.get(a).strength_mps == 3.0
    assert m.get(a).last_entered_s == 200.0
    m.mark_exploited(a)
    assert m.get(a).exploited


def test_lift_map_shared_features_keep_their_origin() -> None:
    theirs = LiftMap()
    tid = theirs.add(0.0, 0.0, 2.0, 50.0, t_s=10.0)
    ours = LiftMap()
    oid = ours.add_feature(theirs.get(tid), t_s=20.0, sender="3")
    f = ours.get(oid)
    assert (f.source, f.first_seen_s, f.last_entered_s) == ("3", 10.0, 10.0)
    relay = LiftMap()
    assert relay.get(relay.add_feature(f, t_s=30.0, sender="5")).source == "3"
    # our own report of the same lift makes it ours, keeping the older decay clock
    ours.add(20.0, 0.0, 2.2, 50.0, t_s=40.0)
    f = ours.get(oid)
    assert (f.source, f.first_seen_s) == ("self", 10.0)
    with pytest.raises(ValueError, match="sender"):
        ours.add_feature(f, t_s=40.0, sender="self")
    # a relayed report that is already stale is ignored
    assert ours.add(5000.0, 0.0, 1.0, 50.0, t_s=1000.0, first_seen_s=0.0) is None


# --------------------------------------------------------------------------------------------
# grid
# --------------------------------------------------------------------------------------------

GRID = Grid((0.0, 0.0, 1000.0, 700.0), 200.0)  # 5 x 4 cells (the last row reaches y = 800)


def test_grid_shape_and_centres() -> None:
    assert GRID.shape == (4, 5)
    assert GRID.extent == (0.0, 0.0, 1000.0, 800.0)
    assert_allclose(GRID.centres_x, [100, 300, 500, 700, 900])
    assert_allclose(GRID.centres_y, [100, 300, 500, 700])
    c = GRID.centres_xy()
    assert c.shape == (4, 5, 2)
    assert_allclose(c[2, 3], [700.0, 500.0])
    assert GRID.centre(2, 3) == (700.0, 500.0)
    assert Grid.from_polygon(box(10, 20, 30, 40), 5.0).shape == (4, 4)


@pytest.mark.parametrize(
    ("x", "y", "cell"),
    [
        (0.0, 0.0, (0, 0)),
        (199.9, 199.9, (0, 0)),
        (200.0, 0.0, (0, 1)),  # a shared edge goes to the east/north cell
        (999.0, 10.0, (0, 4)),
        (1000.0, 800.0, (3, 4)),  # the outer edge: the last cell
        (510.0, 650.0, (3, 2)),
        (350.0, 420.0, (2, 1)),
    ],
)
def test_grid_index(x: float, y: float, cell: tuple[int, int]) -> None:
    assert GRID.index(x, y) == cell
    assert GRID.contains(x, y)


@pytest.mark.parametrize(("x", "y", "clipped"), [(-1.0, 10.0, (0, 0)), (1200.0, 900.0, (3, 4))])
def test_grid_index_outside(x: float, y: float, clipped: tuple[int, int]) -> None:
    assert not GRID.contains(x, y)
    with pytest.raises(ValueError, match="outside"):
        GRID.index(x, y)
    assert GRID.index(x, y, clip=True) == clipped


def test_grid_vectorised_indices() -> None:
    rows, cols, inside = GRID.indices([50.0, 450.0, -5.0], [50.0, 650.0, 5.0])
    assert_array_equal(rows, [0, 3, 0])
    assert_array_equal(cols, [0, 2, 0])
    assert_array_equal(inside, [True, True, False])


def test_grid_mask_inside_polygon() -> None:
    tri = Polygon([(0, 0), (1000, 0), (0, 800)])
    mask = GRID.mask_inside(tri)
    c = GRID.centres_xy()
    expected = c[..., 0] / 1000.0 + c[..., 1] / 800.0 <= 1.0
    assert_array_equal(mask, expected)
    assert mask.dtype == bool


@pytest.mark.parametrize("bounds", [(0, 0, 0, 10), (0, 0, 10, -1), (0, 0, math.nan, 1)])
def test_grid_rejects_bad_bounds(bounds) -> None:
    with pytest.raises(ValueError):
        Grid(bounds, 10.0)


# --------------------------------------------------------------------------------------------
# lift probability grid
# --------------------------------------------------------------------------------------------


def test_lift_probability_prior_and_encounters() -> None:
    g = LiftProbabilityGrid(GRID, tau_s=1800.0, prior=0.05)
    assert_allclose(g.probability(0.0), 1 - math.exp(-0.05))
    assert g.record_lift(350.0, 420.0, 100.0)
    assert g.record_lift(360.0, 430.0, 100.0)
    assert not g.record_lift(5000.0, 0.0, 100.0)  # outside the grid: ignored
    p = g.probability(100.0)
    assert_allclose(p[2, 1], 1 - math.exp(-2.05))
    assert_allclose(np.delete(p.ravel(), 2 * 5 + 1), 1 - math.exp(-0.05))
    # one time constant later the count fell by e
    assert_allclose(g.counts(1900.0)[2, 1], 2 * math.exp(-1.0))
    assert np.all((p >= 0) & (p <= 1))


def test_lift_probability_late_report_enters_decayed() -> None:
    g = LiftProbabilityGrid(GRID, tau_s=1000.0, prior=0.0)
    g.record_lift(50.0, 50.0, 2000.0)
    g.record_lift(50.0, 50.0, 1000.0)  # reported after the fact
    assert_allclose(g.counts(2000.0)[0, 0], 1.0 + math.exp(-1.0))
    with pytest.raises(ValueError, match="cannot evaluate"):
        g.counts(1500.0)


def test_lift_probability_prior_array() -> None:
    prior = np.zeros(GRID.shape)
    prior[1, 1] = 1.0
    p = LiftProbabilityGrid(GRID, prior=prior).probability(0.0)
    assert_allclose(p[1, 1], 1 - math.exp(-1.0))
    assert p[0, 0] == 0.0


# --------------------------------------------------------------------------------------------
# mission map
# --------------------------------------------------------------------------------------------


def test_mission_map_monitored_time_accounting() -> None:
    m = MissionMap(GRID, reacquire_s=60.0)
    table = [  # (target, t_s, dt_s)
        (7, 10.0, 1.0),
        (7, 11.0, 1.0),
        (3, 11.0, 1.0),
        (7, 12.0, 0.5),
        (7, 200.0, 1.0),  # re-acquired after a gap
        (3, 30.0, 1.0),
    ]
    for tid, t, dt in table:
        m.record_detection(tid, 100.0, 100.0, t, dt)
    assert m.detected_ids == (3, 7)
    assert m.monitored_s(7) == 3.5
    assert m.monitored_s(3) == 2.0
    assert m.monitored_s(99) == 0.0
    assert m.total_monitored_s == 5.5
    rec = m.target(7)
    assert (rec.first_seen_s, rec.last_seen_s, rec.n_acquisitions) == (10.0, 200.0, 2)
    assert m.target(3).n_acquisitions == 1


def test_mission_map_likelihood_counts_acquisitions_not_ticks() -> None:
    m = MissionMap(GRID, tau_s=1e9, prior=DEFAULT_PRIOR, reacquire_s=60.0)
    for k in range(30):  # 30 s of continuous monitoring of one target
        m.record_detection(1, 510.0, 650.0, float(k), 1.0)
    m.record_detection(2, 510.0, 650.0, 30.0, 1.0)
    lik = m.target_likelihood(30.0)
    assert_allclose(lik[3, 2], 1 - math.exp(-(DEFAULT_PRIOR + 2.0)))
    assert_allclose(lik[0, 0], 1 - math.exp(-DEFAULT_PRIOR))


def test_mission_map_idleness() -> None:
    m = MissionMap(GRID, t0_s=0.0)
    assert_allclose(m.idleness_s(50.0), 50.0)
    n = m.record_footprint(300.0, 300.0, 150.0, 100.0)
    seen = GRID.within(300.0, 300.0, 150.0)
    assert n == int(seen.sum()) == 1  # only the centre (300, 300) is within 150 m
    n = m.record_footprint(400.0, 400.0, 150.0, 120.0)
    assert n == 4  # centres (300|500, 300|500) are 141 m away
    idle = m.idleness_s(200.0)
    assert_allclose(idle[1, 1], 80.0)  # seen last at 120 s
    assert_allclose(idle[2, 2], 80.0)
    assert_allclose(idle[0, 0], 200.0)
    assert_allclose(m.idleness_s(100.0)[2, 2], 0.0)  # never negative
    # a footprint beyond the grid's edge only marks the cells it covers
    assert m.record_footprint(-1000.0, -1000.0, 100.0, 130.0) == 0
    assert m.record_footprint(1000.0, 800.0, 150.0, 140.0) == 1


# --------------------------------------------------------------------------------------------
# priority map
# --------------------------------------------------------------------------------------------


def _layers(shape=(4, 5)):
    return np.full(shape, 0.1), np.full(shape, 0.1), np.full(shape, 100.0)


@pytest.mark.parametrize("layer", [0, 1, 2])
def test_priority_map_is_shaped_by_each_layer(layer: int) -> None:
    layers = list(_layers())
    layers[layer] = layers[layer].copy()
    layers[layer][2, 3] = 0.9 if layer < 2 else 5000.0
    p = priority_map(*layers, weights=(1.0, 2.0, 0.5), idle_scale_s=1800.0)
    assert np.all(p >= 0.0) and np.all(p <= 1.0)
    assert np.unravel_index(np.argmax(p), p.shape) == (2, 3)
    # a zero weight removes the layer's influence
    w = [1.0, 2.0, 0.5]
    w[layer] = 0.0
    flat = priority_map(*layers, weights=tuple(w))
    assert_allclose(flat, flat[0, 0])


def test_priority_map_values_and_none_layers() -> None:
    lift, target, idle = _layers()
    p = priority_map(lift, target, idle, weights=(1.0, 1.0, 2.0), idle_scale_s=100.0)
    assert_allclose(p, (0.1 + 0.1 + 2 * (1 - math.exp(-1.0))) / 4)
    assert_allclose(priority_map(lift, None, None), 0.1)
    assert_allclose(priority_map(None, None, np.zeros((2, 2))), 0.0)
    assert np.all(priority_map(lift - 5.0, target, -idle) >= 0.0)  # clipped, never negative


@pytest.mark.parametrize(
    "kwargs",
    [
        {"weights": (1.0, -1.0, 1.0)},
        {"weights": (1.0, 1.0)},
        {"weights": (0.0, 0.0, 0.0)},
        {"idle_scale_s": 0.0},
    ],
)
def test_priority_map_rejects_bad_parameters(kwargs) -> None:
    with pytest.raises(ValueError):
        priority_map(*_layers(), **kwargs)


# --------------------------------------------------------------------------------------------
# roulette wheel
# --------------------------------------------------------------------------------------------

BIG = Grid((0.0, 0.0, 2000.0, 2000.0), 200.0)  # 10 x 10


def _wheel():
    rng = np.random.default_rng(123)
    prio = rng.random(BIG.shape)
    prio[0, :] = 0.0
    mask = np.ones(BIG.shape, dtype=bool)
    mask[:, :3] = False
    return prio, BIG.centres_xy(), mask


def test_roulette_same_seed_same_picks_and_seeds_differ() -> None:
    prio, centres, mask = _wheel()
    a = roulette_select(prio, centres, mask, 8, np.random.default_rng(7))
    b = roulette_select(prio, centres, mask, 8, np.random.default_rng(7))
    c = roulette_select(prio, centres, mask, 8, np.random.default_rng(8))
    assert a == b
    assert a != c
    assert len(set(a)) == 8  # distinct cells


def test_roulette_uses_only_the_given_generator() -> None:
    prio, centres, mask = _wheel()
    state = np.random.get_state()
    rng = np.random.default_rng(1)
    roulette_select(prio, centres, mask, 5, rng)
    assert np.random.get_state()[1].tolist() == state[1].tolist()
    # exactly one uniform per draw
    ref = np.random.default_rng(1)
    ref.random(5)
    assert rng.random() == ref.random()


@pytest.mark.parametrize("seed", range(5))
def test_roulette_never_picks_masked_or_zero_cells(seed: int) -> None:
    prio, centres, mask = _wheel()
    picks = roulette_select(prio, centres, mask, 60, np.random.default_rng(seed))
    eligible = int(np.sum(mask & (prio > 0)))
    assert len(picks) == min(60, eligible)
    for x, y in picks:
        r, c = BIG.index(x, y)
        assert mask[r, c] and prio[r, c] > 0.0
    # asking for more than the wheel holds returns every eligible cell once
    everything = roulette_select(prio, centres, mask, 1000, np.random.default_rng(seed))
    assert len(everything) == len(set(everything)) == eligible


def test_roulette_frequencies_follow_priority() -> None:
    prio = np.array([1.0, 2.0, 3.0, 0.0, 4.0])
    centres = np.column_stack([np.arange(5.0), np.zeros(5)])
    rng = np.random.default_rng(2024)
    draws = 20_000
    counts = np.zeros(5)
    for _ in range(draws):
        ((x, _y),) = roulette_select(prio, centres, None, 1, rng)
        counts[int(x)] += 1
    assert counts[3] == 0
    keep = prio > 0
    expected = draws * prio[keep] / prio.sum()
    chi2 = float(np.sum((counts[keep] - expected) ** 2 / expected))
    assert chi2 < 16.3  # chi-square, 3 degrees of freedom, p = 0.001


@pytest.mark.parametrize("sep", [0.0, 300.0, 650.0])
def test_roulette_separation(sep: float) -> None:
    prio = np.ones(BIG.shape)
    picks = roulette_select(prio, BIG.centres_xy(), None, 30, np.random.default_rng(3), sep)
    pts = np.asarray(picks)
    d = np.hypot(*(pts[:, None, :] - pts[None, :, :]).transpose(2, 0, 1))
    d[np.diag_indices(len(pts))] = np.inf
    assert d.min() >= sep
    if sep > 0.0:
        assert len(picks) < 30  # the wheel ran out of well-separated cells


def test_roulette_rejects_bad_inputs() -> None:
    prio, centres, mask = _wheel()
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError, match="non-negative"):
        roulette_select(-prio, centres, mask, 1, rng)
    with pytest.raises(ValueError, match="centres_xy"):
        roulette_select(prio, centres[:, :, :1], mask, 1, rng)
    with pytest.raises(ValueError, match="mask"):
        roulette_select(prio, centres, mask[:2], 1, rng)
    assert roulette_select(np.zeros(BIG.shape), centres, None, 3, rng) == []


def test_estimates_with_a_centre_deviation_merge_by_inverse_variance():
    """Two EKF reports (sigma 3 m and 6 m) merge 4:1 towards the surer one, and the fused
    deviation is below both; a report without one keeps the paper's n_obs-weighted mean."""
    m = LiftMap(c_max_s=600.0)
    fid = m.add(0.0, 0.0, 2.0, 80.0, 10.0, centre_sigma_m=3.0)
    assert m.get(fid).centre_sigma_m == 3.0
    m.add(50.0, 0.0, 2.0, 80.0, 20.0, centre_sigma_m=6.0)
    f = m.get(fid)
    assert f.x_m == pytest.approx(10.0) and f.centre_sigma_m == pytest.approx(math.sqrt(7.2))
    m.add(100.0, 0.0, 2.0, 80.0, 30.0)
    f = m.get(fid)
    assert f.x_m == pytest.approx((2 * 10.0 + 100.0) / 3) and f.centre_sigma_m is None
