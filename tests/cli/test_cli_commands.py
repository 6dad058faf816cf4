"""The run-folder commands through the CLI: run --report, replay, report, campaign."""

from __future__ import annotations

import subprocess
import sys
import xml.etree.ElementTree as ET

from skysurf.analysis.plots import FIGURES
from skysurf.config.loader import bundled_scenarios_dir

QUICK = str(bundled_scenarios_dir() / "quick.toml")
ONE_START = str(bundled_scenarios_dir() / "one_thermal.toml")  # one explicit start: 1 glider


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "skysurf", *args], capture_output=True, text=True, timeout=600
    )


def test_run_report_replay(tmp_path):
    run = tmp_path / "run"
    r = cli("run", QUICK, "--duration-h", "0.1", "--out", str(run), "--quiet", "--report")
    assert r.returncode == 0, r.stderr
    assert (run / "summary.json").is_file() and (run / "report" / "report.md").is_file()
    pngs = {p.stem for p in (run / "report").glob("*.png")}
    assert pngs == {spec.stem for spec in FIGURES} | {"learning"}  # the figures, the curve
    r = cli("replay", str(run))
    assert r.returncode == 0, r.stderr
    head = (run / "replay.acmi").read_text().splitlines()[:2]
    assert head == ["FileType=text/acmi/tacview", "FileVersion=2.2"]
    r = cli("replay", str(run), "--format", "kml")
    assert r.returncode == 0, r.stderr
    ET.parse(run / "tracks.kml")
    r = cli("report", str(run))  # run --report wrote it: refused without --force
    assert r.returncode == 2 and "--force" in r.stderr
    r = cli("report", str(run), "--force")
    assert r.returncode == 0 and "report.md" in r.stdout


def test_replay_of_a_folder_that_is_not_a_run(tmp_path, inproc):
    r = inproc("replay", str(tmp_path))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert str(tmp_path) in r.stderr and "summary.json" in r.stderr


def test_campaign_and_resume(tmp_path):
    out = tmp_path / "camp"
    args = (
        "campaign",
        QUICK,
        "--gliders",
        "1",
        "--strategies",
        "non-cooperative",
        "--seeds",
        "1-2",
        "--duration-h",
        "0.02",
        "--out",
        str(out),
        "--quiet",
    )
    r = cli(*args)
    assert r.returncode == 0, r.stderr
    assert (out / "runs.parquet").is_file() and (out / "tables" / "flight_time.md").is_file()
    r = cli(*args, "--resume")
    assert r.returncode == 0, r.stderr
    assert "2 already finished" in r.stdout


def test_campaign_bad_fleet_is_one_line(tmp_path, inproc):
    r = inproc("campaign", ONE_START, "--gliders", "1-2", "--out", str(tmp_path / "c"), "--quiet")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
