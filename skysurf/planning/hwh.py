"""HwH, the paper's hop-by-hop path planner (Alg. 3, Eqs. path1 and path2, eq_const5).

One call of :meth:`HwHPlanner.next_hop` is one step of Alg. 3 from the glider's current state:

1. Visibility: the no-fly zones within the visibility range (default H_L) are perceived, whole;
   the destination is "visible" when the straight leg to it is clear of them by the margin.
2. Predicted occupancy: every other glider's broadcast state is propagated over the horizon
   with constant airspeed, turn rate and climb rate (:func:`predict`: a circling glider is
   predicted on its circle). Recorded occupancy: the others' recent tracks, as static points.
3. If the destination is visible and no other glider can come within reach over the horizon,
   the glider hops straight at cruise airspeed (turn-rate limited).
4. Otherwise the search space is built: the corners of the perceived zones (inflated by the
   margin) with the shortest remaining length from each to the destination over the visibility
   graph among them (Eq. path2 beyond the horizon). The tree of candidate trajectories has as
   first level the first legs (the best few corners or the destination) and evasions (heading
   offsets held for a while) at each airspeed in [V_min, V_max], and as second level the
   geometric continuation to the destination; every candidate is flown forward over the
   horizon with the turn-rate limit of eq_const5 (pure pursuit, ``step_s`` steps). Candidates
   that enter a perceived zone's margin or come closer than R_safe (+ a buffer, 3-D, checked
   continuously between steps) to a predicted or recorded occupant are infeasible; the rest are
   scored by length (travelled + remaining, Eq. path2) plus Eq. path1's sigmoid safety term
   summed over the horizon. The best one gives the next sub-destination, heading and airspeed.

Horizons: the look-ahead lasts min(H_T, H_L / V) seconds, "a delimited space-time of length H_L
and duration H_T". Headings are true headings (0 = north, clockwise), as everywhere in skysurf;
a positive turn rate turns right. The planner is planar with respect to the zones (they are
columns); separation to other gliders is 3-D.

:meth:`HwHPlanner.plan_path` repeats hops from a start to a destination region and avoids the
timed paths of gliders planned before (prioritised planning), for the path benchmark.

Brain-side code: this module never imports ``skysurf.world``; the zones are handed in by the
caller as any object with :class:`ZoneMap`'s methods (``skysurf.world.nofly.NoFlyZones``).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple, Protocol

import numpy as np
import shapely
from numpy.typing import ArrayLike, NDArray

from skysurf.interfaces.traffic import Track
from skysurf.units import G_MPS2

__all__ = [
    "Hop",
    "HwHConfig",
    "HwHPlanner",
    "TimedPath",
    "ZoneMap",
    "predict",
]

_FAR_M = 1e12
_INFEASIBLE = 1e9


class ZoneMap(Protocol):
    """What HwH asks of the no-fly zones (``skysurf.world.nofly.NoFlyZones`` provides it)."""

    def __len__(self) -> int: ...
    def within(self, x_m: float, y_m: float, range_m: float) -> list[int]: ...
    def subset(self, indices: Sequence[int]) -> ZoneMap: ...
    def corners(self, margin_m: float) -> NDArray[np.float64]: ...
    def buffer(self, margin_m: float) -> Any: ...
    def segments_clear(self, a: ArrayLike, b: ArrayLike, margin_m: float = 0.0) -> NDArray: ...


@dataclass(frozen=True, kw_only=True)
class HwHConfig:
    """HwH's horizons, safety radius, flight limits and search parameters (SI units)."""

    v_min_mps: float
    v_max_mps: float
    v_cruise_mps: float
    turn_rate_max_rad_s: float  # eq_const5 at cruise airspeed (see from_bank)
    hop_s: float = 1.0  # Delta_t of a hop (the decision period)
    horizon_m: float = 500.0  # H_L
    horizon_s: float = 60.0  # H_T
    visibility_m: float | None = None  # perception range of the zones; None: H_L
    r_safe_m: float = 30.0  # 3-D safety radius
    rho: float = 1.0  # safety threshold of Eq. path1
    zone_margin_m: float | None = None  # clearance from zone edges; None: R_safe
    separation_buffer_m: float = 5.0  # hard separation = R_safe + this
    step_s: float = 0.5  # integration step of candidate trajectories
    n_speeds: int = 3  # airspeeds tried in [V_min, V_max] (cruise always among them)
    first_legs: int = 4  # best first corners tried as sub-destinations
    offsets_rad: tuple[float, ...] = (0.35, 0.79, 1.57)  # evasion heading offsets (each side)
    holds_s: tuple[float, ...] = (8.0, 20.0)  # how long an evasion heading is held
    safety_weight_m: float = 500.0  # metres of length one unit of Eq. path1 is worth
    speed_weight_m_per_mps: float = 1.0  # small preference for cruise airspeed

    def __post_init__(self) -> None:
        if not (0.0 < self.v_min_mps <= self.v_cruise_mps <= self.v_max_mps):
            raise ValueError("need 0 < v_min_mps <= v_cruise_mps <= v_max_mps")
        positive = ("turn_rate_max_rad_s", "hop_s", "horizon_m", "horizon_s", "step_s")
        for name in positive:
            if not getattr(self, name) > 0.0:
                raise ValueError(f"{name} must be > 0")
        if self.r_safe_m < 0.0 or self.rho <= 0.0 or self.separation_buffer_m < 0.0:
            raise ValueError("need r_safe_m >= 0, rho > 0, separation_buffer_m >= 0")
        if self.visibility_m is not None and self.visibility_m <= 0.0:
            raise ValueError("visibility_m must be > 0")
        if self.zone_margin_m is not None and self.zone_margin_m < 0.0:
            raise ValueError("zone_margin_m must be >= 0")
        if self.n_speeds < 1 or self.first_legs < 1:
            raise ValueError("n_speeds and first_legs must be >= 1")
        ratio = self.hop_s / self.step_s
        if ratio < 1.0 - 1e-9 or abs(ratio - round(ratio)) > 1e-9:
            raise ValueError("hop_s must be a whole multiple of step_s")

    @classmethod
    def from_bank(
        cls,
        *,
        bank_max_rad: float,
        v_min_mps: float,
        v_max_mps: float,
        v_cruise_mps: float,
        **kwargs: Any,
    ) -> HwHConfig:
        """Turn-rate limit from the bank limit: psi_dot = g tan(bank) / V at cruise (eq_const5)."""
        if not 0.0 < bank_max_rad < math.pi / 2:
            raise ValueError("bank_max_rad must be in (0, pi/2)")
        rate = G_MPS2 * math.tan(bank_max_rad) / v_cruise_mps
        return cls(
            v_min_mps=v_min_mps,
            v_max_mps=v_max_mps,
            v_cruise_mps=v_cruise_mps,
            turn_rate_max_rad_s=rate,
            **kwargs,
        )

    @property
    def visibility(self) -> float:
        return self.horizon_m if self.visibility_m is None else self.visibility_m

    @property
    def margin_m(self) -> float:
        return self.r_safe_m if self.zone_margin_m is None else self.zone_margin_m

    @property
    def separation_m(self) -> float:
        """Hard minimum 3-D distance to another glider."""
        return self.r_safe_m + self.separation_buffer_m

    def speeds(self) -> NDArray[np.float64]:
        """The airspeeds the tree tries: cruise first, then spread over [V_min, V_max]."""
        grid = np.linspace(self.v_min_mps, self.v_max_mps, self.n_speeds)
        rest = [v for v in grid if abs(v - self.v_cruise_mps) > 1e-9]
        return np.array([self.v_cruise_mps, *rest])

    def turn_rate(self, v_mps: ArrayLike) -> NDArray[np.float64]:
        """Turn-rate limit at an airspeed: the same bank, so the rate scales with 1/V."""
        v = np.asarray(v_mps, dtype=float)
        return self.turn_rate_max_rad_s * np.minimum(1.0, self.v_cruise_mps / v)

    def look_ahead_s(self, v_mps: float) -> float:
        return min(self.horizon_s, self.horizon_m / v_mps)


class Hop(NamedTuple):
    """HwH's answer for the next hop."""

    target_xyz: tuple[float, float, float]  # next sub-destination
    airspeed_mps: float
    heading_rad: float  # heading to fly now (turn-rate limited)
    conflict: bool  # a conflict was predicted and resolved (or could not be)
    reason: str  # free, route, evade, unresolved, escape, arrived


def predict(occ: Track, times_s: ArrayLike) -> NDArray[np.float64]:
    """Positions (n, 3) at ``times_s`` after now with constant turn rate and climb rate."""
    t = np.asarray(times_s, dtype=float)
    v, w, psi = occ.airspeed_mps, occ.turn_rate_rad_s, occ.heading_rad
    if abs(w) < 1e-9:
        dx = v * t * math.sin(psi)
        dy = v * t * math.cos(psi)
    else:
        dx = v / w * (math.cos(psi) - np.cos(psi + w * t))
        dy = v / w * (np.sin(psi + w * t) - math.sin(psi))
    return np.column_stack([occ.x_m + dx, occ.y_m + dy, occ.z_m + occ.climb_mps * t])


@dataclass(frozen=True, eq=False)
class TimedPath:
    """A planned path with the time at each point; the glider is present only in [t0, t_end]."""

    t_s: NDArray[np.float64]
    xyz_m: NDArray[np.float64]
    reached: bool = True
    reason: str = ""
    conflicts: int = 0  # hops in which a conflict was predicted

    def __post_init__(self) -> None:
        t = np.asarray(self.t_s, dtype=float)
        p = np.asarray(self.xyz_m, dtype=float).reshape(-1, 3)
        if len(t) != len(p) or len(t) == 0 or np.any(np.diff(t) < 0):
            raise ValueError("a TimedPath needs as many non-decreasing times as points")
        object.__setattr__(self, "t_s", t)
        object.__setattr__(self, "xyz_m", p)

    @classmethod
    def from_xyz(
        cls, xyz_m: ArrayLike, speed_mps: float, t0_s: float = 0.0, **kwargs: Any
    ) -> TimedPath:
        """Time a polyline flown at a constant speed."""
        p = np.asarray(xyz_m, dtype=float).reshape(-1, 3)
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])
        return cls(t0_s + s / speed_mps, p, **kwargs)

    @property
    def length_m(self) -> float:
        return float(np.sum(np.linalg.norm(np.diff(self.xyz_m, axis=0), axis=1)))

    def positions_at(self, times_s: ArrayLike) -> NDArray[np.float64]:
        """(n, 3) positions at the given times; NaN where the glider is not (yet or any more)."""
        t = np.asarray(times_s, dtype=float)
        out = np.column_stack([np.interp(t, self.t_s, self.xyz_m[:, k]) for k in range(3)])
        out[(t < self.t_s[0]) | (t > self.t_s[-1])] = np.nan
        return out


# ------------------------------------------------------------------------------------------
# The search space: corners of the perceived zones and the remaining length from each
# ------------------------------------------------------------------------------------------


@dataclass
class _Graph:
    """Visibility graph of the perceived zones' corners towards one destination."""

    zones: ZoneMap | None
    corners: NDArray[np.float64]  # (n, 2)
    h_m: NDArray[np.float64]  # (n,) shortest remaining length to the destination
    nxt: NDArray[np.int64]  # (n,) next node on that path; n = the destination
    dest_xy: NDArray[np.float64]
    buffer: Any = None  # the perceived zones grown by the margin (prepared)
    margin_m: float = 0.0
    chains: dict[int, NDArray[np.float64]] = field(default_factory=dict)

    def chain(self, node: int) -> NDArray[np.float64]:
        """The polyline (m, 2) from corner ``node`` (or the destination) to the destination."""
        n = len(self.corners)
        got = self.chains.get(node)
        if got is None:
            pts = []
            k = node
            while k != n and len(pts) <= n:
                pts.append(self.corners[k])
                k = int(self.nxt[k])
            pts.append(self.dest_xy)
            got = np.array(pts)
            self.chains[node] = got
        return got

    def first_legs(
        self, xy: NDArray[np.float64], k: int = 1
    ) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
        """The ``k`` best nodes visible from ``xy`` (n = the destination), by total length.

        The total |xy - c| + h[c] of a node is exact when the node is visible, so testing the
        nodes in the order of their totals and stopping after ``k`` visible ones finds the
        best first legs without testing every corner (batches of 8 segments).
        """
        n = len(self.corners)
        if n == 0:
            return np.array([0], dtype=np.int64), np.array([np.hypot(*(self.dest_xy - xy))])
        ends = self._nodes
        total = np.hypot(ends[:, 0] - xy[0], ends[:, 1] - xy[1]) + self._h_all
        order = np.argsort(total, kind="stable")
        order = order[np.isfinite(total[order])]
        found: list[int] = []
        for lo in range(0, len(order), 8):
            chunk = order[lo : lo + 8]
            assert self.zones is not None
            clear = self.zones.segments_clear(xy, ends[chunk], self.margin_m)
            found.extend(int(c) for c in chunk[clear])
            if len(found) >= k:
                break
        nodes = np.array(found[:k], dtype=np.int64)
        return nodes, total[nodes]

    @property
    def _nodes(self) -> NDArray[np.float64]:
        got = self.__dict__.get("_nodes_cache")
        if got is None:
            got = np.vstack([self.corners, self.dest_xy[None]])
            self.__dict__["_nodes_cache"] = got
            self.__dict__["_h_cache"] = np.concatenate([self.h_m, [0.0]])
        return got

    @property
    def _h_all(self) -> NDArray[np.float64]:
        _ = self._nodes
        return self.__dict__["_h_cache"]


def _build_graph(zones: ZoneMap | None, margin_m: float, dest_xy: NDArray[np.float64]) -> _Graph:
    if zones is None or len(zones) == 0:
        empty = np.zeros(0, dtype=np.int64)
        return _Graph(None, np.zeros((0, 2)), np.zeros(0), empty, dest_xy, margin_m=margin_m)
    c = np.asarray(zones.corners(margin_m), dtype=float)
    n = len(c)
    nodes = np.vstack([c, dest_xy[None]])
    iu, ju = np.triu_indices(n + 1, k=1)
    clear = zones.segments_clear(nodes[iu], nodes[ju], margin_m)
    w = np.full((n + 1, n + 1), np.inf)
    d = np.linalg.norm(nodes[iu] - nodes[ju], axis=1)
    w[iu[clear], ju[clear]] = d[clear]
    w[ju[clear], iu[clear]] = d[clear]
    # Dijkstra from the destination (node n) over the dense graph.
    dist = np.full(n + 1, np.inf)
    prev = np.full(n + 1, -1, dtype=np.int64)
    dist[n] = 0.0
    done = np.zeros(n + 1, dtype=bool)
    for _ in range(n + 1):
        cand = np.where(done, np.inf, dist)
        u = int(np.argmin(cand))
        if not np.isfinite(cand[u]):
            break
        done[u] = True
        alt = dist[u] + w[u]
        better = alt < dist
        dist[better] = alt[better]
        prev[better] = u
    return _Graph(zones, c, dist[:n], prev[:n], dest_xy, zones.buffer(margin_m), margin_m)


def _wrap(a: NDArray[np.float64] | float) -> Any:
    return (np.asarray(a) + math.pi) % (2.0 * math.pi) - math.pi


def _bearing(dx: Any, dy: Any) -> Any:
    """True heading of a displacement (0 = north, clockwise)."""
    return np.arctan2(dx, dy)


@dataclass
class _Candidates:
    """Candidate trajectories flown forward: (N, S+1, 2) positions and their bookkeeping."""

    xy: NDArray[np.float64]
    psi: NDArray[np.float64]  # (N, S+1) headings
    speed: NDArray[np.float64]
    arrived_at: NDArray[np.int64]  # first step index at the destination (S+1: never)
    remaining_m: NDArray[np.float64]  # geometric length left after the last step
    target: NDArray[np.float64]  # (N, 2) the sub-destination held at the end of the first hop
    kind: list[str]


@dataclass
class _Choice:
    cand: _Candidates
    i: int
    conflict: bool
    reason: str


class HwHPlanner:
    """HwH: hop-by-hop planning with visibility, predicted and recorded occupancy."""

    def __init__(self, cfg: HwHConfig, zones: ZoneMap | None) -> None:
        self.cfg = cfg
        self.zones = zones if zones is not None and len(zones) > 0 else None
        self._subsets: dict[tuple[int, ...], ZoneMap] = {}
        self._graphs: dict[tuple[tuple[int, ...], float, float], _Graph] = {}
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

    def _graph(self, vis: tuple[int, ...], dest_xy: NDArray[np.float64]) -> _Graph:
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
            g = _build_graph(sub, self.cfg.margin_m, dest_xy)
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
            float(_wrap(c.psi[i, k])),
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
            cand = self._fly(pos, heading, g, legs[:1], cruise, n_hop, arrive_m)
            if self._hop_clear(cand, g, n_hop)[0]:
                return _Choice(cand, 0, False, "free" if direct and not vis else "route")
        else:  # Alg. 3: is the best route itself free of conflict over the horizon?
            if self._route_clear_fast(pos, heading, g, int(legs[0]), z, times, occ, recorded):
                cand = self._fly(pos, heading, g, legs[:1], cruise, n_hop, arrive_m)
                if self._hop_clear(cand, g, n_hop)[0]:
                    return _Choice(cand, 0, False, "free" if direct and not vis else "route")
            cand = self._fly(pos, heading, g, legs[:1], cruise, n_steps, arrive_m)
            sep, _ = self._separation(cand, z, occ, recorded)
            if (
                sep[0] >= cfg.separation_m
                and self._hop_clear(cand, g, n_hop)[0]
                and self._track_clear(cand, g)[0]
            ):
                return _Choice(cand, 0, False, "free" if direct and not vis else "route")
        # The tree of candidates over the horizon.
        speeds = cfg.speeds()
        cand = self._tree(pos, heading, g, legs, speeds, n_steps, arrive_m)
        ok_zone = self._hop_clear(cand, g, n_hop) & self._track_clear(cand, g)
        sep_min, path1 = self._separation(cand, z, occ, recorded)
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
        worst = np.where(ok_zone, sep_min, sep_min - _INFEASIBLE)
        i = int(np.argmax(worst))
        return _Choice(cand, i, True, "unresolved")

    def _route_clear_fast(
        self,
        pos: NDArray[np.float64],
        heading: float,
        g: _Graph,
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
        misalign = abs(float(_wrap(_bearing(*first) - heading))) if np.any(first) else 0.0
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
        g: _Graph,
        legs: NDArray[np.int64],
        speeds: NDArray[np.float64],
        n_steps: int,
        arrive_m: float,
    ) -> _Candidates:
        """First legs (best corners) and held evasion headings, each at every airspeed."""
        cfg = self.cfg
        first = legs[: cfg.first_legs]
        xy = pos[:2]
        best_end = g.corners[legs[0]] if legs[0] < len(g.corners) else g.dest_xy
        base = float(_bearing(*(best_end - xy))) if np.any(best_end != xy) else heading
        holds = []
        for off in cfg.offsets_rad:
            for sign in (1.0, -1.0):
                for hold in cfg.holds_s:
                    holds.append((base + sign * off, hold))
        return self._fly(pos, heading, g, first, speeds, n_steps, arrive_m, holds)

    def _fly(
        self,
        pos: NDArray[np.float64],
        heading: float,
        g: _Graph,
        first: NDArray[np.int64],
        speeds: NDArray[np.float64],
        n_steps: int,
        arrive_m: float,
        holds: Sequence[tuple[float, float]] = (),
    ) -> _Candidates:
        """Fly candidates forward with pure pursuit under the turn-rate limit (vectorised)."""
        if not holds and len(first) == 1 and len(speeds) == 1:
            return self._fly_one(
                pos, heading, g, int(first[0]), float(speeds[0]), n_steps, arrive_m
            )
        cfg = self.cfg
        dt = cfg.step_s
        xy0 = pos[:2]
        n_c = len(g.corners)
        chains: list[NDArray[np.float64]] = []
        h_tail: list[NDArray[np.float64]] = []
        hold_psi: list[float] = []
        hold_s: list[float] = []
        kinds: list[str] = []

        def tail_h(chain: NDArray[np.float64]) -> NDArray[np.float64]:
            seg = np.linalg.norm(np.diff(chain, axis=0), axis=1)
            return np.concatenate([np.cumsum(seg[::-1])[::-1], [0.0]])

        for node in first:
            ch = g.chain(int(node))
            chains.append(ch)
            h_tail.append(tail_h(ch))
            hold_psi.append(0.0)
            hold_s.append(-1.0)
            kinds.append("leg")
        if holds:
            # where each evasion ends (ignoring the turn), and the best first leg from there
            ends = np.array(
                [
                    xy0 + cfg.v_cruise_mps * h * np.array([math.sin(p), math.cos(p)])
                    for p, h in holds
                ]
            )
            for (p, h), e in zip(holds, ends, strict=True):
                nodes, _ = g.first_legs(e)
                node = int(nodes[0]) if len(nodes) else n_c
                ch = g.chain(node)
                chains.append(ch)
                h_tail.append(tail_h(ch))
                hold_psi.append(p)
                hold_s.append(h)
                kinds.append("evade")
        m = len(chains)
        n_v = len(speeds)
        lmax = max(len(c) for c in chains)
        tg = np.empty((m, lmax, 2))
        ht = np.zeros((m, lmax))
        nt = np.empty(m, dtype=np.int64)
        for k, (ch, hh) in enumerate(zip(chains, h_tail, strict=True)):
            tg[k, : len(ch)] = ch
            tg[k, len(ch) :] = ch[-1]
            ht[k, : len(ch)] = hh
            nt[k] = len(ch)
        # every chain at every speed
        tg = np.repeat(tg, n_v, axis=0)
        ht = np.repeat(ht, n_v, axis=0)
        nt = np.repeat(nt, n_v)
        hp = np.repeat(np.array(hold_psi), n_v)
        hs = np.repeat(np.array(hold_s), n_v)
        v = np.tile(speeds, m)
        kind = [k for k in kinds for _ in range(n_v)]
        big_n = m * n_v
        ar = np.arange(big_n)
        out = np.empty((big_n, n_steps + 1, 2))
        psis = np.empty((big_n, n_steps + 1))
        cur = np.repeat(xy0[None], big_n, axis=0)
        psi = np.full(big_n, heading, dtype=float)
        out[:, 0] = cur
        psis[:, 0] = psi
        ptr = np.zeros(big_n, dtype=np.int64)
        arrived = np.zeros(big_n, dtype=bool)
        arrived_at = np.full(big_n, n_steps + 1, dtype=np.int64)
        turn = cfg.turn_rate(v) * dt
        step = v * dt
        target_after_hop = np.zeros((big_n, 2))
        n_hop = round(cfg.hop_s / dt)
        last = nt - 1
        pi, two_pi = math.pi, 2.0 * math.pi
        held = hs > 0.0
        for k in range(n_steps):
            tgt = tg[ar, ptr]
            dx = tgt[:, 0] - cur[:, 0]
            dy = tgt[:, 1] - cur[:, 1]
            dist = np.hypot(dx, dy)
            for _ in range(2):  # pass sub-destinations reached within this step (short legs)
                adv = (dist <= step) & (ptr < last)
                if not adv.any():
                    break
                ptr = ptr + adv
                tgt = tg[ar, ptr]
                dx = tgt[:, 0] - cur[:, 0]
                dy = tgt[:, 1] - cur[:, 1]
                dist = np.hypot(dx, dy)
            t = k * dt
            bearing = np.arctan2(dx, dy)
            holding = held & (t < hs)
            want = np.where(holding, hp, bearing) if held.any() else bearing
            dpsi = np.clip((want - psi + pi) % two_pi - pi, -turn, turn)
            psi = psi + dpsi
            nxt = np.empty_like(cur)
            nxt[:, 0] = cur[:, 0] + step * np.sin(psi)
            nxt[:, 1] = cur[:, 1] + step * np.cos(psi)
            final = (ptr == last) & ~holding
            if arrive_m > 0.0:
                reach = final & (
                    np.hypot(nxt[:, 0] - g.dest_xy[0], nxt[:, 1] - g.dest_xy[1]) <= arrive_m
                )
            else:
                aligned = np.abs((bearing - psi + pi) % two_pi - pi) < 1.0
                snap = final & (dist <= step) & aligned
                if snap.any():
                    nxt[snap] = tgt[snap]
                reach = snap
            if arrived.any():
                nxt[arrived] = cur[arrived]
            new = reach & ~arrived
            if new.any():
                arrived_at[new] = k + 1
                arrived |= reach
            cur = nxt
            out[:, k + 1] = cur
            psis[:, k + 1] = psi
            if k + 1 == n_hop:
                target_after_hop = np.where((t + dt < hs)[:, None], cur, tg[ar, ptr])
        if n_steps < n_hop:
            target_after_hop = tg[ar, ptr]
        d = tg[ar, ptr] - cur
        remaining = np.where(arrived, 0.0, np.hypot(d[:, 0], d[:, 1]) + ht[ar, ptr])
        if arrive_m > 0.0:
            remaining = np.where(arrived, 0.0, np.maximum(remaining - arrive_m, 0.0))
        return _Candidates(out, psis, v, arrived_at, remaining, target_after_hop, kind)

    def _fly_one(
        self,
        pos: NDArray[np.float64],
        heading: float,
        g: _Graph,
        node: int,
        v: float,
        n_steps: int,
        arrive_m: float,
    ) -> _Candidates:
        """:meth:`_fly` for one candidate without evasion, in scalar arithmetic (the hot path)."""
        cfg = self.cfg
        dt = cfg.step_s
        chain = g.chain(node)
        tx, ty = chain[:, 0].tolist(), chain[:, 1].tolist()
        last = len(tx) - 1
        dx0, dy0 = float(g.dest_xy[0]), float(g.dest_xy[1])
        turn = float(cfg.turn_rate(v)) * dt
        step = v * dt
        n_hop = round(cfg.hop_s / dt)
        x, y, psi = float(pos[0]), float(pos[1]), float(heading)
        xs, ys, ps = [x], [y], [psi]
        ptr = 0
        arrived_at = n_steps + 1
        target_after_hop = (tx[0], ty[0])
        two_pi = 2.0 * math.pi
        for k in range(n_steps):
            if arrived_at <= k:
                xs.append(x)
                ys.append(y)
                ps.append(psi)
                continue
            for _ in range(2):
                if ptr < last and math.hypot(tx[ptr] - x, ty[ptr] - y) <= step:
                    ptr += 1
                else:
                    break
            ddx, ddy = tx[ptr] - x, ty[ptr] - y
            dist = math.hypot(ddx, ddy)
            want = math.atan2(ddx, ddy)
            dpsi = (want - psi + math.pi) % two_pi - math.pi
            psi += max(-turn, min(turn, dpsi))
            nx, ny = x + step * math.sin(psi), y + step * math.cos(psi)
            if ptr == last:
                if arrive_m > 0.0:
                    if math.hypot(nx - dx0, ny - dy0) <= arrive_m:
                        arrived_at = k + 1
                elif dist <= step and abs((want - psi + math.pi) % two_pi - math.pi) < 1.0:
                    nx, ny = tx[ptr], ty[ptr]
                    arrived_at = k + 1
            x, y = nx, ny
            xs.append(x)
            ys.append(y)
            ps.append(psi)
            if k + 1 == n_hop:
                target_after_hop = (tx[ptr], ty[ptr])
        if n_steps < n_hop:
            target_after_hop = (tx[ptr], ty[ptr])
        if arrived_at <= n_steps:
            remaining = 0.0
        else:
            tail = float(np.sum(np.hypot(np.diff(chain[ptr:, 0]), np.diff(chain[ptr:, 1]))))
            remaining = math.hypot(tx[ptr] - x, ty[ptr] - y) + tail
            if arrive_m > 0.0:
                remaining = max(remaining - arrive_m, 0.0)
        return _Candidates(
            np.array([xs, ys]).T[None],
            np.array([ps]),
            np.array([v]),
            np.array([arrived_at], dtype=np.int64),
            np.array([remaining]),
            np.array([target_after_hop], dtype=float),
            ["leg"],
        )

    # -------------------------------------------------------------- checks

    def _hop_clear(self, cand: _Candidates, g: _Graph, n_hop: int) -> NDArray[np.bool_]:
        """The flown first hop (every integration step) is clear of the zones' margin, exactly."""
        if g.zones is None:
            return np.ones(len(cand.speed), dtype=bool)
        k = min(n_hop, cand.xy.shape[1] - 1)
        a = cand.xy[:, :k].reshape(-1, 2)
        b = cand.xy[:, 1 : k + 1].reshape(-1, 2)
        ok = g.zones.segments_clear(a, b, self.cfg.margin_m).reshape(len(cand.speed), k)
        return ok.all(axis=1)

    def _track_clear(self, cand: _Candidates, g: _Graph) -> NDArray[np.bool_]:
        """The predicted track keeps out of the perceived zones' margin (points, step_s apart)."""
        if g.buffer is None:
            return np.ones(len(cand.speed), dtype=bool)
        p = cand.xy.reshape(-1, 2)
        inside = shapely.intersects_xy(g.buffer, p[:, 0], p[:, 1]).reshape(cand.xy.shape[:2])
        return ~inside.any(axis=1)

    def _separation(
        self,
        cand: _Candidates,
        z: NDArray[np.float64],
        occ: NDArray[np.float64],
        recorded: NDArray[np.float64],
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Minimum 3-D distance (continuous between steps) and the Eq. path1 sum per candidate."""
        cfg = self.cfg
        n, s1 = cand.xy.shape[:2]
        own = np.concatenate([cand.xy, np.broadcast_to(z[None, :, None], (n, s1, 1))], axis=2)
        steps = np.arange(s1)
        gone = steps[None, :] >= cand.arrived_at[:, None]  # after arrival the glider is done
        sep = np.full(n, _FAR_M)
        path1 = np.zeros(n)
        if occ.shape[0]:
            rel = own[:, None] - occ[None]  # (n, k, s, 3)
            r0, r1 = rel[:, :, :-1], rel[:, :, 1:]
            dr = r1 - r0
            den = np.einsum("nksi,nksi->nks", dr, dr)
            num = -np.einsum("nksi,nksi->nks", r0, dr)
            with np.errstate(invalid="ignore", divide="ignore"):
                u = np.clip(np.where(den > 0, num / den, 0.0), 0.0, 1.0)
            closest = np.linalg.norm(r0 + u[..., None] * dr, axis=3)
            mask = gone[:, None, 1:] | gone[:, None, :-1]
            closest = np.where(np.isnan(closest) | mask, _FAR_M, closest)
            sep = np.minimum(sep, closest.min(axis=(1, 2)))
            d = np.linalg.norm(rel, axis=3)
            d = np.where(np.isnan(d) | gone[:, None], _FAR_M, d)
            path1 += _sigmoid(d - cfg.rho * cfg.r_safe_m).sum(axis=(1, 2))
        if len(recorded):
            d = np.linalg.norm(own[:, :, None, :] - recorded[None, None], axis=3)  # (n, s, m)
            d = np.where(gone[:, :, None], _FAR_M, d)
            sep = np.minimum(sep, d.min(axis=(1, 2)))
            path1 += _sigmoid(d - cfg.rho * cfg.r_safe_m).sum(axis=(1, 2))
        return sep, path1

    def _escape(self, pos: NDArray[np.float64], heading: float, g: _Graph) -> _Choice:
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
        psi_out = float(_bearing(away[0], away[1]))
        n_hop = round(cfg.hop_s / cfg.step_s)
        none = np.zeros(0, dtype=np.int64)
        speed = np.array([cfg.v_cruise_mps])
        cand = self._fly(pos, heading, g, none, speed, n_hop, 0.0, [(psi_out, 1e9)])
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


def _sigmoid(x: NDArray[np.float64]) -> NDArray[np.float64]:
    """Eq. path1's term 1 / (1 + exp(d - rho R_safe)) of the distance excess x."""
    return 1.0 / (1.0 + np.exp(np.clip(x, -50.0, 50.0)))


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
