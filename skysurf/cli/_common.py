"""What several commands share: printing to the console and loading the scenario."""

from __future__ import annotations

import argparse
import json

from skysurf.fdm.quiet import console


def say(text: str) -> None:
    """Print one message to the user's console (native stdout is diverted during flights)."""
    print(text, file=console())


def say_json(obj) -> None:
    """Print `obj` as one line of JSON (NaN and infinities become null)."""
    say(json.dumps(_finite(obj), allow_nan=False))


def _finite(v):
    import math

    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _finite(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [_finite(x) for x in v]
    return v


def load(args: argparse.Namespace):
    """The scenario named on the command line (or the bundled default) with the overrides
    of the options the command has (--gliders, --strategy, --seed, --duration-h,
    --aircraft, --thermal-model, --sensing)."""
    from pathlib import Path

    from skysurf.cli import names
    from skysurf.cli.options import one_fleet_size
    from skysurf.config.loader import default_scenario, load_scenario, parse_scenario, scenario_with

    if args.scenario:
        path = Path(args.scenario)
        scenario = load_scenario(path)
    else:
        path = None
        scenario = default_scenario()
    source = path or "<default>"
    overrides = {}
    if getattr(args, "gliders", None) is not None:
        overrides["gliders"] = one_fleet_size(args)
    if getattr(args, "strategy", None) is not None:
        overrides["strategy"] = names.check(names.strategies(), args.strategy, "--strategy")
    for key in ("seed", "duration_h", "aircraft"):
        value = getattr(args, key, None)
        if value is not None:
            overrides[key] = value
    if overrides:
        scenario = scenario_with(scenario, source=source, **overrides)
    model = getattr(args, "thermal_model", None)
    if model is not None:
        data = scenario.model_dump()
        data["thermals"]["model"] = names.check(names.thermal_models(), model, "--thermal-model")
        scenario = parse_scenario(data, source)
    sensing = getattr(args, "sensing", None)
    if sensing is not None:
        data = scenario.model_dump()
        data["soaring"]["sensing"] = sensing
        scenario = parse_scenario(data, source)
    return scenario, path


def run_dir(path: str):
    """A finished run folder (one with summary.json), or InputError."""
    from pathlib import Path

    from skysurf.errors import InputError

    d = Path(path)
    if not (d / "summary.json").is_file():
        raise InputError(d, "not a finished run folder (no summary.json)")
    return d
