"""`skysurf validate`: check a scenario file, and the overrides `run` would apply, without
flying it."""

from __future__ import annotations

import argparse

from skysurf.cli import options as opt
from skysurf.cli._common import load, say, say_json


def register(sub) -> None:
    val = sub.add_parser("validate", help="check a scenario file without flying it")
    opt.add_scenario(val)
    opt.add_gliders(val, several=False)
    opt.add_strategy(val)
    opt.add_seed(val)
    opt.add_duration_h(val)
    opt.add_thermal_model(val)
    opt.add_aircraft(val)
    opt.add_json(val)
    val.set_defaults(func=cmd)


def cmd(args: argparse.Namespace) -> int:
    scenario, _ = load(args)
    if args.json:
        say_json(scenario.model_dump(mode="json"))
        return 0
    say(
        f"{args.scenario}: ok ({scenario.name}: {scenario.gliders.count} gliders, "
        f"{scenario.duration_h:g} h, strategy {scenario.strategy}, seed {scenario.seed})"
    )
    return 0
