"""The learning curve from a telemetry table: thermal gain per glider-hour airborne and the
gliders aloft, hour by hour, with values worked out by hand."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pytest

from skysurf.analysis.learning import hourly_climb, learning_figure, pooled_curve


def _telemetry(rows):
    return pd.DataFrame(
        rows, columns=["glider_id", "t_s", "alt_m", "state", "throttle", "airborne"]
    )


def _glider(gid, t0, t1, climb_spans, motor_spans=(), landed_from=None):
    """1 Hz rows over [t0, t1): +1 m/s in exploit inside climb_spans, -0.5 m/s elsewhere,
    +2 m/s under the motor (engine state); airborne until landed_from."""
    rows, alt = [], 500.0
    for t in range(t0, t1):
        if any(a <= t < b for a, b in climb_spans):
            state, thr, rate = "exploit", 0.0, 1.0
        elif any(a <= t < b for a, b in motor_spans):
            state, thr, rate = "engine", 1.0, 2.0
        else:
            state, thr, rate = "follow_coverage", 0.0, -0.5
        up = landed_from is None or t < landed_from
        rows.append((gid, float(t), alt, state, thr, up))
        alt += rate if up else 0.0
    return rows


def test_gain_per_glider_hour_and_gliders_aloft_hour_by_hour():
    rows = _glider(1, 0, 7200, [(100, 400), (4000, 4100)], motor_spans=[(1000, 1200)])
    rows += _glider(2, 0, 7200, [(3500, 3700)], landed_from=5400)
    curve = hourly_climb(_telemetry(rows), 1.0, 7200.0)
    assert list(curve.hour) == [1, 2]
    assert list(curve.gliders_aloft) == [2, 2]
    # hour 1: glider 1 climbs 300 s at +1 m/s; the motor's climb is not thermal gain;
    # glider 2 climbs 100 s (3500-3600) -> 400 m over 2 glider-hours
    assert curve.thermal_gain_m[0] == pytest.approx(400.0)
    assert curve.glider_h[0] == pytest.approx(2.0)
    assert curve.gain_m_per_glider_h[0] == pytest.approx(200.0)
    # hour 2: glider 1 climbs 100 s, glider 2 climbs 100 s then lands at 5400 s (half an hour)
    assert curve.thermal_gain_m[1] == pytest.approx(200.0)
    assert curve.glider_h[1] == pytest.approx(1.5)
    assert curve.gain_m_per_glider_h[1] == pytest.approx(200.0 / 1.5)


def test_a_failed_evaluation_counts_against_the_gain_and_an_empty_hour_is_nan():
    rows = [(1, float(t), 500.0 - 0.5 * t, "first_turn", 0.0, True) for t in range(0, 600)]
    curve = hourly_climb(_telemetry(rows), 1.0, 7200.0)
    assert curve.thermal_gain_m[0] == pytest.approx(-0.5 * 599)
    assert curve.gliders_aloft[1] == 0 and np.isnan(curve.gain_m_per_glider_h[1])


def test_seeds_pool_by_glider_hours_and_keep_their_spread():
    a = hourly_climb(_telemetry(_glider(1, 0, 3600, [(0, 360)])), 1.0, 3600.0)
    b = hourly_climb(_telemetry(_glider(1, 0, 1800, [(0, 180)])), 1.0, 3600.0)
    pooled = pooled_curve([a, b])
    assert pooled.gain_m_per_glider_h[0] == pytest.approx((360 + 180) / 1.5)
    assert pooled.gain_lo[0] == pytest.approx(a.gain_m_per_glider_h[0])
    assert pooled.gain_hi[0] == pytest.approx(b.gain_m_per_glider_h[0])
    fig = learning_figure({"x": pooled}, "t")
    assert fig.axes[0].get_lines()[0].get_gid() == "learning-x"


def test_the_campaign_report_draws_each_strategys_pooled_curve(tmp_path):
    from skysurf.analysis.campaign_report import load_campaign_data
    from skysurf.analysis.learning import campaign_curves, campaign_learning
    from skysurf.runfolder.rows import TelemetryRow, columns
    from tests.analysis.test_campaign_report import FAILED, _make_campaign

    camp = _make_campaign(tmp_path / "camp")
    climb_s = {"non-cooperative": 60, "proposed-rho1": 240, "oracle": 600}
    for run_dir in sorted((camp / "runs").iterdir()):
        if run_dir.name == FAILED:
            continue
        strategy = run_dir.name.split("_g")[0][2:]
        tel = _telemetry(_glider(1, 0, 3600, [(0, climb_s[strategy])]))
        for f in dataclasses.fields(TelemetryRow):
            if f.name not in tel:
                tel[f.name] = "" if f.type in ("str", str) else 0.0  # of the column's kind
        tel[list(columns(TelemetryRow))].to_parquet(run_dir / "telemetry.parquet")
    curves = campaign_curves(load_campaign_data(camp))
    assert set(curves) == {f"{s} ({n})" for s in climb_s for n in (2, 3, 4)}
    for name, c in curves.items():
        assert c.gain_m_per_glider_h[0] == pytest.approx(climb_s[name.split(" (")[0]])
        assert c.gliders_aloft[0] == 1.0
    figure, table = campaign_learning(load_campaign_data(camp), tmp_path)
    assert figure.path == "learning.png" and (tmp_path / "learning.png").is_file()
    assert len(table.rows) == 9 and table.header == ("strategy", "h1")
