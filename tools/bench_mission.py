"""Benchmark: a 4-glider, 1-hour mission against bare JSBSim stepping, in one run.

The mission is the bundled default (the paper's area, 4 gliders, 1 h, non-cooperative).
Bare JSBSim: fresh FDMs of the same airframe folder, as many gliders, stepped round-robin
in tight loops for the same number of glider-steps.

This VM's speed drifts by tens of percent within seconds, so separate trials do not give a
stable ratio. The two sides are therefore interleaved: after every simulated minute of the
mission, the bare FDMs are stepped for the glider-steps the mission just took. The mission
time is its wall time minus those bare chunks; the ratio compares the two sums.

    python tools/bench_mission.py [--gliders 4] [--hours 1] [--strategy NAME] [--chunk-s 60]

The strategy defaults to the scenario's (non-cooperative); proposed-rho0 is the heaviest brain
(shared maps, the manager, HwH among gliders on one area).
"""

from __future__ import annotations

import argparse
import time

from skysurf.config.loader import default_scenario, scenario_with
from skysurf.fdm.glider import Glider, InitialState
from skysurf.fdm.quiet import captured_native_output
from skysurf.sim.mission import Mission


class Bare:
    """Plain FDMs of the same airframe, stepped in tight round-robin loops."""

    def __init__(self, n_gliders: int):
        with captured_native_output():
            self.gliders = [Glider() for _ in range(n_gliders)]
        for g in self.gliders:
            g.reset(InitialState(alt_m=900.0, tas_mps=9.0))
        self.runs = [g.jsbsim.run for g in self.gliders]
        self.wall_s = 0.0
        self.steps = 0

    def step(self, glider_steps: int, k: int = 4) -> float:
        per = glider_steps // (len(self.runs) * k)
        t0 = time.perf_counter()
        for _ in range(per):
            for run in self.runs:
                for _ in range(k):
                    run()
        dt = time.perf_counter() - t0
        self.wall_s += dt
        self.steps += per * k * len(self.runs)
        return dt


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gliders", type=int, default=4)
    ap.add_argument("--hours", type=float, default=1.0)
    ap.add_argument("--strategy", default=None, help="strategy (default: the scenario's)")
    ap.add_argument("--chunk-s", type=float, default=60.0, help="simulated seconds per pair")
    args = ap.parse_args()
    sc = scenario_with(default_scenario(), gliders=args.gliders, duration_h=args.hours)
    if args.strategy:
        sc = scenario_with(sc, strategy=args.strategy)
    mission = Mission(sc, None)  # flies the polar once (not timed)
    bare = Bare(args.gliders)
    state = {"last_t": 0.0, "last_steps": 0, "inside_s": 0.0}

    def interleave(t_s: float) -> None:
        if t_s - state["last_t"] >= args.chunk_s:
            steps = mission.loop.fdm_steps - state["last_steps"]
            state["inside_s"] += bare.step(steps)
            state["last_t"], state["last_steps"] = t_s, mission.loop.fdm_steps

    t0 = time.perf_counter()
    result = mission.run(interleave)
    total = time.perf_counter() - t0
    mission_s = total - state["inside_s"]
    steps = result.summary.fdm_steps
    # scale the bare time to the mission's exact step count (the last partial chunk)
    bare_s = bare.wall_s * steps / max(bare.steps, 1)
    print(
        f"mission: {args.gliders} gliders, {args.hours:g} h, {sc.strategy}, {steps} glider-steps, "
        f"status {result.summary.status}"
    )
    print(f"mission wall      : {mission_s:7.2f} s  ({steps / mission_s:8.0f} glider-steps/s)")
    print(
        f"bare JSBSim       : {bare_s:7.2f} s  ({steps / bare_s:8.0f} glider-steps/s, "
        f"interleaved every {args.chunk_s:g} simulated s)"
    )
    print(f"ratio mission/bare: {mission_s / bare_s:.3f}")


if __name__ == "__main__":
    main()
