"""What several commands share: printing to the console and loading the scenario."""

from __future__ import annotations

import argparse

from skysurf.fdm.quiet import console


def say(text: str) -> None:
    """Print one message to the user's console (native stdout is diverted during flights)."""
    print(text, file=console())


def load(args: argparse.Namespace):
    """The scenario named on the command line (or the bundled default) with overrides."""
    from pathlib import Path

    from skysurf.config.loader import default_scenario, load_scenario, scenario_with

    if args.scenario:
        path = Path(args.scenario)
        scenario = load_scenario(path)
    else:
        path = None
        scenario = default_scenario()
    overrides = {}
    for key, attr in (
        ("gliders", "gliders"),
        ("strategy", "strategy"),
        ("seed", "seed"),
        ("duration_h", "duration_h"),
        ("aircraft", "aircraft"),
    ):
        value = getattr(args, attr, None)
        if value is not None:
            overrides[key] = value
    if overrides:
        scenario = scenario_with(scenario, source=path or "<default>", **overrides)
    return scenario, path


def run_dir(path: str):
    """A finished run folder (one with summary.json), or InputError."""
    from pathlib import Path

    from skysurf.errors import InputError

    d = Path(path)
    if not (d / "summary.json").is_file():
        raise InputError(d, "not a finished run folder (no summary.json)")
    return d
