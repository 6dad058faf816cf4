"""No-fly zones: containment, distances, exact-from-the-safe-side margins, corners, generator."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from skysurf.world.nofly import NoFlyZones, random_irregular_zones

SQUARE = [(0.0, 0.0), (100.0, 0.0), (100.0, 100.0), (0.0, 100.0)]


@pytest.fixture
def square() -> NoFlyZones:
    return NoFlyZones([SQUARE], names=["sq"])


def test_contains_and_distance(square):
    assert square.contains(50.0, 50.0)
    assert square.contains(0.0, 50.0)  # the edge counts
    assert not square.contains(-1.0, 50.0)
    assert square.distance(-30.0, 50.0) == pytest.approx(30.0)
    assert square.distance(50.0, 50.0) == 0.0
    np.testing.assert_array_equal(square.contains_many([[1, 1], [200, 1]]), [True, False])
    assert square.within(-400.0, 50.0, 500.0) == [0]
    assert square.within(-600.0, 50.0, 500.0) == []


@pytest.mark.parametrize(
    ("offset_m", "clear"), [(-1.0, False), (29.0, False), (30.5, True), (60.0, True)]
)
def test_segment_clear_by_margin(square, offset_m, clear):
    # a segment parallel to the west edge, offset_m outside it
    a, b = (-offset_m, -200.0), (-offset_m, 300.0)
    assert square.segment_clear(a, b, margin_m=30.0) is clear
    assert bool(square.segments_clear([a], [b], 30.0)[0]) is clear


def test_margin_buffer_contains_the_true_neighbourhood(square):
    # points exactly 30 m from the corner (0, 0), all around its outside quarter
    ang = np.linspace(math.pi, 1.5 * math.pi, 200)
    pts = np.column_stack([30.0 * np.cos(ang), 30.0 * np.sin(ang)])
    buf = square.buffer(30.0)
    assert shapely.intersects_xy(buf, pts[:, 0], pts[:, 1]).all()


def test_corners_are_outside_the_margin_and_their_edges_clear(square):
    c = square.corners(30.0)
    assert len(c) >= 4
    for x, y in c:
        assert square.distance(x, y) >= 30.0
    # consecutive corners (ring order) are joined by clear legs
    legs = square.segments_clear(c, np.roll(c, -1, axis=0), 30.0)
    assert legs.all()


def test_visible_corners_only_of_perceived_zones():
    z = NoFlyZones([SQUARE, [(1000, 0), (1100, 0), (1100, 100), (1000, 100)]])
    near = z.visible_corners(-100.0, 50.0, 500.0, 30.0)
    assert len(near) > 0 and np.all(near[:, 0] < 500.0)
    assert len(z.visible_corners(-100.0, 50.0, 2000.0, 30.0)) == len(z.corners(30.0))
    assert len(z.visible_corners(-3000.0, 50.0, 500.0, 30.0)) == 0


def test_inflated_merges_overlapping_zones():
    a = [(0, 0), (10, 0), (10, 10), (0, 10)]
    b = [(30, 0), (40, 0), (40, 10), (30, 10)]
    z = NoFlyZones([a, b])
    assert len(z.inflated(5.0)) == 2
    assert len(z.inflated(15.0)) == 1


def test_length_inside(square):
    path = np.array([[-50.0, 50.0], [150.0, 50.0]])
    assert square.length_inside(path) == pytest.approx(100.0)


def test_bad_zone_is_refused():
    with pytest.raises(ValueError):
        NoFlyZones([[(0, 0), (1, 1), (2, 2)]])


def test_random_irregular_zones_seeded_disjoint_and_clear():
    keep = [shapely.box(0, 0, 500, 500)]

    def draw():
        rng = np.random.default_rng(11)
        return random_irregular_zones(
            rng, 10, (0.0, 0.0, 6000.0, 6000.0), gap_m=20.0, keep_clear=keep, clear_m=100.0
        )

    z1, z2 = draw(), draw()
    assert len(z1) == 10
    for p, q in zip(z1.polygons, z2.polygons, strict=True):
        assert p.equals_exact(q, 0.0)
    for i, p in enumerate(z1.polygons):
        assert p.is_valid
        assert shapely.box(0, 0, 6000, 6000).contains(p)
        assert p.distance(keep[0]) > 100.0
        for q in z1.polygons[i + 1 :]:
            assert p.distance(q) > 20.0


def test_random_irregular_zones_impossible():
    with pytest.raises(ValueError):
        random_irregular_zones(
            np.random.default_rng(1), 50, (0.0, 0.0, 1000.0, 1000.0), max_tries=200
        )
