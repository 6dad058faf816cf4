"""Benchmark: the cost per glider-step as the fleet grows at constant glider density.

Each fleet size flies scenarios/large.toml's set-up (the paper's thermal and target
densities) over a square region that grows with the fleet, so that every fleet has
large.toml's 48 gliders per 400 km2. Each size runs in a fresh process, which reports:

- the mission loop's wall time per glider-step (building the mission is not timed);
- bare JSBSim stepping of as many gliders for the same glider-steps, interleaved with the
  mission after every simulated minute (tools/bench_mission.py's method), and the ratio of the
  two: the machine's speed drifts between processes, the ratio much less;
- the process's peak resident memory, and per glider.

The table's last columns compare each size with the smallest one.

    python tools/bench_scale.py [--sizes 6,12,24,48] [--hours 0.05] [--strategy NAME]
"""

from __future__ import annotations

import argparse
import json
import math
import resource
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
KM2_PER_GLIDER = 400.0 / 48.0  # large.toml's density


def one(n: int, hours: float, strategy: str | None) -> dict:
    """Fly one fleet size in this process and return its figures."""
    sys.path.insert(0, str(REPO / "tools"))
    from bench_mission import Bare

    from skysurf.config.loader import load_scenario, parse_scenario, scenario_with
    from skysurf.sim.mission import Mission

    base = load_scenario(REPO / "scenarios" / "large.toml")
    side_m = math.sqrt(n * KM2_PER_GLIDER) * 1000.0
    data = base.model_dump(mode="json", exclude_none=True)
    data["region"]["polygon_m"] = [[0.0, 0.0], [side_m, 0.0], [side_m, side_m], [0.0, side_m]]
    sc = scenario_with(parse_scenario(data, "bench_scale"), gliders=n, duration_h=hours)
    if strategy:
        sc = scenario_with(sc, strategy=strategy)
    mission = Mission(sc, REPO / "scenarios" / "large.toml")
    bare = Bare(n, sc.rates.fdm_hz)
    state = {"last_t": 0.0, "last_steps": 0, "inside_s": 0.0}

    def interleave(t_s: float) -> None:
        if t_s - state["last_t"] >= 60.0:
            steps = mission.loop.fdm_steps - state["last_steps"]
            state["inside_s"] += bare.step(steps)
            state["last_t"], state["last_steps"] = t_s, mission.loop.fdm_steps

    t0 = time.perf_counter()
    result = mission.run(interleave)
    loop_s = time.perf_counter() - t0 - state["inside_s"]
    steps = result.summary.fdm_steps
    bare_s = bare.wall_s * steps / max(bare.steps, 1)
    return {
        "n": n,
        "side_km": side_m / 1000.0,
        "strategy": sc.strategy,
        "status": result.summary.status,
        "steps": steps,
        "loop_us": 1e6 * loop_s / steps,
        "bare_us": 1e6 * bare_s / steps,
        "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="6,12,24,48")
    ap.add_argument("--hours", type=float, default=0.05)
    ap.add_argument("--strategy", default=None)
    ap.add_argument("--one", type=int, default=None, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.one is not None:
        print(json.dumps(one(args.one, args.hours, args.strategy)))
        return
    rows = []
    for n in (int(x) for x in args.sizes.split(",")):
        cmd = [sys.executable, __file__, "--one", str(n), "--hours", str(args.hours)]
        if args.strategy:
            cmd += ["--strategy", args.strategy]
        out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
        rows.append(json.loads(out.strip().splitlines()[-1]))
    r0 = rows[0]
    print(
        f"{rows[0]['strategy']}, {args.hours:g} h, {KM2_PER_GLIDER:.2f} km2 per glider "
        f"(large.toml's density)"
    )
    print(
        "| gliders | region | loop us/glider-step | bare us/glider-step | loop/bare "
        f"| loop vs {r0['n']} | loop/bare vs {r0['n']} | peak MB | MB per glider |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        ratio = r["loop_us"] / r["bare_us"]
        ratio0 = r0["loop_us"] / r0["bare_us"]
        print(
            f"| {r['n']} | {r['side_km']:.1f} km square | {r['loop_us']:.1f} | {r['bare_us']:.1f} "
            f"| {ratio:.2f} | {r['loop_us'] / r0['loop_us']:.2f}x | {ratio / ratio0:.2f}x "
            f"| {r['peak_mb']:.0f} | {r['peak_mb'] / r['n']:.1f} |"
        )


if __name__ == "__main__":
    main()
