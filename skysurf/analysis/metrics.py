"""The paper's figures of merit (F1-F3, target counts): they live with the run-folder contract
in :mod:`skysurf.runfolder.metrics`, since the mission computes them into its summary; this
module keeps the analysis-side name."""

from skysurf.runfolder.metrics import (
    DETECTION_COLUMNS,
    TARGET_COLUMNS,
    TELEMETRY_COLUMNS,
    decidedly_observed,
    f1_detection,
    f2_flight_time,
    f3_energy,
    monitoring_time_s,
    targets_seen_by_several,
    unique_targets_detected,
    unique_targets_per_glider,
)

__all__ = [
    "DETECTION_COLUMNS",
    "TARGET_COLUMNS",
    "TELEMETRY_COLUMNS",
    "decidedly_observed",
    "f1_detection",
    "f2_flight_time",
    "f3_energy",
    "monitoring_time_s",
    "targets_seen_by_several",
    "unique_targets_detected",
    "unique_targets_per_glider",
]
