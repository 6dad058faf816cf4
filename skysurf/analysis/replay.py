"""Replay export of a finished run folder: a Tacview ACMI 2.2 text file and a Google Earth KML.

Pure functions of the run folder (``scenario.toml``, ``telemetry.parquet``, ``events.parquet``,
``world.parquet`` and, if present, ``summary.json``); they never touch a live simulation. Each
output is written to a temporary name in the run folder and renamed into place.

ACMI (``replay.acmi``, read by Tacview and OpenACMI):

- Global object 0 carries ``ReferenceTime`` (a fixed, made-up date: simulated time 0 is
  2026-01-01T00:00:00Z), ``ReferenceLongitude`` and ``ReferenceLatitude`` (the scenario's
  geodetic origin, the RoI's south-west corner), ``Title`` and ``Author``. Object positions
  ``T=lon|lat|alt[|roll|pitch|yaw]`` are then offsets in degrees from that reference, altitude
  in metres above sea level, attitude in degrees (roll right-wing-down positive, pitch nose up,
  yaw the true heading wrapped to [-180, 180)).
- Gliders (ids ``a01``, ``a02``, ...): ``Type=Air+FixedWing``, ``Name=glider-N``, ``Color`` by
  flight state (:data:`STATE_COLORS`) plus the state as a custom ``State=`` property, present
  from their first to their last telemetry row and removed (``-a01``) one telemetry period
  later (or at their fault, whichever is later).
- Thermals (ids from 0x100000 + thermal id): ``Type=Misc+Beacon`` at the patrol altitude Z,
  named with their core strength, ``Radius`` = tau(t) * radius, drifting with the wind from
  their birth position, present from birth to death clipped to the mission.
- Targets (ids from 0x200000 + target id): ``Type=Ground+Static`` on the ground while alive,
  recoloured when a glider first detects them.
- Events: ``0,Event=Bookmark|<glider id>|<text>`` for every ``thermal_entered``, ``motor_on``,
  ``target_detected`` and ``fault`` row; a ``fault`` also gets ``0,Event=Destroyed|<id>|``.
- World rows of any other kind (no-fly zones, planned) are skipped.

Size: gliders are sampled every ``frame_s`` (default 1 s, the telemetry rate) but a line is
written only when something changed beyond a small tolerance, and within a line every
component of ``T`` that did not change is left empty; thermals write ``Radius`` only when it
changed by more than 1 m. Degree offsets carry 7 decimals (about 1 cm), metres and attitude
angles 1. Measured: sample_quick (2 gliders, 30 min) 147 kB, i.e. 0.15 MB per glider-hour with
thermals and targets, 5.3 MB extrapolated to 36 glider-hours; the 6-hour paper run (4 gliders,
13 glider-hours flown, 607 thermals, 1818 targets) 3.1 MB: gliders 0.11 MB per glider-hour,
thermals 1.3 MB, targets 0.16 MB, frame marks 0.18 MB, so ~5.6 MB for 6 gliders over 6 h.

KML (``tracks.kml``): one folder per glider whose track is split into LineString placemarks per
contiguous flight state, each styled with that state's colour, altitude mode absolute, with a
time span; one folder of thermal points with their strength in the description.
"""

from __future__ import annotations

import math
import re
import zipfile
from datetime import UTC, datetime, timedelta
from pathlib import Path
from typing import Any
from xml.etree import ElementTree as ET

import numpy as np
import pandas as pd

from skysurf import __version__
from skysurf.analysis.colours import OTHER_STATE, STATE_COLOURS
from skysurf.geo import GeodeticOrigin
from skysurf.runfolder import RunFolder, write_atomic
from skysurf.world.thermals import lifecycle_tau

__all__ = [
    "ACMI_NAME",
    "BOOKMARK_KINDS",
    "KML_NAME",
    "REFERENCE_TIME",
    "STATE_COLORS",
    "glider_object_id",
    "read_acmi",
    "target_object_id",
    "thermal_object_id",
    "write_acmi",
    "write_kml",
]

ACMI_NAME = "replay.acmi"
KML_NAME = "tracks.kml"
REFERENCE_TIME = "2026-01-01T00:00:00Z"
_REFERENCE_DT = datetime(2026, 1, 1, tzinfo=UTC)

STATE_COLORS: dict[str, str] = {s.value: c.tacview for s, c in STATE_COLOURS.items()}
"""Tacview colour name of each flight state (SoarState values); any other state is White."""
OTHER_COLOR = OTHER_STATE.tacview
THERMAL_COLOR = "Cyan"
TARGET_COLOR = "Violet"
TARGET_SEEN_COLOR = "White"

# aabbggrr, as KML wants it
_KML_COLORS = {
    "Blue": "ffff6010",
    "Green": "ff00c000",
    "Red": "ff0000ff",
    "Yellow": "ff00ffff",
    "Orange": "ff0080ff",
    "Grey": "ff808080",
    "White": "ffffffff",
    "Cyan": "ffffff00",
}

BOOKMARK_KINDS = ("thermal_entered", "motor_on", "target_detected", "fault")
"""Event kinds written as Tacview bookmarks (one bookmark per row)."""

THERMAL_TYPE = "Misc+Beacon"
TARGET_TYPE = "Ground+Static"
GLIDER_TYPE = "Air+FixedWing"

_GLIDER_ID_BASE = 0xA00
_THERMAL_ID_BASE = 0x100000
_TARGET_ID_BASE = 0x200000

# Change tolerances below which a glider's T component is left empty.
POS_TOL_M = 0.1
ALT_TOL_M = 0.1
ATT_TOL_DEG = 0.2
# Thermals: Radius only when it changed by more than this; position when it drifted this far.
THERMAL_RADIUS_TOL_M = 1.0
THERMAL_POS_TOL_M = 5.0

_TIME_DECIMALS = 2


def glider_object_id(glider_id: int) -> str:
    """Tacview hex object id of glider ``glider_id`` (1 -> ``a01``)."""
    return format(_GLIDER_ID_BASE + int(glider_id), "x")


def thermal_object_id(thermal_id: int) -> str:
    return format(_THERMAL_ID_BASE + int(thermal_id), "x")


def target_object_id(target_id: int) -> str:
    return format(_TARGET_ID_BASE + int(target_id), "x")


# --------------------------------------------------------------------------------------------
# Reading a run folder
# --------------------------------------------------------------------------------------------


def _open(run_dir: str | Path) -> RunFolder:
    """The run folder (finished or not: a replay needs only the scenario and the tables)."""
    return RunFolder.open(run_dir, finished=False)


def _origin(run: RunFolder) -> GeodeticOrigin:
    r = run.scenario.region
    return GeodeticOrigin(r.origin_lat_deg, r.origin_lon_deg, r.ground_alt_m)


def _telemetry_dt_s(run: RunFolder) -> float:
    return 1.0 / float(run.scenario.rates.telemetry_hz)


def _offsets_deg(origin: GeodeticOrigin, x_m, y_m) -> tuple[np.ndarray, np.ndarray]:
    """(longitude, latitude) offsets in degrees from the origin of local points."""
    lat_rad, lon_rad = origin.to_geodetic_rad(np.asarray(x_m, float), np.asarray(y_m, float))
    return np.degrees(lon_rad) - origin.lon_deg, np.degrees(lat_rad) - origin.lat_deg


def _wrap_deg(a):
    """Angles in degrees wrapped to [-180, 180)."""
    return (np.asarray(a, dtype=float) + 180.0) % 360.0 - 180.0


def _num(value: float, decimals: int) -> str:
    """A number with at most ``decimals`` decimals and no trailing zeros."""
    s = f"{value:.{decimals}f}"
    if "." in s:
        s = s.rstrip("0").rstrip(".")
    return "0" if s == "-0" else s


def _text(value: str) -> str:
    """A free text made safe for an ACMI property value (one line, commas escaped)."""
    one_line = " ".join(str(value).split())
    return one_line.replace("|", "/").replace(",", "\\,")


def _state_color(state: str) -> str:
    return STATE_COLORS.get(state, OTHER_COLOR)


# --------------------------------------------------------------------------------------------
# ACMI writer
# --------------------------------------------------------------------------------------------


class _Frames:
    """Lines keyed by frame time; in a frame, object lines come first, then events, then
    removals."""

    def __init__(self) -> None:
        self._frames: dict[float, tuple[list[str], list[str], list[str]]] = {}

    def add(self, t_s: float, line: str, order: int = 0) -> None:
        key = round(float(t_s), _TIME_DECIMALS) + 0.0
        if key not in self._frames:
            self._frames[key] = ([], [], [])
        self._frames[key][order].append(line)

    def render(self) -> list[str]:
        out: list[str] = []
        for t in sorted(self._frames):
            out.append(f"#{_num(t, _TIME_DECIMALS)}")
            for part in self._frames[t]:
                out.extend(part)
        return out


def _glider_lines(run: RunFolder, frames: _Frames, frame_s: float, removal_s: dict[int, float]):
    origin = _origin(run)
    m_per_deg_lon, m_per_deg_lat = (s * math.pi / 180.0 for s in origin.scale_m_per_rad())
    tols = (
        POS_TOL_M / m_per_deg_lon,
        POS_TOL_M / m_per_deg_lat,
        ALT_TOL_M,
        ATT_TOL_DEG,
        ATT_TOL_DEG,
        ATT_TOL_DEG,
    )
    decimals = (7, 7, 1, 1, 1, 1)
    angular = (False, False, False, True, True, True)
    dt = _telemetry_dt_s(run)
    for gid, sub in run.telemetry.groupby("glider_id", sort=True):
        gid = int(gid)
        oid = glider_object_id(gid)
        t = sub["t_s"].to_numpy(float)
        dlon, dlat = _offsets_deg(origin, sub["x_m"], sub["y_m"])
        cols = (
            dlon,
            dlat,
            sub["alt_m"].to_numpy(float),
            _wrap_deg(np.degrees(sub["roll_rad"].to_numpy(float))),
            _wrap_deg(np.degrees(sub["pitch_rad"].to_numpy(float))),
            _wrap_deg(np.degrees(sub["heading_rad"].to_numpy(float))),
        )
        states = sub["state"].astype(str).to_numpy()
        last_vals: list[float | None] = [None] * 6
        last_state: str | None = None
        last_kept_t = -math.inf
        n = len(t)
        for i in range(n):
            state = states[i]
            final = i == n - 1
            state_changed = state != last_state
            if not (final or state_changed or t[i] - last_kept_t >= frame_s - 1e-9):
                continue
            last_kept_t = t[i]
            first = last_state is None
            parts: list[str] = []
            moved = False
            for k in range(6):
                v = float(cols[k][i])
                prev = last_vals[k]
                if prev is None or final:
                    changed = True
                else:
                    d = v - prev
                    if angular[k]:
                        d = (d + 180.0) % 360.0 - 180.0
                    changed = abs(d) > tols[k]
                if changed:
                    parts.append(_num(v, decimals[k]))
                    last_vals[k] = v
                    moved = True
                else:
                    parts.append("")
            props: list[str] = []
            if moved:
                props.append("T=" + "|".join(parts))
            if first:
                props += [f"Type={GLIDER_TYPE}", f"Name=glider-{gid}"]
            if state_changed:
                props += [f"Color={_state_color(state)}", f"State={_text(state)}"]
                last_state = state
            if props:
                frames.add(t[i], f"{oid},{','.join(props)}")
        if n:
            removal_s[gid] = float(t[-1]) + dt


def _thermal_lines(run: RunFolder, thermals: pd.DataFrame, frames: _Frames, frame_s: float) -> None:
    sc = run.scenario
    origin = _origin(run)
    wind_e, wind_n = sc.wind_en_mps
    alt_m = sc.region.ground_alt_m + sc.soaring.z_m
    end_s = run.duration_s
    for row in thermals.itertuples(index=False):
        birth, life = float(row.birth_s), float(row.life_s)
        t0, t1 = max(birth, 0.0), min(birth + life, end_s)
        if not t1 > t0 or not life > 0.0:
            continue
        oid = thermal_object_id(int(row.id))
        k0 = math.floor(t0 / frame_s) + 1
        k1 = math.ceil(t1 / frame_s) - 1
        grid = np.arange(k0, k1 + 1, dtype=float) * frame_s if k1 >= k0 else np.empty(0)
        times = np.concatenate(([t0], grid[(grid > t0) & (grid < t1)]))
        age = times - birth
        radius = lifecycle_tau(age, life) * float(row.radius_m)
        x = float(row.x_m) + wind_e * age
        y = float(row.y_m) + wind_n * age
        dlon, dlat = _offsets_deg(origin, x, y)
        strength = float(row.strength_mps)
        name = _text(f"thermal-{int(row.id)} {strength:.1f} m/s")
        frames.add(
            times[0],
            f"{oid},T={_num(dlon[0], 7)}|{_num(dlat[0], 7)}|{_num(alt_m, 1)},"
            f"Type={THERMAL_TYPE},Name={name},Color={THERMAL_COLOR},"
            f"Radius={_num(radius[0], 1)}",
        )
        last_r, last_x, last_y = radius[0], x[0], y[0]
        for i in range(1, len(times)):
            props = []
            if math.hypot(x[i] - last_x, y[i] - last_y) > THERMAL_POS_TOL_M:
                props.append(f"T={_num(dlon[i], 7)}|{_num(dlat[i], 7)}|")
                last_x, last_y = x[i], y[i]
            if abs(radius[i] - last_r) > THERMAL_RADIUS_TOL_M:
                props.append(f"Radius={_num(radius[i], 1)}")
                last_r = radius[i]
            if props:
                frames.add(times[i], f"{oid},{','.join(props)}")
        frames.add(t1, f"-{oid}", order=2)


def _target_lines(run: RunFolder, targets: pd.DataFrame, frames: _Frames) -> dict[int, tuple]:
    alive: dict[int, tuple[float, float]] = {}
    if targets.empty:
        return alive
    alt_m = run.scenario.region.ground_alt_m
    dlon, dlat = _offsets_deg(_origin(run), targets["x_m"], targets["y_m"])
    for i, row in enumerate(targets.itertuples(index=False)):
        birth = float(row.birth_s)
        t0, t1 = max(birth, 0.0), min(birth + float(row.life_s), run.duration_s)
        if not t1 > t0:
            continue
        tid = int(row.id)
        oid = target_object_id(tid)
        frames.add(
            t0,
            f"{oid},T={_num(dlon[i], 7)}|{_num(dlat[i], 7)}|{_num(alt_m, 1)},"
            f"Type={TARGET_TYPE},Name=target-{tid},Color={TARGET_COLOR}",
        )
        frames.add(t1, f"-{oid}", order=2)
        alive[tid] = (t0, t1)
    return alive


def _bookmark_text(row) -> str:
    g = f"glider-{int(row.glider_id)}"
    reason = str(row.reason or "").strip()
    if row.kind == "thermal_entered":
        tid = int(row.thermal_id)
        what = f"{g} entered thermal {tid}" if tid >= 0 else f"{g} entered lift (no thermal)"
    elif row.kind == "motor_on":
        what = f"{g} motor on"
    elif row.kind == "target_detected":
        what = f"{g} detected target {int(row.target_id)}"
    else:
        what = f"{g} {row.kind}"
    return _text(f"{what}: {reason}" if reason else what)


def _event_lines(
    run: RunFolder, frames: _Frames, targets_alive: dict[int, tuple], removal_s: dict[int, float]
) -> None:
    ev = run.events.sort_values("t_s", kind="stable").reset_index(drop=True)
    chosen = ev[ev["kind"].isin(BOOKMARK_KINDS)]
    recoloured: set[int] = set()
    for row in chosen.itertuples(index=False):
        t = float(row.t_s)
        oid = glider_object_id(int(row.glider_id))
        frames.add(t, f"0,Event=Bookmark|{oid}|{_bookmark_text(row)}", order=1)
        if row.kind == "fault":
            frames.add(t, f"0,Event=Destroyed|{oid}|", order=1)
            gid = int(row.glider_id)
            if gid in removal_s:
                removal_s[gid] = max(removal_s[gid], t)
        elif row.kind == "target_detected":
            tid = int(row.target_id)
            span = targets_alive.get(tid)
            if tid not in recoloured and span is not None and span[0] <= t < span[1]:
                recoloured.add(tid)
                frames.add(t, f"{target_object_id(tid)},Color={TARGET_SEEN_COLOR}")


def _title(run: RunFolder) -> str:
    sc = run.scenario
    n = run.summary.n_gliders if run.finished else run.telemetry["glider_id"].nunique()
    title = f"skysurf {sc.name} / {sc.strategy} / seed {sc.seed} / {n} gliders"
    if sc.atmosphere.turbulence != "none":
        title = f"{title} / {sc.atmosphere.label()}"
    return title


def write_acmi(run_dir: str | Path, *, frame_s: float | None = None) -> Path:
    """Write ``replay.acmi`` (Tacview ACMI 2.2 text) into the run folder; return its path.

    ``frame_s``: glider and thermal sampling period in seconds (default 1 s; telemetry is
    never up-sampled). Each glider's first and last rows and every state change are kept.
    """
    frame = 1.0 if frame_s is None else float(frame_s)
    if not (math.isfinite(frame) and frame > 0.0):
        raise ValueError(f"frame_s must be a positive number of seconds, got {frame_s!r}")
    run = _open(run_dir)
    origin = _origin(run)
    frames = _Frames()
    removal_s: dict[int, float] = {}
    _glider_lines(run, frames, frame, removal_s)
    world = run.world
    kinds = world["kind"].astype(str)
    _thermal_lines(run, world[kinds == "thermal"], frames, frame)
    targets_alive = _target_lines(run, world[kinds == "target"], frames)
    # any other kind (no-fly zones, planned) has no replay form yet: skipped
    _event_lines(run, frames, targets_alive, removal_s)
    for gid, t in sorted(removal_s.items()):
        frames.add(t, f"-{glider_object_id(gid)}", order=2)
    head = [
        "FileType=text/acmi/tacview",
        "FileVersion=2.2",
        f"0,ReferenceTime={REFERENCE_TIME},ReferenceLongitude={float(origin.lon_deg)!r},"
        f"ReferenceLatitude={float(origin.lat_deg)!r},Title={_text(_title(run))},"
        f"Author=skysurf,DataSource={_text(f'skysurf {__version__}')}",
    ]
    text = "\n".join(head + frames.render()) + "\n"
    out = run.path / ACMI_NAME
    write_atomic(out, text.encode("utf-8"))
    return out


# --------------------------------------------------------------------------------------------
# ACMI reader (small; for tests and quick checks)
# --------------------------------------------------------------------------------------------

_UNESCAPED_COMMA = re.compile(r"(?<!\\),")
_T_FIELDS = {3: 3, 5: 3, 6: 6, 9: 6}  # number of T components -> how many are lon|lat|alt|r|p|y


def _split_props(s: str) -> dict[str, str]:
    props: dict[str, str] = {}
    for item in _UNESCAPED_COMMA.split(s):
        key, _, value = item.partition("=")
        props[key] = value.replace("\\,", ",")
    return props


def _logical_lines(text: str) -> list[str]:
    """Physical lines joined where a line ends with a backslash (ACMI's line continuation)."""
    out: list[str] = []
    pending = ""
    for raw in text.splitlines():
        line = pending + raw
        if line.endswith("\\") and not line.endswith("\\\\"):
            pending = line[:-1] + "\n"
            continue
        pending = ""
        out.append(line)
    if pending:
        out.append(pending)
    return out


def read_acmi(path: str | Path) -> dict[str, Any]:
    """Parse an ACMI 2.x text file (plain or zipped) into plain Python data.

    Returns a dict with:

    - ``header``: ``FileType``, ``FileVersion``;
    - ``globals``: the latest value of every property of object 0 (not events);
    - ``frames``: list of ``(time_s, [lines])`` in file order (lines before the first ``#``
      belong to no frame);
    - ``objects``: ``{id: {"first_t", "last_t", "removed_t", "props", "updates"}}``: times of
      the first and last line that set a property, of the removal (None if never removed),
      the latest value of every property except ``T``, and every update as
      ``(time_s, {property: value})``;
    - ``events``: list of ``(time_s, type, [object ids], text)``;
    - ``tracks``: ``{id: [(time_s, lon_deg, lat_deg, alt_m, roll, pitch, yaw)]}``, one row per
      line with a ``T``: absolute longitude and latitude (reference added), empty components
      carried forward, None where never set.
    """
    p = Path(path)
    raw = p.read_bytes()
    if raw[:2] == b"PK":
        with zipfile.ZipFile(p) as zf:
            raw = zf.read(zf.namelist()[0])
    text = raw.decode("utf-8-sig")
    header: dict[str, str] = {}
    globals_: dict[str, str] = {}
    frames: list[tuple[float, list[str]]] = []
    objects: dict[str, dict[str, Any]] = {}
    events: list[tuple[float, str, list[str], str]] = []
    tracks: dict[str, list[tuple]] = {}
    state: dict[str, list[float | None]] = {}
    t = 0.0
    current: list[str] | None = None
    for line in _logical_lines(text):
        if not line.strip() or line.startswith("//"):
            continue
        if line.startswith(("FileType=", "FileVersion=")):
            key, _, value = line.partition("=")
            header[key] = value.strip()
            continue
        if line.startswith("#"):
            t = float(line[1:])
            current = []
            frames.append((t, current))
            continue
        if current is not None:
            current.append(line)
        if line.startswith("-"):
            obj = objects.setdefault(line[1:].strip(), _new_object(t))
            obj["removed_t"] = t
            continue
        oid, _, rest = line.partition(",")
        props = _split_props(rest)
        if oid == "0":
            for key, value in props.items():
                if key == "Event":
                    kind, *fields = value.split("|")
                    ids, txt = (fields[:-1], fields[-1]) if fields else ([], "")
                    events.append((t, kind, ids, txt))
                else:
                    globals_[key] = value
            continue
        obj = objects.setdefault(oid, _new_object(t))
        obj["last_t"] = t
        obj["updates"].append((t, props))
        for key, value in props.items():
            if key != "T":
                obj["props"][key] = value
        if "T" in props:
            comps = props["T"].split("|")
            n_used = _T_FIELDS.get(len(comps), min(len(comps), 3))
            cur = state.setdefault(oid, [None] * 6)
            for k in range(n_used):
                if comps[k] != "":
                    cur[k] = float(comps[k])
            ref_lon = float(globals_.get("ReferenceLongitude", 0.0))
            ref_lat = float(globals_.get("ReferenceLatitude", 0.0))
            lon = None if cur[0] is None else cur[0] + ref_lon
            lat = None if cur[1] is None else cur[1] + ref_lat
            tracks.setdefault(oid, []).append((t, lon, lat, *cur[2:]))
    return {
        "header": header,
        "globals": globals_,
        "frames": frames,
        "objects": objects,
        "events": events,
        "tracks": tracks,
    }


def _new_object(t: float) -> dict[str, Any]:
    return {"first_t": t, "last_t": t, "removed_t": None, "props": {}, "updates": []}


# --------------------------------------------------------------------------------------------
# KML writer
# --------------------------------------------------------------------------------------------

KML_NS = "http://www.opengis.net/kml/2.2"


def _iso(t_s: float) -> str:
    return (_REFERENCE_DT + timedelta(seconds=float(t_s))).strftime("%Y-%m-%dT%H:%M:%S.%f")[
        :-3
    ] + "Z"


def _sub(parent: ET.Element, tag: str, text: str | None = None, **attrib: str) -> ET.Element:
    el = ET.SubElement(parent, tag, attrib)
    if text is not None:
        el.text = text
    return el


def _time_span(parent: ET.Element, t0: float, t1: float) -> None:
    span = _sub(parent, "TimeSpan")
    _sub(span, "begin", _iso(t0))
    _sub(span, "end", _iso(t1))


def _coords(lon_deg, lat_deg, alt_m) -> str:
    return " ".join(
        f"{lo:.7f},{la:.7f},{al:.1f}" for lo, la, al in zip(lon_deg, lat_deg, alt_m, strict=True)
    )


def _state_style_id(state: str) -> str:
    return f"state-{state}" if state in STATE_COLORS else "state-other"


def write_kml(run_dir: str | Path) -> Path:
    """Write ``tracks.kml`` (Google Earth) into the run folder; return its path."""
    run = _open(run_dir)
    origin = _origin(run)
    sc = run.scenario
    root = ET.Element("kml", {"xmlns": KML_NS})
    doc = _sub(root, "Document")
    _sub(doc, "name", _title(run))
    _sub(
        doc,
        "description",
        f"Simulated time 0 s is {REFERENCE_TIME}. Tracks coloured by flight state; "
        "altitudes in metres above sea level.",
    )
    for state in [*STATE_COLORS, "other"]:
        color = _KML_COLORS[_state_color(state)]
        style = _sub(doc, "Style", id=f"state-{state}")
        line = _sub(style, "LineStyle")
        _sub(line, "color", color)
        _sub(line, "width", "2.5")
    tstyle = _sub(doc, "Style", id="thermal")
    icon = _sub(tstyle, "IconStyle")
    _sub(icon, "color", _KML_COLORS[THERMAL_COLOR])
    _sub(icon, "scale", "0.8")
    href = _sub(icon, "Icon")
    _sub(href, "href", "http://maps.google.com/mapfiles/kml/shapes/placemark_circle.png")

    glider_info = {gid: run.glider(gid) for gid in run.glider_ids}
    for gid, sub in run.telemetry.groupby("glider_id", sort=True):
        gid = int(gid)
        folder = _sub(doc, "Folder")
        _sub(folder, "name", f"glider-{gid}")
        info = glider_info.get(gid)
        if info:
            _sub(
                folder,
                "description",
                f"status {info.status}, airborne {info.airborne_s:.0f} s",
            )
        t = sub["t_s"].to_numpy(float)
        lat_rad, lon_rad = origin.to_geodetic_rad(
            sub["x_m"].to_numpy(float), sub["y_m"].to_numpy(float)
        )
        lon, lat = np.degrees(lon_rad), np.degrees(lat_rad)
        alt = sub["alt_m"].to_numpy(float)
        states = sub["state"].astype(str).to_numpy()
        starts = np.flatnonzero(np.r_[True, states[1:] != states[:-1]])
        ends = np.r_[starts[1:], len(states)]
        for a, b in zip(starts, ends, strict=True):
            state = states[a]
            stop = min(b + 1, len(states))  # joined to the next segment's first point
            pm = _sub(folder, "Placemark")
            _sub(pm, "name", f"{state} {t[a]:.0f}-{t[stop - 1]:.0f} s")
            _sub(
                pm,
                "description",
                f"glider-{gid}: {state} from {t[a]:.0f} s to {t[stop - 1]:.0f} s, altitude "
                f"{alt[a:b].min():.0f}-{alt[a:b].max():.0f} m",
            )
            _time_span(pm, t[a], t[stop - 1])
            _sub(pm, "styleUrl", f"#{_state_style_id(state)}")
            ls = _sub(pm, "LineString")
            _sub(ls, "altitudeMode", "absolute")
            _sub(ls, "coordinates", _coords(lon[a:stop], lat[a:stop], alt[a:stop]))

    world = run.world
    thermals = world[world["kind"].astype(str) == "thermal"]
    tfolder = _sub(doc, "Folder")
    _sub(tfolder, "name", "thermals")
    wind_e, wind_n = sc.wind_en_mps
    for row in thermals.itertuples(index=False):
        birth, life = float(row.birth_s), float(row.life_s)
        t0, t1 = max(birth, 0.0), min(birth + life, run.duration_s)
        if not t1 > t0:
            continue
        mid_age = 0.5 * (t0 + t1) - birth
        lat_r, lon_r = origin.to_geodetic_rad(
            float(row.x_m) + wind_e * mid_age, float(row.y_m) + wind_n * mid_age
        )
        pm = _sub(tfolder, "Placemark")
        _sub(pm, "name", f"thermal-{int(row.id)}")
        _sub(
            pm,
            "description",
            f"strength {float(row.strength_mps):.2f} m/s, radius {float(row.radius_m):.0f} m, "
            f"born {birth:.0f} s, life {life:.0f} s",
        )
        _time_span(pm, t0, t1)
        _sub(pm, "styleUrl", "#thermal")
        pt = _sub(pm, "Point")
        _sub(pt, "altitudeMode", "clampToGround")
        _sub(pt, "coordinates", f"{math.degrees(lon_r):.7f},{math.degrees(lat_r):.7f},0")
    ET.indent(root, space=" ")
    data = ET.tostring(root, encoding="utf-8", xml_declaration=True) + b"\n"
    out = run.path / KML_NAME
    write_atomic(out, data)
    return out
