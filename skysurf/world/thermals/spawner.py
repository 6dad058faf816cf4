"""Where and when thermals are born: a pre-warmed Poisson process over the region.

Thermals are born uniformly over the region with uniform radius, core strength and life, and
the process is pre-warmed so the field is already stationary at t = 0. Randomness only through
a caller's ``numpy.random.Generator``; the same generator state gives bit-identical thermals.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from skysurf.world._checks import check_finite as _check_finite
from skysurf.world._checks import prewarmed_births
from skysurf.world.thermals.thermal import Thermal

__all__ = ["ThermalSpawnConfig", "spawn_thermals"]

FloatArray = NDArray[np.float64]


# The paper has 598 thermals over 6 h in 6 km x 6 km. With pre-warming, the thermals whose
# life overlaps [0, T] are those born in [-life, T], so the expected count is
# rate * area * (T + mean life) = rate * 36 km2 * (6 h + 480 s) -> rate = 2.708 / km2 / h;
# the mean number alive is then rate * area * mean life = 13.0.
_PAPER_RATE_PER_KM2_H = 598.0 / (36.0 * (6.0 + 480.0 / 3600.0))


@dataclass(frozen=True)
class ThermalSpawnConfig:
    """Parameters of the thermal birth process (defaults: the paper scenario).

    Thermals are born by a Poisson process of ``rate_per_km2_h`` per km2 per hour over the
    region [x_min_m, x_max_m] x [y_min_m, y_max_m], with uniform radius, core strength and
    life in the given ranges. If ``min_separation_m`` > 0, a candidate centre closer than
    that to a thermal alive at its birth is redrawn, up to ``max_placement_tries`` draws in
    all; a candidate that never fits is dropped.
    """

    x_min_m: float = 0.0
    y_min_m: float = 0.0
    x_max_m: float = 6000.0
    y_max_m: float = 6000.0
    life_min_s: float = 360.0
    life_max_s: float = 600.0
    radius_min_m: float = 50.0
    radius_max_m: float = 100.0
    core_min_mps: float = 0.1
    core_max_mps: float = 4.0
    rate_per_km2_h: float = _PAPER_RATE_PER_KM2_H
    min_separation_m: float = 0.0
    max_placement_tries: int = 20

    def __post_init__(self) -> None:
        name = type(self).__name__
        floats = {k: getattr(self, k) for k in self.__dataclass_fields__}
        del floats["max_placement_tries"]
        _check_finite(name, **floats)

        def fail(field: str, rule: str) -> None:
            raise ValueError(f"{name}.{field} {rule}")

        for lo, hi in (
            ("x_min_m", "x_max_m"),
            ("y_min_m", "y_max_m"),
        ):
            if not getattr(self, lo) < getattr(self, hi):
                fail(lo, f"({getattr(self, lo)}) must be < {hi} ({getattr(self, hi)})")
        for lo, hi in (
            ("life_min_s", "life_max_s"),
            ("radius_min_m", "radius_max_m"),
            ("core_min_mps", "core_max_mps"),
        ):
            if not getattr(self, lo) <= getattr(self, hi):
                fail(lo, f"({getattr(self, lo)}) must be <= {hi} ({getattr(self, hi)})")
        if not self.life_min_s > 0.0:
            fail("life_min_s", f"({self.life_min_s}) must be > 0")
        if not self.radius_min_m > 0.0:
            fail("radius_min_m", f"({self.radius_min_m}) must be > 0")
        if not self.core_min_mps >= 0.0:
            fail("core_min_mps", f"({self.core_min_mps}) must be >= 0")
        if not self.rate_per_km2_h >= 0.0:
            fail("rate_per_km2_h", f"({self.rate_per_km2_h}) must be >= 0")
        if not self.min_separation_m >= 0.0:
            fail("min_separation_m", f"({self.min_separation_m}) must be >= 0")
        tries = self.max_placement_tries
        if isinstance(tries, bool) or not isinstance(tries, int) or tries < 1:
            fail("max_placement_tries", f"({tries!r}) must be an integer >= 1")

    @property
    def area_km2(self) -> float:
        """Area of the spawn region."""
        return (self.x_max_m - self.x_min_m) * (self.y_max_m - self.y_min_m) / 1e6

    @property
    def mean_alive(self) -> float:
        """Expected number of thermals alive at any time (without separation rejections)."""
        mean_life_s = 0.5 * (self.life_min_s + self.life_max_s)
        return self.rate_per_km2_h * self.area_km2 * mean_life_s / 3600.0

    def expected_count(self, duration_s: float) -> float:
        """Expected number of thermals whose life overlaps [0, duration_s]."""
        mean_life_s = 0.5 * (self.life_min_s + self.life_max_s)
        return self.rate_per_km2_h * self.area_km2 * (duration_s + mean_life_s) / 3600.0


def spawn_thermals(
    config: ThermalSpawnConfig,
    duration_s: float,
    rng: np.random.Generator,
    *,
    wind_en_mps: tuple[float, float] = (0.0, 0.0),
) -> list[Thermal]:
    """Thermals whose life overlaps [0, duration_s], from a pre-warmed Poisson birth process.

    Births run from -life_max_s (so the field is stationary at t = 0) to duration_s; ids are
    1..N in birth order. The same generator state gives bit-identical output. ``wind_en_mps``
    is used only by the separation check, to compare a candidate with drifted centres.
    """
    if not isinstance(rng, np.random.Generator):
        raise TypeError("spawn_thermals: rng must be a numpy.random.Generator")
    if not (math.isfinite(duration_s) and duration_s > 0.0):
        raise ValueError(f"spawn_thermals: duration_s must be > 0, got {duration_s!r}")
    c = config
    n, birth_s, life_s = prewarmed_births(
        rng, c.rate_per_km2_h, c.area_km2, duration_s, c.life_min_s, c.life_max_s
    )
    radius_m = rng.uniform(c.radius_min_m, c.radius_max_m, n)
    core_mps = rng.uniform(c.core_min_mps, c.core_max_mps, n)
    x_m = rng.uniform(c.x_min_m, c.x_max_m, n)
    y_m = rng.uniform(c.y_min_m, c.y_max_m, n)
    keep = birth_s + life_s > 0.0
    if c.min_separation_m > 0.0:
        keep &= _separate(c, birth_s, life_s, x_m, y_m, rng, wind_en_mps)
    out: list[Thermal] = []
    for i in np.flatnonzero(keep):
        out.append(
            Thermal(
                id=len(out) + 1,
                x_m=float(x_m[i]),
                y_m=float(y_m[i]),
                radius_m=float(radius_m[i]),
                core_mps=float(core_mps[i]),
                birth_s=float(birth_s[i]),
                life_s=float(life_s[i]),
            )
        )
    return out


def _separate(
    c: ThermalSpawnConfig,
    birth_s: FloatArray,
    life_s: FloatArray,
    x_m: FloatArray,
    y_m: FloatArray,
    rng: np.random.Generator,
    wind_en_mps: tuple[float, float],
) -> NDArray[np.bool_]:
    """Redraw (in place) centres too close to an accepted thermal alive at the candidate's
    birth; return the mask of accepted candidates (False: no fit within the tries)."""
    we, wn = wind_en_mps
    accepted = np.zeros(len(birth_s), dtype=bool)
    death_s = birth_s + life_s
    sep2 = c.min_separation_m**2
    for i in range(len(birth_s)):
        others = np.flatnonzero(accepted[:i] & (death_s[:i] > birth_s[i]))
        dt = birth_s[i] - birth_s[others]
        ox = x_m[others] + we * dt
        oy = y_m[others] + wn * dt
        for attempt in range(c.max_placement_tries):
            if attempt > 0:
                x_m[i] = rng.uniform(c.x_min_m, c.x_max_m)
                y_m[i] = rng.uniform(c.y_min_m, c.y_max_m)
            if others.size == 0 or np.min((ox - x_m[i]) ** 2 + (oy - y_m[i]) ** 2) >= sep2:
                accepted[i] = True
                break
    return accepted
