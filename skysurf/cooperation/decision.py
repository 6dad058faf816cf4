"""Decision-making policy (the paper's Sec. 4.2), as skysurf reads it.

A decision matrix has one row per action (available or predicted: continue, go to a mapped
lift, explore a cell, take over a sub-area, start the motor, ...) and one column per criterion
(expected altitude gain, flight time, targets expected, battery cost, risk, ...). Each column is
multiplied by (-1)^Lambda so that every column is a *cost* (lower is better): a benefit column
(higher is better) is negated, a cost column is kept.

The neutral reference point N_F is the status quo, the scores of the action now being executed
(for the global manager, of the current joint assignment), or an explicit reference row.

From the cost matrix DM (rows i = actions, columns j = 1..N_r criteria) and the reference N:

- Xi_1_i = sum_j max(0, DM_ij - N_j): the loss against the reference. Losses count, gains do
  not (prospect theory's loss aversion).
- Xi_2_i = number of columns in which action i is worse than the reference, provided it is
  better in none (a pure loss); 0 if it is better than the reference in at least one column.
- Xi_3_i = sum_j |DM_ij - min_k DM_kj|: the distance to the ideal point of the actions
  (regret).
- Xi_4_i, Xi_5_i: the paper's Eq. DM4 and DM5 as printed, on the row's score profile, i.e. the
  points P_j = (j, DM_ij), j = 1..N_r (criterion index on the abscissa, cost on the ordinate):

  * Xi_4_i = sum_{j=1..N_r} sqrt((j - jh)^2 + (DM_ij - DM_i,jh)^2), jh = (j mod N_r) + 1.
    Because of the "mod N_r", the last term joins P_N_r back to P_1, so this is the length of
    the *closed* polyline P_1 -> P_2 -> ... -> P_N_r -> P_1 (the perimeter of the polygon of
    Xi_5). Its abscissa part is the constant 2 (N_r - 1); what varies between actions is how
    much the costs jump from one criterion to the next (and between the last and the first).
  * Xi_5_i = 1/2 |sum_{j=0..N_r-1} (jh * DM_i,jt - DM_i,jh * jt)|, jh = (j mod N_r) + 1,
    jt = (j mod N_r) + 2: the shoelace formula of the polygon P_1 ... P_N_r. As printed, jt
    reaches N_r + 1 for the last term, which is no column; it is read as wrapping to 1 (the
    shoelace's closing edge P_N_r -> P_1), for both the index and the abscissa. This is the
    area between the profile and the chord from P_1 to P_N_r, as the absolute value of the
    signed sum (parts on opposite sides of the chord cancel, as printed). N_r <= 2 gives 0.

  Both measure the unevenness of an action's outcome across criteria; both depend on the
  order of the criteria, which is the order of ``DecisionMatrix.criteria``.

Units. The formulas add costs of different criteria (metres, seconds, counts, fractions), so
``choose`` (by default, ``scale_scores=True``) first maps every cost column to [0, 1] (min-max
over the actions and, if given, the explicit reference row; a constant column becomes 0) and
computes all five Xi on those scaled costs. Otherwise the criterion with the largest units
would decide Xi_1, Xi_3 and the shape of the profile alone. The Xi functions themselves are
the bare formulas on whatever costs they receive. Xi_2 and dominance do not depend on the
scaling.

Choice (``choose``): compute Xi_1..Xi_5 for every action, normalise each Xi column to [0, 1]
over the actions, drop the actions dominated on the cost matrix, and take the smallest
(weighted) sum of the normalised Xi. Ties keep the status quo if it is among the best, else
the lowest index: the result is deterministic.

Global manager (``accept_joint``): a joint recommendation is accepted when at least varsigma
gliders do not lose local reward by it and its global reward exceeds delta_chi times its risk
penalty; otherwise each glider keeps its local choice. A glider in a critical state
(``critical``) always keeps its local choice.

Brain-side code: numpy and the standard library only; never imports ``skysurf.world``.
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

N_XI = 5
XI_NAMES = ("loss", "pure_loss", "regret", "polyline", "polygon_area")


@dataclass(frozen=True)
class Criterion:
    """A column of the decision matrix; ``benefit=True``: higher is better (negated to a cost)."""

    name: str
    benefit: bool


@dataclass(frozen=True)
class DecisionMatrix:
    """Actions x criteria scores, in each criterion's own sense (benefit or cost).

    ``reference`` is the index of the status-quo action (the action now being executed), or
    an explicit reference row N_F of ``n_criteria`` scores in the same units and sense as
    ``scores``.
    """

    actions: tuple[str, ...]
    criteria: tuple[Criterion, ...]
    scores: NDArray[np.float64]
    reference: int | NDArray[np.float64]

    def __post_init__(self) -> None:
        actions = tuple(self.actions)
        criteria = tuple(self.criteria)
        if not actions:
            raise ValueError("a decision matrix needs at least one action")
        if not criteria:
            raise ValueError("a decision matrix needs at least one criterion")
        if len(set(actions)) != len(actions):
            raise ValueError(f"action names must be unique: {actions}")
        if not all(isinstance(c, Criterion) for c in criteria):
            raise TypeError("criteria must be Criterion instances")
        scores = np.array(self.scores, dtype=float)
        if scores.shape != (len(actions), len(criteria)):
            raise ValueError(
                f"scores have shape {scores.shape}, expected "
                f"({len(actions)}, {len(criteria)}) (actions x criteria)"
            )
        if not np.all(np.isfinite(scores)):
            raise ValueError("scores must be finite")
        scores.setflags(write=False)
        reference: int | NDArray[np.float64]
        if isinstance(self.reference, bool):
            raise TypeError("reference must be an action index or a reference row, not a bool")
        if isinstance(self.reference, int | np.integer):
            reference = operator.index(self.reference)
            if not 0 <= reference < len(actions):
                raise ValueError(f"reference index {reference} outside 0..{len(actions) - 1}")
        else:
            reference = np.array(self.reference, dtype=float)
            if reference.shape != (len(criteria),):
                raise ValueError(
                    f"reference row has shape {reference.shape}, expected ({len(criteria)},)"
                )
            if not np.all(np.isfinite(reference)):
                raise ValueError("reference row must be finite")
            reference.setflags(write=False)
        object.__setattr__(self, "actions", actions)
        object.__setattr__(self, "criteria", criteria)
        object.__setattr__(self, "scores", scores)
        object.__setattr__(self, "reference", reference)

    @property
    def status_quo(self) -> int | None:
        """Index of the status-quo action, or None when the reference is an explicit row."""
        return self.reference if isinstance(self.reference, int) else None

    @property
    def signs(self) -> NDArray[np.float64]:
        """(-1)^Lambda per column: -1 for a benefit column, +1 for a cost column."""
        return np.array([-1.0 if c.benefit else 1.0 for c in self.criteria])

    @property
    def reference_scores(self) -> NDArray[np.float64]:
        """The reference row N_F in score units (the status quo's row if given by index)."""
        if isinstance(self.reference, int):
            return self.scores[self.reference].copy()
        return np.array(self.reference, dtype=float)


def to_costs(matrix: DecisionMatrix) -> NDArray[np.float64]:
    """The score matrix with every benefit column negated: DM x (-1)^Lambda (all costs)."""
    return matrix.scores * matrix.signs


def reference_costs(matrix: DecisionMatrix) -> NDArray[np.float64]:
    """The reference row N_F as costs (benefit entries negated), like ``to_costs``."""
    return matrix.reference_scores * matrix.signs


def normalise_columns(values: ArrayLike) -> NDArray[np.float64]:
    """Min-max map every column of a 2-D array to [0, 1]; a constant column becomes 0."""
    a = np.asarray(values, dtype=float)
    if a.ndim != 2:
        raise ValueError(f"expected a 2-D array, got shape {a.shape}")
    if a.shape[0] == 0:
        return a.copy()
    lo = a.min(axis=0)
    span = a.max(axis=0) - lo
    out = np.zeros_like(a)
    live = span > 0
    out[:, live] = (a[:, live] - lo[live]) / span[live]
    return out


def _check(costs: ArrayLike, reference_row: ArrayLike) -> tuple[NDArray, NDArray]:
    c = np.asarray(costs, dtype=float)
    r = np.asarray(reference_row, dtype=float)
    if c.ndim != 2:
        raise ValueError(f"costs must be 2-D (actions x criteria), got shape {c.shape}")
    if r.shape != (c.shape[1],):
        raise ValueError(f"reference row has shape {r.shape}, expected ({c.shape[1]},)")
    return c, r


def xi1_loss(costs: ArrayLike, reference_row: ArrayLike) -> NDArray[np.float64]:
    """Xi_1_i = sum_j max(0, DM_ij - N_j): the loss against the reference (gains ignored)."""
    c, r = _check(costs, reference_row)
    return np.maximum(0.0, c - r).sum(axis=1)


def xi2_pure_loss(costs: ArrayLike, reference_row: ArrayLike) -> NDArray[np.float64]:
    """Xi_2_i = number of columns worse than the reference if better in none, else 0."""
    c, r = _check(costs, reference_row)
    worse = (c > r).sum(axis=1)
    better = (c < r).any(axis=1)
    return np.where(better, 0, worse).astype(float)


def xi3_regret(costs: ArrayLike, reference_row: ArrayLike) -> NDArray[np.float64]:
    """Xi_3_i = sum_j |DM_ij - min_k DM_kj|: the L1 distance to the actions' ideal point.

    ``reference_row`` is unused (the ideal is over the actions); it is accepted so that all
    five Xi functions share one signature.
    """
    c, _ = _check(costs, reference_row)
    if c.shape[0] == 0:
        return np.zeros(0)
    return np.abs(c - c.min(axis=0)).sum(axis=1)


def xi4_polyline(costs: ArrayLike, reference_row: ArrayLike) -> NDArray[np.float64]:
    """Xi_4 as printed: the length of the closed polyline through P_j = (j, DM_ij).

    Xi_4_i = sum_{j=1..N_r} sqrt((j - jh)^2 + (DM_ij - DM_i,jh)^2), jh = (j mod N_r) + 1, so
    the segments P_1P_2, ..., P_{N_r-1}P_{N_r} and the closing segment P_{N_r}P_1 (length
    sqrt((N_r - 1)^2 + (DM_i,N_r - DM_i1)^2)). One criterion gives 0. The costs are used as
    given (``choose`` passes them scaled to [0, 1] per column, see the module docstring).
    ``reference_row`` is unused (shape metric of the row alone).
    """
    c, _ = _check(costs, reference_row)
    n = c.shape[1]
    j = np.arange(1, n + 1)
    jh = j % n + 1  # 1-based, as printed
    dx = (j - jh).astype(float)
    dy = c - c[:, jh - 1]
    return np.sqrt(dx**2 + dy**2).sum(axis=1)


def xi5_polygon_area(costs: ArrayLike, reference_row: ArrayLike) -> NDArray[np.float64]:
    """Xi_5 as printed: the shoelace area of the polygon P_1 ... P_N_r, P_j = (j, DM_ij).

    Xi_5_i = 1/2 |sum_{j=0..N_r-1} (jh * DM_i,jt - DM_i,jh * jt)|, jh = (j mod N_r) + 1 and
    jt = (j mod N_r) + 2, where the printed jt = N_r + 1 of the last term is wrapped to 1 (index
    and abscissa), which closes the polygon. For three criteria with costs (a, b, c) this is
    |a - 2b + c| / 2. Fewer than three criteria give 0. Costs used as given;
    ``reference_row`` is unused.
    """
    c, _ = _check(costs, reference_row)
    n = c.shape[1]
    jh = np.arange(n) % n + 1  # 1..N_r
    jt = jh % n + 1  # 2..N_r, then 1 (the printed N_r + 1, wrapped)
    terms = jh * c[:, jt - 1] - c[:, jh - 1] * jt
    return 0.5 * np.abs(terms.sum(axis=1))


XI_FUNCTIONS = (xi1_loss, xi2_pure_loss, xi3_regret, xi4_polyline, xi5_polygon_area)


def xi_matrix(costs: ArrayLike, reference_row: ArrayLike) -> NDArray[np.float64]:
    """DM_new: the actions x 5 matrix [Xi_1 .. Xi_5] (not normalised)."""
    c, r = _check(costs, reference_row)
    return np.column_stack([f(c, r) for f in XI_FUNCTIONS]).reshape(c.shape[0], N_XI)


def dominated_rows(costs: ArrayLike) -> NDArray[np.bool_]:
    """Mask of rows dominated by another: some row j is <= in every column and < in one.

    Equal rows do not dominate each other, so at least one row is never dominated.
    """
    c = np.asarray(costs, dtype=float)
    if c.ndim != 2:
        raise ValueError(f"costs must be 2-D, got shape {c.shape}")
    le = (c[None, :, :] <= c[:, None, :]).all(axis=2)  # le[i, j]: row j <= row i everywhere
    lt = (c[None, :, :] < c[:, None, :]).any(axis=2)  # lt[i, j]: row j < row i somewhere
    return (le & lt).any(axis=1)


@dataclass(frozen=True)
class Choice:
    """The outcome of ``choose``.

    ``xi`` holds Xi_1..Xi_5 per action (columns in that order, before normalisation),
    ``xi_normalised`` the same with each column mapped to [0, 1], ``aggregate`` the weighted
    sum of ``xi_normalised`` per action (dominated actions included, but never chosen).
    """

    index: int
    action: str
    aggregate: NDArray[np.float64]
    xi: NDArray[np.float64]
    dominated: NDArray[np.bool_]
    reason: str
    xi_normalised: NDArray[np.float64] = field(repr=False, default_factory=lambda: np.zeros(0))


def _weights(weights: ArrayLike | None) -> NDArray[np.float64]:
    if weights is None:
        return np.ones(N_XI)
    w = np.asarray(weights, dtype=float)
    if w.shape != (N_XI,):
        raise ValueError(f"weights must have {N_XI} entries (one per Xi), got shape {w.shape}")
    if not np.all(np.isfinite(w)) or np.any(w < 0) or not w.sum() > 0:
        raise ValueError(f"weights must be finite, non-negative and not all zero: {w}")
    return w


def choose(
    matrix: DecisionMatrix, weights: ArrayLike | None = None, *, scale_scores: bool = True
) -> Choice:
    """Choose an action: smallest weighted sum of normalised Xi among non-dominated actions.

    Steps: costs = DM x (-1)^Lambda; if ``scale_scores``, every cost column (with the explicit
    reference row, if any) is mapped to [0, 1] so that units do not matter; Xi_1..Xi_5 per
    action; each Xi column normalised to [0, 1] over the actions (constant -> 0); actions
    dominated on the cost matrix are dropped; the smallest ``xi_normalised @ weights`` wins
    (``weights`` default: all 1). Ties (within 1e-12 relative to the weights' sum) keep the
    status quo if it is among the best, else the lowest index.
    """
    w = _weights(weights)
    costs = to_costs(matrix)
    ref = reference_costs(matrix)
    n = costs.shape[0]
    if scale_scores:
        if matrix.status_quo is None:
            scaled = normalise_columns(np.vstack([costs, ref]))
            xi_costs, xi_ref = scaled[:n], scaled[n]
        else:
            xi_costs = normalise_columns(costs)
            xi_ref = xi_costs[matrix.status_quo]
    else:
        xi_costs, xi_ref = costs, ref
    xi = xi_matrix(xi_costs, xi_ref)
    xi_norm = normalise_columns(xi)
    aggregate = xi_norm @ w
    dominated = dominated_rows(costs)
    eligible = ~dominated
    best = aggregate[eligible].min()
    tied = eligible & (aggregate <= best + 1e-12 * w.sum())
    tied_idx = np.flatnonzero(tied)
    sq = matrix.status_quo
    index = sq if sq is not None and tied[sq] else int(tied_idx[0])
    reason = _reason(matrix, index, aggregate, dominated, tied_idx)
    for a in (aggregate, xi, xi_norm, dominated):
        a.setflags(write=False)
    return Choice(
        index=index,
        action=matrix.actions[index],
        aggregate=aggregate,
        xi=xi,
        dominated=dominated,
        reason=reason,
        xi_normalised=xi_norm,
    )


def _reason(
    matrix: DecisionMatrix,
    index: int,
    aggregate: NDArray,
    dominated: NDArray,
    tied_idx: NDArray,
) -> str:
    name = matrix.actions[index]
    n_dom = int(dominated.sum())
    tail = f"{n_dom} dominated action(s) dropped" if n_dom else "no dominated action"
    sq = matrix.status_quo
    if sq is not None and index == sq:
        head = f"status quo {name!r} kept (aggregate {aggregate[index]:.3f})"
        if len(tied_idx) > 1:
            head += f", tied with {len(tied_idx) - 1} other action(s)"
    elif sq is not None:
        why = (
            "status quo dominated"
            if dominated[sq]
            else f"status quo {matrix.actions[sq]!r} at {aggregate[sq]:.3f}"
        )
        head = f"{name!r} chosen (aggregate {aggregate[index]:.3f}; {why})"
    else:
        head = f"{name!r} chosen (aggregate {aggregate[index]:.3f} against the reference row)"
    if len(tied_idx) > 1 and not (sq is not None and index == sq):
        head += f", tie of {len(tied_idx)} broken by lowest index"
    return f"{head}; {tail}"


def strict_majority(n_connected: int) -> int:
    """varsigma default: a strict majority of the n connected gliders, n // 2 + 1."""
    n = operator.index(n_connected)
    if n < 1:
        raise ValueError(f"need at least one connected glider, got {n}")
    return n // 2 + 1


def accept_joint(
    local_before: ArrayLike,
    local_after: ArrayLike,
    global_reward: float,
    risk_penalty: float,
    *,
    varsigma: int,
    delta_chi: float,
) -> bool:
    """The global manager's acceptance of a joint recommendation X*.

    Accepted when at least ``varsigma`` gliders do not lose local reward by it
    (``local_after >= local_before``, per glider, exactly) and ``global_reward >
    delta_chi * risk_penalty`` (strictly). A ``varsigma`` larger than the number of gliders is
    never met.
    """
    before = np.asarray(local_before, dtype=float)
    after = np.asarray(local_after, dtype=float)
    if before.ndim != 1 or before.shape != after.shape:
        raise ValueError(
            f"local rewards must be 1-D and of equal length: {before.shape} vs {after.shape}"
        )
    if not (np.all(np.isfinite(before)) and np.all(np.isfinite(after))):
        raise ValueError("local rewards must be finite")
    k = operator.index(varsigma)
    if k < 0:
        raise ValueError(f"varsigma must be >= 0, got {k}")
    for label, v in (
        ("global_reward", global_reward),
        ("risk_penalty", risk_penalty),
        ("delta_chi", delta_chi),
    ):
        if not math.isfinite(v):
            raise ValueError(f"{label} must be finite, got {v}")
    not_losing = int(np.count_nonzero(after >= before))
    return not_losing >= k and global_reward > delta_chi * risk_penalty


def critical(
    alt_m: float,
    z_m: float,
    battery_frac: float,
    reserve_frac: float,
    conflict: bool,
    margin: float = 0.05,
) -> bool:
    """A glider in a critical state keeps its local choice (ignores the global manager).

    Critical when below Z (``alt_m < z_m``), when the remaining battery fraction is within
    ``margin`` of the reserve B_d (``battery_frac <= reserve_frac + margin``, which includes
    being at or below it), or when a conflict is predicted.
    """
    for label, v in (
        ("alt_m", alt_m),
        ("z_m", z_m),
        ("battery_frac", battery_frac),
        ("reserve_frac", reserve_frac),
        ("margin", margin),
    ):
        if not math.isfinite(v):
            raise ValueError(f"{label} must be finite, got {v}")
    if margin < 0:
        raise ValueError(f"margin must be >= 0, got {margin}")
    return bool(conflict) or alt_m < z_m or battery_frac <= reserve_frac + margin
