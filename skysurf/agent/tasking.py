"""Tasking and routes: a glider's sub-mission (Alg. 2's task cycle, or the manager's
assignment), the area it covers, and the waypoints it flies there.

The strategy may plan the waypoints of a task itself (`Strategy.plan_route`, e.g. a lane
of a formation); otherwise the task's own pattern does: a sweep, an expanding sweep, or
roulette-wheel exploration of the priority map. Waypoints lie inside the RoI by an inset
and never near a known no-fly zone.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from shapely import contains_xy, prepare
from shapely.geometry import Point as _point
from shapely.geometry import Polygon
from shapely.ops import nearest_points

from skysurf.agent.config import PilotConfig
from skysurf.agent.states import SoarState, Task
from skysurf.cooperation.patterns import Pattern
from skysurf.cooperation.strategies import Coverage, RouteRequest, Strategy
from skysurf.guidance.waypoints import Route
from skysurf.interfaces.state import SensedState
from skysurf.maps.grids import Grid
from skysurf.planning.coverage import (
    SweepRule,
    expand_sweep_waypoints,
    exploration_waypoints,
    swath_width_m,
    sweep_edge_angle,
    sweep_waypoints,
)

TASK_CYCLE = (Task.SWEEP, Task.EXPLORE_GLOBAL, Task.EXPAND_SWEEP, Task.EXPLORE_GLOBAL)


class Tasking:
    """The task, area, pattern and route of one glider."""

    def __init__(
        self,
        glider_id: int,
        strategy: Strategy,
        region: Polygon,
        grid: Grid,
        rng: np.random.Generator,
        *,
        swath_m: float,
        sweep_rule: SweepRule,
        fleet_size: int = 1,
        explore_points: int,
        q_u_m: float,
        waypoint_inset_m: float,
        area: Polygon | None = None,
        task_offset: int = 0,
        sweep_direction: int = 1,
        pattern: Pattern | None = None,
        keep_out: Callable[[float, float], bool] | None = None,
    ):
        self.id = glider_id
        self.strategy = strategy
        self.grid = grid
        self.rng = rng
        self.swath_m = swath_m
        self.fleet_size = fleet_size
        self._routes_flown_m = 0.0  # a formation's progress over its finished routes
        self.sweep_rule = sweep_rule
        self.explore_points = explore_points
        self.q_u_m = q_u_m
        self.keep_out = keep_out  # a point a waypoint must not be at (near a zone)
        self.area = area or region
        self.area_mask = grid.mask_inside(self.area)
        self.sweep_direction = sweep_direction
        self.task_index = task_offset % len(TASK_CYCLE)
        self.task = TASK_CYCLE[self.task_index]
        self.route = Route()
        self.waypoint_region = region.buffer(-waypoint_inset_m)
        prepare(self.waypoint_region)
        self.pattern: Pattern | None = None
        self.sweep_angle_offset_rad = 0.0
        if pattern is not None:  # a first coverage pattern (sweep-1@90): task, turn, lanes
            self.task_index = TASK_CYCLE.index(pattern.task)
            self.task = pattern.task
            self.sweep_direction = pattern.direction or self.sweep_direction
            self.sweep_angle_offset_rad = math.radians(pattern.angle_offset_deg)
            self.pattern = pattern
        self.sub_mission_done = False

    @classmethod
    def from_config(
        cls,
        glider_id: int,
        cfg: PilotConfig,
        region: Polygon,
        grid: Grid,
        rng: np.random.Generator,
        **kwargs,
    ) -> Tasking:
        """The tasking of a pilot of this configuration (`kwargs`: area, task offset, sweep
        direction, first pattern, keep-out)."""
        return cls(
            glider_id,
            cfg.strategy,
            region,
            grid,
            rng,
            swath_m=swath_width_m(cfg.thresholds.z_min_m, cfg.camera_fov_deg),
            sweep_rule=cfg.sweep_rule,
            fleet_size=cfg.fleet_size,
            explore_points=cfg.explore_points,
            q_u_m=cfg.q_u_m,
            waypoint_inset_m=cfg.waypoint_inset_m,
            **kwargs,
        )

    def navigation_state(self) -> SoarState:
        """The navigation state that flies the current task."""
        explore = self.task in (Task.EXPLORE_GLOBAL, Task.EXPLORE_LOCAL)
        return SoarState.EXPLORE if explore else SoarState.FOLLOW_COVERAGE

    def assign(self, area: Polygon, task: Task, pattern: Pattern | None) -> None:
        """The manager's assignment (a pattern such as sweep+1@90); the route is dropped
        and re-planned at the next decision."""
        self.area = area
        self.area_mask = self.grid.mask_inside(area)
        self.task = task
        self.pattern = pattern
        if pattern is not None:
            self.sweep_direction = pattern.direction
            self.sweep_angle_offset_rad = math.radians(pattern.angle_offset_deg)
        self.route = Route()
        self.sub_mission_done = False

    def next_task(self, s: SensedState, priority: Callable[[], np.ndarray], traffic) -> None:
        """The task after a finished route: the manager's to decide (meanwhile the same one
        again) when it coordinates, else the next of Alg. 2's cycle."""
        if self.strategy.coordinated:  # the manager decides what comes next (level 3)
            self.sub_mission_done = True
            self.new_route(s, priority, traffic)
            return
        if self.strategy.coverage is Coverage.FORMATION:
            self._routes_flown_m += self.route.progress_m((s.x_m, s.y_m))
        if self.strategy.coverage is not Coverage.FORMATION:  # a formation only sweeps
            self.task_index = (self.task_index + 1) % len(TASK_CYCLE)
            self.task = TASK_CYCLE[self.task_index]
        self.new_route(s, priority, traffic)

    def new_route(self, s: SensedState, priority: Callable[[], np.ndarray], traffic) -> None:
        """Plan the current task's waypoints from here (`priority`: the exploration map)."""
        pos = (s.x_m, s.y_m)
        own = self.strategy.plan_route(
            RouteRequest(
                self.id,
                s.t_s,
                self.task,
                self.area,
                pos,
                s.heading_rad,
                self.swath_m,
                self.sweep_direction,
                self.sweep_angle_offset_rad,
                tuple(traffic),
                fleet_size=self.fleet_size,
            )
        )
        if own is not None:  # the strategy's coverage geometry (e.g. a formation's lane)
            pts = [(float(x), float(y)) for x, y in own]
        else:
            pts = self._task_waypoints(s, priority)
        pts = [self._inset(p) for p in pts]
        if self.keep_out is not None:  # never plan into a zone: drop waypoints near one
            pts = [p for p in pts if not self.keep_out(p[0], p[1])]
        self.route = Route.of(pts)

    def progress_m(self, position_xy: tuple[float, float]) -> float:
        """How far this glider is along its formation's sweeps (NaN without a formation)."""
        if self.strategy.coverage is not Coverage.FORMATION:
            return math.nan
        return self._routes_flown_m + self.route.progress_m(position_xy)

    def _task_waypoints(self, s: SensedState, priority: Callable[[], np.ndarray]) -> list:
        pos = (s.x_m, s.y_m)
        if self.task is Task.SWEEP:
            angle = None
            if self.sweep_angle_offset_rad:
                angle = sweep_edge_angle(self.area, self.sweep_rule)
                angle = (angle + self.sweep_angle_offset_rad) % math.pi
            return sweep_waypoints(
                self.area,
                self.swath_m,
                direction=self.sweep_direction,
                start_xy=pos,
                angle_rad=angle,
                rule=self.sweep_rule,
            )
        if self.task is Task.EXPAND_SWEEP:
            return expand_sweep_waypoints(
                self.area,
                self.swath_m,
                heading_rad=s.heading_rad,
                position_xy=pos,
                direction=self.sweep_direction,
            )
        mode = "local" if self.task is Task.EXPLORE_LOCAL else "global"
        return exploration_waypoints(
            priority(),
            self.grid.centres_xy(),
            self.area_mask,
            self.explore_points,
            self.rng,
            mode=mode,
            position_xy=pos,
            q_u_m=self.q_u_m,
            min_separation_m=2 * self.swath_m,
        )

    def _inset(self, p: tuple[float, float]) -> tuple[float, float]:
        """A waypoint on or near the RoI's edge moved inside by the inset, so that the turn
        at a lane's end stays inside the RoI (the footprint still covers the edge)."""
        inner = self.waypoint_region
        if inner.is_empty or contains_xy(inner, p[0], p[1]):
            return (float(p[0]), float(p[1]))
        q = nearest_points(inner, _point(p))[0]
        return (q.x, q.y)
