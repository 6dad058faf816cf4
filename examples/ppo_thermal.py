"""PPO learns to climb in a thermal: stable-baselines3 on skysurf/Thermal-v0 (CPU).

One glider enters a mature thermal drawn from the episode's seed (radius 70-110 m, core
2-4 m/s, the glider 30-90 m from the core), for 90 s. The policy sets the bank at 2 Hz (the
airspeed is held at the airframe's circling speed); the reward is the altitude gained. It
sees only its brain's view: a short history of netto, the total energy's second derivative,
bank, climb and airspeed, and its last action.

Training episodes fly seeds from 1 000 000 on; the held-out thermals are seeds 1 to N, never
trained on. The script trains within a CPU budget, evaluates on held-out seeds as it goes
(the learning curve), then compares the trained policy's mean climb rate with the paper's
centring law, random banks and a straight glide, on the same held-out thermals.

    python examples/ppo_thermal.py [--budget-min 25] [--eval-every 10000] [--held-out 20]
                                   [--out runs/ppo_thermal] [--seed 0]
"""

from __future__ import annotations

import argparse
import json
import math
import time
from collections import deque
from itertools import count
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback

import skysurf.envs  # noqa: F401 (registers skysurf/Thermal-v0)
from skysurf.fdm.airframe import bundled_aircraft_dir
from skysurf.guidance.centring import CentringLaw, circling_radius_m
from skysurf.sim.build import polar_model

BANK_MAX_RAD = math.radians(45.0)  # the airframe's autopilot limit
HISTORY = 4  # observations stacked
TRAIN_SEEDS = 1_000_000


def circling_speed_mps() -> float:
    polar = polar_model(bundled_aircraft_dir() / "phoenix2400")
    return polar.circling_speed_mps(math.radians(30.0))


class BankOnly(gym.Wrapper):
    """Thermal-v0 with a bank action in [-1, 1] and a small feature vector of the brain's
    view with its recent history; seedless resets fly the next seed of ``seeds``."""

    def __init__(self, env, airspeed_mps: float, seeds=None):
        super().__init__(env)
        self.airspeed_mps = airspeed_mps
        self.seeds = seeds
        self.action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (6 * HISTORY,), np.float32)
        self._hist: deque = deque(maxlen=HISTORY)
        self._last = 0.0

    def _features(self, obs) -> np.ndarray:
        own, energy = obs["own"], obs["energy"]
        roll, vu, tas = own[8], own[7], own[4]
        f = [energy[0] / 3.0, energy[1] * 10.0, roll / BANK_MAX_RAD, vu / 3.0]
        f += [(tas - self.airspeed_mps) / 3.0, self._last]
        self._hist.append(np.asarray(f, np.float32))
        while len(self._hist) < HISTORY:
            self._hist.append(self._hist[-1])
        return np.concatenate(list(self._hist))

    def reset(self, *, seed=None, options=None):
        if seed is None and self.seeds is not None:
            seed = next(self.seeds)
        obs, info = self.env.reset(seed=seed, options=options)
        self._hist.clear()
        self._last = 0.0
        return self._features(obs), info

    def step(self, action):
        a = float(np.clip(np.asarray(action).reshape(-1)[0], -1.0, 1.0))
        self._last = a
        sp = {"mode": 0, "lateral": 0, "bank_rad": [a * BANK_MAX_RAD], "heading_rad": [0.0]}
        obs, r, term, trunc, info = self.env.step({**sp, "airspeed_mps": [self.airspeed_mps]})
        info["brain"] = obs
        return self._features(obs), r, term, trunc, info


def make_env(airspeed_mps: float, seeds=None) -> BankOnly:
    return BankOnly(gym.make("skysurf/Thermal-v0"), airspeed_mps, seeds)


def centring_bank(obs, airspeed_mps: float) -> float:
    """The paper's centring law (the pilot's exploit state): bank for the circling radius
    of a 75 m core, corrected by the total energy's second derivative, turning left."""
    law = CentringLaw()
    radius = circling_radius_m(75.0, airspeed_mps, law.bank_max_rad)
    return law.bank_rad(float(obs["own"][4]), radius, float(obs["energy"][1]), 1)


def evaluate(env: BankOnly, act, seeds) -> float:
    """Mean climb rate (m/s) over the thermals of these seeds; ``act(features, brain_obs)``
    returns the action in [-1, 1]."""
    rates = []
    for seed in seeds:
        feats, _ = env.reset(seed=seed)
        brain = env.unwrapped.view.observe(0)
        gained, t_s, done = 0.0, 0.0, False
        while not done:
            feats, r, term, trunc, info = env.step(act(feats, brain))
            brain, gained, t_s = info["brain"], gained + r, info["t_s"]
            done = term or trunc
        rates.append(gained / t_s)
    return float(np.mean(rates))


class Curve(BaseCallback):
    """Every ``every`` steps: the held-out climb rate; stops at the CPU budget."""

    def __init__(self, env, seeds, every: int, budget_s: float):
        super().__init__()
        self.env, self.seeds, self.every, self.budget_s = env, seeds, every, budget_s
        self.points: list[dict] = []
        self.cpu0 = time.process_time()
        self._next = 0

    def _point(self) -> None:
        model = self.model
        rate = evaluate(self.env, lambda f, _: model.predict(f, deterministic=True)[0], self.seeds)
        cpu = time.process_time() - self.cpu0
        self.points.append({"timesteps": self.num_timesteps, "cpu_s": cpu, "climb_mps": rate})
        print(f"{self.num_timesteps:8d} steps  {cpu / 60:5.1f} CPU min  held-out {rate:+.3f} m/s")

    def _on_step(self) -> bool:
        if self.num_timesteps >= self._next:
            self._point()
            self._next += self.every
        return time.process_time() - self.cpu0 < self.budget_s


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--budget-min", type=float, default=25.0, help="CPU minutes for training")
    ap.add_argument("--eval-every", type=int, default=10_000, help="steps between curve points")
    ap.add_argument("--curve-seeds", type=int, default=5, help="held-out seeds per curve point")
    ap.add_argument("--held-out", type=int, default=20, help="held-out seeds of the final table")
    ap.add_argument("--out", default="runs/ppo_thermal")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    torch.set_num_threads(1)
    v = circling_speed_mps()
    train = make_env(v, seeds=count(TRAIN_SEEDS + 10_000 * args.seed))
    probe = make_env(v)
    curve = Curve(probe, range(1, args.curve_seeds + 1), args.eval_every, 60 * args.budget_min)
    model = PPO(
        "MlpPolicy", train, n_steps=1024, batch_size=128, learning_rate=3e-4, gamma=0.99,
        seed=args.seed, verbose=0, device="cpu",
    )  # fmt: skip
    model.learn(total_timesteps=10_000_000, callback=curve)
    curve._point()
    held = range(1, args.held_out + 1)
    rng = np.random.default_rng(args.seed)
    table = {
        "ppo": evaluate(probe, lambda f, _: model.predict(f, deterministic=True)[0], held),
        "centring_law": evaluate(probe, lambda _, o: [centring_bank(o, v) / BANK_MAX_RAD], held),
        "random_bank": evaluate(probe, lambda *_: rng.uniform(-1.0, 1.0, 1), held),
        "straight": evaluate(probe, lambda *_: [0.0], held),
    }
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    model.save(out / "ppo_thermal")
    result = {"curve": curve.points, "held_out_seeds": args.held_out, "climb_mps": table}
    (out / "result.json").write_text(json.dumps(result, indent=2))
    print(f"trained {curve.num_timesteps} steps in {curve.points[-1]['cpu_s'] / 60:.1f} CPU min")
    print("| policy | mean climb on held-out thermals (m/s) |\n|---|---|")
    for name, rate in table.items():
        print(f"| {name} | {rate:+.3f} |")


if __name__ == "__main__":
    main()
