"""`skysurf demo`: one glider on its autopilot glides to a thermal, circles and climbs."""

from __future__ import annotations

import argparse
import json
from dataclasses import asdict

from skysurf.cli._common import say


def register(sub) -> None:
    demo = sub.add_parser("demo", help="one glider on its autopilot: glide, circle, climb")
    demo.add_argument("--aircraft", metavar="DIR", default=None, help="airframe folder")
    demo.add_argument("--duration-s", type=float, default=180.0, help="simulated seconds")
    demo.add_argument("--json", action="store_true", help="print the rows as JSON")
    demo.set_defaults(func=cmd)


def cmd(args: argparse.Namespace) -> int:
    from skysurf.demo import format_rows, thermal_demo

    rows = thermal_demo(args.aircraft, duration_s=args.duration_s)
    if args.json:
        say(json.dumps([asdict(r) for r in rows]))
        return 0
    say("One glider on its JSBSim autopilot: glide to a fixed 3 m/s, 80 m Gedeon thermal,")
    say("circle in it at 30 deg bank, climb.")
    say(format_rows(rows))
    circling = [r for r in rows if r.phase == "circle"]
    if len(circling) >= 2:
        a, b = circling[0], circling[-1]
        rate = (b.alt_m - a.alt_m) / (b.t_s - a.t_s)
        say(f"circled {b.t_s - a.t_s:.0f} s: {a.alt_m:.0f} m -> {b.alt_m:.0f} m ({rate:+.2f} m/s)")
    return 0
