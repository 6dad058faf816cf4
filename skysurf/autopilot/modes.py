"""How the flight modes map onto the XML channels' mode properties.

The modes themselves are interface types (:mod:`skysurf.interfaces.control`), re-exported here.
"""

from __future__ import annotations

import enum

from skysurf.interfaces.control import FlightMode, LateralMode

__all__ = ["FlightMode", "LateralMode", "PitchSource", "ThrottleSource", "channel_modes"]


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
