"""Ground targets of the surveillance mission: a target, a field of targets and a spawner.

The paper's world (skysurf paper Sec. 3 and 5): targets
appear at random places and times over the region of interest, live 6 to 30 min and are
then gone; a glider sees a target when the target's ground distance to the glider is at most
its camera's footprint radius z tan(theta/2) (Alg. 1, d_tij; see ``skysurf.sensors.camera``).
Targets are born by a Poisson process over the region and the spawner is pre-warmed, so the
field is already stationary at t = 0: the paper scenario (6 km x 6 km, 6 h) yields about 1790
targets, about 85 of them alive at any moment.

Frame and units: local flat-earth frame, x east, y north, metres; times in seconds of
simulated time. Targets do not move. Randomness only through a caller's
``numpy.random.Generator``.

Speed (``TargetField.within`` in the 6 h paper field, ~1790 targets of which ~85 alive;
timeit, Python 3.11, development container): ~3 us per call while the live set is unchanged
(it changes about every 6 s of simulated time in the paper field), ~4 us averaged over a 1 Hz
sweep of the whole 6 h; ``Camera.observe`` adds ~2.5 us of tuple building. The live set is
cached with the time interval over which it is valid, as ``ThermalField`` does, so the
per-call cost does not grow with the total number of targets.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from skysurf.world._checks import check_finite as _check_finite
from skysurf.world._checks import prewarmed_births

__all__ = [
    "Target",
    "TargetField",
    "TargetSpawnConfig",
    "spawn_targets",
]

FloatArray = NDArray[np.float64]
IdArray = NDArray[np.int64]


# --------------------------------------------------------------------------------------------
# One target
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Target:
    """One ground target at (``x_m``, ``y_m``) (x east, y north), alive on
    [birth_s, birth_s + life_s)."""

    id: int
    x_m: float
    y_m: float
    birth_s: float
    life_s: float

    def __post_init__(self) -> None:
        _check_finite(
            "Target", x_m=self.x_m, y_m=self.y_m, birth_s=self.birth_s, life_s=self.life_s
        )
        if self.life_s <= 0.0:
            raise ValueError(f"Target.life_s must be > 0, got {self.life_s!r}")

    @property
    def death_s(self) -> float:
        """Time at which the target disappears (first instant it is no longer alive)."""
        return self.birth_s + self.life_s

    def is_alive(self, t_s: float) -> bool:
        """True on [birth_s, birth_s + life_s)."""
        return self.birth_s <= t_s < self.death_s


# --------------------------------------------------------------------------------------------
# A field of targets
# --------------------------------------------------------------------------------------------


class TargetField:
    """A set of targets held as numpy arrays sorted by birth (then id).

    The live set and the time interval between the surrounding birth/death events, over
    which it stays unchanged, are cached: repeated queries at nearby times cost one interval
    check plus one vectorised distance test over the live targets only.
    """

    def __init__(self, targets: Sequence[Target]) -> None:
        ordered = sorted(targets, key=lambda tg: (tg.birth_s, tg.id))
        ids = [tg.id for tg in ordered]
        if len(set(ids)) != len(ids):
            raise ValueError("TargetField: target ids must be unique")
        self._targets = tuple(ordered)
        self._id = np.array(ids, dtype=np.int64)
        self._x_m = np.array([tg.x_m for tg in ordered], dtype=float)
        self._y_m = np.array([tg.y_m for tg in ordered], dtype=float)
        self._birth_s = np.array([tg.birth_s for tg in ordered], dtype=float)
        self._death_s = self._birth_s + np.array([tg.life_s for tg in ordered], dtype=float)
        for arr in (self._id, self._x_m, self._y_m, self._birth_s, self._death_s):
            arr.flags.writeable = False
        # All event times (births and deaths), sorted: the live set is constant in between.
        self._events_s = np.unique(np.concatenate([self._birth_s, self._death_s]))
        self._cache_lo_s = math.inf  # live set valid on [lo, hi)
        self._cache_hi_s = -math.inf
        self._cache_idx = np.empty(0, dtype=np.intp)
        self._cache_x_m = np.empty(0)
        self._cache_y_m = np.empty(0)

    # -- container protocol ------------------------------------------------------------------
    @property
    def targets(self) -> tuple[Target, ...]:
        """All targets, sorted by birth."""
        return self._targets

    def __len__(self) -> int:
        return len(self._targets)

    @property
    def ids(self) -> IdArray:
        """Target ids in field order (by birth); read-only."""
        return self._id

    @property
    def x_m(self) -> FloatArray:
        """Target x (east) positions in field order; read-only."""
        return self._x_m

    @property
    def y_m(self) -> FloatArray:
        """Target y (north) positions in field order; read-only."""
        return self._y_m

    @property
    def birth_s(self) -> FloatArray:
        """Birth times in field order (ascending); read-only."""
        return self._birth_s

    @property
    def death_s(self) -> FloatArray:
        """Death times in field order; read-only."""
        return self._death_s

    # -- live set ----------------------------------------------------------------------------
    def _select(self, t_s: float) -> None:
        """Cache the targets alive at ``t_s`` with the interval [lo, hi) between the
        surrounding birth/death events, over which the live set is unchanged."""
        idx = np.flatnonzero((self._birth_s <= t_s) & (t_s < self._death_s))
        k = int(np.searchsorted(self._events_s, t_s, side="right"))
        self._cache_lo_s = float(self._events_s[k - 1]) if k > 0 else -math.inf
        self._cache_hi_s = float(self._events_s[k]) if k < len(self._events_s) else math.inf
        self._cache_idx = idx
        self._cache_x_m = self._x_m[idx]
        self._cache_y_m = self._y_m[idx]

    def _live_idx(self, t_s: float) -> NDArray[np.intp]:
        if not self._cache_lo_s <= t_s < self._cache_hi_s:
            if not math.isfinite(t_s):
                raise ValueError(f"TargetField: t_s must be finite, got {t_s!r}")
            self._select(t_s)
        return self._cache_idx

    def alive_mask(self, t_s: float) -> NDArray[np.bool_]:
        """Boolean mask over the targets in field order: alive at ``t_s``."""
        mask = np.zeros(len(self._targets), dtype=bool)
        mask[self._live_idx(t_s)] = True
        return mask

    def n_alive(self, t_s: float) -> int:
        """Number of targets alive at ``t_s`` (N_t(t) of Eq. F1)."""
        return int(self._live_idx(t_s).size)

    def live(self, t_s: float) -> list[Target]:
        """Targets alive at ``t_s``, in birth order."""
        return [self._targets[i] for i in self._live_idx(t_s)]

    # -- queries -----------------------------------------------------------------------------
    def within_index(self, x_m: float, y_m: float, radius_m: float, t_s: float) -> NDArray[np.intp]:
        """Field indices of the targets alive at ``t_s`` whose ground distance to
        (``x_m``, ``y_m``) is at most ``radius_m`` (inclusive, as d_tij), in field order."""
        idx = self._live_idx(t_s)
        if idx.size == 0 or not radius_m >= 0.0:
            return idx[:0]
        dx = self._cache_x_m - x_m
        dy = self._cache_y_m - y_m
        dx *= dx
        dy *= dy
        dx += dy
        return idx[dx <= radius_m * radius_m]

    def within(self, x_m: float, y_m: float, radius_m: float, t_s: float) -> IdArray:
        """Ids of the targets alive at ``t_s`` within ``radius_m`` (ground distance, inclusive)
        of (``x_m``, ``y_m``), in field (birth) order. A negative radius sees nothing."""
        return self._id[self.within_index(x_m, y_m, radius_m, t_s)]

    def within_scalar(self, x_m: float, y_m: float, radius_m: float, t_s: float) -> list[int]:
        """Plain-Python reference of ``within`` (used by tests)."""
        return [
            tg.id
            for tg in self._targets
            if tg.is_alive(t_s) and math.hypot(tg.x_m - x_m, tg.y_m - y_m) <= radius_m
        ]


# --------------------------------------------------------------------------------------------
# Spawner
# --------------------------------------------------------------------------------------------

# The paper has 1790 targets over 6 h in 6 km x 6 km with lives of 6 to 30 min. With
# pre-warming, the targets whose life overlaps [0, T] are those born in [-life, T], so the
# expected count is rate * area * (T + mean life) = rate * 36 km2 * (6 h + 1080 s)
# -> rate = 7.892 / km2 / h; the mean number alive is then rate * area * mean life = 85.2.
_PAPER_RATE_PER_KM2_H = 1790.0 / (36.0 * (6.0 + 1080.0 / 3600.0))


@dataclass(frozen=True)
class TargetSpawnConfig:
    """Parameters of the target birth process (defaults: the paper scenario).

    Targets are born by a Poisson process of ``rate_per_km2_h`` per km2 per hour, uniformly
    over the region [x_min_m, x_max_m] x [y_min_m, y_max_m], with a life uniform in
    [life_min_s, life_max_s].
    """

    x_min_m: float = 0.0
    y_min_m: float = 0.0
    x_max_m: float = 6000.0
    y_max_m: float = 6000.0
    life_min_s: float = 360.0
    life_max_s: float = 1800.0
    rate_per_km2_h: float = _PAPER_RATE_PER_KM2_H

    def __post_init__(self) -> None:
        name = type(self).__name__
        _check_finite(name, **{k: getattr(self, k) for k in self.__dataclass_fields__})

        def fail(field: str, rule: str) -> None:
            raise ValueError(f"{name}.{field} {rule}")

        for lo, hi in (("x_min_m", "x_max_m"), ("y_min_m", "y_max_m")):
            if not getattr(self, lo) < getattr(self, hi):
                fail(lo, f"({getattr(self, lo)}) must be < {hi} ({getattr(self, hi)})")
        if not self.life_min_s > 0.0:
            fail("life_min_s", f"({self.life_min_s}) must be > 0")
        if not self.life_min_s <= self.life_max_s:
            fail("life_min_s", f"({self.life_min_s}) must be <= life_max_s ({self.life_max_s})")
        if not self.rate_per_km2_h >= 0.0:
            fail("rate_per_km2_h", f"({self.rate_per_km2_h}) must be >= 0")

    @property
    def area_km2(self) -> float:
        """Area of the spawn region."""
        return (self.x_max_m - self.x_min_m) * (self.y_max_m - self.y_min_m) / 1e6

    @property
    def mean_life_s(self) -> float:
        """Mean target life."""
        return 0.5 * (self.life_min_s + self.life_max_s)

    @property
    def mean_alive(self) -> float:
        """Expected number of targets alive at any time."""
        return self.rate_per_km2_h * self.area_km2 * self.mean_life_s / 3600.0

    def expected_count(self, duration_s: float) -> float:
        """Expected number of targets whose life overlaps [0, duration_s]."""
        return self.rate_per_km2_h * self.area_km2 * (duration_s + self.mean_life_s) / 3600.0


def spawn_targets(
    config: TargetSpawnConfig, duration_s: float, rng: np.random.Generator
) -> list[Target]:
    """Targets whose life overlaps [0, duration_s], from a pre-warmed Poisson birth process.

    Births run from -life_max_s (so the field is stationary at t = 0) to duration_s; a target
    is kept if it is still alive after t = 0 (birth + life > 0); ids are 1..N in birth order.
    The same generator state gives bit-identical output.
    """
    if not isinstance(rng, np.random.Generator):
        raise TypeError("spawn_targets: rng must be a numpy.random.Generator")
    if not (math.isfinite(duration_s) and duration_s > 0.0):
        raise ValueError(f"spawn_targets: duration_s must be > 0, got {duration_s!r}")
    c = config
    n, birth_s, life_s = prewarmed_births(
        rng, c.rate_per_km2_h, c.area_km2, duration_s, c.life_min_s, c.life_max_s
    )
    x_m = rng.uniform(c.x_min_m, c.x_max_m, n)
    y_m = rng.uniform(c.y_min_m, c.y_max_m, n)
    keep = np.flatnonzero(birth_s + life_s > 0.0)
    return [
        Target(
            id=k + 1,
            x_m=float(x_m[i]),
            y_m=float(y_m[i]),
            birth_s=float(birth_s[i]),
            life_s=float(life_s[i]),
        )
        for k, i in enumerate(keep)
    ]
