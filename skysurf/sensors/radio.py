"""The radio: which gliders hear each other within range T_r, relayed through connected ones.

Messages travel along the connectivity graph (an edge where two gliders are within T_r), so
a glider hears every glider in its connected component; the sim
computes components from positions once per decision tick; brains only see the messages.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from skysurf.spatial import pairs_within


def components(positions_xyz: Sequence[tuple[float, float, float]], range_m: float) -> list[int]:
    """Component label per glider (equal labels hear each other, relays included): the
    smallest index in its component, whatever the order in which links are found."""
    n = len(positions_xyz)
    parent = list(range(n))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i, j in pairs_within(positions_xyz, range_m):
        a, b = find(i), find(j)
        if a != b:
            parent[max(a, b)] = min(a, b)
    return [find(i) for i in range(n)]


def connected(labels: Sequence[int]) -> bool:
    """True when every glider hears every other (one component; eq_const3)."""
    return len(set(labels)) <= 1


def min_separation_m(positions_xyz: Sequence[tuple[float, float, float]]) -> float:
    """Smallest 3-D distance between two gliders (inf with fewer than two)."""
    best = math.inf
    for i in range(len(positions_xyz)):
        for j in range(i + 1, len(positions_xyz)):
            best = min(best, math.dist(positions_xyz[i], positions_xyz[j]))
    return best


def footprints_overlap(
    a_xy: tuple[float, float], ra_m: float, b_xy: tuple[float, float], rb_m: float
) -> bool:
    """Whether two camera footprints (discs) overlap (eq_const4 asks that they do not)."""
    return math.dist(a_xy, b_xy) < ra_m + rb_m
