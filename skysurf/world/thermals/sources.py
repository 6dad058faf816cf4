"""Thermals that recur at persistent ground sources, mixed with uniform (Poisson) births.

Over favourable ground, real convective layers release thermals again and again from the same
places. The statistics (every draw from the caller's generator, so one seed gives one field):

- ``round(per_km2 * area)`` sources (at least one), placed uniformly over the region's box;
- each source draws once a radius and a core strength, uniform in the spawner's ranges, and a
  mean period P uniform in [period_min_s, period_max_s];
- a source releases thermals at its own place; the gap between two releases is
  P * U(1 - jitter_frac, 1 + jitter_frac), so each source's mean rate is 1/P; its first
  release falls at -life_max_s - U(0, P), so the field is already running at t = 0;
- each release lives uniform in [life_min_s, life_max_s] with the common lifecycle;
- a share ``uniform_frac`` of all births is uniform over the region: a Poisson field of rate
  uniform_frac / (1 - uniform_frac) * sum(1/P) (the spawner's radius and core ranges).

So births per hour over the region are sum(3600/P) / (1 - uniform_frac), and the share of
births at a source is 1 - uniform_frac in expectation. A source whose gaps are shorter than
the lives overlaps its own thermals (their updrafts add).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from skysurf.world.thermals.spawner import ThermalSpawnConfig, spawn_thermals
from skysurf.world.thermals.thermal import Thermal

__all__ = ["SourceSpawnConfig", "ThermalSource", "draw_sources", "spawn_source_thermals"]


@dataclass(frozen=True)
class SourceSpawnConfig:
    """Where the recurring sources are and how often they release (see the module)."""

    per_km2: float = 0.5
    period_min_s: float = 900.0
    period_max_s: float = 1800.0
    jitter_frac: float = 0.2
    uniform_frac: float = 0.25

    def __post_init__(self) -> None:
        name = type(self).__name__
        if not (math.isfinite(self.per_km2) and self.per_km2 > 0.0):
            raise ValueError(f"{name}.per_km2 must be > 0, got {self.per_km2!r}")
        if not 0.0 < self.period_min_s <= self.period_max_s < math.inf:
            raise ValueError(f"{name}: need 0 < period_min_s <= period_max_s")
        if not 0.0 <= self.jitter_frac < 1.0:
            raise ValueError(f"{name}.jitter_frac must lie in [0, 1), got {self.jitter_frac!r}")
        if not 0.0 <= self.uniform_frac < 1.0:
            raise ValueError(f"{name}.uniform_frac must lie in [0, 1), got {self.uniform_frac!r}")


@dataclass(frozen=True)
class ThermalSource:
    """One persistent source: its place, the radius and core of its thermals, its mean period."""

    id: int
    x_m: float
    y_m: float
    radius_m: float
    core_mps: float
    period_s: float


def draw_sources(
    cfg: ThermalSpawnConfig, src: SourceSpawnConfig, rng: np.random.Generator
) -> list[ThermalSource]:
    """The region's sources, ids 1..n (draw order: count-free, so positions, radii, cores,
    periods)."""
    n = max(1, round(src.per_km2 * cfg.area_km2))
    x = rng.uniform(cfg.x_min_m, cfg.x_max_m, n)
    y = rng.uniform(cfg.y_min_m, cfg.y_max_m, n)
    radius = rng.uniform(cfg.radius_min_m, cfg.radius_max_m, n)
    core = rng.uniform(cfg.core_min_mps, cfg.core_max_mps, n)
    period = rng.uniform(src.period_min_s, src.period_max_s, n)
    return [
        ThermalSource(k + 1, float(x[k]), float(y[k]), float(radius[k]), float(core[k]), float(p))
        for k, p in enumerate(period)
    ]


def _releases(
    source: ThermalSource, cfg: ThermalSpawnConfig, jitter: float, duration_s: float, rng
) -> list[tuple[float, float]]:
    """(birth, life) of every release of one source whose life overlaps [0, duration_s]."""
    out = []
    t = -cfg.life_max_s - rng.uniform(0.0, source.period_s)
    while t < duration_s:
        life = float(rng.uniform(cfg.life_min_s, cfg.life_max_s))
        if t + life > 0.0:
            out.append((float(t), life))
        t += source.period_s * rng.uniform(1.0 - jitter, 1.0 + jitter)
    return out


def spawn_source_thermals(
    cfg: ThermalSpawnConfig,
    src: SourceSpawnConfig,
    duration_s: float,
    sources_rng: np.random.Generator,
    uniform_rng: np.random.Generator,
    *,
    wind_en_mps: tuple[float, float] = (0.0, 0.0),
) -> tuple[list[Thermal], list[ThermalSource]]:
    """Thermals whose life overlaps [0, duration_s]: the sources' releases (from
    ``sources_rng``) and the uniform share (a pre-warmed Poisson field from ``uniform_rng``),
    ids 1..N in birth order; and the sources."""
    sources = draw_sources(cfg, src, sources_rng)
    born: list[tuple[float, float, float, float, float, float]] = []
    for s in sources:
        for birth, life in _releases(s, cfg, src.jitter_frac, duration_s, sources_rng):
            born.append((birth, s.x_m, s.y_m, s.radius_m, s.core_mps, life))
    source_rate_per_h = sum(3600.0 / s.period_s for s in sources)
    share = src.uniform_frac / (1.0 - src.uniform_frac)
    if share > 0.0:
        ucfg = dataclasses.replace(cfg, rate_per_km2_h=share * source_rate_per_h / cfg.area_km2)
        for th in spawn_thermals(ucfg, duration_s, uniform_rng, wind_en_mps=wind_en_mps):
            born.append((th.birth_s, th.x_m, th.y_m, th.radius_m, th.core_mps, th.life_s))
    born.sort(key=lambda b: b[0])
    thermals = [
        Thermal(id=k + 1, x_m=x, y_m=y, radius_m=r, core_mps=c, birth_s=b, life_s=life)
        for k, (b, x, y, r, c, life) in enumerate(born)
    ]
    return thermals, sources
