"""`skysurf step-response`: step one autopilot channel in closed loop and measure it."""

from __future__ import annotations

import argparse
import json

from skysurf.cli._common import say
from skysurf.units import DEG_PER_RAD


def register(sub) -> None:
    st = sub.add_parser("step-response", help="step one autopilot channel in closed loop")
    st.add_argument(
        "--channel", required=True, choices=["roll", "pitch", "heading", "altitude", "airspeed"]
    )
    st.add_argument("--aircraft", metavar="DIR", default=None, help="airframe folder")
    st.add_argument("--json", action="store_true", help="print JSON")
    st.add_argument("--plot", metavar="FILE", default=None, help="write a PNG of the response")
    st.set_defaults(func=cmd)


def cmd(args: argparse.Namespace) -> int:
    from skysurf.autopilot.steps import measure_step, plot_step

    result = measure_step(args.channel, args.aircraft)
    if args.plot:
        plot_step(result, args.plot)
    d = result.to_dict()
    if args.json:
        say(json.dumps(d))
        return 0
    unit = "deg" if result.unit == "rad" else result.unit
    scale = DEG_PER_RAD if result.unit == "rad" else 1.0
    say(f"{args.channel} step of {result.step * scale:+.3g} {unit} (JSBSim closed loop)")
    say(f"  rise time      {d['rise_time_s']:7.2f} s")
    say(f"  settling time  {d['settling_time_s']:7.2f} s   (bound {d['settle_bound_s']:.0f} s)")
    say(f"  overshoot      {d['overshoot_pct']:7.1f} %   (bound {d['overshoot_bound_pct']:.0f} %)")
    say(f"  steady error   {d['steady_state_error_pct']:7.2f} % of the step")
    say(f"  at a limit     {', '.join(d['actuators_at_limit']) or 'none'}")
    say(f"  {'ok' if d['ok'] else 'OUT OF BOUNDS'}" + (f"; plot: {args.plot}" if args.plot else ""))
    return 0
