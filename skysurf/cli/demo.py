"""`skysurf demo`: one glider on its autopilot glides to a thermal, circles and climbs."""

from __future__ import annotations

import argparse
from dataclasses import asdict

from skysurf.cli import options as opt
from skysurf.cli._common import say, say_json

DEFAULT_DURATION_S = 180.0


def register(sub) -> None:
    demo = sub.add_parser("demo", help="one glider on its autopilot: glide, circle, climb")
    opt.add_aircraft(demo)
    opt.add_duration_h(demo, default_h=DEFAULT_DURATION_S / opt.S_PER_H)
    opt.add_duration_s_alias(demo)
    opt.add_json(demo)
    demo.set_defaults(func=cmd)


def cmd(args: argparse.Namespace) -> int:
    from skysurf.demo import climb, format_rows, thermal_demo

    rows = thermal_demo(args.aircraft, duration_s=args.duration_h * opt.S_PER_H)
    if args.json:
        say_json([asdict(r) for r in rows])
        return 0
    say("One glider on its JSBSim autopilot: glide to a fixed 3 m/s, 80 m Gedeon thermal,")
    say("circle in it at 30 deg bank, climb.")
    say(format_rows(rows))
    c = climb(rows)
    if c is not None:
        say(
            f"circled {c.circled_s:.0f} s: {c.start_alt_m:.0f} m -> {c.end_alt_m:.0f} m"
            f" ({c.rate_mps:+.2f} m/s)"
        )
    return 0
