"""FlockEnv: every glider of a skysurf mission as an agent of a PettingZoo ParallelEnv.

The same simulation, action levels, observations and rewards as GliderEnv, one agent per
glider (``glider-1`` ...). Radio messages are inside each observation (the traffic heard,
the lift features and mission messages received). An agent whose mission ends is terminated
and removed from ``agents``; when the scenario's time is flown every agent left is truncated.
"""

from __future__ import annotations

import functools
from dataclasses import replace

import numpy as np
from pettingzoo import ParallelEnv

from skysurf.envs.actions import option_space, setpoints_space
from skysurf.envs.config import ActionLevel, EnvConfig
from skysurf.envs.observe import observation_space
from skysurf.envs.view import MissionView, next_seed

__all__ = ["FlockEnv"]


class FlockEnv(ParallelEnv):
    """A fleet of gliders flying a scenario (PettingZoo ``ParallelEnv``)."""

    metadata = {"name": "skysurf_flock_v0", "render_modes": []}  # noqa: RUF012

    def __init__(self, config: EnvConfig | None = None, **overrides):
        self.config = cfg = replace(config or EnvConfig(), **overrides)
        self.view = MissionView(cfg)
        self.possible_agents = [f"glider-{i + 1}" for i in range(self.view.n_gliders)]
        self.agents: list[str] = []
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        self._rng: np.random.Generator | None = None
        self._episodes = 0
        self.render_mode = None

    @functools.cache  # noqa: B019 (one space object per agent, as PettingZoo asks)
    def observation_space(self, agent: str):
        return observation_space(self.config.padding)

    @functools.cache  # noqa: B019
    def action_space(self, agent: str):
        return setpoints_space() if self.config.action is ActionLevel.SETPOINTS else option_space()

    def reset(self, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            self._rng = np.random.default_rng(np.random.SeedSequence(seed))
            episode_seed = seed
        elif self._episodes == 0:
            episode_seed = self.view.base.seed
        else:
            if self._rng is None:
                self._rng = np.random.default_rng()
            episode_seed = next_seed(self._rng)
        self._episodes += 1
        self.view.reset(episode_seed)
        self.agents = list(self.possible_agents)
        idx = self._index
        obs = {a: self.view.observe(idx[a]) for a in self.agents}
        return obs, {a: self.view.info(idx[a]) for a in self.agents}

    def step(self, actions: dict):
        view, idx = self.view, self._index
        for a in self.agents:
            if a in actions:
                view.act(idx[a], actions[a])
        view.advance()
        obs, rewards, terms, truncs, infos = {}, {}, {}, {}, {}
        for a in self.agents:
            i = idx[a]
            obs[a], rewards[a], terms[a], truncs[a], infos[a] = view.outcome(i)
        self.agents = [a for a in self.agents if not (terms[a] or truncs[a])]
        return obs, rewards, terms, truncs, infos

    @property
    def mission(self):
        """The episode's mission (for the experimenter; a policy reads only observations)."""
        return self.view.mission
