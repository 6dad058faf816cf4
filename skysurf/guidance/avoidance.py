"""The last line of "maintain safety": a short-horizon check of the heading about to be flown
against the others' predicted tracks, and a heading and airspeed that keep R_safe when it fails.

HwH plans the hops between waypoints over its horizon (H_T = 60 s); its predictions of other
gliders that are themselves manoeuvring change from one decision tick to the next. This layer
looks 30 s ahead only, flies every candidate as a turn at the turn-rate limit onto a heading
followed by a straight leg, predicts every other glider both on its current turn and straight
(it may stop turning at any moment), and keeps the previous evasion while it is still safe, so
that an evasion is flown through instead of being re-decided every second.

Vectorised over candidates x times (numpy); brain-side, no world imports.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray
from shapely import contains_xy

from skysurf.interfaces.traffic import Track


@dataclass(frozen=True)
class AvoidanceConfig:
    """Horizon, separation and the candidate set (defaults: R_safe 30 m + 20 m buffer)."""

    r_safe_m: float = 30.0
    buffer_m: float = 20.0
    horizon_s: float = 30.0
    step_s: float = 1.0
    turn_rate_rad_s: float = 0.6  # own turn-rate limit (eq_const5 at the planning bank)
    headings: int = 24  # candidate headings, evenly spaced
    speeds_mps: tuple[float, ...] = (7.5, 8.3, 11.0)
    keep_bonus_rad: float = 0.3  # the previous evasion wins ties up to this much deviation
    lag_s: float = 2.0  # the autopilot keeps the current turn this long before a new heading
    release_m: float = 15.0  # an evasion ends when the preferred heading clears by this more
    stand_on_s: float = 10.0  # a glider with right of way acts only on a conflict this close
    keep_escape_m: float = 5.0  # an escape is kept while within this of the best one's score

    @property
    def separation_m(self) -> float:
        return self.r_safe_m + self.buffer_m


class Resolution(NamedTuple):
    heading_rad: float
    airspeed_mps: float
    min_distance_m: float  # over the horizon, against every prediction
    safe: bool


def _times(cfg: AvoidanceConfig) -> NDArray[np.float64]:
    return np.arange(0.0, cfg.horizon_s + 1e-9, cfg.step_s)


def predictions(
    others: Sequence[Track], times: NDArray[np.float64], until_s: float = math.inf
) -> NDArray[np.float64]:
    """(k, n, 3) predicted positions: each other glider on its turn and, if turning, straight;
    beyond ``until_s`` at infinity (not counted)."""
    out = []
    for o in others:
        rates = (o.turn_rate_rad_s, 0.0) if abs(o.turn_rate_rad_s) > 0.02 else (0.0,)
        for w in rates:
            out.append(
                _arc(o.x_m, o.y_m, o.heading_rad, o.airspeed_mps, w, times, o.z_m, o.climb_mps)
            )
    p = np.array(out).reshape(len(out), len(times), 3)
    if until_s < times[-1]:
        p[:, times > until_s, :] = np.inf
    return p


def _arc(x, y, psi, v, w, t, z, climb) -> NDArray[np.float64]:
    if abs(w) < 1e-9:
        dx, dy = v * t * math.sin(psi), v * t * math.cos(psi)
    else:
        dx = v / w * (math.cos(psi) - np.cos(psi + w * t))
        dy = v / w * (np.sin(psi + w * t) - math.sin(psi))
    return np.stack([x + dx, y + dy, z + climb * t], axis=-1)


def own_tracks(
    own: Track, headings: NDArray[np.float64], speeds: NDArray[np.float64], cfg: AvoidanceConfig
) -> NDArray[np.float64]:
    """(m, n, 3) own positions for each (heading, speed): the current turn held for the
    autopilot's lag, then a turn at the limit onto the heading, then straight."""
    t = _times(cfg)
    lag = min(cfg.lag_s, float(t[-1]))
    if lag > 0.0:
        first = _arc(
            own.x_m,
            own.y_m,
            own.heading_rad,
            own.airspeed_mps,
            own.turn_rate_rad_s,
            t[t <= lag],
            own.z_m,
            own.climb_mps,
        )
        end = first[-1]
        after = own._replace(
            x_m=float(end[0]),
            y_m=float(end[1]),
            z_m=float(end[2]),
            heading_rad=own.heading_rad + own.turn_rate_rad_s * lag,
        )
        rest_cfg = AvoidanceConfig(
            **{**cfg.__dict__, "horizon_s": cfg.horizon_s - lag, "lag_s": 0.0}
        )
        n_first = first.shape[0]
        rest = own_tracks(after, headings, speeds, rest_cfg)[:, 1:, :]
        head = np.broadcast_to(first, (len(headings), n_first, 3))
        out = np.concatenate([head, rest], axis=1)
        return out[:, : len(t), :]
    dpsi = (headings - own.heading_rad + math.pi) % (2.0 * math.pi) - math.pi
    w = np.where(dpsi >= 0.0, cfg.turn_rate_rad_s, -cfg.turn_rate_rad_s)
    t_turn = np.abs(dpsi) / cfg.turn_rate_rad_s
    tt = np.minimum(t[None, :], t_turn[:, None])  # time spent turning
    ts = t[None, :] - tt  # time spent straight
    v = speeds[:, None]
    psi0 = own.heading_rad
    ww = w[:, None]
    safe_w = np.where(np.abs(ww) < 1e-12, 1.0, ww)
    dx_turn = v / safe_w * (math.cos(psi0) - np.cos(psi0 + ww * tt))
    dy_turn = v / safe_w * (np.sin(psi0 + ww * tt) - math.sin(psi0))
    psi1 = psi0 + ww * tt
    x = own.x_m + dx_turn + v * ts * np.sin(psi1)
    y = own.y_m + dy_turn + v * ts * np.cos(psi1)
    z = own.z_m + own.climb_mps * t[None, :] * np.ones_like(v)
    return np.stack([x, y, z], axis=-1)


def distances(tracks: NDArray[np.float64], preds: NDArray[np.float64]) -> NDArray[np.float64]:
    """(m, n) 3-D distance of each own track (m, n, 3) to its nearest prediction (k, n, 3)
    at every time of the horizon."""
    if preds.shape[0] == 0:
        return np.full(tracks.shape[:2], np.inf)
    d = tracks[:, None, :, :] - preds[None, :, :, :]
    return np.sqrt((d * d).sum(-1)).min(axis=1)


def min_distances(tracks: NDArray[np.float64], preds: NDArray[np.float64]) -> NDArray[np.float64]:
    """Minimum 3-D distance of each own track (m, n, 3) to every prediction (k, n, 3)."""
    return distances(tracks, preds).min(axis=1)


def resolve(
    own: Track,
    others: Sequence[Track],
    preferred_heading_rad: float,
    preferred_speed_mps: float,
    cfg: AvoidanceConfig,
    previous: Resolution | None = None,
    keep_out=None,
    no_go=None,
    give_way: Sequence[Track] = (),
) -> Resolution:
    """The heading and airspeed to fly now: the preferred ones if they keep the separation over
    the horizon (with ``release_m`` to spare while an evasion is under way); else the previous
    evasion while it still does; else the safe candidate closest to the preferred heading;
    else (already too close, or boxed in) the escape that opens the gap soonest
    (:func:`_escape_score`), the previous one kept within ``keep_escape_m`` of the best.

    ``others`` have right of way over this glider: it keeps clear of them over the whole
    horizon. ``give_way`` are the gliders that give way to it: as the stand-on glider of the
    rules of the air it holds its course for them, which makes it predictable to them, and
    acts only on a conflict within ``stand_on_s`` (the last moment); were both to act on the
    whole horizon, each would re-decide against the other's last move every second."""
    t = _times(cfg)
    preds = np.concatenate(
        [predictions(others, t), predictions(give_way, t, until_s=cfg.stand_on_s)]
    )
    pref = own_tracks(own, np.array([preferred_heading_rad]), np.array([preferred_speed_mps]), cfg)
    d_pref = float(min_distances(pref, preds)[0])
    # hysteresis: an evasion under way is given up only when the preferred heading clears the
    # separation with room to spare, so that it is flown through instead of being dropped and
    # taken up again second by second while the other glider evades too
    release = cfg.separation_m + (cfg.release_m if previous is not None else 0.0)
    if d_pref >= release:
        return Resolution(preferred_heading_rad, preferred_speed_mps, d_pref, True)
    hs = np.linspace(0.0, 2.0 * math.pi, cfg.headings, endpoint=False)
    hs = np.append(hs, preferred_heading_rad % (2.0 * math.pi))
    if previous is not None:
        hs = np.append(hs, previous.heading_rad % (2.0 * math.pi))
    speeds = np.array(cfg.speeds_mps)
    H, V = np.meshgrid(hs, speeds, indexing="ij")
    H, V = H.ravel(), V.ravel()
    tracks = own_tracks(own, H, V, cfg)
    dt = distances(tracks, preds)
    d = dt.min(axis=1)
    entering = np.zeros(len(H), dtype=bool)
    if no_go is not None:  # a candidate that enters a zone is no escape at all
        entering = contains_xy(no_go, tracks[..., 0], tracks[..., 1]).any(axis=1)
        d = np.where(entering, -1.0, d)
    signed = (H - preferred_heading_rad + math.pi) % (2.0 * math.pi) - math.pi
    dev = np.abs(signed)
    # a small preference for turning right: two gliders avoiding each other head-on both
    # turn right (the rule of the air) instead of mirroring each other
    cost = dev + 0.15 * (signed < 0.0) + 0.02 * np.abs(V - preferred_speed_mps)
    if keep_out is not None:  # time spent in a zone's keep-out margin costs (soft)
        cost = cost + 2.0 * contains_xy(keep_out, tracks[..., 0], tracks[..., 1]).mean(axis=1)
    if previous is not None:
        keep = np.abs((H - previous.heading_rad + math.pi) % (2.0 * math.pi) - math.pi) < 1e-9
        cost = np.where(keep, cost - cfg.keep_bonus_rad, cost)
    ok = d >= cfg.separation_m
    if previous is not None and (ok & keep).any():  # the evasion under way, while it is safe
        i = int(np.argmin(np.where(ok & keep, cost, np.inf)))
    elif ok.any():
        i = int(np.argmin(np.where(ok, cost, np.inf)))
    elif entering.all():
        i = 0
    else:
        score = np.where(entering, np.inf, _escape_score(dt, _times(cfg), cfg) + 0.5 * cost)
        i = int(np.argmin(score))
        if previous is not None:  # keep the escape under way unless another is clearly better
            kept = np.where(keep, score, np.inf)
            j = int(np.argmin(kept))
            if kept[j] <= score[i] + cfg.keep_escape_m:
                i = j
    return Resolution(float(H[i]), float(V[i]), float(d[i]), bool(ok[i]))


def _escape_score(dt: NDArray[np.float64], t: NDArray[np.float64], cfg: AvoidanceConfig):
    """Metres of shortfall when no candidate keeps the separation (lower is better): ten times
    the deepest shortfall after the autopilot's lag (the closest approach still to come;
    before the lag every candidate flies the same) plus the mean shortfall over the horizon,
    which ranks the escapes that open the gap soonest first. The closest point now is the same
    for every candidate, so a minimum that included it would rank them all equal and leave two
    gliders side by side inside R_safe on the same heading."""
    short = np.maximum(cfg.separation_m - dt[:, t > cfg.lag_s], 0.0)
    if short.shape[1] == 0:
        short = np.maximum(cfg.separation_m - dt, 0.0)
    return 10.0 * short.max(axis=1) + short.mean(axis=1)
