"""Replay export (skysurf.analysis.replay): the Tacview ACMI and the KML of a finished run folder.

Every test works on a copy of a sample run folder in tmp_path (nothing is written into the
repository); a sample that is missing is flown once, 6 simulated minutes of the quick scenario.
"""

from __future__ import annotations

import itertools
import math
import shutil
from pathlib import Path
from xml.etree import ElementTree as ET

import numpy as np
import pandas as pd
import pytest

from skysurf.analysis.replay import (
    ACMI_NAME,
    BOOKMARK_KINDS,
    KML_NAME,
    REFERENCE_TIME,
    STATE_COLORS,
    THERMAL_POS_TOL_M,
    THERMAL_RADIUS_TOL_M,
    glider_object_id,
    read_acmi,
    target_object_id,
    thermal_object_id,
    write_acmi,
    write_kml,
)
from skysurf.config.loader import (
    bundled_scenarios_dir,
    dump_scenario,
    load_scenario,
    parse_scenario,
    scenario_with,
)
from skysurf.geo import GeodeticOrigin
from skysurf.world.thermals import lifecycle_tau

REPO = Path(__file__).resolve().parents[2]
SAMPLES = ("sample_quick", "sample_one_thermal")
KML = "{http://www.opengis.net/kml/2.2}"
ROI_TOL_M = 200.0  # gliders may stray a little outside the RoI before maintain_safety
MAX_ACMI_BYTES = 20e6
BUDGET_GLIDER_H = 36.0  # 6 gliders x 6 h

# --------------------------------------------------------------------------------------------
# fixtures
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="session")
def sample_sources(tmp_path_factory) -> dict[str, Path]:
    """Each sample run folder: the repository's, or one flown now if it is missing."""
    out = {}
    for name in SAMPLES:
        src = REPO / "runs" / name
        if not (src / "summary.json").is_file():
            src = _fly_quick(tmp_path_factory.mktemp("flown") / name)
        out[name] = src
    return out


def _fly_quick(folder: Path) -> Path:
    from skysurf.sim.mission import Mission
    from skysurf.sim.run import write_run

    sc = scenario_with(load_scenario(bundled_scenarios_dir() / "quick.toml"), duration_h=0.1)
    m = Mission(sc)
    r = m.run()
    return write_run(m, r, folder, dump_scenario(sc), pd.Timestamp.now("UTC"))


@pytest.fixture
def copy_run(tmp_path, sample_sources):
    def make(name: str = "sample_quick") -> Path:
        dst = tmp_path / name
        shutil.copytree(sample_sources[name], dst)
        for f in (ACMI_NAME, KML_NAME):
            (dst / f).unlink(missing_ok=True)
        return dst

    return make


def _origin(run: Path) -> GeodeticOrigin:
    r = load_scenario(run / "scenario.toml").region
    return GeodeticOrigin(r.origin_lat_deg, r.origin_lon_deg, r.ground_alt_m)


def _bbox_deg(run: Path, tol_m: float) -> tuple[float, float, float, float]:
    """(lon_min, lat_min, lon_max, lat_max) of the RoI's bounding box grown by tol_m."""
    x0, y0, x1, y1 = load_scenario(run / "scenario.toml").region.bounds_m
    o = _origin(run)
    lat0, lon0 = o.to_geodetic_rad(x0 - tol_m, y0 - tol_m)
    lat1, lon1 = o.to_geodetic_rad(x1 + tol_m, y1 + tol_m)
    return math.degrees(lon0), math.degrees(lat0), math.degrees(lon1), math.degrees(lat1)


def _tel(run: Path) -> pd.DataFrame:
    return pd.read_parquet(run / "telemetry.parquet")


def _events(run: Path) -> pd.DataFrame:
    return pd.read_parquet(run / "events.parquet")


def _world(run: Path) -> pd.DataFrame:
    return pd.read_parquet(run / "world.parquet")


def _duration_s(run: Path) -> float:
    return load_scenario(run / "scenario.toml").duration_s


def _value_at(updates, key: str, t: float):
    """The latest value of property ``key`` set at or before time t (None if never)."""
    value = None
    for tu, props in updates:
        if tu > t + 1e-9:
            break
        if key in props:
            value = props[key]
    return value


# --------------------------------------------------------------------------------------------
# ACMI: structure
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", SAMPLES)
def test_header_and_reference_point(copy_run, name):
    run = copy_run(name)
    path = write_acmi(run)
    assert path == run / ACMI_NAME
    lines = path.read_text(encoding="utf-8").splitlines()
    assert lines[:2] == ["FileType=text/acmi/tacview", "FileVersion=2.2"]
    assert lines[2].startswith("0,ReferenceTime=")
    acmi = read_acmi(path)
    g = acmi["globals"]
    o = _origin(run)
    assert g["ReferenceTime"] == REFERENCE_TIME
    assert float(g["ReferenceLongitude"]) == o.lon_deg
    assert float(g["ReferenceLatitude"]) == o.lat_deg
    assert g["Author"] == "skysurf"
    assert load_scenario(run / "scenario.toml").name in g["Title"]
    assert not [p for p in run.iterdir() if p.name.endswith(".tmp")]


@pytest.mark.parametrize("name", SAMPLES)
def test_frames_are_in_strictly_increasing_time(copy_run, name):
    acmi = read_acmi(write_acmi(copy_run(name)))
    times = [t for t, _ in acmi["frames"]]
    assert len(times) > 100
    assert all(b > a for a, b in itertools.pairwise(times))
    assert times[0] >= 0.0


@pytest.mark.parametrize("name", SAMPLES)
def test_every_glider_lives_from_its_first_to_its_last_telemetry_row(copy_run, name):
    run = copy_run(name)
    acmi = read_acmi(write_acmi(run))
    tel = _tel(run)
    for gid, sub in tel.groupby("glider_id"):
        obj = acmi["objects"][glider_object_id(gid)]
        first, last = sub.t_s.min(), sub.t_s.max()
        assert abs(obj["first_t"] - first) <= 1.0
        assert obj["last_t"] == pytest.approx(last)
        assert obj["removed_t"] is not None and obj["removed_t"] > last
        assert obj["props"]["Type"] == "Air+FixedWing"
        assert obj["props"]["Name"] == f"glider-{gid}"
    gliders = [k for k, v in acmi["objects"].items() if v["props"].get("Type") == "Air+FixedWing"]
    assert len(gliders) == tel.glider_id.nunique()


@pytest.mark.parametrize("name", SAMPLES)
def test_decoded_positions_lie_in_the_roi_and_match_the_telemetry(copy_run, name):
    run = copy_run(name)
    acmi = read_acmi(write_acmi(run))
    lon0, lat0, lon1, lat1 = _bbox_deg(run, ROI_TOL_M)
    o = _origin(run)
    tel = _tel(run)
    for gid, sub in tel.groupby("glider_id"):
        track = acmi["tracks"][glider_object_id(gid)]
        assert len(track) >= 0.9 * len(sub)  # a glider always moves: ~one line per second
        rows = sub.set_index("t_s")
        for t, lon, lat, alt, roll, pitch, yaw in track:
            assert lon0 <= lon <= lon1 and lat0 <= lat <= lat1
            for angle in (roll, pitch, yaw):
                assert -180.0 <= angle <= 180.0
            x, y = o.to_local_m(math.radians(lat), math.radians(lon))
            ref = rows.loc[t]
            # carried-forward components are within the change tolerance (0.1 m, 0.2 deg)
            assert abs(x - ref.x_m) < 0.15 and abs(y - ref.y_m) < 0.15
            assert abs(alt - ref.alt_m) < 0.15
            assert abs(roll - math.degrees(ref.roll_rad)) < 0.3
            assert abs(pitch - math.degrees(ref.pitch_rad)) < 0.3
            dyaw = (yaw - math.degrees(ref.heading_rad) + 180.0) % 360.0 - 180.0
            assert abs(dyaw) < 0.3


def test_unchanged_components_are_left_empty(copy_run):
    text = write_acmi(copy_run()).read_text(encoding="utf-8")
    glider_lines = [ln for ln in text.splitlines() if ln.startswith("a0") and "T=" in ln]
    assert any("||" in ln for ln in glider_lines)
    # 7 decimals at most for the degree offsets, 1 for metres and angles
    for ln in glider_lines[:200]:
        t = ln.split("T=")[1].split(",")[0].split("|")
        assert all(len(c.split(".")[1]) <= 7 for c in t[:2] if "." in c)
        assert all(len(c.split(".")[1]) <= 1 for c in t[2:] if "." in c)


@pytest.mark.parametrize("name", SAMPLES)
def test_gliders_are_coloured_by_flight_state(copy_run, name):
    run = copy_run(name)
    acmi = read_acmi(write_acmi(run))
    for gid, sub in _tel(run).groupby("glider_id"):
        updates = acmi["objects"][glider_object_id(gid)]["updates"]
        for t, state in zip(sub.t_s, sub.state, strict=True):
            assert _value_at(updates, "Color", t) == STATE_COLORS[state]
            assert _value_at(updates, "State", t) == state


@pytest.mark.parametrize("name", SAMPLES)
def test_one_bookmark_per_chosen_event_row(copy_run, name):
    run = copy_run(name)
    acmi = read_acmi(write_acmi(run))
    ev = _events(run)
    chosen = ev[ev.kind.isin(BOOKMARK_KINDS)].sort_values("t_s", kind="stable")
    marks = [e for e in acmi["events"] if e[1] == "Bookmark"]
    assert len(marks) == len(chosen)
    assert len(chosen) > 0
    assert sorted((round(t, 2), ids[0]) for t, _, ids, _ in marks) == sorted(
        (round(t, 2), glider_object_id(g))
        for t, g in zip(chosen.t_s, chosen.glider_id, strict=True)
    )
    assert all(text for *_, text in marks)


def test_thermals_follow_their_lifecycle_while_alive(copy_run):
    run = copy_run()
    acmi = read_acmi(write_acmi(run))
    end = _duration_s(run)
    th = _world(run).query("kind == 'thermal'")
    alive = th[(th.birth_s < end) & (th.birth_s + th.life_s > 0)]
    objs = {k: v for k, v in acmi["objects"].items() if v["props"].get("Type") == "Misc+Beacon"}
    assert len(objs) == len(alive) > 0
    for row in alive.itertuples():
        obj = objs[thermal_object_id(row.id)]
        t0, t1 = max(row.birth_s, 0.0), min(row.birth_s + row.life_s, end)
        assert obj["first_t"] == pytest.approx(t0, abs=0.01)
        assert obj["removed_t"] == pytest.approx(t1, abs=0.01)
        assert f"{row.strength_mps:.1f} m/s" in obj["props"]["Name"]
        for t in np.arange(math.ceil(t0), t1, 1.0):
            truth = float(lifecycle_tau(t - row.birth_s, row.life_s)) * row.radius_m
            shown = float(_value_at(obj["updates"], "Radius", t))
            assert abs(shown - truth) <= THERMAL_RADIUS_TOL_M + 0.1


def test_thermals_drift_with_the_wind(copy_run):
    run = copy_run()
    sc = load_scenario(run / "scenario.toml")
    data = sc.model_dump()
    data["wind"] = {"east_mps": 3.0, "north_mps": -1.5}
    (run / "scenario.toml").write_text(dump_scenario(parse_scenario(data)), encoding="utf-8")
    acmi = read_acmi(write_acmi(run))
    o = _origin(run)
    for row in _world(run).query("kind == 'thermal'").itertuples():
        track = acmi["tracks"].get(thermal_object_id(row.id))
        if track is None:
            continue
        for t, lon, lat, *_ in track:
            x, y = o.to_local_m(math.radians(lat), math.radians(lon))
            age = t - row.birth_s
            assert x == pytest.approx(row.x_m + 3.0 * age, abs=0.05)
            assert y == pytest.approx(row.y_m - 1.5 * age, abs=0.05)
        # a new position at least every THERMAL_POS_TOL_M of drift (plus one 1 s step)
        times = [t for t, *_ in track]
        times.append(acmi["objects"][thermal_object_id(row.id)]["removed_t"])
        speed = math.hypot(3.0, 1.5)
        assert all(
            speed * (b - a) <= THERMAL_POS_TOL_M + speed + 1e-6
            for a, b in itertools.pairwise(times)
        )


def test_targets_are_ground_objects_while_alive(copy_run):
    run = copy_run()
    acmi = read_acmi(write_acmi(run))
    end = _duration_s(run)
    tg = _world(run).query("kind == 'target'")
    alive = tg[(tg.birth_s < end) & (tg.birth_s + tg.life_s > 0)]
    assert len(alive) > 0
    for row in alive.itertuples():
        obj = acmi["objects"][target_object_id(row.id)]
        assert obj["props"]["Type"] == "Ground+Static"
        assert obj["first_t"] == pytest.approx(max(row.birth_s, 0.0), abs=0.01)
        assert obj["removed_t"] == pytest.approx(min(row.birth_s + row.life_s, end), abs=0.01)


def test_a_diverged_glider_is_destroyed_bookmarked_and_removed(copy_run):
    run = copy_run()
    tel = _tel(run)
    cut = float(np.floor(tel.t_s.median()))  # glider 2's FDM diverges 0.4 s after this row
    t_fault = cut + 0.4
    tel = tel[~((tel.glider_id == 2) & (tel.t_s > cut))]
    tel.to_parquet(run / "telemetry.parquet", index=False)
    ev = _events(run)
    fault = {c: ev[c].iloc[0] for c in ev.columns} | {
        "t_s": t_fault,
        "glider_id": 2,
        "kind": "fault",
        "from_state": "",
        "to_state": "",
        "reason": f"glider-2: FDM diverged at t={t_fault:.2f} s: altitude, not finite",
        "thermal_id": -1,
        "target_id": -1,
    }
    ev = pd.concat([ev, pd.DataFrame([fault])], ignore_index=True)
    ev.to_parquet(run / "events.parquet", index=False)
    acmi = read_acmi(write_acmi(run))
    oid = glider_object_id(2)
    destroyed = [e for e in acmi["events"] if e[1] == "Destroyed"]
    assert [(t, ids) for t, _, ids, _ in destroyed] == [(pytest.approx(t_fault), [oid])]
    marks = [e for e in acmi["events"] if e[1] == "Bookmark" and "fault" in e[3]]
    assert len(marks) == 1 and "altitude, not finite" in marks[0][3]  # the comma survives
    obj = acmi["objects"][oid]
    assert obj["last_t"] == cut
    assert obj["removed_t"] >= t_fault
    n_chosen = int(ev.kind.isin(BOOKMARK_KINDS).sum())
    assert sum(1 for e in acmi["events"] if e[1] == "Bookmark") == n_chosen


def test_world_rows_of_other_kinds_are_skipped(copy_run):
    run = copy_run()
    world = _world(run)
    nofly = {c: world[c].iloc[0] for c in world.columns} | {"id": 999, "kind": "nofly"}
    pd.concat([world, pd.DataFrame([nofly])], ignore_index=True).to_parquet(
        run / "world.parquet", index=False
    )
    acmi = read_acmi(write_acmi(run))
    names = [o["props"].get("Name", "") for o in acmi["objects"].values()]
    assert not any("999" in n for n in names)


def test_frame_s_decimates_the_gliders_and_keeps_their_ends(copy_run):
    run = copy_run()
    full = write_acmi(run).stat().st_size
    acmi = read_acmi(write_acmi(run, frame_s=5.0))
    assert (run / ACMI_NAME).stat().st_size < 0.5 * full
    tel = _tel(run)
    for gid, sub in tel.groupby("glider_id"):
        obj = acmi["objects"][glider_object_id(gid)]
        assert obj["first_t"] == sub.t_s.min() and obj["last_t"] == sub.t_s.max()
        states = sub.set_index("t_s").state
        change_t = set(states.index[states.ne(states.shift())])
        times = [t for t, _ in obj["updates"]]
        for a, b in itertools.pairwise(times):
            assert b - a >= 5.0 - 1e-9 or b in change_t or b == sub.t_s.max()
    for bad in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match="frame_s"):
            write_acmi(run, frame_s=bad)


def test_rewriting_replaces_the_file_and_is_deterministic(copy_run):
    run = copy_run()
    (run / ACMI_NAME).write_text("stale", encoding="utf-8")
    first = write_acmi(run).read_bytes()
    second = write_acmi(run).read_bytes()
    assert first == second and first.startswith(b"FileType=text/acmi/tacview\n")
    assert sorted(p.name for p in run.iterdir() if p.name.startswith(".")) == []


def test_acmi_size_per_glider_hour_fits_a_six_hour_six_glider_run(copy_run):
    """Extrapolation: bytes per glider-hour on the sample x 36 glider-hours < 20 MB.

    Measured: ~0.15 MB per glider-hour on sample_quick (2 gliders, 30 min, thermals and
    targets included), so ~5.3 MB for 36 glider-hours.
    """
    run = copy_run()
    size = write_acmi(run).stat().st_size
    tel = _tel(run)
    glider_h = tel.groupby("glider_id").t_s.agg(lambda t: t.max() - t.min() + 1.0).sum() / 3600
    per_glider_h = size / glider_h
    assert per_glider_h * BUDGET_GLIDER_H < MAX_ACMI_BYTES
    assert per_glider_h * BUDGET_GLIDER_H < 0.5 * MAX_ACMI_BYTES  # with room to spare


def test_read_acmi_handles_escapes_continuations_and_relative_positions(tmp_path):
    p = tmp_path / "x.acmi"
    p.write_text(
        "\ufeffFileType=text/acmi/tacview\n"
        "FileVersion=2.2\n"
        "0,ReferenceLongitude=10,ReferenceLatitude=40\n"
        "0,Comments=two\\\n"
        "lines\\, with a comma\n"
        "#0\n"
        "b1,T=0.5|0.25|100|1|2|3,Name=one\\, two\n"
        "#1.5\n"
        "b1,T=|0.5|||-4|\n"
        "0,Event=Bookmark|b1|hello\n"
        "#2\n"
        "-b1\n",
        encoding="utf-8",
    )
    a = read_acmi(p)
    assert a["header"] == {"FileType": "text/acmi/tacview", "FileVersion": "2.2"}
    assert a["globals"]["Comments"] == "two\nlines, with a comma"
    assert [t for t, _ in a["frames"]] == [0.0, 1.5, 2.0]
    assert a["objects"]["b1"]["props"]["Name"] == "one, two"
    assert a["objects"]["b1"]["first_t"] == 0.0 and a["objects"]["b1"]["removed_t"] == 2.0
    assert a["tracks"]["b1"] == [
        (0.0, 10.5, 40.25, 100.0, 1.0, 2.0, 3.0),
        (1.5, 10.5, 40.5, 100.0, 1.0, -4.0, 3.0),
    ]
    assert a["events"] == [(1.5, "Bookmark", ["b1"], "hello")]


# --------------------------------------------------------------------------------------------
# KML
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", SAMPLES)
def test_kml_has_one_track_folder_per_glider_split_by_state(copy_run, name):
    run = copy_run(name)
    path = write_kml(run)
    assert path == run / KML_NAME
    root = ET.parse(path).getroot()
    assert root.tag == f"{KML}kml"
    doc = root.find(f"{KML}Document")
    styles = {s.get("id"): s for s in doc.findall(f"{KML}Style")}
    folders = {f.findtext(f"{KML}name"): f for f in doc.findall(f"{KML}Folder")}
    tel = _tel(run)
    lon0, lat0, lon1, lat1 = _bbox_deg(run, ROI_TOL_M)
    for gid, sub in tel.groupby("glider_id"):
        folder = folders.pop(f"glider-{gid}")
        marks = folder.findall(f"{KML}Placemark")
        runs = sub.state.ne(sub.state.shift()).sum()
        assert len(marks) == runs
        n_points = 0
        for pm, state in zip(marks, sub.state[sub.state.ne(sub.state.shift())], strict=True):
            style = pm.findtext(f"{KML}styleUrl").lstrip("#")
            assert style == f"state-{state}" and style in styles
            ls = pm.find(f"{KML}LineString")
            assert ls.findtext(f"{KML}altitudeMode") == "absolute"
            coords = [c.split(",") for c in ls.findtext(f"{KML}coordinates").split()]
            n_points += len(coords)
            for lon, lat, alt in coords:
                assert lon0 <= float(lon) <= lon1 and lat0 <= float(lat) <= lat1
                assert sub.alt_m.min() - 0.1 <= float(alt) <= sub.alt_m.max() + 0.1
        assert n_points == len(sub) + runs - 1  # segments share their joining point
    thermals = folders.pop("thermals")
    assert not folders
    end = _duration_s(run)
    th = _world(run).query("kind == 'thermal'")
    alive = th[(th.birth_s < end) & (th.birth_s + th.life_s > 0)]
    marks = thermals.findall(f"{KML}Placemark")
    assert len(marks) == len(alive) > 0
    for pm, row in zip(marks, alive.itertuples(), strict=True):
        assert f"{row.strength_mps:.2f} m/s" in pm.findtext(f"{KML}description")
        assert pm.find(f"{KML}Point") is not None


def test_kml_state_colours_follow_the_acmi_map(copy_run):
    root = ET.parse(write_kml(copy_run())).getroot()
    doc = root.find(f"{KML}Document")
    colour = {
        s.get("id"): s.findtext(f"{KML}LineStyle/{KML}color") for s in doc.findall(f"{KML}Style")
    }
    by_name: dict[str, set[str]] = {}
    for state, name in STATE_COLORS.items():
        by_name.setdefault(name, set()).add(colour[f"state-{state}"])
    assert all(len(v) == 1 for v in by_name.values())  # one KML colour per Tacview colour
    assert len({next(iter(v)) for v in by_name.values()}) == len(by_name)
