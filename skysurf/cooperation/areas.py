"""Area assignment (the paper's ASSIGN_AREAS(RoI_rho, N_u, LB, UB)): the RoI split into
balanced sub-areas, one per glider, and which glider gets which.

- :func:`divide_area`: ``n`` single polygons that tile the RoI exactly (their union is the
  RoI, they do not overlap) with equal areas.
- :func:`assign_areas`: the glider -> area matching that minimises the total distance from
  the gliders to the areas' centroids (Hungarian algorithm).
- :func:`reassign_after_loss`: a glider is lost, the RoI is divided again among the others.
- :func:`area_of_roi`: RoI_rho = 1, the RoI divided; RoI_rho = 0, every glider works it all.

``method="strips"`` (the default): recursive balanced bisection. A polygon for ``n`` gliders
is cut by a straight line into two pieces for ``k`` and ``n - k`` gliders (``k = n // 2`` or
``n - n // 2`` first, so a prime ``n`` splits ``k : n - k`` proportionally), the line's
position found by root finding on the area on one side (monotone in the position), so that
the first piece has exactly ``k / n`` of the area; each piece is then divided the same way.
The cut directions tried are the normals of the sides of the minimum rotated rectangle (the
oriented bounding box: for a rotated rectangle the pieces are rectangles), of the axis-aligned
bounding box, and 12 more evenly spread angles; of the cuts whose two pieces are single
polygons, the shortest one wins (ties: the order above, so a box is cut across its longer
side), which keeps the pieces compact (for a box, strips and then a grid). A non-convex
polygon can make a straight cut leave several pieces on one side (a MultiPolygon): such a cut
is rejected, and then (1) the other directions, (2) every other ratio ``k : n - k`` (still
exact: the pieces get ``k / n`` and ``(n - k) / n`` of the area), and (3) cuts along a single
chord of the cut line (the polygon split along one segment of the line only, which always
leaves two pieces when the segment joins two points of the outer boundary; its position is
found by root finding too) are tried in turn. Areas come out equal up to the root finder's
tolerance (relative 1e-10).

``method="kmeans"``: a capacity-constrained centroidal power diagram, i.e. Lloyd iterations
of a weighted Voronoi diagram of ``n`` sites, clipped to the RoI, whose weights are solved
(Newton, on the exact cell areas) so that every cell has ``1 / n`` of the area, the sites
then moved to their cells' centroids. The cells are convex pieces of the RoI (hexagon-like
when ``n`` is large) when the RoI is convex. In a non-convex RoI a cell may be disconnected:
the division then falls back to ``"strips"`` with a :class:`RuntimeWarning`.

The pieces form a correctly noded coverage (:func:`shapely.coverage_is_valid`): neighbours
share their edges vertex for vertex, so their union is exact. Their outer edges follow the
RoI's only up to rounding, and GEOS' overlay can return nonsense on such nearly coincident
linework (libgeos/geos#1344, GEOS 3.14: ``piece.difference(roi)`` the whole piece): compare a
piece with the RoI by predicates (``roi.buffer(tiny).covers(piece)``) or an overlay with
``grid_size``.

Frame and units: local flat-earth frame, x east, y north, metres (any consistent unit works).
Brain-side code: never imports ``skysurf.world``.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from typing import Literal

import numpy as np
import shapely
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import brentq, linear_sum_assignment
from shapely.geometry import LineString, Point, Polygon
from shapely.geometry.base import BaseGeometry
from shapely.geometry.polygon import orient
from shapely.ops import split

__all__ = [
    "area_of_roi",
    "assign_areas",
    "divide_area",
    "reassign_after_loss",
]

XY = tuple[float, float]
Method = Literal["strips", "kmeans"]

_REL_AREA_TOL = 1e-10  # root finding: relative error of a piece's area
_REL_SNAP = 1e-9  # a cut this close (relative to the size) to a vertex goes through it
_REL_SLIVER = 1e-12  # polygonal bits smaller than this (relative area) are noise
_N_EXTRA_ANGLES = 12


# --------------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------------


def _as_polygon(polygon: BaseGeometry) -> Polygon:
    if not isinstance(polygon, Polygon):
        raise TypeError(f"expected a shapely Polygon, got {type(polygon).__name__}")
    if polygon.is_empty or not polygon.is_valid or polygon.area <= 0.0:
        raise ValueError("the area must be a valid, non-empty polygon")
    return orient(polygon, 1.0)


def _check_n(n: int, what: str = "n") -> int:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"{what} must be an integer >= 1, got {n!r}")
    return int(n)


def _size(p: BaseGeometry) -> float:
    x0, y0, x1, y1 = p.bounds
    return max(x1 - x0, y1 - y0, 1e-300)


def _single(geom: BaseGeometry, ref_area: float) -> Polygon | None:
    """The one polygon of ``geom`` (slivers and lines dropped), or None if there are several."""
    parts = [
        g
        for g in getattr(geom, "geoms", [geom])
        if isinstance(g, Polygon) and g.area > _REL_SLIVER * ref_area
    ]
    if len(parts) != 1 or not parts[0].is_valid:
        return None
    return orient(parts[0], 1.0)


def _unit(theta: float) -> NDArray[np.float64]:
    return np.array([math.cos(theta), math.sin(theta)])


def _halfplane(p: Polygon, u: NDArray, t: float, *, lower: bool) -> Polygon:
    """A quadrilateral covering ``p`` on one side of the line ``u . x = t`` (``lower``:
    ``u . x <= t``); both sides built from the same two points on the line."""
    c = np.asarray(p.centroid.coords[0])
    big = 4.0 * _size(p) + abs(t - float(u @ c))
    v = np.array([-u[1], u[0]])
    foot = c + (t - float(u @ c)) * u
    a, b = foot - big * v, foot + big * v
    d = -big * u if lower else big * u
    return Polygon([tuple(a), tuple(b), tuple(b + d), tuple(a + d)])


def _projections(p: Polygon, u: NDArray) -> NDArray[np.float64]:
    pts = [np.asarray(r.coords)[:-1] for r in (p.exterior, *p.interiors)]
    return np.concatenate(pts) @ u


def _root(g: Callable[[float], float], lo: float, hi: float, target: float) -> float | None:
    """A root of g(t) = target in [lo, hi] (g continuous there), None if not bracketed."""
    glo, ghi = g(lo) - target, g(hi) - target
    if glo == 0.0:
        return lo
    if ghi == 0.0:
        return hi
    if (glo > 0.0) == (ghi > 0.0):
        return None
    return float(brentq(lambda t: g(t) - target, lo, hi, xtol=1e-13 * (hi - lo), rtol=1e-15))


# --------------------------------------------------------------------------------------------
# strips: recursive balanced bisection
# --------------------------------------------------------------------------------------------


def _directions(p: Polygon) -> list[float]:
    """Cut normals to try, in order of preference, as angles in [0, pi)."""
    out: list[float] = []

    def add(theta: float) -> None:
        theta %= math.pi
        if all(abs((theta - o + math.pi / 2) % math.pi - math.pi / 2) > 1e-9 for o in out):
            out.append(theta)

    rect = shapely.oriented_envelope(p)
    if isinstance(rect, Polygon):
        c = np.asarray(rect.exterior.coords)
        e = [c[1] - c[0], c[2] - c[1]]
        e.sort(key=lambda v: -math.hypot(v[0], v[1]))  # the longer side first
        for v in e:
            add(math.atan2(v[1], v[0]))  # cut across the side: normal along it
    x0, y0, x1, y1 = p.bounds
    add(0.0 if x1 - x0 >= y1 - y0 else math.pi / 2)
    add(math.pi / 2 if x1 - x0 >= y1 - y0 else 0.0)
    for i in range(_N_EXTRA_ANGLES):
        add(math.pi * i / _N_EXTRA_ANGLES)
    return out


def _line_cut(p: Polygon, theta: float, frac: float) -> tuple[Polygon, Polygon, float] | None:
    """Cut by the whole line of normal ``theta`` leaving ``frac`` of the area below it:
    (below, above, cut length), or None if either side is not a single polygon."""
    u = _unit(theta)
    area = p.area
    proj = _projections(p, u)
    lo, hi = float(proj.min()), float(proj.max())
    shapely.prepare(p)

    def below(t: float) -> float:
        return p.intersection(_halfplane(p, u, t, lower=True)).area

    t = _root(below, lo, hi, frac * area)
    if t is None:
        return None
    near = proj[np.abs(proj - t) <= _REL_SNAP * _size(p)]
    if len(near):  # through the vertex: no needle-thin spikes beside it
        t = float(near[np.argmin(np.abs(near - t))])
    a = _single(p.intersection(_halfplane(p, u, t, lower=True)), area)
    b = _single(p.intersection(_halfplane(p, u, t, lower=False)), area)
    if a is None or b is None:
        return None
    if abs(a.area - frac * area) > 1e-9 * area or abs(b.area - (1.0 - frac) * area) > 1e-9 * area:
        return None  # an overlay went wrong (nearly coincident edges): not this cut
    return a, b, a.intersection(b).length


def _chord_split(
    p: Polygon, u: NDArray, t: float, w_ref: float, lo: float, hi: float
) -> tuple[Polygon, Polygon] | None:
    """Split ``p`` along the segment of the line ``u . x = t`` through ``t u + w_ref v``:
    (the piece on the ``u . x < t`` side, the other), or None."""
    v = np.array([-u[1], u[0]])
    q = t * u + w_ref * v
    line = LineString([tuple(t * u + lo * v), tuple(t * u + hi * v)])
    inter = line.intersection(p)
    chord = None
    for g in getattr(inter, "geoms", [inter]):
        if isinstance(g, LineString) and g.length > 0.0 and g.distance(Point(q)) < 1e-9 * (hi - lo):
            chord = g
    if chord is None:
        return None
    c = np.asarray(chord.coords)
    a, b = c[0], c[-1]
    ab = (b - a) / np.linalg.norm(b - a)
    eps = 1e-9 * (hi - lo)
    pieces = split(p, LineString([tuple(a - eps * ab), tuple(b + eps * ab)]))
    polys = [g for g in pieces.geoms if isinstance(g, Polygon) and g.area > 0.0]
    if len(polys) != 2 or abs(polys[0].area + polys[1].area - p.area) > 1e-9 * p.area:
        return None
    probe = Point(q - 1e-6 * (hi - lo) * u)
    polys.sort(key=lambda g: g.distance(probe))
    return orient(polys[0], 1.0), orient(polys[1], 1.0)


def _chord_cut(p: Polygon, theta: float, frac: float) -> tuple[Polygon, Polygon] | None:
    """Cut along a single chord of a line of normal ``theta`` leaving ``frac`` of the area on
    the chord's ``u . x < t`` side; the chord is followed through a fixed point of a line
    across the cuts (``w = w_ref``) as ``t`` moves."""
    u = _unit(theta)
    v = np.array([-u[1], u[0]])
    area = p.area
    s = _projections(p, u)
    w = _projections(p, v)
    wlo, whi = float(w.min()) - 1.0, float(w.max()) + 1.0
    span = float(s.max() - s.min())
    for w_ref in np.linspace(w.min(), w.max(), 11)[1:-1]:
        ray = LineString([tuple(s.min() * u + w_ref * v - u), tuple(s.max() * u + w_ref * v + u)])
        inside = ray.intersection(p)
        for seg in getattr(inside, "geoms", [inside]):
            if not isinstance(seg, LineString) or seg.length <= 1e-6 * span:
                continue
            ts = sorted(float(np.asarray(c) @ u) for c in seg.coords)
            grid = np.linspace(ts[0], ts[-1], 18)[1:-1]
            vals = []
            for t in grid:
                cut = _chord_split(p, u, t, w_ref, wlo, whi)
                vals.append(None if cut is None else cut[0].area - frac * area)
            for i in range(len(grid) - 1):
                if vals[i] is None or vals[i + 1] is None or (vals[i] > 0) == (vals[i + 1] > 0):
                    continue
                t0, t1 = float(grid[i]), float(grid[i + 1])
                for _ in range(200):  # bisection: the area may jump where chords merge
                    tm = 0.5 * (t0 + t1)
                    cut = _chord_split(p, u, tm, w_ref, wlo, whi)
                    if cut is None:
                        break
                    err = cut[0].area - frac * area
                    if abs(err) <= _REL_AREA_TOL * area:
                        return cut
                    if (err > 0) == (vals[i] > 0):
                        t0 = tm
                    else:
                        t1 = tm
                    if t1 - t0 <= 1e-15 * span:
                        break
    return None


def _ratios(n: int) -> tuple[list[int], list[int]]:
    """The split sizes k (first piece for k gliders): the balanced ones, then the others."""
    ks = sorted(range(1, n), key=lambda k: (abs(2 * k - n), k))
    best = [k for k in ks if abs(2 * k - n) == abs(2 * ks[0] - n)]
    return best, [k for k in ks if k not in best]


def _bisect(p: Polygon, n: int) -> tuple[Polygon, int, Polygon, int]:
    dirs = _directions(p)
    balanced, others = _ratios(n)
    for ks in (balanced, others):
        best = None
        for k in ks:
            for rank, theta in enumerate(dirs):
                cut = _line_cut(p, theta, k / n)
                if cut is None:
                    continue
                key = (cut[2] * (1.0 + 1e-9 * rank), rank)  # ties: the order of preference
                if best is None or key < best[0]:
                    best = (key, cut[0], k, cut[1])
        if best is not None:
            _, a, k, b = best
            return a, k, b, n - k
    for k in balanced + others:
        for theta in dirs:
            cut = _chord_cut(p, theta, k / n)
            if cut is not None:
                return cut[0], k, cut[1], n - k
    raise ValueError(f"cannot divide this polygon into {n} single polygons by straight cuts")


def _strips(p: Polygon, n: int) -> list[Polygon]:
    if n == 1:
        return [p]
    a, ka, b, kb = _bisect(p, n)
    return _strips(a, ka) + _strips(b, kb)


# --------------------------------------------------------------------------------------------
# kmeans: capacity-constrained centroidal power diagram
# --------------------------------------------------------------------------------------------


def _bisector(sites: NDArray, weights: NDArray, i: int, j: int) -> tuple[NDArray, float]:
    """The power bisector of sites i and j as ``u . x = t``, site i on the ``<=`` side."""
    d = sites[j] - sites[i]
    dn = float(np.hypot(*d))
    t = (sites[j] @ sites[j] - sites[i] @ sites[i] + weights[i] - weights[j]) / (2.0 * dn)
    return d / dn, float(t)


def _power_cells(p: Polygon, sites: NDArray, weights: NDArray) -> list[BaseGeometry]:
    """The cells of the power diagram of (sites, weights), clipped to ``p``."""
    cells = []
    for i in range(len(sites)):
        cell: BaseGeometry = p
        for j in range(len(sites)):
            if j != i and not cell.is_empty:
                u, t = _bisector(sites, weights, i, j)
                cell = cell.intersection(_halfplane(p, u, t, lower=True))
        cells.append(cell)
    return cells


def _edge_length_on(cell: BaseGeometry, u: NDArray, t: float, tol: float) -> float:
    """Length of the boundary of ``cell`` lying on the line ``u . x = t``."""
    total = 0.0
    for g in getattr(cell, "geoms", [cell]):
        if not isinstance(g, Polygon):
            continue
        for ring in (g.exterior, *g.interiors):
            c = np.asarray(ring.coords)
            on = np.abs(c @ u - t) <= tol
            both = on[:-1] & on[1:]
            if both.any():
                seg = np.diff(c, axis=0)[both]
                total += float(np.hypot(seg[:, 0], seg[:, 1]).sum())
    return total


def _balance(
    p: Polygon, sites: NDArray, weights: NDArray, rel_tol: float
) -> tuple[list[BaseGeometry], NDArray]:
    """Newton on the power weights until every cell has 1/n of the area (to ``rel_tol``):
    dA_i/dw_j = -L_ij / (2 |s_i - s_j|) for neighbours i != j, L_ij their common edge."""
    n = len(sites)
    area = p.area
    target = area / n
    tol = 1e-9 * _size(p)
    cells = _power_cells(p, sites, weights)
    areas = np.array([c.area for c in cells])
    for _ in range(100):
        err = areas - target
        if np.max(np.abs(err)) <= rel_tol * area:
            break
        jac = np.zeros((n, n))
        for i in range(n):
            for j in range(i + 1, n):
                u, t = _bisector(sites, weights, i, j)
                length = _edge_length_on(cells[i], u, t, tol)
                if length > 0.0:
                    g = length / (2.0 * float(np.hypot(*(sites[i] - sites[j]))))
                    jac[i, j] = jac[j, i] = -g
                    jac[i, i] += g
                    jac[j, j] += g
        step = np.linalg.lstsq(jac, -err, rcond=None)[0]
        step -= step.mean()
        scale = 1.0
        for _ in range(40):  # damped: every cell stays non-empty and the error shrinks
            w_new = weights + scale * step
            c_new = _power_cells(p, sites, w_new)
            a_new = np.array([c.area for c in c_new])
            if a_new.min() > 0.0 and np.max(np.abs(a_new - target)) < np.max(np.abs(err)):
                weights, cells, areas = w_new, c_new, a_new
                break
            scale /= 2.0
        else:
            break
    return cells, weights


def _kmeans(
    p: Polygon, n: int, rng: np.random.Generator | None, iterations: int = 40
) -> list[Polygon]:
    if n == 1:
        return [p]
    if rng is None:
        sites = np.array([c.centroid.coords[0] for c in _strips(p, n)])
    else:
        x0, y0, x1, y1 = p.bounds
        shapely.prepare(p)
        pts: list[XY] = []
        while len(pts) < n:
            q = (float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1)))
            if p.contains(Point(q)) and all(q != r for r in pts):
                pts.append(q)
        sites = np.array(pts)
    weights = np.zeros(n)
    size = _size(p)
    for _ in range(iterations):  # Lloyd: sites to the centroids of their balanced cells
        cells, weights = _balance(p, sites, weights, 1e-6)
        new = np.array([c.centroid.coords[0] for c in cells])
        moved = float(np.max(np.hypot(*(new - sites).T)))
        sites = new
        if moved <= 1e-4 * size:
            break
    cells, _ = _balance(p, sites, weights, _REL_AREA_TOL)
    out = [_single(c, p.area) for c in cells]
    areas = np.array([c.area for c in cells])
    if any(c is None for c in out) or np.ptp(areas) > 1e-6 * areas.mean():
        warnings.warn(
            "kmeans: a power-diagram cell is disconnected or unbalanced in this RoI; "
            'using method="strips"',
            RuntimeWarning,
            stacklevel=3,
        )
        return _strips(p, n)
    return [c for c in out if c is not None]


# --------------------------------------------------------------------------------------------
# noding: the pieces as an exact coverage
# --------------------------------------------------------------------------------------------


def _node(pieces: list[Polygon], size: float) -> list[Polygon]:
    """Make the pieces a correctly noded coverage: vertices closer than a hair (1e-9 of the
    size) become one, and a vertex of a piece lying on a neighbour's edge (where a later cut
    met an earlier one) is inserted into that edge. Without it, the shared edges differ by
    rounding and GEOS' unary_union can drop a whole piece."""
    if len(pieces) < 2:
        return pieces
    tol = 1e-9 * size
    rings = [[np.asarray(r.coords) for r in (q.exterior, *q.interiors)] for q in pieces]
    allv = np.concatenate([c for rs in rings for c in rs])
    reps: list[NDArray] = []
    for v in allv[np.lexsort((allv[:, 1], allv[:, 0]))]:
        if not reps or np.hypot(*(v - reps[-1])) > tol:
            near = [r for r in reps[-8:] if np.hypot(*(v - r)) <= tol]
            if not near:
                reps.append(v)
    rep = np.asarray(reps)

    def canon(c: NDArray) -> NDArray:
        d = np.hypot(c[:, None, 0] - rep[None, :, 0], c[:, None, 1] - rep[None, :, 1])
        k = np.argmin(d, axis=1)
        return np.where((d[np.arange(len(c)), k] <= tol)[:, None], rep[k], c)

    ref = shapely.multipoints(rep)
    out = []
    for q, rs in zip(pieces, rings, strict=True):
        cq = Polygon(canon(rs[0]), [canon(r) for r in rs[1:]])
        sq = shapely.snap(cq, ref, tol)
        best = sq if isinstance(sq, Polygon) and sq.is_valid else cq
        out.append(orient(best, 1.0) if best.is_valid else q)
    return out


# --------------------------------------------------------------------------------------------
# public API
# --------------------------------------------------------------------------------------------


def divide_area(
    polygon: BaseGeometry,
    n: int,
    *,
    rng: np.random.Generator | None = None,
    method: Method = "strips",
) -> list[Polygon]:
    """``n`` single polygons (counter-clockwise exteriors) that tile ``polygon``: their union
    is it, they do not overlap, their areas are equal (to a relative 1e-10 with
    ``"strips"``; 1e-6 with ``"kmeans"``). ``"strips"`` is deterministic; ``rng`` only seeds
    the initial sites of ``"kmeans"`` (None: the centroids of the strips). Pieces come in
    the order of the recursive cuts (for a box: strip by strip). See the module docstring.

    Raises ValueError if a straight-cut division into single polygons is not found.
    """
    p = _as_polygon(polygon)
    n = _check_n(n)
    if method == "strips":
        return _node(_strips(p, n), _size(p))
    if method == "kmeans":
        return _node(_kmeans(p, n, rng), _size(p))
    raise ValueError(f'method must be "strips" or "kmeans", got {method!r}')


def _positions(positions_xy: ArrayLike) -> NDArray[np.float64]:
    pos = np.asarray(positions_xy, dtype=float)
    if pos.ndim != 2 or pos.shape[1] != 2 or not np.all(np.isfinite(pos)):
        raise ValueError("positions_xy must be finite (x, y) pairs, shape (m, 2)")
    return pos


def assign_areas(areas: Sequence[BaseGeometry], positions_xy: ArrayLike) -> list[int]:
    """``out[i]``: the index of the area glider ``i`` (at ``positions_xy[i]``) works.

    Minimises the sum of the distances from each glider to its area's centroid (Hungarian
    algorithm); every glider gets its own area (with as many gliders as areas: a
    permutation). Deterministic; equal costs (identical areas, RoI_rho = 0) go to the lowest
    index in order, i.e. glider ``i`` gets area ``i``.
    """
    pos = _positions(positions_xy)
    if len(areas) == 0:
        raise ValueError("no areas to assign")
    if len(pos) > len(areas):
        raise ValueError(f"{len(pos)} gliders for only {len(areas)} areas")
    cent = np.array([a.centroid.coords[0] for a in areas], dtype=float)
    cost = np.hypot(pos[:, None, 0] - cent[None, :, 0], pos[:, None, 1] - cent[None, :, 1])
    # tie-break towards the identity without changing any strictly better matching
    scale = max(float(cost.max()), 1.0)
    m, k = cost.shape
    off = 1e-9 * scale / (m * k) * (np.arange(m)[:, None] != np.arange(k)[None, :])
    rows, cols = linear_sum_assignment(cost + off)
    out = [0] * m
    for r, c in zip(rows, cols, strict=True):
        out[int(r)] = int(c)
    return out


def reassign_after_loss(
    areas: Sequence[BaseGeometry],
    lost_index: int,
    positions_xy_of_remaining: ArrayLike,
    *,
    roi: BaseGeometry | None = None,
    rng: np.random.Generator | None = None,
    method: Method = "strips",
) -> list[Polygon]:
    """After glider ``lost_index`` (of ``len(areas)``, area ``i`` for glider ``i``) is lost:
    ``out[j]`` is the new area of the ``j``-th remaining glider (``positions_xy_of_remaining``
    in the gliders' order with the lost one left out).

    The RoI (``roi``, or the union of ``areas``) is divided afresh into ``n - 1`` balanced
    areas (:func:`divide_area`) matched to the remaining gliders by :func:`assign_areas`. If
    the areas overlap (RoI_rho = 0: everyone works the whole RoI) every remaining glider gets
    the whole RoI again.
    """
    n = len(areas)
    if n < 2:
        raise ValueError("a loss needs at least two gliders")
    if not (0 <= int(lost_index) < n):
        raise ValueError(f"lost_index must be in [0, {n}), got {lost_index!r}")
    pos = _positions(positions_xy_of_remaining)
    if len(pos) != n - 1:
        raise ValueError(f"expected {n - 1} remaining positions, got {len(pos)}")
    union = shapely.unary_union(list(areas))
    total = float(sum(a.area for a in areas))
    shared = total > union.area * (1.0 + 1e-6)
    if roi is None:
        roi = _clean_union(union)
    roi = _as_polygon(roi)
    if shared:
        return [roi] * (n - 1)
    new = divide_area(roi, n - 1, rng=rng, method=method)
    return [new[i] for i in assign_areas(new, pos)]


def _clean_union(union: BaseGeometry) -> Polygon:
    """The union of adjoining pieces, without the hairline gaps rounding may leave."""
    ref = union.area
    parts = [g for g in getattr(union, "geoms", [union]) if isinstance(g, Polygon) and g.area > 0.0]
    if not parts:
        raise ValueError("the areas are empty")
    big = max(parts, key=lambda g: g.area)
    if sum(g.area for g in parts) - big.area > 1e-9 * ref:
        raise ValueError("the areas do not form a single connected RoI; pass roi=")
    holes = [r for r in big.interiors if Polygon(r).area > 1e-9 * ref]
    return orient(Polygon(big.exterior, holes), 1.0)


def area_of_roi(
    rho: int,
    polygon: BaseGeometry,
    n: int,
    *,
    rng: np.random.Generator | None = None,
    method: Method = "strips",
) -> list[Polygon]:
    """ASSIGN_AREAS' areas: ``rho = 1`` (RoI_rho, divided), :func:`divide_area`;
    ``rho = 0`` (shared), the whole RoI for each of the ``n`` gliders."""
    n = _check_n(n)
    if rho not in (0, 1):
        raise ValueError(f"rho must be 0 or 1, got {rho!r}")
    if int(rho) == 1:
        return divide_area(polygon, n, rng=rng, method=method)
    return [_as_polygon(polygon)] * n
