"""Validation shared by the world's value objects."""

from __future__ import annotations

import math


def check_finite(owner: str, **values: object) -> None:
    """Raise ValueError naming `owner.field` for any value that is not a finite number."""
    for name, value in values.items():
        try:
            ok = math.isfinite(float(value))  # type: ignore[arg-type]
        except (TypeError, ValueError):
            ok = False
        if not ok:
            raise ValueError(f"{owner}.{name} must be a finite number, got {value!r}")


def prewarmed_births(
    rng,
    rate_per_km2_h: float,
    area_km2: float,
    duration_s: float,
    life_min_s: float,
    life_max_s: float,
):
    """Births and lives of a homogeneous Poisson process pre-warmed from -life_max_s, so the
    population is stationary at t = 0 (given the count, births are uniform order
    statistics). Draw order: count, births, lives; callers draw their own fields after."""
    import numpy as np

    start_s = -life_max_s
    mean_n = rate_per_km2_h * area_km2 * (duration_s - start_s) / 3600.0
    n = int(rng.poisson(mean_n))
    birth_s = np.sort(rng.uniform(start_s, duration_s, n))
    life_s = rng.uniform(life_min_s, life_max_s, n)
    return n, birth_s, life_s
