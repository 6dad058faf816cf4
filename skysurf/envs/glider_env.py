"""GliderEnv: one glider of a skysurf mission as a Gymnasium environment.

The glider (the scenario's first) flies on the actions; any others fly their own pilots.
Observations are its brain's view (:mod:`skysurf.envs.observe`), rewards the weighted terms
of :mod:`skysurf.envs.rewards`. An episode is terminated when the glider's mission ends (its
battery reserve, a diverged FDM, an injected loss) and truncated when the scenario's time is
flown. ``reset(seed=s)`` flies the world of scenario seed ``s`` (thermals, targets and every
glider's streams keyed from it as in ``skysurf run``); a reset without a seed flies the
scenario's own seed the first time, then seeds drawn from the env's generator.
"""

from __future__ import annotations

from dataclasses import replace

import gymnasium as gym

from skysurf.envs.actions import option_space, setpoints_space
from skysurf.envs.config import ActionLevel, EnvConfig
from skysurf.envs.observe import observation_space
from skysurf.envs.view import MissionView, next_seed

__all__ = ["GliderEnv"]


class GliderEnv(gym.Env):
    """One glider flying a scenario (Gymnasium ``Env``)."""

    metadata = {"render_modes": []}  # noqa: RUF012 (gymnasium's class attribute)

    def __init__(self, config: EnvConfig | None = None, **overrides):
        self.config = cfg = replace(config or EnvConfig(), **overrides)
        self.view = MissionView(cfg)
        self.observation_space = observation_space(cfg.padding)
        self.action_space = (
            setpoints_space() if cfg.action is ActionLevel.SETPOINTS else option_space()
        )
        self._episodes = 0

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            episode_seed = seed
        elif self._episodes == 0:
            episode_seed = self.view.base.seed
        else:
            episode_seed = next_seed(self.np_random)
        self._episodes += 1
        self.view.reset(episode_seed)
        return self.view.observe(0), self.view.info(0)

    def step(self, action):
        view = self.view
        if self.view.mission is None:
            raise RuntimeError("reset() the environment before step()")
        view.act(0, action)
        view.advance()
        return view.outcome(0)

    @property
    def mission(self):
        """The episode's mission (for the experimenter: summaries, run folders; a policy
        reads only the observation)."""
        return self.view.mission
