"""Gymnasium and PettingZoo environments over skysurf's simulation (the optional extra
``envs``): :class:`GliderEnv` for one glider, :class:`FlockEnv` for a fleet.

Importing this package registers the Gymnasium ids:

- ``skysurf/Thermal-v0``: one glider entering a mature thermal drawn from the seed, 90 s,
  setpoints at 2 Hz, the reward the altitude gained;
- ``skysurf/Mission-v0``: one glider flying the bundled quick scenario, setpoints at the
  decision rate (1 Hz), the reward F1's detections and F2's flight time.

Pass ``action="options"`` (or any :class:`EnvConfig` field) to ``gymnasium.make`` to change
them.
"""

from __future__ import annotations

import gymnasium

from skysurf.envs.config import ActionLevel, EnvConfig, Padding, RewardWeights
from skysurf.envs.flock_env import FlockEnv
from skysurf.envs.glider_env import GliderEnv

__all__ = [
    "ENV_IDS",
    "ActionLevel",
    "EnvConfig",
    "FlockEnv",
    "GliderEnv",
    "Padding",
    "RewardWeights",
]

ENV_IDS = ("skysurf/Thermal-v0", "skysurf/Mission-v0")

_KWARGS = {
    "skysurf/Thermal-v0": {
        "thermal_episode": True,
        "guidance_ticks_per_step": 5,
        "rewards": RewardWeights(climb_per_m=1.0, f1_per_target=0.0, f2_per_h=0.0),
    },
    "skysurf/Mission-v0": {"gliders": 1, "guidance_ticks_per_step": 10},
}

for _id, _kw in _KWARGS.items():
    if _id not in gymnasium.registry:
        gymnasium.register(_id, entry_point="skysurf.envs.glider_env:GliderEnv", kwargs=_kw)
