"""Benchmark: FlockEnv driven by PaperPolicy against `skysurf run`'s mission and bare JSBSim,
for the same scenario and glider-steps, in one run.

For each fleet size the bundled quick scenario (its strategy, seed 1) is flown three ways,
interleaved every simulated minute (this VM's speed drifts by tens of percent within
seconds, so separate trials do not give a stable ratio):

- the env: FlockEnv at the guidance rate (one env step = one guidance tick, as PaperPolicy
  needs to fly the pilot's commands exactly), each agent's action from PaperPolicy;
- the mission of `skysurf run` (Mission.step, the same flight; the run folder is not
  written, on either side);
- bare JSBSim: fresh FDMs of the airframe stepped in tight loops for the glider-steps the
  mission took (as tools/bench_mission.py does).

It prints the env's steps per second, the ratios env/run and env/bare, and where the env's
time goes: the mission's flight inside env.step, the observation, reward and info glue, and
the policy (its own brain's guidance and decisions, and decoding the observation). The two
flights are checked to end with the same summary.

    python tools/bench_envs.py [--gliders 1,6] [--minutes 5]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from skysurf.config.loader import load_scenario, scenario_with  # noqa: E402
from skysurf.envs import FlockEnv  # noqa: E402
from skysurf.envs.policies import PaperPolicy  # noqa: E402
from skysurf.sim.mission import Mission  # noqa: E402
from tools.bench_mission import Bare  # noqa: E402

QUICK = REPO / "scenarios" / "quick.toml"


class Timed:
    """Wall time spent inside one method of an object, summed."""

    def __init__(self, obj, name: str):
        self.s = 0.0
        inner = getattr(obj, name)

        def timed(*args, **kwargs):
            t0 = time.perf_counter()
            try:
                return inner(*args, **kwargs)
            finally:
                self.s += time.perf_counter() - t0

        setattr(obj, name, timed)


def bench(n_gliders: int, minutes: float) -> None:
    duration_s = 60.0 * minutes
    sc = scenario_with(
        load_scenario(QUICK), gliders=n_gliders, duration_h=duration_s / 3600, seed=1
    )
    env = FlockEnv(scenario=QUICK, gliders=n_gliders, duration_s=duration_s)
    policy = PaperPolicy(env)
    obs, infos = env.reset(seed=1)
    policy.reset(infos)
    flight = Timed(env.mission, "step_guidance")
    mission = Mission(sc, QUICK)
    mission.start()
    bare = Bare(n_gliders)
    per_min = round(60 * mission.rates.guidance_hz)
    env_s = policy_s = run_s = bare_s = 0.0
    env_steps = agent_steps = 0
    while env.agents or not mission.done:
        t0 = time.perf_counter()
        for _ in range(per_min):
            if not env.agents:
                break
            t = time.perf_counter()
            actions = policy.act(obs)
            policy_s += time.perf_counter() - t
            agent_steps += len(actions)
            obs, *_ = env.step(actions)
            env_steps += 1
        env_s += time.perf_counter() - t0
        steps0 = mission.loop.fdm_steps
        t0 = time.perf_counter()
        for _ in range(60 * mission.rates.decision_hz):
            if not mission.step():
                break
        run_s += time.perf_counter() - t0
        bare_s += bare.step(mission.loop.fdm_steps - steps0)
    bare_s *= mission.loop.fdm_steps / max(bare.steps, 1)  # to the exact step count
    got = env.mission.finish().summary.to_dict()
    want = mission.finish().summary.to_dict()
    got.pop("wall_s"), want.pop("wall_s")
    glue_s = env_s - policy_s - flight.s
    steps = mission.loop.fdm_steps
    print(
        f"{n_gliders} glider(s), {minutes:g} min, {sc.strategy}: {env_steps} env steps, "
        f"{agent_steps} agent-steps, {steps} glider-steps (FDM); same summary: {got == want}"
    )
    print(
        f"  env+PaperPolicy {env_s:6.2f} s  ({env_steps / env_s:7.0f} env steps/s, "
        f"{agent_steps / env_s:7.0f} agent-steps/s, {steps / env_s:8.0f} glider-steps/s)"
    )
    print(f"  skysurf run     {run_s:6.2f} s  ({steps / run_s:8.0f} glider-steps/s)")
    print(f"  bare JSBSim     {bare_s:6.2f} s  ({steps / bare_s:8.0f} glider-steps/s)")
    print(
        f"  ratio env/run {env_s / run_s:.3f}   env/bare {env_s / bare_s:.3f}   "
        f"run/bare {run_s / bare_s:.3f}"
    )
    print(
        f"  env time: flight {flight.s:.2f} s ({flight.s / env_s:.0%}), policy {policy_s:.2f} s "
        f"({policy_s / env_s:.0%}), observation/reward/info glue {glue_s:.2f} s "
        f"({glue_s / env_s:.0%}); per env step: {1e6 * (env_s - flight.s) / env_steps:.0f} us "
        "beyond the flight"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gliders", default="1,6", help="fleet sizes, comma-separated")
    ap.add_argument("--minutes", type=float, default=5.0, help="simulated minutes per fleet")
    args = ap.parse_args()
    for n in (int(x) for x in args.gliders.split(",")):
        bench(n, args.minutes)


if __name__ == "__main__":
    main()
