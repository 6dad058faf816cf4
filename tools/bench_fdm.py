"""Benchmark: 6 gliders through the Glider adapter and the thermal field vs bare JSBSim.

Both sides fly the same airframe folder, the same number of gliders and FDM steps, stepped
round-robin in the same pattern (each FDM `fdm_hz / wind_hz` steps per wind tick). The
adapter side also reads every glider's position, evaluates the paper-scenario thermal field
for all of them at `wind_hz`, writes each glider's wind and runs the envelope guard. The two
are measured alternately several times in one process; the best of each is reported.

    python tools/bench_fdm.py [--gliders 6] [--seconds 600] [--repeats 3]
"""

from __future__ import annotations

import argparse
import time

import jsbsim
import numpy as np

from skysurf.fdm.glider import Glider, InitialState
from skysurf.fdm.quiet import captured_native_output
from skysurf.interfaces.rates import Rates
from skysurf.sim.flight import FlightLoop
from skysurf.world.thermals import ThermalField, ThermalSpawnConfig, spawn_thermals


def start_states(n: int) -> list[InitialState]:
    return [
        InitialState(x_m=1000.0 + 800.0 * i, y_m=1000.0, alt_m=900.0, tas_mps=10.0)
        for i in range(n)
    ]


def bare_fdms(n: int, rates: Rates) -> list:
    """Plain FGFDMExec instances of the same airframe folder, same ICs and integrators."""
    gliders = [Glider(fdm_hz=rates.fdm_hz) for _ in range(n)]
    for g, s in zip(gliders, start_states(n), strict=True):
        g.reset(s)
    return [g.jsbsim for g in gliders]


def time_bare(fdms: list, ticks: int, k: int) -> float:
    runs = [f.run for f in fdms]
    t0 = time.perf_counter()
    for _ in range(ticks):
        for run in runs:
            for _ in range(k):
                run()
    return time.perf_counter() - t0


def time_adapter(n: int, rates: Rates, field: ThermalField, ticks: int) -> tuple[float, int]:
    gliders = [Glider(fdm_hz=rates.fdm_hz, name=f"g{i + 1}") for i in range(n)]
    for g, s in zip(gliders, start_states(n), strict=True):
        g.reset(s)
    loop = FlightLoop(gliders, field, rates)
    t0 = time.perf_counter()
    loop.advance(ticks)
    wall = time.perf_counter() - t0
    assert all(loop.active), loop.diverged
    return wall, loop.fdm_steps


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gliders", type=int, default=6)
    ap.add_argument("--seconds", type=float, default=600.0, help="simulated seconds per trial")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()

    rates = Rates()
    k = rates.fdm_steps_per_wind
    ticks = round(args.seconds * rates.wind_hz)
    thermals = spawn_thermals(ThermalSpawnConfig(), 6 * 3600.0, np.random.default_rng(1))
    field = ThermalField(thermals)
    steps = ticks * k * args.gliders

    bare, adapter = [], []
    for _ in range(args.repeats):
        with captured_native_output():
            fdms = bare_fdms(args.gliders, rates)
        bare.append(time_bare(fdms, ticks, k))
        wall, counted = time_adapter(args.gliders, rates, field, ticks)
        assert counted == steps
        adapter.append(wall)

    b, a = min(bare), min(adapter)
    print(
        f"jsbsim {jsbsim.__version__}, {args.gliders} gliders, {args.seconds:.0f} s simulated, "
        f"fdm {rates.fdm_hz} Hz, wind {rates.wind_hz} Hz, {len(thermals)} thermals in 6 h"
    )
    print(f"glider-steps per trial: {steps}")
    print(f"bare JSBSim     : {steps / b:10.0f} steps/s  ({b:.3f} s, best of {args.repeats})")
    print(f"adapter + field : {steps / a:10.0f} steps/s  ({a:.3f} s, best of {args.repeats})")
    print(f"ratio adapter/bare: {a / b:.3f}")
    real_time = args.seconds * 1.0 / a
    print(f"real-time factor for all {args.gliders} gliders (adapter): {real_time:.0f}x")


if __name__ == "__main__":
    main()
