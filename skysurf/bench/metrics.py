"""Benchmark metrics: path length to the destination region, safety violation, success, time.

- Path length: along the path until it first enters the destination region (a planner whose
  path ends deeper inside is not charged for the extra).
- Safety violation: the share of the path's length that lies inside a no-fly zone or within
  R_safe (3-D) of another glider at the same moment, every path flown from t = 0 at the same
  airspeed; a glider is present from its start until it reaches the region. Sampled every
  ``step_m`` metres along the path (1 m for the table).
- Success: the planner returned a path that reaches the destination region; feasible: a
  successful path with no violation.
- Time: the wall-clock planning time per glider; for anytime planners also the time to the
  first solution and the time to reach HwH's length for the same glider (at the slice
  resolution), NaN where the length is never reached within the budget.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from skysurf.planning.hwh import TimedPath

__all__ = [
    "GliderResult",
    "PlannerSummary",
    "cut_at_region",
    "polyline_length",
    "summarise",
    "violation_lengths",
]


def polyline_length(xy: ArrayLike) -> float:
    p = np.asarray(xy, dtype=float)
    if len(p) < 2:
        return 0.0
    return float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))


def cut_at_region(
    xy: ArrayLike, centre_xy: ArrayLike, radius_m: float
) -> tuple[NDArray[np.float64], bool]:
    """The polyline up to where it first enters the disc, and whether it does."""
    p = np.asarray(xy, dtype=float)[:, :2]
    c = np.asarray(centre_xy, dtype=float)[:2]
    if len(p) == 0:
        return p, False
    if np.hypot(*(p[0] - c)) <= radius_m:
        return p[:1], True
    for i in range(1, len(p)):
        a, b = p[i - 1], p[i]
        d = b - a
        f = a - c
        qa = float(d @ d)
        if qa == 0.0:
            continue
        qb = 2.0 * float(f @ d)
        qc = float(f @ f) - radius_m * radius_m
        disc = qb * qb - 4.0 * qa * qc
        ends_inside = float(np.hypot(*(b - c))) <= radius_m
        if disc < 0.0 and not ends_inside:
            continue
        s = (-qb - math.sqrt(max(disc, 0.0))) / (2.0 * qa)
        if ends_inside:  # rounding can put the entry a hair past an end that lies inside
            s = min(max(s, 0.0), 1.0)
        if 0.0 <= s <= 1.0:
            return np.vstack([p[:i], a + s * d]), True
    return p, False


def _resample(path: TimedPath, step_m: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Points every ``step_m`` along the path (segment midpoints) and their times."""
    p = path.xyz_m
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    total = cum[-1]
    n = max(1, math.ceil(total / step_m))
    s = (np.arange(n) + 0.5) * (total / n)
    pts = np.column_stack([np.interp(s, cum, p[:, k]) for k in range(3)])
    times = np.interp(s, cum, path.t_s)
    return pts, times


def violation_lengths(
    path: TimedPath,
    zones: object,
    others: Sequence[TimedPath],
    r_safe_m: float,
    *,
    margin_m: float = 0.0,
    step_m: float = 1.0,
) -> tuple[float, float, float]:
    """(inside zones, within R_safe of another glider, either) lengths in metres."""
    total = path.length_m
    if total <= 0.0:
        return 0.0, 0.0, 0.0
    pts, times = _resample(path, step_m)
    each = total / len(pts)
    if zones is not None and len(zones):
        if margin_m > 0.0:
            from shapely import intersects_xy

            in_zone = intersects_xy(zones.buffer(margin_m), pts[:, 0], pts[:, 1])
        else:
            in_zone = zones.contains_many(pts[:, :2])
    else:
        in_zone = np.zeros(len(pts), dtype=bool)
    close = np.zeros(len(pts), dtype=bool)
    for o in others:
        q = o.positions_at(times)
        d = np.linalg.norm(pts - q, axis=1)
        close |= np.nan_to_num(d, nan=np.inf) < r_safe_m
    return (
        float(in_zone.sum() * each),
        float(close.sum() * each),
        float((in_zone | close).sum() * each),
    )


@dataclass
class GliderResult:
    """One glider's path from one planner on one instance (a row of results.csv)."""

    planner: str
    instance: int
    glider: int
    reached: bool
    length_m: float
    zone_violation_m: float
    separation_violation_m: float
    violation_m: float
    plan_s: float
    first_solution_s: float = math.nan
    time_to_hwh_s: float = math.nan
    hwh_length_m: float = math.nan
    repairs: int = 0

    def row(self) -> dict[str, object]:
        return asdict(self)


@dataclass
class PlannerSummary:
    """One planner over all instances (a row of the table)."""

    planner: str
    paths: int
    success_pct: float
    feasible_pct: float
    mean_length_m: float
    violation_pct: float
    mean_plan_s: float
    mean_first_solution_s: float
    mean_time_to_hwh_s: float
    reached_hwh: str  # "k/n" glider paths that reached HwH's length within the budget
    note: str = ""

    def row(self) -> dict[str, object]:
        return asdict(self)


def _mean(values: Iterable[float]) -> float:
    v = [x for x in values if x is not None and not math.isnan(x)]
    return float(np.mean(v)) if v else math.nan


def summarise(
    results: Sequence[GliderResult], order: Sequence[str], anytime: Iterable[str] = ()
) -> list[PlannerSummary]:
    """Per-planner summary: means over the paths that reached the region (length and time),
    the violation as a share of their total length."""
    anytime = set(anytime)
    out = []
    for name in order:
        rs = [r for r in results if r.planner == name]
        if not rs:
            continue
        ok = [r for r in rs if r.reached]
        feasible = [r for r in ok if r.violation_m <= 0.0]
        length = sum(r.length_m for r in ok)
        viol = sum(r.violation_m for r in ok)
        if name in anytime:
            reached = [r for r in rs if not math.isnan(r.time_to_hwh_s)]
            reached_hwh = f"{len(reached)}/{len(rs)}"
            t_hwh = _mean(r.time_to_hwh_s for r in reached)
            first = _mean(r.first_solution_s for r in rs)
        else:
            reached_hwh, t_hwh = "", math.nan
            first = _mean(r.first_solution_s for r in rs)
        out.append(
            PlannerSummary(
                planner=name,
                paths=len(rs),
                success_pct=100.0 * len(ok) / len(rs),
                feasible_pct=100.0 * len(feasible) / len(rs),
                mean_length_m=_mean(r.length_m for r in ok),
                violation_pct=100.0 * viol / length if length > 0 else math.nan,
                mean_plan_s=_mean(r.plan_s for r in rs),
                mean_first_solution_s=first,
                mean_time_to_hwh_s=t_hwh,
                reached_hwh=reached_hwh,
            )
        )
    return out
