"""The learning environments: the Gymnasium and PettingZoo API checks, determinism, and that
no observation or info carries the truth. They build JSBSim in this process: flight tier,
a minute of simulated time or less each."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test

import skysurf.envs
from skysurf.envs import FlockEnv, GliderEnv
from skysurf.envs.observe import observation_space
from tests.conftest import REPO

pytestmark = pytest.mark.flight


@pytest.mark.parametrize("env_id", skysurf.envs.ENV_IDS)
@pytest.mark.parametrize("action", ["setpoints", "options"])
def test_check_env_passes_on_every_registered_id(env_id, action):
    env = gym.make(env_id, action=action)
    check_env(env.unwrapped, skip_render_check=True)


@pytest.mark.parametrize("action", ["setpoints", "options"])
def test_flock_env_passes_the_parallel_api_test(action):
    env = FlockEnv(duration_s=30.0, action=action)
    assert env.possible_agents == ["glider-1", "glider-2"]
    parallel_api_test(env, num_cycles=60)


def _rollout(env, seed, n):
    env.action_space.seed(seed)
    obs, _ = env.reset(seed=seed)
    out, rewards = [obs], []
    for _ in range(n):
        obs, r, term, trunc, _ = env.step(env.action_space.sample())
        out.append(obs)
        rewards.append(r)
        if term or trunc:
            break
    return out, rewards


def _same(a, b) -> bool:
    return all(np.array_equal(np.asarray(a[k]), np.asarray(b[k])) for k in a)


def test_same_seed_and_actions_give_identical_observations_and_rewards():
    env = gym.make("skysurf/Mission-v0").unwrapped
    obs1, r1 = _rollout(env, 5, 40)
    obs2, r2 = _rollout(env, 5, 40)
    assert len(obs1) == len(obs2) == 41
    assert r1 == r2
    assert all(_same(a, b) for a, b in zip(obs1, obs2, strict=True))


def test_a_different_seed_changes_the_world():
    env = gym.make("skysurf/Mission-v0").unwrapped
    env.reset(seed=1)
    w1 = [(t.x_m, t.y_m, t.radius_m) for t in env.mission.thermals]
    env.reset(seed=2)
    w2 = [(t.x_m, t.y_m, t.radius_m) for t in env.mission.thermals]
    assert w1 and w2 and w1 != w2
    thermal = gym.make("skysurf/Thermal-v0").unwrapped
    o1, _ = thermal.reset(seed=1)
    o2, _ = thermal.reset(seed=2)
    assert not np.array_equal(o1["own"], o2["own"])  # another start near another thermal


def test_seedless_resets_follow_the_first_seed():
    env = FlockEnv(duration_s=5.0)
    env.reset(seed=7)
    seeds1 = [env.reset()[1]["glider-1"]["seed"] for _ in range(2)]
    env.reset(seed=7)
    seeds2 = [env.reset()[1]["glider-1"]["seed"] for _ in range(2)]
    assert seeds1 == seeds2 and len(set(seeds1)) == 2 and 7 not in seeds1


class _Bias:
    """A sensor model that offsets what the brain senses (position and altitude)."""

    def apply(self, sensed, truth):
        return sensed._replace(
            x_m=sensed.x_m + 37.0, y_m=sensed.y_m - 23.0, alt_m=sensed.alt_m + 11.0
        )


def _values(tree):
    if isinstance(tree, dict):
        for v in tree.values():
            yield from _values(v)
    else:
        yield from np.asarray(tree, dtype=float).reshape(-1)


def test_no_observation_or_info_carries_the_truth():
    env = GliderEnv(thermal_episode=True, guidance_ticks_per_step=5, sensors=lambda i: [_Bias()])
    space = observation_space(env.config.padding)
    assert set(space) == {
        "own",
        "energy",
        "state",
        "task",
        "lift_map",
        "traffic",
        "camera_radius_m",
        "camera_targets",
        "lift_messages",
        "mission_messages",
        "decided",
    }
    assert env.observation_space == space
    obs, info = env.reset(seed=11)
    m = env.mission
    th = m.thermals[0]
    truths = {th.x_m, th.y_m, th.radius_m, th.core_mps}
    circle = {"mode": 0, "lateral": 0, "bank_rad": [0.5], "heading_rad": [0.0]}
    for _ in range(60):
        s = m.runs[0].glider.state()  # the truth at the observation's instant
        assert obs["own"][1] == s.x_m + 37.0 and obs["own"][3] == s.alt_m + 11.0
        lift = m.field.updraft_at_mps(s.x_m, s.y_m, s.t_s, s.alt_m)
        seen = set(_values(obs)) | set(_values(info))
        hits = seen & (truths | {s.x_m, s.y_m, s.alt_m, lift})
        assert not hits, f"truth in the observation or info: {hits}"
        assert set(info) == {"t_s", "decided", "seed"}
        obs, _, term, trunc, info = env.step({**circle, "airspeed_mps": [14.0]})
        assert not (term or trunc)
    assert math.isclose(info["t_s"], 30.0)


def test_an_option_overrides_the_state_machine_at_the_next_decision():
    from skysurf.agent.states import CIRCLING, NAVIGATION
    from skysurf.envs.actions import OPTIONS
    from skysurf.envs.observe import SOAR_STATES

    env = GliderEnv(thermal_episode=True, action="options")
    obs, _ = env.reset(seed=4)
    for _ in range(60):  # Alg. 1 alone meets the thermal and circles
        if SOAR_STATES[obs["state"]] in CIRCLING:
            break
        obs, *_ = env.step(OPTIONS.index("none"))
    assert SOAR_STATES[obs["state"]] in CIRCLING
    obs, *_ = env.step(OPTIONS.index("leave"))
    assert SOAR_STATES[obs["state"]] in NAVIGATION
    reasons = [e.reason for e in env.mission.recorder.events if e.kind == "state"]
    assert reasons[-1] == "option leave"


def test_the_battery_reserve_terminates_and_the_scenario_end_truncates(tmp_path):
    text = (REPO / "scenarios" / "quick.toml").read_text()
    small = tmp_path / "small_battery.toml"
    small.write_text(text + "\n[aircraft]\nbattery_wh = 0.4\n")
    env = GliderEnv(scenario=small, gliders=1, guidance_ticks_per_step=10)
    env.reset(seed=1)
    climb = {"mode": 1, "lateral": 0, "bank_rad": [0.0], "heading_rad": [0.0]}
    for _ in range(300):
        _, _, term, trunc, info = env.step({**climb, "airspeed_mps": [12.0]})
        if term or trunc:
            break
    assert term and not trunc and info["t_s"] < 300.0
    assert env.mission.runs[0].status == "battery_reserve"
    short = GliderEnv(gliders=1, duration_s=3.0, guidance_ticks_per_step=10)
    short.reset(seed=1)
    glide = {"mode": 0, "lateral": 0, "bank_rad": [0.0], "heading_rad": [0.0]}
    outcomes = [short.step({**glide, "airspeed_mps": [12.0]})[2:4] for _ in range(3)]
    assert outcomes == [(False, False), (False, False), (False, True)]
