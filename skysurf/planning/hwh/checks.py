"""Feasibility and safety of candidate trajectories: zones' margins and 3-D separation."""

from __future__ import annotations

import numpy as np
import shapely
from numpy.typing import NDArray

from skysurf.planning.hwh.config import FAR_M, HwHConfig
from skysurf.planning.hwh.graph import Graph
from skysurf.planning.hwh.rollout import Candidates


def hop_clear(cfg: HwHConfig, cand: Candidates, g: Graph, n_hop: int) -> NDArray[np.bool_]:
    """The flown first hop (every integration step) is clear of the zones' margin, exactly."""
    if g.zones is None:
        return np.ones(len(cand.speed), dtype=bool)
    k = min(n_hop, cand.xy.shape[1] - 1)
    a = cand.xy[:, :k].reshape(-1, 2)
    b = cand.xy[:, 1 : k + 1].reshape(-1, 2)
    ok = g.zones.segments_clear(a, b, cfg.margin_m).reshape(len(cand.speed), k)
    return ok.all(axis=1)


def track_clear(cand: Candidates, g: Graph) -> NDArray[np.bool_]:
    """The predicted track keeps out of the perceived zones' margin (points, step_s apart)."""
    if g.buffer is None:
        return np.ones(len(cand.speed), dtype=bool)
    p = cand.xy.reshape(-1, 2)
    inside = shapely.intersects_xy(g.buffer, p[:, 0], p[:, 1]).reshape(cand.xy.shape[:2])
    return ~inside.any(axis=1)


def separation(
    cfg: HwHConfig,
    cand: Candidates,
    z: NDArray[np.float64],
    occ: NDArray[np.float64],
    recorded: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Minimum 3-D distance (continuous between steps) and the Eq. path1 sum per candidate."""
    n, s1 = cand.xy.shape[:2]
    own = np.concatenate([cand.xy, np.broadcast_to(z[None, :, None], (n, s1, 1))], axis=2)
    steps = np.arange(s1)
    gone = steps[None, :] >= cand.arrived_at[:, None]  # after arrival the glider is done
    sep = np.full(n, FAR_M)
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
        closest = np.where(np.isnan(closest) | mask, FAR_M, closest)
        sep = np.minimum(sep, closest.min(axis=(1, 2)))
        d = np.linalg.norm(rel, axis=3)
        d = np.where(np.isnan(d) | gone[:, None], FAR_M, d)
        path1 += sigmoid(d - cfg.rho * cfg.r_safe_m).sum(axis=(1, 2))
    if len(recorded):
        d = np.linalg.norm(own[:, :, None, :] - recorded[None, None], axis=3)  # (n, s, m)
        d = np.where(gone[:, :, None], FAR_M, d)
        sep = np.minimum(sep, d.min(axis=(1, 2)))
        path1 += sigmoid(d - cfg.rho * cfg.r_safe_m).sum(axis=(1, 2))
    return sep, path1


def sigmoid(x: NDArray[np.float64]) -> NDArray[np.float64]:
    """Eq. path1's term 1 / (1 + exp(d - rho R_safe)) of the distance excess x."""
    return 1.0 / (1.0 + np.exp(np.clip(x, -50.0, 50.0)))
