"""Collects a run's rows (telemetry, events, detections, maps) during the flight.

Telemetry is kept twice over: the rows at the telemetry rate (written) and the rows at the
decision ticks (the summary and the figures of merit are computed on them); at equal rates
both lists hold the same rows.

Rows are the typed rows of :mod:`skysurf.runfolder.rows`, appended as they happen and turned
into DataFrames once at the end (the run folder's columns are the rows' field names).
"""

from __future__ import annotations

import pandas as pd

from skysurf.runfolder import names
from skysurf.runfolder.rows import DetectionRow, EventRow, MapRow, TelemetryRow, frame


class Recorder:
    """Row store of one run."""

    def __init__(self) -> None:
        self.telemetry: list[TelemetryRow] = []  # at telemetry_hz: the written table
        self.ticks: list[TelemetryRow] = []  # at every decision tick: the summary's, F2-F3's
        self.events: list[EventRow] = []
        self.detections: list[DetectionRow] = []
        self.maps: list[MapRow] = []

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
            EventRow(t_s, glider_id, kind, from_state, to_state, reason, thermal_id, target_id)
        )

    def frames(self) -> dict[str, pd.DataFrame]:
        """The tables keyed by table name (``telemetry``, ...; see ``names.table_name``)."""
        return {
            names.table_name(names.TELEMETRY): frame(self.telemetry, TelemetryRow),
            names.table_name(names.EVENTS): frame(self.events, EventRow),
            names.table_name(names.DETECTIONS): frame(self.detections, DetectionRow),
            names.table_name(names.MAPS): frame(self.maps, MapRow),
        }
