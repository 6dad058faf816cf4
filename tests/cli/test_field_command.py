"""`skysurf field`: the updraft field drawn from a scenario without flying it, with a
vertical section for the altitude-dependent models; bad input is one line, exit 2; and the
run report carries both when the model is not the default."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from skysurf.config.loader import bundled_scenarios_dir

SCEN = bundled_scenarios_dir()


def _skysurf(*args, cwd):
    return subprocess.run(
        [sys.executable, "-m", "skysurf", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
    )


def test_field_draws_the_map_and_a_section_for_allen(tmp_path):
    r = _skysurf(
        "field", str(SCEN / "allen.toml"), "--at", "900", "--out", "f", "--json", cwd=tmp_path
    )
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["live_thermals"] > 60
    assert sorted(p.rsplit("/", 1)[-1] for p in out["files"]) == ["field-section.png", "field.png"]
    assert (tmp_path / "f" / "field-section.png").stat().st_size > 10_000


def test_field_of_an_altitude_free_model_has_no_section(tmp_path, inproc):
    r = inproc(
        "field", str(SCEN / "sources.toml"), "--thermal-model", "gaussian", "--json", cwd=tmp_path
    )
    assert r.returncode == 0, r.stderr
    assert [p.rsplit("/", 1)[-1] for p in json.loads(r.stdout)["files"]] == ["field.png"]


@pytest.mark.parametrize(
    ("args", "key"),
    [(("--at", "-1"), "--at"), (("--thermal-model", "nope"), "--thermal-model")],
)
def test_field_bad_input_is_one_line_exit_2(tmp_path, args, key, inproc):
    r = inproc("field", str(SCEN / "allen.toml"), *args, cwd=tmp_path)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and key in lines[0], r.stderr


@pytest.mark.flight
def test_the_run_report_draws_the_field_for_a_non_default_model(tmp_path):
    r = _skysurf(
        "run",
        str(SCEN / "ardupilot_sitl.toml"),
        "--duration-h",
        "0.02",
        "--quiet",
        "--report",
        "--out",
        "run",
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    report = (tmp_path / "run" / "report" / "report.md").read_text()
    assert "field.png" in report and (tmp_path / "run" / "report" / "field.png").is_file()
    assert "field-section.png" not in report  # the Gaussian does not depend on altitude
