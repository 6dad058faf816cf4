"""PaperPolicy flies what `skysurf run` flies: the environment is a view of the same
simulation, and the policy's own brain, fed only observations, makes the pilot's choices.
RandomPolicy is the floor. Flight tier (JSBSim in this process)."""

from __future__ import annotations

import pytest

from skysurf.config.loader import load_scenario, scenario_with
from skysurf.envs import FlockEnv, GliderEnv
from skysurf.envs.policies import PaperPolicy, RandomPolicy
from skysurf.sim.mission import Mission
from tests.conftest import REPO

pytestmark = pytest.mark.flight

QUICK = REPO / "scenarios" / "quick.toml"


# 6 min of quick.toml, seed 3: the shortest flight found in which a thermal is detected and
# (flock) shared over the radio, so that the equality below is not vacuous
SEED, DURATION_S = 3, 360.0


def _flock_summary(seed: int = 1, **kw) -> dict:
    env = FlockEnv(scenario=QUICK, **kw)
    policy = PaperPolicy(env)
    obs, infos = env.reset(seed=seed)
    policy.reset(infos)
    while env.agents:
        obs, *_ = env.step(policy.act(obs))
    return env.mission.finish().summary.to_dict()


def test_paper_policy_in_flock_env_gives_the_summary_of_skysurf_run():
    got = _flock_summary(SEED, duration_s=DURATION_S)
    sc = scenario_with(load_scenario(QUICK), seed=SEED, duration_h=DURATION_S / 3600.0)
    want = Mission(sc, QUICK).run().summary.to_dict()
    assert got.pop("wall_s") > 0.0 and want.pop("wall_s") > 0.0
    assert want["strategy"] == "non-cooperative" and want["seed"] == SEED
    assert want["targets_detected_unique"] > 0 and want["updrafts_detected"] > 0
    assert got == want


def test_paper_policy_replays_the_radio_of_a_sharing_strategy():
    """The flock strategy shares lift over the radio on quick.toml: the policy's own brains
    receive it through the observation and still fly what `skysurf run` flies."""
    got = _flock_summary(SEED, strategy="flock", duration_s=DURATION_S)
    sc = scenario_with(
        load_scenario(QUICK), strategy="flock", seed=SEED, duration_h=DURATION_S / 3600.0
    )
    want = Mission(sc, QUICK).run().summary.to_dict()
    got.pop("wall_s"), want.pop("wall_s")
    assert want["constraints"]["lift_messages_delivered"] > 0
    assert got == want


def test_paper_policy_drives_glider_env_like_its_pilot():
    env = GliderEnv(scenario=QUICK, gliders=1, duration_s=120.0)
    policy = PaperPolicy(env)
    obs, info = env.reset(seed=3)
    policy.reset(info)
    done = False
    while not done:
        obs, _, term, trunc, info = env.step(policy.act(obs))
        done = term or trunc
    got = env.mission.finish().summary.to_dict()
    sc = scenario_with(load_scenario(QUICK), gliders=1, duration_h=120.0 / 3600.0, seed=3)
    want = Mission(sc, QUICK).run().summary.to_dict()
    got.pop("wall_s"), want.pop("wall_s")
    assert got == want


def test_paper_policy_refuses_a_managed_strategy():
    env = FlockEnv(scenario=QUICK, strategy="proposed-rho1", duration_s=5.0)
    policy = PaperPolicy(env)
    _, infos = env.reset(seed=1)
    with pytest.raises(ValueError, match="global manager"):
        policy.reset(infos)


def test_random_policy_flies_the_flock_and_changes_the_flight():
    env = FlockEnv(scenario=QUICK, duration_s=20.0)
    policy = RandomPolicy(env, seed=3)
    obs, infos = env.reset(seed=1)
    policy.reset(infos)
    rewards = 0.0
    while env.agents:
        actions = policy.act(obs)
        assert all(env.action_space(a).contains(x) for a, x in actions.items())
        obs, r, *_ = env.step(actions)
        rewards += sum(r.values())
    random = env.mission.finish().summary.to_dict()
    paper = _flock_summary(duration_s=20.0)
    assert random["F3"] != paper["F3"] or random["gliders"] != paper["gliders"]
