"""What HwH returns: a hop, a timed path, and how another glider is predicted."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from skysurf.interfaces.traffic import Track


class Hop(NamedTuple):
    """HwH's answer for the next hop."""

    target_xyz: tuple[float, float, float]  # next sub-destination
    airspeed_mps: float
    heading_rad: float  # heading to fly now (turn-rate limited)
    conflict: bool  # a conflict was predicted and resolved (or could not be)
    reason: str  # free, route, evade, unresolved, escape, arrived


def predict(occ: Track, times_s: ArrayLike) -> NDArray[np.float64]:
    """Positions (n, 3) at ``times_s`` after now with constant turn rate and climb rate."""
    t = np.asarray(times_s, dtype=float)
    v, w, psi = occ.airspeed_mps, occ.turn_rate_rad_s, occ.heading_rad
    if abs(w) < 1e-9:
        dx = v * t * math.sin(psi)
        dy = v * t * math.cos(psi)
    else:
        dx = v / w * (math.cos(psi) - np.cos(psi + w * t))
        dy = v / w * (np.sin(psi + w * t) - math.sin(psi))
    return np.column_stack([occ.x_m + dx, occ.y_m + dy, occ.z_m + occ.climb_mps * t])


@dataclass(frozen=True, eq=False)
class TimedPath:
    """A planned path with the time at each point; the glider is present only in [t0, t_end]."""

    t_s: NDArray[np.float64]
    xyz_m: NDArray[np.float64]
    reached: bool = True
    reason: str = ""
    conflicts: int = 0  # hops in which a conflict was predicted

    def __post_init__(self) -> None:
        t = np.asarray(self.t_s, dtype=float)
        p = np.asarray(self.xyz_m, dtype=float).reshape(-1, 3)
        if len(t) != len(p) or len(t) == 0 or np.any(np.diff(t) < 0):
            raise ValueError("a TimedPath needs as many non-decreasing times as points")
        object.__setattr__(self, "t_s", t)
        object.__setattr__(self, "xyz_m", p)

    @classmethod
    def from_xyz(
        cls, xyz_m: ArrayLike, speed_mps: float, t0_s: float = 0.0, **kwargs: Any
    ) -> TimedPath:
        """Time a polyline flown at a constant speed."""
        p = np.asarray(xyz_m, dtype=float).reshape(-1, 3)
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])
        return cls(t0_s + s / speed_mps, p, **kwargs)

    @property
    def length_m(self) -> float:
        return float(np.sum(np.linalg.norm(np.diff(self.xyz_m, axis=0), axis=1)))

    def positions_at(self, times_s: ArrayLike) -> NDArray[np.float64]:
        """(n, 3) positions at the given times; NaN where the glider is not (yet or any more)."""
        t = np.asarray(times_s, dtype=float)
        out = np.column_stack([np.interp(t, self.t_s, self.xyz_m[:, k]) for k in range(3)])
        out[(t < self.t_s[0]) | (t > self.t_s[-1])] = np.nan
        return out


# ------------------------------------------------------------------------------------------
# The search space: corners of the perceived zones and the remaining length from each
# ------------------------------------------------------------------------------------------
