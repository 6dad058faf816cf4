"""Pareto dominance on score vectors (costs: lower is better), as DLnT's labels use it.

Labels for a pair (C_i, C_j) follow skysurf's reading of the paper: -1 if C_i dominates C_j (all <=,
some <), +1 if C_j dominates C_i, 0 otherwise (mutually non-dominated, or equal).
"""

from __future__ import annotations

import numpy as np

DOMINATES, NEITHER, DOMINATED = -1, 0, 1
LABELS = (DOMINATES, NEITHER, DOMINATED)  # class index k <-> LABELS[k]


def dominance_label(ci, cj) -> int:
    """-1 if ci dominates cj, +1 if cj dominates ci, else 0."""
    ci, cj = np.asarray(ci, dtype=float), np.asarray(cj, dtype=float)
    if np.all(ci <= cj) and np.any(ci < cj):
        return DOMINATES
    if np.all(cj <= ci) and np.any(cj < ci):
        return DOMINATED
    return NEITHER


def label_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """labels[i, j] = dominance_label(a[i], b[j]) for score matrices a (n, m) and b (k, m)."""
    a, b = np.atleast_2d(a), np.atleast_2d(b)
    le = np.all(a[:, None, :] <= b[None, :, :], axis=2)
    lt = np.any(a[:, None, :] < b[None, :, :], axis=2)
    ge = np.all(a[:, None, :] >= b[None, :, :], axis=2)
    gt = np.any(a[:, None, :] > b[None, :, :], axis=2)
    out = np.zeros(le.shape, dtype=int)
    out[le & lt] = DOMINATES
    out[ge & gt] = DOMINATED
    return out


def dominated_by_any(scores: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """Mask: row i of `scores` is dominated by at least one row of `reference`."""
    if len(reference) == 0:
        return np.zeros(len(scores), dtype=bool)
    return np.any(label_matrix(scores, reference) == DOMINATED, axis=1)


def non_dominated(scores: np.ndarray) -> np.ndarray:
    """Mask of the rows no other row dominates (the first Pareto front)."""
    scores = np.atleast_2d(scores)
    return ~dominated_by_any(scores, scores)


def front_ranks(scores: np.ndarray) -> np.ndarray:
    """Non-dominated sorting: 0 for the first front, 1 for the next, ..."""
    scores = np.atleast_2d(scores)
    n = len(scores)
    beaten_by = label_matrix(scores, scores) == DOMINATED  # [i, j]: j dominates i
    ranks = np.full(n, -1)
    remaining = np.ones(n, dtype=bool)
    r = 0
    while remaining.any():
        front = remaining & ~np.any(beaten_by[:, remaining], axis=1)
        ranks[front] = r
        remaining &= ~front
        r += 1
    return ranks


def pair_dataset(x: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every ordered pair i != j: inputs [x_i, x_j] and the label of (c_i, c_j)."""
    n = len(x)
    i, j = np.nonzero(~np.eye(n, dtype=bool))
    labels = label_matrix(c, c)[i, j]
    return np.hstack([x[i], x[j]]), labels


def constrained_label_matrix(
    a: np.ndarray, va: np.ndarray, b: np.ndarray, vb: np.ndarray
) -> np.ndarray:
    """Labels under constrained dominance (Deb): a feasible score (violation 0) dominates an
    infeasible one, the smaller violation dominates among infeasible ones, and Pareto
    dominance decides among feasible ones."""
    a, b = np.atleast_2d(a), np.atleast_2d(b)
    va, vb = np.asarray(va, dtype=float), np.asarray(vb, dtype=float)
    out = label_matrix(a, b)
    fa, fb = (va <= 0.0)[:, None], (vb <= 0.0)[None, :]
    both_bad = ~fa & ~fb
    cmp = np.sign(va[:, None] - vb[None, :]).astype(int)  # +1: a worse
    out = np.where(fa & ~fb, DOMINATES, out)
    out = np.where(~fa & fb, DOMINATED, out)
    return np.where(both_bad, cmp, out)


def constrained_pair_dataset(
    x: np.ndarray, c: np.ndarray, v: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """`pair_dataset` with constrained-dominance labels."""
    n = len(x)
    i, j = np.nonzero(~np.eye(n, dtype=bool))
    labels = constrained_label_matrix(c, v, c, v)[i, j]
    return np.hstack([x[i], x[j]]), labels
