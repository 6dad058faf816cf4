"""Lazy-RRT and Extended-RRT written here on OMPL's planner API (ompl 2.0.1 exposes no
LazyRRT, and ERRT is in no release): an RRT on numpy arrays inside a Python subclass of
``ompl.base.Planner``, so that OMPL's problem definition, validity checker and motion
validator are the same as for OMPL's own planners.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = ["ERRT_GOAL_P", "ERRT_WAYPOINT_Q", "LAZY_RRT_GOAL_BIAS", "tree_planner"]

LAZY_RRT_GOAL_BIAS = 0.05  # OMPL's LazyRRT default
ERRT_GOAL_P = 0.1  # Bruce & Veloso (2002): goal with p, a cached waypoint with q, else random
ERRT_WAYPOINT_Q = 0.4


def tree_planner(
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
