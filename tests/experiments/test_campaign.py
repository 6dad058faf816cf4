"""Campaigns: the process pool and Dask through one executor path, resume, failures, tables.

The campaign is small: scenarios/quick.toml for 72 s (duration_h 0.02), fleets 1-2, the
two strategies flown today, seeds 1-2 -> 8 runs of the JSBSim airframe.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from skysurf.cli.campaign import campaign_cli
from skysurf.errors import InputError, SkysurfError
from skysurf.experiments import (
    CampaignSpec,
    parse_fleet,
    parse_seeds,
    parse_strategies,
    run_campaign,
    run_id,
)
from skysurf.experiments.tables import (
    battery_table,
    flight_time_table,
    load_campaign,
    seen_by_several,
    strategy_order,
    targets_table,
    updrafts_table,
)

REPO = Path(__file__).resolve().parents[2]
QUICK = REPO / "scenarios" / "quick.toml"
STRATEGIES = ("non-cooperative", "zero-knowledge")
N_RUNS = 2 * 2 * 2


def _spec(out: Path, strategies=STRATEGIES, fleet="1-2", seeds=2) -> CampaignSpec:
    return CampaignSpec(QUICK, parse_fleet(fleet), strategies, parse_seeds(seeds), 0.02, out)


def _summaries(out: Path) -> dict[str, dict]:
    """Every run's summary.json without its timing."""
    found = {}
    for p in sorted((out / "runs").glob("*/summary.json")):
        s = json.loads(p.read_text())
        s.pop("wall_s")
        found[p.parent.name] = s
    return found


def _mtimes(out: Path) -> dict[str, int]:
    return {p.parent.name: p.stat().st_mtime_ns for p in (out / "runs").glob("*/summary.json")}


def _untimed(df: pd.DataFrame) -> pd.DataFrame:
    return df.drop(columns="wall_s").reset_index(drop=True)


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    spec = _spec(tmp_path_factory.mktemp("campaign") / "c")
    return run_campaign(spec, executor="process", workers=2, progress=False)


# ---- parsing and the spec ---------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "expected"),
    [("2-6", (2, 3, 4, 5, 6)), ("2,4", (2, 4)), ("3", (3,)), ("4,2-3,3", (2, 3, 4)), (5, (5,))],
)
def test_parse_fleet(text, expected):
    assert parse_fleet(text) == expected


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("", "empty"),
        ("2-", "not a number"),
        ("a", "not a number"),
        ("0-2", "at least 1"),
        ("6-2", "goes down"),
        ("2,,3", "empty"),
    ],
)
def test_parse_fleet_errors(text, match):
    with pytest.raises(ValueError, match=match):
        parse_fleet(text)


def test_parse_strategies():
    from skysurf.cooperation.strategies import campaign_strategies

    assert parse_strategies("all") == campaign_strategies()
    assert campaign_strategies() == (
        "proposed-rho1",
        "proposed-rho0",
        "semi-cooperative",
        "non-cooperative",
        "zero-knowledge",
        "flock",
    )
    assert parse_strategies("zero-knowledge,non-cooperative") == STRATEGIES[::-1]
    assert parse_strategies("proposed,proposed-rho1") == ("proposed-rho1",)
    assert parse_strategies("all,oracle")[-1] == "oracle"
    with pytest.raises(ValueError, match="unknown strategy 'bogus'"):
        parse_strategies("non-cooperative,bogus")
    with pytest.raises(ValueError, match="empty"):
        parse_strategies("non-cooperative,")


def test_parse_seeds_and_run_ids():
    assert parse_seeds(3) == (1, 2, 3)
    assert parse_seeds("2") == (1, 2)
    for bad in (0, -1, "x", "1.5"):
        with pytest.raises(ValueError, match="seeds"):
            parse_seeds(bad)
    assert run_id("non-cooperative", 4, 2) == "s-non-cooperative_g4_seed2"
    spec = _spec(Path("out"))
    ids = [t.run_id for t in spec.tasks()]
    assert len(ids) == len(set(ids)) == N_RUNS
    assert ids[0] == "s-non-cooperative_g1_seed1"
    assert all(t.run_dir.parent == (Path("out") / "runs").resolve() for t in spec.tasks())


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"fleet": ()}, "fleet"),
        ({"fleet": (0,)}, "fleet"),
        ({"seeds": ()}, "seeds"),
        ({"strategies": ("a/b",)}, "strategies"),
        ({"strategies": ("x", "x")}, "repeated"),
        ({"duration_h": 0.0}, "duration_h"),
    ],
)
def test_spec_rejects(kwargs, match):
    base = {"scenario": QUICK, "fleet": (1,), "strategies": STRATEGIES, "seeds": (1,)}
    with pytest.raises(ValueError, match=match):
        CampaignSpec(**{**base, **kwargs})


def test_importing_the_campaign_loads_no_numpy():
    """Spawned workers import this module before their BLAS/OpenMP limits are set."""
    code = (
        "import sys, skysurf.experiments.campaign\n"
        "assert 'numpy' not in sys.modules and 'pandas' not in sys.modules"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


# ---- the process pool ---------------------------------------------------------------------


def test_process_pool_completes_every_run(campaign):
    out = campaign.out_dir
    assert campaign.ok and campaign.n_flown == N_RUNS and campaign.n_resumed == 0
    runs, gliders = load_campaign(out)
    assert len(runs) == N_RUNS and set(runs.status) == {"ok"}
    assert list(runs.run_id) == [t.run_id for t in campaign.spec.tasks()]
    assert len(gliders) == runs.n_gliders.sum()
    assert set(_summaries(out)) == set(runs.run_id)
    for row in runs.itertuples():
        s = json.loads((out / "runs" / row.run_id / "summary.json").read_text())
        assert (s["strategy"], s["n_gliders"], s["seed"]) == (row.strategy, row.n_gliders, row.seed)
        assert s["duration_s"] == pytest.approx(72.0)
        assert s["F1"] == row.F1 and row.targets_detected_unique == s["targets_detected_unique"]
    meta = json.loads((out / "campaign.json").read_text())
    assert meta["status"] == "finished" and meta["n_finished"] == N_RUNS
    assert meta["fleet"] == [1, 2] and meta["seeds"] == [1, 2]
    for name in ("flight_time", "updrafts", "targets", "battery"):
        assert (out / "tables" / f"{name}.csv").is_file()
        assert (out / "tables" / f"{name}.md").is_file()
    # a second campaign into the same folder without resume is refused
    with pytest.raises(InputError, match="resume"):
        run_campaign(campaign.spec, progress=False)


def test_resume_flies_nothing_then_only_the_killed_run(campaign, tmp_path):
    out = tmp_path / "c"
    shutil.copytree(campaign.out_dir, out, copy_function=shutil.copy2)
    spec = _spec(out)
    before = _mtimes(out)
    again = run_campaign(spec, workers=2, resume=True, progress=False)
    assert again.n_flown == 0 and again.n_resumed == N_RUNS
    assert _mtimes(out) == before
    pd.testing.assert_frame_equal(again.runs, campaign.runs)
    pd.testing.assert_frame_equal(again.gliders, campaign.gliders)

    killed = "s-zero-knowledge_g2_seed1"
    (out / "runs" / killed / "summary.json").unlink()  # killed after its other files
    third = run_campaign(spec, workers=2, resume=True, progress=False)
    assert third.n_flown == 1 and third.n_resumed == N_RUNS - 1
    after = _mtimes(out)
    assert set(after) == set(before)
    assert {k for k in after if after[k] != before[k]} == {killed}
    pd.testing.assert_frame_equal(_untimed(third.runs), _untimed(campaign.runs))
    assert _summaries(out) == _summaries(campaign.out_dir)


def test_resume_refuses_another_scenario(campaign, tmp_path):
    out = tmp_path / "c"
    shutil.copytree(campaign.out_dir, out)
    with pytest.raises(InputError, match="duration_h"):
        run_campaign(
            CampaignSpec(QUICK, (1,), STRATEGIES, (1,), 0.03, out), resume=True, progress=False
        )


# ---- Dask ---------------------------------------------------------------------------------


def test_dask_local_cluster_gives_the_same_runs(campaign, tmp_path):
    """dask[distributed] is installed in CI: this test never skips."""
    out = tmp_path / "dask"
    result = run_campaign(_spec(out), executor="dask", workers=2, progress=False)
    assert result.ok and result.n_flown == N_RUNS
    pd.testing.assert_frame_equal(_untimed(result.runs), _untimed(campaign.runs))
    pd.testing.assert_frame_equal(result.gliders, campaign.gliders)
    assert _summaries(out) == _summaries(campaign.out_dir)


def _start(args: list[str], log: Path) -> subprocess.Popen:
    dask_cli = Path(sys.executable).with_name("dask")  # what `pip install skysurf[dask]` puts
    assert dask_cli.is_file(), f"no dask command beside {sys.executable}"
    with open(log, "w") as fh:
        return subprocess.Popen([str(dask_cli), *args], stdout=fh, stderr=subprocess.STDOUT)


def test_a_real_dask_cluster_gives_the_same_runs(campaign, tmp_path):
    """As a user with a cluster: `dask scheduler`, two `dask worker` processes, and
    `skysurf campaign --executor dask --address`; its runs equal the process pool's."""
    import distributed

    sched_file = tmp_path / "scheduler.json"
    procs = [
        _start(
            ["scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
             "--scheduler-file", str(sched_file)],
            tmp_path / "scheduler.log",
        )
    ]  # fmt: skip
    try:
        for _ in range(600):
            if sched_file.is_file() and sched_file.stat().st_size:
                break
            assert procs[0].poll() is None, (tmp_path / "scheduler.log").read_text()
            time.sleep(0.1)
        address = json.loads(sched_file.read_text())["address"]
        for k in range(2):
            procs.append(
                _start(
                    ["worker", address, "--nthreads", "1", "--no-dashboard",
                     "--name", f"w{k}"],
                    tmp_path / f"worker{k}.log",
                )
            )  # fmt: skip
        with distributed.Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=120)
        out = tmp_path / "cluster"
        r = subprocess.run(
            [sys.executable, "-m", "skysurf", "campaign", str(QUICK), "--gliders", "1",
             "--strategies", ",".join(STRATEGIES), "--seeds", "1-2", "--duration-h", "0.02",
             "--executor", "dask", "--address", address, "--out", str(out), "--quiet"],
            capture_output=True, text=True, timeout=600,
        )  # fmt: skip
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
    assert r.returncode == 0, r.stderr
    flown = _summaries(out)
    assert len(flown) == 2 * 2
    pool = _summaries(campaign.out_dir)
    assert flown == {k: pool[k] for k in flown}


# ---- failures -----------------------------------------------------------------------------


def test_a_failing_run_is_recorded_and_the_others_finish(tmp_path):
    out = tmp_path / "c"
    spec = CampaignSpec(QUICK, (1,), ("zero-knowledge", "no-such-strategy"), (1,), 0.02, out)
    result = run_campaign(spec, workers=2, progress=False)
    assert not result.ok
    by_id = {r.run_id: r for r in result.records}
    good, bad = by_id["s-zero-knowledge_g1_seed1"], by_id["s-no-such-strategy_g1_seed1"]
    assert good.status == "ok" and good.error is None
    assert bad.status == "error" and "InputError" in bad.error and "strategy" in bad.error
    runs, _ = load_campaign(out)
    assert dict(zip(runs.run_id, runs.status, strict=True)) == {
        good.run_id: "ok",
        bad.run_id: "error",
    }
    assert (out / "runs" / good.run_id / "summary.json").is_file()
    assert not (out / "runs" / bad.run_id / "summary.json").exists()
    assert "error" in json.loads((out / "runs" / bad.run_id / "error.json").read_text())
    ft = pd.read_csv(out / "tables" / "flight_time.csv")
    assert list(ft.strategy) == ["zero-knowledge"]
    # resume retries the failed run only
    again = run_campaign(spec, workers=1, resume=True, progress=False)
    assert again.n_flown == 1 and again.n_resumed == 1 and len(again.failed) == 1


# ---- tables -------------------------------------------------------------------------------


def test_flight_time_table_matches_the_glider_rows(campaign):
    runs, gliders = load_campaign(campaign.out_dir)
    ft = flight_time_table(runs, gliders)
    assert list(zip(ft.strategy, ft.n_gliders, strict=True)) == [
        (s, n) for s in STRATEGIES for n in (1, 2)
    ]
    for row in ft.itertuples():
        g = gliders[(gliders.strategy == row.strategy) & (gliders.n_gliders == row.n_gliders)]
        assert row.n_runs == 2 and row.n_glider_missions == 2 * row.n_gliders == len(g)
        assert row.climb_min_mean == pytest.approx(g.thermal_climb_s.mean() / 60)
        assert row.motor_min_max == pytest.approx(g.engine_s.max() / 60)
        assert row.motor_pct_mean == pytest.approx(100 * g.engine_s.mean() / 72.0)
    csv = pd.read_csv(campaign.out_dir / "tables" / "flight_time.csv")
    assert len(csv) == len(ft)
    md = (campaign.out_dir / "tables" / "flight_time.md").read_text()
    assert "| gliders | non-cooperative | zero-knowledge |" in md


def _synthetic():
    runs = pd.DataFrame(
        {
            "run_id": ["a", "b", "c", "d", "e"],
            "strategy": ["oracle", "oracle", "zero-knowledge", "proposed-rho1", "zero-knowledge"],
            "n_gliders": [2, 2, 2, 2, 2],
            "seed": [1, 2, 1, 1, 2],
            "status": ["ok", "ok", "degraded", "ok", "error"],
            "duration_s": [600.0] * 5,
            "updrafts_spawned": [10, 20, 10, 10, None],
            "updrafts_detected": [5, 10, 2, 4, None],
            "updrafts_exploited": [5, 5, 1, 2, None],
            "targets_spawned": [40, 40, 40, 40, None],
            "targets_detected_unique": [20, 10, 4, 8, None],
        }
    )
    gl = []
    for rid, climb, motor, left in (
        ("a", (60, 180), (0, 0), (1.0, 0.9)),
        ("b", (120, 240), (60, 0), (0.8, 1.0)),
        ("c", (0, 30), (120, 60), (0.5, 0.7)),
        ("d", (90, 90), (30, 30), (0.9, 0.9)),
    ):
        for k in range(2):
            gl.append(
                {
                    "run_id": rid,
                    "glider_id": k + 1,
                    "thermal_climb_s": climb[k],
                    "engine_s": motor[k],
                    "battery_remaining_frac": left[k],
                    "battery_used_wh": 50 * (1 - left[k]),
                }
            )
    gliders = pd.DataFrame(gl).merge(runs[["run_id", "strategy", "n_gliders", "seed"]])
    return runs, gliders


def test_tables_on_known_numbers():
    runs, gliders = _synthetic()
    assert strategy_order(["oracle", "zero-knowledge", "x", "proposed-rho1"]) == [
        "proposed-rho1",
        "zero-knowledge",
        "oracle",
        "x",
    ]
    ft = flight_time_table(runs, gliders).set_index("strategy")
    assert list(ft.index) == ["proposed-rho1", "zero-knowledge", "oracle"]  # oracle beside
    assert ft.loc["oracle", "climb_min_mean"] == pytest.approx(150 / 60)
    assert ft.loc["oracle", "climb_min_min"] == pytest.approx(1.0)
    assert ft.loc["oracle", "climb_min_max"] == pytest.approx(4.0)
    assert ft.loc["oracle", "climb_pct_mean"] == pytest.approx(25.0)
    assert ft.loc["zero-knowledge", "n_runs"] == 1  # the failed run is left out
    assert ft.loc["zero-knowledge", "motor_pct_max"] == pytest.approx(20.0)
    up = updrafts_table(runs).set_index("strategy")
    assert up.loc["oracle", "updrafts_detected_mean"] == pytest.approx(7.5)
    assert up.loc["oracle", "detected_pct_mean"] == pytest.approx(50.0)
    assert up.loc["oracle", "exploited_pct_of_detected_mean"] == pytest.approx(75.0)
    bt = battery_table(runs, gliders).set_index("strategy")
    assert bt.loc["zero-knowledge", "remaining_pct_mean"] == pytest.approx(60.0)
    tt = targets_table(runs).set_index("strategy")
    assert tt.loc["oracle", "detected_mean"] == pytest.approx(15.0)
    assert tt.loc["oracle", "detected_per_glider_mean"] == pytest.approx(7.5)
    assert tt["seen_by_several_mean"].isna().all()  # neither a column nor run folders


def test_targets_seen_by_several_from_the_run_folders(tmp_path):
    runs, _ = _synthetic()
    det = pd.DataFrame(
        {
            "t_s": [1.0, 2.0, 3.0, 4.0, 5.0],
            "glider_id": [1, 2, 1, 2, 1],
            "target_id": [7, 7, 8, 9, 9],
        }
    )
    for rid in runs.run_id:
        (tmp_path / "runs" / rid).mkdir(parents=True)
        det.to_parquet(tmp_path / "runs" / rid / "detections.parquet")
    assert list(seen_by_several(runs, tmp_path)) == [2.0] * 5
    with_col = runs.assign(targets_seen_by_several=[1, 1, 1, None, None])
    assert list(seen_by_several(with_col, tmp_path)) == [1.0, 1.0, 1.0, 2.0, 2.0]
    tt = targets_table(runs, tmp_path).set_index("strategy")
    assert tt.loc["oracle", "seen_by_several_mean"] == pytest.approx(2.0)


# ---- the command-line helper --------------------------------------------------------------


def _args(**kw) -> argparse.Namespace:
    base = {
        "scenario": str(QUICK),
        "gliders": "1-2",
        "strategies": ",".join(STRATEGIES),
        "seeds": "1-2",
        "duration_h": 0.02,
        "out": None,
        "executor": "process",
        "address": None,
        "resume": False,
    }
    return argparse.Namespace(**{**base, **kw})


def test_campaign_cli_prints_a_summary(campaign, tmp_path, capsys):
    out = tmp_path / "c"
    shutil.copytree(campaign.out_dir, out)
    assert campaign_cli(_args(out=str(out), resume=True)) == 0
    text = capsys.readouterr().out
    assert f"{N_RUNS} runs: 0 flown, {N_RUNS} already finished, 0 failed" in text
    assert "non-cooperative" in text and "zero-knowledge" in text and "F1" in text
    with pytest.raises(InputError, match="--gliders"):
        campaign_cli(_args(out=str(out), gliders="3-1"))
    with pytest.raises(SkysurfError, match="--strategies: unknown strategy 'bogus'"):
        campaign_cli(_args(out=str(out), strategies="bogus"))


def test_tables_when_every_run_failed(tmp_path):
    from skysurf.experiments.tables import campaign_tables, summary_text, write_tables

    runs = pd.DataFrame(
        {
            "run_id": ["a"],
            "strategy": ["oracle"],
            "n_gliders": [2],
            "seed": [1],
            "status": ["error"],
            "error": ["boom"],
            "wall_s": [0.1],
        }
    )
    gliders = pd.DataFrame(columns=["run_id", "strategy", "n_gliders", "seed", "glider_id"])
    for table in campaign_tables(runs, gliders).values():
        assert table.empty and list(table.columns[:2]) == ["strategy", "n_gliders"]
    assert "oracle" in summary_text(runs, gliders)
    runs.to_parquet(tmp_path / "runs.parquet")
    gliders.to_parquet(tmp_path / "gliders.parquet")
    write_tables(tmp_path)
    assert "No finished runs" in (tmp_path / "tables" / "flight_time.md").read_text()


@pytest.mark.parametrize("how", ["SIGTERM", "SIGKILL"])
def test_a_killed_campaign_stops_its_workers(tmp_path, how):
    """SIGTERM (kill, a batch scheduler) takes the Ctrl-C path: the workers are stopped and
    campaign.json records the campaign as interrupted. After SIGKILL (nothing runs in the
    campaign any more) the workers end themselves. Neither leaves them flying orphaned runs."""
    import os
    import signal
    import time

    psutil = pytest.importorskip("psutil")  # comes with the dask extra, which CI installs
    out = tmp_path / "killed"
    args = ["campaign", str(QUICK), "--gliders", "2", "--strategies", "non-cooperative"]
    args += ["--seeds", "1-2", "--duration-h", "6", "--workers", "2", "--out", str(out), "--quiet"]
    proc = subprocess.Popen(
        [sys.executable, "-m", "skysurf", *args],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONWARNINGS": "ignore"},
    )
    parent = psutil.Process(proc.pid)

    def flying() -> list:
        kids = [c for c in parent.children(recursive=True) if "spawn_main" in " ".join(c.cmdline())]
        return kids if len(kids) == 2 and all(c.cpu_times().user > 2.0 for c in kids) else []

    deadline = time.monotonic() + 120.0
    while time.monotonic() < deadline and not (workers := flying()):
        time.sleep(0.2)
    assert workers, "no worker was flying when the campaign was terminated"
    proc.send_signal(getattr(signal, how))
    _, err = proc.communicate(timeout=60)
    _, alive = psutil.wait_procs(workers, timeout=10)
    assert not alive
    if how == "SIGTERM":
        assert proc.returncode == 130 and "interrupted" in err
        meta = json.loads((out / "campaign.json").read_text())
        assert meta["status"] == "interrupted" and meta["n_finished"] == 0
