"""The run-folder contract: rows are the columns, the summary round-trips and is versioned, the
atomic writer writes every kind, and the reader refuses what it cannot read rather than
misreading it."""

from __future__ import annotations

import dataclasses
import json

import matplotlib
import pandas as pd
import pytest
from matplotlib.figure import Figure

from skysurf.errors import InputError
from skysurf.runfolder import (
    SCHEMA_VERSION,
    ConstraintSummary,
    EventRow,
    GliderSummary,
    RunFolder,
    Summary,
    TelemetryRow,
    WorldRow,
    columns,
    frame,
    names,
    upgrade,
    write_atomic,
    write_json,
)

matplotlib.use("Agg")


def _summary() -> Summary:
    g = GliderSummary(1, "ok", None, 60.0, 10.0, 0.0, 1.5, 0.9, 2, 1, 3)
    c = ConstraintSummary(1.0, 0.0, None, 0, 0.0, 0, 4)
    return Summary(
        "ok",
        "s",
        "oracle",
        True,
        4,
        1,
        60.0,
        120.0,
        7200,
        1.2,
        5,
        6,
        0.5,
        0.01,
        2.0,
        3,
        2,
        1,
        c,
        (g,),
    )


def test_rows_are_the_columns():
    rows = [EventRow(1.0, 2, "state", "a", "b", "why"), EventRow(2.0, 1, "fault")]
    df = frame(rows, EventRow)
    assert list(df.columns) == [f.name for f in dataclasses.fields(EventRow)]
    assert df.kind.tolist() == ["state", "fault"] and df.thermal_id.tolist() == [-1, -1]
    assert columns(TelemetryRow)[-1] == "mass_kg" and "pitch_rad" in columns(TelemetryRow)
    assert list(frame([], WorldRow).columns) == list(columns(WorldRow))


def test_summary_round_trips_with_its_version_first():
    s = _summary()
    doc = s.to_dict()
    assert next(iter(doc)) == "schema_version" and doc["schema_version"] == SCHEMA_VERSION
    assert doc["gliders"][0]["id"] == 1 and doc["constraints"]["lift_messages_delivered"] == 4
    back = Summary.from_dict(json.loads(json.dumps(doc)))
    assert back == s
    assert "schema_version" not in s.scalars() and "gliders" not in s.scalars()


def test_an_old_summary_without_a_version_is_upgraded():
    doc = _summary().to_dict()
    del doc["schema_version"]  # as every folder written before the key existed
    assert upgrade(doc)["schema_version"] == SCHEMA_VERSION
    assert Summary.from_dict(doc) == _summary()


def test_a_newer_or_damaged_summary_is_one_line_naming_file_and_key(tmp_path):
    doc = _summary().to_dict()
    p = tmp_path / names.SUMMARY
    with pytest.raises(InputError, match=r"summary\.json: schema_version: .*newer") as e:
        Summary.from_dict({**doc, "schema_version": SCHEMA_VERSION + 1}, p)
    assert "\n" not in str(e.value)
    del doc["gliders"][0]["battery_used_wh"]
    with pytest.raises(InputError, match=r"gliders\[0\]\.battery_used_wh: missing"):
        Summary.from_dict(doc, p)
    with pytest.raises(InputError, match="schema_version: must be a whole number"):
        Summary.from_dict({**doc, "schema_version": "2"}, p)


def test_reader_opens_a_folder_and_refuses_what_it_cannot_read(tmp_path):
    d = tmp_path / "run"
    d.mkdir()
    with pytest.raises(InputError, match=r"not a finished run folder \(no summary\.json\)"):
        RunFolder.open(d)
    assert RunFolder.open(d, finished=False).summary is None
    old = _summary().to_dict()
    del old["schema_version"]
    write_json(d / names.SUMMARY, old)
    tel = frame([], TelemetryRow).drop(columns=["pitch_rad"])  # recorded before pitch was
    write_atomic(d / names.TELEMETRY, tel)
    run = RunFolder.open(d)
    assert run.summary == _summary() and run.glider(1).airborne_s == 60.0
    assert "pitch_rad" in run.telemetry.columns  # the explicit upgrade: level attitude
    assert run.maps.empty and list(run.maps.columns) == [
        "t_s",
        "glider_id",
        "feature_id",
        "x_m",
        "y_m",
        "strength_mps",
        "weight",
    ]
    assert run.targets_seen_by_several == 0
    write_atomic(d / names.EVENTS, pd.DataFrame({"t_s": [1.0]}))
    with pytest.raises(InputError, match=r"events\.parquet: missing column\(s\) glider_id"):
        _ = RunFolder.open(d).events


def test_write_atomic_writes_each_kind_and_leaves_no_temporary(tmp_path):
    write_atomic(tmp_path / "a.bin", b"\x00\x01")
    write_atomic(tmp_path / "a.txt", "héllo")
    write_atomic(tmp_path / "a.parquet", pd.DataFrame({"x": [1, 2]}))
    fig = Figure()
    fig.add_subplot().plot([0, 1])
    write_atomic(tmp_path / "a.png", fig)
    write_json(tmp_path / "a.json", {"b": 1, "a": 2})
    assert (tmp_path / "a.bin").read_bytes() == b"\x00\x01"
    assert (tmp_path / "a.txt").read_text(encoding="utf-8") == "héllo"
    assert pd.read_parquet(tmp_path / "a.parquet").x.tolist() == [1, 2]
    assert (tmp_path / "a.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "a.json").read_text() == '{\n  "b": 1,\n  "a": 2\n}\n'
    with pytest.raises(TypeError):
        write_atomic(tmp_path / "bad", object())
    assert not list(tmp_path.glob(".*.tmp"))


def test_a_manifest_of_a_newer_schema_is_refused(tmp_path):
    write_json(tmp_path / names.SUMMARY, _summary().to_dict())
    write_json(tmp_path / names.MANIFEST, {"schema_version": SCHEMA_VERSION + 1, "seed": 4})
    run = RunFolder.open(tmp_path)
    with pytest.raises(InputError, match=r"manifest\.json: schema_version: .*newer"):
        _ = run.manifest
    write_json(tmp_path / names.MANIFEST, {"seed": 4})  # before the key existed
    assert RunFolder.open(tmp_path).manifest == {"schema_version": SCHEMA_VERSION, "seed": 4}
