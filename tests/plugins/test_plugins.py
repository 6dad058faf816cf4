"""Strategies from outside skysurf: one installed as a package with an entry point in the
group ``skysurf.strategies`` (tests/plugins/skysurf_example_strategy), one registered by a
script with `register_strategy()`. Each is found by the installed `skysurf` in a subprocess,
passes the conformance check, and flies in `skysurf run` and `skysurf campaign`."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
QUICK = REPO / "scenarios" / "quick.toml"
SKYSURF = Path(sys.executable).with_name("skysurf")  # the installed command


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """The example plug-in installed (pip, no dependencies) into a folder of its own."""
    root = tmp_path_factory.mktemp("plugin")
    src = root / "src"
    shutil.copytree(HERE / "skysurf_example_strategy", src)  # builds leave the tree clean
    target = root / "site"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "--quiet",
            "--no-deps",
            "--no-build-isolation",
            "--target",
            str(target),
            str(src),
        ],
        check=True,
        capture_output=True,
    )
    return target


def _env(*paths: Path) -> dict[str, str]:
    env = dict(os.environ)
    parts = [*map(str, paths), str(REPO), env.get("PYTHONPATH", "")]
    env["PYTHONPATH"] = os.pathsep.join(p for p in parts if p)
    return env


def _run(cmd: list, env: dict, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(c) for c in cmd], env=env, cwd=cwd, capture_output=True, text=True, timeout=900
    )


def _fly(cmd: list, env: dict, tmp_path: Path, name: str) -> None:
    """`run` and a tiny `campaign` with the strategy `name`; both must fly it."""
    run_dir = tmp_path / "run"
    args = ["run", QUICK, "--strategy", name, "--gliders", "2", "--duration-h", "0.05"]
    r = _run([*cmd, *args, "--out", run_dir, "--quiet"], env, tmp_path)
    assert r.returncode == 0, r.stderr
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["strategy"] == name and summary["status"] == "ok"
    assert summary["F2"] > 0.0
    camp = tmp_path / "campaign"
    args = ["campaign", QUICK, "--strategies", f"{name},non-cooperative", "--gliders", "1"]
    args += ["--seed", "1", "--duration-h", "0.03", "--workers", "2", "--out", camp]
    r = _run([*cmd, *args, "--quiet"], env, tmp_path)
    assert r.returncode == 0, r.stderr
    runs = pd.read_parquet(camp / "runs.parquet")
    assert set(runs.strategy) == {name, "non-cooperative"}
    assert (runs.status == "ok").all(), runs[["strategy", "status", "error"]]


def test_an_installed_plugin_is_found_through_its_entry_point_and_flies(site, tmp_path):
    env = _env(site)
    code = (
        "from skysurf.cooperation.strategies import STRATEGIES, check_strategy; "
        "check_strategy(STRATEGIES['best-glide']); print(','.join(STRATEGIES.names()))"
    )
    r = _run([sys.executable, "-c", code], env, tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().split(",")[-1] == "best-glide"  # after the built-ins
    _fly([SKYSURF], env, tmp_path, "best-glide")


def test_a_strategy_registered_by_a_script_flies(tmp_path):
    script = HERE / "register_choosy.py"
    env = _env()
    code = (
        f"import runpy; runpy.run_path({str(script)!r}); "
        "from skysurf.cooperation.strategies import STRATEGIES, check_strategy; "
        "check_strategy(STRATEGIES['choosy']); print(','.join(STRATEGIES.names()))"
    )
    r = _run([sys.executable, "-c", code], env, tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().split(",")[-1] == "choosy"
    _fly([sys.executable, script], env, tmp_path, "choosy")


def test_an_unknown_strategy_is_one_line_listing_the_registered_names(site, tmp_path):
    r = _run([SKYSURF, "run", QUICK, "--strategy", "nope"], _env(site), tmp_path)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    from skysurf.cooperation.strategies import STRATEGIES

    built_in = ", ".join(STRATEGIES.names())  # this process has no plug-in
    assert f"unknown strategy 'nope'; registered: {built_in}, best-glide" in lines[0]
