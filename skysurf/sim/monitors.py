"""Typed monitors of a flown mission: separation, no-fly zones, the ground and the constraints.

They read the truth (true positions, the FDM's rates), never a brain, and only record: the
events they log and the counts the summary reports. Separation and zones are watched at the
guidance rate (so is the ground), the constraints at every decision tick.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

from shapely import contains_xy, prepare

from skysurf.runfolder.summary import ConstraintSummary
from skysurf.sensors import radio
from skysurf.spatial import INDEX_FROM, pairs_within
from skysurf.units import G_MPS2

__all__ = [
    "GROUND_CONTACT_M",
    "ConstraintMonitor",
    "GroundMonitor",
    "SeparationMonitor",
    "ZoneMonitor",
]

Point3 = tuple[float, float, float]

GROUND_CONTACT_M = 1.0
"""Height of the CG above the flat ground (m) at or below which a glider is at the ground: a
skid or a wing tip touches or is about to (the Phoenix's skids sit 0.06 m below its CG, its
wing tips 1.2 m out). JSBSim's contacts keep a glider from sinking through the terrain, so a
glider flown into the ground shows here, or diverges on the impact right after."""


def _widened(radius_m: float) -> float:
    """A radius a little above `radius_m`: the candidates then hold every pair an exact
    `math.dist` test below `radius_m` would keep."""
    return radius_m * (1.0 + 1e-9) + 1e-9


@dataclass
class SeparationMonitor:
    """The minimum 3-D separation, and one 'separation' event per encounter closer than
    R_safe, at its closest point (an encounter ends when the pair is 2 R_safe apart again)."""

    r_safe_m: float
    recorder: object
    min_separation_m: float = math.inf
    encounters: int = 0
    _close: dict[tuple[int, int], tuple[float, float]] = field(default_factory=dict)

    def observe(self, pts: Sequence[tuple[int, Point3]], t_s: float) -> None:
        """The airborne gliders' (index, position) at ``t_s``."""
        r_safe = self.r_safe_m
        for a, b in self._pairs(pts):
            i, pi = pts[a]
            j, pj = pts[b]
            d = math.dist(pi, pj)
            if d < self.min_separation_m:
                self.min_separation_m = d
            pair = (i, j)
            if d < r_safe:
                if d < self._close.get(pair, (math.inf, 0.0))[0]:
                    self._close[pair] = (d, t_s)
            elif pair in self._close and d > 2.0 * r_safe:
                self._log(pair)

    def _pairs(self, pts: Sequence[tuple[int, Point3]]) -> list[tuple[int, int]]:
        """The (a < b) positions in `pts` to look at, in order: every pair of a small fleet;
        of a large one, the pairs that can change something (closer than the minimum so far
        or than 2 R_safe, or an open encounter), found through the spatial index."""
        n = len(pts)
        if n < INDEX_FROM or math.isinf(self.min_separation_m):
            return [(a, b) for a in range(n) for b in range(a + 1, n)]
        radius = _widened(max(2.0 * self.r_safe_m, self.min_separation_m))
        found = set(pairs_within([p for _, p in pts], radius, index=True))
        if self._close:
            where = {i: a for a, (i, _) in enumerate(pts)}
            for i, j in self._close:
                if i in where and j in where:
                    a, b = where[i], where[j]
                    found.add((min(a, b), max(a, b)))
        return sorted(found)

    def close(self) -> None:
        """End of the mission: log the encounters still open."""
        for pair in list(self._close):
            self._log(pair)

    def _log(self, pair: tuple[int, int]) -> None:
        d, t_s = self._close.pop(pair)
        i, j = pair
        self.encounters += 1
        self.recorder.event(
            t_s,
            i + 1,
            "separation",
            reason=f"{d:.1f} m from glider {j + 1} (R_safe {self.r_safe_m:g} m)",
        )


@dataclass
class ZoneMonitor:
    """Glider-seconds inside the no-fly zones, and a 'no_fly' event at each entry."""

    union: object | None  # the zones' union (None: no zones)
    dt_s: float  # the time one observation stands for (1 / guidance_hz)
    recorder: object
    glider_s: float = 0.0
    _inside: set[int] = field(default_factory=set)

    def __post_init__(self) -> None:
        if self.union is not None:
            prepare(self.union)

    def observe(self, pts: Sequence[tuple[int, Point3]], t_s: float) -> None:
        if self.union is None:
            return
        for i, p in pts:
            if contains_xy(self.union, p[0], p[1]):
                self.glider_s += self.dt_s
                if i not in self._inside:
                    self._inside.add(i)
                    self.recorder.event(t_s, i + 1, "no_fly", reason="entered a no-fly zone")
            else:
                self._inside.discard(i)


@dataclass
class GroundMonitor:
    """A 'ground' event each time a glider comes down to the ground (its CG within
    `GROUND_CONTACT_M` of `ground_m`), and the glider-seconds spent there."""

    ground_m: float  # the flat ground's altitude (region.ground_alt_m; JSBSim's terrain)
    dt_s: float  # the time one observation stands for (1 / guidance_hz)
    recorder: object
    glider_s: float = 0.0
    _down: set[int] = field(default_factory=set)

    def observe(self, pts: Sequence[tuple[int, Point3]], t_s: float) -> None:
        floor = self.ground_m + GROUND_CONTACT_M
        for i, p in pts:
            if p[2] <= floor or not math.isfinite(p[2]):
                self.glider_s += self.dt_s
                if i not in self._down:
                    self._down.add(i)
                    height = p[2] - self.ground_m
                    self.recorder.event(
                        t_s, i + 1, "ground", reason=f"at the ground ({height:.2f} m above it)"
                    )
            else:
                self._down.discard(i)


@dataclass
class ConstraintMonitor:
    """Per decision tick: the radio network connected, camera footprints overlapping, turn
    rates above the airframe's coordinated limit at its bank limit; and the lift messages the
    radio delivered."""

    bank_max_rad: float
    ticks: int = 0
    connected: int = 0
    overlap: int = 0
    turn_violations: int = 0
    lift_messages: int = 0

    def observe(self, states: Sequence, labels: Sequence[int], radii_m: Sequence[float]) -> None:
        """The airborne gliders' true states, radio components and footprint radii."""
        self.connected += radio.connected(labels)
        pos = [(s.x_m, s.y_m) for s in states]
        reach = _widened(2.0 * max(radii_m, default=0.0))
        self.overlap += any(
            radio.footprints_overlap(pos[i], radii_m[i], pos[j], radii_m[j])
            for i, j in pairs_within(pos, reach)
        )
        for s in states:
            limit = G_MPS2 * math.tan(self.bank_max_rad) / max(s.tas_mps, 1.0)
            if abs(s.r_radps) > 1.05 * limit:
                self.turn_violations += 1

    def summary(self, separation: SeparationMonitor, zones: ZoneMonitor) -> ConstraintSummary:
        n = max(self.ticks, 1)
        sep = separation.min_separation_m
        return ConstraintSummary(
            network_connected_frac=self.connected / n,
            fov_overlap_frac=self.overlap / n,
            min_separation_m=sep if math.isfinite(sep) else None,
            separation_violations=separation.encounters,
            no_fly_glider_s=round(zones.glider_s, 6),
            turn_rate_violation_glider_s=self.turn_violations,
            lift_messages_delivered=self.lift_messages,
        )
