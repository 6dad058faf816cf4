"""`skysurf validate`: check a scenario file, the overrides `run` would apply, and the airframe
folder and gains file it names, without flying it."""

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
    scenario, path = load(args)
    check_files(scenario, path)
    if args.json:
        say_json(scenario.model_dump(mode="json"))
        return 0
    say(
        f"{args.scenario}: ok ({scenario.name}: {scenario.gliders.count} gliders, "
        f"{scenario.duration_h:g} h, strategy {scenario.strategy}, seed {scenario.seed})"
    )
    return 0


def check_files(scenario, path) -> None:
    """Read what `run` reads before JSBSim starts: the airframe folder (its XML files and
    airframe.toml) and the gains file, if any; each bad one is an InputError naming it."""
    from skysurf.config.loader import resolve_aircraft_folder, resolve_gains_file
    from skysurf.fdm.airframe import resolve_airframe
    from skysurf.tuning.gains_io import load_gains

    resolve_airframe(resolve_aircraft_folder(scenario, path))
    gains = resolve_gains_file(scenario, path)
    if gains is not None:
        load_gains(gains)
