"""The run-folder contract: file names, one typed row per table, the versioned summary, the one
atomic writer and the one reader.

A run folder holds ``scenario.toml`` (resolved), ``manifest.json``, ``telemetry.parquet``,
``events.parquet``, ``detections.parquet``, ``maps.parquet``, ``world.parquet`` and, written
last, ``summary.json``. Writers build :mod:`~skysurf.runfolder.rows` and a
:class:`Summary`; readers call :meth:`RunFolder.open`.
"""

from importlib import import_module
from typing import Any

from skysurf.atomic import write_atomic, write_json
from skysurf.runfolder import names
from skysurf.runfolder.names import SCHEMA_VERSION
from skysurf.runfolder.summary import (
    ConstraintSummary,
    FaultSummary,
    GliderSummary,
    Summary,
    upgrade,
)

# The reader and the rows load pandas: they are imported on first use, so that importing the
# package (a campaign worker does, before it pins the BLAS threads) loads no numpy.
_LAZY = {
    "RunFolder": "folder",
    "read_json": "folder",
    "run_dirs": "folder",
    "targets_seen_by_several": "folder",
    "DetectionRow": "rows",
    "EventRow": "rows",
    "MapRow": "rows",
    "TelemetryRow": "rows",
    "WorldRow": "rows",
    "columns": "rows",
    "empty_frame": "rows",
    "frame": "rows",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(import_module(f"skysurf.runfolder.{_LAZY[name]}"), name)
    raise AttributeError(f"module 'skysurf.runfolder' has no attribute {name!r}")


__all__ = [
    "SCHEMA_VERSION",
    "ConstraintSummary",
    "DetectionRow",
    "EventRow",
    "FaultSummary",
    "GliderSummary",
    "MapRow",
    "RunFolder",
    "Summary",
    "TelemetryRow",
    "WorldRow",
    "columns",
    "empty_frame",
    "frame",
    "names",
    "read_json",
    "run_dirs",
    "targets_seen_by_several",
    "upgrade",
    "write_atomic",
    "write_json",
]
