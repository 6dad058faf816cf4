"""`skysurf bench-paths SCENARIO`: the path-planning benchmark (HwH against OMPL's and
pymoo's planners); the work is :mod:`skysurf.experiments.bench_paths`."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from skysurf.cli import options as opt
from skysurf.cli._common import say, say_json

__all__ = ["register"]


def register(subparsers: Any) -> None:
    """Add `bench-paths` to the `skysurf` command."""
    p = subparsers.add_parser(
        "bench-paths", help="the path-planning benchmark: HwH vs OMPL and pymoo planners"
    )
    p.add_argument("scenario", help="scenario TOML file with a [bench_paths] section")
    p.add_argument("--instances", type=int, default=None, help="number of seeded instances")
    opt.add_seed(p, help="benchmark seed")
    p.add_argument(
        "--planners",
        default=None,
        metavar="LIST",
        help="registered planners, e.g. HwH,RRTstar (default: the section's, else all)",
    )
    opt.add_out(p)
    opt.add_force(p)
    opt.add_quiet(p)
    opt.add_json(p)
    p.set_defaults(func=cmd)


def _f(v: object, fmt: str) -> str:
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, fmt)


def _text(doc: dict, out: Path) -> str:
    lines = [
        f"bench-paths: {doc['instances']} instances x {doc['gliders']} gliders,"
        f" {doc['wall_s']:.0f} s",
        f"  {'planner':16s} {'success%':>8s} {'length m':>9s} {'viol%':>6s} {'plan s':>7s}",
    ]
    for s in doc["planners"]:
        lines.append(
            f"  {s['planner']:16s} {_f(s['success_pct'], '8.1f')}"
            f" {_f(s['mean_length_m'], '9.1f')} {_f(s['violation_pct'], '6.2f')}"
            f" {_f(s['mean_plan_s'], '7.3f')}"
        )
    acc = doc["acceptance"]
    if acc:
        lines.append("  acceptance (HwH vs RRT*): " + ("pass" if acc["pass"] else "FAIL"))
        for k, v in acc.items():
            if k != "pass":
                lines.append(f"    {k}: {v:.4g}" if isinstance(v, float) else f"    {k}: {v}")
    lines.append(f"  outputs: {out}")
    return "\n".join(lines)


def cmd(args: argparse.Namespace) -> int:
    from skysurf.experiments.bench_paths import load_bench_config, run_bench_paths
    from skysurf.sim.run import free_run_dir

    planners = None  # checked against the planner registry with the rest of the section
    if args.planners is not None:
        planners = tuple(n.strip() for n in args.planners.split(","))
    cfg = load_bench_config(
        args.scenario, instances=args.instances, seed=args.seed, planners=planners
    )
    if args.out:
        out = opt.claim_output(Path(args.out), args.force)
    else:
        out = free_run_dir(Path("runs") / f"bench_paths_s{cfg.seed}")
    show = not args.quiet and sys.stderr.isatty()
    doc = run_bench_paths(cfg, out, show_progress=show)
    if args.json:
        say_json({"out": str(out), **doc})
    else:
        say(_text(doc, out))
    return 0
