"""One glider's brain: the soaring state machine, and the parts it is made of.

The pilot knows only its own sensed state (`SensedState`), its variometer, what its camera saw
and what the others broadcast. Two entry points, called by sim/: `guidance(state)` at
`guidance_hz` returns an autopilot `Command`; `decide(state, camera)` at the decision rate
applies the transition rules of `skysurf.agent.rules` and logs every transition with its
reason. The parts, one purpose each:

- `energy.EnergySensor`: the vario and netto;
- `tasking.Tasking`: the task, the area and the route;
- `lift_source`: the lift to head for, from where the strategy says lift comes;
- `separation.SeparationGuard`: HwH and avoidance (traffic and zones);
- `memory.MissionMemory`: the maps, the targets seen, and the messages.
"""

from __future__ import annotations

import dataclasses
import math
from collections import deque
from collections.abc import Callable
from typing import ClassVar

import numpy as np
from shapely import contains_xy, prepare
from shapely.geometry import Polygon

from skysurf.agent.config import PilotConfig
from skysurf.agent.energy import EnergySensor, NettoTrigger
from skysurf.agent.lift_source import lift_source_for
from skysurf.agent.memory import MissionMemory, MissionMessage
from skysurf.agent.messages import LiftBroadcast
from skysurf.agent.orbit import Orbit, orbit_heading
from skysurf.agent.rules import Situation, lift_met, next_state
from skysurf.agent.separation import SeparationGuard, Zones, turn_rate_rad_s
from skysurf.agent.states import CIRCLING, NAVIGATION, SOARING, SoarState, Task, Transition
from skysurf.agent.tasking import TASK_CYCLE, Tasking
from skysurf.agent.thermal_centring import EkfCentring
from skysurf.agent.traffic import (
    crowded,
    crowded_circling,
    must_yield,
)
from skysurf.cooperation.patterns import Pattern
from skysurf.cooperation.strategies import LiftSource, SpeedContext
from skysurf.guidance.centring import CentringLaw, circling_radius_m, turn_radius_m
from skysurf.guidance.polar_model import PolarModel
from skysurf.guidance.waypoints import Route, bearing_rad
from skysurf.interfaces.control import Command, FlightMode, LateralMode, Setpoints
from skysurf.interfaces.state import SensedState
from skysurf.interfaces.traffic import Track
from skysurf.maps.grids import MissionMap
from skysurf.maps.lift import LiftMap
from skysurf.planning.hwh import Hop

__all__ = ["HEADING_STATES", "TASK_CYCLE", "Command", "Pilot", "PilotConfig"]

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


def _heading_command(mode: FlightMode, airspeed_mps: float, heading_rad: float) -> Command:
    return Command(
        mode, LateralMode.HEADING, Setpoints(airspeed_mps=airspeed_mps, heading_rad=heading_rad)
    )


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
        pattern: Pattern | None = None,
    ):
        self.id = glider_id
        self.cfg = cfg = config
        self.strategy = cfg.strategy
        self.polar = polar
        self.region = region
        self.turn_direction = 1 if turn_direction >= 0 else -1
        self.state = SoarState.FOLLOW_COVERAGE
        self.resume_state = SoarState.FOLLOW_COVERAGE
        self.state_since_s = 0.0
        self.circling_since_s = math.inf
        self.transitions: list[Transition] = []
        self.centring = CentringLaw()
        ekf = cfg.sensing == "ekf"
        trigger = NettoTrigger(cfg.ekf_trigger_mps, cfg.ekf_trigger_tau_s) if ekf else None
        self.energy = EnergySensor(
            polar, cfg.guidance_hz, cfg.lift_threshold_mps, cfg.lift_window_s, trigger
        )
        # ekf sensing: the thermal estimator behind centring, go / no-go and sharing
        self.thermal_ekf = (
            EkfCentring(
                cfg.ekf,
                polar,
                self.centring.bank_min_rad,
                self.centring.bank_max_rad,
                lag_s=self.energy.vario.lag_s,
            )
            if ekf
            else None
        )
        self.memory = MissionMemory.from_config(cfg, region.bounds)
        self.zones = Zones(cfg.no_fly, cfg.zone_margin_m) if cfg.no_fly else None
        self.tasking = Tasking.from_config(
            glider_id,
            cfg,
            region,
            self.memory.grid,
            rng,
            area=area,
            task_offset=task_offset,
            sweep_direction=sweep_direction,
            pattern=pattern,
            keep_out=self.zones.in_keep_out if self.zones is not None else None,
        )
        self.guard = SeparationGuard(glider_id, cfg.hwh, cfg.zone_map, self.zones)
        self.lift_source = lift_source_for(
            cfg.strategy,
            self.memory.lift_map,
            cfg.thresholds,
            polar,
            self._lift_blocked,
            self._taken,
            cfg.stacking,
            self.memory.recurrence,
        )
        self.traffic: list[Track] = []  # the others' broadcast states, last tick
        # whether this pilot's commands fly the glider: False while something outside flies
        # it (a policy of the learning environments); it then senses, follows its route,
        # decides and keeps its maps and messages, but plans no hops and commands nothing
        self.flies = True
        self._alt_history: deque[float] = deque(maxlen=int(cfg.thresholds.weak_window_s) + 1)
        # since when the motor has been commanded on without a break (None: it is off, or a
        # separation pause holds it): only such a span can show that the motor gives no climb
        self._motor_on_since_s: float | None = None
        # the motor's health as the brain judges it: failed once a powered climb gave no
        # climb over a whole weak-lift window (it is never told; it stays failed)
        self.motor_failed = False
        self._orbit: Orbit | None = None
        self._orbit_held = False  # the last decision held a searching orbit's turn back
        self._target_feature: int | None = None  # the lift map feature flown to or circled
        self._core_radius_m = cfg.thermal_radius_guess_m
        self._hold_radius_m: float | None = None  # holding for room at a taken lift
        self._status_s = -math.inf  # the last LIFT_STATUS report of the thermal climbed in
        self._inside = region.buffer(-cfg.roi_margin_m) if cfg.roi_margin_m else region
        self._well_inside = region.buffer(-cfg.roi_safe_margin_m)
        prepare(self._inside)
        prepare(self._well_inside)
        self._centroid = tuple(region.centroid.coords[0])

    # ---- what the sim and the manager read ---------------------------------------------
    @property
    def netto_mps(self) -> float:
        """The air mass's vertical speed the vario reads now (positive up; 0 while settling)."""
        return self.energy.netto_mps

    @property
    def task(self) -> Task:
        return self.tasking.task

    @property
    def area(self) -> Polygon:
        return self.tasking.area

    @property
    def pattern(self) -> str | None:
        return self.tasking.pattern

    @property
    def route(self) -> Route:
        return self.tasking.route

    @property
    def sub_mission_done(self) -> bool:
        """The manager's sub-mission is flown (level 3 reassigns, then clears it)."""
        return self.tasking.sub_mission_done

    @sub_mission_done.setter
    def sub_mission_done(self, done: bool) -> None:
        self.tasking.sub_mission_done = done

    @property
    def lift_map(self) -> LiftMap:
        return self.memory.lift_map

    @property
    def mission_map(self) -> MissionMap:
        return self.memory.mission_map

    @property
    def hop(self) -> Hop | None:
        return self.guard.hop

    @property
    def motor_paused(self) -> bool:
        return self.guard.motor_paused

    @property
    def hwh_calls(self) -> int:
        return self.guard.hwh_calls

    def assign(self, area: Polygon, task: Task, pattern: Pattern | None = None) -> None:
        """The manager's assignment: a (sub-)area, a task and a pattern ("sweep+1@90",
        "expand_sweep-1", "explore_global#2"); the route is re-planned at the next decision."""
        self.tasking.assign(area, task, pattern)
        if self.state in (SoarState.FOLLOW_COVERAGE, SoarState.EXPLORE):
            self.state = self.tasking.navigation_state()
        self.resume_state = self.tasking.navigation_state()

    def transitions_since(self, t_s: float) -> list[Transition]:
        out = []
        for tr in reversed(self.transitions):
            if tr.t_s < t_s:
                break
            out.append(tr)
        return out[::-1]

    # ---- guidance (guidance_hz) --------------------------------------------------------
    def guidance(self, s: SensedState) -> Command | None:
        """Sense (vario), track the orbit, and return the autopilot command for this tick
        (None while :attr:`flies` is False: the route is followed, nothing is commanded)."""
        self.energy.update(s)
        if self.thermal_ekf is not None and self.thermal_ekf.active:
            self.thermal_ekf.update(s, self.energy.netto_mps)
        if self._orbit is not None:
            self._orbit.track(s, self.energy.netto_mps)
        if not self.flies:
            self._follow_route(s)
            return None
        return self._COMMANDS[self.state](self, s)

    def _follow_route(self, s: SensedState) -> None:
        """What a command of this tick would do to the route: advance it where the command
        heads for its waypoints (a powered climb, a glide other than to a mapped lift, a
        searching orbit without its orbit)."""
        st = self.state
        heads = st is SoarState.ENGINE or (
            self._COMMANDS[st] is Pilot._cmd_glide
            and not (st is SoarState.GO_TO_MAPPED_LIFT and self._target_feature is not None)
        )
        if st is SoarState.SEARCHING_ORBIT and self._orbit is None:
            heads = True
        if heads:
            self.route.advance((s.x_m, s.y_m))

    def _cmd_engine(self, s: SensedState) -> Command:
        """A powered climb flies on along the route."""
        pos, hop = (s.x_m, s.y_m), self.guard.hop
        self.route.advance(pos)
        target = self.route.target or self._centroid
        heading = hop.heading_rad if hop else bearing_rad(pos, target)
        v = hop.airspeed_mps if hop else self.cfg.climb_airspeed_mps
        mode = FlightMode.GLIDE if self.guard.motor_paused else FlightMode.POWERED_CLIMB
        return _heading_command(mode, v, heading)

    def _cmd_mission_ended(self, s: SensedState) -> Command:
        """At the reserve: glide to the RoI's centre at best glide."""
        hop = self.guard.hop
        heading = hop.heading_rad if hop else bearing_rad((s.x_m, s.y_m), self._centroid)
        v = hop.airspeed_mps if hop else self.polar.best_glide_mps
        return _heading_command(FlightMode.GLIDE, v, heading)

    def _cmd_circle(self, s: SensedState) -> Command:
        """A fixed bank for the evaluation orbit; the centring law in a climb (twice the
        radius while chasing weak lift)."""
        st = self.state
        v = self.polar.circling_speed_mps(self.cfg.circle_bank_rad)
        if self.thermal_ekf is not None and self.thermal_ekf.active:
            bank = self.thermal_ekf.bank_rad(s, v, self.turn_direction)
        elif st is SoarState.FIRST_TURN:
            bank = self.turn_direction * self.cfg.circle_bank_rad
        else:
            scale = 2.0 if st is SoarState.CHASE_LIFT else 1.0
            radius = scale * circling_radius_m(self._core_radius_m, v, self.centring.bank_max_rad)
            bank = self.centring.bank_rad(
                s.tas_mps, radius, self.energy.e_ddot_mps2, self.turn_direction
            )
        return Command(FlightMode.GLIDE, LateralMode.BANK, Setpoints(airspeed_mps=v, bank_rad=bank))

    def _cmd_searching_orbit(self, s: SensedState) -> Command:
        """Circle the mapped centre where the lift was expected, at best glide."""
        o, hop = self._orbit, self.guard.hop
        if o is None:
            return self._cmd_glide(s)
        heading = self._orbit_heading((s.x_m, s.y_m), o.centre_xy, o.radius_m)
        v = self.polar.speed_to_fly_mps(0.0)
        if hop:
            heading, v = hop.heading_rad, hop.airspeed_mps
        return _heading_command(FlightMode.GLIDE, v, heading)

    def _cmd_glide(self, s: SensedState) -> Command:
        """Navigation: glide to the route's next waypoint (or the mapped lift) at the
        strategy's search speed; back inside the RoI via the route (inside by construction)."""
        st, pos, hop = self.state, (s.x_m, s.y_m), self.guard.hop
        if st is SoarState.GO_TO_MAPPED_LIFT and self._target_feature is not None:
            f = self.lift_map.get(self._target_feature)
            target = (f.x_m, f.y_m) if f is not None else self._centroid
            if self._hold_radius_m is not None and not hop:  # room to stack soon: hold
                heading = self._orbit_heading(pos, target, self._hold_radius_m)
                v = max(self.cfg.airspeed_min_mps, self.polar.min_sink_speed_mps)
                return _heading_command(FlightMode.GLIDE, v, heading)
        else:
            self.route.advance(pos)
            target = self.route.target or self._centroid
        if hop:
            return _heading_command(FlightMode.GLIDE, hop.airspeed_mps, hop.heading_rad)
        cfg = self.cfg
        ctx = SpeedContext(
            st,
            s.alt_m,
            self.energy.netto_mps,
            cfg.macready_mps,
            cfg.thresholds,
            cfg.airspeed_min_mps,
            self._formation_lag_m(pos),
        )
        v = self.strategy.search_airspeed_mps(self.polar, ctx)
        return _heading_command(FlightMode.GLIDE, v, bearing_rad(pos, target))

    def _formation_lag_m(self, pos: tuple[float, float]) -> float:
        """How far behind the formation this glider is: the median progress of the gliders
        heard less its own (0 without a formation or with nobody heard)."""
        own = self.tasking.progress_m(pos)
        if math.isnan(own):
            return 0.0
        heard = [r.progress_m for r in self.traffic if math.isfinite(r.progress_m)]
        return float(np.median(heard)) - own if heard else 0.0

    _COMMANDS: ClassVar[dict[SoarState, Callable[[Pilot, SensedState], Command]]] = {
        SoarState.ENGINE: _cmd_engine,
        SoarState.MISSION_ENDED: _cmd_mission_ended,
        SoarState.FIRST_TURN: _cmd_circle,
        SoarState.EXPLOIT: _cmd_circle,
        SoarState.CHASE_LIFT: _cmd_circle,
        SoarState.SEARCHING_ORBIT: _cmd_searching_orbit,
        SoarState.FOLLOW_COVERAGE: _cmd_glide,
        SoarState.EXPLORE: _cmd_glide,
        SoarState.GO_TO_MAPPED_LIFT: _cmd_glide,
        SoarState.MAINTAIN_SAFETY: _cmd_glide,
    }

    def _orbit_heading(self, pos, centre, radius_m) -> float:
        return orbit_heading(pos, centre, radius_m, self.turn_direction)

    # ---- decisions (decision rate) -----------------------------------------------------
    def decide(self, s: SensedState, camera=None) -> list[Transition]:
        """Apply Alg. 1's rules once; returns the transitions made (usually none)."""
        if camera is not None:
            self.memory.sense_targets(s, camera)
        self._alt_history.append(s.alt_m)
        self.lift_map.decay(s.t_s)
        tasking = self.tasking
        if not tasking.route.points:
            tasking.new_route(s, self._priority_at(s.t_s), self.traffic)
        if self.state in NAVIGATION and tasking.route.done:
            tasking.next_task(s, self._priority_at(s.t_s), self.traffic)
            if self.state is not SoarState.GO_TO_MAPPED_LIFT:
                self._switch(s, tasking.navigation_state(), f"task {tasking.task.value}")
        sit = self._situation(s)
        if self._hold_orbit(sit):
            sit = dataclasses.replace(sit, orbit_complete=False)
        self.energy.lift_onset = False
        d = next_state(sit, self.cfg.thresholds, self._resume())
        if (
            d is None
            and self.state is SoarState.GO_TO_MAPPED_LIFT
            and sit.mapped_lift_dist_m is None
        ):
            taken_by = self.lift_source.taken_by
            gone_by = self.memory.gone_by.get(self._target_feature)
            d = (
                tasking.navigation_state(),
                f"mapped lift taken by glider {taken_by} (no room to stack)"
                if taken_by is not None
                else f"mapped lift reported gone by glider {gone_by}"
                if gone_by is not None
                else "mapped lift faded from the map",
            )
        if d is not None:
            self._on_leave(s, d[0])
            self._switch(s, d[0], d[1])
        elif self.state is SoarState.EXPLOIT:
            self._report_climb(s)
        self._plan_hop(s)
        self._note_motor(s)
        return self.transitions_since(s.t_s)

    def _hold_orbit(self, sit: Situation) -> bool:
        """Lift met in a searching orbit and the first turn held back by a glider passing in
        the stacking band: the orbit's turn starts again, so that the search does not end "no
        lift" in lift the passer will have left (once per hold, at most
        ``searching_holds_max`` times per orbit)."""
        o = self._orbit
        held = (
            self.state is SoarState.SEARCHING_ORBIT
            and o is not None
            and sit.crowded
            and lift_met(sit)
        )
        first = held and not self._orbit_held
        self._orbit_held = held
        if not first or o.holds >= self.cfg.searching_holds_max:
            return False
        o.holds += 1
        o.turned_rad = 0.0
        return True

    def _note_motor(self, s: SensedState) -> None:
        """Whether the command flown next asks for the motor (the engine state, not paused
        for separation), and since when without a break."""
        if self.state is not SoarState.ENGINE or self.guard.motor_paused:
            self._motor_on_since_s = None
        elif self._motor_on_since_s is None:
            self._motor_on_since_s = s.t_s

    def _plan_hop(self, s: SensedState) -> None:
        """HwH and the separation check for what is flown next (skipped while another flies
        the glider: the hop would shape only commands that are not flown)."""
        if self.flies:
            self.guard.plan(
                s, self.state in HEADING_STATES, self.traffic, lambda: self._destination_xy(s)
            )

    def choose(self, s: SensedState, to: SoarState, reason: str) -> list[Transition]:
        """An outside choice of the state to fly, made right after :meth:`decide` (the options
        level of the learning environments): leave the state flown as a rule would, switch
        and plan the hop. Returns the transition made (none if ``to`` is the state flown)."""
        if to is self.state:
            return []
        self._on_leave(s, to)
        self._switch(s, to, reason)
        self._plan_hop(s)
        self._note_motor(s)
        return self.transitions[-1:]

    def _priority_at(self, t_s: float) -> Callable[[], np.ndarray]:
        return lambda: self.memory.priority(t_s)

    def _destination_xy(self, s: SensedState) -> tuple[float, float]:
        """Where the state flown is headed (HwH's goal for this hop)."""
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

    def _resume(self) -> SoarState:
        if self.state in NAVIGATION or self.state is SoarState.MAINTAIN_SAFETY:
            return self.resume_state if self.state is SoarState.MAINTAIN_SAFETY else self.state
        return self.tasking.navigation_state()

    def _climb_avg(self) -> tuple[float, bool]:
        h = self._alt_history
        full = len(h) == h.maxlen
        if len(h) < 2:
            return 0.0, False
        return (h[-1] - h[0]) / (len(h) - 1), full

    def _situation(self, s: SensedState) -> Situation:
        inside = bool(contains_xy(self._inside, s.x_m, s.y_m))
        well_inside = bool(contains_xy(self._well_inside, s.x_m, s.y_m))
        climb, full = self._climb_avg()
        in_state = s.t_s - self.state_since_s
        full = full and in_state >= self.cfg.thresholds.weak_window_s
        on = self._motor_on_since_s
        motor_window = on is not None and s.t_s - on >= self.cfg.thresholds.weak_window_s
        if self.state is SoarState.ENGINE and full and motor_window and climb <= 0.0:
            self.motor_failed = True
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
        # a first turn out of a searching orbit starts a circle at the lift: the same rules
        is_crowded = bool(self.traffic) and (
            not circling or self.state is SoarState.SEARCHING_ORBIT
        )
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
            lift_onset=self.energy.lift_onset,
            in_lift=self.energy.in_lift,
            near_rejected_lift=self.strategy.keeps_maps
            and self.lift_map.is_rejected_near(s.x_m, s.y_m, s.t_s),
            orbit_complete=orbit_done,
            w_c_mps=self._orbit_w_c(s) if self.state is SoarState.FIRST_TURN else None,
            climb_avg_mps=climb,
            climb_window_full=full,
            mapped_lift_dist_m=dist,
            mapped_lift_gain_m=gain,
            at_mapped_lift=at,
            route_done=self.route.done,
            uses_maps=self.strategy.lift_source is not LiftSource.NONE,
            crowded=is_crowded,
            must_yield=yields,
            zone_near=self._circle_reaches_zone(s.x_m, s.y_m, self._core_radius_m),
            motor_failed=self.motor_failed,
        )

    def _circle_reaches_zone(self, x_m: float, y_m: float, core_radius_m: float) -> bool:
        """Whether a circle centred here on a core of this radius (about two circling radii
        across) would reach a zone's margin: do not start one there, leave one that drifted
        there, and do not head for a lift there (it could not be circled)."""
        if self.zones is None:
            return False
        v = self.polar.circling_speed_mps(self.cfg.circle_bank_rad)
        reach = 2.0 * circling_radius_m(core_radius_m, v, self.centring.bank_max_rad)
        return bool(self.zones.distance_m(x_m, y_m) < reach + self.cfg.zone_margin_m)

    # ---- lift ----------------------------------------------------------------------------
    def _mapped_lift(self, s: SensedState) -> tuple[float | None, bool]:
        """The lift source's lift to head for: (distance, arrived), or (None, False)."""
        going = self.state is SoarState.GO_TO_MAPPED_LIFT
        fix = self.lift_source.find(s, going, self._target_feature)
        self._hold_radius_m = fix.hold_radius_m if fix is not None else None  # set only going
        if fix is None:
            return None, False
        self._target_feature = fix.feature_id
        if fix.core_radius_m is not None:
            self._core_radius_m = fix.core_radius_m
        return fix.distance_m, fix.arrived

    def _lift_blocked(
        self, x_m: float, y_m: float, radius_m: float, alt_m: float, lead_s: float = 0.0
    ) -> bool:
        """A lift no glider should head for: it cannot be circled clear of the zones, or
        another glider circles there within the stacking band of this height (no room)."""
        if self._circle_reaches_zone(x_m, y_m, radius_m):
            return True
        return bool(self.traffic) and self._taken(x_m, y_m, alt_m, lead_s) is not None

    def _taken(self, x_m: float, y_m: float, alt_m: float, lead_s: float = 0.0) -> Track | None:
        """The glider circling at this lift within the stacking band of ``alt_m``, if any;
        with ``lead_s``, as the circlers will be then (each climbing at its vertical speed)."""
        traffic = self.traffic
        if lead_s > 0.0:
            traffic = [r._replace(z_m=r.z_m + r.climb_mps * lead_s) for r in traffic if r.circling]
        return crowded_circling(self.id, (x_m, y_m, alt_m), traffic, self.cfg.stacking)

    def _report_climb(self, s: SensedState) -> None:
        """While climbing, report the thermal every status period ("still going", with the
        climb over the weak-lift window) once that window is full."""
        climb, full = self._climb_avg()
        due = s.t_s - self._status_s >= self.cfg.status_period_s
        if full and due and s.t_s - self.state_since_s >= self.cfg.thresholds.weak_window_s:
            self._status_s = s.t_s
            self.memory.report_status(s.x_m, s.y_m, climb, climb >= 0.0, s.t_s)

    def set_truth(self, thermals: tuple) -> None:
        """Oracle only: every live thermal as (x_m, y_m, radius_m, strength_mps, remaining_s)."""
        if self.strategy.lift_source is not LiftSource.TRUTH:
            raise RuntimeError("only the oracle strategy may be handed the truth")
        self.lift_source.truth = thermals

    def _orbit_w_c(self, s: SensedState) -> float | None:
        """The first turn's climb: the orbit's mean climb (paper), or the climb the EKF expects
        on its best circle (ekf sensing, once the orbit's first 5 s are flown)."""
        if self._orbit is None:
            return None
        w_c = self._orbit.climb_mps(s)
        if w_c is not None and self.thermal_ekf is not None and self.thermal_ekf.active:
            v = self.polar.circling_speed_mps(self.cfg.circle_bank_rad)
            w_c = self.thermal_ekf.best_circle(v)[1]
        return w_c

    def _on_leave(self, s: SensedState, to: SoarState) -> None:
        """Book-keeping when leaving a state: evaluate a first turn, update the lift map."""
        memory, kept = self.memory, to in (SoarState.EXPLOIT, SoarState.CHASE_LIFT)
        if self.state is SoarState.FIRST_TURN and self._orbit is not None:
            w_c = self._orbit_w_c(s)
            x, y = self._core_estimate(s)
            sigma = None
            if self.thermal_ekf is not None and self.thermal_ekf.active:
                self._core_radius_m = self.thermal_ekf.core_radius_m()
                sigma = self.thermal_ekf.estimate().centre_sigma_m
            fid = memory.first_turn_done(x, y, w_c, self._core_radius_m, s.t_s, kept, sigma)
            if fid is not None and kept:
                self._target_feature = fid
        if self.state is SoarState.EXPLOIT:
            climb, full = self._climb_avg()
            x, y, sigma = s.x_m, s.y_m, None
            if self.thermal_ekf is not None and self.thermal_ekf.active:
                est = self.thermal_ekf.estimate()
                x, y, sigma = est.x_m, est.y_m, est.centre_sigma_m
                self._core_radius_m = self.thermal_ekf.core_radius_m()
            self._target_feature = memory.climb_done(
                self._target_feature, x, y, climb, self._core_radius_m, s.t_s, sigma
            )
            # what the others hear: gone if it died or weakened below w_c_min, else going
            gone = full and climb < self.cfg.thresholds.w_c_min_mps
            memory.report_status(s.x_m, s.y_m, climb, not gone, s.t_s)
        fid = self._target_feature
        searched = self.state is SoarState.SEARCHING_ORBIT and fid is not None
        if searched and (f := self.lift_map.get(fid)) is not None:
            self.lift_map.mark_rejected(fid, s.t_s)  # the lift was not where it was mapped
            recent = f.last_status_s is not None
            recent = recent and s.t_s - f.last_status_s <= 2.0 * self.cfg.status_period_s
            if not recent:  # gone, unless a glider circling there said otherwise just now
                memory.report_status(f.x_m, f.y_m, 0.0, False, s.t_s)
        if to in NAVIGATION and to is not SoarState.GO_TO_MAPPED_LIFT:
            self._target_feature = None

    def _core_estimate(self, s: SensedState) -> tuple[float, float]:
        """Where the evaluation orbit felt the lift (here, without an orbit); with ekf sensing,
        the EKF's centre."""
        if self.thermal_ekf is not None and self.thermal_ekf.active:
            est = self.thermal_ekf.estimate()
            return est.x_m, est.y_m
        return self._orbit.core_xy() if self._orbit is not None else (s.x_m, s.y_m)

    def _switch(self, s: SensedState, to: SoarState, reason: str) -> None:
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
        if self.thermal_ekf is not None:
            if to in SOARING and frm not in SOARING:
                self.thermal_ekf.start(s)  # a new thermal: the estimator starts afresh
            elif to not in SOARING:
                self.thermal_ekf.stop()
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
                self._orbit = Orbit(s.t_s, s.alt_m, s.heading_rad, centre, orbit_m)
        else:
            self._orbit = None
        self.transitions.append(Transition(s.t_s, self.id, frm, to, reason))

    # ---- traffic (every strategy: collision avoidance is safety, not cooperation) -----
    def broadcast(self, s: SensedState) -> Track:
        """This glider's state as the others hear it."""
        return Track(
            s.x_m,
            s.y_m,
            s.alt_m,
            s.heading_rad,
            s.tas_mps,
            s.vu_mps,
            turn_rate_rad_s(s),
            glider_id=self.id,
            t_s=s.t_s,
            circling=self.state in CIRCLING,
            circling_since_s=self.circling_since_s,
            progress_m=self.tasking.progress_m((s.x_m, s.y_m)),
        )

    def receive_traffic(self, reports: list[Track]) -> None:
        """The broadcast states heard this tick (within radio range; own report ignored)."""
        self.traffic = [r for r in reports if r.glider_id != self.id]

    # ---- messages ----------------------------------------------------------------------
    def take_outbox(self) -> list[LiftBroadcast]:
        """The lift features to broadcast now (as they are now; the outbox is emptied)."""
        return self.memory.take_lift_messages()

    def receive_lift(self, message: LiftBroadcast, t_s: float, sender: int) -> None:
        """A lift feature another glider shared (merged into this glider's own map)."""
        self.memory.receive_lift(message, t_s, sender)

    def take_mission_outbox(self) -> list[MissionMessage]:
        """Mission-map updates to broadcast now (detections and footprints); emptied."""
        return self.memory.take_mission_messages()

    def receive_mission(self, items: list[MissionMessage], sender: int) -> None:
        """Another glider's detections and footprints, merged into this mission map."""
        self.memory.receive_mission(items)

    def mission_map_updates(self, target_id: int) -> tuple[float, float] | None:
        """(first detection, last map update) of a target, or None if never seen."""
        return self.memory.target_times.get(target_id)
