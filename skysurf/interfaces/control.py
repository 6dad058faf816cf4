"""What a brain asks of its autopilot: a flight mode, a lateral mode and setpoints.

The XML autopilot (:mod:`skysurf.autopilot`) maps these onto its JSBSim properties; the brain
builds them without importing the autopilot, and so without loading JSBSim.
"""

from __future__ import annotations

import enum
from typing import NamedTuple

__all__ = ["Command", "FlightMode", "LateralMode", "Setpoints"]


class FlightMode(enum.Enum):
    """What the elevator and throttle do (the paper's glide / engine phases)."""

    OFF = "off"  # hands off: every autopilot output is 0
    GLIDE = "glide"  # airspeed (or pitch) on elevator, prop folded
    POWERED_LEVEL = "powered_level"  # altitude on elevator, airspeed on throttle
    POWERED_CLIMB = "powered_climb"  # airspeed on elevator, fixed climb throttle


class LateralMode(enum.Enum):
    """What the ailerons hold."""

    BANK = 0
    HEADING = 1


class Setpoints(NamedTuple):
    """What guidance asks of the autopilot (SI; None leaves a value unchanged)."""

    bank_rad: float | None = None
    heading_rad: float | None = None
    pitch_rad: float | None = None
    altitude_m: float | None = None
    airspeed_mps: float | None = None


class Command(NamedTuple):
    """What guidance asks of the autopilot this tick."""

    mode: FlightMode
    lateral: LateralMode
    setpoints: Setpoints
