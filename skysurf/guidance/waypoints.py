"""Following waypoints: the heading to the next one, and when it counts as reached."""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field


def bearing_rad(from_xy: tuple[float, float], to_xy: tuple[float, float]) -> float:
    """True heading from one local point to another (0 = north, clockwise)."""
    return math.atan2(to_xy[0] - from_xy[0], to_xy[1] - from_xy[1]) % (2.0 * math.pi)


def distance_m(a: tuple[float, float], b: tuple[float, float]) -> float:
    return math.hypot(b[0] - a[0], b[1] - a[1])


@dataclass
class Route:
    """An ordered list of waypoints with a cursor; reached within `accept_m`."""

    points: list[tuple[float, float]] = field(default_factory=list)
    accept_m: float = 40.0
    index: int = 0

    @classmethod
    def of(cls, points: Sequence[tuple[float, float]], accept_m: float = 40.0) -> Route:
        return cls([tuple(p) for p in points], accept_m)

    @property
    def done(self) -> bool:
        return self.index >= len(self.points)

    @property
    def target(self) -> tuple[float, float] | None:
        return None if self.done else self.points[self.index]

    def advance(self, position_xy: tuple[float, float]) -> bool:
        """Move the cursor past every waypoint within reach; True if one was reached."""
        reached = False
        while not self.done and distance_m(position_xy, self.points[self.index]) <= self.accept_m:
            self.index += 1
            reached = True
        return reached

    def progress_m(self, position_xy: tuple[float, float]) -> float:
        """How far along the route a glider at ``position_xy`` is (m): the route's length up
        to the waypoint flown to, less the distance still to it (negative before the first)."""
        pts = self.points
        upto = sum(distance_m(a, b) for a, b in itertools.pairwise(pts[: self.index + 1]))
        if self.done:
            return upto
        return upto - distance_m(position_xy, pts[self.index])

    def remaining(self) -> int:
        return len(self.points) - self.index
