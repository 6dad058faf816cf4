"""What an environment flies and how it is driven: the scenario, the action level, the step,
the reward's weights and the observation's padding."""

from __future__ import annotations

import enum
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["ActionLevel", "EnvConfig", "Padding", "RewardWeights"]


class ActionLevel(enum.Enum):
    """What an action is: autopilot setpoints, or one of the state machine's options."""

    SETPOINTS = "setpoints"  # flight mode, lateral mode, bank, heading and airspeed setpoints
    OPTIONS = "options"  # exploit, leave, go to a mapped lift, resume coverage (or none)


@dataclass(frozen=True)
class RewardWeights:
    """The weights of a glider's reward terms (each per env step; 0 leaves a term out).

    - ``climb_per_m``: the altitude gained (true altitude, m);
    - ``f1_per_target``: each target this glider's camera detects for the first time (F1 is
      the paper's detection objective; the targets are the truth, allowed in a reward);
    - ``f2_per_h``: the flight time with the battery above the reserve, in hours (F2's k_ti);
    - ``f3_per_wh``: F3's energy term over the step, in Wh: the potential energy held while
      climbing unpowered, less lambda times the battery energy of a powered climb.
    """

    climb_per_m: float = 0.0
    f1_per_target: float = 1.0
    f2_per_h: float = 1.0
    f3_per_wh: float = 0.0


@dataclass(frozen=True)
class Padding:
    """The fixed sizes of the observation's lists (the rows beyond the content are zeros with
    valid = 0; content beyond a size is cut, nearest or first rows kept)."""

    lift_features: int = 8  # own lift map: the strongest live features
    traffic: int = 8  # the other gliders' broadcast states heard
    targets_in_view: int = 16  # targets in the camera footprint
    lift_messages: int = 16  # lift features received over the radio in the step
    mission_messages: int = 32  # target detections and footprints received in the step


@dataclass(frozen=True)
class EnvConfig:
    """One environment's set-up.

    ``scenario`` is a scenario file (default: the bundled quick.toml); ``gliders``,
    ``strategy`` and ``duration_s`` override it (None keeps it). At the setpoints level a
    step flies ``guidance_ticks_per_step`` guidance ticks on the action (1: at the guidance
    rate); at the options level a step is one decision period. ``thermal_episode`` makes
    each episode one glider entering a mature thermal drawn from the episode's seed
    (skysurf/Thermal-v0). ``sensors`` builds each glider's sensor models (by glider index),
    for experiments with what the brain senses.
    """

    scenario: str | Path | None = None
    gliders: int | None = None
    strategy: str | None = None
    duration_s: float | None = None
    action: ActionLevel = ActionLevel.SETPOINTS
    guidance_ticks_per_step: int = 1
    rewards: RewardWeights = field(default_factory=RewardWeights)
    padding: Padding = field(default_factory=Padding)
    thermal_episode: bool = False
    sensors: Callable[[int], Sequence] | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.action, ActionLevel):
            object.__setattr__(self, "action", ActionLevel(self.action))
        if self.guidance_ticks_per_step < 1:
            raise ValueError("guidance_ticks_per_step must be at least 1")
