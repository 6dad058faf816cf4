"""The benchmark's outputs: per-path rows and the summary table (CSV and Markdown, like the
paper's Table tab_path), written atomically (``skysurf.atomic.write_atomic``)."""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence
from pathlib import Path

from skysurf.atomic import write_atomic
from skysurf.bench.config import BenchPathsConfig
from skysurf.bench.metrics import GliderResult, PlannerSummary

__all__ = ["PAPER_TAB_PATH", "markdown_table", "write_csv"]

PAPER_TAB_PATH: dict[str, tuple[float, float]] = {
    "HwH": (6025.08, 0.0),
    "HwH_local": (6025.08, 0.0),
    "RRTstar": (6227.71, 0.0),
    "LazyRRT": (9828.65, 0.0),
    "RRTConnect": (9054.07, 0.0),
    "ExtendedRRT": (8281.11, 0.0),
    "NSGA3": (6069.82, 8.53),
    "MOEAD": (5905.49, 14.3),
    "RVEA": (15959.89, 23.9),
    "MOPSO_CD": (7848.83, 5.23),  # the paper's MOPSO
}
"""The paper's Table tab_path: mean path length (m) and safety violation (%)."""

_LABELS = {
    "RRTstar": "RRT*",
    "InformedRRTstar": "Informed RRT*",
    "BITstar": "BIT*",
    "LazyRRT": "Lazy-RRT",
    "ExtendedRRT": "Extended-RRT",
    "RRTConnect": "RRT-connect",
    "NSGA3": "NSGA-III",
    "MOEAD": "MOEA/D",
    "MOPSO_CD": "MOPSO-CD",
}


def write_csv(path: Path, rows: Sequence[dict[str, object]]) -> None:
    buf = io.StringIO()
    if rows:
        w = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({k: _csv(v) for k, v in r.items()})
    write_atomic(path, buf.getvalue())


def _csv(v: object) -> object:
    if isinstance(v, float):
        return "" if math.isnan(v) else f"{v:.6g}"
    return v


def _f(v: float, fmt: str) -> str:
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, fmt)


def markdown_table(
    summary: Sequence[PlannerSummary],
    cfg: BenchPathsConfig,
    n_instances: int,
    results: Sequence[GliderResult] = (),
) -> str:
    """The table with the paper's figures beside ours, and the notes that say how it was made."""
    lines = [
        f"# Path planning benchmark ({n_instances} instances x {cfg.gliders} gliders)",
        "",
        "| planner | success % | feasible % | mean length (m) | safety violation % "
        "| mean planning time (s) | first solution (s) | time to HwH's length (s) "
        "| reached HwH's length | paper: length (m) | paper: violation % |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for s in summary:
        paper = PAPER_TAB_PATH.get(s.planner)
        lines.append(
            "| "
            + " | ".join(
                [
                    _LABELS.get(s.planner, s.planner),
                    _f(s.success_pct, ".1f"),
                    _f(s.feasible_pct, ".1f"),
                    _f(s.mean_length_m, ".1f"),
                    _f(s.violation_pct, ".2f"),
                    _f(s.mean_plan_s, ".3f"),
                    _f(s.mean_first_solution_s, ".3f"),
                    _f(s.mean_time_to_hwh_s, ".3f"),
                    s.reached_hwh or "-",
                    _f(paper[0], ".0f") if paper else "-",
                    _f(paper[1], ".1f") if paper else "-",
                ]
            )
            + " |"
        )
    repairs = sum(r.repairs for r in results)
    lines += [
        "",
        "Notes:",
        f"- {cfg.gliders} gliders from different take-off zones, {cfg.zones} random irregular "
        f"no-fly zones in the sub-area {list(cfg.subarea_m)}, one destination region of radius "
        f"{cfg.dest_radius_m:g} m at {list(cfg.destination_m)}; seed {cfg.seed}, instance i "
        "drawn from the keyed stream bench-paths/i.",
        "- Prioritised planning for every planner: glider 1 first, glider 2 avoiding glider "
        "1's timed path, glider 3 avoiding both. All paths are flown from t = 0 at "
        f"{cfg.airspeed_mps:g} m/s, all at {cfg.alt_m:g} m (the 3-D separation is then planar); "
        "a glider leaves the problem when it reaches the destination region.",
        f"- Every planner plans in the same free space: {cfg.zone_margin_m:g} m from every "
        "zone edge (exact shapely checks). Length counts until the path first enters the "
        "destination region. Safety violation = share of the path length inside a zone or "
        f"within R_safe = {cfg.r_safe_m:g} m (3-D) of another glider at the same time, "
        "sampled every metre. Success = the path reaches the region; feasible = successful "
        "with no violation.",
        f"- OMPL (ompl 2.0.1) planners get the full map and {cfg.budget_s:g} s per glider; "
        "RRT*, Informed RRT* and BIT* are anytime and use the whole budget (times to the first "
        "solution and to HwH's length for the same glider are at the resolution of the "
        "solve slices: 2-32 ms, then 50 ms); the others stop at their first solution. Each "
        "plan runs in a fresh process seeded with ompl.util.RNG.setSeed from the instance "
        "seed. A plan in timed conflict with an earlier glider is repaired: the earlier path "
        "around the conflict (+-5 s, grown by R_safe + 5 m) becomes an obstacle and the "
        f"glider is planned again (at most {cfg.repair_rounds} times; {repairs} repairs in "
        "all). Lazy-RRT (not in ompl 2.0.1) and Extended-RRT (in no OMPL release) are written "
        "here as Python subclasses of ompl.base.Planner; Extended-RRT's waypoint cache holds "
        "the earlier gliders' paths (goal p = 0.1, waypoint q = 0.4).",
        "- HwH (Alg. 3): hops of "
        f"{cfg.hwh.hop_s:g} s, H_L = {cfg.hwh.horizon_m:g} m, H_T = {cfg.hwh.horizon_s:g} s, "
        "zones perceived "
        + (
            "over the whole map (as the OMPL planners)"
            if cfg.hwh.visibility_m is None
            else f"within {cfg.hwh.visibility_m:g} m"
        )
        + "; HwH_local perceives them only within H_L (the mission's default), "
        f"turn rate from a {cfg.bank_max_deg:g} deg bank; flown at the one benchmark "
        "airspeed (V_min = V_max) so that its timing is the metric's. Its paths are flyable "
        "(turn-rate limited); the other planners' are polylines with sharp corners.",
        "- pymoo 0.6.2 heuristics: "
        f"{cfg.heuristics.waypoints} waypoints as lateral offsets (+-"
        f"{cfg.heuristics.offset_max_m:g} m), population {cfg.heuristics.pop_size}, "
        f"{cfg.heuristics.generations} generations; objectives length and safety (share of "
        "length inside the grown zones or within R_safe of an earlier glider); the front's "
        "least-violating path is taken. The paper's MOPSO is matched by pymoo's MOPSO-CD. "
        "Not reproduced (no Python multi-objective implementation): FLEA, MODA, MOFPA, MOGOA, "
        "MOGWO, MOLSA, MSFLA, PREA, RSEA, SMEA.",
        "- The paper's columns are its Table tab_path, for comparison (a different "
        "instance set and planners' settings).",
    ]
    return "\n".join(lines) + "\n"
