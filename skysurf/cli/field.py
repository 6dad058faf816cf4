"""`skysurf field`: draw a scenario's updraft field at one time, without flying it."""

from __future__ import annotations

import argparse
from pathlib import Path

from skysurf.cli import options as opt
from skysurf.cli._common import load, say, say_json
from skysurf.errors import InputError


def register(sub) -> None:
    fld = sub.add_parser(
        "field",
        help="draw the updraft field at one time, with thermal ids and phases",
        description="Draw the vertical wind over the region at time --at and altitude "
        "--alt-m (field.png), and for altitude-dependent models a vertical section through "
        "the strongest live thermal (field-section.png).",
    )
    opt.add_scenario(fld)
    opt.add_seed(fld)
    opt.add_thermal_model(fld)
    fld.add_argument("--at", type=float, default=0.0, metavar="T", help="time in s (default 0)")
    fld.add_argument(
        "--alt-m", type=float, default=None, metavar="Z", help="altitude (default: start)"
    )
    opt.add_out(fld, "output folder (default: the working folder)")
    opt.add_json(fld)
    fld.set_defaults(func=cmd)


def cmd(args: argparse.Namespace) -> int:
    from skysurf.analysis.field_figures import (
        altitude_dependent,
        field_figure,
        field_of,
        scenario_thermals,
        section_figure,
    )
    from skysurf.analysis.page import save_figure

    scenario, _ = load(args)
    if not 0.0 <= args.at <= scenario.duration_s:
        raise InputError(
            "command line", f"{args.at:g} s lies outside [0, {scenario.duration_s:g}] s", "--at"
        )
    z_m = scenario.gliders.start_alt_m if args.alt_m is None else args.alt_m
    out = Path(args.out or ".")
    out.mkdir(parents=True, exist_ok=True)
    field = field_of(scenario, scenario_thermals(scenario))
    written = [save_figure(field_figure(scenario, field, args.at, z_m), out / "field.png")]
    if altitude_dependent(field):
        fig = section_figure(scenario, field, args.at)
        if fig is not None:
            written.append(save_figure(fig, out / "field-section.png"))
    live = field.live(args.at)
    if args.json:
        say_json({"files": [str(p) for p in written], "live_thermals": len(live)})
    else:
        say(f"{len(live)} thermals alive at t = {args.at:g} s ({field.model.name}); wrote")
        for p in written:
            say(f"  {p}")
    return 0
