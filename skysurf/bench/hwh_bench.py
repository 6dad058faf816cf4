"""HwH as a benchmark planner: the mission's planner at the one benchmark airspeed.

The bench flies HwH at the benchmark airspeed only (V_min = V_max = cruise), so that its
timing is the one the metric assumes, with a fresh planner per glider (no cache shared between
gliders). It avoids the earlier gliders' timed paths natively (predicted occupancy in
space-time). ``HwH`` perceives the zones over the whole region (or ``hwh.visibility_m``), the
information every other planner gets; ``HwH_local`` perceives them within H_L only (Alg. 3's
visibility, the mission's default). HwH plans until it arrives: it takes no budget.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

import numpy as np

from skysurf.bench.config import BenchPathsConfig
from skysurf.bench.problem import PlanOutcome, PlanProblem
from skysurf.planning.hwh import HwHConfig, HwHPlanner

__all__ = ["HWH_PLANNERS", "HwHBenchPlanner", "hwh_config"]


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


@dataclass(frozen=True)
class HwHBenchPlanner:
    """HwH (``local``: perceiving zones within H_L only) with the bench's HwH settings."""

    name: str
    local: bool = False
    config: HwHConfig | None = None  # None until configured(): then from [bench_paths]

    native_separation = True
    fresh_process = False
    anytime = False

    def configured(self, cfg: BenchPathsConfig) -> HwHBenchPlanner:
        return dataclasses.replace(self, config=hwh_config(cfg, local=self.local))

    def plan(self, problem: PlanProblem, budget_s: float, seed: int) -> PlanOutcome:
        hcfg = self.config or hwh_config(BenchPathsConfig(), local=self.local)
        planner = HwHPlanner(hcfg, problem.zones)
        t0 = time.perf_counter()
        p = planner.plan_path(
            problem.start_xyz_m,
            float(problem.start_heading_rad),
            problem.goal_xyz_m,
            problem.goal_radius_m,
            list(problem.others),
        )
        plan_s = time.perf_counter() - t0
        # HwH always returns its path, arrived or not: the metric judges it either way
        return PlanOutcome(p.xyz_m, True, bool(p.reached), plan_s, plan_s)


HWH_PLANNERS = (HwHBenchPlanner("HwH"), HwHBenchPlanner("HwH_local", local=True))
