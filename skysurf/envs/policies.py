"""Policies for the environments: the paper's state machine (Alg. 1) as the baseline, and
random actions as the floor.

:class:`PaperPolicy` holds a pilot brain of its own per glider, built from the scenario as
the simulation builds each pilot (:func:`skysurf.envs.brains.own_pilot`). It reads only the
observation, and acts only through the ``setpoints`` action: at every step it hands its
brain the sensed state (guidance), and after a decision tick the camera frame, the traffic
heard and the radio messages received (the decision and the radio), in the order the
simulation hands them to a glider's pilot. Stepped at the guidance rate
(``guidance_ticks_per_step = 1``) it flies what ``skysurf run`` flies, bit for bit. Its
brain has no manager: strategies that the global manager coordinates, and the oracle, which
is handed the truth, are refused.
"""

from __future__ import annotations

from skysurf.cooperation.strategies import STRATEGIES, LiftSource, MessageKind
from skysurf.envs import brains
from skysurf.envs.actions import command_action
from skysurf.envs.config import ActionLevel
from skysurf.envs.episodes import episode_scenario

__all__ = ["PaperBrain", "PaperPolicy", "RandomPolicy"]


class PaperBrain:
    """One glider's Alg. 1 on its observations."""

    def __init__(self, pilot):
        self.pilot = pilot
        self.shares = pilot.strategy.shares

    def act(self, obs) -> dict:
        p = self.pilot
        s = brains.sensed(obs)
        cmd = p.guidance(s)  # the step's last guidance tick comes before its decision tick
        if obs["decided"]:
            p.decide(s, brains.camera(obs, s))
            p.receive_traffic(brains.traffic(obs))
            if MessageKind.LIFT in self.shares:
                p.take_outbox()
            if self.shares & {MessageKind.TARGET, MessageKind.FOOTPRINT}:
                p.take_mission_outbox()
            for message, t_s, sender in brains.lift_messages(obs):
                p.receive_lift(message, t_s, sender)
            for sender, items in brains.mission_messages(obs):
                p.receive_mission(items, sender)
        return command_action(cmd)


class PaperPolicy:
    """Alg. 1 driving a GliderEnv (its one glider) or a FlockEnv (every agent).

    Call :meth:`reset` with what the env's ``reset`` returned as info (the episode's seed is
    part of the briefing), then :meth:`act` with each observation (or the dict of them).
    """

    def __init__(self, env):
        cfg = env.config
        if cfg.action is not ActionLevel.SETPOINTS:
            raise ValueError("PaperPolicy acts at the setpoints level")
        self.env_config = cfg
        self.flock = hasattr(env, "possible_agents")
        self.agents = list(env.possible_agents) if self.flock else ["glider-1"]
        self._base = env.view.base, env.view.path  # the configured scenario file
        self.brains: dict[str, PaperBrain] = {}

    def reset(self, info) -> None:
        seed = (next(iter(info.values())) if self.flock else info)["seed"]
        base, path = self._base
        sc = episode_scenario(base, path, self.env_config, seed)
        strategy = STRATEGIES.get(sc.strategy)
        if strategy.coordinated or strategy.lift_source is LiftSource.TRUTH:
            raise ValueError(
                f"PaperPolicy: strategy {sc.strategy} needs the global manager or the truth,"
                " which a policy's own brain does not have"
            )
        self.brains = {
            a: PaperBrain(brains.own_pilot(sc, path, i)) for i, a in enumerate(self.agents)
        }

    def act(self, obs):
        if not self.flock:
            return self.brains["glider-1"].act(obs)
        return {a: self.brains[a].act(o) for a, o in obs.items()}


class RandomPolicy:
    """Uniformly random actions from the action space (seeded), the floor of any comparison."""

    def __init__(self, env, seed: int = 0):
        self.env = env
        self.flock = hasattr(env, "possible_agents")
        spaces = (
            {a: env.action_space(a) for a in env.possible_agents}
            if self.flock
            else {"": env.action_space}
        )
        for k, space in enumerate(spaces.values()):
            space.seed(seed + k)
        self.spaces = spaces

    def reset(self, info=None) -> None:
        """Nothing to forget (for symmetry with PaperPolicy)."""

    def act(self, obs):
        if not self.flock:
            return self.spaces[""].sample()
        return {a: self.spaces[a].sample() for a in obs}
