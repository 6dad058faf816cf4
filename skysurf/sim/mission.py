"""One mission: the world, the gliders (JSBSim FDM + autopilot + pilot) and the loop.

Rates: FDM and autopilot at fdm_hz inside JSBSim; the thermal field at wind_hz
(FlightLoop); guidance at guidance_hz (each pilot's `guidance`); decisions, camera and
detections at decision_hz; telemetry rows at telemetry_hz (on guidance ticks); lift-map
snapshots every map_snapshot_s. sim/ is the only place that holds both the world's truth and
the gliders' brains; it hands each brain only its sensed state and its sensors' readings.

:meth:`Mission.step` advances one decision tick (:meth:`Mission.step_guidance` one guidance
tick, for the learning environments, which also replace a glider's command through
:meth:`Mission.set_command`), :meth:`Mission.run` steps to the end and
:meth:`Mission.finish` hands back the tables and the summary. The parts live beside: the
builder (:mod:`skysurf.sim.build`), the monitors (:mod:`skysurf.sim.monitors`), the result
(:mod:`skysurf.sim.result`) and the
manager adapter (:mod:`skysurf.sim.manager_adapter`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from pathlib import Path

from shapely.geometry import Polygon

from skysurf.agent.states import SOARING, SoarState
from skysurf.autopilot.inner_loops import require as require_inner_loop
from skysurf.cooperation.strategies import STRATEGIES, LiftSource, MessageKind
from skysurf.errors import FDMDivergedError
from skysurf.geo import GeodeticOrigin
from skysurf.interfaces.control import Command
from skysurf.interfaces.rates import Rates
from skysurf.runfolder.rows import DetectionRow, MapRow, TelemetryRow
from skysurf.sensors import radio
from skysurf.sensors.camera import Camera
from skysurf.sim.build import (
    FleetContext,
    GliderRun,
    build_glider,
    build_targets,
    build_thermals,
    independent_pattern,
    polar_model,
)
from skysurf.sim.faults import FaultSchedule
from skysurf.sim.flight import FlightLoop
from skysurf.sim.manager_adapter import ManagerAdapter
from skysurf.sim.monitors import (
    GROUND_CONTACT_M,
    ConstraintMonitor,
    GroundMonitor,
    SeparationMonitor,
    ZoneMonitor,
)
from skysurf.sim.recorder import Recorder
from skysurf.sim.result import MissionResult, mission_result
from skysurf.world.nofly import NoFlyZones
from skysurf.world.targets import TargetField
from skysurf.world.thermals import ThermalField

__all__ = ["GliderRun", "Mission", "MissionResult", "independent_pattern", "polar_model"]


class Mission:
    """Builds one scenario's mission; :meth:`step` flies it one decision tick at a time."""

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
        self._build_world(thermal_spawn_config(sc))
        self.aircraft_dir = resolve_aircraft_folder(sc, self.path)
        require_inner_loop(sc.autopilot.inner_loop, self.aircraft_dir)
        gains_path = resolve_gains_file(sc, self.path)
        self.start_gains = load_gains(gains_path) if gains_path is not None else None
        self.polar = polar_model(self.aircraft_dir, self.rates.fdm_hz)
        fleet = FleetContext(
            sc,
            self.aircraft_dir,
            self.rates,
            self.origin,
            self.polar,
            self.strategy,
            self.region,
            self.zones if len(self.zones) else None,
            self.start_gains,
        )
        starts = glider_starts(sc)[: sc.gliders.count]
        self.runs = [build_glider(fleet, i, s) for i, s in enumerate(starts)]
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
        self.manager = ManagerAdapter(self) if self.strategy.coordinated else None
        self._build_monitors()
        self.faults = FaultSchedule(sc, self.runs, self.recorder)
        self._ticks_done = 0
        self._guid_done = 0  # guidance ticks flown in the current decision period
        self._commands: dict[int, Command] = {}  # glider index -> command set from outside
        self._n_ticks = round(self.duration_s * self.rates.decision_hz)
        self._where: list[tuple[float, float, float] | None] = [None] * len(self.runs)
        self._wall0: float | None = None
        self._result: MissionResult | None = None

    def _build_world(self, spawn_cfg) -> None:
        """The world's truth: thermals and their field, targets, no-fly zones."""
        sc = self.scenario
        self.thermals = build_thermals(sc, spawn_cfg, self.duration_s, self.wind_en)
        from skysurf.config.scenario import thermal_field_options, thermal_model_of

        self.field = ThermalField(
            self.thermals, self.wind_en, thermal_model_of(sc), **thermal_field_options(sc)
        )
        self.targets = build_targets(sc, self.region, self.duration_s)
        self.target_field = TargetField(self.targets)
        self.zones = NoFlyZones(
            [z.polygon for z in sc.no_fly],
            [z.name or f"zone-{k + 1}" for k, z in enumerate(sc.no_fly)],
        )

    def _build_monitors(self) -> None:
        """Separation, zones and the ground (guidance rate), the constraints (decision rate)."""
        self.separation = SeparationMonitor(self.scenario.soaring.r_safe_m, self.recorder)
        self.zone_monitor = ZoneMonitor(
            self.zones.union if len(self.zones) else None,
            1.0 / self.rates.guidance_hz,
            self.recorder,
        )
        self.ground_monitor = GroundMonitor(
            self.origin.alt_m, 1.0 / self.rates.guidance_hz, self.recorder
        )
        bank_max = self.runs[0].glider.metadata.limits.bank_max_deg
        self.constraints = ConstraintMonitor(math.radians(bank_max))

    # ---- the loop ----------------------------------------------------------------------
    @property
    def t_s(self) -> float:
        """Mission time after the decision ticks flown so far."""
        return self._ticks_done * (1.0 / self.rates.decision_hz)

    @property
    def guidance_t_s(self) -> float:
        """Mission time after the guidance ticks flown so far (t_s within a decision period)."""
        return self.t_s + self._guid_done / self.rates.guidance_hz

    @property
    def out_of_time(self) -> bool:
        """True once the scenario's duration is flown."""
        return self._ticks_done >= self._n_ticks

    @property
    def mass_kg(self) -> float:
        """The airframe's mass (kg)."""
        return self._mass_kg

    @property
    def done(self) -> bool:
        """True once the scenario's duration is flown or no glider flies any more."""
        return self._ticks_done >= self._n_ticks or all(gr.status != "ok" for gr in self.runs)

    def start(self) -> None:
        """Engage every glider's first command (time 0); :meth:`step` calls it if needed."""
        if self._wall0 is not None:
            return
        self._wall0 = time.perf_counter()
        for gr in self.runs:
            cmd = gr.pilot.guidance(gr.sensed())
            gr.apply(self._commands.get(gr.index, cmd))
            self.recorder.event(
                0.0, gr.id, "start", to_state=gr.pilot.state.value, reason="mission start"
            )

    def step(self) -> bool:
        """Fly one decision tick: the guidance ticks in it (FDM and wind in between, the
        separation and zone monitors after each), then the decisions, tuning, radio and the
        manager at the tick's end. Returns whether the mission goes on."""
        self.start()
        if self.done:
            return False
        while not self.step_guidance() and not self.done:
            pass
        return not self.done

    def step_guidance(self) -> bool:
        """Fly one guidance tick (FDM and wind, guidance, the monitors); after the last one of
        a decision period, the decision tick too. Returns whether a decision tick ran (so a
        caller stepping at the guidance rate sees the decision ticks)."""
        self.start()
        if self.done:
            return False
        rates = self.rates
        dt_dec = 1.0 / rates.decision_hz
        dt_guid = 1.0 / rates.guidance_hz
        k, j = self._ticks_done, self._guid_done
        guid_per_dec = self._guid_per_dec
        self.loop.advance(rates.wind_ticks_per_guidance, self._guide)
        self._monitor(k * dt_dec + (j + 1) * dt_guid)
        if j + 1 < guid_per_dec:
            if self._telemetry_due(k * guid_per_dec + j + 1):
                self._record_between(k * dt_dec + (j + 1) * dt_guid)
            self._guid_done = j + 1
            return False
        self._decision_tick((k + 1) * dt_dec, dt_dec)
        self._ticks_done, self._guid_done = k + 1, 0
        return True

    def set_command(self, index: int, command: Command | None) -> None:
        """Fly glider ``index`` on ``command`` instead of its pilot's guidance, from now until
        the next call (None hands it back to its pilot). Its pilot still senses at every
        guidance tick (vario, orbit, route) and decides, so its state, maps and messages go on;
        it plans no hops and commands nothing meanwhile (:attr:`Pilot.flies`). The learning
        environments act through this."""
        gr = self.runs[index]
        gr.pilot.flies = command is None
        if command is None:
            self._commands.pop(index, None)
            return
        self._commands[index] = command
        if self._wall0 is not None and gr.status == "ok":
            gr.apply(command)

    def run(self, progress: Callable[[float], None] | None = None) -> MissionResult:
        """Fly to the end; ``progress`` is told the mission time after every decision tick."""
        self.start()
        while not self.done:
            self.step()
            if progress is not None:
                progress(self.t_s)
        return self.finish()

    def finish(self) -> MissionResult:
        """Close the monitors and build the tables and the summary (once)."""
        if self._result is None:
            self.start()
            self.separation.close()
            self.faults.close(self.t_s)
            self._result = mission_result(self, time.perf_counter() - self._wall0)
        return self._result

    def _guide(self, i: int) -> None:
        """Guidance of glider i (the flight loop calls it at guidance_hz)."""
        gr = self.runs[i]
        if gr.status == "ok":
            s = gr.glider.state()
            self._where[i] = (s.x_m, s.y_m, s.alt_m)
            cmd = gr.pilot.guidance(gr.sensor.sense(s))
            gr.apply(self._commands.get(i, cmd))
        else:
            self._where[i] = None

    def _monitor(self, t_s: float) -> None:
        active = self.loop.active
        pts = [(i, p) for i, p in enumerate(self._where) if p is not None and active[i]]
        self.zone_monitor.observe(pts, t_s)
        self.separation.observe(pts, t_s)
        self.ground_monitor.observe(pts, t_s)

    def _decision_tick(self, t_s: float, dt_s: float) -> None:
        for gr in self.runs:
            gr.sign_offs_heard = frozenset()
        self._decide_all(t_s, dt_s)
        for gr in self.runs:
            if gr.tuner is not None and gr.status == "ok":
                self._tune(gr, t_s)
        self._exchange(t_s)
        if self.manager is not None:
            self.manager.tick(t_s)

    def _tune(self, gr: GliderRun, t_s: float) -> None:
        """Periodic tuning (scenario [tuning]): at each horizon the tuner flies candidates in
        its own sandbox FDM and, if they do better, retunes this glider's live autopilot."""
        n = len(gr.tuner.events)
        new = gr.tuner.maybe_tune(t_s, gr.autopilot)
        if len(gr.tuner.events) > n:
            ev = gr.tuner.events[-1]
            self.recorder.event(
                t_s,
                gr.id,
                "gains_tuned" if new else "gains_kept",
                reason=f"{ev.reason}: {ev.before:.3f} -> {ev.after:.3f}",
            )

    # ---- decisions ---------------------------------------------------------------------
    def _truth(self, t_s: float) -> tuple:
        """Every live thermal as the oracle sees it: centre now, radius, strength now, life left."""
        out = []
        for th in self.field.live(t_s):
            x, y = th.centre_at(t_s, self.wind_en)
            out.append((x, y, th.radius_m, th.core_mps * th.tau_at(t_s), th.death_s - t_s))
        return tuple(out)

    def _true_thermal(self, x_m: float, y_m: float, t_s: float) -> int:
        """The live thermal whose core is nearest (within 1.5 radii), for the truth counts."""
        best, best_d = -1, math.inf
        for th in self.field.live(t_s):
            cx, cy = th.centre_at(t_s, self.wind_en)
            d = math.hypot(x_m - cx, y_m - cy)
            if d <= 1.5 * th.radius_m and d < best_d:
                best, best_d = th.id, d
        return best

    def _end_flights(self, gr: GliderRun, t_s: float) -> None:
        """A diverged FDM ends a glider's flight; its faults start and end, and one that
        retires it ends its flight."""
        if gr.status == "ok" and not self.loop.active[gr.index]:
            exc: FDMDivergedError = self.loop.diverged[gr.index]
            gr.status, gr.ended_at_s = "diverged", exc.t_s
            self.recorder.event(exc.t_s, gr.id, "fault", reason=str(exc))
            self.faults.flight_ended(gr)
        where = self._where[gr.index]
        down = where is not None and where[2] <= self.origin.alt_m + GROUND_CONTACT_M
        if gr.status == "ok" and gr.pilot.motor_failed and down:
            # a glider whose brain judged its motor failed lived on its height and on
            # thermals: its flight ends at the ground (any other glider there slides on, as
            # the ground monitor reports)
            gr.status, gr.ended_at_s = "motor_failed", t_s
            self.loop.retire_quietly(gr.index)
            self.faults.flight_ended(gr)
        retiring = self.faults.update(gr, t_s)
        if retiring is not None:
            gr.status, gr.ended_at_s = retiring.kind.name, t_s
            self.loop.retire_quietly(gr.index)
            self.faults.flight_ended(gr)  # its other faults end with its flight
        if gr.status == "ok" and gr.control is not None:
            bank_cmd = gr.glider.get("ap/bank-cmd-rad")
            if gr.control.update(t_s, bank_cmd, gr.sensed().roll_rad):
                gr.status, gr.ended_at_s = "degraded_control", t_s
                self.loop.retire_quietly(gr.index)
                self._sign_off(gr, t_s)
                self.recorder.event(
                    t_s,
                    gr.id,
                    "control_lost",
                    reason=(
                        f"bank error above {math.degrees(gr.control.error_limit_rad):.0f} deg"
                        f" for {gr.control.hold_s:.0f} s (since {gr.control.since_s:.0f} s)"
                    ),
                )
                self.faults.flight_ended(gr)

    def _decide_all(self, t_s: float, dt_s: float) -> None:
        snapshot = self._snapshot_due(t_s)
        if self.strategy.lift_source is LiftSource.TRUTH:
            truth = self._truth(t_s)
            for gr in self.runs:
                if gr.status == "ok":
                    gr.pilot.set_truth(truth)
        for gr in self.runs:
            self._end_flights(gr, t_s)
            if gr.status == "ok":
                self._decide(gr, t_s, dt_s, snapshot)

    def _decide(self, gr: GliderRun, t_s: float, dt_s: float, snapshot: bool) -> None:
        """One glider's decision tick: camera, pilot, truth counts, telemetry and maps."""
        rec, gid = self.recorder, gr.id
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
            self._sign_off(gr, t_s)
            self.faults.flight_ended(gr)

    def _telemetry_row(self, gr: GliderRun, s, t_s: float, footprint_m: float) -> TelemetryRow:
        """One glider's telemetry row: its state ``s`` now, its pilot's flight state, the
        true lift where it is and its camera footprint radius."""
        pilot = gr.pilot
        return TelemetryRow(
            t_s=t_s,
            glider_id=gr.id,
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

    def _on_transition(self, gr: GliderRun, tr, s, t_s: float) -> None:
        if self.manager is not None:
            self.manager.note_transition(gr, tr)
        self._log_transition(gr, tr, s, t_s)

    def _log_transition(self, gr: GliderRun, tr, s, t_s: float) -> None:
        """Log a transition at the decision tick's exact time, with its derived events."""
        rec, gid = self.recorder, gr.id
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

    # ---- radio -------------------------------------------------------------------------
    def _exchange(self, t_s: float) -> None:
        """The decision tick's radio: measure the constraints on the true states, then
        deliver what the gliders broadcast within their radio components."""
        live = [gr for gr in self.runs if gr.status == "ok"]
        self.constraints.ticks += 1
        for gr in self.runs:
            if gr.status != "ok":
                gr.heard_ids = frozenset()  # a retired glider hears nothing
        if not live:
            return
        states = [gr.glider.state() for gr in live]
        pos = [(s.x_m, s.y_m, s.alt_m) for s in states]
        labels = radio.components(pos, self.scenario.soaring.radio_range_m)
        radii = [self.camera.radius_m(s.alt_m - self.origin.alt_m) for s in states]
        self.constraints.observe(states, labels, radii)
        self.constraints.lift_messages += self._deliver(live, states, labels, t_s)

    def _sign_off(self, gr: GliderRun, t_s: float) -> None:
        """A glider whose own brain ends its flight (the battery reserve, lost roll control)
        says so in its last broadcast, before its faults end with its flight: the live gliders
        of its radio component hear it (relays and radio faults included), so that the
        manager need not wait for its silence. Nobody passes a sign-off on later, and only a
        manager listens for one (a strategy without one sends nothing, so that its radio
        faults draw as before)."""
        if self.manager is None:
            return
        live = [o for o in self.runs if o.status == "ok" and o is not gr]
        pos = [(s.x_m, s.y_m, s.alt_m) for s in (o.glider.state() for o in [*live, gr])]
        labels = radio.components(pos, self.scenario.soaring.radio_range_m)
        for other, label in zip(live, labels, strict=False):
            if label == labels[-1] and (not self.faults.links or self._through(gr, other)):
                other.sign_offs_heard |= {gr.id}

    def _through(self, sender: GliderRun, receiver: GliderRun) -> bool:
        """With radio faults: is one message from ``sender`` to ``receiver`` delivered? It is
        lost when the link of either end drops it (both ends asked, sender first); both ends
        count it."""
        links = self.faults.links
        lost = [link.drops() for link in links.get(sender.id, ())]
        lost += [link.drops() for link in links.get(receiver.id, ())]
        sender.radio.sent += 1
        if any(lost):
            return False
        sender.radio.delivered += 1
        receiver.radio.heard += 1
        return True

    def _deliver(self, live: list[GliderRun], states, labels, t_s: float) -> int:
        """Each glider's broadcast (its sensed state) and outboxes to the gliders of its radio
        component (relays included); returns the number of lift messages delivered."""
        sensed = [gr.sensor.sense(st) for gr, st in zip(live, states, strict=True)]
        reports = [gr.pilot.broadcast(s) for gr, s in zip(live, sensed, strict=True)]
        if self.faults.links:
            return self._deliver_faulty(live, reports, labels, t_s)
        lift_messages = 0
        for i, gr in enumerate(live):
            peers = [o for j, o in enumerate(live) if j != i and labels[j] == labels[i]]
            gr.heard_ids = frozenset(o.id for o in peers)
            gr.pilot.receive_traffic(
                [reports[j] for j in range(len(live)) if j != i and labels[j] == labels[i]]
            )
            if MessageKind.LIFT in self.strategy.shares:
                for feature in gr.pilot.take_outbox():
                    for other in peers:
                        other.pilot.receive_lift(feature, t_s, gr.id)
                        lift_messages += 1
            if self.strategy.shares & {MessageKind.TARGET, MessageKind.FOOTPRINT}:
                items = gr.pilot.take_mission_outbox()
                for other in peers:
                    other.pilot.receive_mission(items, gr.id)
        return lift_messages

    def _deliver_faulty(self, live: list[GliderRun], reports, labels, t_s: float) -> int:
        """:meth:`_deliver` with radio faults: each message (a report, a lift feature, a
        batch of mission items) from one glider to one peer goes :meth:`_through` the links
        of both ends, in the gliders' order; every glider counts what it sent, what of it was
        delivered and what it heard."""
        through = self._through
        shares = self.strategy.shares
        lift_messages = 0
        for i, gr in enumerate(live):
            peers = [o for j, o in enumerate(live) if j != i and labels[j] == labels[i]]
            heard = [
                reports[j]
                for j, o in enumerate(live)
                if j != i and labels[j] == labels[i] and through(o, gr)
            ]
            gr.heard_ids = frozenset(r.glider_id for r in heard)
            gr.pilot.receive_traffic(heard)
            if MessageKind.LIFT in shares:
                for feature in gr.pilot.take_outbox():
                    for other in peers:
                        if through(gr, other):
                            other.pilot.receive_lift(feature, t_s, gr.id)
                            lift_messages += 1
            if shares & {MessageKind.TARGET, MessageKind.FOOTPRINT}:
                items = gr.pilot.take_mission_outbox()
                for other in peers if items else ():  # an empty batch is no message
                    if through(gr, other):
                        other.pilot.receive_mission(items, gr.id)
        return lift_messages
