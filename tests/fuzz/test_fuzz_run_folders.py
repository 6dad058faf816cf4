"""Corrupted and truncated run folders given to `report` and `replay`, fuzzed (issue 19,
item 6). One real run folder (quick.toml, 2 gliders, 1 min) is copied and one of its files
damaged: a table's bytes truncated, flipped or emptied, the file removed, or the table itself
damaged (a column removed, renamed or turned to text, NaN or inf in some rows, no rows);
summary.json, manifest.json or scenario.toml damaged as a document (keys removed, renamed,
retyped, out of range, NaN...) or as bytes. The command then writes its output, or exits 2
with one line naming the damaged file (or the folder). Never a traceback.

Budget: replay (ACMI and KML) 150 examples in-process, report 20 in-process (a report that
succeeds draws every figure, ~2 CPU-s), and 2 of each through the CLI in a subprocess;
fixed seeds (derandomize).
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from skysurf.config.loader import bundled_scenarios_dir
from tests.conftest import cli_in_process
from tests.fuzz.conftest import TALLY
from tests.fuzz.mutations import (
    damage,
    damaged_bytes,
    damaged_table,
    fuzz_settings,
    json_dump,
    mutated_doc,
    toml_dump,
    within,
)

pytestmark = pytest.mark.flight  # the pristine folder is flown once, in JSBSim

DOCS = {"summary.json": json_dump, "manifest.json": json_dump, "scenario.toml": toml_dump}


@pytest.fixture(scope="module")
def pristine(tmp_path_factory) -> Path:
    from skysurf.cli import main

    out = tmp_path_factory.mktemp("pristine") / "run"
    args = ["run", str(bundled_scenarios_dir() / "quick.toml"), "--gliders", "2"]
    assert main([*args, "--duration-h", "0.02", "--out", str(out), "--quiet"]) == 0
    return out


def _damaged_folder(draw, pristine: Path, tmp: Path) -> tuple[str, Path, Path]:
    """(kind, the damaged folder, the damaged file)."""
    folder = tmp / "run"
    if folder.exists():
        shutil.rmtree(folder)
    shutil.copytree(pristine, folder)
    name = draw(st.sampled_from(sorted(p.name for p in pristine.iterdir() if p.is_file())))
    target = folder / name
    raw = target.read_bytes()
    if name in DOCS and draw(st.booleans()):
        text = raw.decode("utf-8")
        if name.endswith(".json"):
            doc = json.loads(text)
        else:
            import tomllib

            doc = tomllib.loads(text)
        kind, new = draw(mutated_doc(doc))
        target.write_bytes(damage(draw, kind, new, text, DOCS[name]))
        return f"{name.split('.')[1]}:{kind}", folder, target
    if name.endswith(".parquet") and draw(st.booleans()):
        import pandas as pd

        kind, df = draw(damaged_table(pd.read_parquet(target)))
        df.to_parquet(target)
        return f"parquet:{kind}", folder, target
    kind, new = draw(damaged_bytes(raw))
    if new is None:
        target.unlink()
    else:
        target.write_bytes(new)
    return f"{name.split('.')[1]}:{kind}", folder, target


def _check(code: int, err: str, folder: Path, target: Path, what: str, kind: str) -> None:
    assert "Traceback" not in err, err
    assert code in (0, 2), err
    if code == 2:
        lines = err.strip().splitlines()
        assert len(lines) == 1, err
        line = lines[0].removeprefix("skysurf: error: ")
        assert line.startswith(str(folder)), line  # the folder or a file in it
        TALLY.add(what, kind, "clean")
    else:
        TALLY.add(what, kind, "valid")


def _in_process(argv: list[str]) -> tuple[int, str]:
    """`skysurf` in this process: its exit code and what it wrote to stderr."""
    with within(60):
        r = cli_in_process(*argv)
    return r.returncode, r.stderr


@fuzz_settings(150)
@given(data=st.data())
def test_replay_of_a_damaged_run_folder_writes_or_exits_2(pristine, data, tmp_path_factory):
    tmp = tmp_path_factory.getbasetemp() / "fuzz-replay"
    tmp.mkdir(exist_ok=True)
    kind, folder, target = _damaged_folder(data.draw, pristine, tmp)
    fmt = data.draw(st.sampled_from(["acmi", "kml"]))
    code, err = _in_process(["replay", str(folder), "--format", fmt, "--force"])
    _check(code, err, folder, target, "replay", kind)


@fuzz_settings(20)
@given(data=st.data())
def test_report_of_a_damaged_run_folder_writes_or_exits_2(pristine, data, tmp_path_factory):
    tmp = tmp_path_factory.getbasetemp() / "fuzz-report"
    tmp.mkdir(exist_ok=True)
    kind, folder, target = _damaged_folder(data.draw, pristine, tmp)
    code, err = _in_process(["report", str(folder), "--force"])
    _check(code, err, folder, target, "report", kind)


@fuzz_settings(2)
@given(data=st.data())
def test_report_and_replay_of_a_damaged_folder_through_the_cli(pristine, data, tmp_path_factory):
    tmp = tmp_path_factory.getbasetemp() / "fuzz-folder-cli"
    tmp.mkdir(exist_ok=True)
    kind, folder, target = _damaged_folder(data.draw, pristine, tmp)
    for command in ("replay", "report"):
        r = subprocess.run(
            [sys.executable, "-m", "skysurf", command, str(folder), "--force"],
            capture_output=True,
            text=True,
            timeout=300,
        )
        _check(r.returncode, r.stderr, folder, target, f"{command}-cli", kind)
