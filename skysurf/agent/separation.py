"""The separation guard: keep clear of the other gliders and of the no-fly zones.

Every strategy flies it (collision avoidance is safety, not cooperation). Between waypoints
HwH plans hops around the gliders that have right of way and around the zones; the
short-horizon check of `skysurf.guidance.avoidance` then vets whatever heading is about to
be flown, and a powered climb pauses its motor rather than climb into a glider above.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

from shapely import contains_xy, prepare, union_all
from shapely.geometry import Point as _point
from shapely.geometry import Polygon

from skysurf.guidance.avoidance import AvoidanceConfig, Resolution, resolve
from skysurf.guidance.waypoints import bearing_rad
from skysurf.interfaces.state import SensedState
from skysurf.interfaces.traffic import Track
from skysurf.planning.hwh import Hop, HwHConfig, HwHPlanner, ZoneMap, predict
from skysurf.units import G_MPS2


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


def occupant_now(r: Track, t_s: float) -> Track:
    """A broadcast state propagated from its report time to ``t_s`` (HwH's occupant)."""
    dt = t_s - r.t_s
    if dt <= 0.0:
        return r
    x, y, z = predict(r, [dt])[0]
    return r._replace(
        x_m=float(x),
        y_m=float(y),
        z_m=float(z),
        heading_rad=r.heading_rad + r.turn_rate_rad_s * dt,
        t_s=t_s,
    )


def turn_rate_rad_s(s: SensedState) -> float:
    """The coordinated turn rate of the glider's bank at its airspeed."""
    return G_MPS2 * math.tan(s.roll_rad) / max(s.tas_mps, 1.0)


class Zones:
    """The known no-fly zones as one shape, with the margins the pilot keeps from them."""

    def __init__(self, polygons: Sequence[Polygon], margin_m: float):
        self.margin_m = margin_m
        self.shape = union_all(list(polygons))
        self.keep_out = self.shape.buffer(margin_m)  # waypoints and circles stay outside
        prepare(self.keep_out)
        self.no_go = self.shape.buffer(0.2 * margin_m)  # an evasion never heads in here
        prepare(self.no_go)

    def distance_m(self, x_m: float, y_m: float) -> float:
        return self.shape.distance(_point(x_m, y_m))

    def in_keep_out(self, x_m: float, y_m: float) -> bool:
        return bool(contains_xy(self.keep_out, x_m, y_m))


class SeparationGuard:
    """HwH's hops between waypoints and the short-horizon evasion of one glider."""

    def __init__(
        self, glider_id: int, hwh: HwHConfig | None, zone_map: ZoneMap | None, zones: Zones | None
    ):
        self.id = glider_id
        self.zones = zones
        self.planner = HwHPlanner(hwh, zone_map) if hwh else None
        self.hop: Hop | None = None  # HwH's hop while it departs from the straight leg
        self.hwh_calls = 0  # planner calls (the cheap reach test skips most ticks)
        self.evasion: Resolution | None = None
        self.motor_paused = False
        if hwh is not None:
            self.avoid_cfg = AvoidanceConfig(
                r_safe_m=hwh.r_safe_m,
                # the heading channel settles in ~10 s: plan on half the limit's turn rate
                turn_rate_rad_s=0.5 * hwh.turn_rate_max_rad_s,
                speeds_mps=(hwh.v_min_mps, hwh.v_cruise_mps, hwh.v_max_mps),
            )

    def plan(
        self,
        s: SensedState,
        on_heading: bool,
        traffic: Sequence[Track],
        destination_xy: Callable[[], tuple[float, float]],
    ) -> None:
        """One step of HwH when another glider can come within reach over the horizon or a
        zone is in sight (otherwise the glider flies its straight leg, no planner call), then
        the short-horizon separation check of whatever is about to be flown. `on_heading`:
        the state flies a heading (circling states keep clear by the stacking rules)."""
        self.hop = None
        self.motor_paused = False
        if self.planner is None or not on_heading:
            self.evasion = None
            return
        cfg = self.planner.cfg
        horizon_s = cfg.look_ahead_s(max(s.tas_mps, cfg.v_min_mps))
        near: list[Track] = []  # every glider within reach (the separation check)
        give_way_to: list[Track] = []  # HwH plans around these (right of way)
        yields_to: set[int] = set()  # their ids (the separation check keeps clear of them)
        lower: list[Track] = []  # gliders of lower id (a powered climb pauses for them)
        for r in traffic:
            reach = (cfg.v_max_mps + r.airspeed_mps) * horizon_s + cfg.separation_m
            if abs(r.x_m - s.x_m) >= reach or abs(r.y_m - s.y_m) >= reach:
                continue
            occ = occupant_now(r, s.t_s)
            near.append(occ)
            if r.glider_id < self.id:
                lower.append(occ)
            # right of way: a circling glider and a glider of lower id stand on; this one
            # plans around them (prioritised, so that two gliders never mirror each other)
            if r.circling or r.glider_id < self.id:
                give_way_to.append(occ)
                yields_to.add(r.glider_id)
                if abs(occ.turn_rate_rad_s) > 0.05 and not r.circling:
                    give_way_to.append(occ._replace(turn_rate_rad_s=0.0))  # it may stop turning
        zones_near = self.zones is not None and bool(
            self.zones.distance_m(s.x_m, s.y_m) < cfg.visibility
        )
        if not near and not zones_near:
            self.evasion = None
            return
        dx, dy = destination_xy()
        own = Track(s.x_m, s.y_m, s.alt_m, s.heading_rad, s.tas_mps, s.vu_mps, turn_rate_rad_s(s))
        # with no zone in sight and nobody within reach of any hop, HwH would fly the
        # straight leg ("free"): its own gate, asked first, spares the call
        if zones_near or self.planner.may_conflict(own, give_way_to):
            self.hwh_calls += 1
            hop = self.planner.next_hop(own, (dx, dy, s.alt_m), give_way_to)
            if hop.reason not in ("free", "arrived"):
                self.hop = hop
        self._check(s, own, near, (dx, dy), yields_to)
        self.motor_paused = self.evasion is not None and motor_pause(
            (s.x_m, s.y_m, s.alt_m), near, lower, self.avoid_cfg.separation_m + 10.0
        )

    def _check(self, s: SensedState, own: Track, others, dest_xy, yields_to) -> None:
        """The short-horizon check of the heading about to be flown (guidance.avoidance),
        against every glider near: over the whole horizon against those it gives way to
        (``yields_to``: a circling glider, a glider of lower id), over the last moments only
        against the others, which give way to it (each preferring a turn to the right); an
        evasion replaces HwH's hop while the planned heading would break R_safe."""
        acfg = self.avoid_cfg
        reach = 2.0 * max(acfg.speeds_mps) * acfg.horizon_s + acfg.separation_m
        near = [o for o in others if math.hypot(o.x_m - s.x_m, o.y_m - s.y_m) < reach]
        if not near:
            self.evasion = None
            return
        if self.hop is not None:
            heading, v = self.hop.heading_rad, self.hop.airspeed_mps
        else:
            heading = bearing_rad((s.x_m, s.y_m), dest_xy)
            v = s.tas_mps
        z = self.zones
        res = resolve(
            own,
            [o for o in near if o.glider_id in yields_to],
            heading,
            v,
            acfg,
            self.evasion,
            keep_out=z.keep_out if z is not None else None,
            no_go=z.no_go if z is not None else None,
            give_way=[o for o in near if o.glider_id not in yields_to],
        )
        if res.heading_rad == heading and res.airspeed_mps == v:
            self.evasion = None
            return
        self.evasion = res
        self.hop = Hop((s.x_m, s.y_m, s.alt_m), res.airspeed_mps, res.heading_rad, True, "avoid")
