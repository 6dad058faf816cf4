"""pymoo multi-objective heuristics on a waypoint encoding: NSGA-III, MOEA/D, RVEA, MOPSO-CD.

Encoding: ``waypoints`` stations evenly spaced on the segment from the start to the
destination's centre; each variable is a waypoint's lateral offset from that segment in
[-offset_max_m, offset_max_m] (waypoints are clipped into the region). The path is start ->
waypoints -> centre, cut where it first enters the destination region.
Objectives (both minimised, the paper's two): path length, and safety = the share of the path's
length that lies inside a zone grown by the margin or within R_safe of a glider planned before
(all flown at the benchmark airspeed). Unconstrained, as the paper's heuristics are: a solution
may violate. The chosen path is the final front's member with the least violation, then the
shortest. Seeded through pymoo's ``seed``; runs a fixed number of generations (deterministic).
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from skysurf.bench.config import HeuristicsConfig
from skysurf.bench.metrics import cut_at_region, violation_lengths
from skysurf.bench.problem import PlanOutcome, PlanProblem
from skysurf.planning.hwh import TimedPath

__all__ = ["HEURISTICS", "HEURISTIC_PLANNERS", "HeuristicOutcome", "HeuristicPlanner"]

HEURISTICS = ("NSGA3", "MOEAD", "RVEA", "MOPSO_CD")
_SAMPLE_M = 10.0  # spacing of the safety objective's samples


@dataclass
class HeuristicOutcome:
    xy: NDArray[np.float64]
    solved: bool
    plan_s: float


def _decode(
    x: NDArray[np.float64],
    start: NDArray[np.float64],
    goal: NDArray[np.float64],
    region: tuple[float, float, float, float],
) -> NDArray[np.float64]:
    d = goal - start
    length = float(np.hypot(*d))
    u = d / length
    nrm = np.array([-u[1], u[0]])
    k = len(x)
    st = start + np.outer(np.arange(1, k + 1) / (k + 1), d)
    wp = st + np.outer(x, nrm)
    wp[:, 0] = np.clip(wp[:, 0], region[0], region[2])
    wp[:, 1] = np.clip(wp[:, 1], region[1], region[3])
    return np.vstack([start, wp, goal])


def _optimise(
    name: str, problem: PlanProblem, hcfg: HeuristicsConfig, seed: int
) -> HeuristicOutcome:
    """Plan one glider's path with the named pymoo algorithm (see :data:`HEURISTICS`)."""
    from pymoo.core.problem import Problem
    from pymoo.optimize import minimize
    from pymoo.util.ref_dirs import get_reference_directions

    start = np.asarray(problem.start_xy_m, dtype=float)
    goal = np.asarray(problem.goal_xy_m, dtype=float)
    region_m, goal_radius_m, alt_m = problem.region_m, problem.goal_radius_m, problem.alt_m
    zones, margin_m, others = problem.zones, problem.zone_margin_m, problem.others
    r_safe_m, speed_mps = problem.r_safe_m, problem.airspeed_mps

    def objectives(x: NDArray[np.float64]) -> tuple[float, float]:
        xy, _ = cut_at_region(_decode(x, start, goal, region_m), goal, goal_radius_m)
        path = TimedPath.from_xyz(np.column_stack([xy, np.full(len(xy), alt_m)]), speed_mps)
        total = path.length_m
        _, _, any_m = violation_lengths(
            path, zones, others, r_safe_m, margin_m=margin_m, step_m=_SAMPLE_M
        )
        return total, (any_m / total if total > 0 else 0.0)

    class Waypoints(Problem):
        def __init__(self) -> None:
            super().__init__(
                n_var=hcfg.waypoints, n_obj=2, xl=-hcfg.offset_max_m, xu=hcfg.offset_max_m
            )

        def _evaluate(self, x: NDArray[np.float64], out: dict, *args: object, **kwargs: object):
            out["F"] = np.array([objectives(row) for row in x])

    ref = get_reference_directions("das-dennis", 2, n_partitions=hcfg.pop_size - 1)
    if name == "NSGA3":
        from pymoo.algorithms.moo.nsga3 import NSGA3

        algo = NSGA3(ref_dirs=ref, pop_size=hcfg.pop_size)
    elif name == "MOEAD":
        from pymoo.algorithms.moo.moead import MOEAD

        algo = MOEAD(ref_dirs=ref, n_neighbors=min(15, hcfg.pop_size - 1))
    elif name == "RVEA":
        from pymoo.algorithms.moo.rvea import RVEA

        algo = RVEA(ref_dirs=ref, pop_size=hcfg.pop_size)
    elif name == "MOPSO_CD":
        from pymoo.algorithms.moo.mopso_cd import MOPSO_CD

        algo = MOPSO_CD(pop_size=hcfg.pop_size)
    else:
        raise ValueError(f"unknown heuristic {name!r}")
    t0 = time.perf_counter()
    res = minimize(
        Waypoints(), algo, ("n_gen", hcfg.generations), seed=int(seed) % (2**31 - 1), verbose=False
    )
    plan_s = time.perf_counter() - t0
    xs = np.atleast_2d(res.X) if res.X is not None else np.zeros((0, hcfg.waypoints))
    fs = np.atleast_2d(res.F) if res.F is not None else np.zeros((0, 2))
    if len(xs) == 0:
        return HeuristicOutcome(np.zeros((0, 2)), False, plan_s)
    i = int(np.lexsort((fs[:, 0], np.round(fs[:, 1], 12)))[0])
    xy, reached = cut_at_region(_decode(xs[i], start, goal, region_m), goal, goal_radius_m)
    if not math.isfinite(fs[i, 0]):
        return HeuristicOutcome(np.zeros((0, 2)), False, plan_s)
    return HeuristicOutcome(xy, reached, plan_s)


@dataclass(frozen=True)
class HeuristicPlanner:
    """A pymoo heuristic as a benchmark planner: it carries the separation to the earlier
    gliders in its safety objective and runs a fixed number of generations (no budget)."""

    name: str
    settings: HeuristicsConfig = dataclasses.field(default_factory=HeuristicsConfig)

    native_separation = True
    fresh_process = False
    anytime = False

    def configured(self, cfg) -> HeuristicPlanner:
        return dataclasses.replace(self, settings=cfg.heuristics)

    def plan(self, problem: PlanProblem, budget_s: float, seed: int) -> PlanOutcome:
        out = _optimise(self.name, problem, self.settings, seed)
        return PlanOutcome.from_xy(
            out.xy, problem.alt_m, out.solved, out.solved, out.plan_s, first_s=out.plan_s
        )


HEURISTIC_PLANNERS = tuple(HeuristicPlanner(n) for n in HEURISTICS)
