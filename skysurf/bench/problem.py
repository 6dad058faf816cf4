"""What every benchmark planner is given and what it returns: one glider's planning problem.

A :class:`PlanProblem` is one glider of one instance, in priority order: its start, the
destination region, the zones and their margin, the timed paths of the gliders planned before
it, and the flight constraints every planner shares (altitude, airspeed, R_safe, bank). A
planner answers ``plan(problem, budget_s, seed) -> PlanOutcome``
(:mod:`skysurf.bench.planners`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from skysurf.planning.hwh import TimedPath

__all__ = ["PlanOutcome", "PlanProblem"]

FloatArray = NDArray[np.float64]
Box = tuple[float, float, float, float]


@dataclass(frozen=True, eq=False)
class PlanProblem:
    """One glider's path to plan (SI units; x east, y north; boxes [x_min, y_min, x_max, y_max]).

    ``others`` are the timed paths of the gliders planned before this one (prioritised
    planning). ``extra_obstacles`` are shapely geometries to avoid besides the zones (the
    runner's repairs add the conflicts with ``others`` there), and ``waypoint_cache`` holds
    points of earlier plans (Extended-RRT steers towards them).
    """

    start_xyz_m: FloatArray  # (3,)
    start_heading_rad: float
    goal_xyz_m: FloatArray  # (3,) the destination region's centre
    goal_radius_m: float
    region_m: Box  # the planners' bounds
    zones: Any  # NoFlyZones (or None): the planning package never imports the world
    zone_margin_m: float
    alt_m: float
    airspeed_mps: float
    r_safe_m: float
    bank_max_rad: float
    others: tuple[TimedPath, ...] = ()
    extra_obstacles: tuple[object, ...] = ()
    waypoint_cache: FloatArray | None = None

    @property
    def start_xy_m(self) -> FloatArray:
        return self.start_xyz_m[:2]

    @property
    def goal_xy_m(self) -> FloatArray:
        return self.goal_xyz_m[:2]


@dataclass
class PlanOutcome:
    """One plan. ``xyz_m`` (n, 3) is the path, cut where it enters the destination region
    (empty when there is none). ``solved``: there is a path to evaluate; ``reached``: it ends
    in the destination region. ``plan_s`` is the planning time, ``first_s`` the time to the
    first solution, and ``trace`` the anytime planners' improving solutions (time, xy) before
    the cut."""

    xyz_m: FloatArray
    solved: bool
    reached: bool
    plan_s: float
    first_s: float = math.nan
    trace: list[tuple[float, FloatArray]] = field(default_factory=list)

    @classmethod
    def from_xy(
        cls, xy: FloatArray, alt_m: float, solved: bool, reached: bool, plan_s: float, **kw: Any
    ) -> PlanOutcome:
        """An outcome of a planar planner, flown at ``alt_m``."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        return cls(np.column_stack([xy, np.full(len(xy), alt_m)]), solved, reached, plan_s, **kw)
