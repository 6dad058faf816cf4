"""A scenario flies tuned gains: [aircraft] gains_file (a `skysurf tune` gains.toml)."""

from __future__ import annotations

import subprocess
import sys

import pytest

from skysurf.config.loader import bundled_scenarios_dir, load_scenario
from skysurf.errors import InputError
from skysurf.sim.mission import Mission
from skysurf.tuning.gains_io import write_gains

QUICK = bundled_scenarios_dir() / "quick.toml"
TUNED = {"ap/roll-kp": 7.25, "ap/heading-kp": 0.61}


def _scenario_file(tmp_path, gains_line: str):
    text = QUICK.read_text(encoding="utf-8")
    path = tmp_path / "tuned.toml"
    path.write_text(text + f"\n[aircraft]\n{gains_line}\n", encoding="utf-8")
    return path


def test_every_glider_starts_with_the_gains_of_the_file_beside_the_scenario(tmp_path):
    write_gains(tmp_path / "gains.toml", TUNED, {"method": "dlnt"})
    path = _scenario_file(tmp_path, 'gains_file = "gains.toml"')
    mission = Mission(load_scenario(path), path)
    assert len(mission.runs) == 2
    default = Mission(load_scenario(QUICK), QUICK).runs[0].autopilot.gains()
    for gr in mission.runs:
        gains = gr.autopilot.gains()
        assert {k: gains[k] for k in TUNED} == pytest.approx(TUNED)
        assert {k: v for k, v in gains.items() if k not in TUNED} == {
            k: v for k, v in default.items() if k not in TUNED
        }
    assert default["ap/roll-kp"] != pytest.approx(TUNED["ap/roll-kp"])  # a real change


def test_a_missing_or_bad_gains_file_is_one_line_naming_the_file_and_key(tmp_path):
    path = _scenario_file(tmp_path, 'gains_file = "nowhere.toml"')
    with pytest.raises(InputError, match=r"aircraft\.gains_file"):
        Mission(load_scenario(path), path)
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "skysurf",
            "run",
            str(path),
            "--quiet",
            "--out",
            str(tmp_path / "r"),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    assert "tuned.toml" in r.stderr and "aircraft.gains_file" in r.stderr
    (tmp_path / "nowhere.toml").write_text('[autopilot.gains]\n"ap/roll-kq" = 1.0\n')
    with pytest.raises(InputError, match="ap/roll-kq"):
        Mission(load_scenario(path), path)
