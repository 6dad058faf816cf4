"""`skysurf tune`: tune autopilot gains in JSBSim episodes and write the session's folder
(:mod:`skysurf.tuning.session` does the work)."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from skysurf.cli import names
from skysurf.cli import options as opt
from skysurf.cli._common import say, say_json
from skysurf.errors import InputError

_WHERE = opt.WHERE


def register(subparsers) -> None:
    """Add the `tune` subcommand to the `skysurf` parser."""
    p = subparsers.add_parser(
        "tune", help="tune autopilot gains (DLnT, NSGA-III or REMO) in JSBSim episodes"
    )
    p.add_argument("--channel", default="all", metavar="NAME", help="gains to tune (default all)")
    p.add_argument(
        "--method",
        default="dlnt",
        metavar="NAME",
        help=f"one of {', '.join(names.tuning_methods().names())} (default dlnt)",
    )
    p.add_argument("--budget", type=int, default=200, help="episodes (default 200)")
    opt.add_seed(p, help="seed of the tuner (default 1)")
    p.add_argument(
        "--inner-loop",
        default="pid",
        metavar="NAME",
        help="the registered inner loop under the tuned gains (pid, sdre, ...; default pid)",
    )
    p.add_argument(
        "--effort-weight",
        type=float,
        default=0.0,
        metavar="W",
        help="weight of control effort in the goal: tracking error + W x effort (default 0)",
    )
    opt.add_aircraft(p)
    opt.add_fdm_hz(p)
    opt.add_out(p)
    opt.add_force(p)
    opt.add_json(p)
    p.set_defaults(func=cmd)


def _check(args: argparse.Namespace) -> tuple[str, str, int]:
    """The channel, the method and the seed, checked."""
    channel = names.check(names.channels(), args.channel, "--channel")
    method = names.check(names.tuning_methods(), args.method, "--method")
    seed = 1 if args.seed is None else args.seed
    if args.budget < 1:
        raise InputError(_WHERE, "must be at least 1 episode", key="--budget")
    if seed < 0:
        raise InputError(_WHERE, "must be >= 0", key="--seed")
    if not (args.effort_weight >= 0.0 and math.isfinite(args.effort_weight)):
        raise InputError(_WHERE, "must be a finite number >= 0", key="--effort-weight")
    from skysurf.tuning.methods import tuning_method

    tuning_method(method, where=f"{_WHERE}: --method")  # not installed: what to install
    from skysurf.autopilot.steps import RECORD_HZ
    from skysurf.tuning.episode import EpisodeConfig

    opt.fdm_hz(args, multiple_of=math.lcm(RECORD_HZ, EpisodeConfig().record_hz))
    return channel, method, seed


def cmd(args: argparse.Namespace) -> int:
    from skysurf.autopilot.inner_loops import require as require_inner_loop
    from skysurf.fdm.airframe import resolve_airframe
    from skysurf.sim.run import free_run_dir
    from skysurf.tuning.session import tune_to_folder

    channel, method, seed = _check(args)
    inner_loop = names.check(names.inner_loops(), args.inner_loop, "--inner-loop")
    airframe = resolve_airframe(args.aircraft)
    require_inner_loop(inner_loop, airframe.folder)
    if args.out:
        out = opt.claim_output(Path(args.out), args.force)
    else:
        out = free_run_dir(Path(f"runs/tune_{channel}_{method}_s{seed}"))
    s = tune_to_folder(
        channel,
        method,
        args.budget,
        seed,
        airframe,
        out,
        fdm_hz=args.fdm_hz,
        inner_loop=inner_loop,
        effort_weight=args.effort_weight,
    )
    if args.json:
        say_json({"out": str(out), **s.summary})
        return 0
    r = s.result
    say(
        f"tune {channel} with {method}: {len(r.history)} episodes "
        f"({r.episode_wall_s:.2f} s each), {r.wall_s:.0f} s wall"
    )
    say(
        f"  aggregate tracking error, training reference: {r.start_train_aggregate:.3f}"
        f" -> {r.train_aggregate:.3f}"
    )
    say(
        f"  aggregate tracking error, held-out reference: {s.held_out_start:.3f}"
        f" -> {s.held_out_tuned:.3f}"
    )
    note = " (no candidate met them: start gains kept)" if r.fallback else ""
    say(f"  step-response bounds {'met' if r.steps_ok else 'NOT met'}{note}")
    if method == "dlnt" and r.info.get("learning_phases"):
        say(f"  offspring rejected by the classifier: {100 * r.info['rejected_share']:.0f} %")
    say(f"  gains: {s.gains_path}")
    return 0
