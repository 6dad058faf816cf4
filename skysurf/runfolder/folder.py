"""The one reader of a run folder: ``RunFolder.open(dir)``.

Report, replay, campaign and the tools read runs through it. The summary is typed and
upgraded (:class:`~skysurf.runfolder.summary.Summary`); each table is read on first use,
checked against its row type's columns and, when an optional table is absent, empty with
those columns. Anything missing or of an unknown version is a one-line InputError naming the
file (and the key or column).
"""

from __future__ import annotations

import json
from functools import cached_property
from pathlib import Path
from typing import Any

import pandas as pd

from skysurf.errors import InputError
from skysurf.runfolder import names
from skysurf.runfolder.rows import (
    DetectionRow,
    EventRow,
    MapRow,
    TelemetryRow,
    WorldRow,
    columns,
    empty_frame,
)
from skysurf.runfolder.summary import GliderSummary, Summary, upgrade

__all__ = ["RunFolder", "read_json", "read_table", "run_dirs", "targets_seen_by_several"]

_TABLES: dict[str, tuple[type, bool]] = {
    names.TELEMETRY: (TelemetryRow, True),
    names.EVENTS: (EventRow, False),
    names.DETECTIONS: (DetectionRow, False),
    names.MAPS: (MapRow, False),
    names.WORLD: (WorldRow, False),
}
"""file -> (row type, required)"""

_V1_DEFAULTS = {names.TELEMETRY: {"pitch_rad": 0.0}}
"""Columns that runs recorded before them lack, and the value an upgrade gives them (the
oldest runs flew without a recorded pitch: level attitude)."""


def read_json(path: Path) -> Any:
    """A JSON file, or an InputError naming it."""
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise InputError(path, f"unreadable: {exc}") from None


def read_table(path: Path) -> pd.DataFrame:
    """A parquet table, or an InputError naming it when it is damaged (truncated, emptied,
    its bytes changed): pyarrow's own error is an OSError or a ValueError of many lines."""
    import pyarrow as pa

    try:
        return pd.read_parquet(path)
    except (OSError, ValueError, pa.ArrowException) as exc:
        detail = " ".join(str(exc).split())
        detail = detail if len(detail) <= 120 else detail[:117] + "..."
        raise InputError(path, f"unreadable table: {detail}") from None


def _kind_ok(series: pd.Series, kind: type) -> bool:
    dt = series.dtype
    if kind is bool:
        return pd.api.types.is_bool_dtype(dt)
    if kind is int:
        return pd.api.types.is_integer_dtype(dt) and not pd.api.types.is_bool_dtype(dt)
    if kind is float:
        return pd.api.types.is_numeric_dtype(dt) and not pd.api.types.is_bool_dtype(dt)
    return pd.api.types.is_string_dtype(dt) or pd.api.types.is_object_dtype(dt)


def _check_types(df: pd.DataFrame, row_type: type, path: Path) -> None:
    """Each column of a table with rows holds its row type's kind of value (ids are integers,
    so never NaN; quantities are numbers, never infinite), else an InputError naming the file
    and the column as its key: the readers compute with them, and a text or NaN id or an
    infinite strength was a traceback deep inside (found by fuzzing)."""
    import dataclasses

    import numpy as np

    kinds = {"int": int, "float": float, "bool": bool, "str": str}
    for f in dataclasses.fields(row_type):
        kind = kinds[f.type] if isinstance(f.type, str) else f.type
        col = df[f.name]
        if not _kind_ok(col, kind):
            raise InputError(path, f"column of {col.dtype}, not {kind.__name__}", f.name)
        if kind is float and pd.api.types.is_float_dtype(col.dtype):
            bad = np.flatnonzero(np.isinf(col.to_numpy()))
            if len(bad):
                raise InputError(path, f"infinite in row {int(bad[0])}", f.name)


def run_dirs(paths: list[str] | list[Path]) -> list[Path]:
    """The run folders named on a command line: each path itself, or, for a campaign folder,
    the runs in its ``runs/``, sorted."""
    out: list[Path] = []
    for p in map(Path, paths):
        out += sorted((p / "runs").iterdir()) if (p / "runs").is_dir() else [p]
    return out


def targets_seen_by_several(detections: pd.DataFrame) -> int:
    """How many targets at least two distinct gliders saw (at any times): the cooperation
    figure of a run, computed here and nowhere else."""
    from skysurf.runfolder.metrics import targets_seen_by_several as ids

    return len(ids(detections))


class RunFolder:
    """A run folder on disk; open it with :meth:`open`."""

    def __init__(self, path: Path, summary: Summary | None) -> None:
        self.path = path
        self.summary = summary

    @classmethod
    def open(cls, path: str | Path, *, finished: bool = True) -> RunFolder:
        """The run folder at ``path``. With ``finished`` (the default) ``summary.json`` must
        exist, since it marks the run as finished; without, an unfinished folder opens with
        ``summary`` None."""
        folder = Path(path)
        if not folder.is_dir():
            raise InputError(folder, "not a run folder")
        sp = folder / names.SUMMARY
        if sp.is_file():
            summary = Summary.from_dict(read_json(sp), sp)
        elif finished:
            raise InputError(folder, f"not a finished run folder (no {names.SUMMARY})")
        else:
            summary = None
        return cls(folder, summary)

    @property
    def finished(self) -> bool:
        return self.summary is not None

    def file(self, name: str) -> Path:
        return self.path / name

    @cached_property
    def manifest(self) -> dict[str, Any]:
        """``manifest.json`` (versions, rates, times; empty if absent), its version checked."""
        p = self.file(names.MANIFEST)
        if not p.is_file():
            return {}
        doc = read_json(p)
        if not isinstance(doc, dict):
            raise InputError(p, "not a JSON object")
        return upgrade(doc, p)

    @cached_property
    def scenario(self):
        """The resolved scenario the run flew (``scenario.toml``)."""
        from skysurf.config.loader import load_scenario

        return load_scenario(self.file(names.SCENARIO))

    @property
    def telemetry_period_s(self) -> float:
        """Seconds between two telemetry rows of a glider (1 / the scenario's telemetry_hz)."""
        return 1.0 / float(self.scenario.rates.telemetry_hz)

    @property
    def duration_s(self) -> float:
        if self.summary is not None:
            return float(self.summary.duration_s)
        return float(self.scenario.duration_s)

    def table(self, name: str) -> pd.DataFrame:
        """One table by file name, checked against its row type's columns."""
        row_type, required = _TABLES[name]
        p = self.file(name)
        if not p.is_file():
            if required:
                raise InputError(p, "missing from the run folder")
            return empty_frame(row_type)
        df = read_table(p)
        for col, value in _V1_DEFAULTS.get(name, {}).items():
            if col not in df.columns:
                df[col] = value
        missing = [c for c in columns(row_type) if c not in df.columns]
        if missing:
            raise InputError(p, f"missing column(s) {', '.join(missing)}")
        if len(df):
            _check_types(df, row_type, p)
        return df

    @cached_property
    def telemetry(self) -> pd.DataFrame:
        """Telemetry sorted by glider, then time."""
        tel = self.table(names.TELEMETRY)
        return tel.sort_values(["glider_id", "t_s"], kind="stable").reset_index(drop=True)

    @cached_property
    def events(self) -> pd.DataFrame:
        return self.table(names.EVENTS)

    @cached_property
    def detections(self) -> pd.DataFrame:
        return self.table(names.DETECTIONS)

    @cached_property
    def maps(self) -> pd.DataFrame:
        return self.table(names.MAPS)

    @cached_property
    def world(self) -> pd.DataFrame:
        return self.table(names.WORLD)

    @property
    def targets_seen_by_several(self) -> int:
        return targets_seen_by_several(self.detections)

    # ---- views the readers share -------------------------------------------------------
    @property
    def glider_ids(self) -> tuple[int, ...]:
        """Every glider of the run: the summary's, and any others in the telemetry."""
        ids = [g.id for g in self.summary.gliders] if self.summary is not None else []
        ids += [int(i) for i in pd.unique(self.telemetry["glider_id"]) if int(i) not in ids]
        return tuple(sorted(ids))

    def glider(self, glider_id: int) -> GliderSummary | None:
        """One glider's summary (None for a glider the summary does not list)."""
        return self.summary.glider(glider_id) if self.summary is not None else None

    def track(self, glider_id: int) -> pd.DataFrame:
        """One glider's telemetry rows, in time order (may end before the mission does)."""
        return self.telemetry[self.telemetry["glider_id"] == glider_id]

    @property
    def thermals(self) -> pd.DataFrame:
        return self.world[self.world["kind"] == "thermal"]

    @property
    def targets(self) -> pd.DataFrame:
        return self.world[self.world["kind"] == "target"]

    def roi_bounds(self) -> tuple[float, float, float, float]:
        """(x_min, y_min, x_max, y_max) of the scenario's region of interest (m)."""
        xs = [p[0] for p in self.scenario.region.polygon_m]
        ys = [p[1] for p in self.scenario.region.polygon_m]
        return min(xs), min(ys), max(xs), max(ys)
