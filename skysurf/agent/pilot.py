"""One glider's brain: the soaring state machine, its maps, its route, and guidance.

The pilot knows only its own FDM state (`GliderState`), its variometer (computed here from
that state), what its camera saw and, later, messages. Two entry points, called by sim/:
`guidance(state)` at `guidance_hz` returns an autopilot `Command`; `decide(state, camera)`
at the decision rate applies the transition rules of `skysurf.agent.rules` and logs every
transition with its reason.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from shapely import contains_xy, prepare
from shapely.geometry import Point as _point
from shapely.geometry import Polygon
from shapely.ops import nearest_points

from skysurf.agent.rules import Situation, Thresholds, next_state
from skysurf.agent.states import CIRCLING, NAVIGATION, SOARING, SoarState, Task, Transition
from skysurf.agent.traffic import (
    StackingRules,
    TrafficReport,
    crowded,
    crowded_circling,
    must_yield,
)
from skysurf.autopilot.autopilot import Setpoints
from skysurf.autopilot.modes import FlightMode, LateralMode
from skysurf.cooperation.decision import Criterion
from skysurf.cooperation.strategies import (
    STRATEGIES,
    LiftCandidate,
    LiftContext,
    LiftSource,
    MessageKind,
    RouteRequest,
    SpeedContext,
    Strategy,
)
from skysurf.fdm.glider import GliderState
from skysurf.guidance.avoidance import AvoidanceConfig, Resolution, Track, resolve
from skysurf.guidance.centring import CentringLaw, circling_radius_m, turn_radius_m
from skysurf.guidance.polar_model import PolarModel
from skysurf.guidance.waypoints import Route, bearing_rad, distance_m
from skysurf.maps.grids import Grid, LiftProbabilityGrid, MissionMap, priority_map
from skysurf.maps.lift import LiftMap
from skysurf.planning.coverage import (
    SweepRule,
    expand_sweep_waypoints,
    exploration_waypoints,
    swath_width_m,
    sweep_edge_angle,
    sweep_waypoints,
)
from skysurf.planning.hwh import Hop, HwHConfig, HwHPlanner, Occupant, ZoneMap, predict
from skysurf.sensors.vario import LiftDetector, TotalEnergyVario

TASK_CYCLE = (Task.SWEEP, Task.EXPLORE_GLOBAL, Task.EXPAND_SWEEP, Task.EXPLORE_GLOBAL)
# states flown on a heading: HwH plans their hops (circling states fly a bank and keep clear
# by the stacking rules instead)
HEADING_STATES = frozenset(
    NAVIGATION
    | {
        SoarState.ENGINE,
        SoarState.MAINTAIN_SAFETY,
        SoarState.MISSION_ENDED,
        SoarState.SEARCHING_ORBIT,
    }
)


@dataclass(frozen=True)
class PilotConfig:
    """Everything the pilot is told before the mission (SI)."""

    thresholds: Thresholds = field(default_factory=Thresholds)
    guidance_hz: int = 10
    # what the glider keeps, shares, heads for and how fast it searches
    strategy: Strategy = field(default_factory=lambda: STRATEGIES["non-cooperative"])
    circle_bank_rad: float = math.radians(30.0)
    climb_airspeed_mps: float = 11.0
    macready_mps: float = 0.5
    c_max_s: float = 600.0
    lift_threshold_mps: float = 0.3
    lift_window_s: float = 2.0
    camera_fov_deg: float = 60.0
    sweep_rule: SweepRule = "min_width"  # Alg. 2's sweep edge (planning.sweep_edge_angle)
    q_u_m: float = 1000.0
    grid_cell_m: float = 200.0
    thermal_radius_guess_m: float = 75.0
    # a searching orbit circles the mapped centre at this fraction of the lift's radius (inside
    # the core, where the updraft is; never tighter than a turn at the circling bank)
    searching_radius_frac: float = 0.5
    roi_margin_m: float = 0.0
    roi_safe_margin_m: float = 200.0
    waypoint_inset_m: float = 60.0  # waypoints lie this far inside the RoI (turns stay in)
    explore_points: int = 6
    tau_t_s: float = 30.0  # a target is monitored for tau_t after its first detection
    delta_t_s: float = 10.0  # and its map entry is refreshed at most every delta_t
    stacking: StackingRules = field(default_factory=StackingRules)  # R_safe in thermals
    no_fly: tuple[Polygon, ...] = ()  # known no-fly zones (published airspace)
    zone_margin_m: float = 60.0  # waypoints and circles keep this far from a zone (2 R_safe)
    hwh: HwHConfig | None = None  # the HwH planner between waypoints (None: fly straight)
    zone_map: ZoneMap | None = None  # the same zones for HwH's queries


VARIO_SETTLE_TAUS = 3.0  # vario time constants the lift detector waits after the motor stops
LIFT_CHOICES = 5  # the nearest mapped lifts the local decision weighs
LIFT_CRITERIA = (
    Criterion("distance_m", benefit=False),
    Criterion("expected_strength_mps", benefit=True),
    Criterion("map_confidence", benefit=True),
)


def motor_pause(
    own_xyz, near, lower, band_m: float, radius_m: float = 150.0, level_m: float = 2.0
) -> bool:
    """Whether a powered climb that is evading should pause its motor: a glider within
    ``radius_m`` is above it within ``band_m``, so that climbing on would close the height
    that separates them; a glider of lower id (in ``lower``) counts as above down to
    ``level_m`` below. Of two powered gliders in the band exactly one pauses, the lower one
    (the upper one climbs away and opens the gap; level, the higher id gives way); had both
    paused, neither would climb and both would sink on, dodging each other (the no_fly
    sweep's zero-knowledge seed 12)."""
    x, y, z = own_xyz
    for o in near:
        if math.hypot(o.x_m - x, o.y_m - y) >= radius_m:
            continue
        dz = o.z_m - z
        floor_m = -level_m if o in lower else level_m
        if floor_m < dz < band_m:
            return True
    return False


def _occupant_now(r: TrafficReport, t_s: float) -> Occupant:
    """A broadcast state as HwH's occupant, propagated from its report time to ``t_s``."""
    occ = Occupant(
        r.x_m, r.y_m, r.z_m, r.heading_rad, r.airspeed_mps, r.climb_mps, r.turn_rate_rad_s
    )
    dt = t_s - r.t_s
    if dt <= 0.0:
        return occ
    x, y, z = predict(occ, [dt])[0]
    return occ._replace(
        x_m=float(x),
        y_m=float(y),
        z_m=float(z),
        heading_rad=r.heading_rad + r.turn_rate_rad_s * dt,
    )


class Command(NamedTuple):
    """What guidance asks of the autopilot this tick."""

    mode: FlightMode
    lateral: LateralMode
    setpoints: Setpoints


@dataclass
class _Orbit:
    """Book-keeping of a circling state: heading turned, climb and lift samples."""

    start_t_s: float
    start_alt_m: float
    last_heading_rad: float
    centre_xy: tuple[float, float]
    radius_m: float = 0.0  # a searching orbit's radius
    turned_rad: float = 0.0
    samples: list[tuple[float, float, float]] = field(default_factory=list)  # x, y, netto

    @property
    def complete(self) -> bool:
        return abs(self.turned_rad) >= 2.0 * math.pi


class Pilot:
    """The soaring state machine and guidance of one glider."""

    def __init__(
        self,
        glider_id: int,
        config: PilotConfig,
        polar: PolarModel,
        region: Polygon,
        rng: np.random.Generator,
        *,
        area: Polygon | None = None,
        task_offset: int = 0,
        sweep_direction: int = 1,
        turn_direction: int = 1,
        pattern: str | None = None,
    ):
        self.id = glider_id
        self.cfg = config
        self.polar = polar
        self.region = region
        self.area = area or region
        self.rng = rng
        self.turn_direction = 1 if turn_direction >= 0 else -1
        self.sweep_direction = sweep_direction
        self._task_index = task_offset % len(TASK_CYCLE)
        self.task = TASK_CYCLE[self._task_index]
        self.state = SoarState.FOLLOW_COVERAGE
        self.resume_state = SoarState.FOLLOW_COVERAGE
        self.state_since_s = 0.0
        self.transitions: list[Transition] = []
        self.route = Route()
        self.centring = CentringLaw()
        self.vario = TotalEnergyVario(sample_hz=config.guidance_hz)
        self.detector = LiftDetector(config.lift_threshold_mps, config.lift_window_s)
        self._motor_stopped_s = -math.inf  # when the motor last stopped (vario settling)
        minx, miny, maxx, maxy = region.bounds
        self.grid = Grid((minx, miny, maxx, maxy), config.grid_cell_m)
        self.lift_map = LiftMap(c_max_s=config.c_max_s)
        self.lift_prob = LiftProbabilityGrid(self.grid)
        self.mission_map = MissionMap(self.grid)
        self._area_mask = self.grid.mask_inside(self.area)
        self._alt_history: deque[float] = deque(maxlen=int(config.thresholds.weak_window_s) + 1)
        self._orbit: _Orbit | None = None
        self._lift_onset = False
        self._netto_mps = 0.0
        self._e_ddot = 0.0
        self._target_feature: int | None = None
        self._core_radius_m = config.thermal_radius_guess_m
        self._t_s = 0.0  # time of the last guidance or decision call
        self._target_times: dict[int, tuple[float, float]] = {}
        self.outbox: list = []  # lift features to broadcast at the next decision tick
        self._truth: tuple = ()  # oracle only: (x, y, radius, strength now, remaining s)
        self.mission_outbox: list[tuple] = []  # ("det", id, x, y, t) / ("fp", x, y, r, t)
        self.swath_m = swath_width_m(config.thresholds.z_min_m, config.camera_fov_deg)
        self._inside = region.buffer(-config.roi_margin_m) if config.roi_margin_m else region
        self._well_inside = region.buffer(-config.roi_safe_margin_m)
        prepare(self._inside)
        prepare(self._well_inside)
        self._waypoint_region = region.buffer(-config.waypoint_inset_m)
        prepare(self._waypoint_region)
        self._centroid = tuple(region.centroid.coords[0])
        self.pattern: str | None = None
        self._sweep_angle_offset_rad = 0.0
        if pattern is not None:  # a first coverage pattern ("sweep-1@90"): task, turn, lanes
            from skysurf.cooperation.manager import parse_pattern

            spec = parse_pattern(pattern)
            self._task_index = TASK_CYCLE.index(spec.task)
            self.task = spec.task
            self.sweep_direction = spec.direction or self.sweep_direction
            self._sweep_angle_offset_rad = math.radians(spec.angle_offset_deg)
            self.pattern = pattern
        self.sub_mission_done = False
        self.traffic: list[TrafficReport] = []  # the others' broadcast states, last tick
        self.planner = HwHPlanner(config.hwh, config.zone_map) if config.hwh else None
        self.hop: Hop | None = None  # HwH's hop while it departs from the straight leg
        self.hwh_calls = 0  # planner calls (the cheap reach test skips most ticks)
        self._evasion: Resolution | None = None
        self.motor_paused = False
        self._lift_taken_by: int | None = None
        if config.hwh is not None:
            h = config.hwh
            self._avoid_cfg = AvoidanceConfig(
                r_safe_m=h.r_safe_m,
                # the heading channel settles in ~10 s: plan on half the limit's turn rate
                turn_rate_rad_s=0.5 * h.turn_rate_max_rad_s,
                speeds_mps=(h.v_min_mps, h.v_cruise_mps, h.v_max_mps),
            )
        self.circling_since_s = math.inf
        self._zones = None
        if config.no_fly:
            from shapely import union_all

            self._zones = union_all(list(config.no_fly))
            self._zones_keep_out = self._zones.buffer(config.zone_margin_m)
            prepare(self._zones_keep_out)
            self._zones_no_go = self._zones.buffer(0.2 * config.zone_margin_m)
            prepare(self._zones_no_go)

    # ---- the route ---------------------------------------------------------------------
    def _new_route(self, s: GliderState) -> None:
        pos = (s.x_m, s.y_m)
        own = self.cfg.strategy.plan_route(
            RouteRequest(
                self.id,
                s.t_s,
                self.task,
                self.area,
                pos,
                s.heading_rad,
                self.swath_m,
                self.sweep_direction,
                self._sweep_angle_offset_rad,
                tuple(self.traffic),
            )
        )
        if own is not None:  # the strategy's coverage geometry (e.g. a formation's lane)
            pts = [(float(x), float(y)) for x, y in own]
        elif self.task is Task.SWEEP:
            angle = None
            if self._sweep_angle_offset_rad:
                angle = sweep_edge_angle(self.area, self.cfg.sweep_rule)
                angle = (angle + self._sweep_angle_offset_rad) % math.pi
            pts = sweep_waypoints(
                self.area,
                self.swath_m,
                direction=self.sweep_direction,
                start_xy=pos,
                angle_rad=angle,
                rule=self.cfg.sweep_rule,
            )
        elif self.task is Task.EXPAND_SWEEP:
            pts = expand_sweep_waypoints(
                self.area,
                self.swath_m,
                heading_rad=s.heading_rad,
                position_xy=pos,
                direction=self.sweep_direction,
            )
        else:
            prio = self._priority()
            mode = "local" if self.task is Task.EXPLORE_LOCAL else "global"
            pts = exploration_waypoints(
                prio,
                self.grid.centres_xy(),
                self._area_mask,
                self.cfg.explore_points,
                self.rng,
                mode=mode,
                position_xy=pos,
                q_u_m=self.cfg.q_u_m,
                min_separation_m=2 * self.swath_m,
            )
        pts = [self._inset(p) for p in pts]
        if self._zones is not None:  # never plan into a zone: drop waypoints near one
            pts = [p for p in pts if not contains_xy(self._zones_keep_out, p[0], p[1])]
        self.route = Route.of(pts)

    @property
    def netto_mps(self) -> float:
        """The air mass's vertical speed the vario reads now (positive up; 0 while settling)."""
        return self._netto_mps

    def _inset(self, p: tuple[float, float]) -> tuple[float, float]:
        """A waypoint on or near the RoI's edge moved inside by the inset, so that the turn
        at a lane's end stays inside the RoI (the footprint still covers the edge)."""
        inner = self._waypoint_region
        if inner.is_empty or contains_xy(inner, p[0], p[1]):
            return (float(p[0]), float(p[1]))
        q = nearest_points(inner, _point(p))[0]
        return (q.x, q.y)

    def _priority(self) -> np.ndarray:
        t = self._t_s
        if not self.cfg.strategy.keeps_maps:
            return np.ones(self.grid.shape)
        return priority_map(
            self.lift_prob.probability(t),
            self.mission_map.target_likelihood(t),
            self.mission_map.idleness_s(t),
        )

    def assign(self, area: Polygon, task: Task, pattern: str | None = None) -> None:
        """The manager's assignment: a (sub-)area, a task and a pattern ("sweep+1@90",
        "expand_sweep-1", "explore_global#2"); the route is re-planned at the next decision."""
        from skysurf.cooperation.manager import parse_pattern

        self.area = area
        self._area_mask = self.grid.mask_inside(area)
        self.task = task
        self.pattern = pattern
        if pattern is not None:
            spec = parse_pattern(pattern)
            self.sweep_direction = spec.direction
            self._sweep_angle_offset_rad = math.radians(spec.angle_offset_deg)
        self.route = Route()
        self.sub_mission_done = False
        if self.state in (SoarState.FOLLOW_COVERAGE, SoarState.EXPLORE):
            self.state = self._navigation_state()
        self.resume_state = self._navigation_state()

    def _next_task(self, s: GliderState) -> None:
        if self.cfg.strategy.coordinated:  # the manager decides what comes next (level 3)
            self.sub_mission_done = True
            self._new_route(s)  # meanwhile, fly the same sub-mission again
            return
        self._task_index = (self._task_index + 1) % len(TASK_CYCLE)
        self.task = TASK_CYCLE[self._task_index]
        self._new_route(s)

    def _navigation_state(self) -> SoarState:
        explore = self.task in (Task.EXPLORE_GLOBAL, Task.EXPLORE_LOCAL)
        return SoarState.EXPLORE if explore else SoarState.FOLLOW_COVERAGE

    # ---- guidance (guidance_hz) --------------------------------------------------------
    def guidance(self, s: GliderState) -> Command:
        """Sense (vario), track the orbit, and return the autopilot command for this tick."""
        self._t_s = s.t_s
        if s.throttle > 0.0:
            # the motor's energy is no lift: the vario says nothing while it runs and starts
            # afresh once it stops (its filter would otherwise carry the powered climb into
            # the glide and report it as lift), after settling for a few time constants
            self.vario.reset()
            self._motor_stopped_s = s.t_s
        reading = self.vario.update(s.t_s, s.tas_mps, s.alt_m)
        e_dot, self._e_ddot = reading.e_dot_mps, reading.e_ddot_mps2
        expected_sink = self.polar.sink_mps_at(s.tas_mps, s.roll_rad)
        if s.t_s - self._motor_stopped_s < VARIO_SETTLE_TAUS * self.vario.tau_s:
            self.detector.reset()
            self._netto_mps = 0.0
        else:
            lift = self.detector.update(s.t_s, e_dot + expected_sink)
            self._netto_mps = lift.netto_mps
            self._lift_onset = self._lift_onset or lift.onset
        if self._orbit is not None:
            o = self._orbit
            d = (s.heading_rad - o.last_heading_rad + math.pi) % (2 * math.pi) - math.pi
            o.turned_rad += d
            o.last_heading_rad = s.heading_rad
            o.samples.append((s.x_m, s.y_m, self._netto_mps))
        return self._command(s)

    def _command(self, s: GliderState) -> Command:
        st = self.state
        pos = (s.x_m, s.y_m)
        hop = self.hop
        if st is SoarState.ENGINE:  # a powered climb flies on along the route
            self.route.advance(pos)
            target = self.route.target or self._centroid
            heading = hop.heading_rad if hop else bearing_rad(pos, target)
            v = hop.airspeed_mps if hop else self.cfg.climb_airspeed_mps
            return Command(
                FlightMode.GLIDE if self.motor_paused else FlightMode.POWERED_CLIMB,
                LateralMode.HEADING,
                Setpoints(airspeed_mps=v, heading_rad=heading),
            )
        if st is SoarState.MISSION_ENDED:
            c = self._centroid
            heading = hop.heading_rad if hop else bearing_rad(pos, c)
            v = hop.airspeed_mps if hop else self.polar.best_glide_mps
            return Command(
                FlightMode.GLIDE,
                LateralMode.HEADING,
                Setpoints(airspeed_mps=v, heading_rad=heading),
            )
        if st in (SoarState.FIRST_TURN, SoarState.EXPLOIT, SoarState.CHASE_LIFT):
            v = self.polar.circling_speed_mps(self.cfg.circle_bank_rad)
            if st is SoarState.FIRST_TURN:
                bank = self.turn_direction * self.cfg.circle_bank_rad
            else:
                scale = 2.0 if st is SoarState.CHASE_LIFT else 1.0
                radius = scale * circling_radius_m(
                    self._core_radius_m, v, self.centring.bank_max_rad
                )
                bank = self.centring.bank_rad(s.tas_mps, radius, self._e_ddot, self.turn_direction)
            return Command(
                FlightMode.GLIDE, LateralMode.BANK, Setpoints(airspeed_mps=v, bank_rad=bank)
            )
        if st is SoarState.SEARCHING_ORBIT and self._orbit is not None:
            heading = self._orbit_heading(pos, self._orbit.centre_xy, self._orbit.radius_m)
            v = self.polar.speed_to_fly_mps(0.0)
            if hop:
                heading, v = hop.heading_rad, hop.airspeed_mps
            return Command(
                FlightMode.GLIDE,
                LateralMode.HEADING,
                Setpoints(airspeed_mps=v, heading_rad=heading),
            )
        # navigation: glide to the target at the MacCready speed
        if st is SoarState.MAINTAIN_SAFETY:  # back in via the route (inside by construction)
            self.route.advance(pos)
            target = self.route.target or self._centroid
        elif st is SoarState.GO_TO_MAPPED_LIFT and self._target_feature is not None:
            f = self.lift_map.get(self._target_feature)
            target = (f.x_m, f.y_m) if f is not None else self._centroid
        else:
            self.route.advance(pos)
            target = self.route.target or self._centroid
        if hop:
            return Command(
                FlightMode.GLIDE,
                LateralMode.HEADING,
                Setpoints(airspeed_mps=hop.airspeed_mps, heading_rad=hop.heading_rad),
            )
        v = self.cfg.strategy.search_airspeed_mps(
            self.polar,
            SpeedContext(st, s.alt_m, self._netto_mps, self.cfg.macready_mps, self.cfg.thresholds),
        )
        return Command(
            FlightMode.GLIDE,
            LateralMode.HEADING,
            Setpoints(airspeed_mps=v, heading_rad=bearing_rad(pos, target)),
        )

    def _orbit_heading(self, pos, centre, radius_m) -> float:
        """Heading that follows a circle of radius_m around centre in the turn direction."""
        radial = bearing_rad(centre, pos)
        tangent = radial + self.turn_direction * math.pi / 2
        err = (distance_m(centre, pos) - radius_m) / radius_m
        return (tangent + self.turn_direction * math.atan(1.5 * err)) % (2 * math.pi)

    # ---- decisions (decision rate) -----------------------------------------------------
    def decide(self, s: GliderState, camera=None) -> list[Transition]:
        """Apply Alg. 1's rules once; returns the transitions made (usually none)."""
        self._t_s = s.t_s
        if camera is not None:
            self._sense_targets(s, camera)
        self._alt_history.append(s.alt_m)
        self.lift_map.decay(s.t_s)
        if not self.route.points:
            self._new_route(s)
        if self.state in NAVIGATION and self.route.done:
            self._next_task(s)
            if self.state is not SoarState.GO_TO_MAPPED_LIFT:
                self._switch(s, self._navigation_state(), f"task {self.task.value}")
        sit = self._situation(s)
        self._lift_onset = False
        d = next_state(sit, self.cfg.thresholds, self._resume())
        if (
            d is None
            and self.state is SoarState.GO_TO_MAPPED_LIFT
            and sit.mapped_lift_dist_m is None
        ):
            d = (
                self._navigation_state(),
                f"mapped lift taken by glider {self._lift_taken_by} (no room to stack)"
                if self._lift_taken_by is not None
                else "mapped lift faded from the map",
            )
        if d is not None:
            self._on_leave(s, d[0])
            self._switch(s, d[0], d[1])
        self._plan_hop(s)
        return self.transitions_since(s.t_s)

    # ---- HwH between waypoints (maintain safety) ---------------------------------------
    def _destination_xy(self, s: GliderState) -> tuple[float, float]:
        st = self.state
        if st is SoarState.MISSION_ENDED:
            return self._centroid
        if st is SoarState.SEARCHING_ORBIT and self._orbit is not None:
            h = self._orbit_heading((s.x_m, s.y_m), self._orbit.centre_xy, self._orbit.radius_m)
            return (s.x_m + 100.0 * math.sin(h), s.y_m + 100.0 * math.cos(h))
        if st is SoarState.GO_TO_MAPPED_LIFT and self._target_feature is not None:
            f = self.lift_map.get(self._target_feature)
            if f is not None:
                return (f.x_m, f.y_m)
        return self.route.target or self._centroid

    def _plan_hop(self, s: GliderState) -> None:
        """One step of HwH when another glider can come within reach over the horizon or a
        zone is in sight (otherwise the glider flies its straight leg, no planner call), then
        the short-horizon separation check of whatever is about to be flown."""
        self.hop = None
        self.motor_paused = False
        if self.planner is None or self.state not in HEADING_STATES:
            self._evasion = None
            return
        cfg = self.planner.cfg
        horizon_s = cfg.look_ahead_s(max(s.tas_mps, cfg.v_min_mps))
        near: list[Occupant] = []  # every glider within reach (the separation check)
        give_way_to: list[Occupant] = []  # HwH plans around these (right of way)
        lower: list[Occupant] = []  # gliders of lower id (a powered climb pauses for them)
        for r in self.traffic:
            reach = (cfg.v_max_mps + r.airspeed_mps) * horizon_s + cfg.separation_m
            if abs(r.x_m - s.x_m) >= reach or abs(r.y_m - s.y_m) >= reach:
                continue
            occ = _occupant_now(r, s.t_s)
            near.append(occ)
            if r.glider_id < self.id:
                lower.append(occ)
            # right of way: a circling glider and a glider of lower id stand on; this one
            # plans around them (prioritised, so that two gliders never mirror each other)
            if r.circling or r.glider_id < self.id:
                give_way_to.append(occ)
                if abs(occ.turn_rate_rad_s) > 0.05 and not r.circling:
                    give_way_to.append(occ._replace(turn_rate_rad_s=0.0))  # it may stop turning
        zones_near = self._zones is not None and bool(
            self._zones.distance(_point(s.x_m, s.y_m)) < cfg.visibility
        )
        if not near and not zones_near:
            self._evasion = None
            return
        dx, dy = self._destination_xy(s)
        own = Occupant(
            s.x_m,
            s.y_m,
            s.alt_m,
            s.heading_rad,
            s.tas_mps,
            s.vu_mps,
            9.80665 * math.tan(s.roll_rad) / max(s.tas_mps, 1.0),
        )
        # with no zone in sight and nobody within reach of any hop, HwH would fly the
        # straight leg ("free"): its own gate, asked first, spares the call
        if zones_near or self.planner.may_conflict(own, give_way_to):
            self.hwh_calls += 1
            hop = self.planner.next_hop(own, (dx, dy, s.alt_m), give_way_to)
            if hop.reason not in ("free", "arrived"):
                self.hop = hop
        self._check_separation(s, own, near, (dx, dy))
        self.motor_paused = self._evasion is not None and motor_pause(
            (s.x_m, s.y_m, s.alt_m), near, lower, self._avoid_cfg.separation_m + 10.0
        )

    def _check_separation(self, s: GliderState, own: Occupant, others, dest_xy) -> None:
        """The short-horizon check of the heading about to be flown (guidance.avoidance),
        against every glider near (both sides act, each preferring a turn to the right);
        an evasion replaces HwH's hop while the planned heading would break R_safe."""
        acfg = self._avoid_cfg
        reach = 2.0 * max(acfg.speeds_mps) * acfg.horizon_s + acfg.separation_m
        near = [o for o in others if math.hypot(o.x_m - s.x_m, o.y_m - s.y_m) < reach]
        if not near:
            self._evasion = None
            return
        if self.hop is not None:
            heading, v = self.hop.heading_rad, self.hop.airspeed_mps
        else:
            heading = bearing_rad((s.x_m, s.y_m), dest_xy)
            v = s.tas_mps
        res = resolve(
            Track(*own),
            [Track(*o) for o in near],
            heading,
            v,
            acfg,
            self._evasion,
            keep_out=self._zones_keep_out if self._zones is not None else None,
            no_go=self._zones_no_go if self._zones is not None else None,
        )
        if res.heading_rad == heading and res.airspeed_mps == v:
            self._evasion = None
            return
        self._evasion = res
        self.hop = Hop((s.x_m, s.y_m, s.alt_m), res.airspeed_mps, res.heading_rad, True, "avoid")

    def transitions_since(self, t_s: float) -> list[Transition]:
        out = []
        for tr in reversed(self.transitions):
            if tr.t_s < t_s:
                break
            out.append(tr)
        return out[::-1]

    def _resume(self) -> SoarState:
        if self.state in NAVIGATION or self.state is SoarState.MAINTAIN_SAFETY:
            return self.resume_state if self.state is SoarState.MAINTAIN_SAFETY else self.state
        return self._navigation_state()

    def _climb_avg(self) -> tuple[float, bool]:
        h = self._alt_history
        full = len(h) == h.maxlen
        if len(h) < 2:
            return 0.0, False
        return (h[-1] - h[0]) / (len(h) - 1), full

    def _situation(self, s: GliderState) -> Situation:
        inside = bool(contains_xy(self._inside, s.x_m, s.y_m))
        well_inside = bool(contains_xy(self._well_inside, s.x_m, s.y_m))
        climb, full = self._climb_avg()
        in_state = s.t_s - self.state_since_s
        full = full and in_state >= self.cfg.thresholds.weak_window_s
        orbit_done = self._orbit is not None and self._orbit.complete
        dist, at = self._mapped_lift(s)
        gain = 0.0
        if dist is not None:  # expected altitude gain: climb to Z_max from the arrival height
            v = self.polar.best_glide_mps
            arrival_m = s.alt_m - dist * self.polar.sink_mps_at(v, 0.0) / v
            gain = self.cfg.thresholds.z_max_m - arrival_m
        xyz = (s.x_m, s.y_m, s.alt_m)
        rules = self.cfg.stacking
        circling = self.state in CIRCLING
        is_crowded = bool(self.traffic) and not circling
        is_crowded = is_crowded and crowded(self.id, xyz, self.traffic, rules) is not None
        yields = circling and bool(self.traffic)
        yields = yields and (
            must_yield(self.id, xyz, self.circling_since_s, self.traffic, rules) is not None
        )
        return Situation(
            state=self.state,
            time_in_state_s=in_state,
            alt_m=s.alt_m,
            battery_remaining_frac=s.battery_soc,
            inside_roi=inside,
            well_inside_roi=well_inside,
            lift_onset=self._lift_onset,
            near_rejected_lift=self.cfg.strategy.keeps_maps
            and self.lift_map.is_rejected_near(s.x_m, s.y_m, s.t_s),
            orbit_complete=orbit_done,
            w_c_mps=self._orbit_w_c(s) if self.state is SoarState.FIRST_TURN else None,
            climb_avg_mps=climb,
            climb_window_full=full,
            mapped_lift_dist_m=dist,
            mapped_lift_gain_m=gain,
            at_mapped_lift=at,
            route_done=self.route.done,
            uses_maps=self.cfg.strategy.lift_source is not LiftSource.NONE,
            crowded=is_crowded,
            must_yield=yields,
            zone_near=self._zone_near(s),
        )

    def _zone_near(self, s: GliderState) -> bool:
        """True if a circle here (about two circling radii across) would reach a no-fly zone's
        margin: do not start one, and leave one that drifted there."""
        return self._circle_reaches_zone(s.x_m, s.y_m, self._core_radius_m)

    def _circle_reaches_zone(self, x_m: float, y_m: float, core_radius_m: float) -> bool:
        """Whether a circle centred here on a core of this radius would reach a zone's margin
        (so a lift there is not worth heading for: it could not be circled)."""
        if self._zones is None:
            return False
        v = self.polar.circling_speed_mps(self.cfg.circle_bank_rad)
        reach = 2.0 * circling_radius_m(core_radius_m, v, self.centring.bank_max_rad)
        return bool(self._zones.distance(_point(x_m, y_m)) < reach + self.cfg.zone_margin_m)

    # ---- traffic (every strategy: collision avoidance is safety, not cooperation) -----
    def broadcast(self, s: GliderState) -> TrafficReport:
        """This glider's state as the others hear it."""
        return TrafficReport(
            self.id,
            s.t_s,
            s.x_m,
            s.y_m,
            s.alt_m,
            s.heading_rad,
            s.tas_mps,
            s.vu_mps,
            9.80665 * math.tan(s.roll_rad) / max(s.tas_mps, 1.0),  # coordinated turn rate
            self.state in CIRCLING,
            self.circling_since_s,
        )

    def receive_traffic(self, reports: list[TrafficReport]) -> None:
        """The broadcast states heard this tick (within radio range; own report ignored)."""
        self.traffic = [r for r in reports if r.glider_id != self.id]

    def set_truth(self, thermals: tuple) -> None:
        """Oracle only: every live thermal as (x_m, y_m, radius_m, strength_mps, remaining_s)."""
        if self.cfg.strategy.lift_source is not LiftSource.TRUTH:
            raise RuntimeError("only the oracle strategy may be handed the truth")
        self._truth = thermals

    def _oracle_lift(self, s: GliderState) -> tuple[float | None, bool]:
        """The oracle's go-to target: the live thermal with the best climb that it can reach
        while it lives (within Delta_map), kept in the lift map so guidance can fly to it."""
        th = self.cfg.thresholds
        accepts = self.cfg.strategy.accepts_lift
        ctx = LiftContext(s.t_s, s.alt_m, self.polar.best_glide_mps, th)
        best, best_d, best_w = None, None, -1.0
        for x, y, radius, strength, remaining in self._truth:
            d = distance_m((s.x_m, s.y_m), (x, y))
            if not accepts(LiftCandidate(x, y, radius, d, strength, remaining), ctx):
                continue
            if self._lift_blocked(x, y, radius, s.alt_m):
                continue
            if strength > best_w:
                best, best_d, best_w = (x, y, radius, strength), d, strength
        if best is None:
            return None, False
        fid = self._target_feature
        if fid is not None and self.lift_map.get(fid) is not None:
            self.lift_map.remove(fid)
        x, y, radius, strength = best
        self._target_feature = self.lift_map.add(x, y, strength, radius, s.t_s)
        self._core_radius_m = radius
        return best_d, best_d <= th.arrive_m

    def _mapped_lift(self, s: GliderState) -> tuple[float | None, bool]:
        """Nearest mapped lift meeting the go-to criteria (distance, not entered recently)."""
        source = self.cfg.strategy.lift_source
        if source is LiftSource.TRUTH:
            return self._oracle_lift(s)
        if source is LiftSource.NONE:
            return None, False
        th = self.cfg.thresholds
        self._lift_taken_by = None
        if self.state is SoarState.GO_TO_MAPPED_LIFT and self._target_feature is not None:
            f = self.lift_map.get(self._target_feature)
            if f is None or self.lift_map.weight(f, s.t_s) <= 0.0:
                return None, False
            taken = self._taken(f.x_m, f.y_m, s.alt_m)
            if taken is not None:
                self._lift_taken_by = taken.glider_id
                return None, False
            d = distance_m((s.x_m, s.y_m), (f.x_m, f.y_m))
            return d, d <= th.arrive_m
        cands = self.lift_map.candidates(s.x_m, s.y_m, s.t_s, th.delta_map_m, th.delta_l_s)
        cands = [
            c for c in cands if not self._lift_blocked(c[0].x_m, c[0].y_m, c[0].radius_m, s.alt_m)
        ]
        if cands:  # the strategy's go / no-go rule
            accepts = self.cfg.strategy.accepts_lift
            ctx = LiftContext(s.t_s, s.alt_m, self.polar.best_glide_mps, th)
            cands = [c for c in cands if accepts(self._lift_candidate(c, s.t_s), ctx)]
        if not cands:
            return None, False
        weigh = len(cands) > 1
        f, d, _w = cands[self._choose_lift(cands, s.t_s)] if weigh else cands[0]
        self._target_feature = f.id
        return d, d <= th.arrive_m

    def _lift_candidate(self, cand, t_s: float) -> LiftCandidate:
        """A lift map query's answer (feature, distance, weight) as the go / no-go rule's."""
        f, d, _w = cand
        return LiftCandidate(
            f.x_m, f.y_m, f.radius_m, d, self.lift_map.expected_strength_mps(f, t_s)
        )

    def _lift_blocked(self, x_m: float, y_m: float, radius_m: float, alt_m: float) -> bool:
        """A lift no glider should head for: it cannot be circled clear of the zones, or
        another glider circles there within the stacking band of this height (no room)."""
        if self._circle_reaches_zone(x_m, y_m, radius_m):
            return True
        return bool(self.traffic) and self._taken(x_m, y_m, alt_m) is not None

    def _taken(self, x_m: float, y_m: float, alt_m: float) -> TrafficReport | None:
        """The glider circling at this lift within the stacking band, if any."""
        return crowded_circling(self.id, (x_m, y_m, alt_m), self.traffic, self.cfg.stacking)

    def _choose_lift(self, cands, t_s: float) -> int:
        """The local decision of Sec. 4.2 between mapped lifts: the decision matrix (distance,
        expected strength, map confidence), the nearest as the status quo, Xi_1..Xi_5."""
        from skysurf.cooperation.decision import DecisionMatrix, choose

        rows = [
            (d, self.lift_map.expected_strength_mps(f, t_s), w) for f, d, w in cands[:LIFT_CHOICES]
        ]
        matrix = DecisionMatrix(
            tuple(f"lift {f.id}" for f, _, _ in cands[:LIFT_CHOICES]), LIFT_CRITERIA, rows, 0
        )
        self.last_lift_choice = choose(matrix)
        return self.last_lift_choice.index

    def _orbit_w_c(self, s: GliderState) -> float | None:
        o = self._orbit
        if o is None or s.t_s - o.start_t_s < 5.0:
            return None
        return (s.alt_m - o.start_alt_m) / (s.t_s - o.start_t_s)

    def _on_leave(self, s: GliderState, to: SoarState) -> None:
        """Book-keeping when leaving a state: evaluate a first turn, update the lift map."""
        if self.state is SoarState.FIRST_TURN and self._orbit is not None:
            w_c = self._orbit_w_c(s)
            x, y = self._core_estimate(s)
            fid = self.lift_map.add(
                x, y, w_c if w_c is not None else 0.0, self._core_radius_m, s.t_s
            )
            if self.cfg.strategy.keeps_maps:
                self.lift_prob.record_lift(x, y, s.t_s)
            if (
                fid is not None
                and MessageKind.LIFT in self.cfg.strategy.shares
                and to
                in (
                    SoarState.EXPLOIT,
                    SoarState.CHASE_LIFT,
                )
            ):
                self.outbox.append(fid)  # share where lift was met and kept
            if fid is None:
                pass
            elif to not in (SoarState.EXPLOIT, SoarState.CHASE_LIFT):
                self.lift_map.mark_rejected(fid, s.t_s)
            else:
                self.lift_map.mark_entered(fid, s.t_s)
                self._target_feature = fid
        if self.state is SoarState.EXPLOIT:
            climb, _ = self._climb_avg()
            fid = self._target_feature
            if fid is not None and self.lift_map.get(fid) is not None:
                self.lift_map.update_strength(fid, climb, s.t_s)
                self.lift_map.mark_entered(fid, s.t_s)
            else:
                # a climb longer than c_max outlives its map entry (Eq. decay ages features
                # from their first sighting): the thermal is still here, so map it afresh
                fid = self.lift_map.add(s.x_m, s.y_m, climb, self._core_radius_m, s.t_s)
                if fid is not None:
                    self.lift_map.mark_entered(fid, s.t_s)
            self._target_feature = fid
            if fid is not None and MessageKind.LIFT in self.cfg.strategy.shares:
                self.outbox.append(fid)  # the climb's measured strength
        fid = self._target_feature
        searched = self.state is SoarState.SEARCHING_ORBIT and fid is not None
        if searched and self.lift_map.get(fid) is not None:
            self.lift_map.mark_rejected(fid, s.t_s)
        if to in NAVIGATION and to is not SoarState.GO_TO_MAPPED_LIFT:
            self._target_feature = (
                None if to is not SoarState.GO_TO_MAPPED_LIFT else self._target_feature
            )

    def _core_estimate(self, s: GliderState) -> tuple[float, float]:
        """Netto-weighted centroid of the evaluation orbit's positive-lift samples."""
        o = self._orbit
        pts = [(x, y, w) for x, y, w in (o.samples if o else []) if w > 0]
        if not pts:
            return o.centre_xy if o else (s.x_m, s.y_m)
        wsum = sum(w for *_, w in pts)
        return (sum(x * w for x, _, w in pts) / wsum, sum(y * w for _, y, w in pts) / wsum)

    def _switch(self, s: GliderState, to: SoarState, reason: str) -> None:
        if to is self.state:
            return
        frm = self.state
        if frm in NAVIGATION and to not in NAVIGATION:
            self.resume_state = frm
        self.state = to
        self.state_since_s = s.t_s
        if to in CIRCLING and frm not in CIRCLING:
            self.circling_since_s = s.t_s
        elif to not in CIRCLING:
            self.circling_since_s = math.inf
        self._alt_history.clear()
        self._alt_history.append(s.alt_m)
        if to in CIRCLING:
            centre, radius = (s.x_m, s.y_m), self.cfg.thermal_radius_guess_m
            if to is SoarState.SEARCHING_ORBIT and self._target_feature is not None:
                f = self.lift_map.get(self._target_feature)
                if f is not None:
                    centre, radius = (f.x_m, f.y_m), f.radius_m
            keep = frm is SoarState.FIRST_TURN and to in SOARING
            if not keep or self._orbit is None:
                v = self.polar.best_glide_mps
                orbit_m = max(
                    self.cfg.searching_radius_frac * radius,
                    turn_radius_m(v, self.cfg.circle_bank_rad),
                )
                self._orbit = _Orbit(s.t_s, s.alt_m, s.heading_rad, centre, orbit_m)
        else:
            self._orbit = None
        self.transitions.append(Transition(s.t_s, self.id, frm, to, reason))

    # ---- messages ----------------------------------------------------------------------
    def take_outbox(self) -> list:
        """The lift features to broadcast now (copies; the outbox is emptied)."""
        out = [f for fid in dict.fromkeys(self.outbox) if (f := self.lift_map.get(fid))]
        self.outbox.clear()
        return out

    def take_mission_outbox(self) -> list[tuple]:
        """Mission-map updates to broadcast now (detections and footprints); emptied."""
        out, self.mission_outbox = self.mission_outbox, []
        return out

    def receive_mission(self, items: list[tuple], sender: int) -> None:
        """Another glider's detections and footprints, merged into this mission map: its
        targets count as known here and its footprints reset the idleness it covered."""
        for item in items:
            if item[0] == "det":
                _, tid, x, y, t = item
                if tid not in self._target_times:
                    self._target_times[tid] = (t, t)
                    self.mission_map.record_detection(tid, x, y, t, 0.0)
            else:
                _, x, y, r, t = item
                self.mission_map.record_footprint(x, y, r, t)

    def receive_lift(self, feature, t_s: float, sender: int) -> None:
        """A lift feature another glider shared (merged into this glider's own map)."""
        if self.cfg.strategy.keeps_maps:
            self.lift_map.add_feature(feature, t_s, sender=str(sender))
            self.lift_prob.record_lift(feature.x_m, feature.y_m, t_s)

    # ---- targets -----------------------------------------------------------------------
    def _sense_targets(self, s: GliderState, camera) -> None:
        """Record what the camera saw in the mission map, with Alg. 1's rules (lines 11-13):
        a target in view updates the map when at least delta_t has passed since its last
        update and at most tau_t since it was first detected (a new target always does)."""
        self.mission_map.record_footprint(s.x_m, s.y_m, camera.radius_m, s.t_s)
        t = s.t_s
        if MessageKind.FOOTPRINT in self.cfg.strategy.shares:
            self.mission_outbox.append(("fp", s.x_m, s.y_m, camera.radius_m, t))
        for tid, (x, y) in zip(camera.target_ids, camera.positions, strict=True):
            first, last = self._target_times.get(tid, (None, None))
            if first is None:
                self._target_times[tid] = (t, t)
                self.mission_map.record_detection(tid, x, y, t, 1.0)
                if MessageKind.TARGET in self.cfg.strategy.shares:
                    self.mission_outbox.append(("det", tid, x, y, t))
            elif t - last >= self.cfg.delta_t_s and t - first <= self.cfg.tau_t_s:
                self._target_times[tid] = (first, t)
                self.mission_map.record_detection(tid, x, y, t, t - last)

    def mission_map_updates(self, target_id: int) -> tuple[float, float] | None:
        """(first detection, last map update) of a target, or None if never seen."""
        return self._target_times.get(target_id)
