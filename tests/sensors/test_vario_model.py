"""The vario instrument of the sensed-state layer: its noise, lag and bias, and its absence."""

from __future__ import annotations

import math

import numpy as np
import pytest

from skysurf.agent.energy import NettoTrigger
from skysurf.interfaces.state import GliderState, SensedState
from skysurf.sensors.sensed import StateSensor
from skysurf.sensors.vario_model import VarioInstrument, VarioSpec


def _truth(t_s: float, alt_m: float, tas_mps: float = 12.0) -> GliderState:
    return GliderState(t_s, 0.0, 0.0, alt_m, tas_mps, *([0.0] * 16))


def _readings(spec: VarioSpec, climb_mps, seconds: float = 60.0, seed: int = 1):
    sensor = StateSensor([VarioInstrument(spec, np.random.default_rng(seed))])
    out, alt = [], 500.0
    for k in range(int(seconds * 10)):
        t = k / 10
        alt += climb_mps(t) / 10
        out.append(sensor.sense(_truth(t, alt)).vario_mps)
    return np.asarray(out)


def test_without_an_instrument_the_sensed_state_is_the_truth_and_no_reading():
    truth = _truth(1.0, 500.0)
    s = StateSensor().sense(truth)
    assert tuple(s[:-1]) == tuple(truth) and math.isnan(s.vario_mps)
    assert isinstance(s, SensedState)


def test_noise_standard_deviation_and_bias():
    r = _readings(VarioSpec(noise_mps=0.3, tau_s=1.0, bias_mps=0.1), lambda t: 1.0, 600.0)
    steady = r[100:]
    assert steady.mean() == pytest.approx(1.1, abs=0.05)  # the climb plus the bias
    assert steady.std() == pytest.approx(0.3, rel=0.1)


def test_time_constant_is_a_first_order_lag():
    """A step of climb from 0 to 2 m/s at t = 10 s reads 63 % of it one tau later."""
    r = _readings(VarioSpec(noise_mps=0.0, tau_s=2.0), lambda t: 2.0 if t >= 10.0 else 0.0)
    assert r[99] == pytest.approx(0.0, abs=1e-9)
    assert r[120] == pytest.approx(2.0 * (1 - math.exp(-1.0)), abs=0.1)
    assert r[-1] == pytest.approx(2.0, abs=1e-3)


def test_deterministic_per_seed_and_one_reading_per_instant():
    spec = VarioSpec(noise_mps=0.3)
    assert np.array_equal(_readings(spec, lambda t: 0.0), _readings(spec, lambda t: 0.0))
    assert not np.array_equal(
        _readings(spec, lambda t: 0.0), _readings(spec, lambda t: 0.0, seed=2)
    )
    inst = VarioInstrument(spec, np.random.default_rng(3))
    sensor = StateSensor([inst])
    sensor.sense(_truth(0.0, 500.0))
    a = sensor.sense(_truth(0.1, 500.2)).vario_mps
    assert sensor.sense(_truth(0.1, 500.2)).vario_mps == a  # sensed twice: one sample


@pytest.mark.parametrize("bad", [{"noise_mps": -0.1}, {"tau_s": 0.0}, {"bias_mps": math.inf}])
def test_bad_spec(bad):
    with pytest.raises(ValueError):
        VarioSpec(**bad)


def test_netto_trigger_fires_once_per_excursion_on_the_filtered_netto():
    trig = NettoTrigger(0.5, 3.0)
    fired = [trig.update(k / 10, 1.0 if 10 <= k < 200 else 0.0) for k in range(400)]
    assert sum(fired) == 1
    first = fired.index(True) / 10
    assert first == pytest.approx(1.0 + 3.0 * math.log(2.0), abs=0.15)  # 1 - exp(-t/3) = 0.5
    short = NettoTrigger(0.5, 3.0)
    assert not any(short.update(k / 10, 1.0 if k < 10 else 0.0) for k in range(100))  # 1 s gust
