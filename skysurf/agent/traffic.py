"""Other gliders as a glider knows them: broadcast states, and the thermal-stacking rules.

Every glider broadcasts a :class:`Track` once per decision tick (position, velocity,
turn rate, whether it circles and since when), heard within radio range like every message.
Two rules keep gliders that share one thermal at least R_safe apart in 3-D (paper
assumption 4: "stacked vertically rather than circling 30 m apart"):

- :func:`crowded`: a glider does not start circling where another already circles within
  the stacking band (``|dz| < R_safe + entry margin``): no room to stack, lift rejected;
  nor within ``passing_m`` of a glider passing by in that band (a circle started next to it
  leaves it no room to evade).
- :func:`must_yield`: of two gliders circling together whose vertical gap shrinks below
  ``R_safe + yield margin``, the one that started circling later leaves (ties: the higher id).

Gliders never share a level: a rule that let two circle one thermal at one height while
they were 60-80 m apart in 3-D broke R_safe twice on ``paper.toml`` (centring draws both
to one core, and the gap closed at up to 12 m/s, faster than a yield at the decision rate
and the turn out can open it); docs/results.md has both encounters.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

from skysurf.interfaces.traffic import Track


@dataclass(frozen=True)
class StackingRules:
    """Distances of the stacking rules (defaults: R_safe 30 m)."""

    r_safe_m: float = 30.0
    same_thermal_m: float = 150.0  # circling gliders closer than this share a thermal
    entry_margin_m: float = 20.0  # vertical room beyond R_safe needed to join
    yield_margin_m: float = 10.0  # vertical gap beyond R_safe below which one leaves
    passing_m: float = 120.0  # nor does it start a circle this close to a passing glider


def _near(a_xy: tuple[float, float], r: Track, dist_m: float) -> bool:
    return math.hypot(r.x_m - a_xy[0], r.y_m - a_xy[1]) < dist_m


def crowded(
    own_id: int,
    xyz: tuple[float, float, float],
    traffic: Iterable[Track],
    rules: StackingRules,
) -> Track | None:
    """The glider that already circles here within the stacking band, if any."""
    band = rules.r_safe_m + rules.entry_margin_m
    for r in traffic:
        if r.glider_id == own_id:
            continue
        reach = rules.same_thermal_m if r.circling else rules.passing_m
        if _near(xyz[:2], r, reach) and abs(r.z_m - xyz[2]) < band:
            return r
    return None


def crowded_circling(
    own_id: int,
    xyz: tuple[float, float, float],
    traffic: Iterable[Track],
    rules: StackingRules,
) -> Track | None:
    """The glider circling within ``same_thermal_m`` of ``xyz`` in the stacking band, if any
    (a mapped lift it circles in is taken for a glider at that height)."""
    return crowded(own_id, xyz, [r for r in traffic if r.circling], rules)


def must_yield(
    own_id: int,
    xyz: tuple[float, float, float],
    since_s: float,
    traffic: Iterable[Track],
    rules: StackingRules,
) -> Track | None:
    """The glider this one (circling since ``since_s``) must give the thermal to, if any."""
    band = rules.r_safe_m + rules.yield_margin_m
    for r in traffic:
        if r.glider_id == own_id or not r.circling:
            continue
        if not (_near(xyz[:2], r, rules.same_thermal_m) and abs(r.z_m - xyz[2]) < band):
            continue
        if (r.circling_since_s, r.glider_id) < (since_s, own_id):
            return r
    return None
