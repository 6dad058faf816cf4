"""skysurf.planning: waypoint generation (sweep, expand_sweep, exploration); brain-side, it
never imports skysurf.world."""

from skysurf.planning.coverage import (
    SWEEP_RULES,
    SweepRule,
    area_centre,
    coverage_fraction,
    expand_sweep_waypoints,
    exploration_waypoints,
    swath_width_m,
    sweep_edge_angle,
    sweep_segments,
    sweep_waypoints,
    sweep_widest_edge,
)

__all__ = [
    "SWEEP_RULES",
    "SweepRule",
    "area_centre",
    "coverage_fraction",
    "expand_sweep_waypoints",
    "exploration_waypoints",
    "swath_width_m",
    "sweep_edge_angle",
    "sweep_segments",
    "sweep_waypoints",
    "sweep_widest_edge",
]
