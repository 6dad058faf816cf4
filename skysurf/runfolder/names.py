"""The file names of a run folder and the schema version of what skysurf writes in it."""

from __future__ import annotations

SCHEMA_VERSION = 4
"""Version of the run-folder schema written by this skysurf (manifest.json, summary.json).

Version 1 is every folder written before the key existed (no ``schema_version``): the same
files and columns; it is read through an explicit upgrade (:mod:`skysurf.runfolder.summary`).
Version 3 adds each glider's honest climb figures (``thermal_gain_m``, ``strong_climb_s``) to
the summary; a version 2 folder reads them as None. Version 4 adds an entry per injected
fault (``faults``) to the summary; a version 3 folder reads it as None.
"""

SCENARIO = "scenario.toml"
MANIFEST = "manifest.json"
TELEMETRY = "telemetry.parquet"
EVENTS = "events.parquet"
DETECTIONS = "detections.parquet"
MAPS = "maps.parquet"
WORLD = "world.parquet"
SUMMARY = "summary.json"
"""Written last: its presence marks the run as finished."""

TABLES = (TELEMETRY, EVENTS, DETECTIONS, MAPS, WORLD)


def table_name(file_name: str) -> str:
    """The name of a table (``telemetry``) from its file name (``telemetry.parquet``)."""
    return file_name.removesuffix(".parquet")
