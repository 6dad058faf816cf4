"""One typed row per table of a run folder: the field names are the column names.

The recorder builds these rows during a run and turns them into DataFrames with
:func:`frame`; readers ask :func:`columns` for what a table holds. No column list is written
anywhere else.
"""

from __future__ import annotations

import dataclasses
import operator
from collections.abc import Iterable
from dataclasses import dataclass

import pandas as pd

__all__ = [
    "DetectionRow",
    "EventRow",
    "MapRow",
    "TelemetryRow",
    "WorldRow",
    "columns",
    "empty_frame",
    "frame",
]


@dataclass(frozen=True, slots=True)
class TelemetryRow:
    """One glider at one telemetry tick (SI units; ``state``/``task`` are enum values)."""

    t_s: float
    glider_id: int
    x_m: float
    y_m: float
    alt_m: float
    tas_mps: float
    vu_mps: float
    roll_rad: float
    pitch_rad: float
    heading_rad: float
    state: str
    task: str
    throttle: float
    battery_used_wh: float
    battery_remaining_frac: float
    airborne: bool
    netto_mps: float
    lift_true_mps: float
    footprint_radius_m: float
    mass_kg: float


@dataclass(frozen=True, slots=True)
class EventRow:
    """A discrete event of one glider (a state change, a detection, a fault, ...)."""

    t_s: float
    glider_id: int
    kind: str
    from_state: str = ""
    to_state: str = ""
    reason: str = ""
    thermal_id: int = -1
    target_id: int = -1


@dataclass(frozen=True, slots=True)
class DetectionRow:
    """A target inside a glider's camera footprint at a decision tick."""

    t_s: float
    glider_id: int
    target_id: int


@dataclass(frozen=True, slots=True)
class MapRow:
    """One live feature of a glider's lift map at a snapshot time."""

    t_s: float
    glider_id: int
    feature_id: int
    x_m: float
    y_m: float
    strength_mps: float
    weight: float


@dataclass(frozen=True, slots=True)
class WorldRow:
    """A thermal or a target of the world's truth (``kind`` says which)."""

    id: int
    kind: str
    x_m: float
    y_m: float
    radius_m: float
    strength_mps: float
    birth_s: float
    life_s: float


def columns(row_type: type) -> tuple[str, ...]:
    """The column names of a table: its row type's field names, in order."""
    return tuple(f.name for f in dataclasses.fields(row_type))


def frame(rows: Iterable[object], row_type: type) -> pd.DataFrame:
    """A DataFrame of ``rows`` (instances of ``row_type``) with the contract's columns."""
    names = columns(row_type)
    get = operator.attrgetter(*names)
    return pd.DataFrame([get(r) for r in rows], columns=list(names))


def empty_frame(row_type: type) -> pd.DataFrame:
    """A table with no rows and the contract's columns (an optional file that is absent)."""
    return pd.DataFrame(columns=list(columns(row_type)))
