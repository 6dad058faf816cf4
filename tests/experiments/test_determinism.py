"""Determinism everywhere (issue 19, item 4): one seed gives one run folder, bit for bit, for
every registered strategy (the oracle among them), with and without a fault, whichever
executor flies it; a campaign gives one runs.parquet with --workers 1, --workers 2 and Dask.

Each run is flown in a spawned worker (a fresh interpreter with its own hash seed), so a
strategy that depended on the process (hash order, time, an unseeded random stream) would
fly differently in two campaigns. The runs are short (scenarios/quick.toml for 36 s, 2
gliders) to keep CI cheap; glider 2's fault (`lost` at 20 s) falls inside them. Run folders
are compared file by file with tools/compare_runs.py's diff (timestamps, versions, wall
time and the airframe path ignored).
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pandas as pd
import pytest

from skysurf.cooperation.strategies import STRATEGIES
from skysurf.experiments import CampaignSpec, parse_fleet, parse_seeds, run_campaign

pytestmark = pytest.mark.campaign

REPO = Path(__file__).resolve().parents[2]
QUICK = REPO / "scenarios" / "quick.toml"
DURATION_H = 0.01  # 36 s
EVERY_STRATEGY = tuple(STRATEGIES.names())
LOST = '\n[[faults]]\nglider = 2\nat_s = 20.0\nkind = "lost"\nreason = "determinism test"\n'


def _compare_runs():
    spec = importlib.util.spec_from_file_location("compare_runs", REPO / "tools/compare_runs.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("compare_runs", mod)  # its dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


def _campaign(scenario: Path, out: Path, executor: str, workers: int):
    spec = CampaignSpec(
        scenario, parse_fleet("2"), EVERY_STRATEGY, parse_seeds("1"), DURATION_H, out
    )
    result = run_campaign(spec, executor=executor, workers=workers, progress=False)
    assert result.ok and result.n_flown == len(EVERY_STRATEGY), result.failed
    return result


def _table(out: Path, name: str) -> pd.DataFrame:
    df = pd.read_parquet(out / f"{name}.parquet")
    df = df.drop(columns=[c for c in ("wall_s",) if c in df.columns])
    by = ["run_id", "glider_id"] if "glider_id" in df.columns else ["run_id"]
    return df.sort_values(by).reset_index(drop=True)


def _assert_same_campaign(a: Path, b: Path) -> None:
    for name in ("runs", "gliders"):
        pd.testing.assert_frame_equal(_table(a, name), _table(b, name))
    diff = _compare_runs().diff_folders
    runs_a = sorted(p.name for p in (a / "runs").iterdir())
    assert runs_a == sorted(p.name for p in (b / "runs").iterdir())
    for run in runs_a:
        assert diff(a / "runs" / run, b / "runs" / run) == [], run


def test_every_strategy_flies_the_same_runs_with_one_or_two_workers_and_dask(tmp_path):
    """No fault: --workers 1, --workers 2 and a Dask LocalCluster of 2 give the same run
    folders and the same runs.parquet and gliders.parquet (sorted by run id)."""
    one = _campaign(QUICK, tmp_path / "one", "process", 1)
    two = _campaign(QUICK, tmp_path / "two", "process", 2)
    dask = _campaign(QUICK, tmp_path / "dask", "dask", 2)
    assert set(one.runs.strategy) == set(EVERY_STRATEGY) and "oracle" in EVERY_STRATEGY
    assert set(one.runs.status) == {"ok"}
    _assert_same_campaign(one.out_dir, two.out_dir)
    _assert_same_campaign(one.out_dir, dask.out_dir)


def test_every_strategy_flies_the_same_runs_with_a_fault(tmp_path):
    """quick.toml with glider 2 lost at 20 s: each strategy's degraded run is flown the same
    by one worker and by two."""
    scenario = tmp_path / "quick_lost.toml"
    scenario.write_text(QUICK.read_text(encoding="utf-8") + LOST, encoding="utf-8")
    one = _campaign(scenario, tmp_path / "one", "process", 1)
    two = _campaign(scenario, tmp_path / "two", "process", 2)
    assert set(one.runs.status) == {"degraded"}  # every run finished, one glider short
    gl = one.gliders
    lost = gl[gl.glider_id == 2]
    assert len(lost) == len(EVERY_STRATEGY) and set(lost.status) == {"lost"}, lost
    assert set(gl[gl.glider_id == 1].status) == {"ok"}
    _assert_same_campaign(one.out_dir, two.out_dir)
