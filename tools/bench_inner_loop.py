"""Benchmark: the cost of each inner loop in bare JSBSim stepping, glider-steps per second.

For each registered inner loop (pid, sdre), `--gliders` FDMs of the bundled airframe glide on
their autopilot in a 30 deg banked circle (every channel of the loop at work) and are stepped
round-robin with FGFDMExec.run and nothing else. The loops are timed alternately `--repeats`
times in one process; the best of each is reported, with its ratio to pid.

    python tools/bench_inner_loop.py [--gliders 6] [--seconds 120] [--repeats 3]
"""

from __future__ import annotations

import argparse
import math
import time

from skysurf.autopilot.autopilot import Autopilot, Setpoints
from skysurf.autopilot.inner_loops import INNER_LOOPS
from skysurf.autopilot.modes import FlightMode, LateralMode
from skysurf.fdm.glider import Glider, InitialState


def fleet(inner_loop: str, n: int, fdm_hz: int) -> list:
    fdms = []
    for i in range(n):
        g = Glider(fdm_hz=fdm_hz, name=f"{inner_loop}-{i}")
        ap = Autopilot(g, inner_loop)
        g.reset(InitialState(x_m=800.0 * i, alt_m=900.0, tas_mps=9.0))
        ap.command(Setpoints(airspeed_mps=9.0, bank_rad=math.radians(30.0)))
        ap.engage(FlightMode.GLIDE, LateralMode.BANK)
        g.step(5 * fdm_hz)
        fdms.append((g, g.jsbsim))
    return fdms


def time_fleet(fdms: list, steps: int) -> float:
    runs = [f.run for _, f in fdms]
    t0 = time.perf_counter()
    for _ in range(steps):
        for run in runs:
            run()
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gliders", type=int, default=6)
    ap.add_argument("--seconds", type=float, default=120.0, help="simulated seconds per timing")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--fdm-hz", type=int, default=120)
    args = ap.parse_args()
    steps = round(args.seconds * args.fdm_hz)
    names = INNER_LOOPS.names()
    fleets = {name: fleet(name, args.gliders, args.fdm_hz) for name in names}
    best = {name: math.inf for name in names}
    for _ in range(args.repeats):
        for name in names:
            best[name] = min(best[name], time_fleet(fleets[name], steps))
    for name in names:
        for g, _ in fleets[name]:
            g.check()
    work = steps * args.gliders
    base = work / best["pid"]
    print(f"{args.gliders} gliders x {steps} steps, best of {args.repeats}")
    print("| inner loop | glider-steps/s | relative to pid |")
    print("|---|---|---|")
    for name in names:
        rate = work / best[name]
        print(f"| {name} | {rate:,.0f} | {rate / base:.2f} |")


if __name__ == "__main__":
    main()
