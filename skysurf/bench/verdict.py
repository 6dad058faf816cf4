"""The benchmark's verdict: does HwH beat RRT* the way the paper's Sec. 5.5 says it does?"""

from __future__ import annotations

import math
from typing import Any

__all__ = ["acceptance"]


def acceptance(results, cfg) -> dict[str, Any]:
    """HwH against RRT*: violations, success, mean length, planning time vs time to its length."""
    hwh = [r for r in results if r.planner == "HwH"]
    rrt = [r for r in results if r.planner == "RRTstar"]
    if not hwh or not rrt:
        return {}
    ok = [r for r in hwh if r.reached]
    length = sum(r.length_m for r in ok)
    mean = lambda xs: float(sum(xs) / len(xs)) if xs else math.nan  # noqa: E731
    rrt_ok = [r for r in rrt if r.reached]
    by_key = {(r.instance, r.glider): r for r in rrt}
    per_glider = []
    for r in hwh:
        o = by_key.get((r.instance, r.glider))
        if o is None:
            continue
        bound = o.time_to_hwh_s if not math.isnan(o.time_to_hwh_s) else cfg.budget_s
        per_glider.append(r.plan_s < bound)
    t_rrt = [(o.time_to_hwh_s if not math.isnan(o.time_to_hwh_s) else cfg.budget_s) for o in rrt]
    verdict = {
        "hwh_violation_pct": 100.0 * sum(r.violation_m for r in ok) / length if length else None,
        "hwh_success_pct": 100.0 * len(ok) / len(hwh),
        "hwh_mean_length_m": mean([r.length_m for r in ok]),
        "rrtstar_mean_length_m": mean([r.length_m for r in rrt_ok]),
        "hwh_mean_plan_s": mean([r.plan_s for r in hwh]),
        "rrtstar_mean_time_to_hwh_length_s (never = budget)": mean(t_rrt),
        "rrtstar_reached_hwh_length": f"{sum(not math.isnan(o.time_to_hwh_s) for o in rrt)}"
        f"/{len(rrt)}",
        "gliders_where_hwh_is_faster": f"{sum(per_glider)}/{len(per_glider)}",
    }
    verdict["pass"] = bool(
        verdict["hwh_violation_pct"] == 0.0
        and verdict["hwh_success_pct"] == 100.0
        and verdict["hwh_mean_length_m"] <= verdict["rrtstar_mean_length_m"]
        and verdict["hwh_mean_plan_s"]
        < verdict["rrtstar_mean_time_to_hwh_length_s (never = budget)"]
    )
    return verdict
