"""Real kills (issue 19, item 5): `skysurf campaign` in a subprocess is killed (SIGKILL, or
SIGTERM as a batch scheduler sends it) after one run finished and while another is in
flight, then resumed with --resume. The finished run is kept (its files untouched, not flown
again), the run in flight is flown again from scratch, and the campaign's tables and run
folders equal those of a campaign that was never interrupted.

Two 3-glider missions of scenarios/quick.toml for 3 min (seeds 1 and 2) on one worker, so
they fly one after the other in the campaign's order: the kill comes as soon as seed 1's
summary.json exists, while seed 2 has a whole flight still to go. (Two runs started together
on two workers raced: a worker that started late let the longer run finish first.)
"""

from __future__ import annotations

import importlib.util
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from skysurf.experiments import CampaignSpec, parse_fleet, parse_seeds, run_campaign

pytestmark = pytest.mark.campaign

REPO = Path(__file__).resolve().parents[2]
QUICK = REPO / "scenarios" / "quick.toml"
STRATEGY = "non-cooperative"
DURATION_H = 0.05
FIRST, SECOND = f"s-{STRATEGY}_g3_seed1", f"s-{STRATEGY}_g3_seed2"
ARGS = ["--gliders", "3", "--strategies", STRATEGY, "--seeds", "1-2"]
ARGS += ["--duration-h", str(DURATION_H), "--workers", "1", "--quiet"]


def _diff_folders():
    path = REPO / "tools" / "compare_runs.py"
    spec = importlib.util.spec_from_file_location("compare_runs", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("compare_runs", mod)
    spec.loader.exec_module(mod)
    return mod.diff_folders


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    out = tmp_path_factory.mktemp("whole") / "c"
    spec = CampaignSpec(QUICK, parse_fleet("3"), (STRATEGY,), parse_seeds("1-2"), DURATION_H, out)
    result = run_campaign(spec, workers=2, progress=False)
    assert result.ok and result.n_flown == 2
    return out


def _skysurf(*args: str, **kw) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "skysurf", "campaign", str(QUICK), *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONWARNINGS": "ignore"},
        **kw,
    )


def _files(run: Path) -> dict[str, int]:
    return {p.name: p.stat().st_mtime_ns for p in run.iterdir()}


def _table(out: Path, name: str) -> pd.DataFrame:
    df = pd.read_parquet(out / f"{name}.parquet").drop(columns="wall_s", errors="ignore")
    return df.sort_values([c for c in ("run_id", "glider_id") if c in df]).reset_index(drop=True)


@pytest.mark.parametrize("how", ["SIGKILL", "SIGTERM"])
def test_a_campaign_killed_mid_run_resumes_to_the_uninterrupted_tables(
    uninterrupted, tmp_path, how
):
    psutil = pytest.importorskip("psutil")  # comes with the dask extra, which CI installs
    out = tmp_path / "killed"
    proc = _skysurf(*ARGS, "--out", str(out))
    deadline = time.monotonic() + 120.0
    while time.monotonic() < deadline and not (out / "runs" / FIRST / "summary.json").exists():
        time.sleep(0.02)
    workers = psutil.Process(proc.pid).children(recursive=True)
    proc.send_signal(getattr(signal, how))
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == (-signal.SIGKILL if how == "SIGKILL" else 130), err
    # the workers end too (after SIGKILL the orphans notice within a second): none can write
    # into the campaign folder while it is resumed
    _, alive = psutil.wait_procs(workers, timeout=30)
    assert not alive
    assert (out / "runs" / FIRST / "summary.json").is_file(), "the first run never finished"
    assert not (out / "runs" / SECOND / "summary.json").exists(), "the second run was not in flight"
    meta = json.loads((out / "campaign.json").read_text())
    assert meta["status"] == ("running" if how == "SIGKILL" else "interrupted")
    kept = _files(out / "runs" / FIRST)
    killed_at_ns = time.time_ns()

    again = _skysurf(*ARGS, "--out", str(out), "--resume", "--json")
    stdout, err = again.communicate(timeout=300)
    assert again.returncode == 0, err
    report = json.loads(stdout)
    assert (report["flown"], report["resumed"], report["failed"]) == (1, 1, {})
    assert _files(out / "runs" / FIRST) == kept  # kept: the same files, not written again
    flown = _files(out / "runs" / SECOND)
    assert "summary.json" in flown and min(flown.values()) > killed_at_ns  # all new
    assert json.loads((out / "campaign.json").read_text())["status"] == "finished"
    for name in ("runs", "gliders"):
        pd.testing.assert_frame_equal(_table(out, name), _table(uninterrupted, name))
    diff = _diff_folders()
    for run in (FIRST, SECOND):
        assert diff(out / "runs" / run, uninterrupted / "runs" / run) == [], run
    for name in ("flight_time", "updrafts", "targets", "battery"):
        table = f"tables/{name}.csv"
        assert (out / table).read_text() == (uninterrupted / table).read_text(), table
