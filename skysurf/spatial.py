"""Pairs of gliders within a distance, at a cost that grows with the neighbours, not the fleet.

Everything in the loop that pairs gliders (radio components, the separation and footprint
monitors) asks this module for the pairs within a radius. A small fleet is paired directly
(cheaper than building a tree, and the loop the code always had); from `INDEX_FROM` points
on, a `scipy.spatial.cKDTree` proposes the pairs within a slightly larger radius and each is
then decided by the same arithmetic as the direct loop (the squared distance, summed over the
axes in order, against the squared radius). Both paths therefore return the same pairs,
sorted, for any input (tests/test_spatial.py checks it). A caller with its own exact test
(a monitor's `math.dist`) asks for a radius a little above its own and filters.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

__all__ = ["INDEX_FROM", "pairs_within"]

INDEX_FROM = 8  # fleets from this size on pair through the tree
_SLACK = 1e-9  # relative widening of the tree's radius (its arithmetic is not ours)


def _within(p: Sequence[float], q: Sequence[float], r2: float) -> bool:
    return sum((a - b) ** 2 for a, b in zip(p, q, strict=True)) <= r2


def pairs_within(
    points: Sequence[Sequence[float]], radius_m: float, *, index: bool | None = None
) -> list[tuple[int, int]]:
    """Every pair (i < j, sorted) whose squared distance is at most ``radius_m ** 2``.

    ``index`` forces the tree (True) or the direct loop (False); None picks by size.
    """
    n = len(points)
    if n < 2 or not radius_m >= 0.0:
        return []
    if index is None:
        index = n >= INDEX_FROM
    r2 = radius_m * radius_m
    if not index or math.isinf(radius_m):
        return [
            (i, j) for i in range(n) for j in range(i + 1, n) if _within(points[i], points[j], r2)
        ]
    from scipy.spatial import cKDTree

    tree = cKDTree(points)
    near = tree.query_pairs(radius_m * (1.0 + _SLACK) + _SLACK, output_type="ndarray")
    out = [(int(i), int(j)) for i, j in near.tolist() if _within(points[i], points[j], r2)]
    out.sort()
    return out
