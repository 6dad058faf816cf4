"""A glider's kinematic state as others know it: one type for broadcasts and prediction.

The radio's traffic reports, HwH's occupants and the avoidance check's tracks are all a
:class:`Track`: where a glider is and how it moves (SI, local frame; heading true and
clockwise from north; turn rate positive to the right), and, when it comes from a broadcast,
who sent it, when, and whether it circles.
"""

from __future__ import annotations

import math
from typing import NamedTuple

__all__ = ["Track"]


class Track(NamedTuple):
    """A glider's kinematic state, optionally with the broadcast's identity fields."""

    x_m: float
    y_m: float
    z_m: float
    heading_rad: float
    airspeed_mps: float
    climb_mps: float = 0.0
    turn_rate_rad_s: float = 0.0
    glider_id: int = 0  # the sender (0: the own state, or not from a broadcast)
    t_s: float = 0.0  # when the state held
    circling: bool = False
    circling_since_s: float = math.inf  # when it started circling (inf: it does not circle)
    progress_m: float = math.nan  # how far along its formation route it is (nan: no formation)
