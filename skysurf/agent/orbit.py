"""A circling state's book-keeping: the heading turned, the climb, and where lift was felt."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from skysurf.guidance.waypoints import bearing_rad, distance_m
from skysurf.interfaces.state import SensedState


@dataclass
class Orbit:
    """One orbit: where and when it began, its centre and radius, and its samples."""

    start_t_s: float
    start_alt_m: float
    last_heading_rad: float
    centre_xy: tuple[float, float]
    radius_m: float = 0.0  # a searching orbit's radius
    turned_rad: float = 0.0
    holds: int = 0  # times its turn started again (lift met, the first turn held back)
    samples: list[tuple[float, float, float]] = field(default_factory=list)  # x, y, netto

    @property
    def complete(self) -> bool:
        """A full turn (360 deg of heading) is flown."""
        return abs(self.turned_rad) >= 2.0 * math.pi

    def track(self, s: SensedState, netto_mps: float) -> None:
        """One guidance-rate sample: the heading turned since the last, and the lift here."""
        d = (s.heading_rad - self.last_heading_rad + math.pi) % (2 * math.pi) - math.pi
        self.turned_rad += d
        self.last_heading_rad = s.heading_rad
        self.samples.append((s.x_m, s.y_m, netto_mps))

    def climb_mps(self, s: SensedState) -> float | None:
        """The mean climb since the orbit began (None for the first 5 s)."""
        if s.t_s - self.start_t_s < 5.0:
            return None
        return (s.alt_m - self.start_alt_m) / (s.t_s - self.start_t_s)

    def core_xy(self) -> tuple[float, float]:
        """Netto-weighted centroid of the positive-lift samples (the centre if none)."""
        pts = [(x, y, w) for x, y, w in self.samples if w > 0]
        if not pts:
            return self.centre_xy
        wsum = sum(w for *_, w in pts)
        return (sum(x * w for x, _, w in pts) / wsum, sum(y * w for _, y, w in pts) / wsum)


def orbit_heading(pos, centre, radius_m: float, turn_direction: int) -> float:
    """Heading that follows a circle of radius_m around centre in the turn direction."""
    radial = bearing_rad(centre, pos)
    tangent = radial + turn_direction * math.pi / 2
    err = (distance_m(centre, pos) - radius_m) / radius_m
    return (tangent + turn_direction * math.atan(1.5 * err)) % (2 * math.pi)
