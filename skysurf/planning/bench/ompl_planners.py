"""OMPL baselines: RRT, RRTConnect, RRT*, Informed RRT*, BIT*, and Lazy-RRT and Extended-RRT
written here on OMPL's planner API (ompl 2.0.1 exposes no LazyRRT; ERRT is in no release).

Every planner gets the full map, as in the paper: a 2-D real vector space over the region with
an exact validity checker and motion validator (a state or straight motion is valid when it
keeps ``zone_margin_m`` from every zone, the same free space HwH plans in; shapely geometry,
no resolution sampling). The goal is the destination region (the centre with the region's
radius as tolerance). OMPL is seeded with ``ompl.util.RNG.setSeed`` right before each plan;
every OMPL object is built inside the function that uses it.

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

from skysurf.planning.bench.metrics import cut_at_region
from skysurf.planning.bench.problem import PlanOutcome, PlanProblem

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

LAZY_RRT_GOAL_BIAS = 0.05  # OMPL's LazyRRT default
ERRT_GOAL_P = 0.1  # Bruce & Veloso (2002): goal with p, a cached waypoint with q, else random
ERRT_WAYPOINT_Q = 0.4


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


def _solve(name: str, problem: PlanProblem, budget_s: float, seed: int) -> OmplOutcome:
    """Plan one glider's path with the named planner (see :data:`OMPL_PLANNERS`), uncut."""
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_ERROR)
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
    start = si.allocState()
    start[0], start[1] = float(problem.start_xyz_m[0]), float(problem.start_xyz_m[1])
    goal = si.allocState()
    goal[0], goal[1] = float(problem.goal_xyz_m[0]), float(problem.goal_xyz_m[1])
    pdef = ob.ProblemDefinition(si)
    pdef.setStartAndGoalStates(start, goal, float(problem.goal_radius_m))
    pdef.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))

    if name == "LazyRRT":
        planner = _python_planner(ob, og, si, "LazyRRT", seed, None)
    elif name == "ExtendedRRT":
        planner = _python_planner(ob, og, si, "ExtendedRRT", seed, problem.waypoint_cache)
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

    t0 = time.perf_counter()
    if name in ANYTIME:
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


def _python_planner(
    ob: object,
    og: object,
    si: object,
    kind: str,
    seed: int,
    cache: NDArray[np.float64] | None,
) -> object:
    """Lazy-RRT or Extended-RRT as a Python subclass of ``ompl.base.Planner``."""
    rng = np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(7,)))
    space = si.getStateSpace()
    b = space.getBounds()
    lo = np.array([b.low[0], b.low[1]])
    hi = np.array([b.high[0], b.high[1]])
    range_m = 0.2 * float(np.hypot(*(hi - lo)))  # OMPL's default range for RRTs
    waypoints = np.zeros((0, 2)) if cache is None else np.asarray(cache, dtype=float)

    class TreePlanner(ob.Planner):
        """RRT on numpy arrays; lazy (edges checked only on a candidate path) or extended
        (targets: the goal, a waypoint of earlier plans, or a uniform sample)."""

        def __init__(self, si_: object) -> None:
            super().__init__(si_, kind)
            self.si_ = si_

        def solve(self, ptc: object) -> object:
            pdef = self.getProblemDefinition()
            goal = pdef.getGoal()
            s0 = pdef.getStartState(0)
            g = goal.getState()
            gxy = np.array([g[0], g[1]])
            tol = goal.getThreshold()
            mv = self.si_.getMotionValidator()
            a = self.si_.allocState()
            c = self.si_.allocState()
            cap = 1024
            pts = np.empty((cap, 2))
            parent = np.empty(cap, dtype=np.int64)
            alive = np.zeros(cap, dtype=bool)
            checked = np.zeros(cap, dtype=bool)  # edge to parent known valid (lazy)
            pts[0] = (s0[0], s0[1])
            parent[0] = -1
            alive[0] = True
            checked[0] = True
            n = 1

            def edge_ok(i: int) -> bool:
                p = pts[parent[i]]
                a[0], a[1] = float(p[0]), float(p[1])
                c[0], c[1] = float(pts[i][0]), float(pts[i][1])
                return bool(mv.checkMotion(a, c))

            while not ptc():
                u = rng.random()
                if u < (ERRT_GOAL_P if kind == "ExtendedRRT" else LAZY_RRT_GOAL_BIAS):
                    target = gxy
                elif kind == "ExtendedRRT" and len(waypoints) and u < ERRT_GOAL_P + ERRT_WAYPOINT_Q:
                    target = waypoints[rng.integers(len(waypoints))]
                else:
                    target = lo + rng.random(2) * (hi - lo)
                d2 = np.sum((pts[:n] - target) ** 2, axis=1)
                d2[~alive[:n]] = np.inf
                near = int(np.argmin(d2))
                dist = math.sqrt(float(d2[near]))
                if dist < 1e-9:
                    continue
                new = (
                    target if dist <= range_m else pts[near] + (target - pts[near]) * range_m / dist
                )
                c[0], c[1] = float(new[0]), float(new[1])
                if not self.si_.isValid(c):
                    continue
                if kind == "ExtendedRRT":
                    a[0], a[1] = float(pts[near][0]), float(pts[near][1])
                    if not mv.checkMotion(a, c):
                        continue
                if n == cap:
                    cap *= 2
                    pts = np.resize(pts, (cap, 2))
                    parent = np.resize(parent, cap)
                    alive = np.resize(alive, cap)
                    checked = np.resize(checked, cap)
                pts[n] = new
                parent[n] = near
                alive[n] = True
                checked[n] = kind == "ExtendedRRT"
                n += 1
                if math.hypot(*(new - gxy)) > tol:
                    continue
                chain = [n - 1]
                while parent[chain[-1]] >= 0:
                    chain.append(int(parent[chain[-1]]))
                chain.reverse()  # root first
                broken = -1
                for i in chain[1:]:
                    if not checked[i]:
                        if edge_ok(i):
                            checked[i] = True
                        else:
                            broken = i
                            break
                if broken >= 0:  # drop the invalid edge's subtree and keep growing
                    dead = np.zeros(n, dtype=bool)
                    dead[broken] = True
                    changed = True
                    while changed:
                        kids = alive[:n] & ~dead & (parent[:n] >= 0)
                        kids &= dead[np.maximum(parent[:n], 0)]
                        changed = bool(kids.any())
                        dead |= kids
                    alive[:n] &= ~dead
                    continue
                path = og.PathGeometric(self.si_)
                for i in chain:
                    st = self.si_.allocState()
                    st[0], st[1] = float(pts[i][0]), float(pts[i][1])
                    path.append(st)
                pdef.addSolutionPath(path)
                return ob.PlannerStatus(ob.PlannerStatus.EXACT_SOLUTION)
            return ob.PlannerStatus(ob.PlannerStatus.TIMEOUT)

    return TreePlanner(si)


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
