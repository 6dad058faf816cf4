"""`skysurf step-response`: step autopilot channels in closed loop and measure them."""

from __future__ import annotations

import argparse
from pathlib import Path

from skysurf.cli import names
from skysurf.cli import options as opt
from skysurf.cli._common import say, say_json
from skysurf.units import DEG_PER_RAD


def register(sub) -> None:
    st = sub.add_parser("step-response", help="step one autopilot channel in closed loop")
    st.add_argument(
        "--channel",
        required=True,
        metavar="NAME",
        help="the channel, as `tune` takes it (yaw and all fly the tests their gains act on)",
    )
    st.add_argument(
        "--inner-loop",
        default="pid",
        metavar="NAME",
        help="the registered inner loop flying the attitude channels (pid, sdre, ...)",
    )
    opt.add_aircraft(st)
    opt.add_fdm_hz(st)
    opt.add_json(st)
    st.add_argument("--plot", metavar="FILE", default=None, help="write a PNG of the response")
    opt.add_force(st)
    st.set_defaults(func=cmd)


def _plot_path(plot: str, channel: str, several: bool) -> Path:
    p = Path(plot)
    return p.with_name(f"{p.stem}_{channel}{p.suffix}") if several else p


def cmd(args: argparse.Namespace) -> int:
    from skysurf.autopilot.channels import steps_of
    from skysurf.autopilot.steps import RECORD_HZ, measure_step, plot_step

    channel = names.check(names.channels(), args.channel, "--channel")
    inner_loop = names.check(names.inner_loops(), args.inner_loop, "--inner-loop")
    hz = opt.fdm_hz(args, multiple_of=RECORD_HZ)
    tests = steps_of(channel)
    several = len(tests) > 1
    plots = {}
    if args.plot:
        for ch in tests:
            plots[ch] = opt.claim_output(_plot_path(args.plot, ch, several), args.force, "--plot")
    results = []
    for ch in tests:
        result = measure_step(ch, args.aircraft, fdm_hz=hz, inner_loop=inner_loop)
        if ch in plots:
            plot_step(result, plots[ch])
        results.append(result)
    if args.json:
        docs = [r.to_dict() for r in results]
        say_json(docs if several else docs[0])
        return 0
    for result in results:
        _print(result, plots.get(result.channel), inner_loop)
    return 0


def _print(result, plot: Path | None, inner_loop: str) -> None:
    d = result.to_dict()
    unit = "deg" if result.unit == "rad" else result.unit
    scale = DEG_PER_RAD if result.unit == "rad" else 1.0
    say(
        f"{result.channel} step of {result.step * scale:+.3g} {unit} "
        f"(JSBSim closed loop, {inner_loop} inner loop)"
    )
    say(f"  rise time      {d['rise_time_s']:7.2f} s")
    say(f"  settling time  {d['settling_time_s']:7.2f} s   (bound {d['settle_bound_s']:.0f} s)")
    say(f"  overshoot      {d['overshoot_pct']:7.1f} %   (bound {d['overshoot_bound_pct']:.0f} %)")
    say(f"  steady error   {d['steady_state_error_pct']:7.2f} % of the step")
    say(f"  at a limit     {', '.join(d['actuators_at_limit']) or 'none'}")
    say(f"  {'ok' if d['ok'] else 'OUT OF BOUNDS'}" + (f"; plot: {plot}" if plot else ""))
