"""Waypoint generation (the paper's Alg. 2): sweep, expand_sweep and exploration.

- ``sweep``: a boustrophedon (lawnmower) over the sub-area with lines parallel to the sweep
  edge (Alg. 2's COMPUTE_SWEEP_ANGLE; by default the edge across which the area is narrowest,
  or the paper's literal "largest" edge: :func:`sweep_edge_angle`), spaced by the coverage
  width xi_W, the first line xi_W/2 inside; the route then goes to the area's centre (Alg. 2
  ``STACK(.., C)``).
- ``expand_sweep``: concentric expanding polygons around the centroid along the headings from
  the centroid to each vertex (Alg. 2 lines 17-25), then the centre.
- ``exploration``: destinations drawn from the priority map with a roulette wheel, inside the
  assigned area (global) or also within Q_u of the glider (local).

Non-convex areas (and areas with holes) are handled by a boustrophedon cell decomposition: the
intersections of each sweep line with the area are grouped into cells, stacks of segments on
consecutive lines linked one-to-one through the strip between the lines (a split or a merge of
the area starts new cells). Each cell is flown as its own lawnmower, the cells one after the
other (greedily, the nearest corner of an unvisited cell by path length). Every leg between
two waypoints that would leave the area (a transit, or a connector beside a notch) is routed
through the area's reflex vertices along the shortest path inside it, so the whole route stays
inside the area (up to a millimetre; the routed vertices lie on its boundary).

Frame and units: local flat-earth frame, x east, y north, metres. Angles of lines are
mathematical (from the x axis, counter-clockwise); the glider's ``heading_rad`` is a true
heading (0 = north, clockwise), as ``GliderState.heading_rad``. ``direction`` (xi_D) is +1 for
counter-clockwise, -1 for clockwise. Brain-side code: never imports ``skysurf.world``.
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Sequence
from typing import Literal

import numpy as np
import shapely
from numpy.typing import ArrayLike, NDArray
from shapely import affinity
from shapely.geometry import LineString, Point, Polygon, box
from shapely.geometry.base import BaseGeometry
from shapely.geometry.polygon import orient
from shapely.ops import nearest_points

from skysurf.interfaces.coverage import SWEEP_RULES, SweepRule
from skysurf.maps.grids import roulette_select

__all__ = [
    "SWEEP_RULES",
    "SweepRule",
    "area_centre",
    "coverage_fraction",
    "expand_sweep_waypoints",
    "exploration_waypoints",
    "swath_width_m",
    "sweep_edge_angle",
    "sweep_segments",
    "sweep_waypoints",
    "sweep_widest_edge",
]

XY = tuple[float, float]
_TOL_M = 1e-3  # geometric tolerance: "inside" means within a millimetre of the area


# --------------------------------------------------------------------------------------------
# small helpers
# --------------------------------------------------------------------------------------------


def swath_width_m(z_min_m: float, fov_deg: float) -> float:
    """Coverage width xi_W = 2 Z_min tan(theta / 2) (Alg. 2, COMPUTE_COVERAGE_WIDTH; the paper's
    lower bound of xi_W, the camera footprint's diameter at the lowest altitude)."""
    if not (math.isfinite(z_min_m) and z_min_m > 0.0):
        raise ValueError(f"z_min_m must be > 0, got {z_min_m!r}")
    if not (0.0 < fov_deg < 180.0):
        raise ValueError(f"fov_deg must be in (0, 180), got {fov_deg!r}")
    return 2.0 * z_min_m * math.tan(math.radians(fov_deg) / 2.0)


def _as_polygon(polygon: BaseGeometry) -> Polygon:
    if not isinstance(polygon, Polygon):
        raise TypeError(f"expected a shapely Polygon, got {type(polygon).__name__}")
    if polygon.is_empty or not polygon.is_valid or polygon.area <= 0.0:
        raise ValueError("the area must be a valid, non-empty polygon")
    return orient(polygon, 1.0)  # exterior counter-clockwise, holes clockwise


def _check_swath(swath_m: float) -> float:
    if not (math.isfinite(swath_m) and swath_m > 0.0):
        raise ValueError(f"swath_m must be > 0, got {swath_m!r}")
    return float(swath_m)


def _check_direction(direction: int) -> int:
    if direction not in (1, -1):
        raise ValueError(f"direction must be 1 (counter-clockwise) or -1, got {direction!r}")
    return int(direction)


def _ring_vertices(ring) -> NDArray[np.float64]:
    c = np.asarray(ring.coords, dtype=float)[:-1]
    keep = np.ones(len(c), dtype=bool)
    keep[1:] = np.any(np.abs(np.diff(c, axis=0)) > 0.0, axis=1)
    return c[keep]


def area_centre(polygon: BaseGeometry, inset_m: float = 0.0) -> XY:
    """The area's centroid C when it lies inside the area; otherwise (a U-shaped area, say)
    the point of the area, inset by ``inset_m`` when possible, nearest to the centroid."""
    p = _as_polygon(polygon)
    c = p.centroid
    if p.contains(c):
        return (float(c.x), float(c.y))
    inner = p.buffer(-inset_m) if inset_m > 0.0 else p
    if inner.is_empty:
        inner = p
    q = nearest_points(inner, c)[0]
    return (float(q.x), float(q.y))


def coverage_fraction(polygon: BaseGeometry, waypoints: Sequence[XY], swath_m: float) -> float:
    """Area of (polygon ∩ path buffered by swath/2) over the polygon's area, in [0, 1]."""
    swath_m = _check_swath(swath_m)
    pts = [tuple(map(float, p)) for p in waypoints]
    if not pts:
        return 0.0
    path = Point(pts[0]) if len(pts) == 1 else LineString(pts)
    seen = path.buffer(swath_m / 2.0, quad_segs=16)
    return float(polygon.intersection(seen).area / polygon.area)


# --------------------------------------------------------------------------------------------
# shortest paths inside the area
# --------------------------------------------------------------------------------------------


class _Router:
    """Shortest paths inside a polygon through its reflex vertices (a visibility graph)."""

    def __init__(self, polygon: Polygon) -> None:
        self.zone = polygon.buffer(_TOL_M, quad_segs=2)
        shapely.prepare(self.zone)
        nodes = []
        for ring in (polygon.exterior, *polygon.interiors):
            v = _ring_vertices(ring)
            n = len(v)
            for i in range(n):
                a, b, c = v[i - 1], v[i], v[(i + 1) % n]
                cross = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0])
                # exterior CCW / holes CW: a right turn is a reflex corner of the free space
                if cross < 0.0:
                    nodes.append(b)
        self.nodes = np.asarray(nodes, dtype=float).reshape(-1, 2)
        n = len(self.nodes)
        self.dist = np.full((n, n), np.inf)
        if n:
            i, j = np.triu_indices(n, k=1)
            ok = self._visible_many(self.nodes[i], self.nodes[j])
            d = np.hypot(*(self.nodes[i] - self.nodes[j]).T)
            self.dist[i[ok], j[ok]] = d[ok]
            self.dist[j[ok], i[ok]] = d[ok]

    def _visible_many(self, a: NDArray, b: NDArray) -> NDArray[np.bool_]:
        if len(a) == 0:
            return np.zeros(0, dtype=bool)
        lines = shapely.linestrings(np.stack([a, b], axis=1))
        same = np.all(np.abs(a - b) <= 0.0, axis=1)
        return np.asarray(shapely.covers(self.zone, lines), dtype=bool) | same

    def visible(self, a: XY, b: XY) -> bool:
        return bool(self._visible_many(np.asarray([a], float), np.asarray([b], float))[0])

    def path(self, a: XY, b: XY) -> tuple[list[XY], float]:
        """Intermediate points (a and b excluded) of the shortest path and its length."""
        direct = math.hypot(b[0] - a[0], b[1] - a[1])
        if self.visible(a, b):
            return [], direct
        n = len(self.nodes)
        if n == 0:
            return [], direct
        pa = np.repeat(np.asarray([a], float), n, axis=0)
        pb = np.repeat(np.asarray([b], float), n, axis=0)
        da = np.where(self._visible_many(pa, self.nodes), np.hypot(*(self.nodes - pa).T), np.inf)
        db = np.where(self._visible_many(pb, self.nodes), np.hypot(*(self.nodes - pb).T), np.inf)
        # Dijkstra from a over the nodes; b is reached from any node that sees it.
        best = da.copy()
        prev = np.full(n, -1)
        done = np.zeros(n, dtype=bool)
        heap = [(float(best[k]), k) for k in range(n) if math.isfinite(best[k])]
        heapq.heapify(heap)
        while heap:
            d, k = heapq.heappop(heap)
            if done[k] or d > best[k]:
                continue
            done[k] = True
            cand = d + self.dist[k]
            better = cand < best
            for m in np.flatnonzero(better & ~done):
                best[m] = cand[m]
                prev[m] = k
                heapq.heappush(heap, (float(cand[m]), int(m)))
        total = best + db
        k = int(np.argmin(total))
        if not math.isfinite(total[k]):
            return [], direct  # not connected (should not happen inside one polygon)
        chain = []
        while k >= 0:
            chain.append((float(self.nodes[k, 0]), float(self.nodes[k, 1])))
            k = int(prev[k])
        return chain[::-1], float(total.min())


def _join(points: list[XY], router: _Router, nxt: XY) -> None:
    """Append ``nxt`` to ``points`` through the area (routing around reflex corners)."""
    if points:
        last = points[-1]
        if math.hypot(nxt[0] - last[0], nxt[1] - last[1]) <= 1e-9:
            return
        via, _ = router.path(last, nxt)
        points.extend(via)
    points.append(nxt)


def _dedupe(points: list[XY]) -> list[XY]:
    out: list[XY] = []
    for p in points:
        if not out or math.hypot(p[0] - out[-1][0], p[1] - out[-1][1]) > 1e-6:
            out.append(p)
    return out


# --------------------------------------------------------------------------------------------
# sweep
# --------------------------------------------------------------------------------------------


def _sweep_edge(p: Polygon, rule: SweepRule = "min_width") -> float:
    """Direction (full angle, interior on the left) of the sweep edge under ``rule``: of the
    exterior edges, the one whose largest perpendicular distance to the vertices (the area's
    extent across lines parallel to it) is the smallest (``"min_width"``) or the largest
    (``"paper"``). Ties: the first edge of the counter-clockwise exterior."""
    if rule not in SWEEP_RULES:
        raise ValueError(f"rule must be one of {SWEEP_RULES}, got {rule!r}")
    widest = rule == "paper"
    v = _ring_vertices(p.exterior)
    n = len(v)
    scale = float(np.ptp(v, axis=0).max())
    best_d, best_phi = (-1.0 if widest else math.inf), 0.0
    for i in range(n):
        a, b = v[i], v[(i + 1) % n]
        e = b - a
        length = math.hypot(e[0], e[1])
        if length <= 1e-12 * max(scale, 1.0):
            continue
        normal = np.array([-e[1], e[0]]) / length
        d = float(np.max(np.abs((v - a) @ normal)))
        if widest:
            better = d > best_d * (1.0 + 1e-12) + 1e-12
        else:
            better = d < best_d * (1.0 - 1e-12) - 1e-12
        if better:  # strictly: ties keep the first edge
            best_d, best_phi = d, math.atan2(e[1], e[0])
    return best_phi


def sweep_edge_angle(polygon: BaseGeometry, rule: SweepRule = "min_width") -> float:
    """Alg. 2, COMPUTE_SWEEP_ANGLE: the angle xi_A in [0, pi) (from the x axis,
    counter-clockwise) of the sweep edge; the sweep lines run parallel to it.

    ``"min_width"`` (skysurf's default): the edge across which the area is narrowest, so the
    lines are the fewest and the longest (for a convex area, the classic minimum-turn sweep
    direction; for a rectangle, lanes along its long side). ``"paper"``: the paper's words
    read literally ("the edge whose perpendicular distance from all vertices is the largest",
    lines parallel to it): for a rectangle a *short* edge, the lines then many and short. On
    a square the two agree (ties: the first edge). Why skysurf departs: the README,
    "Sweep lines".
    """
    return _sweep_edge(_as_polygon(polygon), rule) % math.pi


def sweep_widest_edge(polygon: BaseGeometry) -> float:
    """The paper's literal criterion, ``sweep_edge_angle(polygon, "paper")``."""
    return sweep_edge_angle(polygon, "paper")


class _Frame:
    """Rotation by -phi: the sweep lines become horizontal (rotated x along the lines)."""

    def __init__(self, phi: float) -> None:
        self.c, self.s = math.cos(phi), math.sin(phi)

    def to_local(self, geom: BaseGeometry) -> BaseGeometry:
        c, s = self.c, self.s
        return affinity.affine_transform(geom, [c, s, -s, c, 0.0, 0.0])

    def point_to_local(self, xy: XY) -> XY:
        return (self.c * xy[0] + self.s * xy[1], -self.s * xy[0] + self.c * xy[1])

    def point_to_world(self, xy: XY) -> XY:
        return (self.c * xy[0] - self.s * xy[1], self.s * xy[0] + self.c * xy[1])


def _line_levels(y0: float, y1: float, swath_m: float) -> list[float]:
    """Sweep-line ordinates: swath/2 inside, spaced by swath, the last one swath/2 inside."""
    height = y1 - y0
    if height <= swath_m:
        return [0.5 * (y0 + y1)]
    tol = 1e-9 * max(abs(y0), abs(y1), swath_m)
    top = y1 - swath_m / 2.0
    levels = []
    k = 0
    while (y := y0 + swath_m / 2.0 + k * swath_m) <= top + tol:
        levels.append(min(y, top))
        k += 1
    if top - levels[-1] > tol:
        levels.append(top)
    return levels


def _intervals(geom: BaseGeometry) -> list[tuple[float, float]]:
    """x-intervals of the horizontal line pieces in ``geom``, sorted and merged."""
    parts = []
    for g in getattr(geom, "geoms", [geom]):
        if isinstance(g, LineString) and g.length > 0.0:
            xs = [c[0] for c in g.coords]
            parts.append((min(xs), max(xs)))
        elif hasattr(g, "geoms"):
            parts.extend(_intervals(g))
    parts.sort()
    merged: list[list[float]] = []
    for a, b in parts:
        if merged and a <= merged[-1][1] + 1e-9:
            merged[-1][1] = max(merged[-1][1], b)
        else:
            merged.append([a, b])
    return [(a, b) for a, b in merged]


class _Stripes:
    """The sweep lines of a (rotated) polygon and their boustrophedon cells."""

    def __init__(self, poly: Polygon, swath_m: float) -> None:
        x0, y0, x1, y1 = poly.bounds
        self.levels = []
        self.segments: list[list[tuple[float, float]]] = []
        for y in _line_levels(y0, y1, swath_m):
            cut = LineString([(x0 - 1.0, y), (x1 + 1.0, y)]).intersection(poly)
            segs = _intervals(cut)
            if segs:
                self.levels.append(y)
                self.segments.append(segs)
        self.cells = self._cells(poly, x0 - 1.0, x1 + 1.0)

    def _cells(self, poly: Polygon, x0: float, x1: float) -> list[list[tuple[int, int]]]:
        n = len(self.levels)
        up: list[list[set[int]]] = [[set() for _ in s] for s in self.segments]
        down: list[list[set[int]]] = [[set() for _ in s] for s in self.segments]
        for k in range(n - 1):
            ya, yb = self.levels[k], self.levels[k + 1]
            strip = box(x0, ya, x1, yb).intersection(poly)
            comps = [g for g in getattr(strip, "geoms", [strip]) if isinstance(g, Polygon)]
            comps = [g for g in comps if g.area > 0.0]
            for comp in comps:
                lo = [
                    i
                    for i, (a, b) in enumerate(self.segments[k])
                    if comp.intersection(LineString([(a, ya), (b, ya)])).length > 1e-9
                ]
                hi = [
                    j
                    for j, (a, b) in enumerate(self.segments[k + 1])
                    if comp.intersection(LineString([(a, yb), (b, yb)])).length > 1e-9
                ]
                for i in lo:
                    up[k][i].update(hi)
                for j in hi:
                    down[k + 1][j].update(lo)
        cell_of: list[list[int]] = [[-1] * len(s) for s in self.segments]
        cells: list[list[tuple[int, int]]] = []
        for k in range(n):
            for i in range(len(self.segments[k])):
                prev = down[k][i]
                if k > 0 and len(prev) == 1:
                    (j,) = prev
                    if up[k - 1][j] == {i}:
                        c = cell_of[k - 1][j]
                        cells[c].append((k, i))
                        cell_of[k][i] = c
                        continue
                cell_of[k][i] = len(cells)
                cells.append([(k, i)])
        return cells

    def corners(self, cell: int) -> list[tuple[XY, bool, bool]]:
        """The four ways into a cell: (start point, start on its first line?, first pass
        leftwards?)."""
        members = self.cells[cell]
        (kf, i_f), (kl, i_l) = members[0], members[-1]
        af, bf = self.segments[kf][i_f]
        al, bl = self.segments[kl][i_l]
        yf, yl = self.levels[kf], self.levels[kl]
        return [
            ((af, yf), True, False),
            ((bf, yf), True, True),
            ((al, yl), False, False),
            ((bl, yl), False, True),
        ]

    def lawnmower(self, cell: int, from_first: bool, leftwards: bool) -> list[XY]:
        members = self.cells[cell] if from_first else self.cells[cell][::-1]
        pts: list[XY] = []
        for k, i in members:
            a, b = self.segments[k][i]
            y = self.levels[k]
            pts.extend([(b, y), (a, y)] if leftwards else [(a, y), (b, y)])
            leftwards = not leftwards
        return pts


def _sweep_setup(
    polygon: BaseGeometry, swath_m: float, angle_rad: float | None, rule: SweepRule
) -> tuple[Polygon, _Frame, Polygon, _Stripes]:
    p = _as_polygon(polygon)
    swath_m = _check_swath(swath_m)
    phi = _sweep_edge(p, rule) if angle_rad is None else float(angle_rad)
    frame = _Frame(phi)
    local = frame.to_local(p)
    return p, frame, local, _Stripes(local, swath_m)


def sweep_segments(
    polygon: BaseGeometry,
    swath_m: float,
    *,
    angle_rad: float | None = None,
    rule: SweepRule = "min_width",
) -> list[list[tuple[XY, XY]]]:
    """The sweep lines clipped to the area: one list of segments per line, lines ordered away
    from the sweep edge, segments ordered along the line direction (``angle_rad``, default the
    direction of the sweep edge under ``rule`` (:func:`sweep_edge_angle`) with the area on its
    left)."""
    _, frame, _, stripes = _sweep_setup(polygon, swath_m, angle_rad, rule)
    return [
        [(frame.point_to_world((a, y)), frame.point_to_world((b, y))) for a, b in segs]
        for y, segs in zip(stripes.levels, stripes.segments, strict=True)
    ]


def sweep_waypoints(
    polygon: BaseGeometry,
    swath_m: float,
    *,
    direction: int = 1,
    start_xy: XY | None = None,
    angle_rad: float | None = None,
    rule: SweepRule = "min_width",
) -> list[XY]:
    """Alg. 2 ``sweep``: boustrophedon waypoints over the area, then its centre.

    Lines run parallel to the sweep edge (:func:`sweep_edge_angle` under ``rule``, or
    ``angle_rad``), spaced
    by ``swath_m``, the first and the last ``swath_m / 2`` inside the area's extent (the last
    spacing may be shorter so that the far side is covered too). Without ``start_xy`` the route
    starts on the line next to the sweep edge, at its end that makes the pattern turn
    counter-clockwise (``direction=1``) or clockwise (``-1``); with ``start_xy`` it starts at
    the corner (of any cell) nearest to that point by path length inside the area. Non-convex
    areas: see the module docstring (cells, routed transits).
    """
    direction = _check_direction(direction)
    p, frame, local, stripes = _sweep_setup(polygon, swath_m, angle_rad, rule)
    if not stripes.cells:  # degenerate sliver: no line meets it along a length
        return [area_centre(p)]
    router = _Router(local)
    if start_xy is not None:
        cur = frame.point_to_local((float(start_xy[0]), float(start_xy[1])))
        if not router.zone.covers(Point(cur)):
            q = nearest_points(local, Point(cur))[0]
            cur = (q.x, q.y)
    else:
        segs = stripes.segments[0]
        y = stripes.levels[0]
        cur = (segs[0][0], y) if direction == 1 else (segs[-1][1], y)

    pts: list[XY] = []
    todo = set(range(len(stripes.cells)))
    while todo:
        best = None
        for c in sorted(todo):
            for rank, (corner, first, leftwards) in enumerate(stripes.corners(c)):
                _, d = router.path(cur, corner)
                key = (d, c, rank)
                if best is None or key < best[0]:
                    best = (key, c, first, leftwards)
        assert best is not None
        _, c, first, leftwards = best
        todo.remove(c)
        for q in stripes.lawnmower(c, first, leftwards):
            _join(pts, router, q)
        cur = pts[-1]
    centre = frame.point_to_local(area_centre(p, inset_m=swath_m / 2.0))
    _join(pts, router, centre)
    return [frame.point_to_world(q) for q in _dedupe(pts)]


# --------------------------------------------------------------------------------------------
# expand_sweep
# --------------------------------------------------------------------------------------------


def _clip_path(points: list[XY], polygon: Polygon, router: _Router) -> list[XY]:
    """The parts of a polyline inside the area, bridged by shortest paths inside it."""
    out: list[XY] = []
    for a, b in itertools.pairwise(points):
        seg = LineString([a, b])
        if seg.length == 0.0:
            continue
        if router.zone.covers(seg):
            pieces = [(a, b)]
        else:
            inter = seg.intersection(polygon)
            ab = np.subtract(b, a)
            l2 = float(ab @ ab)
            pieces = []
            for g in getattr(inter, "geoms", [inter]):
                if isinstance(g, LineString) and g.length > 0.0:
                    c = np.asarray(g.coords)
                    t = (c - a) @ ab / l2
                    u, v = c[np.argmin(t)], c[np.argmax(t)]
                    pieces.append(
                        (float(t.min()), (float(u[0]), float(u[1])), (float(v[0]), float(v[1])))
                    )
            pieces = [(u, v) for _, u, v in sorted(pieces)]
        for u, v in pieces:
            _join(out, router, u)
            _join(out, router, v)
    return out


def expand_sweep_waypoints(
    polygon: BaseGeometry,
    swath_m: float,
    *,
    heading_rad: float = 0.0,
    position_xy: XY | None = None,
    direction: int = 1,
    rings: Literal["paper", "scaled"] = "paper",
) -> list[XY]:
    """Alg. 2 ``expand_sweep``: concentric expanding polygons around the centroid C, then C.

    Alg. 2 lines 17-25: psi_p are the headings from C to each vertex and D_p the distances; ring
    j = 1..n_p puts a waypoint at ``C + j xi_W (cos psi_p[k], sin psi_p[k])`` for every vertex
    k, taken from the starting vertex on in the order of ``direction`` (+1 counter-clockwise);
    ``n_p = round(min(D_p) / xi_W)`` (at least 1). The starting vertex minimises
    ``|psi_p - psi_u| / pi + D / max(D)`` (SELECT_VERTEX: small deviation from the glider's
    track, small distance), with D the paper's D_p, or, when ``position_xy`` is given, the
    glider's distance to that vertex's first waypoint. ``heading_rad`` is the glider's true
    heading (0 = north, clockwise).

    Deviations, so that the route stays inside and covers the area: the outermost ring is
    closed (Alg. 2 leaves its last side to the final leg to C); the path is clipped to the area
    and its outside stretches are replaced by shortest paths inside; the final point is
    :func:`area_centre`. ``rings="scaled"`` replaces the paper's equal-radius rings by copies
    of the area scaled about C by ``j / n_p`` with ``n_p = ceil(max(D_p) / xi_W)`` (every
    radial step at most xi_W), which covers irregular areas the paper's rings leave uncovered.
    """
    direction = _check_direction(direction)
    swath_m = _check_swath(swath_m)
    if rings not in ("paper", "scaled"):
        raise ValueError(f'rings must be "paper" or "scaled", got {rings!r}')
    p = _as_polygon(polygon)
    verts = _ring_vertices(p.exterior)
    cx, cy = p.centroid.x, p.centroid.y
    rel = verts - (cx, cy)
    dist = np.hypot(rel[:, 0], rel[:, 1])
    keep = dist > 1e-9
    rel, dist = rel[keep], dist[keep]
    nv = len(dist)
    psi = np.arctan2(rel[:, 1], rel[:, 0])  # mathematical angle of C -> vertex

    if rings == "paper":
        n_p = max(1, round(float(dist.min()) / swath_m))
        steps = np.column_stack([np.cos(psi), np.sin(psi)]) * swath_m  # per ring, per vertex
    else:
        n_p = max(1, math.ceil(float(dist.max()) / swath_m - 1e-9))
        steps = rel / n_p

    # SELECT_VERTEX
    track = math.pi / 2.0 - heading_rad  # true heading -> mathematical angle
    dev = np.abs((psi - track + math.pi) % (2.0 * math.pi) - math.pi) / math.pi
    if position_xy is None:
        near = dist
    else:
        first = np.array([cx, cy]) + steps
        near = np.hypot(*(first - np.asarray(position_xy, dtype=float)).T)
    near_max = float(near.max())
    score = dev + (near / near_max if near_max > 0.0 else 0.0)
    v0 = int(np.argmin(score))
    order = [(v0 + direction * i) % nv for i in range(nv)]

    raw: list[XY] = []
    for j in range(1, n_p + 1):
        for k in order:
            raw.append((float(cx + j * steps[k, 0]), float(cy + j * steps[k, 1])))
    raw.append(raw[-nv])  # close the outermost ring
    centre = area_centre(p, inset_m=swath_m / 2.0)
    raw.append(centre)
    router = _Router(p)
    out = _clip_path(raw, p, router)
    _join(out, router, centre)
    return _dedupe(out)


# --------------------------------------------------------------------------------------------
# exploration
# --------------------------------------------------------------------------------------------


def exploration_waypoints(
    priority: ArrayLike,
    centres_xy: ArrayLike,
    region_mask: ArrayLike | None,
    n: int,
    rng: np.random.Generator,
    *,
    mode: Literal["global", "local"] = "global",
    position_xy: XY | None = None,
    q_u_m: float = 1000.0,
    min_separation_m: float = 0.0,
) -> list[XY]:
    """Alg. 2 ``exploration``: up to ``n`` roulette-wheel destinations (cell centres).

    ``global``: cells of ``region_mask`` (FLAG_region, the assigned area; None: all cells).
    ``local``: also within ``q_u_m`` (Q_u) of ``position_xy`` (FLAG_vicinity). The wheel is
    :func:`skysurf.maps.grids.roulette_select` (draws without replacement, cells closer than
    ``min_separation_m`` to a chosen one leave the wheel: UPDATE_MAP); draw order is kept.
    """
    c = np.asarray(centres_xy, dtype=float)
    mask = (
        np.ones(c.shape[:-1], dtype=bool)
        if region_mask is None
        else np.asarray(region_mask, dtype=bool).copy()
    )
    if mode == "local":
        if position_xy is None:
            raise ValueError("local exploration needs position_xy")
        if not (math.isfinite(q_u_m) and q_u_m > 0.0):
            raise ValueError(f"q_u_m must be > 0, got {q_u_m!r}")
        d = np.hypot(c[..., 0] - position_xy[0], c[..., 1] - position_xy[1])
        mask &= d <= q_u_m
    elif mode != "global":
        raise ValueError(f'mode must be "global" or "local", got {mode!r}')
    return roulette_select(priority, c, mask, n, rng, min_separation_m=min_separation_m)
