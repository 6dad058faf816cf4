"""A glider's state: the FDM's truth (`GliderState`) and what its brain reads (`SensedState`).

Both are NamedTuples with the same fields in the same order (SI, local frame: x east, y north,
altitude above sea level, heading true and clockwise from north); the sensed state has one
more, last: the total-energy vario's reading when an instrument model supplies one. They are
two types because they are two things: the FDM's state is the truth, which the simulation,
the monitors and the recorder read; the sensed state is what the glider's sensors report,
made from the truth by :class:`skysurf.sensors.sensed.StateSensor`, and the only state a
brain is handed.
"""

from __future__ import annotations

import math
from typing import NamedTuple

__all__ = ["GliderState", "SensedState"]


class GliderState(NamedTuple):
    """A glider's true state in SI, local frame (x east, y north, up), from its FDM."""

    t_s: float
    x_m: float
    y_m: float
    alt_m: float
    tas_mps: float
    ve_mps: float
    vn_mps: float
    vu_mps: float
    roll_rad: float
    pitch_rad: float
    heading_rad: float
    p_radps: float
    q_radps: float
    r_radps: float
    alpha_rad: float
    beta_rad: float
    throttle: float
    motor_current_a: float
    battery_power_w: float
    battery_used_wh: float
    battery_soc: float


class SensedState(NamedTuple):
    """A glider's state as its sensors report it (GPS, air data, AHRS, power module); the
    fields of :class:`GliderState`, each possibly biased, noisy or stale, and ``vario_mps``:
    the total-energy vario's reading (m/s) from the instrument model of the sensed-state
    layer, NaN without one (the brain then forms dE/dt from airspeed and altitude)."""

    t_s: float
    x_m: float
    y_m: float
    alt_m: float
    tas_mps: float
    ve_mps: float
    vn_mps: float
    vu_mps: float
    roll_rad: float
    pitch_rad: float
    heading_rad: float
    p_radps: float
    q_radps: float
    r_radps: float
    alpha_rad: float
    beta_rad: float
    throttle: float
    motor_current_a: float
    battery_power_w: float
    battery_used_wh: float
    battery_soc: float
    vario_mps: float = math.nan
