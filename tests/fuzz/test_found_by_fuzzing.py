"""The bad inputs the fuzzers found, each pinned as it was found (so a fix cannot regress
when the fuzzers' draws change): one clean line naming the file and the key, never a
traceback or a hang."""

from __future__ import annotations

import dataclasses
import shutil

import pandas as pd
import pytest

from skysurf.config.loader import bundled_scenarios_dir, load_scenario, parse_scenario
from skysurf.errors import InputError
from skysurf.fdm.airframe import bundled_aircraft_dir, load_metadata
from skysurf.runfolder.folder import RunFolder, read_table
from skysurf.runfolder.rows import EventRow, WorldRow
from skysurf.tuning.gains_io import load_gains
from tests.fuzz.mutations import within

QUICK = bundled_scenarios_dir() / "quick.toml"
AIRFRAME_TOML = bundled_aircraft_dir() / "phoenix2400" / "airframe.toml"


def _quick(**top) -> dict:
    data = load_scenario(QUICK).model_dump()
    for key, value in top.items():
        section, _, field = key.partition("__")
        if field:
            data[section][field] = value
        else:
            data[key] = value
    return data


@pytest.mark.parametrize(
    ("change", "key"),
    [
        ({"region__polygon_m": [[0.0, -1e308], [2000.0, 0.0], [2000.0, 2000.0]]}, "region"),
        ({"gliders__count": 10**30}, "gliders.count"),
        ({"duration_h": 1e308}, "duration_h"),
    ],
    ids=["vertex-1e308", "count-1e30", "duration-1e308"],
)
def test_a_scenario_the_fuzzer_broke(change, key):
    with within(5), pytest.raises(InputError) as err:
        parse_scenario(_quick(**change), "found.toml")
    assert err.value.key.startswith(key) and "\n" not in str(err.value)


def test_a_non_utf8_or_infinite_airframe_toml(tmp_path):
    bad = tmp_path / "airframe.toml"
    bad.write_bytes(b"\xff" + AIRFRAME_TOML.read_bytes())
    with pytest.raises(InputError, match="not a UTF-8 text file"):
        load_metadata(bad)
    text = AIRFRAME_TOML.read_text(encoding="utf-8")
    assert "capacity_wh = 50.0" in text
    bad.write_text(text.replace("capacity_wh = 50.0", "capacity_wh = inf"), encoding="utf-8")
    with pytest.raises(InputError) as err:
        load_metadata(bad)
    assert err.value.key == "battery.capacity_wh" and "finite" in str(err.value)


@pytest.mark.parametrize(
    ("raw", "key"),
    [
        (b"\xff[autopilot.gains]\n", None),
        (b"autopilot = 3\n", "autopilot"),
        (b'[tuning]\nmethod = "dlnt"\n', "autopilot.gains"),
    ],
    ids=["non-utf8", "autopilot-not-a-table", "no-gains"],
)
def test_a_gains_file_the_fuzzer_broke(tmp_path, raw, key):
    path = tmp_path / "gains.toml"
    path.write_bytes(raw)
    with pytest.raises(InputError) as err:
        load_gains(path)
    assert err.value.key == key and str(err.value).startswith(f"{path}: ")


def test_validate_reads_the_airframe_and_the_gains_file(tmp_path, capsys):
    from skysurf.cli import main

    assert main(["validate", str(QUICK), "--aircraft", str(tmp_path / "nowhere")]) == 2
    assert "aircraft.folder" in capsys.readouterr().err
    folder = tmp_path / "phoenix2400"
    shutil.copytree(AIRFRAME_TOML.parent, folder)
    (folder / "airframe.toml").write_bytes(b"\xff")
    assert main(["validate", str(QUICK), "--aircraft", str(folder)]) == 2
    assert f"{folder / 'airframe.toml'}: not a UTF-8" in capsys.readouterr().err
    (tmp_path / "tuned").mkdir()  # away from the broken airframe copy, found beside first
    scenario = tmp_path / "tuned" / "tuned.toml"
    scenario.write_text(QUICK.read_text() + '\n[aircraft]\ngains_file = "g.toml"\n')
    (tmp_path / "tuned" / "g.toml").write_text("autopilot = 3\n")
    assert main(["validate", str(scenario)]) == 2
    assert "g.toml: autopilot: must be a table" in capsys.readouterr().err


def _table(rows: dict, name: str, tmp_path):
    pd.DataFrame(rows).to_parquet(tmp_path / name)
    return RunFolder(tmp_path, None).table(name)


@pytest.mark.parametrize(
    ("name", "column", "value", "says"),
    [
        ("events.parquet", "glider_id", [1, float("nan")], "of float64, not int"),
        ("world.parquet", "strength_mps", [0.9, float("-inf")], "infinite in row 1"),
        ("world.parquet", "x_m", ["327.5", "23.4"], "not float"),
    ],
    ids=["nan-glider-id", "inf-strength", "text-x"],
)
def test_a_run_folder_table_the_fuzzer_broke(tmp_path, name, column, value, says):
    """A NaN glider id (replay), an infinite thermal strength or a text x (report) was a
    traceback deep inside the reader; now it is one line naming the file and the column."""
    row_type = EventRow if name == "events.parquet" else WorldRow
    good = {"int": 1, "float": 1.0, "str": "thermal", "bool": True}
    rows = {f.name: [good[f.type]] * 2 for f in dataclasses.fields(row_type)}
    assert len(_table(rows, name, tmp_path)) == 2  # the undamaged table reads
    rows[column] = value
    with pytest.raises(InputError) as err:
        _table(rows, name, tmp_path)
    assert err.value.path == str(tmp_path / name) and err.value.key == column
    assert says in str(err.value) and "\n" not in str(err.value)


def test_a_truncated_table_is_one_line_naming_it(tmp_path):
    good = tmp_path / "t.parquet"
    pd.DataFrame({"a": [1.0, 2.0]}).to_parquet(good)
    good.write_bytes(good.read_bytes()[:40])
    with pytest.raises(InputError, match="unreadable table") as err:
        read_table(good)
    assert "\n" not in str(err.value)
