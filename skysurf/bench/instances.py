"""Seeded benchmark instances: take-off points, a destination region and random no-fly zones.

Instance ``i`` of seed ``s`` draws from the keyed stream ``bench-paths/i`` of seed ``s``
(:func:`skysurf.seeds.stream`), so instances do not depend on each other or on how many are
run. The zone generator is passed in by the caller (``skysurf.world.nofly.
random_irregular_zones``): this package may not import the world (the brain-import rule).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely

from skysurf.bench.config import BenchPathsConfig
from skysurf.seeds import stream

__all__ = ["Instance", "ZoneMaker", "make_instance", "make_instances"]

ZoneMaker = Callable[..., Any]
"""``random_irregular_zones(rng, n, subarea_m, **kw) -> NoFlyZones``."""

_CLEAR_EXTRA_M = 60.0  # zones keep margin + this from take-off zones and the destination


@dataclass(frozen=True, eq=False)
class Instance:
    """One benchmark problem: gliders' starts (in priority order), destination, zones."""

    index: int
    seed: int  # the integer every planner of this instance is seeded from
    starts_xyz: np.ndarray  # (gliders, 3)
    headings_rad: np.ndarray  # (gliders,) initial headings: towards the destination
    destination_xyz: np.ndarray  # (3,)
    dest_radius_m: float
    zones: Any  # NoFlyZones
    takeoff_boxes: tuple[tuple[float, float, float, float], ...]

    @property
    def gliders(self) -> int:
        return len(self.starts_xyz)


def make_instance(cfg: BenchPathsConfig, index: int, zone_maker: ZoneMaker) -> Instance:
    """Instance ``index`` of the configuration's seed."""
    rng = stream(cfg.seed, f"bench-paths/{index}")
    dest = np.array([*cfg.destination_m, cfg.alt_m], dtype=float)
    boxes = cfg.takeoff_zones_m[: cfg.gliders]
    starts = np.array(
        [[rng.uniform(b[0], b[2]), rng.uniform(b[1], b[3]), cfg.alt_m] for b in boxes]
    )
    headings = np.array([math.atan2(*(dest[:2] - s[:2])) for s in starts])
    keep = [shapely.box(*b) for b in boxes] + [
        shapely.Point(*dest[:2]).buffer(cfg.dest_radius_m, quad_segs=16)
    ]
    zones = zone_maker(
        rng,
        cfg.zones,
        cfg.subarea_m,
        radius_min_m=cfg.zone_radius_min_m,
        radius_max_m=cfg.zone_radius_max_m,
        vertices_min=cfg.zone_vertices_min,
        vertices_max=cfg.zone_vertices_max,
        spikiness=cfg.zone_spikiness,
        gap_m=cfg.zone_gap_m,
        keep_clear=keep,
        clear_m=cfg.zone_margin_m + _CLEAR_EXTRA_M,
    )
    seed = int(rng.integers(0, 2**31 - 1))
    return Instance(index, seed, starts, headings, dest, cfg.dest_radius_m, zones, tuple(boxes))


def make_instances(
    cfg: BenchPathsConfig, zone_maker: ZoneMaker, n: int | None = None
) -> list[Instance]:
    return [make_instance(cfg, i, zone_maker) for i in range(cfg.instances if n is None else n)]
