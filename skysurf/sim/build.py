"""Building a mission from its scenario: the world's truth and the gliders (FDM, autopilot,
sensors, pilot and, with [tuning], the periodic tuner).

Every random draw comes from its own keyed stream (:mod:`skysurf.seeds`): the thermals, the
targets, each glider's JSBSim seed, planner and first pattern, so adding a glider changes no
other glider's draws.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from shapely.geometry import Polygon

from skysurf.agent.config import PilotConfig
from skysurf.agent.pilot import Pilot
from skysurf.autopilot.autopilot import Autopilot
from skysurf.cooperation.patterns import LEVEL1_REPERTOIRE, Pattern
from skysurf.cooperation.strategies import Strategy
from skysurf.fdm.glider import Glider, InitialState
from skysurf.fdm.turbulence import Turbulence
from skysurf.geo import GeodeticOrigin
from skysurf.guidance.polar_model import PolarModel
from skysurf.interfaces.control import Command
from skysurf.interfaces.rates import Rates
from skysurf.interfaces.state import SensedState
from skysurf.planning.hwh import HwHConfig, ZoneMap
from skysurf.seeds import jsbsim_seed, stream
from skysurf.sensors.sensed import StateSensor
from skysurf.sensors.vario_model import VarioInstrument, VarioSpec
from skysurf.sim.health import ControlWatch
from skysurf.world.targets import Target, TargetSpawnConfig, spawn_targets
from skysurf.world.thermals import Thermal, spawn_source_thermals, spawn_thermals

__all__ = [
    "GliderRun",
    "build_glider",
    "build_pilot",
    "build_targets",
    "build_thermals",
    "hwh_config",
    "independent_pattern",
    "polar_model",
]

_POLARS: dict[tuple[str, float, int], PolarModel] = {}


def polar_model(aircraft_dir: Path, fdm_hz: int = 120) -> PolarModel:
    """The flown polar of an airframe folder at the mission's FDM rate: read from the disk
    cache (`skysurf.autopilot.polar_cache`), else flown once (about 2 s) and cached."""
    from skysurf.autopilot.polar_cache import cached_polar
    from skysurf.fdm.airframe import resolve_airframe

    xml = aircraft_dir / f"{aircraft_dir.name}.xml"
    key = (str(aircraft_dir.resolve()), xml.stat().st_mtime, int(fdm_hz))
    if key not in _POLARS:
        polar, _ = cached_polar(resolve_airframe(aircraft_dir), fdm_hz=fdm_hz)
        _POLARS[key] = PolarModel.from_polar(polar)
    return _POLARS[key]


@dataclass
class RadioCounts:
    """A glider's messages, counted in missions with radio faults: sent (one per peer and
    message), delivered of those, and heard."""

    sent: int = 0
    delivered: int = 0
    heard: int = 0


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
    radio: RadioCounts = field(default_factory=lambda: RadioCounts())  # with radio faults
    heard_ids: frozenset[int] = frozenset()  # the gliders whose broadcast it heard last tick
    sign_offs_heard: frozenset[int] = frozenset()  # the gliders it heard sign off this tick
    control: ControlWatch | None = None  # the on-board roll-tracking check (skysurf.sim.health)

    @property
    def id(self) -> int:
        """The glider's id (1-based), as events, messages and the manager name it."""
        return self.index + 1

    def sensed(self) -> SensedState:
        """The glider's state as its brain may read it, through its sensors."""
        return self.sensor.sense(self.glider.state())

    def apply(self, cmd: Command) -> None:
        """Hand a pilot's command to the autopilot, writing only what changed."""
        last = self.last_command
        if last is None or last.mode is not cmd.mode or last.lateral is not cmd.lateral:
            self.autopilot.engage(cmd.mode, cmd.lateral)
        if last is None or last.setpoints != cmd.setpoints:
            self.autopilot.command(cmd.setpoints)
        self.last_command = cmd


def independent_pattern(seed: int, glider_name: str) -> Pattern:
    """The first coverage pattern an unmanaged glider draws, alone, from its own stream
    ("pattern/<name>") out of the manager's level-1 repertoire: its draw does not depend on the
    fleet size or on any other glider's."""
    rng = stream(seed, f"pattern/{glider_name}")
    return LEVEL1_REPERTOIRE[int(rng.integers(len(LEVEL1_REPERTOIRE)))]


def build_thermals(sc, spawn_cfg, duration_s: float, wind_en: tuple[float, float]) -> list:
    """The scenario's thermals: spawned from the 'thermals' stream, then the fixed ones."""
    from skysurf.config.scenario import fixed_thermals

    out: list[Thermal] = []
    if sc.thermals.enabled and sc.thermals.births == "sources":
        from skysurf.config.scenario import source_spawn_config

        out, _ = spawn_source_thermals(
            spawn_cfg,
            source_spawn_config(sc),
            duration_s,
            stream(sc.seed, "thermal-sources"),
            stream(sc.seed, "thermals"),
            wind_en_mps=wind_en,
        )
        out += fixed_thermals(sc, first_id=max((t.id for t in out), default=0) + 1)
    elif sc.thermals.enabled:
        out = spawn_thermals(
            spawn_cfg, duration_s, stream(sc.seed, "thermals"), wind_en_mps=wind_en
        )
        out += fixed_thermals(sc, first_id=max((t.id for t in out), default=0) + 1)
    return out


def build_targets(sc, region: Polygon, duration_s: float) -> list[Target]:
    """The scenario's targets: spawned over the region's box from the 'targets' stream, then
    the fixed ones."""
    out: list[Target] = []
    minx, miny, maxx, maxy = region.bounds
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
        out = spawn_targets(cfg, duration_s, stream(sc.seed, "targets"))
    next_id = max((t.id for t in out), default=0) + 1
    for k, f in enumerate(sc.targets.fixed):
        out.append(Target(next_id + k, f.x_m, f.y_m, f.birth_s, f.life_s))
    return out


def hwh_config(sc, metadata, polar: PolarModel) -> HwHConfig:
    """HwH for this airframe (its metadata): airspeeds from its polar and limits, the turn-rate
    limit of eq_const5 at the circling bank, horizons and R_safe from the scenario."""
    so, lim = sc.soaring, metadata.limits
    cruise = polar.best_glide_mps
    return HwHConfig.from_bank(
        bank_max_rad=math.radians(metadata.guidance.circling_bank_deg),
        v_min_mps=max(lim.airspeed_min_mps, polar.min_sink_speed_mps),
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


@dataclass(frozen=True)
class FleetContext:
    """What every glider of a mission is built from, besides its own start."""

    scenario: Any
    aircraft_dir: Path
    rates: Rates
    origin: GeodeticOrigin
    polar: PolarModel
    strategy: Strategy
    region: Polygon
    zone_map: ZoneMap | None
    start_gains: dict | None


def _first_pattern(ctx: FleetContext, name: str) -> Pattern | None:
    """An unmanaged glider's first coverage pattern (None: the manager assigns, or the
    scenario asks for the edge-sweep stress set-up)."""
    sc = ctx.scenario
    if ctx.strategy.coordinated or sc.gliders.unmanaged_patterns == "edge_sweep":
        return None
    return independent_pattern(sc.seed, name)


def _tuner(sc, name: str):
    if not (t := sc.tuning).enabled:
        return None
    from skysurf.tuning.periodic import PeriodicTuner, PeriodicTuningConfig

    cfg = PeriodicTuningConfig(
        enabled=True,
        period_s=t.period_s,
        first_s=t.first_s,
        channel=t.channel,
        method=t.method,
        budget=t.budget,
        effort_weight=t.effort_weight,
        seed=sc.seed,
    )
    return PeriodicTuner(cfg, name=name)


def glider_turbulence(sc, name: str) -> Turbulence | None:
    """The JSBSim turbulence of one glider (None without it), its gusts on a keyed seed."""
    resolved = sc.atmosphere.resolved()
    if resolved is None:
        return None
    severity, w20 = resolved
    seed = jsbsim_seed(sc.seed, f"turbulence/{name}")
    return Turbulence(sc.atmosphere.turbulence_model, severity, w20, seed)


def build_glider(ctx: FleetContext, i: int, start) -> GliderRun:
    """Glider ``i`` (0-based) at its start: FDM placed at best-glide speed, autopilot with the
    scenario's gains, pilot configured from the scenario and the airframe."""
    sc = ctx.scenario
    name = f"glider-{i + 1}"
    g = Glider(
        ctx.aircraft_dir,
        fdm_hz=ctx.rates.fdm_hz,
        origin=ctx.origin,
        name=name,
        seed=jsbsim_seed(sc.seed, name),
        battery_wh=sc.aircraft.battery_wh,
        turbulence=glider_turbulence(sc, name),
    )
    alt = start.alt_m if start.alt_m is not None else sc.gliders.start_alt_m
    heading = math.radians(start.heading_deg or 0.0)
    g.reset(
        InitialState(
            x_m=start.x_m,
            y_m=start.y_m,
            alt_m=alt,
            tas_mps=ctx.polar.best_glide_mps,
            heading_rad=heading,
        )
    )
    ap = Autopilot(g, sc.autopilot.inner_loop)
    if ctx.start_gains:
        ap.set_gains(ctx.start_gains)
    pilot = build_pilot(ctx, i, g.metadata)
    return GliderRun(
        i,
        g,
        ap,
        pilot,
        tuner=_tuner(sc, name),
        sensor=glider_sensor(sc, name),
        control=_control_watch(g),
    )


def _control_watch(g: Glider) -> ControlWatch | None:
    """The roll-tracking check, where the inner loop publishes its bank command (the pid
    loop's ap/bank-cmd-rad); None for one that does not."""
    from skysurf.errors import AirframeError

    try:
        g.property_node("ap/bank-cmd-rad")
    except AirframeError:
        return None
    return ControlWatch()


def glider_sensor(sc, name: str) -> StateSensor:
    """The sensed-state layer of one glider: the vario instrument if [vario] models one, its
    noise on its own keyed stream ("vario/<name>")."""
    v = sc.vario
    if not v.instrument:
        return StateSensor()
    spec = VarioSpec(noise_mps=v.noise_mps, tau_s=v.tau_s, bias_mps=v.bias_mps)
    return StateSensor([VarioInstrument(spec, stream(sc.seed, f"vario/{name}"))])


def build_pilot(ctx: FleetContext, i: int, metadata) -> Pilot:
    """Glider ``i``'s (0-based) pilot: configured from the scenario and the airframe's
    metadata, its planner on its own stream ("planner/<name>"). Needs no FDM, so a policy can
    hold a brain of its own built the same way (skysurf.envs.policies)."""
    sc = ctx.scenario
    name = f"glider-{i + 1}"
    cfg = PilotConfig.from_scenario(
        sc,
        metadata,
        strategy=ctx.strategy,
        guidance_hz=ctx.rates.guidance_hz,
        hwh=hwh_config(sc, metadata, ctx.polar) if sc.soaring.hwh else None,
        zone_map=ctx.zone_map,
    )
    return Pilot(
        i + 1,
        cfg,
        ctx.polar,
        ctx.region,
        stream(sc.seed, f"planner/{name}"),
        task_offset=0,
        sweep_direction=1 if i % 2 == 0 else -1,
        turn_direction=1 if i % 2 == 0 else -1,
        pattern=_first_pattern(ctx, name),
    )
