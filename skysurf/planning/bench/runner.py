"""Run the benchmark: every planner on every instance, gliders in priority order.

Prioritised planning for every planner: glider 1 is planned first, glider 2 avoids glider 1's
timed path, glider 3 avoids both (all paths flown from t = 0 at the benchmark airspeed).
- HwH avoids the earlier timed paths natively (predicted occupancy in space-time); the bench
  flies it at the benchmark airspeed only (V_min = V_max = cruise), so that its timing is the
  one the metric assumes. A fresh planner per glider (no cache shared between gliders).
- OMPL planners plan in the plane; a plan whose timed path comes within R_safe + 5 m of an
  earlier glider is repaired: the earlier glider's path around the conflict (+-5 s) grown by
  R_safe + 5 m becomes an obstacle and the glider is planned again with a fresh budget, at most
  ``repair_rounds`` times (the planning time counts every round).
- pymoo heuristics carry the separation to the earlier paths in their safety objective.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import shapely
from numpy.typing import NDArray

from skysurf.planning.bench.config import BenchPathsConfig
from skysurf.planning.bench.heuristics import HEURISTICS, plan_heuristic
from skysurf.planning.bench.instances import Instance
from skysurf.planning.bench.metrics import (
    GliderResult,
    cut_at_region,
    polyline_length,
    violation_lengths,
)
from skysurf.planning.bench.ompl_planners import (
    ANYTIME,
    OMPL_PLANNERS,
    in_fresh_process,
    plan_ompl,
    seed_ompl,
)
from skysurf.planning.hwh import HwHConfig, HwHPlanner, TimedPath
from skysurf.sim.seeds import stream

__all__ = ["InstanceRun", "hwh_config", "run_instance", "timed_conflict_obstacles"]

CONFLICT_BUFFER_M = 5.0
CONFLICT_WINDOW_S = 5.0
_METRIC_STEP_M = 1.0


@dataclass
class InstanceRun:
    """The results of one instance and the paths (for the figure)."""

    results: list[GliderResult]
    paths: dict[str, list[NDArray[np.float64]]] = field(default_factory=dict)


def hwh_config(cfg: BenchPathsConfig, local: bool = False) -> HwHConfig:
    """HwH at the one benchmark airspeed; zones perceived over the whole region (or, local,
    within H_L)."""
    v = cfg.airspeed_mps
    r = cfg.region_m
    if local:
        vis = cfg.hwh.horizon_m
    elif cfg.hwh.visibility_m is None:
        vis = float(np.hypot(r[2] - r[0], r[3] - r[1]))
    else:
        vis = cfg.hwh.visibility_m
    return HwHConfig.from_bank(
        bank_max_rad=cfg.bank_max_rad,
        v_min_mps=v,
        v_max_mps=v,
        v_cruise_mps=v,
        hop_s=cfg.hwh.hop_s,
        horizon_m=cfg.hwh.horizon_m,
        horizon_s=cfg.hwh.horizon_s,
        visibility_m=vis,
        r_safe_m=cfg.r_safe_m,
        rho=cfg.hwh.rho,
        zone_margin_m=cfg.zone_margin_m,
    )


def _seed(inst: Instance, planner: str, glider: int, round_: int = 0) -> int:
    return int(stream(inst.seed, f"{planner}/{glider}/{round_}").integers(0, 2**31 - 1))


def _timed(xy: NDArray[np.float64], cfg: BenchPathsConfig) -> TimedPath:
    xyz = np.column_stack([xy[:, :2], np.full(len(xy), cfg.alt_m)])
    return TimedPath.from_xyz(xyz, cfg.airspeed_mps)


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


def _run_hwh(
    cfg: BenchPathsConfig, inst: Instance, run: InstanceRun, name: str = "HwH"
) -> list[float]:
    hcfg = hwh_config(cfg, local=name == "HwH_local")
    done: list[TimedPath] = []
    lengths = []
    for k in range(inst.gliders):
        planner = HwHPlanner(hcfg, inst.zones)
        t0 = time.perf_counter()
        p = planner.plan_path(
            inst.starts_xyz[k],
            float(inst.headings_rad[k]),
            inst.destination_xyz,
            inst.dest_radius_m,
            done,
        )
        plan_s = time.perf_counter() - t0
        # the metric re-times every path from its geometry at the one airspeed
        path = TimedPath.from_xyz(p.xyz_m, cfg.airspeed_mps, reached=p.reached)
        run.results.append(_result(name, inst, k, path, done, cfg, plan_s, first_solution_s=plan_s))
        run.paths.setdefault(name, []).append(p.xyz_m[:, :2])
        lengths.append(path.length_m if p.reached else math.nan)
        done.append(path)
    return lengths


def _plan_glider_ompl(
    name: str,
    cfg: BenchPathsConfig,
    inst: Instance,
    k: int,
    done: list[TimedPath],
    hwh_len_m: float,
) -> tuple[TimedPath | None, float, float, float, int]:
    """One glider with repairs, in a fresh process seeded from the instance: (path, planning
    time, time to first solution, time to HwH's length, repairs)."""
    seed_ompl(_seed(inst, name, k))
    centre = inst.destination_xyz[:2]
    extra: list[object] = []
    spent = 0.0
    first = math.nan
    t_hwh = math.nan
    repairs = 0
    path = None
    cache = np.vstack([d.xyz_m[:, :2] for d in done]) if done else None
    for rnd in range(cfg.repair_rounds + 1):
        out = plan_ompl(
            name,
            inst.starts_xyz[k, :2],
            centre,
            inst.dest_radius_m,
            cfg.region_m,
            inst.zones,
            cfg.zone_margin_m,
            cfg.budget_s,
            _seed(inst, name, k, rnd),
            extra,
            cache,
        )
        if math.isnan(first) and out.solved:
            first = spent + out.first_s
        if name in ANYTIME and math.isfinite(hwh_len_m):
            t_hwh = _time_to_length(out.trace, hwh_len_m, centre, inst.dest_radius_m, spent)
        spent += out.plan_s
        if not out.solved:
            return None, spent, first, t_hwh, repairs
        xy, reached = cut_at_region(out.xy, centre, inst.dest_radius_m)
        path = TimedPath.from_xyz(
            np.column_stack([xy, np.full(len(xy), cfg.alt_m)]),
            cfg.airspeed_mps,
            reached=reached,
        )
        new = timed_conflict_obstacles(path, done, cfg.r_safe_m)
        if not new or rnd == cfg.repair_rounds:
            break
        extra += new
        repairs += 1
        cache = path.xyz_m[:, :2] if cache is None else np.vstack([cache, path.xyz_m[:, :2]])
    return path, spent, first, t_hwh, repairs


def _run_ompl(
    name: str, cfg: BenchPathsConfig, inst: Instance, run: InstanceRun, hwh_len: list[float]
) -> None:
    done: list[TimedPath] = []
    for k in range(inst.gliders):
        hl = hwh_len[k] if k < len(hwh_len) else math.nan
        path, spent, first, t_hwh, repairs = in_fresh_process(
            _plan_glider_ompl, name, cfg, inst, k, done, hl
        )
        run.results.append(
            _result(
                name,
                inst,
                k,
                path,
                done,
                cfg,
                spent,
                first_solution_s=first,
                time_to_hwh_s=t_hwh,
                hwh_length_m=hl,
                repairs=repairs,
            )
        )
        run.paths.setdefault(name, []).append(
            path.xyz_m[:, :2] if path is not None else np.zeros((0, 2))
        )
        if path is not None:
            done.append(path)


def _run_heuristic(name: str, cfg: BenchPathsConfig, inst: Instance, run: InstanceRun) -> None:
    done: list[TimedPath] = []
    centre = inst.destination_xyz[:2]
    for k in range(inst.gliders):
        out = plan_heuristic(
            name,
            inst.starts_xyz[k, :2],
            centre,
            inst.dest_radius_m,
            cfg.region_m,
            inst.zones,
            cfg.zone_margin_m,
            done,
            cfg.r_safe_m,
            cfg.airspeed_mps,
            cfg.alt_m,
            cfg.heuristics,
            _seed(inst, name, k),
        )
        path = _timed(out.xy, cfg) if out.solved else None
        if path is not None:
            path = TimedPath.from_xyz(path.xyz_m, cfg.airspeed_mps, reached=out.solved)
        run.results.append(
            _result(name, inst, k, path, done, cfg, out.plan_s, first_solution_s=out.plan_s)
        )
        run.paths.setdefault(name, []).append(out.xy)
        if path is not None:
            done.append(path)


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
    if "HwH" in names:
        hwh_len = _run_hwh(cfg, inst, run)
        if progress:
            progress("HwH")
    for name in names:
        if name == "HwH":
            continue
        if name == "HwH_local":
            _run_hwh(cfg, inst, run, name)
        elif name in OMPL_PLANNERS:
            _run_ompl(name, cfg, inst, run, hwh_len)
        elif name in HEURISTICS:
            _run_heuristic(name, cfg, inst, run)
        else:  # pragma: no cover - the config validates names
            raise ValueError(name)
        if progress:
            progress(name)
    return run
