"""Autopilot flight modes and how they map onto the XML channels' mode properties."""

from __future__ import annotations

import enum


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


class PitchSource(enum.IntEnum):
    """ap/pitch-mode values."""

    PITCH = 0
    AIRSPEED = 1
    ALTITUDE = 2


class ThrottleSource(enum.IntEnum):
    """ap/throttle-mode values."""

    OFF = 0
    CLIMB = 1
    AIRSPEED = 2


def channel_modes(mode: FlightMode, *, glide_pitch_hold: bool = False) -> tuple[int, int, int]:
    """(ap/enabled, ap/pitch-mode, ap/throttle-mode) for a flight mode."""
    if mode is FlightMode.OFF:
        return 0, PitchSource.AIRSPEED, ThrottleSource.OFF
    if mode is FlightMode.GLIDE:
        pitch = PitchSource.PITCH if glide_pitch_hold else PitchSource.AIRSPEED
        return 1, pitch, ThrottleSource.OFF
    if mode is FlightMode.POWERED_LEVEL:
        return 1, PitchSource.ALTITUDE, ThrottleSource.AIRSPEED
    return 1, PitchSource.AIRSPEED, ThrottleSource.CLIMB
