"""The scenario schema: one pydantic model per TOML section, validated at load.

Units are SI with the unit in every name; positions are in the local flat-earth frame over the
region of interest (x east, y north, metres, origin at the RoI's south-west corner); altitudes
are above sea level (the paper's flat ground is at ``region.ground_alt_m``, default 0 m).
Headings are compass degrees (0 north, 90 east). Every default is the paper's value or the
default skysurf settles on where the paper is silent (docs/design.md), so an empty scenario with
only a ``name`` is the paper's setup.

Rules that span sections (starts inside the RoI, start altitudes below Z_max, fixed thermals
and targets inside the RoI's bounding box) live on :class:`Scenario`. A rule that fails raises
:class:`RuleError`, which carries the dotted key of the offending field relative to the model
that checks it; the loader joins it to pydantic's location so that every message names the
exact key.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Annotated, Literal

from pydantic import (
    AllowInfNan,
    BaseModel,
    ConfigDict,
    Field,
    Strict,
    field_validator,
    model_validator,
)
from shapely.geometry import LineString, Point, Polygon
from shapely.validation import explain_validity

from skysurf.autopilot.inner_loops import INNER_LOOPS
from skysurf.bench.config import BenchPathsConfig
from skysurf.cooperation.strategies import STRATEGIES
from skysurf.faults import FAULT_KINDS, spec_problem
from skysurf.fdm.airframe import DEFAULT_AIRFRAME, AirframeMetadata
from skysurf.interfaces.coverage import SweepRule
from skysurf.interfaces.rates import Rates
from skysurf.interfaces.thresholds import Thresholds
from skysurf.registry import Registry, UnknownNameError
from skysurf.world.thermals import (
    THERMAL_MODELS,
    SourceSpawnConfig,
    Thermal,
    ThermalModel,
    ThermalSite,
    ThermalSpawnConfig,
    configure_thermal_model,
    mature_thermal,
    model_spawn_overrides,
)

__all__ = [
    "AircraftConfig",
    "AllenConfig",
    "AutopilotConfig",
    "FaultSpec",
    "FixedTarget",
    "FixedThermal",
    "GlidersConfig",
    "NoFlyZone",
    "OutputConfig",
    "RatesConfig",
    "RegionConfig",
    "RuleError",
    "Scenario",
    "SoaringConfig",
    "SourcesConfig",
    "StartSpec",
    "TargetsConfig",
    "ThermalsConfig",
    "TuningConfig",
    "WindConfig",
    "fixed_thermals",
    "glider_starts",
    "heading_vector",
    "source_spawn_config",
    "thermal_field_options",
    "thermal_model_of",
    "thermal_site",
    "thermal_spawn_config",
]

# TOML scalars are checked strictly: a string is never read as a number, nor a bool as an
# int; an integer is accepted where a float belongs. Non-finite floats are rejected.
Float = Annotated[float, Strict(), AllowInfNan(False)]
Int = Annotated[int, Strict()]
Bool = Annotated[bool, Strict()]
Str = Annotated[str, Strict()]


# The paper's world (its Sec. 5): 598 thermals with lives of 6-10 min and 1790 targets
# with lives of 6-30 min over 6 h in 36 km2. With a pre-warmed (stationary) birth process the
# expected count is rate * area * (T + mean life), so the rates are
#   thermals: 598 / (36 km2 * (6 h + 480 s))  = 2.708 per km2 per hour,
#   targets: 1790 / (36 km2 * (6 h + 1080 s)) = 7.892 per km2 per hour.
PAPER_THERMAL_RATE_PER_KM2_H = 2.708
PAPER_TARGET_RATE_PER_KM2_H = 7.892
PAPER_SIDE_M = 6000.0
_PAPER_SQUARE = ((0.0, 0.0), (PAPER_SIDE_M, 0.0), (PAPER_SIDE_M, PAPER_SIDE_M), (0.0, PAPER_SIDE_M))

MAX_GLIDERS = 1000
"""The largest fleet a scenario may ask for: each glider is a JSBSim FDM of its own, and
checking the starts grows with the fleet (a count of 10**30 hung the loader)."""

MAX_DURATION_H = 10_000.0
"""The longest mission a scenario may ask for (more than a year): 1e308 h made the mission's
seconds infinite and its tick count an OverflowError."""

DEFAULT_START_INSET_M = 200.0
"""Default starts lie this far inside the RoI's southern edge."""


class RuleError(ValueError):
    """A rule on a model failed; ``key`` is the dotted path of the offending field, relative to
    the model that raised it (joined to pydantic's location by the loader)."""

    def __init__(self, key: str, message: str):
        self.key = key
        super().__init__(message)


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


def registered_name(registry: Registry, name: str) -> str:
    """``name`` as ``registry`` spells it; an unknown name fails validation with one line
    listing the registered names (a ValueError, so that pydantic reports the key)."""
    try:
        return registry.canonical(name)
    except UnknownNameError as exc:
        raise ValueError(str(exc)) from None


# --------------------------------------------------------------------------------------------
# Sections
# --------------------------------------------------------------------------------------------


_Vertices = tuple[tuple[float, float], ...]

LOCAL_FRAME_LIMIT_M = 1.0e6
"""How far from the origin a polygon's vertex may lie (m): the local frame is a flat tangent
plane of the earth, no map of it beyond 1000 km (and geometry of 1e308 m overflows)."""


def _simple_polygon(pts: _Vertices) -> _Vertices:
    """A simple polygon with area, kept open (a closed ring written out loses its last point,
    so equal polygons compare equal), within `LOCAL_FRAME_LIMIT_M` of the origin."""
    if len(pts) >= 2 and pts[0] == pts[-1]:
        pts = pts[:-1]
    if len(pts) < 3:
        raise ValueError(f"needs at least 3 vertices, got {len(pts)}")
    far = next((p for p in pts if max(abs(p[0]), abs(p[1])) > LOCAL_FRAME_LIMIT_M), None)
    if far is not None:
        raise ValueError(
            f"vertex ({far[0]:g}, {far[1]:g}) lies beyond {LOCAL_FRAME_LIMIT_M:g} m of the origin"
        )
    poly = Polygon(pts)
    if not poly.is_valid:
        raise ValueError(f"not a simple polygon: {explain_validity(poly)}")
    if not poly.area > 0.0:
        raise ValueError("the polygon has no area")
    return pts


class RegionConfig(_Section):
    """[region]: the RoI polygon in the local frame and the frame's geodetic origin."""

    # the RoI: a simple polygon's vertices [x_m, y_m], open (the last is not the first)
    polygon_m: tuple[tuple[Float, Float], ...] = _PAPER_SQUARE
    # latitude of the local frame's origin (JSBSim and replays)
    origin_lat_deg: Float = Field(43.6, gt=-90.0, lt=90.0)
    # longitude of the local frame's origin
    origin_lon_deg: Float = Field(1.45, ge=-180.0, le=180.0)
    ground_alt_m: Float = 0.0  # height of the flat ground above sea level

    @field_validator("polygon_m")
    @classmethod
    def _simple_polygon(cls, pts: _Vertices) -> _Vertices:
        return _simple_polygon(pts)

    @property
    def polygon(self) -> Polygon:
        """The RoI as a shapely polygon (metres, local frame)."""
        return Polygon(self.polygon_m)

    @property
    def bounds_m(self) -> tuple[float, float, float, float]:
        """Bounding box (x_min, y_min, x_max, y_max)."""
        xs = [p[0] for p in self.polygon_m]
        ys = [p[1] for p in self.polygon_m]
        return (min(xs), min(ys), max(xs), max(ys))

    @property
    def area_km2(self) -> float:
        return self.polygon.area / 1e6

    def contains(self, x_m: float, y_m: float) -> bool:
        """True if the point lies strictly inside the RoI polygon."""
        return self.polygon.contains(Point(x_m, y_m))

    def in_bounds(self, x_m: float, y_m: float) -> bool:
        """True if the point lies in the RoI's bounding box (edges included)."""
        x0, y0, x1, y1 = self.bounds_m
        return x0 <= x_m <= x1 and y0 <= y_m <= y1


class AircraftConfig(_Section):
    """[aircraft]: the airframe folder and the scenario's overrides of its metadata."""

    # airframe folder: a bundled airframe's name or a path (relative: beside the scenario)
    folder: Str = Field(DEFAULT_AIRFRAME, min_length=1)
    # battery capacity; unset: the airframe's airframe.toml
    battery_wh: Float | None = Field(None, gt=0.0)
    # camera's full cone angle; unset: the airframe's
    camera_fov_deg: Float | None = Field(None, gt=0.0, lt=180.0)
    # autopilot gains (a `skysurf tune` gains.toml) every glider starts with; a relative
    # path is looked up beside the scenario file
    gains_file: Str | None = Field(None, min_length=1)

    def effective_battery_wh(self, metadata: AirframeMetadata) -> float:
        """Battery capacity: the scenario's value, else the airframe's."""
        return metadata.battery.capacity_wh if self.battery_wh is None else self.battery_wh

    def effective_camera_fov_deg(self, metadata: AirframeMetadata) -> float:
        """Camera full cone angle: the scenario's value, else the airframe's."""
        return metadata.camera.fov_deg if self.camera_fov_deg is None else self.camera_fov_deg


class RatesConfig(_Section):
    """[rates]: loop rates in Hz; each slower rate divides the one above it evenly."""

    fdm_hz: Int = Field(120, gt=0)  # JSBSim and its autopilot loops
    wind_hz: Int = Field(30, gt=0)  # the thermal field evaluated at each glider (held in between)
    guidance_hz: Int = Field(10, gt=0)  # setpoints, and the separation and no-fly monitors
    decision_hz: Int = Field(1, gt=0)  # sensing, the state machine, maps, radio and the manager
    telemetry_hz: Int = Field(1, gt=0)  # rows of telemetry.parquet per glider and second

    @model_validator(mode="after")
    def _divide(self) -> RatesConfig:
        try:
            self.as_rates()
        except ValueError as exc:
            message = str(exc)
            key = message.split("=", 1)[0].split(" ", 1)[0]
            raise RuleError(key, message) from None
        if self.telemetry_hz > self.guidance_hz or self.guidance_hz % self.telemetry_hz:
            raise RuleError(
                "telemetry_hz",
                f"telemetry_hz={self.telemetry_hz} must divide guidance_hz={self.guidance_hz}"
                " evenly",
            )
        return self

    def as_rates(self) -> Rates:
        """The loop's :class:`~skysurf.interfaces.rates.Rates`."""
        return Rates(
            fdm_hz=self.fdm_hz,
            wind_hz=self.wind_hz,
            guidance_hz=self.guidance_hz,
            decision_hz=self.decision_hz,
        )


class StartSpec(_Section):
    """One glider's start: position, altitude (None: ``gliders.start_alt_m``) and heading."""

    x_m: Float  # start east of the origin
    y_m: Float  # start north of the origin
    alt_m: Float | None = None  # start altitude; unset: gliders.start_alt_m
    heading_deg: Float = Field(0.0, ge=-360.0, le=360.0)  # initial heading, compass degrees


UnmanagedPatterns = Literal["independent", "edge_sweep"]
"""How gliders without the global manager (semi-, non-cooperative, zero-knowledge)
choose their first coverage pattern. ``independent``: each draws one pattern of the manager's
level-1 repertoire (sweep or expand_sweep, either turn, lanes at 0/45/90/135 deg) from its own
seeded stream, as gliders that "move independently of the others" would. ``edge_sweep``: all
start on Alg. 2's sweep with lanes along the sweep edge (turns alternating): a known first leg
for single-glider test scenarios and, with several gliders, a deliberate stress set-up whose
tracks cross again and again (scenarios/no_fly.toml), not a baseline."""


class GlidersConfig(_Section):
    """[gliders]: fleet size, start altitude, optional explicit starts, how unmanaged gliders
    pick their first pattern, and the sweep edge rule."""

    # fleet size (pairings go through skysurf.spatial)
    count: Int = Field(4, ge=1, le=MAX_GLIDERS)
    start_alt_m: Float = 500.0  # start altitude of every glider without its own
    # explicit starts, one per glider (at least count); unset: spread along the RoI's south
    start: tuple[StartSpec, ...] | None = None
    # how gliders without the manager pick their first pattern (see the type)
    unmanaged_patterns: UnmanagedPatterns = "independent"
    # Alg. 2's sweep edge for every strategy: "min_width" (lanes along a strip) or "paper"
    # (the literal reading: across it); they agree on a square (docs/design.md, "Sweep lines").
    sweep_edge: SweepRule = "min_width"

    @model_validator(mode="after")
    def _enough_starts(self) -> GlidersConfig:
        if self.start is not None and len(self.start) < self.count:
            raise RuleError(
                "start", f"{len(self.start)} starts listed, fewer than count = {self.count}"
            )
        return self


def _check_order(model: BaseModel, *pairs: tuple[str, str]) -> None:
    for lo, hi in pairs:
        a, b = getattr(model, lo), getattr(model, hi)
        if not a <= b:
            raise RuleError(lo, f"{lo} ({a:g}) must not exceed {hi} ({b:g})")


class FixedThermal(_Section):
    """One listed thermal. ``mature = true``: full strength over the whole mission (its birth
    and life are then chosen by :func:`skysurf.world.thermals.mature_thermal`); otherwise it is
    born at ``birth_s`` and lives ``life_s`` with the usual lifecycle."""

    x_m: Float  # centre east
    y_m: Float  # centre north
    radius_m: Float = Field(gt=0.0)  # radius r_w
    core_mps: Float = Field(gt=0.0)  # core updraft V_w0
    birth_s: Float = Field(0.0, ge=0.0)  # birth time
    life_s: Float | None = Field(None, gt=0.0)  # life (required unless mature)
    mature: Bool = False  # full strength over the whole mission

    @model_validator(mode="after")
    def _life(self) -> FixedThermal:
        if self.mature:
            if self.life_s is not None:
                raise RuleError("life_s", "a mature thermal lasts the whole mission: drop life_s")
            if self.birth_s != 0.0:
                raise RuleError("birth_s", "a mature thermal lasts the whole mission: drop birth_s")
        elif self.life_s is None:
            raise RuleError("life_s", "life_s is required unless mature = true")
        return self


class AllenConfig(_Section):
    """[thermals.allen]: Allen's model (``model = "allen"``): the convective boundary layer.
    Defaults: a summer afternoon."""

    w_star_mps: Float = Field(2.0, ge=0.0)  # w*, the convective velocity scale
    zi_m: Float = Field(1500.0, gt=0.0)  # z_i, the boundary-layer height above ground
    # true: Allen's count N = 0.6 A / (z_i r2) sets the birth rate (N over the mean life);
    # false: [thermals] rate_per_km2_h does
    count_from_zi: Bool = True


BirthRule = Literal["uniform", "sources"]
"""Where random thermals are born: ``uniform`` over the region (the paper's Poisson field) or
at ``sources``, persistent ground sources that release thermals again and again."""


class SourcesConfig(_Section):
    """[thermals.sources]: recurring ground sources (``births = "sources"``). Each source has
    a fixed place, a radius and core drawn once from the [thermals] ranges, and a mean period
    drawn once, uniform in [period_min_s, period_max_s]; the gap between two of its releases
    is its period times a factor uniform in [1 - jitter_frac, 1 + jitter_frac]. A share
    ``uniform_frac`` of all births stays uniform over the region (Poisson)."""

    per_km2: Float = Field(0.5, gt=0.0)  # sources per km2 (their count rounds area * per_km2)
    period_min_s: Float | None = Field(None, gt=0.0)  # shortest mean period of a source
    period_max_s: Float | None = Field(None, gt=0.0)  # longest mean period of a source
    jitter_frac: Float = Field(0.2, ge=0.0, lt=1.0)  # relative spread of one gap
    uniform_frac: Float = Field(0.25, ge=0.0, lt=1.0)  # share of births that stay uniform

    @model_validator(mode="after")
    def _periods(self) -> SourcesConfig:
        if (self.period_min_s is None) != (self.period_max_s is None):
            key = "period_max_s" if self.period_max_s is None else "period_min_s"
            raise RuleError(key, "set both period_min_s and period_max_s")
        if self.period_min_s is not None:
            _check_order(self, ("period_min_s", "period_max_s"))
        return self


class ThermalsConfig(_Section):
    """[thermals]: the random birth process (the paper's statistics) and listed thermals.

    ``enabled = false`` removes every thermal, random and listed; ``rate_per_km2_h = 0``
    keeps only the listed ones. ``model`` names the updraft shape, a registered thermal
    model (:data:`skysurf.world.thermals.THERMAL_MODELS`; default Gedeon, the paper's)."""

    enabled: Bool = True  # false: no thermals at all, random or listed
    model: Str = "gedeon"  # the updraft shape, a registered thermal model
    # births of random thermals per km2 and hour (0: only the listed ones)
    rate_per_km2_h: Float = Field(PAPER_THERMAL_RATE_PER_KM2_H, ge=0.0)
    life_min_s: Float = Field(360.0, gt=0.0)  # shortest life of a random thermal
    life_max_s: Float = Field(600.0, gt=0.0)  # longest life
    radius_min_m: Float = Field(50.0, gt=0.0)  # smallest radius r_w
    radius_max_m: Float = Field(100.0, gt=0.0)  # largest radius
    core_min_mps: Float = Field(0.1, ge=0.0)  # weakest core updraft V_w0
    core_max_mps: Float = Field(4.0, gt=0.0)  # strongest core updraft
    # a new thermal's centre keeps this far from the live ones (0: anywhere)
    min_separation_m: Float = Field(0.0, ge=0.0)
    fixed: tuple[FixedThermal, ...] = ()  # listed thermals, beside the random ones
    births: BirthRule = "uniform"  # where random thermals are born (see the type)
    sources: SourcesConfig = SourcesConfig()  # the sources, for births = "sources"
    allen: AllenConfig = AllenConfig()  # Allen's boundary layer, for model = "allen"

    @field_validator("model")
    @classmethod
    def _registered_model(cls, name: str) -> str:
        return registered_name(THERMAL_MODELS, name)

    @model_validator(mode="after")
    def _ranges(self) -> ThermalsConfig:
        _check_order(
            self,
            ("life_min_s", "life_max_s"),
            ("radius_min_m", "radius_max_m"),
            ("core_min_mps", "core_max_mps"),
        )
        if self.births == "sources" and self.sources.period_min_s is None:
            raise RuleError(
                "sources.period_min_s",
                'births = "sources" needs the sources\' period: set period_min_s and period_max_s',
            )
        return self


class FixedTarget(_Section):
    """One listed target, alive on [birth_s, birth_s + life_s)."""

    x_m: Float  # position east
    y_m: Float  # position north
    birth_s: Float = Field(0.0, ge=0.0)  # birth time
    life_s: Float = Field(gt=0.0)  # life


class TargetsConfig(_Section):
    """[targets]: the random birth process of targets (lives uniform in [life_min_s,
    life_max_s], pre-warmed) and listed targets; ``enabled = false`` removes them all."""

    enabled: Bool = True  # false: no targets at all
    # births of random targets per km2 and hour
    rate_per_km2_h: Float = Field(PAPER_TARGET_RATE_PER_KM2_H, ge=0.0)
    life_min_s: Float = Field(360.0, gt=0.0)  # shortest life of a random target
    life_max_s: Float = Field(1800.0, gt=0.0)  # longest life
    fixed: tuple[FixedTarget, ...] = ()  # listed targets, beside the random ones

    @model_validator(mode="after")
    def _ranges(self) -> TargetsConfig:
        _check_order(self, ("life_min_s", "life_max_s"))
        return self

    @property
    def mean_life_s(self) -> float:
        return 0.5 * (self.life_min_s + self.life_max_s)

    def expected_count(self, area_km2: float, duration_s: float) -> float:
        """Expected number of random targets whose life overlaps [0, duration_s]."""
        if not self.enabled:
            return 0.0
        return self.rate_per_km2_h * area_km2 * (duration_s + self.mean_life_s) / 3600.0


class WindConfig(_Section):
    """[wind]: an optional uniform horizontal wind; thermals drift with it (every model), and
    lean with height if ``lean_rise_mps`` is set."""

    east_mps: Float = 0.0  # wind towards the east
    north_mps: Float = 0.0  # wind towards the north
    # lean of the thermal cores with height: the core at height h above ground sits
    # wind * h / lean_rise_mps downwind of its foot (unset: vertical cores, the paper's)
    lean_rise_mps: Float | None = Field(None, gt=0.0)


TurbulenceLevel = Literal["none", "light", "moderate"]
TurbulenceModel = Literal["milspec", "tustin"]
# the milspec's levels (MIL-F-8785C Fig. 7 and 9, as JSBSim's FGWinds documents them):
# (probability-of-exceedance curve, wind at 20 ft in m/s: 15 kt light, 30 kt moderate)
TURBULENCE_LEVELS = {"light": (3, 15 * 0.514444), "moderate": (4, 30 * 0.514444)}


class AtmosphereConfig(_Section):
    """[atmosphere]: JSBSim's own turbulence (FGWinds' Dryden forms, docs/sensing.md). Each
    glider's gusts are seeded from the scenario seed; "none" leaves JSBSim's air untouched."""

    turbulence: TurbulenceLevel = "none"  # the milspec level: none, light or moderate
    turbulence_model: TurbulenceModel = "milspec"  # JSBSim's turb-type 3 (milspec) or 4 (tustin)
    # the probability-of-exceedance curve 1..7 above 2000 ft (unset: light 3, moderate 4)
    severity: Int | None = Field(None, ge=1, le=7)
    # the wind at 20 ft that sets the intensity below 1000 ft (unset: light 7.7, moderate 15.4)
    wind_at_20ft_mps: Float | None = Field(None, ge=0.0)

    def resolved(self) -> tuple[int, float] | None:
        """(severity, wind at 20 ft in m/s) of the level with its overrides; None for "none"."""
        if self.turbulence == "none":
            return None
        severity, w20 = TURBULENCE_LEVELS[self.turbulence]
        return (
            self.severity if self.severity is not None else severity,
            self.wind_at_20ft_mps if self.wind_at_20ft_mps is not None else w20,
        )

    def label(self) -> str:
        """One line for figure titles and replays ("turbulence light (milspec 3, W20 7.7 m/s)")."""
        r = self.resolved()
        if r is None:
            return "no turbulence"
        return f"turbulence {self.turbulence} ({self.turbulence_model} {r[0]}, W20 {r[1]:.1f} m/s)"


class VarioConfig(_Section):
    """[vario]: the total-energy vario as an instrument of the sensed-state layer (noise, time
    constant, bias; docs/sensing.md gives the values of a small UAV's vario and their sources).
    Off by default: the brain then forms dE/dt from its airspeed and altitude, noise-free."""

    instrument: Bool = False  # model the instrument (False: the ideal vario of the paper)
    noise_mps: Float = Field(0.3, ge=0.0)  # standard deviation of the reading's noise
    tau_s: Float = Field(1.0, gt=0.0)  # the instrument's first-order time constant
    bias_mps: Float = 0.1  # a constant error of the reading (polar and compensation errors)


Sensing = Literal["paper", "ekf"]


class SoaringConfig(_Section):
    """[soaring]: the thresholds of Alg. 1 and the constants the paper leaves unset (Z_min
    and Z_max are the paper's; the rest are skysurf's readings of it, docs/design.md)."""

    # Alg. 1's thresholds: their defaults are written once, in interfaces.thresholds
    z_min_m: Float = Thresholds.z_min_m  # Z_min: below it the motor starts
    z_m: Float = Thresholds.z_m  # Z: the motor climbs to it, and a glider below it needs lift
    z_max_m: Float = Thresholds.z_max_m  # Z_max: a climb in lift ends here
    # Delta_map: the farthest a mapped lift is flown to
    delta_map_m: Float = Field(Thresholds.delta_map_m, gt=0.0)
    # Delta_l: a lift entered this recently is not headed for again
    delta_l_s: Float = Field(Thresholds.delta_l_s, gt=0.0)
    # above Z, a mapped lift is headed for only if it promises at least this altitude gain
    mapped_lift_min_gain_m: Float = Field(Thresholds.mapped_lift_min_gain_m, ge=0.0)
    # w_c_min: the least climb rate worth circling for
    w_c_min_mps: Float = Field(Thresholds.w_c_min_mps, ge=0.0)
    # tau_t: a target is monitored this long after its first detection
    tau_t_s: Float = Field(30.0, gt=0.0)
    # Delta_t: a target's map entry is refreshed at most this often
    delta_t_s: Float = Field(10.0, gt=0.0)
    # battery share at which a glider ends its mission
    reserve_frac: Float = Field(Thresholds.reserve_frac, ge=0.0, lt=1.0)
    # c_max: the lift map forgets a feature linearly over this time
    c_max_s: Float = Field(600.0, gt=0.0)
    # netto above this, for lift_window_s, is lift met
    lift_threshold_mps: Float = Field(0.3, ge=0.0)
    lift_window_s: Float = Field(2.0, gt=0.0)  # how long netto must stay above the threshold
    # lift sensing: the paper's detector and centring law, or the thermal EKF (docs/sensing.md)
    sensing: Sensing = "paper"
    # ekf sensing: lift is met when netto low-passed over ekf_trigger_tau_s exceeds this
    ekf_trigger_mps: Float = Field(0.5, ge=0.0)
    ekf_trigger_tau_s: Float = Field(3.0, gt=0.0)
    ekf_r_mps: Float = Field(0.45, gt=0.0)  # the EKF's netto noise (ArduPilot's SOAR_R)
    # lambda of F3: the weight of the battery energy used
    lambda_penalty: Float = Field(1.0, ge=0.0)
    # T_r: gliders within it hear each other (relayed through connected ones)
    radio_range_m: Float = Field(4000.0, gt=0.0)
    # the manager declares a glider lost (and re-divides its area) once it has heard nothing
    # from it for this long (a glider that signs off is re-divided at once); a glider heard
    # again afterwards rejoins at a level-1 division. Longer than the routine spells out of
    # the leader's radio range of a healthy glider (docs/reliability.md)
    manager_silence_s: Float = Field(600.0, gt=0.0)
    r_safe_m: Float = Field(30.0, ge=0.0)  # R_safe: the 3-D separation every glider keeps
    hwh: Bool = True  # HwH plans between waypoints (collision and no-fly avoidance)
    hwh_horizon_m: Float = Field(500.0, gt=0.0)  # H_L
    hwh_horizon_s: Float = Field(60.0, gt=0.0)  # H_T
    hwh_rho: Float = Field(1.0, gt=0.0)  # rho of Eq. path1
    q_u_m: Float = Field(1000.0, gt=0.0)  # Q_u: exploration picks cells within this distance
    # cell size of the lift-probability and mission grids
    lift_grid_cell_m: Float = Field(200.0, gt=0.0)

    @model_validator(mode="after")
    def _altitudes(self) -> SoaringConfig:
        if not self.z_min_m < self.z_max_m:
            raise RuleError(
                "z_min_m", f"z_min_m ({self.z_min_m:g}) must be below z_max_m ({self.z_max_m:g})"
            )
        if not self.z_min_m < self.z_m < self.z_max_m:
            raise RuleError(
                "z_m",
                f"z_m ({self.z_m:g}) must lie strictly between z_min_m ({self.z_min_m:g})"
                f" and z_max_m ({self.z_max_m:g})",
            )
        return self


class NoFlyZone(_Section):
    """One [[no_fly]] zone: a simple polygon (local frame, metres) no glider may plan into."""

    name: Str = ""  # for messages and figures
    polygon_m: tuple[tuple[Float, Float], ...]  # the zone: a simple polygon's vertices [x_m, y_m]

    @field_validator("polygon_m")
    @classmethod
    def _simple_polygon(cls, pts: _Vertices) -> _Vertices:
        return _simple_polygon(pts)

    @property
    def polygon(self) -> Polygon:
        return Polygon(self.polygon_m)


class FaultSpec(_Section):
    """One [[faults]] entry: glider ``glider`` (1-based) is struck at ``at_s`` by a fault of a
    registered ``kind`` (:data:`skysurf.faults.FAULT_KINDS`), until ``until_s`` if given (else
    to the end of its flight). ``value`` and ``surface`` are the kind's parameters (its unit
    and bounds: docs/reliability.md). A glider may carry several faults."""

    glider: Int = Field(ge=1)  # the glider (1-based)
    at_s: Float = Field(ge=0.0)  # when it strikes
    until_s: Float | None = None  # when it ends (> at_s); unset: it lasts
    kind: Str = "lost"  # a registered fault kind
    value: Float | None = None  # the kind's magnitude, in the kind's unit
    surface: Str | None = None  # the surface of an actuator fault
    reason: Str = "injected fault"  # logged with the fault event

    @field_validator("kind")
    @classmethod
    def _registered_kind(cls, name: str) -> str:
        return registered_name(FAULT_KINDS, name)


class AutopilotConfig(_Section):
    """[autopilot]: which inner loop flies the attitude channels, a registered one
    (:data:`skysurf.autopilot.inner_loops.INNER_LOOPS`): ``pid`` (the default) or ``sdre``,
    the dynamic inversion the paper calls SDRE (docs/flight_control.md)."""

    inner_loop: Str = "pid"  # the inner loop flying the attitude channels (a registered name)

    @field_validator("inner_loop")
    @classmethod
    def _registered_loop(cls, name: str) -> str:
        return registered_name(INNER_LOOPS, name)


TuningChannel = Literal["roll", "heading", "pitch", "altitude", "airspeed", "yaw", "all"]


class TuningConfig(_Section):
    """[tuning]: periodic gain tuning during the mission ("within time horizons", Sec. 4.4),
    off by default. Each horizon tunes in a sandbox FDM and retunes the live autopilot."""

    enabled: Bool = False  # retune every glider's autopilot during the mission
    period_s: Float = Field(600.0, gt=0.0)  # time between tunings
    first_s: Float | None = Field(None, ge=0.0)  # first tuning; unset: one period in
    channel: TuningChannel = "all"  # the gains tuned
    method: Str = "dlnt"  # a registered tuning method (skysurf.tuning.methods)
    budget: Int = Field(40, ge=1)  # episodes flown per tuning
    # the goal: aggregate tracking error + effort_weight x control effort (0: tracking only)
    effort_weight: Float = Field(0.0, ge=0.0)

    @field_validator("method")
    @classmethod
    def _registered_method(cls, name: str) -> str:
        from skysurf.tuning.methods import TUNING_METHODS

        return registered_name(TUNING_METHODS, name)


class OutputConfig(_Section):
    """[output]: what a run writes besides telemetry."""

    map_snapshot_s: Float = Field(60.0, gt=0.0)  # period of the lift-map snapshots in maps.parquet
    progress: Bool = True  # a progress bar on a terminal


# --------------------------------------------------------------------------------------------
# The scenario
# --------------------------------------------------------------------------------------------


class Scenario(_Section):
    """A whole scenario file, validated. Defaults: the paper's setup."""

    name: Str = Field(min_length=1)  # the scenario's name (run folders and reports use it)
    description: Str = ""  # one line about the scenario, for people
    # the seed every random stream of a run derives from (the world, each glider, planners)
    seed: Int = Field(1, ge=0)
    duration_h: Float = Field(6.0, gt=0.0, le=MAX_DURATION_H)  # mission length in hours
    # a name in skysurf.cooperation.strategies.STRATEGIES (plug-ins included)
    strategy: Str = "non-cooperative"
    region: RegionConfig = RegionConfig()
    aircraft: AircraftConfig = AircraftConfig()
    autopilot: AutopilotConfig = AutopilotConfig()
    rates: RatesConfig = RatesConfig()
    gliders: GlidersConfig = GlidersConfig()
    thermals: ThermalsConfig = ThermalsConfig()
    targets: TargetsConfig = TargetsConfig()
    wind: WindConfig = WindConfig()
    atmosphere: AtmosphereConfig = AtmosphereConfig()
    vario: VarioConfig = VarioConfig()
    soaring: SoaringConfig = SoaringConfig()
    output: OutputConfig = OutputConfig()
    no_fly: tuple[NoFlyZone, ...] = ()
    faults: tuple[FaultSpec, ...] = ()
    bench_paths: BenchPathsConfig | None = None  # `skysurf bench-paths` settings
    tuning: TuningConfig = TuningConfig()

    @field_validator("strategy")
    @classmethod
    def _canonical_strategy(cls, name: str) -> str:
        return registered_name(STRATEGIES, name)  # "proposed" is an alias of "proposed-rho1"

    @model_validator(mode="after")
    def _cross_section(self) -> Scenario:
        ground = self.region.ground_alt_m
        z_max = self.soaring.z_max_m
        if not self.soaring.z_min_m > ground:
            raise RuleError(
                "soaring.z_min_m",
                f"z_min_m ({self.soaring.z_min_m:g}) must be above region.ground_alt_m"
                f" ({ground:g})",
            )
        _check_start_alt("gliders.start_alt_m", self.gliders.start_alt_m, ground, z_max)
        region = self.region
        for i, start in enumerate(self.gliders.start or ()):
            if not region.contains(start.x_m, start.y_m):
                raise RuleError(
                    f"gliders.start.{i}",
                    f"start ({start.x_m:g}, {start.y_m:g}) lies outside the region polygon",
                )
            if start.alt_m is not None:
                _check_start_alt(f"gliders.start.{i}.alt_m", start.alt_m, ground, z_max)
        for section, items in (("thermals", self.thermals.fixed), ("targets", self.targets.fixed)):
            for i, item in enumerate(items):
                _check_in_bounds(f"{section}.fixed.{i}", item.x_m, item.y_m, region)
        roi = region.polygon
        for i, zone in enumerate(self.no_fly):
            if not roi.intersects(zone.polygon):
                raise RuleError(f"no_fly.{i}.polygon_m", "the zone lies outside the region")
        for i, start in enumerate(glider_starts(self)):
            for k, zone in enumerate(self.no_fly):
                if zone.polygon.buffer(self.soaring.r_safe_m).contains(Point(start.x_m, start.y_m)):
                    key = f"gliders.start.{i}" if self.gliders.start else f"no_fly.{k}.polygon_m"
                    raise RuleError(
                        key,
                        f"glider {i + 1} starts at ({start.x_m:g}, {start.y_m:g}), within"
                        f" r_safe_m of no-fly zone {k} ({zone.name or 'unnamed'})",
                    )
        for i, fault in enumerate(self.faults):
            if fault.glider > self.gliders.count:
                raise RuleError(
                    f"faults.{i}.glider",
                    f"glider {fault.glider} does not exist (gliders.count = {self.gliders.count})",
                )
            if fault.at_s > self.duration_s:
                raise RuleError(
                    f"faults.{i}.at_s",
                    f"at_s ({fault.at_s:g}) lies after the mission's end ({self.duration_s:g} s)",
                )
            if fault.until_s is not None and not fault.until_s > fault.at_s:
                raise RuleError(
                    f"faults.{i}.until_s",
                    f"until_s ({fault.until_s:g}) must be after at_s ({fault.at_s:g})",
                )
            key, msg = spec_problem(FAULT_KINDS[fault.kind], fault.value, fault.surface)
            if key:
                raise RuleError(f"faults.{i}.{key}", msg)
        return self

    @property
    def duration_s(self) -> float:
        """Mission length in seconds (rounded to the microsecond: 1/3 h is 1200 s)."""
        return round(self.duration_h * 3600.0, 6)

    @property
    def wind_en_mps(self) -> tuple[float, float]:
        """Horizontal wind (east, north)."""
        return (self.wind.east_mps, self.wind.north_mps)


def _check_start_alt(key: str, alt_m: float, ground_m: float, z_max_m: float) -> None:
    if not ground_m < alt_m <= z_max_m:
        raise RuleError(
            key,
            f"start altitude {alt_m:g} m must be above the ground ({ground_m:g} m) and at most"
            f" soaring.z_max_m ({z_max_m:g} m)",
        )


def _check_in_bounds(key: str, x_m: float, y_m: float, region: RegionConfig) -> None:
    x0, y0, x1, y1 = region.bounds_m
    if not x0 <= x_m <= x1:
        raise RuleError(f"{key}.x_m", f"x_m ({x_m:g}) lies outside the region [{x0:g}, {x1:g}]")
    if not y0 <= y_m <= y1:
        raise RuleError(f"{key}.y_m", f"y_m ({y_m:g}) lies outside the region [{y0:g}, {y1:g}]")


# --------------------------------------------------------------------------------------------
# What other parts need from a scenario
# --------------------------------------------------------------------------------------------


def glider_starts(scenario: Scenario) -> list[StartSpec]:
    """The ``gliders.count`` starts, each with its altitude filled in.

    Listed starts are used in order. Without them, the gliders are spread evenly along the
    chord of the RoI ``DEFAULT_START_INSET_M`` (200 m) north of its southern-most point, at
    the centres of ``count`` equal parts, heading north (for a polygon whose southern band is
    narrower than that, along the chord through the middle of its bounding box).
    """
    g = scenario.gliders
    if g.start is not None:
        return [
            s if s.alt_m is not None else s.model_copy(update={"alt_m": g.start_alt_m})
            for s in g.start[: g.count]
        ]
    poly = scenario.region.polygon
    x0, y0, x1, y1 = poly.bounds
    chord = _chord(poly, y0 + DEFAULT_START_INSET_M, x0, x1)
    if chord is None:
        chord = _chord(poly, 0.5 * (y0 + y1), x0, x1)
    assert chord is not None  # the middle line of a valid polygon's box always crosses it
    total = sum(seg.length for seg in chord)
    starts = []
    for i in range(g.count):
        along = (i + 0.5) / g.count * total
        for seg in chord:
            if along <= seg.length:
                p = seg.interpolate(along)
                break
            along -= seg.length
        starts.append(StartSpec(x_m=p.x, y_m=p.y, alt_m=g.start_alt_m, heading_deg=0.0))
    return starts


def _chord(poly: Polygon, y_m: float, x0: float, x1: float) -> list[LineString] | None:
    """The parts of the horizontal line y = y_m inside the polygon, west to east."""
    cut = poly.intersection(LineString([(x0 - 1.0, y_m), (x1 + 1.0, y_m)]))
    parts = [g for g in getattr(cut, "geoms", [cut]) if isinstance(g, LineString)]
    parts = [g for g in parts if g.length > 0.0]
    return sorted(parts, key=lambda g: g.bounds[0]) or None


def thermal_site(scenario: Scenario) -> ThermalSite:
    """The region's bounding box and ground altitude, as thermal models see them."""
    x0, y0, x1, y1 = scenario.region.bounds_m
    return ThermalSite(x0, y0, x1, y1, scenario.region.ground_alt_m)


def thermal_model_of(scenario: Scenario) -> ThermalModel:
    """The scenario's thermal model, configured with its own section ``[thermals.<name>]``
    when the scenario has one (Allen's), over the scenario's site."""
    t = scenario.thermals
    model = THERMAL_MODELS.get(t.model)
    return configure_thermal_model(model, getattr(t, t.model, None), thermal_site(scenario))


def thermal_field_options(scenario: Scenario) -> dict:
    """The ThermalField keywords a scenario sets beside its model and wind: the lean."""
    return {
        "lean_rise_mps": scenario.wind.lean_rise_mps,
        "ground_alt_m": scenario.region.ground_alt_m,
    }


def thermal_spawn_config(scenario: Scenario) -> ThermalSpawnConfig:
    """The spawner's parameters over the RoI's bounding box (rate 0 if thermals are off),
    with what the thermal model fixes (Allen: radius, w* and the count law)."""
    t = scenario.thermals
    x0, y0, x1, y1 = scenario.region.bounds_m
    fixed = model_spawn_overrides(
        thermal_model_of(scenario),
        rate_set=not (t.model == "allen" and t.allen.count_from_zi),
        mean_life_s=0.5 * (t.life_min_s + t.life_max_s),
    )
    if not t.enabled:
        fixed["rate_per_km2_h"] = 0.0
    cfg = ThermalSpawnConfig(
        x_min_m=x0,
        y_min_m=y0,
        x_max_m=x1,
        y_max_m=y1,
        life_min_s=t.life_min_s,
        life_max_s=t.life_max_s,
        radius_min_m=t.radius_min_m,
        radius_max_m=t.radius_max_m,
        core_min_mps=t.core_min_mps,
        core_max_mps=t.core_max_mps,
        rate_per_km2_h=t.rate_per_km2_h if t.enabled else 0.0,
        min_separation_m=t.min_separation_m,
    )
    return dataclasses.replace(cfg, **fixed) if fixed else cfg


def source_spawn_config(scenario: Scenario) -> SourceSpawnConfig:
    """The recurring sources' statistics (``births = "sources"``)."""
    src = scenario.thermals.sources
    assert src.period_min_s is not None and src.period_max_s is not None  # checked at load
    return SourceSpawnConfig(
        per_km2=src.per_km2,
        period_min_s=src.period_min_s,
        period_max_s=src.period_max_s,
        jitter_frac=src.jitter_frac,
        uniform_frac=src.uniform_frac,
    )


def fixed_thermals(scenario: Scenario, first_id: int = 1) -> list[Thermal]:
    """The listed thermals as :class:`Thermal` objects with ids from ``first_id`` in order
    (none if thermals are off). Mature ones are at full strength over [0, duration_s] and
    centred at (x_m, y_m) at t = 0, drifting with the wind like the others."""
    if not scenario.thermals.enabled:
        return []
    # a model that fixes every thermal's radius (Allen: its reach, the scale of s) fixes the
    # listed ones' too; their core_mps stays theirs (for Allen, that thermal's w*)
    radius_of = model_spawn_overrides(thermal_model_of(scenario), True, 1.0).get("radius_min_m")
    out = []
    for k, f in enumerate(scenario.thermals.fixed):
        f = f if radius_of is None else f.model_copy(update={"radius_m": radius_of})
        if f.mature:
            th = mature_thermal(
                first_id + k,
                f.x_m,
                f.y_m,
                f.radius_m,
                f.core_mps,
                scenario.duration_s,
                wind_en_mps=scenario.wind_en_mps,
            )
        else:
            assert f.life_s is not None  # FixedThermal requires it unless mature
            th = Thermal(
                id=first_id + k,
                x_m=f.x_m,
                y_m=f.y_m,
                radius_m=f.radius_m,
                core_mps=f.core_mps,
                birth_s=f.birth_s,
                life_s=f.life_s,
            )
        out.append(th)
    return out


def heading_vector(heading_deg: float) -> tuple[float, float]:
    """Unit (east, north) vector of a compass heading."""
    h = math.radians(heading_deg)
    return (math.sin(h), math.cos(h))
