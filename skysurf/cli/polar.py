"""`skysurf polar`: fly the glide polar in JSBSim."""

from __future__ import annotations

import argparse
import json

from skysurf.cli._common import say


def register(sub) -> None:
    pol = sub.add_parser("polar", help="fly the glide polar in JSBSim")
    pol.add_argument("--aircraft", metavar="DIR", default=None, help="airframe folder")
    pol.add_argument("--json", action="store_true", help="print JSON")
    pol.set_defaults(func=cmd)


def cmd(args: argparse.Namespace) -> int:
    from skysurf.autopilot.polar import fly_polar

    polar = fly_polar(args.aircraft)
    say(json.dumps(polar.to_dict()) if args.json else polar.format_table())
    return 0
