"""Closed-loop checks of the Phoenix 2400 in JSBSim through the Glider adapter."""

from __future__ import annotations

import math

import numpy as np
import pytest

from skysurf.errors import FDMDivergedError
from skysurf.fdm.glider import Glider, InitialState
from tests.conftest import AIRCRAFT

FDM_HZ = 120


def fly_hands_off(glider: Glider, seconds: float) -> list:
    states = []
    for _ in range(int(seconds)):
        glider.step(FDM_HZ)
        glider.check()
        states.append(glider.state())
    return states


def test_hands_off_glide_is_stable():
    """From 10 m/s and 500 m with controls at trim, after 60 s the glider still glides."""
    g = Glider(AIRCRAFT)
    g.reset(InitialState(alt_m=500.0, tas_mps=10.0))
    states = fly_hands_off(g, 60)
    last = states[-5:]
    for s in last:
        assert 6.0 <= s.tas_mps <= 16.0
        assert abs(math.degrees(s.roll_rad)) < 30.0
        assert 0.3 <= -s.vu_mps <= 1.5
    assert states[-1].alt_m < 500.0  # it really descends: no hidden lift


def test_battery_energy_equals_integral_of_voltage_times_current():
    """Fixed throttle for 60 s: reported energy = Python integral of V*I over every FDM step."""
    g = Glider(AIRCRAFT)
    g.reset(InitialState(alt_m=500.0, tas_mps=10.0))
    g.set_controls(throttle=0.6)
    volts = g.get("electrical/battery/volts")
    dt_s = 1.0 / FDM_HZ
    energy_j = 0.0
    for _ in range(60 * FDM_HZ):
        g.step(1)
        s = g.state()
        energy_j += volts * s.throttle * abs(s.motor_current_a) * dt_s
    used_wh = g.state().battery_used_wh
    assert energy_j > 0.5 * 3600.0  # a real draw (tens of watts for a minute)
    assert used_wh == pytest.approx(energy_j / 3600.0, rel=0.01)
    assert g.state().battery_soc == pytest.approx(1.0 - used_wh / 50.0, rel=1e-9)


def test_empty_battery_cuts_the_motor():
    g = Glider(AIRCRAFT, battery_wh=0.05)
    g.reset(InitialState(alt_m=500.0, tas_mps=10.0))
    g.set_controls(throttle=1.0)
    g.step(30 * FDM_HZ)
    s = g.state()
    assert s.battery_soc == 0.0
    assert s.throttle == 0.0
    assert s.battery_used_wh == pytest.approx(0.05, rel=0.05)


def test_updraft_shifts_vertical_speed_by_its_value():
    """An updraft of w m/s raises the steady vertical speed by w (wind is the air mass)."""
    sinks = []
    for w in (0.0, 1.5):
        g = Glider(AIRCRAFT)
        g.reset(InitialState(alt_m=500.0, tas_mps=10.0))
        g.set_wind_enu(0.0, 0.0, w)
        g.step(40 * FDM_HZ)
        sinks.append(np.mean([fly_hands_off(g, 1)[0].vu_mps for _ in range(10)]))
    assert sinks[1] - sinks[0] == pytest.approx(1.5, abs=0.05)


def test_initial_position_round_trips_in_local_frame():
    g = Glider(AIRCRAFT)
    g.reset(InitialState(x_m=1234.5, y_m=-678.9, alt_m=321.0, tas_mps=10.0, heading_rad=1.0))
    x, y, alt = g.position_m()
    assert (x, y, alt) == pytest.approx((1234.5, -678.9, 321.0), abs=1e-3)
    assert g.state().heading_rad == pytest.approx(1.0, abs=1e-6)


def test_renamed_copy_flies_through_aircraft_option(airframe_copy):
    folder = airframe_copy("mycopy")
    g = Glider(folder)
    assert g.airframe.name == "mycopy"
    g.reset(InitialState(alt_m=500.0, tas_mps=10.0))
    s = fly_hands_off(g, 30)[-1]
    assert 6.0 <= s.tas_mps <= 16.0


def test_several_gliders_in_one_process_are_independent():
    a, b = Glider(AIRCRAFT, name="a"), Glider(AIRCRAFT, name="b")
    a.reset(InitialState(alt_m=500.0, tas_mps=10.0))
    b.reset(InitialState(alt_m=500.0, tas_mps=10.0))
    b.set_wind_enu(0.0, 0.0, 2.0)
    for _ in range(20):
        a.step(FDM_HZ)
        b.step(FDM_HZ)
    alone = Glider(AIRCRAFT)
    alone.reset(InitialState(alt_m=500.0, tas_mps=10.0))
    alone.step(20 * FDM_HZ)
    assert a.state() == alone.state()  # bit for bit: b's wind never reached a
    assert b.state().alt_m > a.state().alt_m + 30.0


def test_absurd_state_raises_typed_divergence():
    g = Glider(AIRCRAFT, name="g1")
    g.reset(InitialState(alt_m=500.0, tas_mps=10.0))
    g.set_wind_enu(0.0, 0.0, 1e6)  # an absurd updraft throws the airframe out of the envelope
    with pytest.raises(FDMDivergedError) as err:
        for _ in range(50):
            g.step(12)
            g.check()
    assert err.value.name == "g1"


def test_battery_ignores_a_garbage_motor_current_while_the_motor_is_off():
    """JSBSim's brushless motor leaves its current uninitialised before propulsion first runs;
    the battery system must not integrate it (it once made NaN batteries, order-dependently)."""
    g = Glider(AIRCRAFT)
    g.reset(InitialState(alt_m=500.0, tas_mps=10.0))
    g.set("propulsion/engine[0]/current-amperes", math.nan)  # what uninitialised memory may hold
    g.step(1)
    s = g.state()
    assert s.battery_used_wh == 0.0 and s.battery_soc == 1.0
    g.check()  # and the guard treats a NaN battery as divergence:
    g.set("electrical/battery/energy-used-wh", math.nan)
    with pytest.raises(FDMDivergedError):
        g.check()
