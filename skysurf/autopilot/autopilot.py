"""Python side of the XML autopilot: modes, setpoints and gains of one glider, in SI.

The loops themselves run inside JSBSim at the FDM rate (Systems/ap_*.xml); this class only
writes their `ap/` properties. Gains are properties too, so they can be retuned in flight.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from skysurf.autopilot.inner_loops import require
from skysurf.autopilot.modes import channel_modes
from skysurf.fdm.glider import Glider
from skysurf.interfaces.control import FlightMode, LateralMode, Setpoints

__all__ = ["GAINS", "MODE_PROPS", "OUTPUTS", "SETPOINTS", "Autopilot", "Setpoints"]

# Every gain property, by channel (the DLnT tuner and the step-response tool use these).
GAINS: dict[str, tuple[str, ...]] = {
    "roll": ("ap/roll-kp", "ap/roll-ki", "ap/roll-kd"),
    "heading": ("ap/heading-kp", "ap/heading-ki", "ap/heading-kd"),
    "pitch": ("ap/pitch-kp", "ap/pitch-ki", "ap/pitch-kd"),
    "altitude": ("ap/altitude-kp", "ap/altitude-ki", "ap/altitude-kd"),
    "airspeed": (
        "ap/airspeed-pitch-kp",
        "ap/airspeed-pitch-ki",
        "ap/airspeed-pitch-kd",
        "ap/airspeed-throttle-kp",
        "ap/airspeed-throttle-ki",
    ),
    "yaw": ("ap/yaw-beta-gain", "ap/yaw-damper-gain"),
}

SETPOINTS = (
    "ap/bank-setpoint-rad",
    "ap/heading-setpoint-rad",
    "ap/pitch-setpoint-rad",
    "ap/altitude-setpoint-m",
    "ap/airspeed-setpoint-mps",
    "ap/climb-throttle-norm",
)
MODE_PROPS = ("ap/enabled", "ap/lateral-mode", "ap/pitch-mode", "ap/throttle-mode")
OUTPUTS = (
    "ap/aileron-cmd-norm",
    "ap/elevator-cmd-norm",
    "ap/rudder-cmd-norm",
    "ap/throttle-cmd-norm",
)


class Autopilot:
    """Modes, setpoints and gains of one glider's XML autopilot, flying the attitude channels
    with the registered inner loop `inner_loop` (checked against the airframe first)."""

    def __init__(self, glider: Glider, inner_loop: str = "pid"):
        self.inner_loop = require(inner_loop, glider.airframe.folder)
        self.inner_loop.engage(glider)
        self.glider = glider
        every = (*MODE_PROPS, *SETPOINTS, *OUTPUTS, *(p for ps in GAINS.values() for p in ps))
        self._node = {p: glider.property_node(p) for p in every}  # checked to exist here
        self.apply_limits()
        self.mode = FlightMode.OFF
        self.lateral = LateralMode.BANK

    def apply_limits(self) -> None:
        """Write the airframe metadata's limits into the XML channels (metadata wins)."""
        meta = self.glider.metadata
        self.glider.set("ap/bank-limit-rad", math.radians(meta.limits.bank_max_deg))
        self.glider.set("ap/pitch-max-rad", math.radians(meta.limits.pitch_max_deg))
        self.glider.set("ap/climb-throttle-norm", meta.motor.climb_throttle)

    def engage(
        self,
        mode: FlightMode,
        lateral: LateralMode | None = None,
        *,
        glide_pitch_hold: bool = False,
    ) -> None:
        """Select a flight mode (and optionally the lateral mode)."""
        enabled, pitch_mode, throttle_mode = channel_modes(mode, glide_pitch_hold=glide_pitch_hold)
        self._node["ap/enabled"].set_raw(enabled)
        self._node["ap/pitch-mode"].set_raw(int(pitch_mode))
        self._node["ap/throttle-mode"].set_raw(int(throttle_mode))
        if lateral is not None:
            self._node["ap/lateral-mode"].set_raw(lateral.value)
            self.lateral = lateral
        self.mode = mode

    def command(self, sp: Setpoints) -> None:
        """Write the given setpoints."""
        n = self._node
        if sp.bank_rad is not None:
            n["ap/bank-setpoint-rad"].set_raw(sp.bank_rad)
        if sp.heading_rad is not None:
            n["ap/heading-setpoint-rad"].set_raw(sp.heading_rad % (2.0 * math.pi))
        if sp.pitch_rad is not None:
            n["ap/pitch-setpoint-rad"].set_raw(sp.pitch_rad)
        if sp.altitude_m is not None:
            n["ap/altitude-setpoint-m"].set_raw(sp.altitude_m)
        if sp.airspeed_mps is not None:
            n["ap/airspeed-setpoint-mps"].set_raw(sp.airspeed_mps)

    def gains(self, channel: str | None = None) -> dict[str, float]:
        """Current gain values (of one channel, or all)."""
        names = GAINS[channel] if channel else [p for ps in GAINS.values() for p in ps]
        return {p: self._node[p].get_raw() for p in names}

    def set_gains(self, gains: Mapping[str, float]) -> None:
        """Retune gains in flight; unknown names are an error (a typo must not fly)."""
        for name, value in gains.items():
            node = self._node.get(name)
            if node is None:
                raise KeyError(f"unknown autopilot gain {name!r}")
            node.set_raw(float(value))
