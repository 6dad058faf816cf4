"""The mission loop's public step(): one decision tick at a time, the same flight as run()."""

from __future__ import annotations

import pandas as pd
import pytest

from skysurf.config.loader import bundled_scenarios_dir, load_scenario, scenario_with
from skysurf.sim.mission import Mission

QUICK = bundled_scenarios_dir() / "quick.toml"


def _short(**kw):
    return scenario_with(load_scenario(QUICK), duration_h=0.02, gliders=2, seed=5, **kw)


def test_step_advances_one_decision_tick():
    m = Mission(_short())
    dt = 1.0 / m.rates.decision_hz
    assert m.t_s == 0.0 and not m.done
    assert m.step()
    assert m.t_s == pytest.approx(dt)
    assert len(m.recorder.telemetry) == 2  # one row per glider and tick
    m.step()
    assert m.t_s == pytest.approx(2 * dt)
    assert len(m.recorder.telemetry) == 4
    assert {r.t_s for r in m.recorder.telemetry} == {dt, 2 * dt}


def test_stepping_to_the_end_flies_the_same_mission_as_run():
    by_run = Mission(_short()).run()
    m = Mission(_short())
    ticks = 0
    while m.step():
        ticks += 1
    assert m.done and not m.step()  # a finished mission does not move
    by_step = m.finish()
    assert ticks + 1 == round(m.duration_s * m.rates.decision_hz)
    for name, df in by_run.frames.items():
        pd.testing.assert_frame_equal(df, by_step.frames[name])
    a, b = by_run.summary, by_step.summary
    assert (a.F1, a.F2, a.F3, a.constraints) == (b.F1, b.F2, b.F3, b.constraints)
    assert m.finish() is by_step  # finished once


class _AltitudeBias:
    """A sensor model that reports the altitude 1000 m high (a test double)."""

    def apply(self, sensed, truth):
        return sensed._replace(alt_m=truth.alt_m + 1000.0)


def test_the_brain_reads_the_sensed_state_not_the_fdm():
    """A model in glider 1's sensed-state layer shows in what it broadcasts (the other glider
    hears the biased altitude), while the recorded truth stays the FDM's."""
    m = Mission(_short(strategy="non-cooperative"))
    m.runs[0].sensor.models = (_AltitudeBias(),)
    m.step()
    heard = {r.glider_id: r for r in m.runs[1].pilot.traffic}
    true_alt = m.runs[0].glider.state().alt_m
    assert heard[1].z_m == pytest.approx(true_alt + 1000.0)
    row = next(r for r in m.recorder.telemetry if r.glider_id == 1)
    assert row.alt_m < 1000.0  # telemetry records the truth
