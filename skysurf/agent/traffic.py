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

A strategy may also let gliders share a level (``join_level_m``, beyond the paper): a glider
joins a circler at its height only from at least ``join_level_m`` plus the entry margin away
in 3-D, and the later of the two leaves as soon as they are closer than ``join_level_m``.
Centring pulls both towards one core, so they converge; leaving takes a turn out of the
circle, in which the gap kept closing by about 20 m on ``paper.toml`` (a yield at R_safe +
the margin, 40 m, passed at 19.5 m): the yield distance leaves that room above R_safe, and
the entry margin keeps a glider that just joined from leaving at once.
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


def _dist3_m(xyz: tuple[float, float, float], r: Track) -> float:
    return math.dist(xyz, (r.x_m, r.y_m, r.z_m))


def crowded(
    own_id: int,
    xyz: tuple[float, float, float],
    traffic: Iterable[Track],
    rules: StackingRules,
    join_level_m: float | None = None,
) -> Track | None:
    """The glider that already circles here within the stacking band, if any. With
    ``join_level_m`` (a strategy's rule beyond the paper), a glider circling at this level
    leaves room if it is at least that plus the entry margin away in 3-D (the two share the
    circle, apart, and the joiner is not at once within the yield distance)."""
    band = rules.r_safe_m + rules.entry_margin_m
    for r in traffic:
        if r.glider_id == own_id:
            continue
        reach = rules.same_thermal_m if r.circling else rules.passing_m
        if _near(xyz[:2], r, reach) and abs(r.z_m - xyz[2]) < band:
            room_m = None if join_level_m is None else join_level_m + rules.entry_margin_m
            if r.circling and room_m is not None and _dist3_m(xyz, r) >= room_m:
                continue
            return r
    return None


def crowded_circling(
    own_id: int,
    xyz: tuple[float, float, float],
    traffic: Iterable[Track],
    rules: StackingRules,
    join_level_m: float | None = None,
) -> Track | None:
    """The glider circling within ``same_thermal_m`` of ``xyz`` in the stacking band, if any
    (a mapped lift it circles in is taken for a glider at that height)."""
    return crowded(own_id, xyz, [r for r in traffic if r.circling], rules, join_level_m)


def must_yield(
    own_id: int,
    xyz: tuple[float, float, float],
    since_s: float,
    traffic: Iterable[Track],
    rules: StackingRules,
    join_level_m: float | None = None,
) -> Track | None:
    """The glider this one (circling since ``since_s``) must give the thermal to, if any.
    With ``join_level_m``, gliders sharing a level yield only when closer than that in 3-D,
    not for being at the same height."""
    band = rules.r_safe_m + rules.yield_margin_m
    for r in traffic:
        if r.glider_id == own_id or not r.circling:
            continue
        if not (_near(xyz[:2], r, rules.same_thermal_m) and abs(r.z_m - xyz[2]) < band):
            continue
        if join_level_m is not None and _dist3_m(xyz, r) >= join_level_m:
            continue
        if (r.circling_since_s, r.glider_id) < (since_s, own_id):
            return r
    return None
