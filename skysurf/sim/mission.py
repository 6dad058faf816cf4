"""One mission: the world, the gliders (JSBSim FDM + autopilot + pilot) and the loop.

Rates: FDM and autopilot at fdm_hz inside JSBSim; the thermal field at wind_hz
(FlightLoop); guidance at guidance_hz (each pilot's `guidance`); decisions, camera and
detections at decision_hz; telemetry rows at telemetry_hz (on guidance ticks); lift-map
snapshots every map_snapshot_s. sim/ is the only place that holds both the world's truth and
the gliders' brains; it hands each brain only its own state and its sensors' readings.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from shapely import contains_xy, prepare
from shapely.geometry import Polygon

from skysurf.agent.pilot import Pilot, PilotConfig
from skysurf.agent.rules import Thresholds
from skysurf.agent.states import SOARING, SoarState
from skysurf.agent.traffic import StackingRules
from skysurf.autopilot.autopilot import Autopilot
from skysurf.cooperation.patterns import LEVEL1_REPERTOIRE, Pattern
from skysurf.cooperation.strategies import STRATEGIES, Coverage, LiftSource, MessageKind
from skysurf.errors import FDMDivergedError
from skysurf.fdm.glider import Glider, InitialState
from skysurf.geo import GeodeticOrigin
from skysurf.guidance.polar_model import PolarModel
from skysurf.interfaces.control import Command
from skysurf.interfaces.rates import Rates
from skysurf.interfaces.state import SensedState
from skysurf.planning.hwh import HwHConfig
from skysurf.runfolder import names
from skysurf.runfolder.rows import DetectionRow, MapRow, TelemetryRow, WorldRow, frame
from skysurf.runfolder.summary import ConstraintSummary, GliderSummary, Summary
from skysurf.seeds import jsbsim_seed, stream
from skysurf.sensors import radio
from skysurf.sensors.camera import Camera
from skysurf.sensors.sensed import StateSensor
from skysurf.sim.flight import FlightLoop
from skysurf.sim.recorder import Recorder
from skysurf.units import G_MPS2
from skysurf.world.nofly import NoFlyZones
from skysurf.world.targets import Target, TargetField, TargetSpawnConfig, spawn_targets
from skysurf.world.thermals import THERMAL_MODELS, Thermal, ThermalField, spawn_thermals

_POLARS: dict[tuple[str, float], PolarModel] = {}


def polar_model(aircraft_dir: Path) -> PolarModel:
    """The flown polar of an airframe folder, flown once per process (about 2 s)."""
    from skysurf.autopilot.polar import fly_polar

    xml = aircraft_dir / f"{aircraft_dir.name}.xml"
    key = (str(aircraft_dir.resolve()), xml.stat().st_mtime)
    if key not in _POLARS:
        _POLARS[key] = PolarModel.from_polar(fly_polar(aircraft_dir))
    return _POLARS[key]


@dataclass
class GliderRun:
    """A glider in the mission and its book-keeping."""

    index: int
    glider: Glider
    autopilot: Autopilot
    pilot: Pilot
    status: str = "ok"
    ended_at_s: float | None = None
    last_command: Command | None = None
    thermal_climb_s: float = 0.0
    engine_s: float = 0.0
    updrafts_detected: set[int] = field(default_factory=set)
    updrafts_exploited: set[int] = field(default_factory=set)
    targets_seen: set[int] = field(default_factory=set)
    thermal_id: int = -1  # the true thermal of the current soaring episode (truth side)
    tuner: Any = None  # skysurf.tuning.periodic.PeriodicTuner when [tuning] is enabled
    sensor: StateSensor = field(default_factory=StateSensor)  # truth -> the brain's view

    def sensed(self) -> SensedState:
        """The glider's state as its brain may read it, through its sensors."""
        return self.sensor.sense(self.glider.state())


def independent_pattern(seed: int, glider_name: str) -> Pattern:
    """The first coverage pattern an unmanaged glider draws, alone, from its own stream
    ("pattern/<name>") out of the manager's level-1 repertoire: its draw does not depend on the
    fleet size or on any other glider's."""
    rng = stream(seed, f"pattern/{glider_name}")
    return LEVEL1_REPERTOIRE[int(rng.integers(len(LEVEL1_REPERTOIRE)))]


@dataclass
class MissionResult:
    """What a flown mission hands back: its tables (keyed by table name, the world's truth
    included) and its summary."""

    scenario: object
    frames: dict
    summary: Summary


class Mission:
    """Builds and flies one scenario."""

    def __init__(self, scenario, scenario_path: Path | str | None = None):
        from skysurf.config.loader import resolve_aircraft_folder, resolve_gains_file
        from skysurf.config.scenario import glider_starts, thermal_spawn_config
        from skysurf.tuning.gains_io import load_gains

        self.scenario = sc = scenario
        self.path = Path(scenario_path) if scenario_path else Path("scenario.toml")
        self.strategy = STRATEGIES.get(sc.strategy, where=f"{self.path}: strategy")
        r = sc.rates
        self.rates = Rates(r.fdm_hz, r.wind_hz, r.guidance_hz, r.decision_hz)
        self._guid_per_dec = self.rates.guidance_ticks_per_decision
        self._guid_per_telemetry = r.guidance_hz // r.telemetry_hz  # the schema: divides
        self._next_snapshot = 1  # the next lift-map snapshot is due at this many periods
        self.duration_s = sc.duration_s
        self.region = Polygon(sc.region.polygon_m)
        self.origin = GeodeticOrigin(
            sc.region.origin_lat_deg, sc.region.origin_lon_deg, sc.region.ground_alt_m
        )
        self.wind_en = (sc.wind.east_mps, sc.wind.north_mps)
        self.thermals = self._thermals(thermal_spawn_config(sc))
        self.field = ThermalField(
            self.thermals, self.wind_en, THERMAL_MODELS.get(sc.thermals.model)
        )
        self.targets = self._targets()
        self.target_field = TargetField(self.targets)
        self.zones = NoFlyZones(
            [z.polygon for z in sc.no_fly],
            [z.name or f"zone-{k + 1}" for k, z in enumerate(sc.no_fly)],
        )
        self.aircraft_dir = resolve_aircraft_folder(sc, self.path)
        gains_path = resolve_gains_file(sc, self.path)
        self.start_gains = load_gains(gains_path) if gains_path is not None else None
        self.polar = polar_model(self.aircraft_dir)
        self.runs = [
            self._glider(i, s) for i, s in enumerate(glider_starts(sc)[: sc.gliders.count])
        ]
        # the airframe's mass (kg, constant: no fuel), recorded with every telemetry row
        self._mass_kg = self.runs[0].glider.mass_kg()
        self.loop = FlightLoop(
            [gr.glider for gr in self.runs],
            self.field,
            self.rates,
            horizontal_wind_en_mps=self.wind_en,
        )
        fov = sc.aircraft.camera_fov_deg or self.runs[0].glider.metadata.camera.fov_deg
        self.camera = Camera(fov)
        self.recorder = Recorder()
        self.manager = _Manager(self) if self.strategy.coordinated else None
        # pairs inside R_safe now: (closest distance, its time)
        self._close: dict[tuple[int, int], tuple[float, float]] = {}
        self._zone_union = self.zones.union if len(self.zones) else None
        if self._zone_union is not None:
            prepare(self._zone_union)
        self._in_zone: set[int] = set()
        self._faults = {}  # glider id -> its first injected fault
        for f in sorted(sc.faults, key=lambda f: f.at_s):
            self._faults.setdefault(f.glider, f)
        self._constraints = {
            "ticks": 0,
            "connected": 0,
            "overlap": 0,
            "turn_viol": 0,
            "min_sep_m": math.inf,
            "zone_s": 0.0,
            "messages": 0,
        }

    # ---- construction ------------------------------------------------------------------
    def _thermals(self, spawn_cfg) -> list[Thermal]:
        from skysurf.config.scenario import fixed_thermals

        sc = self.scenario
        out: list[Thermal] = []
        if sc.thermals.enabled:
            out = spawn_thermals(
                spawn_cfg, self.duration_s, stream(sc.seed, "thermals"), wind_en_mps=self.wind_en
            )
        if sc.thermals.enabled:
            out += fixed_thermals(sc, first_id=max((t.id for t in out), default=0) + 1)
        return out

    def _targets(self) -> list[Target]:
        sc = self.scenario
        out: list[Target] = []
        minx, miny, maxx, maxy = self.region.bounds
        if sc.targets.enabled:
            cfg = TargetSpawnConfig(
                x_min_m=minx,
                y_min_m=miny,
                x_max_m=maxx,
                y_max_m=maxy,
                life_min_s=sc.targets.life_min_s,
                life_max_s=sc.targets.life_max_s,
                rate_per_km2_h=sc.targets.rate_per_km2_h,
            )
            out = spawn_targets(cfg, self.duration_s, stream(sc.seed, "targets"))
        next_id = max((t.id for t in out), default=0) + 1
        for k, f in enumerate(sc.targets.fixed):
            out.append(Target(next_id + k, f.x_m, f.y_m, f.birth_s, f.life_s))
        return out

    def _glider(self, i: int, start) -> GliderRun:
        sc = self.scenario
        name = f"glider-{i + 1}"
        g = Glider(
            self.aircraft_dir,
            fdm_hz=self.rates.fdm_hz,
            origin=self.origin,
            name=name,
            seed=jsbsim_seed(sc.seed, name),
            battery_wh=sc.aircraft.battery_wh,
        )
        alt = start.alt_m if start.alt_m is not None else sc.gliders.start_alt_m
        heading = math.radians(start.heading_deg or 0.0)
        g.reset(
            InitialState(
                x_m=start.x_m,
                y_m=start.y_m,
                alt_m=alt,
                tas_mps=self.polar.best_glide_mps,
                heading_rad=heading,
            )
        )
        ap = Autopilot(g)
        if self.start_gains:
            ap.set_gains(self.start_gains)
        so = sc.soaring
        th = Thresholds(
            z_min_m=so.z_min_m,
            z_m=so.z_m,
            z_max_m=so.z_max_m,
            delta_map_m=so.delta_map_m,
            delta_l_s=so.delta_l_s,
            w_c_min_mps=so.w_c_min_mps,
            reserve_frac=so.reserve_frac,
            mapped_lift_min_gain_m=so.mapped_lift_min_gain_m,
        )
        fov = sc.aircraft.camera_fov_deg or g.metadata.camera.fov_deg
        cfg = PilotConfig(
            thresholds=th,
            guidance_hz=self.rates.guidance_hz,
            strategy=self.strategy,
            c_max_s=so.c_max_s,
            lift_threshold_mps=so.lift_threshold_mps,
            lift_window_s=so.lift_window_s,
            camera_fov_deg=fov,
            sweep_rule=sc.gliders.sweep_edge,
            q_u_m=so.q_u_m,
            grid_cell_m=so.lift_grid_cell_m,
            climb_airspeed_mps=g.metadata.guidance.climb_airspeed_mps,
            circle_bank_rad=math.radians(g.metadata.guidance.circling_bank_deg),
            stacking=StackingRules(r_safe_m=so.r_safe_m),
            no_fly=tuple(z.polygon for z in sc.no_fly),
            hwh=self._hwh_config(g) if so.hwh else None,
            zone_map=self.zones if len(self.zones) else None,
        )
        pilot = Pilot(
            i + 1,
            cfg,
            self.polar,
            self.region,
            stream(sc.seed, f"planner/{name}"),
            task_offset=0,
            sweep_direction=1 if i % 2 == 0 else -1,
            turn_direction=1 if i % 2 == 0 else -1,
            pattern=self._first_pattern(name),
        )
        tuner = None
        if (t := sc.tuning).enabled:
            from skysurf.tuning.periodic import PeriodicTuner, PeriodicTuningConfig

            tuner = PeriodicTuner(
                PeriodicTuningConfig(
                    enabled=True,
                    period_s=t.period_s,
                    first_s=t.first_s,
                    channel=t.channel,
                    method=t.method,
                    budget=t.budget,
                    seed=sc.seed,
                ),
                name=name,
            )
        return GliderRun(i, g, ap, pilot, tuner=tuner)

    def _first_pattern(self, name: str) -> Pattern | None:
        """An unmanaged glider's first coverage pattern, drawn from its own stream out of the
        manager's level-1 repertoire (None: the manager assigns, or the scenario asks for the
        edge-sweep stress set-up)."""
        if self.strategy.coordinated or self.scenario.gliders.unmanaged_patterns == "edge_sweep":
            return None
        return independent_pattern(self.scenario.seed, name)

    def _hwh_config(self, g: Glider) -> HwHConfig:
        """HwH for this airframe: airspeeds from its polar and limits, the turn-rate limit of
        eq_const5 at the circling bank, horizons and R_safe from the scenario."""
        so, lim = self.scenario.soaring, g.metadata.limits
        cruise = self.polar.best_glide_mps
        return HwHConfig.from_bank(
            bank_max_rad=math.radians(g.metadata.guidance.circling_bank_deg),
            v_min_mps=max(lim.airspeed_min_mps, self.polar.min_sink_speed_mps),
            v_max_mps=min(lim.airspeed_max_mps, 1.5 * cruise),
            v_cruise_mps=cruise,
            hop_s=6.0,  # the heading HwH returns is where its trajectory points 6 s on
            horizon_m=so.hwh_horizon_m,
            horizon_s=so.hwh_horizon_s,
            r_safe_m=so.r_safe_m,
            rho=so.hwh_rho,
            # corners are rounded by the turn: plan twice R_safe off a zone's edge (the
            # pilot's keep-out for waypoints and circles), so the flown track stays out
            zone_margin_m=2.0 * so.r_safe_m,
        )

    # ---- flying ------------------------------------------------------------------------
    def _apply(self, gr: GliderRun, cmd: Command) -> None:
        last = gr.last_command
        if last is None or last.mode is not cmd.mode or last.lateral is not cmd.lateral:
            gr.autopilot.engage(cmd.mode, cmd.lateral)
        if last is None or last.setpoints != cmd.setpoints:
            gr.autopilot.command(cmd.setpoints)
        gr.last_command = cmd

    def _true_thermal(self, x_m: float, y_m: float, t_s: float) -> int:
        """The live thermal whose core is nearest (within 1.5 radii), for the truth counts."""
        best, best_d = -1, math.inf
        for th in self.field.live(t_s):
            cx, cy = th.centre_at(t_s, self.wind_en)
            d = math.hypot(x_m - cx, y_m - cy)
            if d <= 1.5 * th.radius_m and d < best_d:
                best, best_d = th.id, d
        return best

    def run(self, progress: Callable[[float], None] | None = None) -> MissionResult:
        rates = self.rates
        wind_per_guid = rates.wind_ticks_per_guidance
        guid_per_dec = rates.guidance_ticks_per_decision
        dt_dec = 1.0 / rates.decision_hz
        n_dec = round(self.duration_s * rates.decision_hz)
        rec = self.recorder
        wall0 = time.perf_counter()
        for gr in self.runs:
            self._apply(gr, gr.pilot.guidance(gr.sensed()))
            rec.event(
                0.0, gr.index + 1, "start", to_state=gr.pilot.state.value, reason="mission start"
            )
        runs = self.runs

        where: list[tuple[float, float, float] | None] = [None] * len(runs)

        def guide(i: int) -> None:
            gr = runs[i]
            if gr.status == "ok":
                s = gr.glider.state()
                where[i] = (s.x_m, s.y_m, s.alt_m)
                self._apply(gr, gr.pilot.guidance(gr.sensor.sense(s)))
            else:
                where[i] = None

        dt_guid = 1.0 / rates.guidance_hz
        for k in range(n_dec):
            for j in range(guid_per_dec):
                self.loop.advance(wind_per_guid, guide)
                self._separation(where, k * dt_dec + (j + 1) * dt_guid)
                if j + 1 < guid_per_dec and self._telemetry_due(k * guid_per_dec + j + 1):
                    self._record_between(k * dt_dec + (j + 1) * dt_guid)
            self._decision_tick((k + 1) * dt_dec, dt_dec)
            if progress is not None:
                progress((k + 1) * dt_dec)
            if all(gr.status != "ok" for gr in self.runs):
                break
        for pair in list(self._close):
            self._log_encounter(pair)
        wall_s = time.perf_counter() - wall0
        return self._result(wall_s)

    def _tune(self, gr: GliderRun, t_s: float) -> None:
        """Periodic tuning (scenario [tuning]): at each horizon the tuner flies candidates in
        its own sandbox FDM and, if they do better, retunes this glider's live autopilot."""
        n = len(gr.tuner.events)
        new = gr.tuner.maybe_tune(t_s, gr.autopilot)
        if len(gr.tuner.events) > n:
            ev = gr.tuner.events[-1]
            self.recorder.event(
                t_s,
                gr.index + 1,
                "gains_tuned" if new else "gains_kept",
                reason=f"{ev.reason}: {ev.before:.3f} -> {ev.after:.3f}",
            )

    def _separation(self, where, t_s: float) -> None:
        """Minimum 3-D separation at the guidance rate; each encounter closer than R_safe is
        logged once (as a 'separation' event with the closest distance so far)."""
        r_safe = self.scenario.soaring.r_safe_m
        active = self.loop.active
        pts = [(i, p) for i, p in enumerate(where) if p is not None and active[i]]
        c = self._constraints
        if self._zone_union is not None:
            for i, p in pts:
                if contains_xy(self._zone_union, p[0], p[1]):
                    c["zone_s"] += 1.0 / self.rates.guidance_hz
                    if i not in self._in_zone:
                        self._in_zone.add(i)
                        self.recorder.event(t_s, i + 1, "no_fly", reason="entered a no-fly zone")
                else:
                    self._in_zone.discard(i)
        for a in range(len(pts)):
            i, pi = pts[a]
            for b in range(a + 1, len(pts)):
                j, pj = pts[b]
                d = math.dist(pi, pj)
                if d < c["min_sep_m"]:
                    c["min_sep_m"] = d
                pair = (i, j)
                if d < r_safe:
                    if d < self._close.get(pair, (math.inf, 0.0))[0]:
                        self._close[pair] = (d, t_s)
                elif pair in self._close and d > 2.0 * r_safe:
                    self._log_encounter(pair)

    def _log_encounter(self, pair: tuple[int, int]) -> None:
        """One 'separation' event per encounter closer than R_safe, at its closest point."""
        d, t_s = self._close.pop(pair)
        i, j = pair
        r_safe = self.scenario.soaring.r_safe_m
        self.recorder.event(
            t_s, i + 1, "separation", reason=f"{d:.1f} m from glider {j + 1} (R_safe {r_safe:g} m)"
        )

    def _decision_tick(self, t_s: float, dt_s: float) -> None:
        self._decide_all(t_s, dt_s)
        for gr in self.runs:
            if gr.tuner is not None and gr.status == "ok":
                self._tune(gr, t_s)
        self._exchange(t_s)
        if self.manager is not None:
            self.manager.tick(t_s)

    def _truth(self, t_s: float) -> tuple:
        """Every live thermal as the oracle sees it: centre now, radius, strength now, life left."""
        out = []
        for th in self.field.live(t_s):
            x, y = th.centre_at(t_s, self.wind_en)
            out.append((x, y, th.radius_m, th.core_mps * th.tau_at(t_s), th.death_s - t_s))
        return tuple(out)

    def _decide_all(self, t_s: float, dt_s: float) -> None:
        rec = self.recorder
        snapshot = self._snapshot_due(t_s)
        if self.strategy.lift_source is LiftSource.TRUTH:
            truth = self._truth(t_s)
            for gr in self.runs:
                if gr.status == "ok":
                    gr.pilot.set_truth(truth)
        for gr in self.runs:
            gid = gr.index + 1
            if gr.status == "ok" and not self.loop.active[gr.index]:
                exc: FDMDivergedError = self.loop.diverged[gr.index]
                gr.status, gr.ended_at_s = "diverged", exc.t_s
                rec.event(exc.t_s, gid, "fault", reason=str(exc))
            fault = self._faults.get(gid)
            if gr.status == "ok" and fault is not None and t_s >= fault.at_s:
                gr.status, gr.ended_at_s = "lost", t_s
                self.loop.retire_quietly(gr.index)
                rec.event(t_s, gid, "fault", reason=f"{fault.kind}: {fault.reason}")
            if gr.status != "ok":
                continue
            s = gr.glider.state()
            agl = s.alt_m - self.origin.alt_m
            cam = self.camera.observe(self.target_field, s.x_m, s.y_m, agl, t_s)
            pilot = gr.pilot
            before = pilot.state
            for tr in pilot.decide(gr.sensor.sense(s), cam):
                self._on_transition(gr, tr, s, t_s)
            for tid in cam.target_ids:
                rec.detections.append(DetectionRow(t_s, gid, tid))
                if tid not in gr.targets_seen:
                    gr.targets_seen.add(tid)
                    rec.event(t_s, gid, "target_detected", target_id=tid)
            if before in SOARING and s.vu_mps > 0.0 and s.throttle == 0.0:
                gr.thermal_climb_s += dt_s
            if before is SoarState.ENGINE:
                gr.engine_s += dt_s
            row = self._telemetry_row(gr, s, t_s, cam.radius_m)
            rec.ticks.append(row)
            if self._telemetry_due(round(t_s * self.rates.decision_hz) * self._guid_per_dec):
                rec.telemetry.append(row)
            if snapshot:
                for f, w in pilot.lift_map.live(t_s):
                    rec.maps.append(MapRow(t_s, gid, f.id, f.x_m, f.y_m, f.strength_mps, w))
            if pilot.state is SoarState.MISSION_ENDED:
                gr.status, gr.ended_at_s = "battery_reserve", t_s
                self.loop.retire_quietly(gr.index)

    def _telemetry_row(self, gr: GliderRun, s, t_s: float, footprint_m: float) -> TelemetryRow:
        """One glider's telemetry row: its state ``s`` now, its pilot's flight state, the
        true lift where it is and its camera footprint radius."""
        pilot = gr.pilot
        return TelemetryRow(
            t_s=t_s,
            glider_id=gr.index + 1,
            x_m=s.x_m,
            y_m=s.y_m,
            alt_m=s.alt_m,
            tas_mps=s.tas_mps,
            vu_mps=s.vu_mps,
            roll_rad=s.roll_rad,
            pitch_rad=s.pitch_rad,
            heading_rad=s.heading_rad,
            state=pilot.state.value,
            task=pilot.task.value,
            throttle=s.throttle,
            battery_used_wh=s.battery_used_wh,
            battery_remaining_frac=s.battery_soc,
            airborne=True,
            netto_mps=pilot.netto_mps,
            lift_true_mps=self.field.updraft_at_mps(s.x_m, s.y_m, t_s, s.alt_m),
            footprint_radius_m=footprint_m,
            mass_kg=self._mass_kg,
        )

    def _snapshot_due(self, t_s: float) -> bool:
        """Whether the lift maps are snapshot at this decision tick: the first tick at or after
        each multiple of map_snapshot_s (after t = 0), at most once per tick."""
        period_s = self.scenario.output.map_snapshot_s
        if t_s < self._next_snapshot * period_s - 1e-9:
            return False
        while self._next_snapshot * period_s <= t_s + 1e-9:
            self._next_snapshot += 1
        return True

    def _telemetry_due(self, guidance_tick: int) -> bool:
        """Whether guidance tick number ``guidance_tick`` (1, 2, ...) is a telemetry tick."""
        return guidance_tick % self._guid_per_telemetry == 0

    def _record_between(self, t_s: float) -> None:
        """Telemetry rows at a telemetry tick between two decision ticks (telemetry_hz above
        decision_hz); rows at decision ticks are written by the decision itself."""
        for gr in self.runs:
            if gr.status == "ok" and self.loop.active[gr.index]:
                s = gr.glider.state()
                radius = self.camera.radius_m(s.alt_m - self.origin.alt_m)
                self.recorder.telemetry.append(self._telemetry_row(gr, s, t_s, radius))

    def _exchange(self, t_s: float) -> None:
        """Radio: deliver each glider's outbox to the gliders it can reach (relays included),
        and measure the constraints (network connected, footprints overlapping, separation,
        turn rate above the airframe's limit)."""
        live = [gr for gr in self.runs if gr.status == "ok"]
        c = self._constraints
        c["ticks"] += 1
        if not live:
            return
        states = [gr.glider.state() for gr in live]
        pos = [(s.x_m, s.y_m, s.alt_m) for s in states]
        labels = radio.components(pos, self.scenario.soaring.radio_range_m)
        c["connected"] += radio.connected(labels)
        radii = [self.camera.radius_m(s.alt_m - self.origin.alt_m) for s in states]
        overlap = any(
            radio.footprints_overlap(pos[i][:2], radii[i], pos[j][:2], radii[j])
            for i in range(len(live))
            for j in range(i + 1, len(live))
        )
        c["overlap"] += overlap
        bank_max = math.radians(live[0].glider.metadata.limits.bank_max_deg)
        for s in states:
            limit = G_MPS2 * math.tan(bank_max) / max(s.tas_mps, 1.0)
            if abs(s.r_radps) > 1.05 * limit:
                c["turn_viol"] += 1
        sensed = [gr.sensor.sense(st) for gr, st in zip(live, states, strict=True)]
        reports = [gr.pilot.broadcast(s) for gr, s in zip(live, sensed, strict=True)]
        for i, gr in enumerate(live):
            peers = [o for j, o in enumerate(live) if j != i and labels[j] == labels[i]]
            gr.pilot.receive_traffic(
                [reports[j] for j in range(len(live)) if j != i and labels[j] == labels[i]]
            )
            if MessageKind.LIFT in self.strategy.shares:
                for feature in gr.pilot.take_outbox():
                    for other in peers:
                        other.pilot.receive_lift(feature, t_s, gr.index + 1)
                        c["messages"] += 1
            if self.strategy.shares & {MessageKind.TARGET, MessageKind.FOOTPRINT}:
                items = gr.pilot.take_mission_outbox()
                for other in peers:
                    other.pilot.receive_mission(items, gr.index + 1)

    def _on_transition(self, gr: GliderRun, tr, s, t_s: float) -> None:
        if self.manager is not None:
            self.manager.note_transition(gr, tr)
        self._log_transition(gr, tr, s, t_s)

    def _log_transition(self, gr: GliderRun, tr, s, t_s: float) -> None:
        """Log a transition at the decision tick's exact time, with its derived events."""
        rec, gid = self.recorder, gr.index + 1
        rec.event(t_s, gid, "state", tr.reason, tr.from_state.value, tr.to_state.value)
        if tr.to_state is SoarState.FIRST_TURN:
            tid = self._true_thermal(s.x_m, s.y_m, t_s)
            if tid >= 0:
                gr.updrafts_detected.add(tid)
            gr.thermal_id = tid
            rec.event(t_s, gid, "thermal_entered", thermal_id=tid, reason=tr.reason)
        if tr.to_state is SoarState.EXPLOIT:
            tid = self._true_thermal(s.x_m, s.y_m, t_s)
            if tid >= 0:
                gr.updrafts_exploited.add(tid)
                gr.updrafts_detected.add(tid)
        if tr.from_state in SOARING and tr.to_state not in SOARING:
            rec.event(t_s, gid, "thermal_exited", thermal_id=gr.thermal_id, reason=tr.reason)
            gr.thermal_id = -1
        if tr.to_state is SoarState.ENGINE:
            rec.event(t_s, gid, "motor_on", reason=tr.reason)
        if tr.from_state is SoarState.ENGINE:
            rec.event(t_s, gid, "motor_off", reason=tr.reason)

    # ---- results -----------------------------------------------------------------------
    def _constraint_summary(self) -> ConstraintSummary:
        c = self._constraints
        n = max(c["ticks"], 1)
        return ConstraintSummary(
            network_connected_frac=c["connected"] / n,
            fov_overlap_frac=c["overlap"] / n,
            min_separation_m=c["min_sep_m"] if math.isfinite(c["min_sep_m"]) else None,
            separation_violations=sum(1 for e in self.recorder.events if e.kind == "separation"),
            no_fly_glider_s=round(c["zone_s"], 6),
            turn_rate_violation_glider_s=c["turn_viol"],
            lift_messages_delivered=c["messages"],
        )

    def _world_rows(self) -> list[WorldRow]:
        """The world's truth: every thermal, then every target."""
        return [
            WorldRow(t.id, "thermal", t.x_m, t.y_m, t.radius_m, t.core_mps, t.birth_s, t.life_s)
            for t in self.thermals
        ] + [
            WorldRow(t.id, "target", t.x_m, t.y_m, 0.0, 0.0, t.birth_s, t.life_s)
            for t in self.targets
        ]

    def _glider_summary(self, gr: GliderRun, tel) -> GliderSummary:
        sub = tel[tel.glider_id == gr.index + 1]
        last = sub.iloc[-1] if len(sub) else None
        return GliderSummary(
            id=gr.index + 1,
            status=gr.status,
            ended_at_s=gr.ended_at_s,
            airborne_s=float(last.t_s) if last is not None else 0.0,
            thermal_climb_s=gr.thermal_climb_s,
            engine_s=gr.engine_s,
            battery_used_wh=float(last.battery_used_wh) if last is not None else 0.0,
            battery_remaining_frac=float(last.battery_remaining_frac) if last is not None else 1.0,
            updrafts_detected=len(gr.updrafts_detected),
            updrafts_exploited=len(gr.updrafts_exploited),
            targets_detected_unique=len(gr.targets_seen),
        )

    def _result(self, wall_s: float) -> MissionResult:
        import pandas as pd

        from skysurf.runfolder.metrics import (
            f1_detection,
            f2_flight_time,
            f3_energy,
            unique_targets_detected,
        )

        frames = self.recorder.frames()
        frames[names.table_name(names.WORLD)] = frame(self._world_rows(), WorldRow)
        # the summary and F2-F3 read every decision tick, whatever the telemetry rate
        tel = frame(self.recorder.ticks, TelemetryRow)
        targets_df = pd.DataFrame(
            [(t.id, t.birth_s, t.life_s) for t in self.targets], columns=["id", "birth_s", "life_s"]
        )
        so = self.scenario.soaring
        dt_s = 1.0 / self.rates.decision_hz  # F1-F3 sum over the decision ticks
        det = frames[names.table_name(names.DETECTIONS)]
        gliders = tuple(self._glider_summary(gr, tel) for gr in self.runs)
        statuses = {g.status for g in gliders}
        summary = Summary(
            status="degraded" if {"diverged", "lost"} & statuses else "ok",
            scenario=self.scenario.name,
            strategy=self.scenario.strategy,
            reads_truth=self.strategy.lift_source is LiftSource.TRUTH,
            seed=self.scenario.seed,
            n_gliders=len(self.runs),
            duration_s=self.duration_s,
            fdm_hz=self.rates.fdm_hz,
            fdm_steps=self.loop.fdm_steps,
            wall_s=wall_s,
            updrafts_spawned=sum(
                1 for t in self.thermals if t.birth_s < self.duration_s and t.death_s > 0
            ),
            targets_spawned=len(self.targets),
            F1=f1_detection(det, targets_df, so.tau_t_s, self.duration_s, dt_s=dt_s),
            F2=f2_flight_time(tel, so.reserve_frac, dt_s=dt_s),
            F3=f3_energy(tel, so.lambda_penalty, dt_s=dt_s),
            targets_detected_unique=int(unique_targets_detected(det)),
            updrafts_detected=len(set().union(*(gr.updrafts_detected for gr in self.runs))),
            updrafts_exploited=len(set().union(*(gr.updrafts_exploited for gr in self.runs))),
            constraints=self._constraint_summary(),
            gliders=gliders,
        )
        return MissionResult(self.scenario, frames, summary)


class _Manager:
    """The global manager in the loop (levels 1-3, takeover, loss, leader election).

    It decides on what the gliders broadcast (their status), within the leader's radio
    component: gliders out of range keep their assignment until they are heard again.
    The decisions themselves are the pure functions of skysurf.cooperation.manager.
    """

    def __init__(self, mission: Mission):
        from skysurf.cooperation import manager as mgr

        self.m = mission
        self.mgr = mgr
        self.rho = 1 if mission.strategy.coverage is Coverage.DIVIDED_AREA else 0
        self.leader: int | None = None
        self.soaring: set[int] = set()
        self.started: list[int] = []
        self.ended: list[int] = []
        statuses = self._statuses()
        self.areas, self.assignments = mgr.level1_from_roi(statuses, mission.region, self.rho)
        self._apply(self.assignments, 0.0, "level 1: initial assignment")

    def _statuses(self):
        out = []
        for gr in self.m.runs:
            if gr.status != "ok":
                continue
            s, p = gr.sensed(), gr.pilot
            out.append(
                self.mgr.GliderStatus(
                    gr.index + 1,
                    s.x_m,
                    s.y_m,
                    s.alt_m,
                    s.battery_soc,
                    p.state,
                    p.task,
                    self.assignments[gr.index + 1].area_index
                    if hasattr(self, "assignments")
                    else 0,
                    len(gr.targets_seen),
                    len(gr.updrafts_detected),
                    p.sub_mission_done,
                )
            )
        return out

    def _apply(self, assignments, t_s: float, reason: str) -> None:
        old = getattr(self, "assignments", {})
        for gid, a in assignments.items():
            if old.get(gid) == a and t_s > 0.0:
                continue
            gr = self.m.runs[gid - 1]
            if gr.status != "ok":
                continue
            gr.pilot.assign(self.areas[a.area_index], a.task, a.pattern)
            self.m.recorder.event(
                t_s,
                gid,
                "assignment",
                reason=(
                    f"{reason}: area {a.area_index}, {a.task.value}, {a.pattern}"
                    + (f", covering glider {a.covers_for}" if a.covers_for else "")
                ),
            )
        self.assignments = dict(assignments)

    def note_transition(self, gr: GliderRun, tr) -> None:
        gid = gr.index + 1
        if tr.to_state is SoarState.EXPLOIT:
            self.started.append(gid)
        elif tr.from_state in SOARING and tr.to_state not in SOARING and gid in self.soaring:
            self.ended.append(gid)

    def tick(self, t_s: float) -> None:
        mgr = self.mgr
        live = [gr for gr in self.m.runs if gr.status == "ok"]
        lost = [gid for gid in self.assignments if self.m.runs[gid - 1].status != "ok"]
        if not live:
            return
        pos = [(g.glider.state().x_m, g.glider.state().y_m, g.glider.state().alt_m) for g in live]
        labels = radio.components(pos, self.m.scenario.soaring.radio_range_m)
        ids = [g.index + 1 for g in live]
        leaders = mgr.elect_leader(ids, dict(zip(ids, labels, strict=True)), self.leader)
        leader = min(leaders.values()) if self.leader not in leaders.values() else self.leader
        if leader != self.leader:
            self.m.recorder.event(
                t_s, leader, "leader", reason=(f"elected leader (previous: {self.leader})")
            )
            self.leader = leader
        for gid in lost:
            statuses = [*self._statuses(), self._lost_status(gid)]
            self.areas, new = mgr.on_glider_lost_with_areas(
                statuses, self.assignments, gid, self.m.region, self.rho
            )
            self.assignments.pop(gid, None)
            self.soaring.discard(gid)
            self._apply(new, t_s, f"glider {gid} lost: areas reassigned")
        reach = {
            g.index + 1
            for g, lab in zip(live, labels, strict=True)
            if lab == labels[ids.index(leader)]
        }
        statuses = [s for s in self._statuses() if s.id in reach]
        z, reserve = self.m.scenario.soaring.z_m, self.m.scenario.soaring.reserve_frac
        for gid in self.started:
            if gid in reach and gid not in self.soaring:
                self.soaring.add(gid)
                new = mgr.takeover(
                    statuses, self.assignments, gid, areas=self.areas, z_m=z, reserve_frac=reserve
                )
                self._apply(new, t_s, f"level 2: glider {gid} soaring")
        for gid in self.ended:
            if gid in self.soaring:
                self.soaring.discard(gid)
                self._apply(
                    mgr.restore(self.assignments, gid),
                    t_s,
                    f"level 2: glider {gid} done soaring, restored",
                )
        self.started.clear()
        self.ended.clear()
        if any(s.sub_mission_done for s in statuses):
            new = mgr.reassign_level3(
                statuses, self.assignments, self.areas, z_m=z, reserve_frac=reserve
            )
            self._apply(new, t_s, "level 3: sub-mission done")
            for gr in live:
                gr.pilot.sub_mission_done = False

    def _lost_status(self, gid: int):
        gr = self.m.runs[gid - 1]
        s, p = gr.sensed(), gr.pilot
        return self.mgr.GliderStatus(
            gid,
            s.x_m,
            s.y_m,
            s.alt_m,
            s.battery_soc,
            p.state,
            p.task,
            self.assignments[gid].area_index,
            0,
            0,
            False,
        )
