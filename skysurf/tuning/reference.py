"""References the tuner flies: a schedule of steps on the five command signals and a path.

A reference is a tuple of segments flown back to back in one JSBSim episode after a short
unscored settle. Each segment exercises one tracked signal (the paper's e_phi, e_theta,
e_psi, e_z, e_Va and e_path) in the flight mode that uses it, with steps relative to the
value held when the segment begins, so a segment does not depend on where the last one
ended. `TRAIN` is what the tuners optimise; `HELD_OUT` (other step sizes and signs, another
airspeed, another path and gust realisation) is used only to judge the tuned gains.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, replace

from skysurf.units import RAD_PER_DEG


class Signal(enum.Enum):
    """A tracked signal (one objective each, plus control effort)."""

    PHI = "e_phi"
    THETA = "e_theta"
    PSI = "e_psi"
    Z = "e_z"
    VA = "e_Va"
    PATH = "e_path"


TRACKED = tuple(s.value for s in Signal)
OBJECTIVES = (*TRACKED, "effort")


class SegmentMode(enum.Enum):
    """How the autopilot flies a segment."""

    GLIDE_BANK = "glide_bank"  # airspeed on elevator, bank hold
    GLIDE_PITCH = "glide_pitch"  # pitch hold, bank hold (wings level)
    GLIDE_HEADING = "glide_heading"  # airspeed on elevator, heading hold
    POWERED_HEADING = "powered_heading"  # altitude on elevator, airspeed on throttle, heading


@dataclass(frozen=True)
class Segment:
    """One segment: a signal, a mode, and steps (start time in the segment, offset) in SI.

    Offsets are radians for angles, metres for altitude, m/s for airspeed, relative to the
    value held at the segment's start. A PATH segment instead carries a route in the frame
    of the glider's track at its start: (along_m, cross_m) points, cross positive to the
    right; the reference path starts `cross_offset_m` beside the glider.
    """

    signal: Signal
    mode: SegmentMode
    duration_s: float
    steps: tuple[tuple[float, float], ...] = ()
    route: tuple[tuple[float, float], ...] = ()
    cross_offset_m: float = 0.0

    @property
    def amplitude(self) -> float:
        """The normaliser of this segment's error: its largest step (or the path offset)."""
        if self.signal is Signal.PATH:
            return max(abs(self.cross_offset_m), 10.0)
        return max(abs(v) for _, v in self.steps)


@dataclass(frozen=True)
class Reference:
    """A whole reference episode: where it starts, its segments, and its gust realisation."""

    name: str
    segments: tuple[Segment, ...]
    alt_m: float = 800.0
    airspeed_mps: float = 11.0
    settle_s: float = 10.0
    gust_seed: int = 1
    gust_sd_mps: float = 0.3  # horizontal; vertical is half of it
    gust_tau_s: float = 3.0

    @property
    def duration_s(self) -> float:
        return self.settle_s + sum(s.duration_s for s in self.segments)

    def at(self, *, alt_m: float | None = None, airspeed_mps: float | None = None) -> Reference:
        """The same reference flown from another operating point (periodic tuning)."""
        return replace(
            self,
            alt_m=self.alt_m if alt_m is None else alt_m,
            airspeed_mps=self.airspeed_mps if airspeed_mps is None else airspeed_mps,
        )


_DEG = RAD_PER_DEG

TRAIN = Reference(
    name="train",
    segments=(
        Segment(Signal.PHI, SegmentMode.GLIDE_BANK, 14.0, ((0.0, 20 * _DEG), (6.0, -20 * _DEG))),
        Segment(Signal.VA, SegmentMode.GLIDE_BANK, 12.0, ((0.0, 2.0), (6.0, 0.0))),
        Segment(Signal.THETA, SegmentMode.GLIDE_PITCH, 10.0, ((0.0, 3 * _DEG), (5.0, -2 * _DEG))),
        Segment(
            Signal.PSI, SegmentMode.GLIDE_HEADING, 20.0, ((0.0, 30 * _DEG), (12.0, -10 * _DEG))
        ),
        Segment(Signal.Z, SegmentMode.POWERED_HEADING, 18.0, ((0.0, 20.0),)),
        Segment(Signal.VA, SegmentMode.POWERED_HEADING, 10.0, ((0.0, 2.0),)),
        Segment(
            Signal.PATH,
            SegmentMode.GLIDE_HEADING,
            22.0,
            route=((150.0, 25.0), (150.0 + 120.0 * 0.5, 25.0 + 120.0 * 0.866)),
            cross_offset_m=25.0,
        ),
    ),
    gust_seed=11,
)

HELD_OUT = Reference(
    name="held_out",
    segments=(
        Segment(Signal.PHI, SegmentMode.GLIDE_BANK, 14.0, ((0.0, -25 * _DEG), (7.0, 15 * _DEG))),
        Segment(Signal.VA, SegmentMode.GLIDE_BANK, 12.0, ((0.0, -1.5), (6.0, 1.0))),
        Segment(Signal.THETA, SegmentMode.GLIDE_PITCH, 10.0, ((0.0, -2 * _DEG), (5.0, 3.5 * _DEG))),
        Segment(
            Signal.PSI, SegmentMode.GLIDE_HEADING, 20.0, ((0.0, -40 * _DEG), (12.0, 15 * _DEG))
        ),
        Segment(Signal.Z, SegmentMode.POWERED_HEADING, 18.0, ((0.0, -15.0),)),
        Segment(Signal.VA, SegmentMode.POWERED_HEADING, 10.0, ((0.0, -1.5),)),
        Segment(
            Signal.PATH,
            SegmentMode.GLIDE_HEADING,
            22.0,
            route=((120.0, -30.0), (120.0 + 140.0 * 0.259, -30.0 - 140.0 * 0.966)),
            cross_offset_m=-30.0,
        ),
    ),
    airspeed_mps=12.0,
    gust_seed=23,
)

REFERENCES = {"train": TRAIN, "held_out": HELD_OUT}
