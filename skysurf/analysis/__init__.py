"""skysurf.analysis: pure functions of a finished run's data (metrics, plots, reports)."""

from skysurf.analysis.metrics import (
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
    "decidedly_observed",
    "f1_detection",
    "f2_flight_time",
    "f3_energy",
    "monitoring_time_s",
    "targets_seen_by_several",
    "unique_targets_detected",
    "unique_targets_per_glider",
]
