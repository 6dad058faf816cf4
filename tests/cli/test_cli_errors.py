"""Bad input through the CLI: one line naming the file, exit 2, no traceback, no JSBSim text."""

from __future__ import annotations

import subprocess
import sys

import pytest


def run_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "skysurf", *args], capture_output=True, text=True, timeout=300
    )


def _break_xml(folder):
    p = folder / "phoenix2400.xml"
    p.write_text(p.read_text().replace("</metrics>", "</metricz>"))


def _drop_battery(folder):
    p = folder / "phoenix2400.xml"
    p.write_text(p.read_text().replace('<system file="battery"/>', ""))


def _bad_engine(folder):
    p = folder / "phoenix2400.xml"
    p.write_text(p.read_text().replace('file="phoenix2400_motor"', 'file="no_such_motor"'))


@pytest.mark.parametrize(
    ("edit", "file_part", "words"),
    [
        (_break_xml, "phoenix2400.xml", "malformed XML at line"),
        (_drop_battery, "phoenix2400.xml", "electrical/battery"),
        (_bad_engine, "phoenix2400.xml", "could not load"),
    ],
)
def test_broken_airframe_gives_one_clean_line(airframe_copy, edit, file_part, words):
    folder = airframe_copy(edit=edit)
    r = run_cli("demo", "--aircraft", str(folder))
    assert r.returncode == 2
    assert r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert "Traceback" not in r.stderr and "JSBSim Flight Dynamics" not in r.stderr
    assert str(folder / file_part) in lines[0] and words in lines[0]


def test_missing_airframe_folder(tmp_path):
    r = run_cli("demo", "--aircraft", str(tmp_path / "nowhere"))
    assert r.returncode == 2
    assert r.stdout == ""
    assert r.stderr.strip() == f"skysurf: error: {tmp_path / 'nowhere'}: airframe folder not found"


def test_run_prints_a_table_and_no_jsbsim_text():
    r = run_cli("demo", "--duration-h", "0.034")
    assert r.returncode == 0, r.stderr
    assert "JSBSim Flight Dynamics" not in r.stdout and "startup" not in r.stdout
    assert "alt_m" in r.stdout and "lift_mps" in r.stdout
    assert r.stderr == ""


def test_demo_glides_to_the_thermal_circles_and_climbs():
    from skysurf.demo import thermal_demo

    rows = thermal_demo(duration_s=150.0)
    circling = [r for r in rows if r.phase == "circle"]
    assert rows[0].phase == "glide" and len(circling) > 10
    assert 25.0 <= abs(circling[-1].bank_deg) <= 35.0
    assert circling[-1].alt_m > circling[0].alt_m + 1.5 * (circling[-1].t_s - circling[0].t_s)


def test_renamed_airframe_copy_flies_through_the_cli(airframe_copy):
    folder = airframe_copy("mycopy2400")
    r = run_cli("demo", "--aircraft", str(folder), "--duration-h", "0.017")
    assert r.returncode == 0, r.stderr
    assert "glide" in r.stdout


def test_heavier_copy_polar_through_the_cli(airframe_copy):
    """+20 % mass through --aircraft: stall and min-sink speeds rise by sqrt(1.2) within 5 %."""
    import json
    import math

    def heavier(folder):
        p = folder / "heavy2400.xml"
        p.write_text(
            p.read_text().replace(
                '<emptywt unit="KG"> 1.35 </emptywt>', '<emptywt unit="KG"> 1.62 </emptywt>'
            )
        )

    base = json.loads(run_cli("polar", "--json").stdout)
    heavy_dir = airframe_copy("heavy2400", edit=heavier)
    r = run_cli("polar", "--aircraft", str(heavy_dir), "--json")
    assert r.returncode == 0, r.stderr
    heavy = json.loads(r.stdout)
    for key in ("stall_mps", "min_sink_speed_mps"):
        assert heavy[key] / base[key] / math.sqrt(1.2) == pytest.approx(1.0, abs=0.05)


@pytest.mark.parametrize(
    ("command", "hz", "words"),
    [
        ("polar", "0", "must be positive"),
        ("step-response", "100", "a positive multiple of 60"),
    ],
)
def test_bad_fdm_hz_is_one_line(command, hz, words):
    extra = ("--channel", "roll") if command != "polar" else ()
    r = run_cli(command, *extra, "--fdm-hz", hz)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert "--fdm-hz" in lines[0] and words in lines[0]
