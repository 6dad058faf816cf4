"""No-fly zones: polygons a glider must never fly into, and random irregular ones for benchmarks.

:class:`NoFlyZones` wraps shapely polygons in the local frame (x east, y north, metres) with
prepared geometry for the questions planners ask many times a second: is a point inside, is a
segment clear of every zone by a margin, how far is the nearest zone, which zones lie within a
range, and where are the corners to steer around.

Margins are exact from the safe side: the buffer used for a clearance test of ``margin_m`` is
built with its arc vertices pushed out so that the polygon *contains* the true
``margin_m``-neighbourhood of the zones (a plain buffer's chords cut inside it). Corners for
planning (:meth:`NoFlyZones.corners`) are the convex vertices of a coarser buffer that contains
the clearance buffer, so a straight leg between two consecutive corners of one zone is clear.

The geometry is pure: the world holds the truth of where the zones are; a planner on the brain
side is handed an object with these methods by ``skysurf.sim`` (the brain never imports
``skysurf.world``).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from functools import cached_property

import numpy as np
import shapely
from numpy.typing import ArrayLike, NDArray
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

__all__ = ["NoFlyZones", "random_irregular_zones"]

_CHECK_QUAD_SEGS = 16  # arcs of clearance buffers: 16 segments per quarter circle
_CORNER_QUAD_SEGS = 3  # arcs of corner buffers: coarse, few corners to search over
CORNER_EXTRA_M = 1.0
"""Corners sit this much further out than the clearance margin (so legs between them clear)."""


def _outer_radius(margin_m: float, quad_segs: int) -> float:
    """Buffer distance whose chord polygon contains the true ``margin_m`` disc buffer."""
    return margin_m / math.cos(math.pi / (4 * quad_segs))


def _as_polygon(zone: Polygon | ArrayLike) -> Polygon:
    poly = zone if isinstance(zone, Polygon) else Polygon(np.asarray(zone, dtype=float))
    if poly.is_empty or not poly.is_valid or poly.area <= 0.0:
        raise ValueError("a no-fly zone must be a valid polygon with a positive area")
    return poly


class NoFlyZones:
    """A set of no-fly polygons with fast, exact-from-the-safe-side geometric queries."""

    def __init__(
        self, zones: Iterable[Polygon | ArrayLike], names: Sequence[str] | None = None
    ) -> None:
        self.polygons: tuple[Polygon, ...] = tuple(_as_polygon(z) for z in zones)
        if names is None:
            names = [f"zone-{i + 1}" for i in range(len(self.polygons))]
        if len(names) != len(self.polygons):
            raise ValueError("one name per zone")
        self.names: tuple[str, ...] = tuple(names)
        self._array = np.array(self.polygons, dtype=object)
        for p in self.polygons:
            shapely.prepare(p)
        self._buffers: dict[float, BaseGeometry] = {}
        self._corners: dict[float, NDArray[np.float64]] = {}

    def __len__(self) -> int:
        return len(self.polygons)

    def __bool__(self) -> bool:
        return bool(self.polygons)

    def __repr__(self) -> str:
        return f"NoFlyZones({len(self)} zones)"

    @cached_property
    def union(self) -> BaseGeometry:
        """All zones as one (prepared) geometry."""
        u = shapely.union_all(self._array) if self.polygons else shapely.Polygon()
        shapely.prepare(u)
        return u

    def subset(self, indices: Iterable[int]) -> NoFlyZones:
        """The zones with these indices (in this order)."""
        idx = list(indices)
        return NoFlyZones([self.polygons[i] for i in idx], [self.names[i] for i in idx])

    # ---------------------------------------------------------------- points and distances

    def contains(self, x_m: float, y_m: float) -> bool:
        """True when the point is inside a zone or on its edge."""
        return bool(self.polygons) and bool(shapely.intersects_xy(self.union, x_m, y_m))

    def contains_many(self, xy_m: ArrayLike) -> NDArray[np.bool_]:
        """Vectorised :meth:`contains` over an (n, 2) array."""
        xy = np.asarray(xy_m, dtype=float).reshape(-1, 2)
        if not self.polygons:
            return np.zeros(len(xy), dtype=bool)
        return shapely.intersects_xy(self.union, xy[:, 0], xy[:, 1])

    def distance(self, x_m: float, y_m: float) -> float:
        """Distance from the point to the nearest zone (0 inside one); inf without zones."""
        if not self.polygons:
            return math.inf
        return float(shapely.distance(self.union, shapely.Point(x_m, y_m)))

    def distances(self, x_m: float, y_m: float) -> NDArray[np.float64]:
        """Distance from the point to each zone, in zone order."""
        return shapely.distance(self._array, shapely.Point(x_m, y_m)).astype(float)

    def within(self, x_m: float, y_m: float, range_m: float) -> list[int]:
        """Indices of the zones whose nearest point is at most ``range_m`` away (perception)."""
        if not self.polygons:
            return []
        return [int(i) for i in np.flatnonzero(self.distances(x_m, y_m) <= range_m)]

    # ---------------------------------------------------------------- margins and segments

    def buffer(self, margin_m: float) -> BaseGeometry:
        """The union of the zones grown by at least ``margin_m`` everywhere (prepared, cached)."""
        key = round(float(margin_m), 6)
        geom = self._buffers.get(key)
        if geom is None:
            if key <= 0.0 or not self.polygons:
                geom = self.union
            else:
                r = _outer_radius(key, _CHECK_QUAD_SEGS)
                geom = shapely.union_all(shapely.buffer(self._array, r, quad_segs=_CHECK_QUAD_SEGS))
                shapely.prepare(geom)
            self._buffers[key] = geom
        return geom

    def inflated(self, margin_m: float) -> NoFlyZones:
        """The zones grown by ``margin_m`` (overlapping ones merged) as a new zone set."""
        if margin_m < 0.0:
            raise ValueError("margin_m must be >= 0")
        geom = self.buffer(margin_m)
        parts = list(getattr(geom, "geoms", [geom])) if not geom.is_empty else []
        return NoFlyZones([Polygon(p.exterior) for p in parts])

    def segment_clear(self, a: ArrayLike, b: ArrayLike, margin_m: float = 0.0) -> bool:
        """True when the straight segment a -> b keeps at least ``margin_m`` from every zone."""
        if not self.polygons:
            return True
        a2 = np.asarray(a, dtype=float)[:2]
        b2 = np.asarray(b, dtype=float)[:2]
        line = shapely.linestrings([a2, b2]) if np.any(a2 != b2) else shapely.Point(a2)
        return not bool(shapely.intersects(self.buffer(margin_m), line))

    def segments_clear(
        self, a: ArrayLike, b: ArrayLike, margin_m: float = 0.0
    ) -> NDArray[np.bool_]:
        """Vectorised :meth:`segment_clear`: (n, 2) starts and (n, 2) ends (or one of them (2,))."""
        a2 = np.atleast_2d(np.asarray(a, dtype=float))[:, :2]
        b2 = np.atleast_2d(np.asarray(b, dtype=float))[:, :2]
        a2, b2 = np.broadcast_arrays(a2, b2)
        if not self.polygons or len(a2) == 0:
            return np.ones(len(a2), dtype=bool)
        coords = np.stack([a2, b2], axis=1)
        same = np.all(a2 == b2, axis=1)
        coords[same, 1] += 1e-9  # a zero-length leg becomes a point-sized segment
        lines = shapely.linestrings(coords)
        return ~shapely.intersects(self.buffer(margin_m), lines)

    def length_inside(self, path_xy: ArrayLike, margin_m: float = 0.0) -> float:
        """Length of a polyline that lies inside the zones grown by ``margin_m``."""
        xy = np.asarray(path_xy, dtype=float)[:, :2]
        if not self.polygons or len(xy) < 2:
            return 0.0
        line = shapely.LineString(xy)
        return float(shapely.intersection(line, self.buffer(margin_m)).length)

    # ---------------------------------------------------------------- corners

    def corner_buffer(self, margin_m: float) -> BaseGeometry:
        """The coarse buffer whose vertices are the planning corners (contains ``buffer``)."""
        r = _outer_radius(margin_m + CORNER_EXTRA_M, _CORNER_QUAD_SEGS)
        return shapely.union_all(shapely.buffer(self._array, r, quad_segs=_CORNER_QUAD_SEGS))

    def corners(self, margin_m: float) -> NDArray[np.float64]:
        """Convex outer vertices (n, 2) to steer around, at least ``margin_m`` from every zone.

        Vertices of the coarse corner buffer's outer rings where the ring turns outwards; a
        shortest path among the zones bends only at such points. Cached per margin.
        """
        key = round(float(margin_m), 6)
        cached = self._corners.get(key)
        if cached is not None:
            return cached
        if not self.polygons:
            out = np.zeros((0, 2))
        else:
            geom = self.corner_buffer(key)
            parts = list(getattr(geom, "geoms", [geom]))
            found = []
            for part in parts:
                ring = np.asarray(shapely.geometry.polygon.orient(part, 1.0).exterior.coords)[:-1]
                prev = np.roll(ring, 1, axis=0)
                nxt = np.roll(ring, -1, axis=0)
                d1 = ring - prev
                d2 = nxt - ring
                cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
                found.append(ring[cross > 1e-9])  # counter-clockwise ring: left turn = convex
            out = np.concatenate(found) if found else np.zeros((0, 2))
        out = np.ascontiguousarray(out, dtype=float)
        out.setflags(write=False)
        self._corners[key] = out
        return out

    def visible_corners(
        self, x_m: float, y_m: float, range_m: float, margin_m: float
    ) -> NDArray[np.float64]:
        """Corners of the zones perceived from (x, y) within ``range_m`` (HwH's search space)."""
        idx = self.within(x_m, y_m, range_m)
        return self.subset(idx).corners(margin_m) if idx else np.zeros((0, 2))

    def zone_of_corners(self, margin_m: float) -> NDArray[np.int64]:
        """For each corner of :meth:`corners`, the index of the zone it was built around."""
        pts = self.corners(margin_m)
        if len(pts) == 0:
            return np.zeros(0, dtype=np.int64)
        d = np.stack([shapely.distance(p, shapely.points(pts)) for p in self.polygons], axis=1)
        return np.argmin(d, axis=1).astype(np.int64)


def _irregular_polygon(
    rng: np.random.Generator,
    centre_xy: tuple[float, float],
    radius_m: float,
    n_vertices: int,
    spikiness: float,
) -> Polygon:
    """A star-shaped polygon: sorted random angles, radii in [1 - spikiness, 1] x radius."""
    gaps = rng.uniform(0.5, 1.5, n_vertices)
    angles = np.cumsum(gaps / gaps.sum() * 2.0 * math.pi) + rng.uniform(0.0, 2.0 * math.pi)
    radii = radius_m * rng.uniform(1.0 - spikiness, 1.0, n_vertices)
    xy = np.column_stack(
        [centre_xy[0] + radii * np.cos(angles), centre_xy[1] + radii * np.sin(angles)]
    )
    return Polygon(xy)


def random_irregular_zones(
    rng: np.random.Generator,
    n: int,
    subarea_m: tuple[float, float, float, float],
    *,
    radius_min_m: float = 200.0,
    radius_max_m: float = 450.0,
    vertices_min: int = 5,
    vertices_max: int = 9,
    spikiness: float = 0.5,
    gap_m: float = 0.0,
    keep_clear: Sequence[BaseGeometry] = (),
    clear_m: float = 0.0,
    max_tries: int = 10_000,
) -> NoFlyZones:
    """``n`` random irregular (star-shaped) zones inside the box ``subarea_m``.

    ``subarea_m`` is (x_min, y_min, x_max, y_max). Zones do not overlap and keep ``gap_m``
    from each other, and keep ``clear_m`` from every geometry in ``keep_clear`` (take-off
    zones, a destination). Raises ValueError when ``max_tries`` draws cannot place them.
    """
    x0, y0, x1, y1 = subarea_m
    if not (x1 > x0 and y1 > y0):
        raise ValueError("subarea_m must be (x_min, y_min, x_max, y_max) with max > min")
    if not (0.0 < radius_min_m <= radius_max_m):
        raise ValueError("need 0 < radius_min_m <= radius_max_m")
    if not (3 <= vertices_min <= vertices_max):
        raise ValueError("need 3 <= vertices_min <= vertices_max")
    clear = shapely.union_all(list(keep_clear)).buffer(clear_m) if keep_clear else None
    placed: list[Polygon] = []
    tries = 0
    while len(placed) < n:
        tries += 1
        if tries > max_tries:
            raise ValueError(f"could not place {n} zones in {max_tries} tries")
        r = rng.uniform(radius_min_m, radius_max_m)
        if 2 * r >= min(x1 - x0, y1 - y0):
            continue
        c = (rng.uniform(x0 + r, x1 - r), rng.uniform(y0 + r, y1 - r))
        k = int(rng.integers(vertices_min, vertices_max + 1))
        poly = _irregular_polygon(rng, c, r, k, spikiness)
        if not poly.is_valid:
            continue
        if clear is not None and poly.intersects(clear):
            continue
        if any(poly.distance(q) <= gap_m for q in placed):
            continue
        placed.append(poly)
    return NoFlyZones(placed)
