"""Candidate trajectories flown forward with pure pursuit under the turn-rate limit."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from skysurf.planning.hwh.config import HwHConfig
from skysurf.planning.hwh.graph import Graph


@dataclass
class Candidates:
    """Candidate trajectories flown forward: (N, S+1, 2) positions and their bookkeeping."""

    xy: NDArray[np.float64]
    psi: NDArray[np.float64]  # (N, S+1) headings
    speed: NDArray[np.float64]
    arrived_at: NDArray[np.int64]  # first step index at the destination (S+1: never)
    remaining_m: NDArray[np.float64]  # geometric length left after the last step
    target: NDArray[np.float64]  # (N, 2) the sub-destination held at the end of the first hop
    kind: list[str]


def fly_candidates(
    cfg: HwHConfig,
    pos: NDArray[np.float64],
    heading: float,
    g: Graph,
    first: NDArray[np.int64],
    speeds: NDArray[np.float64],
    n_steps: int,
    arrive_m: float,
    holds: Sequence[tuple[float, float]] = (),
) -> Candidates:
    """Fly candidates forward with pure pursuit under the turn-rate limit (vectorised)."""
    if not holds and len(first) == 1 and len(speeds) == 1:
        return fly_one(cfg, pos, heading, g, int(first[0]), float(speeds[0]), n_steps, arrive_m)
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
            [xy0 + cfg.v_cruise_mps * h * np.array([math.sin(p), math.cos(p)]) for p, h in holds]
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
    return Candidates(out, psis, v, arrived_at, remaining, target_after_hop, kind)


def fly_one(
    cfg: HwHConfig,
    pos: NDArray[np.float64],
    heading: float,
    g: Graph,
    node: int,
    v: float,
    n_steps: int,
    arrive_m: float,
) -> Candidates:
    """:meth:`_fly` for one candidate without evasion, in scalar arithmetic (the hot path)."""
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
    return Candidates(
        np.array([xs, ys]).T[None],
        np.array([ps]),
        np.array([v]),
        np.array([arrived_at], dtype=np.int64),
        np.array([remaining]),
        np.array([target_after_hop], dtype=float),
        ["leg"],
    )
