"""`skysurf tune`: tune autopilot gains with DLnT, NSGA-III or REMO and write the outcome.

The output folder gets `gains.toml` (the best gains, `[autopilot.gains]`, loadable with
`skysurf.tuning.gains_io.load_gains`), `history.parquet` (every flown episode),
`response.png` (command against response on the held-out reference, start gains against
tuned gains) and, last, `summary.json`. Every file is written atomically.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from skysurf.errors import InputError
from skysurf.tuning.methods import TUNING_METHODS  # light: loads no optimiser

_WHERE = "<command line>"
# The channels of skysurf.autopilot.autopilot.GAINS and "all", spelled out so that building
# the parser imports neither numpy nor JSBSim (a test checks they agree).
CHANNELS = ("roll", "heading", "pitch", "altitude", "airspeed", "yaw", "all")


def register(subparsers) -> None:
    """Add the `tune` subcommand to the `skysurf` parser."""
    p = subparsers.add_parser(
        "tune", help="tune autopilot gains (DLnT, NSGA-III or REMO) in JSBSim episodes"
    )
    p.add_argument("--channel", default="all", choices=list(CHANNELS), help="gains to tune")
    p.add_argument(
        "--method",
        default="dlnt",
        help=f"tuning method, one of {', '.join(TUNING_METHODS.names())} (default dlnt)",
    )
    p.add_argument("--budget", type=int, default=200, help="episodes (default 200)")
    p.add_argument("--seed", type=int, default=1, help="seed of the tuner")
    p.add_argument("--aircraft", metavar="DIR", default=None, help="airframe folder")
    p.add_argument("--out", metavar="DIR", default=None, help="output folder")
    p.set_defaults(func=cmd)


def _check(args: argparse.Namespace) -> None:
    if args.budget < 1:
        raise InputError(_WHERE, "must be at least 1 episode", key="--budget")
    if args.seed < 0:
        raise InputError(_WHERE, "must be >= 0", key="--seed")
    from skysurf.tuning.methods import tuning_method

    # unknown: one line listing the registered methods; not installed: what to install
    tuning_method(args.method, where="--method")


def cmd(args: argparse.Namespace) -> int:
    from skysurf.atomic import write_atomic, write_json
    from skysurf.fdm.airframe import resolve_airframe
    from skysurf.fdm.quiet import console
    from skysurf.tuning.gains_io import write_gains
    from skysurf.tuning.plots import plot_before_after
    from skysurf.tuning.problem import TuningProblem
    from skysurf.tuning.reference import HELD_OUT
    from skysurf.tuning.runner import tune

    _check(args)
    airframe = resolve_airframe(args.aircraft)
    out = Path(args.out or f"runs/tune_{args.channel}_{args.method}_s{args.seed}")
    if out.exists() and not out.is_dir():
        raise InputError(out, "exists and is not a folder", key="--out")
    out.mkdir(parents=True, exist_ok=True)

    result = tune(args.channel, args.method, args.budget, args.seed, airframe=airframe)
    judge = TuningProblem(args.channel, 1, airframe=airframe, start_gains=None)
    before = judge.fly(result.start_gains, HELD_OUT, record=True)
    after = judge.fly(result.best_gains, HELD_OUT, record=True)

    provenance = {
        "method": args.method,
        "channel": args.channel,
        "seed": args.seed,
        "budget": args.budget,
        "airframe": airframe.name,
        "train_aggregate": result.train_aggregate,
        "held_out_aggregate": after.aggregate,
        "steps_ok": result.steps_ok,
    }
    write_gains(out / "gains.toml", result.best_gains, provenance)
    write_atomic(out / "history.parquet", result.to_pandas())
    plot_before_after(
        HELD_OUT,
        before,
        after,
        out / "response.png",
        title=f"{args.method}, channel {args.channel}, seed {args.seed}, held-out reference",
    )
    summary = result.summary()
    summary["held_out"] = {
        "start_aggregate": before.aggregate,
        "tuned_aggregate": after.aggregate,
        "start_scores": before.scores,
        "tuned_scores": after.scores,
    }
    write_json(out / "summary.json", summary)

    say = console()
    print(
        f"tune {args.channel} with {args.method}: {len(result.history)} episodes "
        f"({result.episode_wall_s:.2f} s each), {result.wall_s:.0f} s wall",
        file=say,
    )
    print(
        f"  aggregate tracking error, training reference: {result.start_train_aggregate:.3f}"
        f" -> {result.train_aggregate:.3f}",
        file=say,
    )
    print(
        f"  aggregate tracking error, held-out reference: {before.aggregate:.3f}"
        f" -> {after.aggregate:.3f}",
        file=say,
    )
    bounds = "met" if result.steps_ok else "NOT met"
    note = " (no candidate met them: start gains kept)" if result.fallback else ""
    print(f"  step-response bounds {bounds}{note}", file=say)
    if args.method == "dlnt":
        share = 100 * result.info["rejected_share"]
        print(f"  offspring rejected by the classifier: {share:.0f} %", file=say)
    print(f"  gains: {out / 'gains.toml'}", file=say)
    return 0
