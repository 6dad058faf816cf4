"""The search space of the tuner: which autopilot gains, within which bounds.

A candidate is a vector u in the unit cube [0, 1]^d; `SearchSpace.gains(u)` maps it linearly
onto the gain bounds. The bounds are delimited around the gains the tuner starts from (the
glider's actual gains, the paper's first DLnT step): /3 to x3 for every gain in use, 0 up to
a cap for a gain that starts at 0. Every method (DLnT, NSGA-III, REMO) searches the same
cube, so their spaces and budgets are equal.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from skysurf.autopilot.autopilot import GAINS

SPAN = 3.0  # a gain in use ranges over [g / SPAN, g * SPAN] around its start value g
# Upper bounds of gains whose start value is 0 (an unused integral or derivative term).
ZERO_START_MAX: dict[str, float] = {
    "ap/heading-ki": 0.1,
    "ap/heading-kd": 0.5,
    "ap/pitch-kd": 1.0,
    "ap/roll-kd": 0.3,
    "ap/altitude-ki": 0.005,
    "ap/altitude-kd": 0.1,
    "ap/airspeed-pitch-ki": 0.05,
    "ap/airspeed-pitch-kd": 0.03,
    "ap/airspeed-throttle-ki": 0.1,
    "ap/yaw-beta-gain": 2.0,
    "ap/yaw-damper-gain": 1.0,
}
_DEFAULT_ZERO_MAX = 1.0


def gain_bounds(name: str, start: float) -> tuple[float, float]:
    """(low, high) of one gain around its start value g.

    A term the actual controller uses keeps being used: [g / SPAN, g * SPAN]. Switching it
    off would change the controller's structure (without its integral term the pitch hold
    keeps a steady error and fails its step bound, which a short episode hardly sees). A gain
    that starts at 0 may be switched on, up to `ZERO_START_MAX`.
    """
    if start <= 0.0:
        return 0.0, ZERO_START_MAX.get(name, _DEFAULT_ZERO_MAX)
    return start / SPAN, start * SPAN


CHANNELS = (*GAINS, "all")


def channel_gains(channel: str) -> tuple[str, ...]:
    """The gain properties of one channel, or of every channel for 'all'."""
    if channel == "all":
        return tuple(p for ps in GAINS.values() for p in ps)
    if channel not in GAINS:
        raise KeyError(channel)
    return GAINS[channel]


@dataclass(frozen=True)
class SearchSpace:
    """Names, bounds and the starting gains (the autopilot's current ones) of a tuning run."""

    names: tuple[str, ...]
    low: tuple[float, ...]
    high: tuple[float, ...]
    start: tuple[float, ...]  # gains the tuner starts from (the glider's actual gains)

    @classmethod
    def for_channel(cls, channel: str, start_gains: Mapping[str, float]) -> SearchSpace:
        names = channel_gains(channel)
        start = tuple(float(start_gains[n]) for n in names)
        bounds = [gain_bounds(n, g) for n, g in zip(names, start, strict=True)]
        return cls(names, tuple(b[0] for b in bounds), tuple(b[1] for b in bounds), start)

    @property
    def dim(self) -> int:
        return len(self.names)

    def gains(self, u: np.ndarray) -> dict[str, float]:
        """Gains of a unit-cube point (clipped into the cube first)."""
        u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0)
        lo, hi = np.asarray(self.low), np.asarray(self.high)
        return {n: float(v) for n, v in zip(self.names, lo + u * (hi - lo), strict=True)}

    def unit(self, gains: Mapping[str, float]) -> np.ndarray:
        """The unit-cube point of gains (clipped: a start outside the bounds is brought in)."""
        lo, hi = np.asarray(self.low), np.asarray(self.high)
        g = np.asarray([float(gains[n]) for n in self.names])
        return np.clip((g - lo) / (hi - lo), 0.0, 1.0)

    @property
    def start_unit(self) -> np.ndarray:
        return self.unit(dict(zip(self.names, self.start, strict=True)))
