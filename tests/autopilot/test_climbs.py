"""Thermal and powered climbs of the Phoenix 2400 on its autopilot, in JSBSim."""

from __future__ import annotations

import math

import numpy as np
import pytest

from skysurf.autopilot.autopilot import Autopilot, Setpoints
from skysurf.autopilot.modes import FlightMode, LateralMode
from skysurf.fdm.glider import Glider, InitialState
from skysurf.sim.flight import FlightLoop
from skysurf.world.thermals import ThermalField, mature_thermal

BANK_RAD = math.radians(30.0)
CIRCLE_MPS = 8.5
CLIMB_MPS = 11.0
G = 9.80665


def circle(field: ThermalField | None, seconds: float) -> tuple[Glider, FlightLoop, list]:
    """Circle at 30 deg bank around the origin (entered tangentially on the turn circle)."""
    radius_m = CIRCLE_MPS**2 / (G * math.tan(BANK_RAD))
    g = Glider()
    g.reset(InitialState(x_m=-radius_m, y_m=0.0, alt_m=600.0, tas_mps=CIRCLE_MPS))
    ap = Autopilot(g)
    ap.command(Setpoints(airspeed_mps=CIRCLE_MPS, bank_rad=BANK_RAD))
    ap.engage(FlightMode.GLIDE, LateralMode.BANK)
    loop = FlightLoop([g], field or ThermalField([]))
    states = []
    for _ in range(int(seconds)):
        loop.advance(30)
        states.append(g.state())
    return g, loop, states


def test_circling_in_a_mature_thermal_climbs():
    th = mature_thermal(1, 0.0, 0.0, radius_m=80.0, core_mps=3.0, duration_s=200.0)
    _, _, states = circle(ThermalField([th]), 100)
    window = states[30:90]  # 60 s after 30 s of settling into the circle
    climb = (window[-1].alt_m - window[0].alt_m) / (window[-1].t_s - window[0].t_s)
    banks = [math.degrees(s.roll_rad) for s in window]
    assert min(banks) >= 25.0 and max(banks) <= 35.0
    dist = [math.hypot(s.x_m, s.y_m) for s in window]
    assert max(dist) < 40.0  # it stays around the core
    assert climb >= 1.5
    assert all(s.throttle == 0.0 for s in window)  # no motor: the thermal does it


def test_powered_climb_rate_and_energy_per_metre():
    g = Glider()
    g.reset(InitialState(alt_m=300.0, tas_mps=CLIMB_MPS))
    ap = Autopilot(g)
    ap.command(Setpoints(airspeed_mps=CLIMB_MPS, bank_rad=0.0))
    ap.engage(FlightMode.POWERED_CLIMB, LateralMode.BANK)
    g.step(10 * g.fdm_hz)  # establish the climb
    volts = g.get("electrical/battery/volts")
    s0 = g.state()
    energy_j = 0.0
    for _ in range(60 * g.fdm_hz):
        g.step(1)
        s = g.state()
        energy_j += volts * s.throttle * abs(s.motor_current_a) / g.fdm_hz
    s1 = g.state()
    climb_mps = (s1.alt_m - s0.alt_m) / (s1.t_s - s0.t_s)
    used_wh = s1.battery_used_wh - s0.battery_used_wh
    wh_per_100m = used_wh / (s1.alt_m - s0.alt_m) * 100.0
    assert climb_mps >= 3.0
    assert 0.6 <= wh_per_100m <= 1.1
    assert used_wh == pytest.approx(energy_j / 3600.0, rel=0.01)
    assert abs(math.degrees(s1.roll_rad)) < 3.0  # the roll channel holds the prop torque
    assert np.isclose(s1.tas_mps, CLIMB_MPS, atol=0.3)  # the speed hold is not on a limit


def test_still_air_circling_sink_matches_the_polar():
    """Circling at the same 30 deg bank in still air sinks within 15 % of the polar's figure."""
    from skysurf.autopilot.polar import fly_polar

    polar = fly_polar()
    _, _, states = circle(None, 100)
    window = states[30:90]
    sink = -(window[-1].alt_m - window[0].alt_m) / (window[-1].t_s - window[0].t_s)
    assert sink == pytest.approx(polar.circling_sink_mps, rel=0.15)


def test_stall_protection_keeps_a_too_slow_command_out_of_deep_stall():
    """An airspeed command below the stall pins alpha near CLmax instead of a deep stall."""
    from skysurf.autopilot.polar import fly_glide

    sample = fly_glide(None, 6.0)
    assert math.degrees(sample.alpha_rad) < 11.0  # the deep stall sat at 27 deg
    assert sample.sink_mps < 0.7  # the deep stall sank at 2.9 m/s
    assert sample.airspeed_mps < 7.2
