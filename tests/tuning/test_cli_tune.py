"""`skysurf tune` writes gains, history and a plot; bad arguments end in one line, exit 2."""

from __future__ import annotations

import json
import subprocess
import sys

import pandas as pd

from skysurf.tuning.gains_io import load_gains


def run_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "skysurf", *args], capture_output=True, text=True, timeout=600
    )


def test_tune_writes_its_folder(tmp_path):
    out = tmp_path / "t"
    proc = run_cli(
        "tune",
        "--channel",
        "roll",
        "--method",
        "dlnt",
        "--budget",
        "6",
        "--seed",
        "2",
        "--out",
        str(out),
    )
    assert proc.returncode == 0, proc.stderr
    assert "held-out reference" in proc.stdout + proc.stderr
    gains = load_gains(out / "gains.toml")
    assert set(gains) == {"ap/roll-kp", "ap/roll-ki", "ap/roll-kd"}
    hist = pd.read_parquet(out / "history.parquet")
    assert len(hist) == 6 and "aggregate" in hist
    summary = json.loads((out / "summary.json").read_text())
    assert summary["steps_ok"] and summary["episodes"] == 6
    assert summary["best_gains"] == gains
    assert (out / "response.png").stat().st_size > 10_000
    assert not list(out.glob(".*"))  # no temporary files left


def test_cli_channels_are_the_autopilot_channels():
    from skysurf.cli import names
    from skysurf.tuning.space import CHANNELS

    assert names.channels().names() == CHANNELS


def test_bad_budget_is_one_line(tmp_path):
    proc = run_cli("tune", "--budget", "0", "--out", str(tmp_path / "x"))
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "--budget" in lines[0] and "Traceback" not in proc.stderr
