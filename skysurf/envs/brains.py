"""A pilot brain of a policy's own, built from the scenario alone (the mission's briefing:
the region, the zones, the airframe, the strategy and the seed), exactly as the simulation
builds each glider's pilot, and the decoders that turn an observation back into what that
brain is handed: the sensed state, the camera frame, the traffic and the radio messages."""

from __future__ import annotations

import math
from itertools import groupby

import numpy as np
from shapely.geometry import Polygon

from skysurf.agent.messages import (
    FootprintMessage,
    LiftMessage,
    LiftStatusMessage,
    TargetMessage,
)
from skysurf.agent.pilot import Pilot
from skysurf.config.loader import resolve_aircraft_folder
from skysurf.cooperation.strategies import STRATEGIES
from skysurf.envs.observe import BIG, LIFT_FIELDS, LIFT_STATUS, MISSION_TARGET, unfinite
from skysurf.fdm.airframe import resolve_airframe
from skysurf.geo import GeodeticOrigin
from skysurf.interfaces.rates import Rates
from skysurf.interfaces.state import SensedState
from skysurf.interfaces.traffic import Track
from skysurf.maps.lift import LiftFeature
from skysurf.sensors.camera import CameraObservation
from skysurf.sim.build import FleetContext, build_pilot, polar_model
from skysurf.world.nofly import NoFlyZones

__all__ = ["camera", "lift_messages", "mission_messages", "own_pilot", "sensed", "traffic"]


def own_pilot(scenario, scenario_path, index: int) -> Pilot:
    """Glider ``index``'s (0-based) pilot as the mission builds it, without its FDM."""
    sc = scenario
    folder = resolve_aircraft_folder(sc, scenario_path)
    r = sc.rates
    zones = NoFlyZones(
        [z.polygon for z in sc.no_fly], [z.name or f"zone-{k + 1}" for k, z in enumerate(sc.no_fly)]
    )
    ctx = FleetContext(
        sc,
        folder,
        Rates(r.fdm_hz, r.wind_hz, r.guidance_hz, r.decision_hz),
        GeodeticOrigin(sc.region.origin_lat_deg, sc.region.origin_lon_deg, sc.region.ground_alt_m),
        polar_model(folder, r.fdm_hz),
        STRATEGIES.get(sc.strategy),
        Polygon(sc.region.polygon_m),
        zones if len(zones) else None,
        None,
    )
    return build_pilot(ctx, index, resolve_airframe(folder).metadata)


def _valid(rows):
    return (row[1:] for row in rows if row[0] == 1.0)


def sensed(obs) -> SensedState:
    own = obs["own"]
    big = np.abs(own) == BIG
    if big.any():  # vectorised `unfinite`
        own = own.copy()
        own[big] = np.copysign(math.inf, own[big])
        s = SensedState._make(own.tolist())
        # no vario instrument (NaN, stored as BIG like any non-finite value): NaN again
        return s._replace(vario_mps=math.nan) if math.isinf(s.vario_mps) else s
    return SensedState._make(own.tolist())


def camera(obs, s: SensedState) -> CameraObservation:
    rows = list(_valid(obs["camera_targets"]))
    return CameraObservation(
        s.t_s,
        float(obs["camera_radius_m"][0]),
        tuple(int(r[0]) for r in rows),
        tuple((float(r[1]), float(r[2])) for r in rows),
    )


def traffic(obs) -> list[Track]:
    out = []
    for r in _valid(obs["traffic"]):
        v = [float(x) for x in r]
        progress = math.nan if math.isinf(unfinite(v[11])) else v[11]  # NaN: no formation
        out.append(Track(*v[:7], int(v[7]), v[8], bool(v[9]), unfinite(v[10]), progress))
    return out


def lift_messages(obs) -> list[tuple[object, float, int]]:
    out = []
    for r in _valid(obs["lift_messages"]):
        t_s, sender, kind, *f = (float(x) for x in r)
        if kind == LIFT_STATUS:
            x, y, strength, going, t = f[:5]
            out.append((LiftStatusMessage(x, y, strength, bool(going), t), t_s, int(sender)))
            continue
        d = dict(zip(LIFT_FIELDS, f, strict=True))
        feature = LiftFeature(
            int(d["id"]),
            d["x_m"],
            d["y_m"],
            d["strength_mps"],
            d["radius_m"],
            unfinite(d["first_seen_s"]),
            unfinite(d["last_entered_s"]),
            "self" if d["source"] == 0.0 else str(int(d["source"])),
            bool(d["exploited"]),
            int(d["n_obs"]),
            unfinite(d["last_status_s"]) if d["has_last_status"] else None,
            unfinite(d["entered_here_s"]) if d["has_entered_here"] else None,
            d["centre_sigma_m"] if d["has_centre_sigma"] else None,
        )
        out.append((LiftMessage(feature), t_s, int(sender)))
    return out


def mission_messages(obs) -> list[tuple[int, list]]:
    """(sender, messages) in the order received, one entry per sender's delivery."""
    items = []
    for r in _valid(obs["mission_messages"]):
        sender, kind, a, b, c, d = (float(x) for x in r)
        if kind == MISSION_TARGET:
            items.append((int(sender), TargetMessage(int(a), b, c, d)))
        else:
            items.append((int(sender), FootprintMessage(a, b, c, d)))
    return [(k, [m for _, m in g]) for k, g in groupby(items, key=lambda x: x[0])]
