"""Bad scenarios through the CLI: one line naming the file and the key, exit 2, no traceback."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from skysurf.config.loader import bundled_scenarios_dir

QUICK = (bundled_scenarios_dir() / "quick.toml").read_text()


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "skysurf", *args], capture_output=True, text=True, timeout=300
    )


def write(tmp_path: Path, name: str, text: str) -> Path:
    p = tmp_path / f"{name}.toml"
    p.write_text(text)
    return p


def one_line_error(r: subprocess.CompletedProcess, path: Path, key: str) -> None:
    assert r.returncode == 2, (r.stdout, r.stderr)
    assert r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert "Traceback" not in r.stderr
    assert str(path) in lines[0] and key in lines[0], lines[0]


@pytest.mark.parametrize("command", ["validate", "run"])
@pytest.mark.parametrize(
    ("name", "text", "key"),
    [
        ("unknown_key", QUICK + "\nbogus_key = 3\n", "bogus_key"),
        ("string_number", QUICK.replace("duration_h = ", 'duration_h = "six" # ', 1), "duration_h"),
        (
            "z_order",
            QUICK + "\n[soaring]\nz_min_m = 1200.0\n"
            if "[soaring]" not in QUICK
            else QUICK.replace("[soaring]", "[soaring]\nz_min_m = 1200.0", 1),
            "z_min_m",
        ),
        (
            "negative_radius",
            QUICK + "\n[[thermals.fixed]]\nx_m = 500.0\ny_m = 500.0\n"
            "radius_m = -40.0\ncore_mps = 2.0\nmature = true\n",
            "radius_m",
        ),
        (
            "outside_roi",
            QUICK.replace(
                "[gliders]",
                "[gliders]\nstart = [{ x_m = 9000.0, y_m = 500.0 }, { x_m = 500.0, y_m = 500.0 }]",
                1,
            ),
            "gliders.start",
        ),
    ],
)
def test_bad_scenario(tmp_path, command, name, text, key, inproc):
    """Through the entry point in this process (a traceback would fail the test); one case
    per command through a real process below."""
    path = write(tmp_path, name, text)
    extra = ["--quiet", "--out", str(tmp_path / "out")] if command == "run" else []
    r = inproc(command, str(path), *extra)
    one_line_error(r, path, key)
    assert not (tmp_path / "out").exists()  # nothing half-written


@pytest.mark.parametrize("command", ["validate", "run"])
def test_bad_scenario_in_a_real_process(tmp_path, command):
    path = write(tmp_path, "unknown_key", QUICK + "\nbogus_key = 3\n")
    extra = ["--quiet", "--out", str(tmp_path / "out")] if command == "run" else []
    one_line_error(cli(command, str(path), *extra), path, "bogus_key")
    assert not (tmp_path / "out").exists()


def test_missing_scenario_file(tmp_path):
    path = tmp_path / "nope.toml"
    r = cli("validate", str(path))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert r.stderr.strip().splitlines() == [r.stderr.strip()]
    assert str(path) in r.stderr and "not found" in r.stderr


def test_unknown_strategy_is_a_clean_error(tmp_path):
    r = cli(
        "run",
        str(bundled_scenarios_dir() / "quick.toml"),
        "--strategy",
        "proposd",
        "--out",
        str(tmp_path / "o"),
        "--quiet",
    )
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "strategy" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert "proposed-rho1" in r.stderr  # it lists the names that exist


def test_validate_accepts_every_bundled_scenario(inproc):
    """Every bundled scenario through the entry point in this process; one through a real
    process too (a process per scenario cost 0.6 s each)."""
    paths = sorted(bundled_scenarios_dir().glob("*.toml"))
    assert len(paths) > 10
    for path in paths:
        r = inproc("validate", str(path))
        assert r.returncode == 0, (path, r.stderr)
        assert f"{path}: ok" in r.stdout
    r = cli("validate", str(paths[0]))
    assert r.returncode == 0, r.stderr
    assert f"{paths[0]}: ok" in r.stdout
