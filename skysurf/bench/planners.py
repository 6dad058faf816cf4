"""The benchmark-planner extension point: one protocol, one registry, one conformance check.

Every planner of the path benchmark answers ``plan(problem, budget_s, seed)`` for one glider
(:class:`~skysurf.bench.problem.PlanProblem`). The runner plans the gliders in
priority order and asks three things of each planner: whether it keeps its separation from
the earlier gliders itself (``native_separation``; otherwise the runner repairs timed
conflicts by replanning around them), whether it must plan each glider in a fresh process
(``fresh_process``: OMPL's generator is seeded once per process), and whether it improves
over its budget (``anytime``: the runner times it against HwH's length). Settings that the
``[bench_paths]`` section holds reach a planner through ``configured(cfg)``.

Third parties add planners without editing skysurf: ``register_planner(p)`` or the Python
entry point group ``skysurf.planners``. The built-ins are registered in table order: HwH,
the OMPL planners, the pymoo heuristics.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np
import shapely

from skysurf.bench.problem import PlanOutcome, PlanProblem
from skysurf.registry import Registry

if TYPE_CHECKING:
    from skysurf.bench.config import BenchPathsConfig

__all__ = [
    "PLANNERS",
    "BenchPlanner",
    "anytime_planners",
    "check_planner",
    "check_planner_plans",
    "register_planner",
]


@runtime_checkable
class BenchPlanner(Protocol):
    """A path planner of the benchmark (see the module docstring for the three flags)."""

    name: str
    native_separation: bool
    fresh_process: bool
    anytime: bool

    def configured(self, cfg: BenchPathsConfig) -> BenchPlanner:
        """This planner with the settings of a ``[bench_paths]`` section (same name)."""
        ...

    def plan(self, problem: PlanProblem, budget_s: float, seed: int) -> PlanOutcome:
        """One glider's path within ``budget_s`` of planning time, seeded by ``seed``."""
        ...


def check_planner(planner: object) -> None:
    """The structural check run at registration (cheap: nothing is planned)."""
    assert isinstance(planner, BenchPlanner), (
        "needs name, native_separation, fresh_process, anytime, configured() and plan()"
    )
    assert isinstance(planner.name, str) and planner.name, "name must be a non-empty string"
    for flag in ("native_separation", "fresh_process", "anytime"):
        assert isinstance(getattr(planner, flag), bool), f"{flag} must be a bool"


def check_planner_plans(
    planner: BenchPlanner,
    make_zones: Callable[[list[list[tuple[float, float]]]], object],
    budget_s: float = 0.3,
    seed: int = 1,
    cfg: BenchPathsConfig | None = None,
) -> None:
    """The behavioural conformance check (the tests run it over every registered planner).

    On an open 2 km field with one square zone, the planner reaches the goal
    region from the start, inside the bounds, clear of the zone, with honest timings; the same
    seed gives the same path where the planner is deterministic (not anytime).
    ``make_zones`` builds the zones from polygons (``skysurf.world.nofly.NoFlyZones``: the
    planning package may not import the world). ``cfg`` supplies the planner's settings
    (default: the ``[bench_paths]`` defaults).
    """
    from skysurf.bench.config import BenchPathsConfig
    from skysurf.bench.ompl_planners import in_fresh_process

    # a zone beside the straight line: any planner that honours zones passes it
    square = [(300.0, 900.0), (500.0, 900.0), (500.0, 1100.0), (300.0, 1100.0)]
    problem = _open_field(make_zones([square]))
    p = planner.configured(cfg or BenchPathsConfig())
    assert p.name == planner.name, "configured() must keep the name"

    def once() -> PlanOutcome:
        return (
            in_fresh_process(p.plan, problem, budget_s, seed)
            if p.fresh_process
            else p.plan(problem, budget_s, seed)
        )

    out = once()
    assert isinstance(out, PlanOutcome), "plan() must return a PlanOutcome"
    assert out.solved and out.reached, f"{p.name} found no path on an easy problem"
    xyz = np.asarray(out.xyz_m)
    assert xyz.ndim == 2 and xyz.shape[1] == 3 and len(xyz) >= 2, "xyz_m must be (n >= 2, 3)"
    assert np.allclose(xyz[0, :2], problem.start_xy_m, atol=1.0), "the path must start at start"
    assert np.hypot(*(xyz[-1, :2] - problem.goal_xy_m)) <= problem.goal_radius_m + 1e-6
    lo, hi = np.array(problem.region_m[:2]), np.array(problem.region_m[2:])
    assert np.all(xyz[:, :2] >= lo - 1e-6) and np.all(xyz[:, :2] <= hi + 1e-6), "out of bounds"
    crossed = shapely.LineString(xyz[:, :2]).intersects(shapely.Polygon(square))
    assert not crossed, "the path crosses the zone"
    assert math.isfinite(out.plan_s) and out.plan_s >= 0.0, "plan_s must be a time"
    if not p.anytime:
        assert np.array_equal(once().xyz_m, xyz), "the same seed must give the same path"


def _open_field(zones: object) -> PlanProblem:
    """2 km x 2 km, from the south edge to a 100 m region near the north edge."""
    return PlanProblem(
        start_xyz_m=np.array([1000.0, 200.0, 300.0]),
        start_heading_rad=0.0,
        goal_xyz_m=np.array([1000.0, 1800.0, 300.0]),
        goal_radius_m=100.0,
        region_m=(0.0, 0.0, 2000.0, 2000.0),
        zones=zones,
        zone_margin_m=30.0,
        alt_m=300.0,
        airspeed_mps=12.0,
        r_safe_m=30.0,
        bank_max_rad=math.radians(30.0),
    )


PLANNERS: Registry[BenchPlanner] = Registry(
    "planner", entry_point_group="skysurf.planners", check=check_planner
)
"""Every benchmark planner, in table order (HwH first: the others are timed against it)."""


def register_planner(planner: BenchPlanner, *, replace: bool = False) -> BenchPlanner:
    """Add a planner to the registry (checked first); returns it."""
    return PLANNERS.register(planner, replace=replace)


def anytime_planners() -> frozenset[str]:
    """Names of the registered planners that improve over their budget."""
    return frozenset(p.name for p in PLANNERS if p.anytime)


def _register_builtins() -> None:
    from skysurf.bench.heuristics import HEURISTIC_PLANNERS
    from skysurf.bench.hwh_bench import HWH_PLANNERS
    from skysurf.bench.ompl_planners import OMPL_BENCH_PLANNERS

    for planner in (*HWH_PLANNERS, *OMPL_BENCH_PLANNERS, *HEURISTIC_PLANNERS):
        register_planner(planner)


_register_builtins()
