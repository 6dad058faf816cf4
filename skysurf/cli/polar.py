"""`skysurf polar`: fly the glide polar in JSBSim."""

from __future__ import annotations

import argparse

from skysurf.cli import options as opt
from skysurf.cli._common import say, say_json


def register(sub) -> None:
    pol = sub.add_parser("polar", help="fly the glide polar in JSBSim")
    opt.add_aircraft(pol)
    opt.add_fdm_hz(pol)
    opt.add_json(pol)
    pol.set_defaults(func=cmd)


def cmd(args: argparse.Namespace) -> int:
    from skysurf.autopilot.polar import fly_polar

    polar = fly_polar(args.aircraft, fdm_hz=opt.fdm_hz(args))
    if args.json:
        say_json(polar.to_dict())
    else:
        say(polar.format_table())
    return 0
