"""Step responses of the five autopilot channels, flown in JSBSim, against the issue's bounds."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from skysurf.autopilot.autopilot import Autopilot, Setpoints
from skysurf.autopilot.modes import FlightMode, LateralMode
from skysurf.autopilot.steps import SPECS, measure_step, plot_step
from skysurf.fdm.glider import Glider, InitialState

BOUNDS_S = {"roll": 8.0, "pitch": 8.0, "heading": 15.0, "altitude": 30.0, "airspeed": 15.0}


@pytest.mark.parametrize("channel", sorted(BOUNDS_S))
def test_channel_meets_its_bounds(channel):
    r = measure_step(channel)
    assert SPECS[channel].settle_bound_s == BOUNDS_S[channel]
    assert r.t_s[-1] >= 3.0 * BOUNDS_S[channel]  # record three times the settling bound
    assert r.settling_time_s <= BOUNDS_S[channel]
    assert r.overshoot_pct <= 20.0
    assert r.actuators_at_limit == ()
    assert abs(r.steady_state_error) <= 0.02 * abs(r.step)
    assert r.rise_time_s > 0.0  # a real response, not an instantaneous jump


def test_step_is_deterministic():
    a, b = measure_step("roll"), measure_step("roll")
    np.testing.assert_array_equal(a.response, b.response)


def test_plot_writes_a_png(tmp_path):
    out = plot_step(measure_step("pitch"), tmp_path / "pitch.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 10_000


def test_cli_step_response_json():
    r = subprocess.run(
        [sys.executable, "-m", "skysurf", "step-response", "--channel", "airspeed", "--json"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert d["channel"] == "airspeed" and d["ok"] is True
    assert d["settling_time_s"] <= 15.0


def _roll_after_step(change_gain: bool) -> np.ndarray:
    g = Glider()
    g.reset(InitialState(alt_m=800.0, tas_mps=11.0))
    ap = Autopilot(g)
    ap.command(Setpoints(airspeed_mps=11.0, bank_rad=0.0))
    ap.engage(FlightMode.GLIDE, LateralMode.BANK)
    g.step(20 * g.fdm_hz)
    if change_gain:
        ap.set_gains({"ap/roll-kp": 1.0, "ap/roll-ki": 0.0})  # retuned in mid-flight
    ap.command(Setpoints(bank_rad=math.radians(20.0)))
    out = []
    for _ in range(60):
        g.step(2)
        out.append(g.state().roll_rad)
    return np.degrees(out)


def test_changing_a_gain_in_flight_changes_the_response():
    default, softer = _roll_after_step(False), _roll_after_step(True)
    # up to the change both flights are bit-identical; after it, the softer gain rolls slower
    assert default[10] > softer[10] + 2.0
    assert default[-1] == pytest.approx(20.0, abs=1.5)
    assert softer[-1] < default[-1] - 1.0


def test_unknown_gain_is_rejected():
    ap = Autopilot(Glider())
    with pytest.raises(KeyError):
        ap.set_gains({"ap/rol-kp": 1.0})
