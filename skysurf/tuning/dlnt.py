"""DLnT, delayed learning and tuning (paper Sec. 4.4, Fig. DLnT).

1. Search space delimited around the actual gains (`SearchSpace`); `n_initial` actions: the
   actual gains and their neighbourhood (Gaussian in the unit cube).
2. Reward scores: the seven objectives (or, as an option, aggregate tracking error and
   effort) and the step-bound violation; dominance is constrained dominance (a feasible
   action beats an infeasible one, the smaller violation the larger, Pareto dominance among
   feasible ones): the paper's "feasible and favourable" actions. Classification boundary:
   the non-dominated scores flown so far, frozen between updates. An action is elite if no
   boundary score dominates it. The buffer holds the `buffer_size` best actions, elite
   first, each group ordered by its scalar reward (aggregate tracking error + penalty x
   violation; the paper's goal is to minimise the tracking errors).
3. Local search over a time frame of `l_t` evaluations: a parent from the buffer (binary
   tournament), a step of the adaptive size s_eps down the buffer's reward gradient (a
   ridge-regression fit of the reward over the buffer) plus a random walk of the same size;
   s_eps x1.5 when the child improves on its parent (dominates it or has a lower reward),
   x0.5 otherwise.
4. Delayed learning every l_t + d_t evaluations (only with `DLnTConfig.network = True`: off
   by default, since it measurably changed nothing; docs/results.md): the history split into
   two balanced subsets, elite and dominated with respect to the boundary; every ordered
   pair of them labelled -1 / 0 / +1 by (constrained) dominance; a 2x64 network trained on
   the concatenated pair of actions (cross-entropy). For the next `d_t` evaluations every
   offspring is pre-screened: it is rejected if the network gives more than `reject_p` that
   some elite buffer action dominates it; after `max_tries` proposals the most promising one
   is flown. The share of rejected offspring is logged. Then the boundary is updated.
The end criterion is the evaluation budget. numpy and torch generators come from the seed.

Options beyond the paper (DLnTConfig): the network trained on every action flown instead of
the buffer (`train_on`), offspring ranked by predicted dominance instead of screened
(`screen`), no network at all (`network`), and the problem's effort weight in the scalar
reward. The log keeps, for every child flown while a network exists, what the network
predicted and what the child turned out to be, so its predictive power can be measured
(`tools/bench_dlnt_network.py`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from skysurf.seeds import stream
from skysurf.tuning.classifier import ClassifierConfig, DominanceClassifier
from skysurf.tuning.dominance import (
    DOMINATED,
    constrained_label_matrix,
    constrained_pair_dataset,
    label_matrix,
)
from skysurf.tuning.problem import TuningProblem, weighted_goal
from skysurf.tuning.reference import OBJECTIVES, TRACKED


@dataclass(frozen=True)
class DLnTConfig:
    """DLnT's parameters (skysurf's defaults where the paper sets none)."""

    n_initial: int = 10
    buffer_size: int = 20
    l_t: int = 10  # local-search evaluations per time frame
    d_t: int = 10  # learning delay: screened evaluations before the boundary moves
    init_sd: float = 0.08  # neighbourhood of the actual gains, in unit-cube units
    step_init: float = 0.08
    step_up: float = 1.5
    step_down: float = 0.5
    step_min: float = 0.01
    step_max: float = 0.4
    walk: float = 1.0  # random-walk length relative to the step
    ridge: float = 0.05  # relative ridge of the gradient fit
    reject_p: float = 0.5
    max_tries: int = 8
    # Reward scores the dominance labels, boundary and classifier use: "objectives" (all
    # seven) or "tracking_effort" (aggregate tracking error, control effort). Measured on
    # development seeds (101, 102; training reference): 1.271 / 1.284 against 1.339 / 1.335;
    # with two scores the classifier rejected 60 % of offspring, many of them better trackers
    # at a higher effort.
    dominance_on: str = "objectives"
    # Scalar the gradient descends and the step adapts on: "aggregate" (the sum of the six
    # tracking errors, the paper's goal) or "relative_mean" (mean objective / start's).
    scalar: str = "aggregate"
    violation_penalty: float = 10.0  # scalar reward per unit of step-bound violation
    classifier: ClassifierConfig = field(default_factory=ClassifierConfig)
    # The network (delayed learning and the screen). Off by default: at equal budgets it
    # made no measurable difference (docs/results.md, "DLnT's network": held-out aggregate
    # 1.189 +- 0.028 with it, 1.204 +- 0.063 without, budget 60, 5 seeds; training 1.405
    # against 1.392), and a component that only costs time is not kept on. False: no
    # learning; the slots it would screen fly their first proposal, as local search does.
    # True: the paper's DLnT.
    network: bool = False
    # What it trains on: "buffer" (two balanced halves, buffer_size actions in all, the
    # paper's reading) or "history" (every action flown so far).
    train_on: str = "buffer"
    # How it is used: "reject" (a yes/no screen at reject_p, up to max_tries proposals) or
    # "rank" (max_tries proposals; the one of the highest predicted dominance over the elite
    # buffer actions, P(dominates) - P(dominated) averaged, is flown).
    screen: str = "reject"


@dataclass
class DLnTLog:
    """What DLnT did besides flying: screening and learning statistics, step sizes."""

    proposed: int = 0  # offspring proposed while screening
    rejected: int = 0  # of which the classifier rejected
    learning_phases: int = 0
    train_accuracy: list[float] = field(default_factory=list)
    screened_flown: int = 0
    screened_elite: int = 0  # flown screened offspring that were elite when flown
    local_flown: int = 0
    local_elite: int = 0  # the same for unscreened local-search offspring
    steps: list[float] = field(default_factory=list)
    # the neither-share (label 0) of each training set's pairs
    train_neither_share: list[float] = field(default_factory=list)
    # per child flown while a network exists: its phase, the network's P(some elite buffer
    # action dominates it) and predicted dominance, and the truth once flown (dominated by
    # an elite buffer action; elite with respect to the boundary)
    pred_phase: list[str] = field(default_factory=list)
    pred_p_dominated: list[float] = field(default_factory=list)
    pred_rank: list[float] = field(default_factory=list)
    true_dominated: list[bool] = field(default_factory=list)
    true_elite: list[bool] = field(default_factory=list)

    @property
    def rejected_share(self) -> float:
        return self.rejected / self.proposed if self.proposed else 0.0

    def to_dict(self) -> dict:
        return {
            "proposed": self.proposed,
            "rejected": self.rejected,
            "rejected_share": self.rejected_share,
            "learning_phases": self.learning_phases,
            "train_accuracy_mean": float(np.mean(self.train_accuracy))
            if self.train_accuracy
            else math.nan,
            "screened_flown": self.screened_flown,
            "screened_elite": self.screened_elite,
            "local_flown": self.local_flown,
            "local_elite": self.local_elite,
            "final_step": self.steps[-1] if self.steps else math.nan,
            "train_neither_share": list(self.train_neither_share),
            "pred_phase": list(self.pred_phase),
            "pred_p_dominated": list(self.pred_p_dominated),
            "pred_rank": list(self.pred_rank),
            "true_dominated": list(self.true_dominated),
            "true_elite": list(self.true_elite),
        }


class DLnT:
    """One DLnT run on a problem (the problem holds the budget and the history)."""

    def __init__(self, problem: TuningProblem, seed: int, config: DLnTConfig | None = None):
        if seed is None:
            raise ValueError("DLnT needs a seed (None is not a seed)")
        self.problem = problem
        self.config = config or DLnTConfig()
        self.rng = stream(seed, "tuning/dlnt")
        self.torch_seed = int(stream(seed, "tuning/dlnt/torch").integers(0, 2**62))
        self.log = DLnTLog()
        if self.config.dominance_on not in ("tracking_effort", "objectives"):
            raise ValueError(f"unknown dominance_on {self.config.dominance_on!r}")
        if self.config.scalar not in ("aggregate", "relative_mean"):
            raise ValueError(f"unknown scalar {self.config.scalar!r}")
        if self.config.train_on not in ("buffer", "history"):
            raise ValueError(f"unknown train_on {self.config.train_on!r}")
        if self.config.screen not in ("reject", "rank"):
            raise ValueError(f"unknown screen {self.config.screen!r}")
        # the problem's weight of control effort in the scalar goal (0: tracking only)
        self.effort_weight = float(getattr(problem, "effort_weight", 0.0))
        if self.effort_weight and self.config.scalar != "aggregate":
            raise ValueError("an effort weight needs scalar = 'aggregate'")
        self.clf: DominanceClassifier | None = None
        self.x: list[np.ndarray] = []
        self.f: list[np.ndarray] = []  # reward scores (see DLnTConfig.dominance_on)
        self.v: list[float] = []  # step-bound violation (0: feasible)
        self.objectives: list[np.ndarray] = []
        n_scores = 2 if self.config.dominance_on == "tracking_effort" else len(OBJECTIVES)
        self.boundary = np.zeros((0, n_scores))
        self.boundary_v = np.zeros(0)
        self.step = self.config.step_init
        self._f_ref: np.ndarray | None = None
        self._models = 0

    # ---- book-keeping --------------------------------------------------------------------
    def scores(self, objectives: np.ndarray) -> np.ndarray:
        """Reward scores of one objective vector (costs, lower is better)."""
        if self.config.dominance_on == "objectives":
            return np.asarray(objectives, dtype=float)
        n = len(TRACKED)
        return np.array([float(np.sum(objectives[:n])), float(objectives[n])])

    def _evaluate(self, u: np.ndarray, phase: str) -> tuple[np.ndarray, float]:
        obj, v = self.problem.evaluate(u, phase)
        f = self.scores(obj)
        self.x.append(np.clip(u, 0.0, 1.0))
        self.f.append(f)
        self.v.append(float(v))
        self.objectives.append(obj)
        if self._f_ref is None:
            self._f_ref = np.maximum(np.abs(obj), 1e-6)
        return f, float(v)

    def reward(self, f: np.ndarray, v=0.0) -> np.ndarray:
        """Scalar reward (lower is better) of reward-score rows `f` with violations `v`."""
        f = np.atleast_2d(f)
        if self.config.scalar == "aggregate":
            if self.config.dominance_on == "tracking_effort":
                r = f[:, 0]
                effort = f[:, 1]
            else:
                r = np.sum(f[:, : len(TRACKED)], axis=1)
                effort = f[:, len(TRACKED)]
            r = weighted_goal(r, effort, self.effort_weight)
        else:
            if self.config.dominance_on == "tracking_effort":
                n = len(TRACKED)
                ref = np.array([np.sum(self._f_ref[:n]), self._f_ref[n]])
            else:
                ref = self._f_ref
            r = np.mean(f / ref, axis=1)
        return r + self.config.violation_penalty * np.asarray(v, dtype=float)

    def _elite(self, f: np.ndarray, v) -> np.ndarray:
        """Mask: not dominated (constrained dominance) by any boundary score."""
        f = np.atleast_2d(f)
        if len(self.boundary) == 0:
            return np.ones(len(f), dtype=bool)
        lab = constrained_label_matrix(f, np.atleast_1d(v), self.boundary, self.boundary_v)
        return ~np.any(lab == DOMINATED, axis=1)

    def buffer(self) -> np.ndarray:
        """Archive indices of the buffer: elite first, each group by reward."""
        f, v = np.asarray(self.f), np.asarray(self.v)
        order = np.lexsort((self.reward(f, v), ~self._elite(f, v)))
        return order[: self.config.buffer_size]

    def update_boundary(self) -> None:
        """The non-dominated scores flown so far (constrained dominance) become the boundary."""
        f, v = np.asarray(self.f), np.asarray(self.v)
        lab = constrained_label_matrix(f, v, f, v)
        keep = ~np.any(lab == DOMINATED, axis=1)
        self.boundary, self.boundary_v = f[keep], v[keep]

    # ---- local search --------------------------------------------------------------------
    def gradient(self, idx: np.ndarray) -> np.ndarray:
        """Unit descent direction of the reward over the buffer (ridge-regression slope)."""
        x = np.asarray(self.x)[idx]
        r = self.reward(np.asarray(self.f)[idx], np.asarray(self.v)[idx])
        xc, rc = x - x.mean(axis=0), r - r.mean()
        a = xc.T @ xc
        lam = self.config.ridge * max(np.trace(a) / len(a), 1e-12)
        beta = np.linalg.solve(a + lam * np.eye(len(a)), xc.T @ rc)
        norm = float(np.linalg.norm(beta))
        return -beta / norm if norm > 0 else np.zeros_like(beta)

    def propose(self, idx: np.ndarray) -> tuple[int, np.ndarray]:
        """(parent archive index, child) by a gradient step plus a random walk."""
        cfg = self.config
        a, b = self.rng.integers(0, len(idx), size=2)
        parent = int(idx[min(a, b)])  # buffer order is best first
        d = self.problem.space.dim
        walk = self.rng.normal(size=d) * (cfg.walk * self.step / math.sqrt(d))
        child = self.x[parent] + self.step * self.gradient(idx) + walk
        return parent, np.clip(child, 0.0, 1.0)

    def _adapt(self, parent: int, f_child: np.ndarray, v_child: float) -> None:
        cfg = self.config
        f_parent, v_parent = self.f[parent], self.v[parent]
        better = self.reward(f_child, v_child)[0] < self.reward(f_parent, v_parent)[0]
        lab = constrained_label_matrix(f_child, [v_child], f_parent, [v_parent])[0, 0]
        dominates = bool(lab == -1)
        factor = cfg.step_up if (better or dominates) else cfg.step_down
        self.step = float(np.clip(self.step * factor, cfg.step_min, cfg.step_max))
        self.log.steps.append(self.step)

    # ---- delayed learning ----------------------------------------------------------------
    def training_set(self) -> tuple[np.ndarray, np.ndarray]:
        """Ordered pairs of two balanced subsets, elite and dominated w.r.t. the boundary
        (train_on "buffer"), or of every action flown (train_on "history")."""
        f, v = np.asarray(self.f), np.asarray(self.v)
        x = np.asarray(self.x)
        if self.config.train_on == "history":
            return constrained_pair_dataset(x, f, v)
        r = self.reward(f, v)
        elite = self._elite(f, v)
        half = self.config.buffer_size // 2
        good = np.flatnonzero(elite)[np.argsort(r[elite], kind="stable")]
        bad = np.flatnonzero(~elite)[np.argsort(r[~elite], kind="stable")]
        n_good = min(len(good), max(half, self.config.buffer_size - len(bad)))
        n_bad = min(len(bad), self.config.buffer_size - n_good)
        chosen = np.concatenate([good[:n_good], bad[:n_bad]])
        return constrained_pair_dataset(x[chosen], f[chosen], v[chosen])

    def learn(self) -> DominanceClassifier:
        pairs, labels = self.training_set()
        self.log.train_neither_share.append(float(np.mean(labels == 0)) if len(labels) else 0.0)
        seed = self.torch_seed + self._models
        self._models += 1
        clf = DominanceClassifier(self.problem.space.dim, seed, self.config.classifier)
        clf.fit(pairs, labels)
        self.log.learning_phases += 1
        self.log.train_accuracy.append(clf.train_accuracy)
        return clf

    def p_dominated(self, clf: DominanceClassifier, child: np.ndarray, idx: np.ndarray) -> float:
        """Predicted probability that some elite buffer action dominates `child`."""
        f, v = np.asarray(self.f)[idx], np.asarray(self.v)[idx]
        elite = idx[self._elite(f, v)]
        if len(elite) == 0:
            return 0.0
        others = np.asarray(self.x)[elite]
        pairs = np.hstack([np.tile(child, (len(others), 1)), others])
        return float(np.max(clf.predict_proba(pairs)[:, 2]))

    def predicted_dominance(
        self, clf: DominanceClassifier, child: np.ndarray, idx: np.ndarray
    ) -> float:
        """P(child dominates) - P(child is dominated), averaged over the elite buffer
        actions: the rank score (higher is better)."""
        f, v = np.asarray(self.f)[idx], np.asarray(self.v)[idx]
        elite = idx[self._elite(f, v)]
        if len(elite) == 0:
            return 0.0
        others = np.asarray(self.x)[elite]
        p = clf.predict_proba(np.hstack([np.tile(child, (len(others), 1)), others]))
        return float(np.mean(p[:, 0] - p[:, 2]))

    def _record_prediction(self, child, idx, phase, f, v) -> None:
        """What the current network predicted for a flown child, and the truth (no draws
        from the generators: the run is the same with or without it)."""
        clf = self.clf
        fi, vi = np.asarray(self.f)[idx], np.asarray(self.v)[idx]
        elite = idx[self._elite(fi, vi)]
        truth = False
        if len(elite):
            lab = constrained_label_matrix(
                f, [v], np.asarray(self.f)[elite], np.asarray(self.v)[elite]
            )
            truth = bool(np.any(lab == DOMINATED))
        self.log.pred_phase.append(phase)
        self.log.pred_p_dominated.append(self.p_dominated(clf, child, idx))
        self.log.pred_rank.append(self.predicted_dominance(clf, child, idx))
        self.log.true_dominated.append(truth)
        self.log.true_elite.append(bool(self._elite(f, v)[0]))

    # ---- the loop ------------------------------------------------------------------------
    def _fly(self, parent: int, child: np.ndarray, phase: str, idx=None) -> None:
        f, v = self._evaluate(child, phase)
        if self.clf is not None and idx is not None:
            self._record_prediction(child, idx, phase, f, v)
        elite = bool(self._elite(f, v)[0])
        if phase == "screened":
            self.log.screened_flown += 1
            self.log.screened_elite += elite
        else:
            self.log.local_flown += 1
            self.log.local_elite += elite
        self._adapt(parent, f, v)

    def run(self) -> DLnTLog:
        cfg, p = self.config, self.problem
        x0 = p.space.start_unit
        for k in range(min(cfg.n_initial, p.remaining)):
            u = x0 if k == 0 else np.clip(x0 + self.rng.normal(size=len(x0)) * cfg.init_sd, 0, 1)
            self._evaluate(u, "init")
        self.update_boundary()
        while p.remaining > 0:
            for _ in range(min(cfg.l_t, p.remaining)):
                idx = self.buffer()
                parent, child = self.propose(idx)
                self._fly(parent, child, "local", idx)
            if p.remaining <= 0:
                break
            if not cfg.network:
                for _ in range(min(cfg.d_t, p.remaining)):
                    parent, child = self.propose(self.buffer())
                    self._fly(parent, child, "local")
                self.update_boundary()
                continue
            clf = self.clf = self.learn()
            for _ in range(min(cfg.d_t, p.remaining)):
                idx = self.buffer()
                if cfg.screen == "rank":
                    parent, child = self._ranked(clf, idx)
                else:
                    parent, child = self._screened(clf, idx)
                self._fly(parent, child, "screened", idx)
            self.update_boundary()
        return self.log

    def _screened(self, clf: DominanceClassifier, idx: np.ndarray) -> tuple[int, np.ndarray]:
        """The first proposal the network does not reject, else the least likely dominated."""
        cfg = self.config
        best = None
        for _ in range(cfg.max_tries):
            parent, child = self.propose(idx)
            pd_ = self.p_dominated(clf, child, idx)
            self.log.proposed += 1
            if best is None or pd_ < best[0]:
                best = (pd_, parent, child)
            if pd_ <= cfg.reject_p:
                break
            self.log.rejected += 1
        return best[1], best[2]

    def _ranked(self, clf: DominanceClassifier, idx: np.ndarray) -> tuple[int, np.ndarray]:
        """Of max_tries proposals, the one of the highest predicted dominance."""
        tries = [self.propose(idx) for _ in range(self.config.max_tries)]
        score = [self.predicted_dominance(clf, child, idx) for _, child in tries]
        self.log.proposed += len(tries)
        self.log.rejected += len(tries) - 1
        return tries[int(np.argmax(score))]


def label_counts(f: np.ndarray) -> dict[int, int]:
    """How often each dominance label occurs among the ordered pairs of a score set."""
    lab = label_matrix(f, f)[~np.eye(len(f), dtype=bool)]
    return {int(k): int(np.sum(lab == k)) for k in (-1, 0, 1)}
