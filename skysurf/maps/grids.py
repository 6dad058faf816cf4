"""Grid maps over the region of interest: lift probability, mission map, priority, roulette wheel.

The paper (Alg. 1 and 2, Sec. 4.3) keeps a grid-based M_lift_prob, a feature-based M_mission and
builds from them a priority map M_priority, from which the exploration sub-mission draws "a set
of the most promising and distinct waypoints" with a roulette wheel. The paper gives no formulas;
skysurf's reading: 200 m cells; lift probability from a decayed count of
lift encounters with a small prior; target likelihood likewise from decayed detections; idleness
is the time since a cell's centre was last inside the camera footprint; the priority is a
weighted sum of the three layers, each normalised to [0, 1].

Arrays are indexed ``[row, col]`` with ``row`` along y (north) and ``col`` along x (east), shape
``(ny, nx)``; cell ``[0, 0]`` is the south-west one. Brain-side code: never imports
``skysurf.world``. Randomness only through a caller's ``numpy.random.Generator``.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import ArrayLike, NDArray
from shapely.geometry.base import BaseGeometry

__all__ = [
    "DEFAULT_CELL_M",
    "DEFAULT_PRIOR",
    "DEFAULT_TAU_S",
    "Grid",
    "LiftProbabilityGrid",
    "MissionMap",
    "TargetRecord",
    "priority_map",
    "roulette_select",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

DEFAULT_CELL_M = 200.0
DEFAULT_TAU_S = 1800.0
"""Decay time constant of encounter counts: thermals favour places, each lives ~8 min."""
DEFAULT_PRIOR = 0.05
"""Pseudo-count of every cell: probability 1 - exp(-0.05) ~ 0.05 where nothing was ever met."""


# --------------------------------------------------------------------------------------------
# Grid
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Grid:
    """Square cells of ``cell_m`` over ``bounds = (x_min, y_min, x_max, y_max)`` (shapely's
    ``bounds`` order), from the south-west corner.

    The grid has ``nx = ceil(width / cell_m)`` columns and ``ny`` rows (at least one each), so
    it may reach a little past ``x_max`` / ``y_max``; a point is in the grid when it is in that
    (closed) extent.
    """

    bounds: tuple[float, float, float, float]
    cell_m: float = DEFAULT_CELL_M

    def __post_init__(self) -> None:
        b = tuple(float(v) for v in self.bounds)
        if len(b) != 4:
            raise ValueError(f"bounds must be (x_min, y_min, x_max, y_max), got {self.bounds!r}")
        object.__setattr__(self, "bounds", b)
        object.__setattr__(self, "cell_m", float(self.cell_m))
        if not all(math.isfinite(v) for v in (*b, self.cell_m)):
            raise ValueError(f"grid bounds and cell size must be finite, got {b}, {self.cell_m}")
        if self.cell_m <= 0.0:
            raise ValueError(f"cell_m must be > 0, got {self.cell_m!r}")
        if b[2] <= b[0] or b[3] <= b[1]:
            raise ValueError(f"grid bounds must have max > min, got {b}")

    @classmethod
    def from_polygon(cls, polygon: BaseGeometry, cell_m: float = DEFAULT_CELL_M) -> Grid:
        """Over the bounding box of a shapely geometry (the RoI)."""
        return cls(tuple(polygon.bounds), cell_m)

    @property
    def x_min_m(self) -> float:
        return self.bounds[0]

    @property
    def y_min_m(self) -> float:
        return self.bounds[1]

    @property
    def x_max_m(self) -> float:
        return self.bounds[2]

    @property
    def y_max_m(self) -> float:
        return self.bounds[3]

    @property
    def nx(self) -> int:
        return max(1, math.ceil((self.x_max_m - self.x_min_m) / self.cell_m - 1e-9))

    @property
    def ny(self) -> int:
        return max(1, math.ceil((self.y_max_m - self.y_min_m) / self.cell_m - 1e-9))

    @property
    def shape(self) -> tuple[int, int]:
        """``(ny, nx)``."""
        return (self.ny, self.nx)

    @property
    def size(self) -> int:
        return self.nx * self.ny

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """The grid's own ``(x_min, y_min, x_max, y_max)`` (whole cells)."""
        return (
            self.x_min_m,
            self.y_min_m,
            self.x_min_m + self.nx * self.cell_m,
            self.y_min_m + self.ny * self.cell_m,
        )

    @property
    def centres_x(self) -> FloatArray:
        """Cell-centre x of every column, shape ``(nx,)``."""
        return self.x_min_m + (np.arange(self.nx) + 0.5) * self.cell_m

    @property
    def centres_y(self) -> FloatArray:
        """Cell-centre y of every row, shape ``(ny,)``."""
        return self.y_min_m + (np.arange(self.ny) + 0.5) * self.cell_m

    def centres_xy(self) -> FloatArray:
        """Cell centres as an array of shape ``(ny, nx, 2)``: ``[..., 0]`` x, ``[..., 1]`` y."""
        xx, yy = np.meshgrid(self.centres_x, self.centres_y)
        return np.stack([xx, yy], axis=-1)

    def centre(self, row: int, col: int) -> tuple[float, float]:
        """Centre ``(x, y)`` of one cell."""
        if not (0 <= row < self.ny and 0 <= col < self.nx):
            raise IndexError(f"cell ({row}, {col}) outside a {self.shape} grid")
        return (
            self.x_min_m + (col + 0.5) * self.cell_m,
            self.y_min_m + (row + 0.5) * self.cell_m,
        )

    def contains(self, x_m: float, y_m: float) -> bool:
        """Whether the point is in the grid's (closed) extent."""
        x0, y0, x1, y1 = self.extent
        return bool(x0 <= x_m <= x1 and y0 <= y_m <= y1)

    def indices(
        self, x_m: ArrayLike, y_m: ArrayLike
    ) -> tuple[NDArray[np.intp], NDArray[np.intp], BoolArray]:
        """Vectorised :meth:`index`: ``(rows, cols, inside)``; rows/cols are clipped where
        ``inside`` is False."""
        x = np.asarray(x_m, dtype=float)
        y = np.asarray(y_m, dtype=float)
        x0, y0, x1, y1 = self.extent
        inside = (x >= x0) & (x <= x1) & (y >= y0) & (y <= y1)
        with np.errstate(invalid="ignore"):
            col = np.floor((x - x0) / self.cell_m)
            row = np.floor((y - y0) / self.cell_m)
        col = np.clip(np.nan_to_num(col), 0, self.nx - 1).astype(np.intp)
        row = np.clip(np.nan_to_num(row), 0, self.ny - 1).astype(np.intp)
        return row, col, inside

    def index(self, x_m: float, y_m: float, *, clip: bool = False) -> tuple[int, int]:
        """``(row, col)`` of the cell holding the point (a point on a shared edge goes to the
        north/east cell, on the grid's outer edge to the last cell). Outside the grid: the
        nearest cell if ``clip``, else ValueError."""
        row, col, inside = self.indices(x_m, y_m)
        if not bool(inside) and not clip:
            raise ValueError(f"point ({x_m}, {y_m}) outside the grid extent {self.extent}")
        return int(row), int(col)

    def mask_inside(self, polygon: BaseGeometry) -> BoolArray:
        """Cells whose centre lies in the polygon (boundary included), shape ``(ny, nx)``."""
        c = self.centres_xy()
        return np.asarray(shapely.intersects_xy(polygon, c[..., 0], c[..., 1]), dtype=bool)

    def within(self, x_m: float, y_m: float, radius_m: float) -> BoolArray:
        """Cells whose centre is at most ``radius_m`` from the point, shape ``(ny, nx)``."""
        dx = self.centres_x[None, :] - x_m
        dy = self.centres_y[:, None] - y_m
        return dx * dx + dy * dy <= radius_m * radius_m

    def _window(self, x_m: float, y_m: float, radius_m: float) -> tuple[slice, slice]:
        """Row and column slices of the cells whose centre may be within ``radius_m``."""
        c0 = math.floor((x_m - radius_m - self.x_min_m) / self.cell_m - 0.5)
        c1 = math.ceil((x_m + radius_m - self.x_min_m) / self.cell_m - 0.5) + 1
        r0 = math.floor((y_m - radius_m - self.y_min_m) / self.cell_m - 0.5)
        r1 = math.ceil((y_m + radius_m - self.y_min_m) / self.cell_m - 0.5) + 1
        rows = slice(min(max(r0, 0), self.ny), min(max(r1, 0), self.ny))
        cols = slice(min(max(c0, 0), self.nx), min(max(c1, 0), self.nx))
        return rows, cols


@functools.lru_cache(maxsize=256)
def _footprint_cells(grid: Grid, x_m: float, y_m: float, radius_m: float) -> tuple:
    """The (row, col) cells whose centre is within ``radius_m`` of the point. Cached: every
    glider that hears a footprint records the same cells on a grid equal to its sender's,
    so a fleet computes each footprint once, not once per receiver. A footprint covers a
    handful of cells, so a plain loop beats numpy's per-call cost."""
    rows, cols = grid._window(x_m, y_m, radius_m)
    half, r2 = 0.5 * grid.cell_m, radius_m * radius_m
    out = []
    for r in range(rows.start, rows.stop):
        dy = grid.y_min_m + (r * grid.cell_m + half) - y_m
        for c in range(cols.start, cols.stop):
            dx = grid.x_min_m + (c * grid.cell_m + half) - x_m
            if dx * dx + dy * dy <= r2:
                out.append((r, c))
    return tuple(out)


# --------------------------------------------------------------------------------------------
# Decayed counts
# --------------------------------------------------------------------------------------------


class _DecayedCounts:
    """Per-cell sum of ``weight * exp(-(t - t_event) / tau)``, kept lazily at a reference time."""

    def __init__(self, shape: tuple[int, int], tau_s: float, t0_s: float) -> None:
        if not (math.isfinite(tau_s) and tau_s > 0.0):
            raise ValueError(f"tau_s must be a positive finite number, got {tau_s!r}")
        self.tau_s = float(tau_s)
        self.t_ref_s = float(t0_s)
        self.counts = np.zeros(shape, dtype=float)

    def add(self, row: int, col: int, t_s: float, weight: float) -> None:
        if t_s > self.t_ref_s:
            self.counts *= math.exp(-(t_s - self.t_ref_s) / self.tau_s)
            self.t_ref_s = float(t_s)
        # An event reported after the fact (t_s < t_ref) enters already decayed.
        self.counts[row, col] += weight * math.exp(-(self.t_ref_s - t_s) / self.tau_s)

    def at(self, t_s: float) -> FloatArray:
        if t_s < self.t_ref_s:
            raise ValueError(
                f"counts are known up to {self.t_ref_s} s; cannot evaluate them at {t_s} s"
            )
        return self.counts * math.exp(-(t_s - self.t_ref_s) / self.tau_s)


def _prior_array(prior: ArrayLike, shape: tuple[int, int]) -> FloatArray:
    p = np.broadcast_to(np.asarray(prior, dtype=float), shape).copy()
    if not np.all(np.isfinite(p)) or np.any(p < 0.0):
        raise ValueError("prior must be finite and non-negative")
    return p


# --------------------------------------------------------------------------------------------
# Lift probability
# --------------------------------------------------------------------------------------------


class LiftProbabilityGrid:
    """M_lift_prob: ``P = 1 - exp(-(prior + decayed count of lift encounters))`` per cell.

    ``prior`` may be a scalar or a ``(ny, nx)`` array (e.g. from a forecast of favoured ground).
    Encounters decay with time constant ``tau_s``. Time may not run backwards for queries;
    a late report (``t_s`` before the latest one) enters already decayed.
    """

    def __init__(
        self,
        grid: Grid,
        *,
        tau_s: float = DEFAULT_TAU_S,
        prior: ArrayLike = DEFAULT_PRIOR,
        t0_s: float = 0.0,
    ) -> None:
        self.grid = grid
        self.prior = _prior_array(prior, grid.shape)
        self._counts = _DecayedCounts(grid.shape, tau_s, t0_s)

    @property
    def tau_s(self) -> float:
        return self._counts.tau_s

    def record_lift(self, x_m: float, y_m: float, t_s: float, weight: float = 1.0) -> bool:
        """Count a lift encounter at (x, y); False (nothing recorded) outside the grid."""
        if not (math.isfinite(weight) and weight >= 0.0):
            raise ValueError(f"weight must be >= 0, got {weight!r}")
        if not self.grid.contains(x_m, y_m):
            return False
        row, col = self.grid.index(x_m, y_m)
        self._counts.add(row, col, float(t_s), float(weight))
        return True

    def counts(self, t_s: float) -> FloatArray:
        """Decayed encounter counts at ``t_s`` (without the prior)."""
        return self._counts.at(t_s)

    def probability(self, t_s: float) -> FloatArray:
        """Lift probability per cell at ``t_s``, in [0, 1)."""
        return -np.expm1(-(self.prior + self._counts.at(t_s)))


# --------------------------------------------------------------------------------------------
# Mission map
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class TargetRecord:
    """What this glider knows of one target it detected."""

    target_id: int
    x_m: float
    y_m: float
    first_seen_s: float
    last_seen_s: float
    monitored_s: float
    n_acquisitions: int


class MissionMap:
    """M_mission: targets this glider detected, a target-likelihood grid and cell idleness.

    Monitored time t_m of a target accumulates the ``dt_s`` of every detection tick. The
    likelihood grid counts *acquisitions* (a first detection, or a detection after more than
    ``reacquire_s`` without one), so it does not depend on the detection rate; it decays with
    ``tau_s`` and carries a prior like :class:`LiftProbabilityGrid`. Idleness of a cell is the
    time since its centre was last inside the camera footprint (``t0_s`` counts as last seen).
    """

    def __init__(
        self,
        grid: Grid,
        *,
        tau_s: float = DEFAULT_TAU_S,
        prior: ArrayLike = DEFAULT_PRIOR,
        reacquire_s: float = 60.0,
        t0_s: float = 0.0,
    ) -> None:
        if not (math.isfinite(reacquire_s) and reacquire_s >= 0.0):
            raise ValueError(f"reacquire_s must be >= 0, got {reacquire_s!r}")
        self.grid = grid
        self.prior = _prior_array(prior, grid.shape)
        self.reacquire_s = float(reacquire_s)
        self._counts = _DecayedCounts(grid.shape, tau_s, t0_s)
        self._targets: dict[int, TargetRecord] = {}
        self._last_seen = np.full(grid.shape, float(t0_s))

    # targets -------------------------------------------------------------------------------

    def record_detection(
        self, target_id: int, x_m: float, y_m: float, t_s: float, dt_s: float
    ) -> TargetRecord:
        """The camera sees target ``target_id`` at (x, y) during the tick ``dt_s`` ending at
        ``t_s``; returns the updated record."""
        if not (math.isfinite(dt_s) and dt_s >= 0.0):
            raise ValueError(f"dt_s must be >= 0, got {dt_s!r}")
        t_s = float(t_s)
        old = self._targets.get(target_id)
        acquired = old is None or t_s - old.last_seen_s > self.reacquire_s
        if old is None:
            rec = TargetRecord(target_id, float(x_m), float(y_m), t_s, t_s, float(dt_s), 1)
        else:
            rec = TargetRecord(
                target_id,
                float(x_m),
                float(y_m),
                min(old.first_seen_s, t_s),
                max(old.last_seen_s, t_s),
                old.monitored_s + float(dt_s),
                old.n_acquisitions + int(acquired),
            )
        self._targets[target_id] = rec
        if acquired and self.grid.contains(x_m, y_m):
            row, col = self.grid.index(x_m, y_m)
            self._counts.add(row, col, t_s, 1.0)
        return rec

    @property
    def detected_ids(self) -> tuple[int, ...]:
        """Ids of every target this glider detected, sorted."""
        return tuple(sorted(self._targets))

    def target(self, target_id: int) -> TargetRecord:
        """The record of one detected target (KeyError if never detected)."""
        return self._targets[target_id]

    def monitored_s(self, target_id: int) -> float:
        """Accumulated monitored time t_m of a target (0 for one never detected)."""
        rec = self._targets.get(target_id)
        return 0.0 if rec is None else rec.monitored_s

    @property
    def total_monitored_s(self) -> float:
        return float(sum(r.monitored_s for r in self._targets.values()))

    def target_likelihood(self, t_s: float) -> FloatArray:
        """``1 - exp(-(prior + decayed acquisitions))`` per cell at ``t_s``, in [0, 1)."""
        return -np.expm1(-(self.prior + self._counts.at(t_s)))

    # idleness ------------------------------------------------------------------------------

    def record_footprint(self, x_m: float, y_m: float, radius_m: float, t_s: float) -> int:
        """Cells whose centre is within ``radius_m`` of (x, y) are seen at ``t_s``; returns how
        many cells that was."""
        if not (math.isfinite(radius_m) and radius_m >= 0.0):
            raise ValueError(f"radius_m must be >= 0, got {radius_m!r}")
        cells = _footprint_cells(self.grid, float(x_m), float(y_m), float(radius_m))
        seen, t = self._last_seen, float(t_s)
        for rc in cells:
            if seen[rc] < t:
                seen[rc] = t
        return len(cells)

    def last_seen_s(self) -> FloatArray:
        """Time each cell was last inside a footprint (``t0_s`` if never), a copy."""
        return self._last_seen.copy()

    def idleness_s(self, t_s: float) -> FloatArray:
        """Seconds since each cell was last inside a footprint, at ``t_s`` (never negative)."""
        return np.maximum(float(t_s) - self._last_seen, 0.0)


# --------------------------------------------------------------------------------------------
# Priority map and roulette wheel
# --------------------------------------------------------------------------------------------


def priority_map(
    lift_prob: ArrayLike | None,
    target_likelihood: ArrayLike | None,
    idleness_s: ArrayLike | None,
    weights: Sequence[float] = (1.0, 1.0, 1.0),
    idle_scale_s: float = 1800.0,
) -> FloatArray:
    """M_priority: ``sum_i w_i L_i / sum_i w_i`` over normalised layers, in [0, 1].

    The two probability layers are taken as they are (clipped to [0, 1]) so that their level
    keeps its meaning over time; idleness becomes ``1 - exp(-idleness / idle_scale_s)``. A layer
    given as None is left out (its weight too). Weights are ``(w_lift, w_target, w_idle)``.
    """
    if len(weights) != 3:
        raise ValueError(f"weights must be (w_lift, w_target, w_idle), got {weights!r}")
    if not all(math.isfinite(w) and w >= 0.0 for w in weights):
        raise ValueError(f"weights must be finite and non-negative, got {weights!r}")
    if not (math.isfinite(idle_scale_s) and idle_scale_s > 0.0):
        raise ValueError(f"idle_scale_s must be > 0, got {idle_scale_s!r}")
    layers: list[tuple[float, FloatArray]] = []
    if lift_prob is not None:
        layers.append((weights[0], np.clip(np.asarray(lift_prob, dtype=float), 0.0, 1.0)))
    if target_likelihood is not None:
        layers.append((weights[1], np.clip(np.asarray(target_likelihood, dtype=float), 0.0, 1.0)))
    if idleness_s is not None:
        idle = np.maximum(np.asarray(idleness_s, dtype=float), 0.0)
        layers.append((weights[2], -np.expm1(-idle / idle_scale_s)))
    if not layers:
        raise ValueError("priority_map needs at least one layer")
    total_w = sum(w for w, _ in layers)
    if total_w <= 0.0:
        raise ValueError("the weights of the given layers sum to zero")
    shape = np.broadcast_shapes(*(a.shape for _, a in layers))
    out = np.zeros(shape)
    for w, a in layers:
        out += (w / total_w) * a
    if not np.all(np.isfinite(out)):
        raise ValueError("priority layers must be finite")
    return out


def roulette_select(
    priority: ArrayLike,
    centres_xy: ArrayLike,
    mask: ArrayLike | None,
    n: int,
    rng: np.random.Generator,
    min_separation_m: float = 0.0,
) -> list[tuple[float, float]]:
    """Roulette wheel: up to ``n`` distinct cells, each drawn with probability proportional to
    its priority among the cells still eligible, returned as cell centres in draw order.

    ``priority`` has any shape S, ``centres_xy`` shape S + (2,), ``mask`` shape S (None: every
    cell). Eligible cells: in the mask with a positive priority. After each draw the chosen cell
    and every cell closer than ``min_separation_m`` to it leave the wheel (UPDATE_MAP of Alg.
    2). Fewer than ``n`` points come back when the wheel runs empty. One ``rng.random()`` per
    draw; no other randomness.
    """
    if n < 0:
        raise ValueError(f"n must be >= 0, got {n!r}")
    if not (math.isfinite(min_separation_m) and min_separation_m >= 0.0):
        raise ValueError(f"min_separation_m must be >= 0, got {min_separation_m!r}")
    p = np.asarray(priority, dtype=float)
    c = np.asarray(centres_xy, dtype=float)
    if c.shape != (*p.shape, 2):
        raise ValueError(f"centres_xy shape {c.shape} does not match priority shape {p.shape}")
    if np.any(~np.isfinite(p)) or np.any(p < 0.0):
        raise ValueError("priority must be finite and non-negative")
    p = p.ravel()
    c = c.reshape(-1, 2)
    if mask is None:
        eligible = np.ones(p.shape, dtype=bool)
    else:
        m = np.asarray(mask, dtype=bool)
        if m.shape != np.shape(priority):
            raise ValueError(f"mask shape {m.shape} does not match priority shape {p.shape}")
        eligible = m.ravel().copy()
    w = np.where(eligible & (p > 0.0), p, 0.0)
    out: list[tuple[float, float]] = []
    for _ in range(n):
        cum = np.cumsum(w)
        total = cum[-1] if cum.size else 0.0
        if not total > 0.0:
            break
        k = int(np.searchsorted(cum, rng.random() * total, side="right"))
        if k >= cum.size:  # u * total rounded up to total: the last cell on the wheel
            k = int(np.flatnonzero(w)[-1])
        out.append((float(c[k, 0]), float(c[k, 1])))
        w[k] = 0.0
        if min_separation_m > 0.0:
            d2 = np.sum((c - c[k]) ** 2, axis=1)
            w[d2 < min_separation_m * min_separation_m] = 0.0
    return out
