"""The flock: a strategy beyond the paper that keeps the fleet close enough to share its lift.

The paper's gliders each cover their own ground, so a thermal one of them finds is usually
out of the others' reach before it dies (thermals live 6 to 10 min and are found past
mid-life). The flock instead flies ONE sweep of the whole region, each glider on its own lane
of it (adjacent lanes, one camera swath apart), so that every find is within a formation's
width, about a kilometre, of every glider. On top of the paper's rules it:

- reports the thermals it circles in (LIFT_STATUS: the climb now, still going or gone), so
  that a glider flying to a dead thermal turns back when the "gone" report arrives, and one
  that is still going stays on the map while it works;
- decides go / no-go for a shared thermal from its expected remaining life against the time
  to get there, and weighs that margin in the paper's local decision (Sec. 4.2);
- lets several gliders share one thermal stacked in height: a lift is taken only if this
  glider would arrive within the stacking band of the glider circling there, and one that
  arrives within it holds clear of the thermal while the band clears (the circler climbs,
  this glider sinks) and then enters below (vertical stacking only: two gliders sharing a
  level on converging circles broke R_safe twice, docs/results.md);
- rejoins its lane after a climb (the route goes on from where it left it), and keeps the
  formation together: a glider more than ``catch_up_m`` behind the median progress of the
  gliders it hears (each broadcasts how far along the sweep it is) flies at the MacCready
  speed of ``catch_up_macready_mps`` until it is back;
- searches at best glide, the speed chosen by measurement (`SearchSpeed`; docs/results.md):
  lift, not height, is what runs out.

What stays common with every strategy (Z_min, Z, Z_max, B_d, w_c_min, R_safe, the airframe's
airspeed_min_mps and the end at the reserve) is not touched here.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from skysurf.cooperation.strategies import (
    ALL_KINDS,
    Coverage,
    LiftCandidate,
    LiftContext,
    LiftRules,
    LiftSource,
    MessageKind,
    PaperStrategy,
    RouteRequest,
    SpeedContext,
    register_strategy,
)
from skysurf.interfaces.states import SoarState

if TYPE_CHECKING:
    from skysurf.guidance.polar_model import PolarModel

__all__ = ["FLOCK_LIFT_RULES", "FlockStrategy", "SearchSpeed", "formation_lanes"]

FLOCK_LIFT_RULES = LiftRules(
    holdoff_own_entries_only=True,
    status_life_s=150.0,  # a thermal reported working lives on about a quarter of c_max
    remaining_life=True,
    stack_at_arrival=True,
    wait_for_room_s=90.0,  # hold clear of a taken lift while its stacking band clears
)


class SearchSpeed(enum.Enum):
    """The airspeed of a searching glide."""

    MACCREADY = "maccready"  # the paper's: MacCready above Z, best glide below, faster in sink
    BEST_GLIDE = "best_glide"  # best L/D, faster in sink (speed to fly at MacCready 0)
    SLOWEST_SAFE = "slowest_safe"  # min sink, never below the airframe's airspeed_min_mps


@dataclass(frozen=True)
class FlockStrategy(PaperStrategy):
    """The flock (see the module's docstring). The hooks below are its rules."""

    shares: frozenset[MessageKind] = ALL_KINDS | {MessageKind.LIFT_STATUS}
    lift_source: LiftSource = LiftSource.SHARED_MAPS
    coverage: Coverage = Coverage.FORMATION
    lift_rules: LiftRules = FLOCK_LIFT_RULES
    # best glide: lift, not height, is what runs out (paper.toml, 6 gliders, seeds 1-3 at
    # cd4ef21: 2.96 lift onsets per glider-hour against 1.59 at the slowest safe speed on
    # seed 1, 3.71 h airborne and 1014 m gained against 3.49 h and 390 m; docs/results.md)
    search_speed: SearchSpeed = SearchSpeed.BEST_GLIDE
    min_climb_s: float = 60.0  # a thermal is worth the trip if it lives this long after arrival
    catch_up_m: float = 150.0  # farther behind the formation than this, fly faster to rejoin
    catch_up_macready_mps: float = 1.5  # ... at the speed to fly for this MacCready

    def accepts_lift(self, lift: LiftCandidate, ctx: LiftContext) -> bool:
        """Go if the climb expected there is worth circling (half of w_c_min when lift is
        needed, below Z) and the thermal should still live ``min_climb_s`` after arrival at
        best glide."""
        th = ctx.thresholds
        needed = ctx.alt_m <= th.z_m
        if lift.strength_mps < (0.5 if needed else 1.0) * th.w_c_min_mps:
            return False
        if lift.remaining_s is None:
            return True
        return lift.remaining_s >= lift.distance_m / ctx.best_glide_mps + self.min_climb_s

    def search_airspeed_mps(self, polar: PolarModel, ctx: SpeedContext) -> float:
        """The chosen search speed; on the way to a lift, best glide (faster in sink): the
        thermal's life is running."""
        sink = min(ctx.netto_mps, 0.0)
        if ctx.state is not SoarState.GO_TO_MAPPED_LIFT and ctx.formation_lag_m > self.catch_up_m:
            return polar.speed_to_fly_mps(self.catch_up_macready_mps, netto_mps=sink)
        if ctx.state is SoarState.GO_TO_MAPPED_LIFT or self.search_speed is SearchSpeed.BEST_GLIDE:
            return max(ctx.airspeed_min_mps, polar.speed_to_fly_mps(0.0, netto_mps=sink))
        if self.search_speed is SearchSpeed.MACCREADY:
            return PaperStrategy.search_airspeed_mps(self, polar, ctx)
        slow = max(ctx.airspeed_min_mps, polar.min_sink_speed_mps)
        return max(slow, polar.speed_to_fly_mps(0.0, netto_mps=sink)) if sink < -0.5 else slow

    def plan_route(self, request: RouteRequest) -> Sequence[tuple[float, float]] | None:
        """This glider's lanes of the fleet's one sweep (every task flies it)."""
        return formation_lanes(
            request.area.bounds, request.swath_m, request.glider_id - 1, request.fleet_size
        )


def formation_lanes(
    bounds: tuple[float, float, float, float], spacing_m: float, rank: int, n_lanes: int
) -> list[tuple[float, float]]:
    """Waypoints of lane ``rank`` (0-based) of a formation of ``n_lanes`` gliders sweeping
    the box ``bounds`` (xmin, ymin, xmax, ymax) east with lanes along y, then back west: the
    formation is ``n_lanes * spacing_m`` wide and moves one width per pass, alternating north
    and south; the gliders keep their order across the formation, so no two lanes cross."""
    xmin, ymin, xmax, ymax = bounds
    n = max(1, int(n_lanes))
    rank = min(max(int(rank), 0), n - 1)
    width = n * spacing_m
    passes = max(1, math.ceil((xmax - xmin) / width))
    xs = [
        min(xmin + j * width + (rank + 0.5) * spacing_m, xmax - 0.5 * spacing_m)
        for j in range(passes)
    ]
    out: list[tuple[float, float]] = []
    for m, x in enumerate(xs + xs[::-1]):
        ends = (ymin, ymax) if m % 2 == 0 else (ymax, ymin)
        out.extend(((x, ends[0]), (x, ends[1])))
    return out


register_strategy(FlockStrategy("flock", "#e41a1c"))
# the search-speed measurement's alternatives (docs/results.md): flown by name, not in campaigns
register_strategy(
    FlockStrategy("flock-maccready", "#fb9a99", campaign=False, search_speed=SearchSpeed.MACCREADY)
)
register_strategy(
    FlockStrategy("flock-slowest", "#b2182b", campaign=False, search_speed=SearchSpeed.SLOWEST_SAFE)
)
