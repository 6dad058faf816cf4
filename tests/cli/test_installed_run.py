"""The installed `skysurf run`, with no arguments, from a folder outside the source tree.

The rest of the suite imports skysurf from the checkout (pytest puts the repository first on
sys.path); this test runs the console script of the environment pytest runs in, with no
PYTHONPATH, in a temporary folder, so that it flies what `pip install .` installed: the
packaged airframe and the bundled default scenario. In CI the package is installed
non-editable, so those come from site-packages.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from skysurf.runfolder import RunFolder, names

RUN_FILES = (names.SCENARIO, names.MANIFEST, *names.TABLES, names.SUMMARY)

WHERE = """
import skysurf
from skysurf.config.loader import bundled_scenarios_dir
from skysurf.fdm.airframe import bundled_aircraft_dir
print(skysurf.__file__)
print(bundled_aircraft_dir())
print(bundled_scenarios_dir())
"""


def _outside_env() -> dict[str, str]:
    return {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}


@pytest.mark.flight
def test_the_installed_skysurf_run_flies_the_default_from_anywhere(tmp_path):
    exe = Path(sys.executable).parent / "skysurf"
    if not exe.is_file():
        pytest.skip(f"no installed skysurf script beside {sys.executable}")
    env = _outside_env()
    where = subprocess.run(
        [sys.executable, "-c", WHERE], cwd=tmp_path, env=env, capture_output=True, text=True
    )
    assert where.returncode == 0, where.stderr
    package, aircraft, scenarios = (Path(line) for line in where.stdout.split())
    if "site-packages" in package.parts:  # a real install (CI): its own data packages
        assert aircraft == package.parent / "aircraft"
        assert scenarios == package.parent / "scenarios"
    assert (scenarios / "paper.toml").is_file()

    # the bundled default, flown for 6 minutes of its hour (the whole hour costs a minute of
    # CI for no more coverage: fresh-check flies it whole, from the README)
    done = subprocess.run(
        [str(exe), "run", "--duration-h", "0.1"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    lines = [x for x in done.stdout.splitlines() if x.startswith("run folder: ")]
    assert len(lines) == 1, done.stdout
    out = tmp_path / lines[0].removeprefix("run folder: ")
    assert out.parent == tmp_path / "runs"  # written where it was started, nowhere else
    assert sorted(p.name for p in out.iterdir()) == sorted(RUN_FILES)

    run = RunFolder.open(out)  # the one reader: a finished folder of this schema version
    summary = run.summary
    assert summary.schema_version == names.SCHEMA_VERSION
    assert summary.status == "ok" and summary.scenario == "default"
    assert summary.n_gliders == 4 and summary.duration_s == pytest.approx(360.0)
    assert [g.status for g in summary.gliders] == ["ok"] * 4
    assert Path(run.manifest["aircraft"]) == aircraft / "phoenix2400"
    assert run.manifest["aircraft_sha256"]
    assert run.scenario.gliders.count == 4
    tel = run.telemetry
    assert sorted(tel.glider_id.unique()) == [1, 2, 3, 4]
    assert tel.t_s.max() == pytest.approx(360.0)
    assert not run.world.empty and not run.events.empty
