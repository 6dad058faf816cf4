"""Benchmark: a 4-glider, 1-hour mission against bare JSBSim stepping, in one run.

The mission is the bundled default (the paper's area, 4 gliders, 1 h, non-cooperative).
Bare JSBSim: fresh FDMs of the same airframe folder at the scenario's `fdm_hz` (the same
systems, the same execution rates), as many gliders, stepped round-robin in tight loops for
the same number of glider-steps. The floor: the same, with the airframe's `ap_*` systems
removed from a copy of its model (aerodynamics, motor and battery only).

This VM's speed drifts by tens of percent within seconds, so separate trials do not give a
stable ratio. The two sides are therefore interleaved: after every simulated minute of the
mission, the bare FDMs are stepped for the glider-steps the mission just took. The mission
time is its wall time minus those bare chunks; the ratio compares the two sums.

The whole process (`skysurf run` in a subprocess: imports, building, the polar from its
cache, the flight, the run folder) is timed between two halves of bare stepping of its
glider-steps, so that a drift of the machine's speed falls on both sides alike.

    python tools/bench_mission.py [--gliders 4] [--hours 1] [--strategy NAME] [--chunk-s 60]
        [--scenario FILE] [--battery-wh WH] [--no-process]

The strategy defaults to the scenario's (non-cooperative); proposed-rho0 is the heaviest brain
(shared maps, the manager, HwH among gliders on one area).
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import jsbsim

from skysurf.config.loader import default_scenario, dump_scenario, load_scenario, scenario_with
from skysurf.fdm.airframe import resolve_airframe
from skysurf.fdm.glider import INTEGRATORS, Glider, InitialState
from skysurf.fdm.quiet import captured_native_output
from skysurf.sim.mission import Mission
from skysurf.units import FT_PER_M


def floor_fdm(folder: Path, fdm_hz: int):
    """A bare FGFDMExec of `folder`'s model at `fdm_hz`, started like a glider (900 m, 9 m/s)."""
    af = resolve_airframe(folder)
    with captured_native_output():
        f = jsbsim.FGFDMExec(str(af.folder.parent))
        f.set_debug_level(0)
        f.set_dt(1.0 / fdm_hz)
        f.load_model_with_paths(
            af.name, str(af.folder.parent), str(af.engines_dir), str(af.systems_dir), True
        )
        for path, code in INTEGRATORS.items():
            f[path] = code
        f["ic/h-sl-ft"] = 900.0 * FT_PER_M
        f["ic/vt-fps"] = 9.0 * FT_PER_M
        f.run_ic()
    return f


def stripped_copy(folder: Path, into: Path) -> Path:
    """A copy of the airframe folder whose model loads none of its `ap_*` systems."""
    dst = into / folder.name
    shutil.copytree(folder, dst)
    xml = dst / f"{folder.name}.xml"
    xml.write_text(re.sub(r'\s*<system file="ap_[a-z_]+"/>', "", xml.read_text()))
    return dst


class Bare:
    """Plain FDMs of the same airframe, stepped in tight round-robin loops."""

    def __init__(self, n_gliders: int, fdm_hz: int = 120, folder: Path | None = None):
        if folder is None:
            with captured_native_output():
                self.gliders = [Glider(fdm_hz=fdm_hz) for _ in range(n_gliders)]
            for g in self.gliders:
                g.reset(InitialState(alt_m=900.0, tas_mps=9.0))
            self.runs = [g.jsbsim.run for g in self.gliders]
        else:
            self.fdms = [floor_fdm(folder, fdm_hz) for _ in range(n_gliders)]
            self.runs = [f.run for f in self.fdms]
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


def _scenario(args):
    sc = load_scenario(args.scenario) if args.scenario else default_scenario()
    sc = scenario_with(sc, gliders=args.gliders, duration_h=args.hours)
    if args.strategy:
        sc = scenario_with(sc, strategy=args.strategy)
    if args.battery_wh:
        sc = sc.model_copy(
            update={"aircraft": sc.aircraft.model_copy(update={"battery_wh": args.battery_wh})}
        )
    return sc


def whole_process(sc, bare: Bare, steps: int) -> tuple[float, float]:
    """(wall of `skysurf run` of `sc` in a subprocess, bare stepping of `steps` around it)."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "scenario.toml"
        path.write_text(dump_scenario(sc))
        half = bare.step(steps // 2)
        t0 = time.perf_counter()
        subprocess.run(
            [sys.executable, "-m", "skysurf", "run", str(path), "--out", f"{tmp}/run", "--quiet"],
            check=True,
            stdout=subprocess.DEVNULL,
        )
        wall = time.perf_counter() - t0
        half += bare.step(steps - steps // 2)
    return wall, half


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default=None, help="scenario file (default: the default)")
    ap.add_argument("--gliders", type=int, default=4)
    ap.add_argument("--hours", type=float, default=1.0)
    ap.add_argument("--strategy", default=None, help="strategy (default: the scenario's)")
    ap.add_argument("--battery-wh", type=float, default=None, help="a larger battery")
    ap.add_argument("--chunk-s", type=float, default=60.0, help="simulated seconds per pair")
    ap.add_argument("--no-process", action="store_true", help="skip the whole-process timing")
    args = ap.parse_args()
    sc = _scenario(args)
    mission = Mission(sc, None)  # the polar (from its cache) and the build: not timed
    hz = sc.rates.fdm_hz
    bare = Bare(args.gliders, hz)
    tmp = tempfile.TemporaryDirectory()
    floor = Bare(args.gliders, hz, stripped_copy(mission.aircraft_dir, Path(tmp.name)))
    state = {"last_t": 0.0, "last_steps": 0, "inside_s": 0.0}

    def interleave(t_s: float) -> None:
        if t_s - state["last_t"] >= args.chunk_s:
            steps = mission.loop.fdm_steps - state["last_steps"]
            state["inside_s"] += bare.step(steps) + floor.step(steps)
            state["last_t"], state["last_steps"] = t_s, mission.loop.fdm_steps

    t0 = time.perf_counter()
    result = mission.run(interleave)
    total = time.perf_counter() - t0
    mission_s = total - state["inside_s"]
    steps = result.summary.fdm_steps
    # scale the bare time to the mission's exact step count (the last partial chunk)
    bare_s = bare.wall_s * steps / max(bare.steps, 1)
    floor_s = floor.wall_s * steps / max(floor.steps, 1)
    print(
        f"mission: {args.gliders} gliders, {args.hours:g} h, {sc.strategy}, {steps} glider-steps, "
        f"fdm {hz} Hz, status {result.summary.status}, airborne "
        + ", ".join(f"{g.airborne_s / 3600.0:.2f}" for g in result.summary.gliders)
        + " h"
    )
    print(f"mission loop       : {mission_s:7.2f} s  ({steps / mission_s:8.0f} glider-steps/s)")
    print(
        f"bare JSBSim        : {bare_s:7.2f} s  ({steps / bare_s:8.0f} glider-steps/s, "
        f"interleaved every {args.chunk_s:g} simulated s)"
    )
    print(f"floor (no ap_*)    : {floor_s:7.2f} s  ({steps / floor_s:8.0f} glider-steps/s)")
    print(f"ratio loop/bare    : {mission_s / bare_s:.3f}")
    print(f"ratio loop/floor   : {mission_s / floor_s:.3f}")
    print(f"ratio bare/floor   : {bare_s / floor_s:.3f}  (the XML autopilot's share)")
    if not args.no_process:
        whole_s, around_s = whole_process(sc, bare, steps)
        print(f"whole process      : {whole_s:7.2f} s  (bare around it: {around_s:.2f} s)")
        print(f"ratio process/bare : {whole_s / around_s:.3f}")
    tmp.cleanup()


if __name__ == "__main__":
    main()
