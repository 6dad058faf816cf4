"""Unit tests of skysurf.planning.coverage: sweep, expand_sweep and exploration waypoints."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from shapely import affinity
from shapely.geometry import LineString, Point, Polygon, box

from skysurf.maps.grids import Grid
from skysurf.planning.coverage import (
    area_centre,
    coverage_fraction,
    expand_sweep_waypoints,
    exploration_waypoints,
    swath_width_m,
    sweep_edge_angle,
    sweep_segments,
    sweep_waypoints,
    sweep_widest_edge,
)

SWATH = 100.0


def regular(n: int, r: float, centre=(0.0, 0.0), rot: float = 0.0) -> Polygon:
    cx, cy = centre
    return Polygon(
        [
            (
                cx + r * math.cos(rot + 2 * math.pi * k / n),
                cy + r * math.sin(rot + 2 * math.pi * k / n),
            )
            for k in range(n)
        ]
    )


ROT_RECT = affinity.rotate(box(0, 0, 3000, 1000), 30, origin=(0, 0))
PENTAGON = regular(5, 1500.0, (2000.0, 2000.0), 0.3)
L_SHAPE = Polygon([(0, 0), (2000, 0), (2000, 800), (800, 800), (800, 2000), (0, 2000)])
U_SHAPE = Polygon(
    [
        (0, 0),
        (3000, 0),
        (3000, 2000),
        (2000, 2000),
        (2000, 800),
        (1000, 800),
        (1000, 2000),
        (0, 2000),
    ]
)
HOLED = box(0, 0, 3000, 2000).difference(box(1000, 700, 2000, 1300))
AREAS = {"rotated-rectangle": ROT_RECT, "pentagon": PENTAGON, "L": L_SHAPE, "U": U_SHAPE}


def _outside_m(polygon: Polygon, waypoints) -> float:
    """Length of the route outside the polygon."""
    return LineString(waypoints).difference(polygon.buffer(1e-3)).length


def _max_dist_out(polygon: Polygon, waypoints) -> float:
    return max(polygon.distance(Point(p)) for p in waypoints)


def _angle_mod_pi(dx: float, dy: float) -> float:
    return math.atan2(dy, dx) % math.pi


def _same_line_angle(a: float, b: float) -> float:
    d = abs(a - b) % math.pi
    return min(d, math.pi - d)


# --------------------------------------------------------------------------------------------
# swath and sweep edge
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("z_min", "fov", "expected"),
    [
        (400.0, 60.0, 2 * 400 * math.tan(math.radians(30))),
        (100.0, 90.0, 200.0),
        (50.0, 30.0, 26.7949),
    ],
)
def test_swath_width(z_min: float, fov: float, expected: float) -> None:
    assert_allclose(swath_width_m(z_min, fov), expected, rtol=1e-5)


@pytest.mark.parametrize(("z_min", "fov"), [(0.0, 60.0), (100.0, 0.0), (100.0, 180.0)])
def test_swath_width_rejects(z_min: float, fov: float) -> None:
    with pytest.raises(ValueError):
        swath_width_m(z_min, fov)


@pytest.mark.parametrize(
    ("polygon", "deg"),
    [
        (box(0, 0, 3000, 1000), 90.0),  # largest distance (3000 m) from a short edge
        (ROT_RECT, 120.0),
        (Polygon([(0, 0), (3000, 0), (0, 500)]), 90.0),  # 3000 m from the short leg
        (U_SHAPE, 90.0),
        (L_SHAPE, 0.0),
    ],
)
def test_sweep_widest_edge(polygon: Polygon, deg: float) -> None:
    assert_allclose(math.degrees(sweep_widest_edge(polygon)), deg, atol=1e-9)


@pytest.mark.parametrize(
    ("polygon", "deg"),
    [
        (box(0, 0, 3000, 1000), 0.0),  # 1000 m across the long edges: lanes along the strip
        (box(0, 0, 1000, 3000), 90.0),
        (box(0, 0, 1000, 1000), 90.0),  # a square: the two rules agree (the first edge)
        (ROT_RECT, 30.0),
        # 493 m across the hypotenuse, 500 m across the long leg
        (Polygon([(0, 0), (3000, 0), (0, 500)]), math.degrees(math.atan2(500.0, -3000.0))),
    ],
)
def test_sweep_edge_min_width(polygon: Polygon, deg: float) -> None:
    assert_allclose(math.degrees(sweep_edge_angle(polygon)), deg, atol=1e-9)
    assert_allclose(sweep_edge_angle(polygon, "min_width"), sweep_edge_angle(polygon))
    assert sweep_edge_angle(polygon, "paper") == sweep_widest_edge(polygon)


def test_sweep_edge_rules_agree_on_a_square_and_not_on_a_strip() -> None:
    square, strip = box(0, 0, 6000, 6000), box(0, 0, 6000, 3000)
    assert sweep_edge_angle(square, "paper") == sweep_edge_angle(square, "min_width")
    few = sweep_segments(strip, 231.0)
    many = sweep_segments(strip, 231.0, rule="paper")
    assert (len(few), len(many)) == (13, 26)  # 6 km lanes, or 3 km lanes
    with pytest.raises(ValueError, match="rule"):
        sweep_edge_angle(strip, "widest")  # type: ignore[arg-type]


@pytest.mark.parametrize("rule", ["min_width", "paper"])
def test_sweep_edge_matches_brute_force(rule: str) -> None:
    v = np.asarray(PENTAGON.exterior.coords)[:-1]
    sign = 1.0 if rule == "paper" else -1.0
    best, best_angle = -math.inf, None
    for i in range(len(v)):
        a, b = v[i], v[(i + 1) % len(v)]
        e = (b - a) / np.linalg.norm(b - a)
        d = sign * np.abs((v - a) @ np.array([-e[1], e[0]])).max()
        if d > best + 1e-9:
            best, best_angle = d, math.atan2(e[1], e[0]) % math.pi
    assert _same_line_angle(sweep_edge_angle(PENTAGON, rule), best_angle) < 1e-9


# --------------------------------------------------------------------------------------------
# sweep
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", list(AREAS))
@pytest.mark.parametrize(("angle", "min_cover"), [(None, 0.99), (0.0, 0.99), (0.7, 0.98)])
def test_sweep_covers_area_and_stays_inside(
    name: str, angle: float | None, min_cover: float
) -> None:
    # 0.7 rad is oblique to every edge of the rotated rectangle: wedges at the line ends
    polygon = AREAS[name]
    wps = sweep_waypoints(polygon, SWATH, angle_rad=angle)
    assert coverage_fraction(polygon, wps, SWATH) >= min_cover
    assert _max_dist_out(polygon, wps) <= 1.0
    assert _outside_m(polygon, wps) <= 1.0


def test_sweep_covers_area_with_a_hole() -> None:
    wps = sweep_waypoints(HOLED, SWATH, angle_rad=0.0)
    assert coverage_fraction(HOLED, wps, SWATH) >= 0.99
    assert _outside_m(HOLED, wps) <= 1.0


@pytest.mark.parametrize("rule", ["min_width", "paper"])
@pytest.mark.parametrize("name", list(AREAS))
def test_sweep_lines_parallel_to_edge_and_spaced_by_swath(name: str, rule: str) -> None:
    polygon = AREAS[name]
    angle = sweep_edge_angle(polygon, rule)
    lines = sweep_segments(polygon, SWATH, rule=rule)
    normal = np.array([-math.sin(angle), math.cos(angle)])
    offsets = []
    for segs in lines:
        for (x0, y0), (x1, y1) in segs:
            assert _same_line_angle(_angle_mod_pi(x1 - x0, y1 - y0), angle) < 1e-9
        offsets.append(float(np.asarray(segs[0][0]) @ normal))
    steps = np.abs(np.diff(offsets))
    assert_allclose(steps[:-1], SWATH, rtol=1e-9)
    assert 0.0 < steps[-1] <= SWATH * (1 + 1e-9)
    # first and last lines swath/2 inside the area's extent across the lines
    across = np.asarray(polygon.exterior.coords) @ normal
    lo, hi = sorted((offsets[0], offsets[-1]))
    assert_allclose([lo - across.min(), across.max() - hi], SWATH / 2, rtol=1e-9)
    # most of the route runs along the sweep lines
    wps = np.asarray(sweep_waypoints(polygon, SWATH, rule=rule))
    legs = np.diff(wps, axis=0)
    length = np.hypot(legs[:, 0], legs[:, 1])
    along = [_same_line_angle(_angle_mod_pi(dx, dy), angle) < 1e-6 for dx, dy in legs]
    assert length[along].sum() >= 0.8 * length.sum()


def test_sweep_visits_every_segment_of_a_split_line() -> None:
    lines = sweep_segments(U_SHAPE, SWATH, angle_rad=0.0)
    assert max(len(s) for s in lines) == 2  # the lines through the two arms
    wps = sweep_waypoints(U_SHAPE, SWATH, angle_rad=0.0)
    ends = {tuple(np.round(p, 6)) for segs in lines for seg in segs for p in seg}
    assert ends <= {tuple(np.round(p, 6)) for p in wps}


def test_sweep_ends_at_the_centre() -> None:
    for polygon in AREAS.values():
        wps = sweep_waypoints(polygon, SWATH)
        assert_allclose(wps[-1], area_centre(polygon, inset_m=SWATH / 2))
    assert_allclose(sweep_waypoints(PENTAGON, SWATH)[-1], PENTAGON.centroid.coords[0])
    u_centre = area_centre(U_SHAPE, inset_m=SWATH / 2)  # the U's centroid is in its notch
    assert U_SHAPE.buffer(-SWATH / 2 + 1e-6).contains(Point(u_centre))


@pytest.mark.parametrize(
    ("start", "first"),
    [
        ((-100.0, -100.0), (0.0, 50.0)),
        ((1100.0, 1100.0), (1000.0, 950.0)),
        ((1100.0, -50.0), (1000.0, 50.0)),
    ],
)
def test_sweep_starts_at_corner_nearest_start(start, first) -> None:
    square = box(0, 0, 1000, 1000)
    wps = sweep_waypoints(square, SWATH, start_xy=start, angle_rad=0.0)
    assert_allclose(wps[0], first)


@pytest.mark.parametrize("direction", [1, -1])
def test_sweep_direction_sets_turning_sense(direction: int) -> None:
    wps = np.asarray(sweep_waypoints(box(0, 0, 1000, 1000), SWATH, direction=direction))
    first_pass = wps[1] - wps[0]
    progression = wps[2] - wps[1]
    cross = first_pass[0] * progression[1] - first_pass[1] * progression[0]
    assert np.sign(cross) == direction


def test_sweep_is_deterministic_and_validates() -> None:
    assert sweep_waypoints(U_SHAPE, SWATH, start_xy=(2900, 1900)) == sweep_waypoints(
        U_SHAPE, SWATH, start_xy=(2900, 1900)
    )
    with pytest.raises(ValueError, match="swath"):
        sweep_waypoints(L_SHAPE, 0.0)
    with pytest.raises(ValueError, match="direction"):
        sweep_waypoints(L_SHAPE, SWATH, direction=0)
    with pytest.raises(TypeError):
        sweep_waypoints(Point(0, 0).buffer(10).boundary, SWATH)


def test_sweep_small_area_gets_one_line() -> None:
    wps = sweep_waypoints(box(0, 0, 500, 60), SWATH, angle_rad=0.0)
    assert_allclose(wps[:2], [(0.0, 30.0), (500.0, 30.0)])


# --------------------------------------------------------------------------------------------
# expand_sweep
# --------------------------------------------------------------------------------------------

IRREGULAR = Polygon([(0, 0), (3000, 0), (2500, 1500), (500, 1800)])


@pytest.mark.parametrize(
    ("polygon", "rings"),
    [
        (ROT_RECT, "paper"),
        (PENTAGON, "paper"),
        (box(0, 0, 1000, 1000), "paper"),
        (IRREGULAR, "scaled"),
        (PENTAGON, "scaled"),
    ],
)
@pytest.mark.parametrize("heading", [0.0, 2.0])
def test_expand_sweep_inside_and_covering(polygon: Polygon, rings: str, heading: float) -> None:
    wps = expand_sweep_waypoints(polygon, SWATH, heading_rad=heading, rings=rings)
    assert _max_dist_out(polygon, wps) <= 1.0
    assert _outside_m(polygon, wps) <= 1.0
    assert coverage_fraction(polygon, wps, SWATH) >= 0.90
    assert_allclose(wps[-1], polygon.centroid.coords[0])


def test_expand_sweep_rings_follow_alg2() -> None:
    square = box(0, 0, 1000, 1000)
    wps = np.asarray(expand_sweep_waypoints(square, SWATH, heading_rad=3 * math.pi / 4))
    n_p = round(math.hypot(500, 500) / SWATH)  # 7 rings
    assert len(wps) == n_p * 4 + 2  # rings, the closing point of the last ring, the centroid
    rel = wps[:-2] - (500.0, 500.0)
    radii = np.hypot(rel[:, 0], rel[:, 1])
    assert_allclose(radii, np.repeat(SWATH * np.arange(1, n_p + 1), 4))
    # heading south-east -> the first vertex is the south-east one, then counter-clockwise
    diag = SWATH / math.sqrt(2)
    assert_allclose(wps[0], (500 + diag, 500 - diag))
    assert_allclose(wps[1], (500 + diag, 500 + diag))
    assert_allclose(wps[-2], wps[-6])  # outermost ring closed


@pytest.mark.parametrize(
    ("heading", "direction", "first", "second"),
    [
        (math.pi / 4, 1, (1, 1), (-1, 1)),
        (math.pi / 4, -1, (1, 1), (1, -1)),
        (5 * math.pi / 4, 1, (-1, -1), (1, -1)),
        (7 * math.pi / 4, -1, (-1, 1), (1, 1)),
    ],
)
def test_expand_sweep_start_vertex_and_direction(heading, direction, first, second) -> None:
    wps = expand_sweep_waypoints(
        box(0, 0, 1000, 1000), SWATH, heading_rad=heading, direction=direction
    )
    d = SWATH / math.sqrt(2)
    assert_allclose(wps[0], (500 + first[0] * d, 500 + first[1] * d))
    assert_allclose(wps[1], (500 + second[0] * d, 500 + second[1] * d))


def test_expand_sweep_position_breaks_heading_ties() -> None:
    # heading north: the NE and NW vertices deviate equally; the glider is near NW
    wps = expand_sweep_waypoints(
        box(0, 0, 1000, 1000), SWATH, heading_rad=0.0, position_xy=(0, 900)
    )
    d = SWATH / math.sqrt(2)
    assert_allclose(wps[0], (500 - d, 500 + d))


def test_expand_sweep_nonconvex_stays_inside() -> None:
    for polygon in (L_SHAPE, U_SHAPE):
        for rings in ("paper", "scaled"):
            wps = expand_sweep_waypoints(polygon, SWATH, rings=rings)
            assert _max_dist_out(polygon, wps) <= 1.0
            assert _outside_m(polygon, wps) <= 1.0
        assert (
            coverage_fraction(
                polygon, expand_sweep_waypoints(polygon, SWATH, rings="scaled"), SWATH
            )
            >= 0.9
        )


# --------------------------------------------------------------------------------------------
# exploration
# --------------------------------------------------------------------------------------------

GRID = Grid((0.0, 0.0, 6000.0, 6000.0), 200.0)


def test_exploration_global_stays_in_region() -> None:
    area = Polygon([(0, 0), (3000, 0), (3000, 6000), (0, 6000)])
    mask = GRID.mask_inside(area)
    prio = np.ones(GRID.shape)
    wps = exploration_waypoints(prio, GRID.centres_xy(), mask, 20, np.random.default_rng(1))
    assert len(wps) == 20
    assert all(area.covers(Point(p)) for p in wps)


@pytest.mark.parametrize(("pos", "q_u"), [((3000.0, 3000.0), 1000.0), ((500.0, 5500.0), 700.0)])
def test_exploration_local_respects_q_u(pos, q_u) -> None:
    prio = np.random.default_rng(5).random(GRID.shape)
    wps = exploration_waypoints(
        prio,
        GRID.centres_xy(),
        None,
        10,
        np.random.default_rng(2),
        mode="local",
        position_xy=pos,
        q_u_m=q_u,
        min_separation_m=250.0,
    )
    assert wps
    assert all(math.hypot(x - pos[0], y - pos[1]) <= q_u for x, y in wps)


def test_exploration_local_is_also_limited_to_region() -> None:
    mask = GRID.mask_inside(box(0, 0, 3000, 6000))
    wps = exploration_waypoints(
        np.ones(GRID.shape),
        GRID.centres_xy(),
        mask,
        50,
        np.random.default_rng(3),
        mode="local",
        position_xy=(3000.0, 3000.0),
        q_u_m=1000.0,
    )
    assert wps
    assert all(x <= 3000.0 and math.hypot(x - 3000, y - 3000) <= 1000 for x, y in wps)


def test_exploration_is_deterministic_and_validates() -> None:
    prio = np.random.default_rng(0).random(GRID.shape)
    a = exploration_waypoints(prio, GRID.centres_xy(), None, 5, np.random.default_rng(9))
    b = exploration_waypoints(prio, GRID.centres_xy(), None, 5, np.random.default_rng(9))
    assert a == b
    with pytest.raises(ValueError, match="position_xy"):
        exploration_waypoints(
            prio, GRID.centres_xy(), None, 5, np.random.default_rng(9), mode="local"
        )
    with pytest.raises(ValueError, match="mode"):
        exploration_waypoints(prio, GRID.centres_xy(), None, 5, np.random.default_rng(9), mode="x")


# --------------------------------------------------------------------------------------------
# coverage fraction
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("waypoints", "expected"),
    [
        ([], 0.0),
        ([(0.0, 50.0), (1000.0, 50.0)], 0.1),  # a 100 m band across a 1000 m square
        ([(500.0, -1000.0), (500.0, 2000.0)], 0.1),
    ],
)
def test_coverage_fraction(waypoints, expected) -> None:
    assert_allclose(coverage_fraction(box(0, 0, 1000, 1000), waypoints, SWATH), expected, rtol=1e-3)
