"""Collects a run's rows (telemetry, events, detections, maps) and writes them as Parquet.

Rows are appended as plain tuples during the run (cheap) and turned into DataFrames once at
the end. Every file is written to a temporary name in the run folder and renamed into
place, so a reader never sees a half-written file.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pandas as pd

TELEMETRY_COLUMNS = (
    "t_s",
    "glider_id",
    "x_m",
    "y_m",
    "alt_m",
    "tas_mps",
    "vu_mps",
    "roll_rad",
    "pitch_rad",
    "heading_rad",
    "state",
    "task",
    "throttle",
    "battery_used_wh",
    "battery_remaining_frac",
    "airborne",
    "netto_mps",
    "lift_true_mps",
    "footprint_radius_m",
)
EVENT_COLUMNS = (
    "t_s",
    "glider_id",
    "kind",
    "from_state",
    "to_state",
    "reason",
    "thermal_id",
    "target_id",
)
DETECTION_COLUMNS = ("t_s", "glider_id", "target_id")
MAP_COLUMNS = ("t_s", "glider_id", "feature_id", "x_m", "y_m", "strength_mps", "weight")


class Recorder:
    """Row store of one run."""

    def __init__(self) -> None:
        self.telemetry: list[tuple] = []
        self.events: list[tuple] = []
        self.detections: list[tuple] = []
        self.maps: list[tuple] = []

    def event(
        self,
        t_s,
        glider_id,
        kind,
        reason="",
        from_state="",
        to_state="",
        thermal_id=-1,
        target_id=-1,
    ) -> None:
        self.events.append(
            (t_s, glider_id, kind, from_state, to_state, reason, thermal_id, target_id)
        )

    def frames(self) -> dict[str, pd.DataFrame]:
        return {
            "telemetry": pd.DataFrame(self.telemetry, columns=list(TELEMETRY_COLUMNS)),
            "events": pd.DataFrame(self.events, columns=list(EVENT_COLUMNS)),
            "detections": pd.DataFrame(self.detections, columns=list(DETECTION_COLUMNS)),
            "maps": pd.DataFrame(self.maps, columns=list(MAP_COLUMNS)),
        }


def write_atomic_bytes(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_bytes(data)
    os.replace(tmp, path)


def write_json(path: Path, obj) -> None:
    write_atomic_bytes(path, (json.dumps(obj, indent=2, sort_keys=False) + "\n").encode())


def write_parquet(path: Path, df: pd.DataFrame) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    df.to_parquet(tmp, index=False)
    os.replace(tmp, path)
