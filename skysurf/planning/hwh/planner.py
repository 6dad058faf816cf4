"""The HwH planner: one step of Alg. 3 (next_hop) and whole paths (plan_path)."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import ArrayLike, NDArray

from skysurf.interfaces.traffic import Track
from skysurf.planning.hwh.checks import hop_clear, separation, track_clear
from skysurf.planning.hwh.config import INFEASIBLE, HwHConfig, ZoneMap
from skysurf.planning.hwh.graph import Graph, bearing, build_graph, wrap
from skysurf.planning.hwh.paths import Hop, TimedPath, predict
from skysurf.planning.hwh.rollout import Candidates, fly_candidates


@dataclass
class _Choice:
    cand: Candidates
    i: int
    conflict: bool
    reason: str


class HwHPlanner:
    """HwH: hop-by-hop planning with visibility, predicted and recorded occupancy."""

    def __init__(self, cfg: HwHConfig, zones: ZoneMap | None) -> None:
        self.cfg = cfg
        self.zones = zones if zones is not None and len(zones) > 0 else None
        self._subsets: dict[tuple[int, ...], ZoneMap] = {}
        self._graphs: dict[tuple[tuple[int, ...], float, float], Graph] = {}
        self._keep_out = None  # zones inflated by the margin (and a metre), built on demand

    # -------------------------------------------------------------- perception

    def clear_destination(self, x_m: float, y_m: float) -> tuple[float, float]:
        """The destination itself when it lies clear of every zone's margin, else the nearest
        point that does: no hop ever heads into a zone for a goal inside it."""
        if self.zones is None:
            return x_m, y_m
        if self._keep_out is None:
            self._keep_out = self.zones.buffer(self.cfg.margin_m + 1.0)
            shapely.prepare(self._keep_out)
        if not shapely.intersects_xy(self._keep_out, x_m, y_m):
            return x_m, y_m
        edge = shapely.shortest_line(self._keep_out.boundary, shapely.Point(x_m, y_m))
        x, y = shapely.get_coordinates(edge)[0]
        return float(x), float(y)

    def visible_zones(self, x_m: float, y_m: float) -> tuple[int, ...]:
        """Indices of the zones within the visibility range (perceived whole)."""
        if self.zones is None:
            return ()
        return tuple(self.zones.within(x_m, y_m, self.cfg.visibility))

    def _graph(self, vis: tuple[int, ...], dest_xy: NDArray[np.float64]) -> Graph:
        key = (vis, round(float(dest_xy[0]), 3), round(float(dest_xy[1]), 3))
        g = self._graphs.get(key)
        if g is None:
            sub = None
            if vis:
                sub = self._subsets.get(vis)
                if sub is None:
                    assert self.zones is not None
                    sub = self.zones.subset(vis)
                    if len(self._subsets) > 64:
                        self._subsets.pop(next(iter(self._subsets)))
                    self._subsets[vis] = sub
            g = build_graph(sub, self.cfg.margin_m, dest_xy)
            if len(self._graphs) > 64:
                self._graphs.pop(next(iter(self._graphs)))
            self._graphs[key] = g
        return g

    def destination_visible(self, own_xy: ArrayLike, dest_xy: ArrayLike) -> bool:
        """True when the straight leg to the destination is clear of the perceived zones."""
        p = np.asarray(own_xy, dtype=float)[:2]
        d = np.asarray(dest_xy, dtype=float)[:2]
        vis = self.visible_zones(float(p[0]), float(p[1]))
        if not vis:
            return True
        g = self._graph(vis, d)
        assert g.zones is not None
        return bool(g.zones.segments_clear(p, d, self.cfg.margin_m)[0])

    # -------------------------------------------------------------- the step of Alg. 3

    def next_hop(
        self,
        own: Track,
        destination_xyz: ArrayLike,
        others: Sequence[Track],
        recorded: Sequence[np.ndarray] = (),
    ) -> Hop:
        """One step of Alg. 3 from ``own`` towards ``destination_xyz``."""
        dest = np.asarray(destination_xyz, dtype=float).reshape(3)
        dest[:2] = self.clear_destination(float(dest[0]), float(dest[1]))
        others = list(others)

        def hazards(times: NDArray[np.float64]) -> NDArray[np.float64]:
            if not others:
                return np.zeros((0, len(times), 3))
            return np.stack([predict(o, times) for o in others])

        rec = (
            np.concatenate([np.asarray(r, dtype=float).reshape(-1, 3) for r in recorded])
            if len(recorded)
            else np.zeros((0, 3))
        )
        pos = np.array([own.x_m, own.y_m, own.z_m])
        if np.hypot(*(dest[:2] - pos[:2])) < 1e-6:
            return Hop(tuple(dest), self.cfg.v_cruise_mps, own.heading_rad, False, "arrived")
        choice = self._decide(pos, own.heading_rad, own.climb_mps, dest, 0.0, hazards, rec)
        c, i = choice.cand, choice.i
        k = round(self.cfg.hop_s / self.cfg.step_s)
        k = min(k, c.xy.shape[1] - 1)
        tx, ty = c.target[i]
        return Hop(
            (float(tx), float(ty), float(own.z_m)),
            float(c.speed[i]),
            float(wrap(c.psi[i, k])),
            choice.conflict,
            choice.reason,
        )

    def _times(self) -> NDArray[np.float64]:
        """The prediction times over the horizon (at least one hop)."""
        cfg = self.cfg
        n_hop = round(cfg.hop_s / cfg.step_s)
        n_steps = max(n_hop, math.ceil(cfg.look_ahead_s(cfg.v_cruise_mps) / cfg.step_s))
        return np.arange(n_steps + 1) * cfg.step_s

    def may_conflict(self, own: Track, others: Sequence[Track]) -> bool:
        """Whether any of ``others``, predicted over the horizon, comes within reach of some
        own trajectory: next_hop's own gate. When it says no and no zone is in sight,
        next_hop flies the straight leg ("free"), so a caller may skip the call."""
        if not others:
            return False
        times = self._times()
        occ = np.stack([predict(o, times) for o in others])
        pos = np.array([own.x_m, own.y_m, own.z_m])
        return len(self._near(occ, pos, self.cfg.v_max_mps * times + self.cfg.separation_m)) > 0

    def _decide(
        self,
        pos: NDArray[np.float64],
        heading: float,
        climb_mps: float,
        dest: NDArray[np.float64],
        arrive_m: float,
        hazards: Callable[[NDArray[np.float64]], NDArray[np.float64]],
        recorded: NDArray[np.float64],
    ) -> _Choice:
        cfg = self.cfg
        xy = pos[:2]
        vis = self.visible_zones(float(xy[0]), float(xy[1]))
        g = self._graph(vis, dest[:2])
        if g.buffer is not None and shapely.intersects_xy(g.buffer, xy[0], xy[1]):
            return self._escape(pos, heading, g)
        legs, _ = g.first_legs(xy, cfg.first_legs)
        if len(legs) == 0:  # nothing leads on from here: head for the destination
            legs = np.array([len(g.corners)])
        n_hop = round(cfg.hop_s / cfg.step_s)
        direct = int(legs[0]) == len(g.corners)

        # Predicted and recorded occupancy that could come within reach over the horizon.
        times = self._times()
        n_steps = len(times) - 1
        occ = self._near(hazards(times), pos, cfg.v_max_mps * times + cfg.separation_m)
        if len(recorded):
            reach = cfg.v_max_mps * times[-1] + cfg.separation_m
            recorded = recorded[np.linalg.norm(recorded - pos, axis=1) <= reach]
        z = pos[2] + climb_mps * times
        cruise = np.array([cfg.v_cruise_mps])
        if occ.shape[0] == 0 and len(recorded) == 0:
            cand = fly_candidates(self.cfg, pos, heading, g, legs[:1], cruise, n_hop, arrive_m)
            if hop_clear(self.cfg, cand, g, n_hop)[0]:
                return _Choice(cand, 0, False, "free" if direct and not vis else "route")
        else:  # Alg. 3: is the best route itself free of conflict over the horizon?
            if self._route_clear_fast(pos, heading, g, int(legs[0]), z, times, occ, recorded):
                cand = fly_candidates(self.cfg, pos, heading, g, legs[:1], cruise, n_hop, arrive_m)
                if hop_clear(self.cfg, cand, g, n_hop)[0]:
                    return _Choice(cand, 0, False, "free" if direct and not vis else "route")
            cand = fly_candidates(self.cfg, pos, heading, g, legs[:1], cruise, n_steps, arrive_m)
            sep, _ = separation(self.cfg, cand, z, occ, recorded)
            if (
                sep[0] >= cfg.separation_m
                and hop_clear(self.cfg, cand, g, n_hop)[0]
                and track_clear(cand, g)[0]
            ):
                return _Choice(cand, 0, False, "free" if direct and not vis else "route")
        # The tree of candidates over the horizon.
        speeds = cfg.speeds()
        cand = self._tree(pos, heading, g, legs, speeds, n_steps, arrive_m)
        ok_zone = hop_clear(self.cfg, cand, g, n_hop) & track_clear(cand, g)
        sep_min, path1 = separation(self.cfg, cand, z, occ, recorded)
        feasible = ok_zone & (sep_min >= cfg.separation_m)
        length = cand.speed * cfg.step_s * np.minimum(cand.arrived_at, n_steps) + cand.remaining_m
        score = (
            length
            + cfg.safety_weight_m * path1
            + cfg.speed_weight_m_per_mps * np.abs(cand.speed - cfg.v_cruise_mps)
        )
        if feasible.any():
            i = int(np.argmin(np.where(feasible, score, np.inf)))
            in_conflict = not (feasible[0] and sep_min[0] >= cfg.separation_m)
            if i == 0 or not in_conflict:
                reason = "free" if direct and not vis and i == 0 else "route"
                return _Choice(cand, i, bool(in_conflict and i != 0), reason)
            return _Choice(cand, i, True, "evade")
        # Nothing is safe: keep clear of zones if possible and maximise the separation.
        worst = np.where(ok_zone, sep_min, sep_min - INFEASIBLE)
        i = int(np.argmax(worst))
        return _Choice(cand, i, True, "unresolved")

    def _route_clear_fast(
        self,
        pos: NDArray[np.float64],
        heading: float,
        g: Graph,
        node: int,
        z: NDArray[np.float64],
        times: NDArray[np.float64],
        occ: NDArray[np.float64],
        recorded: NDArray[np.float64],
    ) -> bool:
        """A cheap sufficient test that the best route is conflict-free over the horizon.

        The route's polyline is swept at cruise airspeed (no turn dynamics); the turn-rate
        limited track stays within a turn radius of it, so the test asks for that much more
        separation. When it fails, the exact candidate flight decides.
        """
        cfg = self.cfg
        chain = np.vstack([pos[:2], g.chain(node)])
        seg = np.linalg.norm(np.diff(chain, axis=0), axis=1)
        cum = np.concatenate([[0.0], np.cumsum(seg)])
        s = np.minimum(cfg.v_cruise_mps * times, cum[-1])
        xy = np.column_stack([np.interp(s, cum, chain[:, 0]), np.interp(s, cum, chain[:, 1])])
        own = np.column_stack([xy, z])
        radius = cfg.v_cruise_mps / float(cfg.turn_rate(cfg.v_cruise_mps))
        first = chain[1] - chain[0]
        misalign = abs(float(wrap(bearing(*first) - heading))) if np.any(first) else 0.0
        extra = radius * min(misalign, math.pi / 2) + cfg.v_cruise_mps * cfg.step_s
        need = cfg.separation_m + extra
        if occ.shape[0]:
            d = np.linalg.norm(occ - own[None], axis=2)
            if np.nanmin(np.where(np.isnan(d), np.inf, d)) < need:
                return False
        if len(recorded):
            d = np.linalg.norm(own[:, None] - recorded[None], axis=2)
            if d.min() < need:
                return False
        return True

    @staticmethod
    def _near(occ: NDArray[np.float64], pos: NDArray[np.float64], reach: NDArray) -> NDArray:
        """The occupants that some own trajectory could meet: within reach(t) of now's place."""
        if occ.shape[0] == 0:
            return occ
        d = np.linalg.norm(occ - pos, axis=2)
        d = np.where(np.isnan(d), np.inf, d)
        return occ[np.any(d <= reach[None], axis=1)]

    # -------------------------------------------------------------- candidates

    def _tree(
        self,
        pos: NDArray[np.float64],
        heading: float,
        g: Graph,
        legs: NDArray[np.int64],
        speeds: NDArray[np.float64],
        n_steps: int,
        arrive_m: float,
    ) -> Candidates:
        """First legs (best corners) and held evasion headings, each at every airspeed."""
        cfg = self.cfg
        first = legs[: cfg.first_legs]
        xy = pos[:2]
        best_end = g.corners[legs[0]] if legs[0] < len(g.corners) else g.dest_xy
        base = float(bearing(*(best_end - xy))) if np.any(best_end != xy) else heading
        holds = []
        for off in cfg.offsets_rad:
            for sign in (1.0, -1.0):
                for hold in cfg.holds_s:
                    holds.append((base + sign * off, hold))
        return fly_candidates(self.cfg, pos, heading, g, first, speeds, n_steps, arrive_m, holds)

    def _escape(self, pos: NDArray[np.float64], heading: float, g: Graph) -> _Choice:
        """Inside a zone's margin: fly straight away from the zone's nearest point (or, inside
        the zone itself, towards its nearest edge point) until clear."""
        from shapely.ops import nearest_points

        cfg = self.cfg
        assert g.zones is not None
        zone = g.zones.buffer(0.0)
        p = shapely.Point(pos[0], pos[1])
        q = nearest_points(zone.boundary, p)[0]
        away = np.array([pos[0] - q.x, pos[1] - q.y])
        if shapely.intersects_xy(zone, pos[0], pos[1]):
            away = -away
        if np.hypot(*away) < 1e-9:
            away = np.array([math.sin(heading), math.cos(heading)])
        psi_out = float(bearing(away[0], away[1]))
        n_hop = round(cfg.hop_s / cfg.step_s)
        none = np.zeros(0, dtype=np.int64)
        speed = np.array([cfg.v_cruise_mps])
        cand = fly_candidates(self.cfg, pos, heading, g, none, speed, n_hop, 0.0, [(psi_out, 1e9)])
        cand.target[0] = pos[:2] + (cfg.margin_m + 1.0) * away / np.hypot(*away)
        return _Choice(cand, 0, False, "escape")

    # -------------------------------------------------------------- whole paths (benchmark)

    def plan_path(
        self,
        start_xyz: ArrayLike,
        start_heading_rad: float,
        destination_xyz: ArrayLike,
        dest_radius_m: float,
        others_paths: Sequence[TimedPath] = (),
        t0_s: float = 0.0,
        max_hops: int | None = None,
    ) -> TimedPath:
        """Hop from the start until the destination region is reached, avoiding the zones and
        the timed paths of gliders planned before (prioritised planning)."""
        cfg = self.cfg
        pos = np.asarray(start_xyz, dtype=float).reshape(3).copy()
        dest = np.asarray(destination_xyz, dtype=float).reshape(3)
        heading = float(start_heading_rad)
        paths = list(others_paths)
        t = float(t0_s)
        pts = [pos.copy()]
        ts = [t]
        if max_hops is None:
            d0 = float(np.hypot(*(dest[:2] - pos[:2])))
            max_hops = int(4.0 * d0 / (cfg.v_min_mps * cfg.hop_s)) + 200
        conflicts = 0
        empty = np.zeros((0, 3))
        if np.hypot(*(dest[:2] - pos[:2])) <= dest_radius_m:
            return TimedPath(np.array(ts), np.array(pts), True, "arrived", 0)
        for _ in range(max_hops):
            t_now = t

            def hazards(times: NDArray[np.float64], t_now: float = t_now) -> NDArray[np.float64]:
                if not paths:
                    return np.zeros((0, len(times), 3))
                return np.stack([p.positions_at(t_now + times) for p in paths])

            choice = self._decide(pos, heading, 0.0, dest, dest_radius_m, hazards, empty)
            conflicts += int(choice.conflict)
            c, i = choice.cand, choice.i
            n_hop = min(round(cfg.hop_s / cfg.step_s), c.xy.shape[1] - 1)
            dt = cfg.step_s
            for k in range(1, n_hop + 1):
                a = np.array([*c.xy[i, k - 1], pos[2]])
                b = np.array([*c.xy[i, k], pos[2]])
                hit = _disc_entry(a[:2], b[:2], dest[:2], dest_radius_m)
                if hit is not None:
                    pts.append(np.array([*(a[:2] + hit * (b[:2] - a[:2])), pos[2]]))
                    ts.append(t + (k - 1 + hit) * dt)
                    return TimedPath(np.array(ts), np.array(pts), True, "arrived", conflicts)
                pts.append(b)
                ts.append(t + k * dt)
            pos = pts[-1].copy()
            heading = float(c.psi[i, n_hop])
            t = ts[-1]
        return TimedPath(np.array(ts), np.array(pts), False, "too many hops", conflicts)


def _disc_entry(
    a: NDArray[np.float64], b: NDArray[np.float64], c: NDArray[np.float64], r: float
) -> float | None:
    """Fraction along a -> b where the segment first enters the disc (c, r), or None."""
    d = b - a
    f = a - c
    if f @ f <= r * r:
        return 0.0
    qa = d @ d
    if qa <= 0.0:
        return None
    qb = 2.0 * (f @ d)
    qc = f @ f - r * r
    disc = qb * qb - 4.0 * qa * qc
    if disc < 0.0:
        return None
    s = (-qb - math.sqrt(disc)) / (2.0 * qa)
    return s if 0.0 <= s <= 1.0 else None
