"""`skysurf bench-paths SCENARIO [--instances N] [--seed K] [--out DIR]`: the path benchmark.

The scenario is a regular skysurf scenario with a `[bench_paths]` section
(:class:`skysurf.bench.config.BenchPathsConfig`). Until the main scenario schema knows
that section, it is taken out of the TOML here and validated on its own; the rest must be a
valid scenario. Outputs in DIR (default ``runs/bench_paths_s<seed>``): ``results.csv`` (one row
per planner, instance and glider), ``table.csv`` and ``table.md`` (the summary, like the
paper's Table tab_path), ``paths.png`` (one instance) and ``summary.json``; every file is
written atomically. A summary is printed at the end.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
import tomllib
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from skysurf.errors import InputError

__all__ = ["load_bench_config", "register", "run_bench_paths"]

SECTION = "bench_paths"


def _say(text: str) -> None:
    from skysurf.fdm.quiet import console

    print(text, file=console())


def _pydantic_key_message(exc: ValidationError) -> tuple[str, str]:
    err = exc.errors()[0]
    loc = ".".join(str(p) for p in (SECTION, *err["loc"]))
    kind = err["type"]
    if kind == "extra_forbidden":
        msg = "unknown key"
    elif kind == "missing":
        msg = "missing key"
    elif kind == "value_error":
        cause = (err.get("ctx") or {}).get("error")
        msg = str(cause) if cause is not None else err["msg"]
        loc = SECTION if not err["loc"] else loc
    else:
        msg = f"{err['msg']}, got {err.get('input')!r}"
    more = len(exc.errors()) - 1
    if more:
        msg += f" (and {more} more error{'s' if more > 1 else ''})"
    return loc, " ".join(msg.split())


def load_bench_config(path: str | Path, **overrides: Any):
    """The `[bench_paths]` section of a scenario file, validated (InputError on any problem)."""
    from skysurf.bench.config import BenchPathsConfig
    from skysurf.config.loader import parse_scenario

    p = Path(path)
    if not p.is_file():
        raise InputError(p, "scenario file not found")
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise InputError(p, "not a UTF-8 text file") from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(p, f"malformed TOML: {' '.join(str(exc).split())}") from None
    section = data.pop(SECTION, None)
    if section is None:
        raise InputError(p, f"no [{SECTION}] section", key=SECTION)
    if not isinstance(section, dict):
        raise InputError(p, "should be a table", key=SECTION)
    try:  # the rest must be a valid regular scenario (the schema may already know the section)
        parse_scenario({**data, SECTION: section}, p)
    except InputError as exc:
        if not (exc.key or "").startswith(SECTION):
            raise
        parse_scenario(data, p)
    merged = {**section, **{k: v for k, v in overrides.items() if v is not None}}
    try:
        return BenchPathsConfig.model_validate(merged)
    except ValidationError as exc:
        key, msg = _pydantic_key_message(exc)
        raise InputError(p, msg, key=key) from None


def run_bench_paths(cfg, out: Path, show_progress: bool = True) -> dict[str, Any]:
    """Run the benchmark and write its outputs into ``out``; returns the summary dict."""
    from skysurf.bench.figure import plot_paths
    from skysurf.bench.instances import make_instance
    from skysurf.bench.metrics import summarise
    from skysurf.bench.planners import anytime_planners
    from skysurf.bench.runner import run_instance
    from skysurf.bench.table import atomic_write, markdown_table, write_csv
    from skysurf.world.nofly import random_irregular_zones

    out.mkdir(parents=True, exist_ok=True)
    bar = None
    if show_progress:
        from tqdm import tqdm

        bar = tqdm(
            total=cfg.instances * len(cfg.planners),
            unit="plan",
            desc="bench-paths",
            file=sys.stderr,
            leave=False,
            mininterval=0.5,
        )
    results = []
    fig_index = min(cfg.figure_instance, cfg.instances - 1)
    fig_paths = None
    fig_inst = None
    started = time.perf_counter()
    for i in range(cfg.instances):
        try:
            inst = make_instance(cfg, i, random_irregular_zones)
        except ValueError as exc:
            raise InputError("bench_paths", f"instance {i}: {exc}", key="zones") from None
        run = run_instance(cfg, inst, progress=(lambda _n: bar.update(1)) if bar else None)
        results.extend(run.results)
        if i == fig_index:
            fig_paths, fig_inst = run.paths, inst
    if bar is not None:
        bar.close()
    wall_s = time.perf_counter() - started
    summary = summarise(results, cfg.planners, anytime_planners())
    write_csv(out / "results.csv", [r.row() for r in results])
    write_csv(out / "table.csv", [s.row() for s in summary])
    atomic_write(out / "table.md", markdown_table(summary, cfg, cfg.instances, results))
    if fig_paths is not None and fig_inst is not None:
        plot_paths(fig_inst, fig_paths, out / "paths.png", cfg.region_m)
    verdict = acceptance(results, cfg)
    doc = {
        "instances": cfg.instances,
        "gliders": cfg.gliders,
        "seed": cfg.seed,
        "budget_s": cfg.budget_s,
        "wall_s": round(wall_s, 2),
        "planners": [s.row() for s in summary],
        "acceptance": verdict,
        "config": json.loads(cfg.model_dump_json()),
    }
    atomic_write(out / "summary.json", json.dumps(_no_nan(doc), indent=2, allow_nan=False))
    return doc


def _no_nan(v: Any) -> Any:
    """JSON has no NaN: undefined figures (never reached, not applicable) become null."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _no_nan(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_no_nan(x) for x in v]
    return v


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


def cmd(args: argparse.Namespace) -> int:
    planners = None
    if args.planners is not None:
        planners = tuple(n.strip() for n in args.planners.split(",") if n.strip())
    cfg = load_bench_config(
        args.scenario, instances=args.instances, seed=args.seed, planners=planners
    )
    out = Path(args.out) if args.out else Path("runs") / f"bench_paths_s{cfg.seed}"
    show = not args.quiet and sys.stderr.isatty()
    doc = run_bench_paths(cfg, out, show_progress=show)
    lines = [
        f"bench-paths: {cfg.instances} instances x {cfg.gliders} gliders, {doc['wall_s']:.0f} s"
    ]
    lines.append(
        f"  {'planner':16s} {'success%':>8s} {'length m':>9s} {'viol%':>6s} {'plan s':>7s}"
    )
    for s in doc["planners"]:

        def f(v: object, fmt: str) -> str:
            return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, fmt)

        lines.append(
            f"  {s['planner']:16s} {f(s['success_pct'], '8.1f')} {f(s['mean_length_m'], '9.1f')}"
            f" {f(s['violation_pct'], '6.2f')} {f(s['mean_plan_s'], '7.3f')}"
        )
    acc = doc["acceptance"]
    if acc:
        lines.append("  acceptance (HwH vs RRT*): " + ("pass" if acc["pass"] else "FAIL"))
        for k, v in acc.items():
            if k != "pass":
                lines.append(f"    {k}: {v:.4g}" if isinstance(v, float) else f"    {k}: {v}")
    lines.append(f"  outputs: {out}")
    _say("\n".join(lines))
    return 0


def register(subparsers: Any) -> None:
    """Add `bench-paths` to the `skysurf` command."""
    p = subparsers.add_parser(
        "bench-paths", help="the path-planning benchmark: HwH vs OMPL and pymoo planners"
    )
    p.add_argument("scenario", help="scenario TOML file with a [bench_paths] section")
    p.add_argument("--instances", type=int, default=None, help="number of seeded instances")
    p.add_argument("--seed", type=int, default=None, help="benchmark seed")
    p.add_argument(
        "--planners",
        metavar="LIST",
        default=None,
        help="comma-separated registered planners (default: the section's, else all)",
    )
    p.add_argument("--out", metavar="DIR", default=None, help="output folder")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd)
