"""Honest climb figures: how much height thermals really gave a glider, and for how long.

``thermal_climb_s`` (the paper-era figure) counts every decision tick spent in a soaring
state with a positive vertical speed, so circling in weak or dying lift counts as climbing.
The two figures here count only what a pilot would call a climb:

- ``thermal_gain_m``: the height gained in thermals, the sum over the glider's soaring
  episodes (maximal runs of ticks in first_turn, exploit or chase_lift with the motor off)
  of each episode's net gain, its last altitude less its first, counted when positive;
- ``strong_climb_s``: the time covered by 30 s windows inside a soaring episode whose mean
  climb is at least w_c_min, the threshold the paper calls worth circling.

Both are pure functions of one glider's decision-tick telemetry (``t_s``, ``alt_m``,
``state``, ``throttle``), so they can be recomputed from any run folder.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from skysurf.interfaces.states import SOARING

__all__ = ["STRONG_CLIMB_WINDOW_S", "soaring_episodes", "strong_climb_s", "thermal_gain_m"]

STRONG_CLIMB_WINDOW_S = 30.0
"""The averaging window of the strong-climb time (the weak-lift window of Alg. 1's rules)."""

_SOARING_VALUES = frozenset(s.value for s in SOARING)


def soaring_episodes(tel: pd.DataFrame) -> list[slice]:
    """The row slices of one glider's telemetry (ordered by time) flown soaring, motor off."""
    mask = tel["state"].isin(_SOARING_VALUES).to_numpy() & (tel["throttle"].to_numpy() == 0.0)
    edges = np.flatnonzero(np.diff(np.concatenate(([False], mask, [False])).astype(np.int8)))
    return [slice(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2], strict=True)]


def thermal_gain_m(tel: pd.DataFrame) -> float:
    """Height gained in thermals (m): the positive net gains of the soaring episodes."""
    alt = tel["alt_m"].to_numpy(dtype=float)
    return float(sum(max(0.0, alt[e.stop - 1] - alt[e.start]) for e in soaring_episodes(tel)))


def strong_climb_s(
    tel: pd.DataFrame, w_c_min_mps: float, dt_s: float, window_s: float = STRONG_CLIMB_WINDOW_S
) -> float:
    """Time (s) covered by ``window_s`` windows of a soaring episode with a mean climb of at
    least ``w_c_min_mps``; ``dt_s`` is the tick period. Episodes shorter than a window never
    count."""
    n = max(1, round(window_s / dt_s))
    alt = tel["alt_m"].to_numpy(dtype=float)
    covered = 0
    for e in soaring_episodes(tel):
        a = alt[e]
        if len(a) <= n:
            continue
        good = (a[n:] - a[:-n]) / (n * dt_s) >= w_c_min_mps  # window [j, j + n]
        covered += int(_intervals_covered(good, n).sum())
    return covered * dt_s


def _intervals_covered(good: NDArray[np.bool_], n: int) -> NDArray[np.bool_]:
    """Which tick intervals (j, j + 1) lie in some good window [j0, j0 + n]."""
    starts = np.zeros(len(good) + n + 1, dtype=np.int64)
    idx = np.flatnonzero(good)
    np.add.at(starts, idx, 1)
    np.add.at(starts, idx + n, -1)
    return np.cumsum(starts)[: len(good) + n - 1] > 0
