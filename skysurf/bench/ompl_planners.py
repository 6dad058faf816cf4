"""OMPL baselines: RRT, RRTConnect, RRT*, Informed RRT*, BIT*, and Lazy-RRT and Extended-RRT
written here on OMPL's planner API in ``ompl_tree`` (ompl 2.0.1 exposes no LazyRRT; ERRT is in
no release). Each is a :class:`OmplBenchPlanner` of the benchmark's planner registry.

Every planner gets the full map, as in the paper: a 2-D real vector space over the region with
an exact validity checker and motion validator (a state or straight motion is valid when it
keeps ``zone_margin_m`` from every zone, the same free space HwH plans in; shapely geometry,
no resolution sampling). The goal is the destination region (the centre with the region's
radius as tolerance). OMPL is seeded with ``ompl.util.RNG.setSeed`` on the first plan of each
(fresh) process; every OMPL object is built inside the function that uses it.

Anytime planners (RRT*, Informed RRT*, BIT*) use the whole budget in growing slices, and the
best solution after each slice is recorded: this gives the time to the first solution and the
time to reach a given length at the slice resolution. The others stop at their first solution.
"""

from __future__ import annotations

import math
import multiprocessing as mp
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TypeVar

import numpy as np
import shapely
from numpy.typing import NDArray

from skysurf.bench.metrics import cut_at_region
from skysurf.bench.ompl_tree import tree_planner
from skysurf.bench.problem import PlanOutcome, PlanProblem

__all__ = [
    "ANYTIME",
    "OMPL_BENCH_PLANNERS",
    "OMPL_PLANNERS",
    "OmplBenchPlanner",
    "OmplOutcome",
    "in_fresh_process",
    "seed_ompl",
    "slice_schedule",
]

OMPL_PLANNERS = (
    "RRT",
    "RRTConnect",
    "RRTstar",
    "InformedRRTstar",
    "BITstar",
    "LazyRRT",
    "ExtendedRRT",
)
ANYTIME = frozenset({"RRTstar", "InformedRRTstar", "BITstar"})

T = TypeVar("T")


@dataclass
class OmplOutcome:
    """One plan: the polyline (n, 2) (empty when unsolved), timings and the anytime trace."""

    xy: NDArray[np.float64]
    solved: bool
    plan_s: float
    first_s: float = math.nan
    trace: list[tuple[float, NDArray[np.float64]]] = field(default_factory=list)


def slice_schedule(budget_s: float) -> list[float]:
    """Slices of an anytime budget: 2, 4, 8, 16, 32 ms, then 50 ms steps, summing to it."""
    out: list[float] = []
    total = 0.0
    s = 0.002
    while total + 1e-12 < budget_s:
        step = min(s, budget_s - total)
        out.append(step)
        total += step
        s = min(s * 2.0, 0.05)
    return out


def seed_ompl(seed: int) -> None:
    """Seed OMPL's global generator (works only before OMPL draws its first number)."""
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_ERROR)
    ou.RNG.setSeed(int(seed) % (2**31 - 2) + 1)


_KEEP_ALIVE: list[object] = []
"""Python planners live until their process ends: in ompl 2.0.1 destroying a Python subclass
of ``ompl.base.Planner`` crashes (SIGSEGV, measured), so the fork ends with ``os._exit``."""


def _child(conn: object, fn: Callable[..., object], args: tuple) -> None:
    try:
        conn.send((True, fn(*args)))
    except BaseException as exc:  # the parent re-raises it
        conn.send((False, f"{type(exc).__name__}: {exc}"))
    finally:
        conn.close()
        os._exit(0)  # no destructors: see _KEEP_ALIVE


def in_fresh_process(fn: Callable[..., T], *args: object) -> T:
    """Run ``fn(*args)`` in a forked child and return its result.

    OMPL's generator can be seeded only before its first draw in a process, so every plan that
    must be seeded runs in a fresh fork (the parent never draws from OMPL).
    """
    ctx = mp.get_context("fork")
    recv, send = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(send, fn, args), daemon=True)
    proc.start()
    send.close()
    try:
        ok, value = recv.recv()
    except EOFError:
        proc.join()
        raise RuntimeError(f"the planning process died (exit code {proc.exitcode})") from None
    proc.join()
    if not ok:
        raise RuntimeError(f"planning failed in the child process: {value}")
    return value


def _geometry(zones: object, margin_m: float, extra: Sequence[object]) -> object:
    geom = zones.buffer(margin_m) if zones is not None and len(zones) else shapely.Polygon()
    if extra:
        geom = shapely.union_all([geom, *extra])
    shapely.prepare(geom)
    return geom


def _space_information(ob: object, problem: PlanProblem) -> tuple[object, ...]:
    """The plane over the region with exact validity and motion checks: (space information,
    and the Python objects OMPL calls back into, which must outlive the plan)."""
    geom = _geometry(problem.zones, problem.zone_margin_m, problem.extra_obstacles)
    region_m = problem.region_m

    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, region_m[0])
    bounds.setLow(1, region_m[1])
    bounds.setHigh(0, region_m[2])
    bounds.setHigh(1, region_m[3])
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)

    def valid(s: object) -> bool:
        return not shapely.intersects_xy(geom, s[0], s[1])

    class ExactMotion(ob.MotionValidator):
        """A straight motion is valid when the whole segment keeps the margin (exact)."""

        def __init__(self, si_: object) -> None:
            super().__init__(si_)

        def checkMotion(self, s1: object, s2: object, *_: object) -> bool:
            a = (s1[0], s1[1])
            b = (s2[0], s2[1])
            if a == b:
                return not shapely.intersects_xy(geom, a[0], a[1])
            return not shapely.intersects(geom, shapely.linestrings([a, b]))

    si.setStateValidityChecker(valid)
    motion = ExactMotion(si)  # keep a Python reference while OMPL uses it
    si.setMotionValidator(motion)
    si.setup()
    return si, space, valid, motion


def _solve_anytime(
    planner: object, best: Callable[[], NDArray[np.float64] | None], budget_s: float
) -> OmplOutcome:
    """Spend the whole budget in growing slices, recording each improved solution."""
    t0 = time.perf_counter()
    trace: list[tuple[float, NDArray[np.float64]]] = []
    first = math.nan
    for sl in slice_schedule(budget_s):
        planner.solve(sl)
        now = time.perf_counter() - t0
        xy = best()
        if xy is not None:
            if math.isnan(first):
                first = now
            if not trace or len(trace[-1][1]) != len(xy) or np.any(trace[-1][1] != xy):
                trace.append((now, xy))
    plan_s = time.perf_counter() - t0
    xy = best()
    return OmplOutcome(
        xy if xy is not None else np.zeros((0, 2)), xy is not None, plan_s, first, trace
    )


def _solve(name: str, problem: PlanProblem, budget_s: float, seed: int) -> OmplOutcome:
    """Plan one glider's path with the named planner (see :data:`OMPL_PLANNERS`), uncut."""
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_ERROR)
    si, _space, _valid, motion = _space_information(ob, problem)
    start = si.allocState()
    start[0], start[1] = float(problem.start_xyz_m[0]), float(problem.start_xyz_m[1])
    goal = si.allocState()
    goal[0], goal[1] = float(problem.goal_xyz_m[0]), float(problem.goal_xyz_m[1])
    pdef = ob.ProblemDefinition(si)
    pdef.setStartAndGoalStates(start, goal, float(problem.goal_radius_m))
    pdef.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))

    if name == "LazyRRT":
        planner = tree_planner(ob, og, si, "LazyRRT", seed, None)
    elif name == "ExtendedRRT":
        planner = tree_planner(ob, og, si, "ExtendedRRT", seed, problem.waypoint_cache)
    else:
        planner = getattr(og, name)(si)
    planner.setProblemDefinition(pdef)
    planner.setup()
    if name in ("LazyRRT", "ExtendedRRT"):
        _KEEP_ALIVE.append((planner, pdef, si, motion))

    def best() -> NDArray[np.float64] | None:
        if not pdef.hasExactSolution():
            return None
        states = pdef.getSolutionPath().getStates()
        return np.array([[s[0], s[1]] for s in states])

    if name in ANYTIME:
        return _solve_anytime(planner, best, budget_s)
    t0 = time.perf_counter()
    if name in ("LazyRRT", "ExtendedRRT"):  # a Python solve() takes the condition itself
        planner.solve(ob.timedPlannerTerminationCondition(float(budget_s)))
    else:
        planner.solve(float(budget_s))
    plan_s = time.perf_counter() - t0
    xy = best()
    solved = xy is not None
    return OmplOutcome(
        xy if solved else np.zeros((0, 2)),
        solved,
        plan_s,
        plan_s if solved else math.nan,
        [(plan_s, xy)] if solved else [],
    )


_SEEDED_IN_PID: int | None = None


def _seed_once_per_process(seed: int) -> None:
    """Seed OMPL on the first plan of a process: later plans in the same process (the
    runner's repair rounds) continue its stream, as OMPL cannot be re-seeded."""
    global _SEEDED_IN_PID
    if os.getpid() != _SEEDED_IN_PID:
        seed_ompl(seed)
        _SEEDED_IN_PID = os.getpid()


@dataclass(frozen=True)
class OmplBenchPlanner:
    """An OMPL planner (or one written here on OMPL's API) as a benchmark planner.

    It plans in the plane with the full map and knows nothing of the other gliders: the
    runner repairs timed conflicts. Each glider is planned in a fresh process, seeded on its
    first plan there.
    """

    name: str
    anytime: bool = False

    native_separation = False
    fresh_process = True

    def configured(self, cfg: object) -> OmplBenchPlanner:
        return self

    def plan(self, problem: PlanProblem, budget_s: float, seed: int) -> PlanOutcome:
        _seed_once_per_process(seed)
        out = _solve(self.name, problem, budget_s, seed)
        if not out.solved:
            return PlanOutcome(np.zeros((0, 3)), False, False, out.plan_s, out.first_s, out.trace)
        xy, reached = cut_at_region(out.xy, problem.goal_xy_m, problem.goal_radius_m)
        return PlanOutcome.from_xy(
            xy, problem.alt_m, True, reached, out.plan_s, first_s=out.first_s, trace=out.trace
        )


OMPL_BENCH_PLANNERS = tuple(OmplBenchPlanner(n, anytime=n in ANYTIME) for n in OMPL_PLANNERS)
