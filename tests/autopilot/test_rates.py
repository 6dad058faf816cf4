"""Every FDM rate integrates the whole airframe, its XML systems included, with its own dt.

JSBSim's FCS components take their time step when they are built, so a rate set after the
model loads leaves every PID, filter and integrator (the battery's too) at 1/120 s. These
tests fly at rates other than the default and check what would show that.
"""

from __future__ import annotations

import pytest

from skysurf.autopilot.autopilot import Autopilot, Setpoints
from skysurf.autopilot.modes import FlightMode, LateralMode
from skysurf.autopilot.polar import fly_glide
from skysurf.autopilot.steps import SPECS, measure_step
from skysurf.fdm.glider import Glider, InitialState
from skysurf.tuning.episode import EpisodeConfig, fly_episode
from skysurf.tuning.reference import TRAIN

pytestmark = pytest.mark.flight

RATES_HZ = (60, 240)


def _powered_climb_energy(fdm_hz: int) -> tuple[float, float]:
    """(battery's energy used, the V*I integral over the same steps) in Wh, 30 s of climb."""
    g = Glider(fdm_hz=fdm_hz)
    g.reset(InitialState(alt_m=300.0, tas_mps=11.0))
    ap = Autopilot(g)
    ap.command(Setpoints(airspeed_mps=11.0, bank_rad=0.0))
    ap.engage(FlightMode.POWERED_CLIMB, LateralMode.BANK)
    g.step(5 * fdm_hz)
    volts = g.get("electrical/battery/volts")
    used0 = g.state().battery_used_wh
    energy_j = 0.0
    for _ in range(30 * fdm_hz):
        g.step(1)
        s = g.state()
        energy_j += volts * s.throttle * abs(s.motor_current_a) / fdm_hz
    return g.state().battery_used_wh - used0, energy_j / 3600.0


@pytest.mark.parametrize("fdm_hz", RATES_HZ)
def test_battery_integrates_at_the_fdm_rate(fdm_hz):
    used_wh, vi_wh = _powered_climb_energy(fdm_hz)
    assert vi_wh > 0.1  # the motor really ran
    assert used_wh == pytest.approx(vi_wh, rel=0.01)


def test_time_step_is_the_rate_asked_for():
    for hz in RATES_HZ:
        g = Glider(fdm_hz=hz)
        assert g.jsbsim.get_delta_t() == pytest.approx(1.0 / hz, rel=1e-12)
        g.reset(InitialState())
        g.step(hz)
        assert g.time_s == pytest.approx(1.0, abs=1e-9)


@pytest.mark.parametrize("fdm_hz", RATES_HZ)
@pytest.mark.parametrize("channel", sorted(SPECS))
def test_step_response_meets_its_bounds(channel, fdm_hz):
    r = measure_step(channel, fdm_hz=fdm_hz)
    assert r.settling_time_s <= SPECS[channel].settle_bound_s
    assert r.overshoot_pct <= SPECS[channel].overshoot_bound_pct
    assert r.actuators_at_limit == ()
    assert abs(r.steady_state_error) <= 0.02 * abs(r.step)


def test_a_glide_at_each_rate_records_it_and_agrees():
    """The polar's glides fly at the rate given; the sink differs little between rates."""
    sinks = {hz: fly_glide(None, 9.0, settle_s=20.0, measure_s=10.0, fdm_hz=hz) for hz in RATES_HZ}
    assert all(s.steady for s in sinks.values())
    assert sinks[60].sink_mps == pytest.approx(sinks[240].sink_mps, rel=0.01)


def test_tuning_episode_flies_at_the_rate_asked_for():
    """Another rate is another flight (not the default's bit for bit), with close scores."""
    base = fly_episode(TRAIN)
    fast = fly_episode(TRAIN, config=EpisodeConfig(fdm_hz=240))
    assert not fast.diverged
    assert fast.scores != base.scores
    assert fast.aggregate == pytest.approx(base.aggregate, rel=0.02)
    with pytest.raises(ValueError, match="does not divide"):
        fly_episode(TRAIN, config=EpisodeConfig(fdm_hz=100))
