"""Figures of one finished run: pure functions of the run folder's data, never a live sim.

Every figure function takes a run folder read by :meth:`skysurf.runfolder.RunFolder.open` and
returns a :class:`matplotlib.figure.Figure` drawn on an Agg canvas
(set explicitly per figure, so importing this module leaves pyplot's global backend alone):

- :func:`tracks_figure`: tracks over the RoI coloured by soaring state, thermal footprints;
- :func:`altitude_energy_figure`: altitude and total energy per glider, shaded by state;
- :func:`battery_figure`: battery remaining with the reserve B_d and the motor-on spans;
- :func:`lift_map_figure`: heat map of the gliders' lift-map snapshots;
- :func:`thermal_lifecycle_figure`: birth-to-death bars of the thermals alive in the mission;
- :func:`coverage_figure`: camera footprint coverage with detected / missed targets.

:data:`FIGURES` lists them with a file stem, so a report (one run now, a campaign later)
can render them by name. Key artists carry a ``gid`` (``track-<id>``, ``alt-<id>``,
``energy-<id>``, ``battery-<id>``, ``liftmap``, ``coverage``, ``thermal-bars``) so that tests
and callers can find the plotted data without depending on drawing order.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from matplotlib.figure import Figure

from skysurf.analysis.figure_kit import (
    STATE_COLOURS,
    glider_colour,
    motor_spans,
    new_figure,
    no_data,
    state_spans,
    thermals_near_tracks,
)
from skysurf.analysis.map_figures import (
    coverage_figure,
    coverage_grid,
    lift_map_figure,
    lift_map_grid,
    thermal_lifecycle_figure,
)
from skysurf.analysis.track_figures import altitude_energy_figure, battery_figure, tracks_figure
from skysurf.runfolder import RunFolder

__all__ = [
    "FIGURES",
    "STATE_COLOURS",
    "FigureSpec",
    "altitude_energy_figure",
    "battery_figure",
    "coverage_figure",
    "coverage_grid",
    "glider_colour",
    "lift_map_figure",
    "lift_map_grid",
    "motor_spans",
    "new_figure",
    "no_data",
    "state_spans",
    "thermal_lifecycle_figure",
    "thermals_near_tracks",
    "tracks_figure",
]

# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FigureSpec:
    """A figure of one run: its file stem, drawing function and one-line caption."""

    stem: str
    title: str
    draw: Callable[[RunFolder], Figure]
    caption: str


FIGURES: tuple[FigureSpec, ...] = (
    FigureSpec(
        "tracks",
        "Tracks",
        tracks_figure,
        "Glider tracks over the RoI coloured by soaring state; orange discs are thermal "
        "footprints at their birth position (darker = stronger, outlined = entered).",
    ),
    FigureSpec(
        "altitude_energy",
        "Altitude and energy",
        altitude_energy_figure,
        "Altitude z and total energy height E = V²/2g + z per glider, background shaded by "
        "state, with the Z_min, Z and Z_max lines.",
    ),
    FigureSpec(
        "battery",
        "Battery",
        battery_figure,
        "Battery remaining per glider with the reserve B_d; the strip below shows when each "
        "motor ran.",
    ),
    FigureSpec(
        "lift_map",
        "Lift map",
        lift_map_figure,
        "The gliders' lift maps summed over the once-a-minute snapshots (weight × strength), "
        "with the mapped features and the true thermals that were entered.",
    ),
    FigureSpec(
        "thermal_lifecycle",
        "Thermal lifecycles",
        thermal_lifecycle_figure,
        "Each thermal alive during the mission from birth to death, coloured by core "
        "strength; outlined bars were entered, triangles mark the entries per glider.",
    ),
    FigureSpec(
        "coverage",
        "Coverage and detections",
        coverage_figure,
        "Time each grid cell (50 m, coarser for large RoIs) spent inside a camera footprint "
        "(grey: never seen), with the "
        "detected targets in red and the undetected ones faint.",
    ),
)
