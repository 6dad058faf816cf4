"""The `[bench_paths]` scenario section: the path benchmark's settings, defaults from the paper.

Sec. 5.5: three gliders from different take-off zones, ten irregular no-fly zones in a
sub-area, one destination region of radius 100 m, many seeded instances. The zone sizes, the
sub-area and the take-off zones are ours (the paper gives no numbers); they are chosen so that
a glider's path is about 6 km long, as the paper's Table tab_path reports.
"""

from __future__ import annotations

import math

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

__all__ = ["BenchPathsConfig", "HeuristicsConfig", "HwHBenchConfig", "registered_planners"]


def registered_planners() -> tuple[str, ...]:
    """Every registered benchmark planner, in table order (the default ``planners``)."""
    from skysurf.bench.planners import PLANNERS

    return PLANNERS.names()


_Box = tuple[float, float, float, float]  # x_min, y_min, x_max, y_max


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


def _check_box(box: _Box, name: str) -> None:
    if not (box[2] > box[0] and box[3] > box[1]):
        raise ValueError(f"{name} must be [x_min, y_min, x_max, y_max] with max > min")


class HwHBenchConfig(_Section):
    """HwH's parameters in the benchmark (Alg. 3's defaults)."""

    hop_s: float = Field(1.0, gt=0.0)  # Delta_t, the 1 s decision step
    horizon_m: float = Field(500.0, gt=0.0)  # H_L
    horizon_s: float = Field(60.0, gt=0.0)  # H_T
    # HwH perceives the zones within this range; None: the whole map, the information every
    # other planner gets. The extra planner "HwH_local" perceives only within H_L (Alg. 3's
    # visibility, the mission's default).
    visibility_m: float | None = Field(None, gt=0.0)
    rho: float = Field(1.0, gt=0.0)  # rho of Eq. path1 (the weight of safety against length)


class HeuristicsConfig(_Section):
    """pymoo heuristics on a waypoint encoding: lateral offsets at evenly spaced stations."""

    waypoints: int = Field(8, ge=1, le=40)  # stations along the straight line
    pop_size: int = Field(40, ge=4)  # population size
    generations: int = Field(60, ge=1)  # generations
    offset_max_m: float = Field(2000.0, gt=0.0)  # largest lateral offset of a waypoint


class BenchPathsConfig(_Section):
    """Settings of `skysurf bench-paths` (SI units; boxes are [x_min, y_min, x_max, y_max])."""

    instances: int = Field(30, ge=1)  # seeded instances
    seed: int = Field(1, ge=0)  # the benchmark's seed
    gliders: int = Field(3, ge=1)  # gliders per instance, planned in priority order
    zones: int = Field(10, ge=0)  # no-fly zones per instance
    zone_radius_min_m: float = Field(200.0, gt=0.0)  # smallest zone radius
    zone_radius_max_m: float = Field(450.0, gt=0.0)  # largest zone radius
    zone_vertices_min: int = Field(5, ge=3)  # fewest zone vertices
    zone_vertices_max: int = Field(9, ge=3)  # most zone vertices
    zone_spikiness: float = Field(0.5, ge=0.0, lt=1.0)  # 0: round zones; towards 1: spiky ones
    zone_gap_m: float = Field(20.0, ge=0.0)  # zones keep this apart from each other
    region_m: _Box = (0.0, 0.0, 6000.0, 6000.0)  # the planners' bounds (the paper's RoI)
    subarea_m: _Box = (800.0, 1400.0, 5200.0, 4600.0)  # where the zones lie
    # one take-off box [x_min, y_min, x_max, y_max] per glider
    takeoff_zones_m: tuple[_Box, ...] = (
        (700.0, 200.0, 1300.0, 600.0),
        (2700.0, 200.0, 3300.0, 600.0),
        (4700.0, 200.0, 5300.0, 600.0),
    )
    destination_m: tuple[float, float] = (3000.0, 5600.0)  # centre of the destination region
    dest_radius_m: float = Field(100.0, gt=0.0)  # its radius
    alt_m: float = Field(300.0, gt=0.0)  # every glider flies at this altitude (worst case)
    airspeed_mps: float = Field(12.0, gt=0.0)  # one airspeed for every planner and the metric
    bank_max_deg: float = Field(30.0, gt=0.0, lt=90.0)  # turn-rate limit of eq_const5
    r_safe_m: float = Field(30.0, ge=0.0)  # 3-D safety radius between gliders
    zone_margin_m: float = Field(30.0, ge=0.0)  # every planner keeps this from zone edges
    budget_s: float = Field(1.0, gt=0.0)  # per glider, for every anytime planner
    repair_rounds: int = Field(3, ge=0)  # OMPL: replans after a timed conflict
    planners: tuple[str, ...] = Field(default_factory=registered_planners)  # table order
    figure_instance: int = Field(0, ge=0)  # the instance drawn (the last one if fewer)
    hwh: HwHBenchConfig = HwHBenchConfig()  # HwH's parameters
    heuristics: HeuristicsConfig = HeuristicsConfig()  # the pymoo heuristics' parameters

    @field_validator("planners")
    @classmethod
    def _registered(cls, names: tuple[str, ...]) -> tuple[str, ...]:
        from skysurf.bench.planners import PLANNERS
        from skysurf.registry import UnknownNameError

        if not names:
            raise ValueError("planners must name at least one planner")
        try:
            return tuple(PLANNERS.canonical(n) for n in names)
        except UnknownNameError as exc:  # pydantic reports ValueErrors with their key
            raise ValueError(str(exc)) from None

    @model_validator(mode="after")
    def _rules(self) -> BenchPathsConfig:
        if self.zone_radius_min_m > self.zone_radius_max_m:
            raise ValueError("zone_radius_min_m must be <= zone_radius_max_m")
        if self.zone_vertices_min > self.zone_vertices_max:
            raise ValueError("zone_vertices_min must be <= zone_vertices_max")
        _check_box(self.region_m, "region_m")
        _check_box(self.subarea_m, "subarea_m")
        for box in self.takeoff_zones_m:
            _check_box(box, "takeoff_zones_m")
        if len(self.takeoff_zones_m) < self.gliders:
            raise ValueError(
                f"takeoff_zones_m lists {len(self.takeoff_zones_m)} zones for "
                f"{self.gliders} gliders (one each)"
            )
        return self

    @property
    def bank_max_rad(self) -> float:
        return math.radians(self.bank_max_deg)
