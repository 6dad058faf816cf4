"""Periodic tuning in flight: a real JSBSim glider's roll gains change mid-flight."""

from __future__ import annotations

import math

import pytest

from skysurf.autopilot.autopilot import Autopilot, Setpoints
from skysurf.autopilot.modes import FlightMode, LateralMode
from skysurf.fdm.glider import Glider, InitialState
from skysurf.tuning.periodic import PeriodicTuner, PeriodicTuningConfig


def _fly(tuner: PeriodicTuner, seconds: int):
    glider = Glider(name="glider-1")
    glider.reset(InitialState(alt_m=700.0, tas_mps=11.0))
    ap = Autopilot(glider)
    ap.set_gains({"ap/roll-kp": 3.0})  # a sluggish roll loop (it still meets its bounds)
    ap.command(Setpoints(airspeed_mps=11.0, bank_rad=0.0))
    ap.engage(FlightMode.GLIDE, LateralMode.BANK)
    trace = []
    for t in range(1, seconds + 1):
        bank = math.radians(15.0 if (t // 5) % 2 else -15.0)  # S-turns
        ap.command(Setpoints(bank_rad=bank))
        glider.step(glider.fdm_hz)
        glider.check()
        changed = tuner.maybe_tune(float(t), ap)
        trace.append((t, ap.gains("roll")["ap/roll-kp"], changed))
    return glider, ap, trace


def test_gains_change_mid_flight(short_reference):
    cfg = PeriodicTuningConfig(
        enabled=True, period_s=10.0, channel="roll", budget=8, seed=1, reference=short_reference
    )
    tuner = PeriodicTuner(cfg, name="glider-1")
    glider, ap, trace = _fly(tuner, 24)
    assert glider.time_s == pytest.approx(24.0)  # the sandbox never stepped the live FDM
    kp = {t: k for t, k, _ in trace}
    changes = [(t, c) for t, _, c in trace if c is not None]
    assert [e.t_s for e in tuner.events] == [10.0, 20.0]
    assert changes and changes[0][0] == 10.0  # retuned at the first horizon, in flight
    assert kp[9] == pytest.approx(3.0) and kp[10] != pytest.approx(3.0)
    first = tuner.events[0]
    assert first.accepted and first.after < first.before
    assert ap.gains("roll") == pytest.approx(changes[-1][1])
    assert abs(glider.state().roll_rad) < math.radians(40.0)  # still flying its S-turns


def test_switched_off_does_nothing(short_reference):
    tuner = PeriodicTuner(PeriodicTuningConfig(enabled=False, period_s=5.0), name="glider-1")
    _, ap, trace = _fly(tuner, 6)
    assert all(c is None for _, _, c in trace) and not tuner.events
    assert ap.gains("roll")["ap/roll-kp"] == pytest.approx(3.0)


def test_bad_config_is_refused():
    with pytest.raises(ValueError):
        PeriodicTuningConfig(period_s=0.0)
    with pytest.raises(ValueError):
        PeriodicTuningConfig(channel="rudder")
