"""Rates the scenario schema allows work to the end of a run: decisions faster than 1 Hz,
telemetry at its own rate, lift-map snapshots on any period (issue 15, item 2)."""

from __future__ import annotations

from datetime import UTC, datetime

import numpy as np
import pytest

from skysurf.analysis.replay import read_acmi, write_acmi
from skysurf.config.loader import (
    bundled_scenarios_dir,
    dump_scenario,
    load_scenario,
    parse_scenario,
)
from skysurf.runfolder import SCHEMA_VERSION, RunFolder
from skysurf.sim.mission import Mission
from skysurf.sim.run import write_run

QUICK = bundled_scenarios_dir() / "quick.toml"


def _quick(duration_s: float, gliders: int, **rates):
    data = load_scenario(QUICK).model_dump()
    data["duration_h"] = duration_s / 3600.0
    data["gliders"]["count"] = gliders
    snapshot_s = rates.pop("map_snapshot_s", None)
    if snapshot_s is not None:
        data["output"]["map_snapshot_s"] = snapshot_s
    data["rates"].update(rates)
    return parse_scenario(data, "rates")


def _on_grid(t_s, dt_s: float) -> bool:
    k = np.rint(np.asarray(t_s, float) / dt_s)
    return bool(np.all(np.abs(np.asarray(t_s, float) - k * dt_s) < 1e-9))


def test_two_hz_decisions_telemetry_and_half_second_snapshots_fly_to_the_end(tmp_path):
    sc = _quick(120.0, 2, decision_hz=2, telemetry_hz=2, map_snapshot_s=0.5)
    m = Mission(sc, QUICK)
    r = m.run()
    s = r.summary
    assert s.status == "ok" and [g.status for g in s.gliders] == ["ok", "ok"]
    # F2: every glider above its reserve at every 0.5-s tick of the 120 s, in hours
    assert pytest.approx(120.0 / 3600.0) == s.F2
    assert np.isfinite(s.F1) and s.F1 >= 0.0 and np.isfinite(s.F3)
    tel = r.frames["telemetry"]
    for _, one in tel.groupby("glider_id"):
        assert np.allclose(one.t_s.to_numpy(), np.arange(1, 241) * 0.5)
    assert [g.airborne_s for g in s.gliders] == [120.0, 120.0]
    # a snapshot at every 0.5-s tick where a map has features, and only one per tick
    maps = r.frames["maps"]
    assert _on_grid(maps.t_s, 0.5)
    assert not maps.duplicated(["t_s", "glider_id", "feature_id"]).any()
    for gid, one in maps.groupby("glider_id"):
        times = np.unique(one.t_s.to_numpy())
        assert len(times) >= 2 and np.allclose(np.diff(times).min(), 0.5), gid
    # the folder reads back, typed and versioned, and the replay honours the 2-Hz telemetry
    out = write_run(m, r, tmp_path / "run", dump_scenario(sc), datetime.now(UTC))
    back = RunFolder.open(out)
    assert back.summary == s and back.summary.schema_version == SCHEMA_VERSION
    assert back.manifest["schema_version"] == SCHEMA_VERSION
    acmi = read_acmi(write_acmi(out, frame_s=0.5))
    assert acmi["objects"]


def test_telemetry_at_its_own_rate_and_the_summary_on_decision_ticks():
    r = Mission(_quick(20.0, 1, decision_hz=1, telemetry_hz=5), QUICK).run()
    tel = r.frames["telemetry"]
    assert np.allclose(tel.t_s.to_numpy(), np.arange(1, 101) * 0.2)
    assert r.summary.gliders[0].airborne_s == 20.0
    assert pytest.approx(20.0 / 3600.0) == r.summary.F2
    slow = Mission(_quick(20.0, 1, decision_hz=2, telemetry_hz=1), QUICK).run()
    assert np.allclose(slow.frames["telemetry"].t_s.to_numpy(), np.arange(1, 21))
    assert pytest.approx(20.0 / 3600.0) == slow.summary.F2


@pytest.mark.parametrize(
    ("period_s", "decision_hz", "due"),
    [
        (0.5, 2, [0.5 * k for k in range(1, 13)]),  # every tick
        (1.5, 1, [2.0, 3.0, 5.0, 6.0]),  # the first tick at or after 1.5, 3, 4.5, 6
        (2.0, 2, [2.0, 4.0, 6.0]),  # once at t = 2, not again at 2.5
        (0.25, 1, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]),  # at most one snapshot per tick
    ],
)
def test_the_snapshot_timer_is_a_next_due_time(period_s, decision_hz, due):
    m = Mission(_quick(10.0, 1, decision_hz=decision_hz, map_snapshot_s=period_s), QUICK)
    ticks = np.arange(1, 6 * decision_hz + 1) / decision_hz
    assert [float(t) for t in ticks if m._snapshot_due(float(t))] == due
