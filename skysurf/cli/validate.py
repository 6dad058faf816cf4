"""`skysurf validate`: check a scenario file without flying it."""

from __future__ import annotations

import argparse

from skysurf.cli._common import load, say


def register(sub) -> None:
    val = sub.add_parser("validate", help="check a scenario file without flying it")
    val.add_argument("scenario", help="scenario TOML file")
    val.set_defaults(func=cmd)


def cmd(args: argparse.Namespace) -> int:
    scenario, _ = load(args)
    say(
        f"{args.scenario}: ok ({scenario.name}: {scenario.gliders.count} gliders, "
        f"{scenario.duration_h:g} h, strategy {scenario.strategy}, seed {scenario.seed})"
    )
    return 0
