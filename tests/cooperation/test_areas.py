"""Unit tests of skysurf.cooperation.areas: dividing the RoI and assigning the areas."""

from __future__ import annotations

import itertools
import math
import warnings

import numpy as np
import pytest
import shapely
from shapely import affinity
from shapely.geometry import LineString, MultiPolygon, Polygon, box

from skysurf.cooperation.areas import (
    area_of_roi,
    assign_areas,
    divide_area,
    reassign_after_loss,
)
from skysurf.planning.coverage import coverage_fraction, sweep_waypoints

S = 6000.0  # the 6 km square RoI

SHAPES = {
    "square": box(0.0, 0.0, S, S),
    "rotated_rectangle": affinity.rotate(box(0.0, 0.0, 8000.0, 3000.0), 30.0, origin=(0, 0)),
    "pentagon": Polygon(
        [
            (
                3000.0 * math.cos(0.3 + 2 * math.pi * k / 5),
                3000.0 * math.sin(0.3 + 2 * math.pi * k / 5),
            )
            for k in range(5)
        ]
    ),
    "L_shape": Polygon([(0, 0), (S, 0), (S, 2000), (2000, 2000), (2000, S), (0, S)]),
    "U_shape": Polygon(
        [(0, 0), (S, 0), (S, S), (4000, S), (4000, 2000), (2000, 2000), (2000, S), (0, S)]
    ),
}
# harder RoIs: a hole, and a spiral no straight line crosses once (the chord-cut fallback)
HARD = {
    "holed_square": box(0.0, 0.0, S, S).difference(box(2000.0, 2000.0, 4000.0, 4000.0)),
    "spiral": LineString(
        [(0, 0), (5000, 0), (5000, 5000), (1000, 5000), (1000, 1500), (3500, 1500), (3500, 3500)]
    ).buffer(400.0, cap_style="flat", join_style="mitre"),
}
NS = range(1, 7)


def spread(pieces: list[Polygon]) -> float:
    a = np.array([p.area for p in pieces])
    return float(a.max() / a.min() - 1.0)


def same_region(a, b, area: float) -> bool:
    """``a`` and ``b`` are the same region (up to 1e-6 of ``area``), by robust predicates:
    overlaying a piece with the RoI, whose edges it follows up to rounding, can hit GEOS
    OverlayNG's nearly-coincident-linework bug (libgeos/geos#1344) and return nonsense."""
    tol = 1e-9 * math.sqrt(area)
    return (
        abs(a.area - b.area) <= 1e-6 * area and a.buffer(tol).covers(b) and b.buffer(tol).covers(a)
    )


def check_tiling(pieces: list[Polygon], roi: Polygon, n: int) -> float:
    """Every property of a division of ``roi`` into ``n``; returns the area spread."""
    area = roi.area
    assert len(pieces) == n
    inside = roi.buffer(1e-9 * math.sqrt(area))
    for p in pieces:
        assert isinstance(p, Polygon) and not isinstance(p, MultiPolygon)
        assert p.is_valid and not p.is_empty and p.area > 0.0
        assert inside.covers(p)
    assert sum(p.area for p in pieces) == pytest.approx(area, rel=1e-9)
    union = shapely.unary_union(pieces)
    assert isinstance(union, Polygon)
    assert same_region(union, roi, area)
    if n > 1:
        assert shapely.coverage_is_valid(pieces)  # a correctly noded, gap-free coverage
    for a, b in itertools.combinations(pieces, 2):
        assert a.intersection(b).area <= 1e-9 * area  # neighbours share exact edges
    s = spread(pieces)
    assert s <= 0.10  # the contract
    assert s <= 0.01  # the target
    return s


# --------------------------------------------------------------------------------------------
# divide_area
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("n", NS)
@pytest.mark.parametrize("name", list(SHAPES))
def test_strips_tile_the_roi_in_balanced_single_polygons(name, n, record_property):
    roi = SHAPES[name]
    pieces = divide_area(roi, n)
    s = check_tiling(pieces, roi, n)
    record_property("area_spread", s)
    assert s <= 1e-9  # measured: the cut positions are found to ~1e-13 of the area


@pytest.mark.parametrize("n", NS)
@pytest.mark.parametrize("name", list(SHAPES))
def test_kmeans_tiles_the_roi_in_balanced_single_polygons(name, n, record_property):
    roi = SHAPES[name]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no fallback to strips on these RoIs
        pieces = divide_area(roi, n, method="kmeans")
    s = check_tiling(pieces, roi, n)
    record_property("area_spread", s)
    assert s <= 1e-6


@pytest.mark.parametrize("n", NS)
@pytest.mark.parametrize("name", list(HARD))
def test_strips_on_a_holed_and_a_spiral_roi(name, n, record_property):
    roi = HARD[name]
    pieces = divide_area(roi, n)
    record_property("area_spread", check_tiling(pieces, roi, n))


def test_kmeans_seeded_and_its_fallback():
    roi = SHAPES["pentagon"]
    a = divide_area(roi, 5, method="kmeans", rng=np.random.default_rng(3))
    b = divide_area(roi, 5, method="kmeans", rng=np.random.default_rng(3))
    check_tiling(a, roi, 5)
    assert all(p.equals_exact(q, 0.0) for p, q in zip(a, b, strict=True))
    with pytest.warns(RuntimeWarning, match="strips"):  # a straight bisector cuts the spiral
        pieces = divide_area(HARD["spiral"], 3, method="kmeans")
    check_tiling(pieces, HARD["spiral"], 3)


def test_square_strips_are_a_grid():
    roi = SHAPES["square"]
    two = divide_area(roi, 2)
    assert all(
        p.equals(r) for p, r in zip(two, [box(0, 0, S, S / 2), box(0, S / 2, S, S)], strict=True)
    )
    four = divide_area(roi, 4)
    assert sorted(p.bounds for p in four) == sorted(
        (x, y, x + S / 2, y + S / 2) for x in (0, S / 2) for y in (0, S / 2)
    )
    six = divide_area(roi, 6)  # 3 : 3, then each 3 as 1 : 2 and the 2 as 1 : 1
    for p in six:
        x0, y0, x1, y1 = p.bounds
        assert p.area == pytest.approx((x1 - x0) * (y1 - y0), rel=1e-12)  # a box
        assert sorted([x1 - x0, y1 - y0]) == pytest.approx([2000.0, 3000.0])


@pytest.mark.parametrize("n", NS)
def test_rotated_rectangle_gives_rectangles(n):
    for p in divide_area(SHAPES["rotated_rectangle"], n):
        assert p.area == pytest.approx(p.minimum_rotated_rectangle.area, rel=1e-9)


def test_strips_are_deterministic_and_counter_clockwise():
    roi = SHAPES["U_shape"]
    a, b = divide_area(roi, 5), divide_area(roi, 5)
    assert all(p.equals_exact(q, 0.0) for p, q in zip(a, b, strict=True))
    assert all(p.exterior.is_ccw for p in a)


@pytest.mark.parametrize(("name", "n"), [("square", 6), ("L_shape", 4), ("U_shape", 3)])
def test_pieces_can_be_swept(name, n):
    for p in divide_area(SHAPES[name], n):
        wps = sweep_waypoints(p, 200.0)
        assert coverage_fraction(p, wps, 200.0) > 0.95


def test_divide_area_rejects_bad_input():
    with pytest.raises(TypeError):
        divide_area(MultiPolygon([box(0, 0, 1, 1), box(2, 0, 3, 1)]), 2)
    with pytest.raises(ValueError):
        divide_area(Polygon([(0, 0), (1, 1), (1, 0), (0, 1)]), 2)  # self-intersecting
    for bad in (0, -1, 2.5, True):
        with pytest.raises(ValueError):
            divide_area(SHAPES["square"], bad)
    with pytest.raises(ValueError):
        divide_area(SHAPES["square"], 2, method="voronoi")


# --------------------------------------------------------------------------------------------
# assign_areas
# --------------------------------------------------------------------------------------------


def total_cost(areas, pos, assignment) -> float:
    return sum(math.dist(pos[i], areas[a].centroid.coords[0]) for i, a in enumerate(assignment))


@pytest.mark.parametrize("n", NS)
@pytest.mark.parametrize("name", list(SHAPES))
def test_assignment_is_an_optimal_deterministic_permutation(name, n):
    roi = SHAPES[name]
    areas = divide_area(roi, n)
    rng = np.random.default_rng(n)
    x0, y0, x1, y1 = roi.bounds
    pos = np.column_stack([rng.uniform(x0, x1, n), rng.uniform(y0, y1, n)])
    got = assign_areas(areas, pos)
    assert sorted(got) == list(range(n))
    assert all(isinstance(a, int) for a in got)
    assert assign_areas(areas, pos) == got
    best = min(total_cost(areas, pos, p) for p in itertools.permutations(range(n)))
    assert total_cost(areas, pos, got) == pytest.approx(best, rel=1e-9)


def test_gliders_at_the_centroids_get_their_own_areas():
    areas = divide_area(SHAPES["L_shape"], 6)
    perm = [3, 0, 5, 1, 4, 2]
    pos = [areas[k].centroid.coords[0] for k in perm]
    assert assign_areas(areas, pos) == perm


def test_ties_go_to_the_identity_and_fewer_gliders_than_areas():
    roi = SHAPES["square"]
    shared = area_of_roi(0, roi, 4)
    assert assign_areas(shared, [(1.0, 2.0), (5000.0, 0.0), (3.0, 3.0), (0.0, 6000.0)]) == [
        0,
        1,
        2,
        3,
    ]
    areas = divide_area(roi, 4)
    got = assign_areas(areas, [areas[2].centroid.coords[0], areas[0].centroid.coords[0]])
    assert got == [2, 0]
    with pytest.raises(ValueError):
        assign_areas(areas[:2], [(0, 0)] * 3)
    with pytest.raises(ValueError):
        assign_areas(areas, [(0.0, 0.0, 0.0)])
    with pytest.raises(ValueError):
        assign_areas([], [(0.0, 0.0)])


# --------------------------------------------------------------------------------------------
# reassign_after_loss
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("n", range(2, 7))
@pytest.mark.parametrize("name", list(SHAPES))
def test_reassignment_after_a_loss_covers_the_roi(name, n, record_property):
    roi = SHAPES[name]
    areas = divide_area(roi, n)
    lost = n // 2
    remaining = [areas[k].centroid.coords[0] for k in range(n) if k != lost]
    new = reassign_after_loss(areas, lost, remaining)
    record_property("area_spread", check_tiling(new, roi, n - 1))
    # the matching is the optimal one for the fresh division
    fresh = divide_area(shapely.unary_union(areas), n - 1)
    got = [min(range(n - 1), key=lambda k, p=p: fresh[k].symmetric_difference(p).area) for p in new]
    assert sorted(got) == list(range(n - 1))
    assert total_cost(fresh, remaining, got) == pytest.approx(
        total_cost(fresh, remaining, assign_areas(fresh, remaining)), rel=1e-9
    )
    with_roi = reassign_after_loss(areas, lost, remaining, roi=roi)
    check_tiling(with_roi, roi, n - 1)


def test_reassignment_when_everyone_shares_the_roi():
    roi = SHAPES["pentagon"]
    shared = area_of_roi(0, roi, 3)
    new = reassign_after_loss(shared, 0, [(0.0, 0.0), (10.0, 0.0)])
    assert len(new) == 2 and all(p.equals(roi) for p in new)


def test_reassignment_rejects_bad_input():
    areas = divide_area(SHAPES["square"], 3)
    with pytest.raises(ValueError):
        reassign_after_loss(areas, 3, [(0, 0), (1, 1)])
    with pytest.raises(ValueError):
        reassign_after_loss(areas, 0, [(0, 0)])
    with pytest.raises(ValueError):
        reassign_after_loss(areas[:1], 0, np.zeros((0, 2)))
    with pytest.raises(ValueError):  # two separate pieces are not one RoI
        reassign_after_loss([box(0, 0, 1, 1), box(2, 0, 3, 1)], 0, [(0, 0)])


# --------------------------------------------------------------------------------------------
# area_of_roi
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("n", NS)
def test_area_of_roi(n):
    roi = SHAPES["U_shape"]
    divided = area_of_roi(1, roi, n)
    assert all(p.equals_exact(q, 0.0) for p, q in zip(divided, divide_area(roi, n), strict=True))
    shared = area_of_roi(0, roi, n)
    assert len(shared) == n and all(p.equals(roi) for p in shared)
    with pytest.raises(ValueError):
        area_of_roi(2, roi, n)
    with pytest.raises(ValueError):
        area_of_roi(1, roi, 0)
