"""Strategies: what a fleet keeps, shares and flies for. The state machine, guidance, the
thresholds and the FDM are the same for every strategy; only the strategy object differs.

A strategy is any object with the members of the `Strategy` protocol (a frozen dataclass
is the natural form; `PaperStrategy` is the paper's, and a base to derive from). It
decides:

- what a glider keeps (`keeps_maps`) and shares (`shares`, typed `MessageKind`s);
- where its lift candidates come from (`lift_source`: none, its own map, shared maps, or
  the truth, which only the oracle bound may read);
- its go / no-go rule for a lift (`accepts_lift`);
- its coverage geometry (`coverage`, and `plan_route`, which may replace the pilot's route
  for a task, e.g. a formation's lane);
- its search speed (`search_airspeed_mps`);
- whether the global manager coordinates (`coordinated`);
- how it is shown: a colour for figures and whether ``--strategies all`` flies it.

Every strategy lives in ONE registry, `STRATEGIES`, in registration order (the order of
campaigns, tables and ``--help``). Third parties add one with `register_strategy()` or
through the entry point group ``skysurf.strategies``; `check_strategy` is the conformance
check each must pass (at registration, and over every registered strategy in the tests).

At run time this module imports nothing of skysurf but the registry (its conformance check
also the interface types and the polar model), so that config, the brain and the sim may all
read it.
"""

from __future__ import annotations

import enum
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

from skysurf.registry import Registry

if TYPE_CHECKING:  # types only: the brain's, read by duck typing at run time
    from skysurf.guidance.polar_model import PolarModel
    from skysurf.interfaces.states import SoarState, Task
    from skysurf.interfaces.thresholds import Thresholds

__all__ = [
    "STRATEGIES",
    "Coverage",
    "LiftCandidate",
    "LiftContext",
    "LiftRules",
    "LiftSource",
    "MessageKind",
    "OracleStrategy",
    "PaperStrategy",
    "RouteRequest",
    "SpeedContext",
    "Strategy",
    "campaign_strategies",
    "check_strategy",
    "register_strategy",
]


class MessageKind(enum.Enum):
    """What a glider may broadcast to the gliders within radio range."""

    LIFT = "lift"  # a lift feature met and kept, with its measured strength
    TARGET = "target"  # a target detected (its first sighting)
    FOOTPRINT = "footprint"  # the ground a camera covered (resets idleness)
    LIFT_STATUS = "lift_status"  # a thermal's climb now, still going or gone (beyond the paper)


MISSION_KINDS = frozenset({MessageKind.TARGET, MessageKind.FOOTPRINT})
ALL_KINDS = frozenset({MessageKind.LIFT, *MISSION_KINDS})
"""Everything the paper's gliders share (its cooperative strategies share all of it)."""


class LiftSource(enum.Enum):
    """Where a glider's lift candidates (the lifts it may head for) come from."""

    NONE = "none"  # no lift map: it climbs only in lift it flies into
    OWN_MAP = "own_map"  # the lift it met itself
    SHARED_MAPS = "shared_maps"  # its own map merged with what others share
    TRUTH = "truth"  # every live thermal, from the sim: the oracle bound only


class Coverage(enum.Enum):
    """How the fleet divides the region of interest between its gliders."""

    INDEPENDENT = "independent"  # each glider covers the whole RoI on its own pattern
    SHARED_AREA = "shared_area"  # the manager: one area for all (RoI_rho = 0)
    DIVIDED_AREA = "divided_area"  # the manager: one sub-area per glider (RoI_rho = 1)
    FORMATION = "formation"  # one sweep of the whole RoI, each glider on its own lane of it


MANAGED_COVERAGE = frozenset({Coverage.SHARED_AREA, Coverage.DIVIDED_AREA})


@dataclass(frozen=True)
class LiftRules:
    """How a glider's lift map treats lift and who may enter it: the paper's rules by
    default, each replaceable by a strategy (docs/design.md lists what the flock replaces).

    - ``holdoff_own_entries_only``: delta_l (no re-entry for delta_l after an entry) counts
      only this glider's own entries; the paper's map counts any entry, a shared one too, so
      a lift another glider just entered is not offered for delta_l.
    - ``status_life_s``: a LIFT_STATUS "still going" report keeps a mapped lift alive for
      this long after it (None: the paper's decay from its first sighting only).
    - ``remaining_life``: go / no-go candidates carry the map's estimate of the lift's
      remaining life (``LiftCandidate.remaining_s``), and the local decision weighs the
      margin of that life over the time to get there as a criterion.
    - ``stack_at_arrival``: a lift another glider circles in counts as taken only if this
      glider would arrive within the stacking band of it (its height at arrival against the
      circler's climb meanwhile), not when their heights are close now.
    - ``wait_for_room_s``: a glider that reaches a lift another glider circles in within
      the stacking band does not give it up if the band clears soon (the circler climbing,
      this glider sinking): it holds clear of the thermal for up to this long and then enters
      below. None: the paper's rule (a taken lift is given up).
    - ``recurrence``: the glider remembers where lift recurs and when
      (:class:`skysurf.maps.recurrence.RecurrenceLog`); with no mapped lift to go to, a
      recurring place that is due when the glider would get there is a go / no-go candidate
      (its strength the mean met there, its remaining life the visit's window).
    """

    holdoff_own_entries_only: bool = False
    status_life_s: float | None = None
    remaining_life: bool = False
    stack_at_arrival: bool = False
    wait_for_room_s: float | None = None
    recurrence: bool = False


PAPER_LIFT_RULES = LiftRules()


@dataclass(frozen=True)
class LiftCandidate:
    """A lift a glider might head for, as its go / no-go rule sees it."""

    x_m: float
    y_m: float
    radius_m: float
    distance_m: float  # from the glider now
    strength_mps: float  # the climb expected there (map: decayed; truth: the core now)
    remaining_s: float | None = None  # the thermal's life left (the truth only)


@dataclass(frozen=True)
class LiftContext:
    """The glider's side of a go / no-go decision."""

    t_s: float
    alt_m: float
    best_glide_mps: float
    thresholds: Thresholds
    glide_ratio: float = 15.0  # at best glide, still air: the height a distance costs


@dataclass(frozen=True)
class SpeedContext:
    """What the search speed may depend on: the state flown, height, air mass, MacCready."""

    state: SoarState
    alt_m: float
    netto_mps: float  # the air mass's vertical speed now (positive up)
    macready_mps: float
    thresholds: Thresholds
    airspeed_min_mps: float = 0.0  # the airframe's lowest commanded airspeed
    formation_lag_m: float = 0.0  # behind the formation heard (median progress) by this much


@dataclass(frozen=True)
class RouteRequest:
    """A pilot about to plan the route of its task (see `Strategy.plan_route`)."""

    glider_id: int
    t_s: float
    task: Task
    area: Any  # a shapely Polygon: the (sub-)area the glider covers
    position_xy: tuple[float, float]
    heading_rad: float
    swath_m: float  # the camera's swath at Z_min: the lane spacing of a sweep
    sweep_direction: int
    angle_offset_rad: float
    traffic: tuple = ()  # the others' last broadcast states (interfaces.traffic.Track)
    fleet_size: int = 1  # gliders in the fleet at the start (lanes of a formation)


@runtime_checkable
class Strategy(Protocol):
    """What a strategy must provide (checked by `check_strategy`)."""

    name: str
    colour: str  # "#rrggbb", the same in every figure
    campaign: bool  # flown by ``--strategies all``
    keeps_maps: bool  # keeps lift and mission maps (False: the zero-knowledge baseline)
    shares: frozenset[MessageKind]
    lift_source: LiftSource
    coordinated: bool  # the global manager assigns area, task and pattern
    coverage: Coverage
    lift_rules: LiftRules  # how the lift map decays and who may enter a lift

    def accepts_lift(self, lift: LiftCandidate, ctx: LiftContext) -> bool:
        """The go / no-go rule: whether this lift is worth heading for."""
        ...

    def search_airspeed_mps(self, polar: PolarModel, ctx: SpeedContext) -> float:
        """The airspeed of a glide in a navigation state (searching, or on the way to lift)."""
        ...

    def plan_route(self, request: RouteRequest) -> Sequence[tuple[float, float]] | None:
        """Waypoints for this task, or None for the pilot's own (Alg. 2's) route."""
        ...


@dataclass(frozen=True)
class PaperStrategy:
    """A strategy of the paper: the flags above and the paper's rules for the hooks.

    Derive from it (a frozen dataclass) and override a hook to change one rule.
    """

    name: str
    colour: str
    keeps_maps: bool = True
    shares: frozenset[MessageKind] = field(default_factory=frozenset)
    lift_source: LiftSource = LiftSource.OWN_MAP
    coordinated: bool = False
    coverage: Coverage = Coverage.INDEPENDENT
    campaign: bool = True
    lift_rules: LiftRules = PAPER_LIFT_RULES

    def accepts_lift(self, lift: LiftCandidate, ctx: LiftContext) -> bool:
        """A mapped lift within Delta_map and not entered recently (the map's query) goes,
        unless lift is not needed (above Z) and the climb expected there is below w_c_min."""
        th = ctx.thresholds
        return ctx.alt_m <= th.z_m or lift.strength_mps >= th.w_c_min_mps

    def search_airspeed_mps(self, polar: PolarModel, ctx: SpeedContext) -> float:
        """MacCready above Z (best glide below it), faster in sink (netto < 0)."""
        mc = ctx.macready_mps if ctx.alt_m > ctx.thresholds.z_m else 0.0
        return polar.speed_to_fly_mps(mc, netto_mps=min(ctx.netto_mps, 0.0))

    def plan_route(self, request: RouteRequest) -> Sequence[tuple[float, float]] | None:
        return None


@dataclass(frozen=True)
class OracleStrategy(PaperStrategy):
    """The upper bound: the best coordination plus the truth about every live thermal."""

    lift_source: LiftSource = LiftSource.TRUTH
    campaign: bool = False  # a bound, not a strategy: fly it by name

    def accepts_lift(self, lift: LiftCandidate, ctx: LiftContext) -> bool:
        """A live thermal within Delta_map, clearly stronger than w_c_min, that lives long
        enough to be reached (at best glide) with two minutes to spare."""
        th = ctx.thresholds
        if lift.distance_m > th.delta_map_m or lift.strength_mps < th.w_c_min_mps + 0.5:
            return False
        remaining = math.inf if lift.remaining_s is None else lift.remaining_s
        return not remaining < lift.distance_m / ctx.best_glide_mps + 120.0


# ---- the conformance check ------------------------------------------------------------
_NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")
_COLOUR_RE = re.compile(r"^#[0-9a-fA-F]{6}$")
ORACLE = "oracle"


def _probe_polar():
    from skysurf.guidance.polar_model import PolarModel

    return PolarModel((7.0, 8.0, 10.0, 12.0, 16.0), (0.48, 0.50, 0.68, 1.05, 2.1), 6.8)


def check_strategy(s: object) -> None:
    """Conformance check (after Gymnasium's check_env): raises ValueError or TypeError
    naming the first rule `s` breaks. Checks the members' types, that the flags agree with
    one another, and that each hook answers sample questions with the right type, the same
    answer twice, and a flyable airspeed."""
    name = getattr(s, "name", None)
    if not isinstance(name, str) or not _NAME_RE.match(name):
        raise ValueError(f"a strategy needs a name like 'zero-knowledge', got {name!r}")
    missing = [m for m in _MEMBERS if not hasattr(s, m)]
    if missing:
        raise TypeError(f"{name}: missing {', '.join(missing)} (see the Strategy protocol)")
    _check_types(s, name)
    _check_flags(s, name)
    _check_hooks(s, name)
    try:
        hash(s)
    except TypeError:
        raise TypeError(f"{name}: a strategy must be immutable (e.g. a frozen dataclass)") from None


_MEMBERS = (
    "colour",
    "campaign",
    "keeps_maps",
    "shares",
    "lift_source",
    "coordinated",
    "coverage",
    "lift_rules",
    "accepts_lift",
    "search_airspeed_mps",
    "plan_route",
)


def _check_types(s: Any, name: str) -> None:
    if not isinstance(s.colour, str) or not _COLOUR_RE.match(s.colour):
        raise ValueError(f"{name}: colour must be '#rrggbb', got {s.colour!r}")
    for flag in ("campaign", "keeps_maps", "coordinated"):
        if not isinstance(getattr(s, flag), bool):
            raise TypeError(f"{name}: {flag} must be a bool, got {getattr(s, flag)!r}")
    if not isinstance(s.shares, frozenset) or not all(isinstance(k, MessageKind) for k in s.shares):
        raise TypeError(f"{name}: shares must be a frozenset of MessageKind, got {s.shares!r}")
    if not isinstance(s.lift_source, LiftSource):
        raise TypeError(f"{name}: lift_source must be a LiftSource, got {s.lift_source!r}")
    if not isinstance(s.coverage, Coverage):
        raise TypeError(f"{name}: coverage must be a Coverage, got {s.coverage!r}")
    if not isinstance(s.lift_rules, LiftRules):
        raise TypeError(f"{name}: lift_rules must be a LiftRules, got {s.lift_rules!r}")
    life = s.lift_rules.status_life_s
    if life is not None and not (isinstance(life, int | float) and 0.0 < life < math.inf):
        raise ValueError(f"{name}: lift_rules.status_life_s must be positive, got {life!r}")
    wait = s.lift_rules.wait_for_room_s
    if wait is not None and not (isinstance(wait, int | float) and 0.0 < wait < math.inf):
        raise ValueError(f"{name}: lift_rules.wait_for_room_s must be positive, got {wait!r}")
    for hook in ("accepts_lift", "search_airspeed_mps", "plan_route"):
        if not callable(getattr(s, hook)):
            raise TypeError(f"{name}: {hook} must be a method")


def _check_flags(s: Any, name: str) -> None:
    if s.shares and not s.keeps_maps:
        raise ValueError(f"{name}: sharing needs maps (keeps_maps) to share from")
    if s.lift_source in (LiftSource.OWN_MAP, LiftSource.SHARED_MAPS) and not s.keeps_maps:
        raise ValueError(f"{name}: lift from a map needs keeps_maps")
    if s.lift_source is LiftSource.SHARED_MAPS and MessageKind.LIFT not in s.shares:
        raise ValueError(f"{name}: shared maps need the fleet to share LIFT messages")
    if s.lift_source is LiftSource.OWN_MAP and MessageKind.LIFT in s.shares:
        raise ValueError(f"{name}: shares LIFT, so its lift source is SHARED_MAPS")
    if s.lift_source is LiftSource.TRUTH and (name != ORACLE or s.campaign):
        raise ValueError(f"{name}: only the oracle bound reads the truth, outside campaigns")
    if s.coordinated != (s.coverage in MANAGED_COVERAGE):
        raise ValueError(
            f"{name}: the manager coordinates exactly the coverages "
            f"{', '.join(c.value for c in MANAGED_COVERAGE)}"
        )
    if s.coordinated and not s.shares >= ALL_KINDS:
        raise ValueError(f"{name}: the global manager works on shared lift and mission maps")
    if MessageKind.LIFT_STATUS in s.shares and MessageKind.LIFT not in s.shares:
        raise ValueError(f"{name}: lift status reports need the fleet to share LIFT messages")
    if s.lift_rules.status_life_s is not None and MessageKind.LIFT_STATUS not in s.shares:
        raise ValueError(f"{name}: lift_rules.status_life_s needs LIFT_STATUS messages")


def _check_hooks(s: Any, name: str) -> None:
    from skysurf.interfaces.states import NAVIGATION, Task
    from skysurf.interfaces.thresholds import Thresholds

    th = Thresholds()
    polar = _probe_polar()
    for alt in (th.z_min_m, th.z_m, th.z_max_m):
        ctx = LiftContext(100.0, alt, polar.best_glide_mps, th)
        for lift in (
            LiftCandidate(300.0, 0.0, 75.0, 300.0, 2.0, 400.0),
            LiftCandidate(1400.0, 0.0, 75.0, 1400.0, 0.1, 30.0),
            LiftCandidate(500.0, 0.0, 75.0, 500.0, 1.0, None),
        ):
            ok = s.accepts_lift(lift, ctx)
            if not isinstance(ok, bool):
                raise TypeError(f"{name}: accepts_lift must return a bool, got {ok!r}")
            if s.accepts_lift(lift, ctx) is not ok:
                raise ValueError(f"{name}: accepts_lift answers the same question differently")
        for state in sorted(NAVIGATION, key=lambda st: st.value):
            for netto in (-1.5, 0.0, 1.0):
                sc = SpeedContext(state, alt, netto, 0.5, th)
                v = s.search_airspeed_mps(polar, sc)
                if not isinstance(v, int | float) or not math.isfinite(v):
                    raise TypeError(f"{name}: search_airspeed_mps must be a finite float: {v!r}")
                if not polar.stall_mps < v <= 2.0 * polar.airspeed_mps[-1]:
                    raise ValueError(f"{name}: search_airspeed_mps {v:.2f} m/s is not flyable")
                if s.search_airspeed_mps(polar, sc) != v:
                    raise ValueError(f"{name}: search_airspeed_mps is not deterministic")
    from shapely.geometry import box

    for task in Task:
        for gid, n in ((1, 1), (2, 3)):
            req = RouteRequest(
                gid,
                0.0,
                task,
                box(0, 0, 3000, 2000),
                (100.0, 100.0),
                0.0,
                230.0,
                1,
                0.0,
                fleet_size=n,
            )
            _check_route(s, name, s.plan_route(req))


def _check_route(s: Any, name: str, pts) -> None:
    if pts is None:
        return
    try:
        ok = all(len(p) == 2 and all(math.isfinite(float(c)) for c in p) for p in pts)
    except TypeError:
        ok = False
    if not ok:
        raise TypeError(f"{name}: plan_route must return None or (x_m, y_m) pairs")


# ---- the registry ---------------------------------------------------------------------
STRATEGIES: Registry[Strategy] = Registry(
    "strategy", entry_point_group="skysurf.strategies", check=check_strategy
)


def register_strategy(strategy: Strategy, *, replace: bool = False) -> Strategy:
    """Add a strategy (checked first) after those registered; returns it."""
    return STRATEGIES.register(strategy, replace=replace)


def campaign_strategies() -> tuple[str, ...]:
    """What ``--strategies all`` flies, in registration order (the bound left out)."""
    return tuple(s.name for s in STRATEGIES if s.campaign)


# The paper's five (Sec. 5), in the order of its tables, then the bound.
for _s in (
    PaperStrategy(
        "proposed-rho1",
        "#1f77b4",
        shares=ALL_KINDS,
        lift_source=LiftSource.SHARED_MAPS,
        coordinated=True,
        coverage=Coverage.DIVIDED_AREA,
    ),
    PaperStrategy(
        "proposed-rho0",
        "#17becf",
        shares=ALL_KINDS,
        lift_source=LiftSource.SHARED_MAPS,
        coordinated=True,
        coverage=Coverage.SHARED_AREA,
    ),
    PaperStrategy(
        "semi-cooperative",
        "#2ca02c",
        shares=frozenset({MessageKind.LIFT}),
        lift_source=LiftSource.SHARED_MAPS,
    ),
    PaperStrategy("non-cooperative", "#ff7f0e"),
    PaperStrategy("zero-knowledge", "#9467bd", keeps_maps=False, lift_source=LiftSource.NONE),
    # the bound: the best coordination (proposed-rho1) plus the truth about every live
    # thermal, so that no strategy flying the same gliders should beat it
    OracleStrategy(
        ORACLE,
        "#d0d0d0",
        shares=ALL_KINDS,
        coordinated=True,
        coverage=Coverage.DIVIDED_AREA,
    ),
):
    register_strategy(_s)
STRATEGIES.alias("proposed", "proposed-rho1")

# Beyond the paper: registered after the paper's strategies and the bound (its module
# derives from PaperStrategy, defined above).
import skysurf.cooperation.flock  # noqa: E402
import skysurf.cooperation.learning  # noqa: E402, F401
