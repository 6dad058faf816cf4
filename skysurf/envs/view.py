"""The environments' view of one mission: the same simulation as ``skysurf run``
(:class:`skysurf.sim.mission.Mission`, built from the scenario by :mod:`skysurf.sim.build`),
stepped at the guidance rate, with the gliders' commands or options handed in from outside
and each glider's brain view, reward and end read out.

Both environments are thin shells over :class:`MissionView`: GliderEnv drives one glider of
it, FlockEnv all of them.
"""

from __future__ import annotations

import numpy as np

from skysurf.envs.actions import option_callback, to_command
from skysurf.envs.config import ActionLevel
from skysurf.envs.episodes import base_scenario, episode_scenario
from skysurf.envs.inbox import Inbox
from skysurf.envs.observe import Observer
from skysurf.envs.rewards import RewardTracker
from skysurf.sensors.sensed import StateSensor
from skysurf.sim.mission import Mission

__all__ = ["MissionView", "next_seed"]

SEED_BOUND = 2**31 - 1


def next_seed(np_random: np.random.Generator) -> int:
    """An episode's scenario seed for a reset without one, from the env's own generator
    (gymnasium seeds it from a SeedSequence at the first seeded reset)."""
    return int(np_random.integers(SEED_BOUND))


class MissionView:
    """One episode's mission, driven a step at a time."""

    def __init__(self, cfg):
        self.cfg = cfg
        self.base, self.path = base_scenario(cfg)
        self.mission: Mission | None = None
        self.seed = self.base.seed
        self.n_gliders = episode_scenario(self.base, self.path, cfg, self.seed).gliders.count

    # ---- an episode ----------------------------------------------------------------------
    def reset(self, seed: int) -> None:
        """Build the episode's mission (the world keyed by ``seed`` as in ``skysurf run``)."""
        self.seed = int(seed)
        sc = episode_scenario(self.base, self.path, self.cfg, self.seed)
        self.mission = m = Mission(sc, self.path)
        self.inboxes = [Inbox() for _ in m.runs]
        self.observers = [Observer(self.cfg.padding) for _ in m.runs]
        for run, inbox in zip(m.runs, self.inboxes, strict=True):
            inbox.fit(run.pilot)
            if self.cfg.sensors is not None:
                run.sensor = StateSensor(self.cfg.sensors(run.index))
        so = sc.soaring
        self.rewards = [
            RewardTracker(self.cfg.rewards, so.reserve_frac, so.lambda_penalty, m.mass_kg)
            for _ in m.runs
        ]
        for run, tracker in zip(m.runs, self.rewards, strict=True):
            tracker.start(run, 0.0)

    @property
    def steps_per_decision(self) -> int:
        return self.mission.rates.guidance_ticks_per_decision

    def act(self, index: int, action) -> None:
        """Glider ``index``'s action for the next step."""
        if self.cfg.action is ActionLevel.SETPOINTS:
            self.mission.set_command(index, to_command(action))
        else:
            self.inboxes[index].option = option_callback(action)

    def advance(self) -> None:
        """Fly one step: ``guidance_ticks_per_step`` guidance ticks, or at the options level
        to the next decision tick."""
        m = self.mission
        for inbox in self.inboxes:
            inbox.clear()
        if self.cfg.action is ActionLevel.OPTIONS:
            while not m.done and not m.step_guidance():
                pass
            return
        for _ in range(self.cfg.guidance_ticks_per_step):
            if m.done:
                break
            m.step_guidance()

    @property
    def t_s(self) -> float:
        return self.mission.guidance_t_s

    # ---- what a glider gets --------------------------------------------------------------
    def live(self, index: int) -> bool:
        return self.mission.runs[index].status == "ok"

    def observe(self, index: int, truth=None) -> dict:
        """Glider ``index``'s observation now (``truth``: its FDM's state, if already read)."""
        m, run = self.mission, self.mission.runs[index]
        sensed = run.sensor.sense(truth if truth is not None else run.glider.state())
        inbox = self.inboxes[index]
        if inbox.camera is not None:  # the camera frame's own footprint
            radius = inbox.camera.radius_m
        else:
            radius = m.camera.radius_m(sensed.alt_m - m.origin.alt_m)
        return self.observers[index].observe(run.pilot, sensed, inbox, radius)

    def reward(self, index: int, truth=None) -> float:
        tracker, run = self.rewards[index], self.mission.runs[index]
        return tracker.reward(tracker.terms(run, self.t_s, truth))

    def outcome(self, index: int) -> tuple:
        """(observation, reward, terminated, truncated, info) of glider ``index`` after a
        step, its FDM's state read once."""
        truth = self.mission.runs[index].glider.state()
        obs, reward = self.observe(index, truth), self.reward(index, truth)
        return (obs, reward, *self.ended(index), self.info(index))

    def ended(self, index: int) -> tuple[bool, bool]:
        """(terminated, truncated): its mission ended (battery reserve, divergence, loss), or
        the scenario's time ran out while it flew."""
        terminated = not self.live(index)
        truncated = not terminated and self.mission.out_of_time
        return terminated, truncated

    def info(self, index: int) -> dict:
        """What an info dict holds: the time, whether a decision tick ran, the episode seed."""
        return {
            "t_s": self.t_s,
            "decided": self.inboxes[index].decided,
            "seed": self.seed,
        }

    def summary(self):
        """The mission's summary, as ``skysurf run`` prints it (the mission is finished)."""
        return self.mission.finish().summary
