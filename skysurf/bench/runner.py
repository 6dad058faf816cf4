"""Run the benchmark: every planner on every instance, gliders in priority order.

Prioritised planning for every planner: glider 1 is planned first, glider 2 avoids glider 1's
timed path, glider 3 avoids both (all paths flown from t = 0 at the benchmark airspeed). Each
glider is one :class:`~skysurf.bench.problem.PlanProblem` handed to the planner's
``plan(problem, budget_s, seed)`` (:mod:`skysurf.bench.planners`).
- A planner with ``native_separation`` (HwH, the pymoo heuristics) avoids the earlier paths
  itself: one plan per glider.
- Any other (the OMPL planners) plans in the plane; a plan whose timed path comes within
  R_safe + 5 m of an earlier glider is repaired: the earlier glider's path around the conflict
  (+-5 s) grown by R_safe + 5 m becomes an obstacle and the glider is planned again with a
  fresh budget, at most ``repair_rounds`` times (the planning time counts every round). An
  anytime planner is also timed to HwH's length.
- A planner with ``fresh_process`` plans each glider (all its rounds) in a forked process.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import shapely
from numpy.typing import NDArray

from skysurf.bench.config import BenchPathsConfig
from skysurf.bench.hwh_bench import hwh_config
from skysurf.bench.instances import Instance
from skysurf.bench.metrics import (
    GliderResult,
    cut_at_region,
    polyline_length,
    violation_lengths,
)
from skysurf.bench.ompl_planners import in_fresh_process
from skysurf.bench.planners import PLANNERS, BenchPlanner
from skysurf.bench.problem import PlanOutcome, PlanProblem
from skysurf.planning.hwh import TimedPath
from skysurf.seeds import stream

__all__ = ["InstanceRun", "hwh_config", "plan_problem", "run_instance", "timed_conflict_obstacles"]

CONFLICT_BUFFER_M = 5.0
CONFLICT_WINDOW_S = 5.0
_METRIC_STEP_M = 1.0


@dataclass
class InstanceRun:
    """The results of one instance and the paths (for the figure)."""

    results: list[GliderResult]
    paths: dict[str, list[NDArray[np.float64]]] = field(default_factory=dict)


def _seed(inst: Instance, planner: str, glider: int, round_: int = 0) -> int:
    return int(stream(inst.seed, f"{planner}/{glider}/{round_}").integers(0, 2**31 - 1))


def timed_conflict_obstacles(
    path: TimedPath, others: list[TimedPath], r_safe_m: float, step_m: float = 2.0
) -> list[object]:
    """Obstacles for a repair: each earlier path around the times it comes too close."""
    if path.length_m <= 0.0:
        return []
    seg = np.linalg.norm(np.diff(path.xyz_m, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    s = np.arange(0.0, cum[-1] + step_m, step_m).clip(max=cum[-1])
    pts = np.column_stack([np.interp(s, cum, path.xyz_m[:, k]) for k in range(3)])
    times = np.interp(s, cum, path.t_s)
    out = []
    limit = r_safe_m + CONFLICT_BUFFER_M
    for o in others:
        d = np.nan_to_num(np.linalg.norm(pts - o.positions_at(times), axis=1), nan=np.inf)
        bad = times[d < limit]
        if len(bad) == 0:
            continue
        t0, t1 = bad.min() - CONFLICT_WINDOW_S, bad.max() + CONFLICT_WINDOW_S
        keep = (o.t_s >= t0) & (o.t_s <= t1)
        tt = np.concatenate([[t0], o.t_s[keep], [t1]])
        q = o.positions_at(np.clip(tt, o.t_s[0], o.t_s[-1]))[:, :2]
        geom = shapely.LineString(q) if len(np.unique(q, axis=0)) > 1 else shapely.Point(q[0])
        out.append(geom.buffer(limit, quad_segs=8))
    return out


def _time_to_length(
    trace: list[tuple[float, NDArray[np.float64]]],
    target_m: float,
    centre: NDArray[np.float64],
    radius: float,
    offset_s: float,
) -> float:
    for t, xy in trace:
        cut, ok = cut_at_region(xy, centre, radius)
        if ok and polyline_length(cut) <= target_m + 1e-6:
            return offset_s + t
    return math.nan


def _result(
    name: str,
    inst: Instance,
    k: int,
    path: TimedPath | None,
    others: list[TimedPath],
    cfg: BenchPathsConfig,
    plan_s: float,
    **extra: float,
) -> GliderResult:
    if path is None or len(path.t_s) < 2:
        return GliderResult(name, inst.index, k + 1, False, math.nan, 0, 0, 0, plan_s, **extra)
    z, s, a = violation_lengths(path, inst.zones, others, cfg.r_safe_m, step_m=_METRIC_STEP_M)
    return GliderResult(
        name, inst.index, k + 1, path.reached, path.length_m, z, s, a, plan_s, **extra
    )


def plan_problem(
    cfg: BenchPathsConfig, inst: Instance, k: int, others: list[TimedPath]
) -> PlanProblem:
    """Glider ``k`` of an instance, after the gliders whose timed paths are ``others``."""
    return PlanProblem(
        start_xyz_m=inst.starts_xyz[k],
        start_heading_rad=float(inst.headings_rad[k]),
        goal_xyz_m=inst.destination_xyz,
        goal_radius_m=inst.dest_radius_m,
        region_m=cfg.region_m,
        zones=inst.zones,
        zone_margin_m=cfg.zone_margin_m,
        alt_m=cfg.alt_m,
        airspeed_mps=cfg.airspeed_mps,
        r_safe_m=cfg.r_safe_m,
        bank_max_rad=cfg.bank_max_rad,
        others=tuple(others),
    )


@dataclass
class _Planned:
    """One glider's plan as the runner scores it."""

    path: TimedPath | None  # re-timed at the one airspeed; None: nothing to evaluate
    xy: NDArray[np.float64]  # for the figure
    plan_s: float
    first_s: float
    extra: dict[str, float] = field(default_factory=dict)


def _timed(out: PlanOutcome, cfg: BenchPathsConfig) -> TimedPath | None:
    """The metric re-times every path from its geometry at the one airspeed."""
    if not out.solved:
        return None
    return TimedPath.from_xyz(out.xyz_m, cfg.airspeed_mps, reached=out.reached)


def _plan_native(
    planner: BenchPlanner, cfg: BenchPathsConfig, inst: Instance, k: int, done: list[TimedPath]
) -> _Planned:
    out = planner.plan(plan_problem(cfg, inst, k, done), cfg.budget_s, _seed(inst, planner.name, k))
    return _Planned(_timed(out, cfg), out.xyz_m[:, :2], out.plan_s, out.first_s)


def _plan_with_repairs(
    planner: BenchPlanner,
    cfg: BenchPathsConfig,
    inst: Instance,
    k: int,
    done: list[TimedPath],
    hwh_len_m: float,
) -> _Planned:
    """One glider planned, then replanned around its timed conflicts with earlier gliders."""
    problem = plan_problem(cfg, inst, k, done)
    centre = inst.destination_xyz[:2]
    extra: list[object] = []
    spent = 0.0
    first = math.nan
    t_hwh = math.nan
    repairs = 0
    path = None
    cache = np.vstack([d.xyz_m[:, :2] for d in done]) if done else None
    for rnd in range(cfg.repair_rounds + 1):
        problem = dataclasses.replace(problem, extra_obstacles=tuple(extra), waypoint_cache=cache)
        out = planner.plan(problem, cfg.budget_s, _seed(inst, planner.name, k, rnd))
        if math.isnan(first) and out.solved:
            first = spent + out.first_s
        if planner.anytime and math.isfinite(hwh_len_m):
            t_hwh = _time_to_length(out.trace, hwh_len_m, centre, inst.dest_radius_m, spent)
        spent += out.plan_s
        path = _timed(out, cfg)
        if path is None:
            break
        new = timed_conflict_obstacles(path, done, cfg.r_safe_m)
        if not new or rnd == cfg.repair_rounds:
            break
        extra += new
        repairs += 1
        cache = path.xyz_m[:, :2] if cache is None else np.vstack([cache, path.xyz_m[:, :2]])
    xy = path.xyz_m[:, :2] if path is not None else np.zeros((0, 2))
    extras = {"time_to_hwh_s": t_hwh, "hwh_length_m": hwh_len_m, "repairs": repairs}
    return _Planned(path, xy, spent, first, extras)


def _plan_glider(
    planner: BenchPlanner,
    cfg: BenchPathsConfig,
    inst: Instance,
    k: int,
    done: list[TimedPath],
    hwh_len_m: float,
) -> _Planned:
    if planner.native_separation:
        return _plan_native(planner, cfg, inst, k, done)
    return _plan_with_repairs(planner, cfg, inst, k, done, hwh_len_m)


def _run_planner(
    planner: BenchPlanner,
    cfg: BenchPathsConfig,
    inst: Instance,
    run: InstanceRun,
    hwh_len: list[float],
) -> list[float]:
    """Every glider of the instance in priority order; returns the reached lengths."""
    done: list[TimedPath] = []
    lengths = []
    for k in range(inst.gliders):
        hl = hwh_len[k] if k < len(hwh_len) else math.nan
        args = (planner, cfg, inst, k, done, hl)
        p = in_fresh_process(_plan_glider, *args) if planner.fresh_process else _plan_glider(*args)
        run.results.append(
            _result(
                planner.name,
                inst,
                k,
                p.path,
                done,
                cfg,
                p.plan_s,
                first_solution_s=p.first_s,
                **p.extra,
            )
        )
        run.paths.setdefault(planner.name, []).append(p.xy)
        reached = p.path is not None and p.path.reached
        lengths.append(p.path.length_m if reached else math.nan)
        if p.path is not None:
            done.append(p.path)
    return lengths


def run_instance(
    cfg: BenchPathsConfig,
    inst: Instance,
    planners: tuple[str, ...] | None = None,
    progress: Callable[[str], None] | None = None,
) -> InstanceRun:
    """Every planner (HwH first: the anytime planners are timed against its lengths)."""
    names = cfg.planners if planners is None else planners
    run = InstanceRun([])
    hwh_len: list[float] = []
    order = (["HwH"] if "HwH" in names else []) + [n for n in names if n != "HwH"]
    for name in order:
        planner = PLANNERS.get(name, where="bench_paths.planners").configured(cfg)
        lengths = _run_planner(planner, cfg, inst, run, hwh_len)
        if name == "HwH":
            hwh_len = lengths
        if progress:
            progress(name)
    return run
