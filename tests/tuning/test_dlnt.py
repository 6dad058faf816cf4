"""DLnT: deterministic for a seed, learns and screens, stays within the budget."""

from __future__ import annotations

from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from skysurf.tuning.dlnt import DLnT, DLnTConfig
from skysurf.tuning.reference import OBJECTIVES
from skysurf.tuning.runner import tune

SMALL = DLnTConfig(n_initial=6, buffer_size=8, l_t=4, d_t=4, network=True)  # the paper's


@pytest.fixture(scope="module")
def twice():
    from tests.tuning.conftest import SHORT

    def run(seed):
        return tune(
            "roll",
            "dlnt",
            22,
            seed,
            reference=SHORT,
            dlnt=SMALL,
            constrained=False,
            check_steps=False,
        )

    return run(4), run(4), run(5)


def test_same_seed_same_history(twice):
    a, b, c = twice
    pd.testing.assert_frame_equal(a.to_pandas(), b.to_pandas())
    assert a.best_gains == b.best_gains and a.info == b.info
    assert not a.to_pandas()[["u0", "u1", "u2"]].equals(c.to_pandas()[["u0", "u1", "u2"]])


def test_phases_budget_and_screening_log(twice):
    a, _, _ = twice
    hist = a.to_pandas()
    assert len(hist) == 22
    # 6 initial actions, then frames of 4 local-search and 4 screened evaluations
    assert list(hist["phase"]) == ["init"] * 6 + (["local"] * 4 + ["screened"] * 4) * 2
    assert hist.loc[0, "ap/roll-kp"] == pytest.approx(a.start_gains["ap/roll-kp"])
    info = a.info
    assert info["learning_phases"] == 2
    assert info["proposed"] >= info["screened_flown"] == 8
    # each screened slot flies one child: the tries before it were rejected, and the child
    # itself was too when no try got under reject_p
    assert info["proposed"] - info["screened_flown"] <= info["rejected"] <= info["proposed"]
    assert info["rejected_share"] == pytest.approx(info["rejected"] / info["proposed"])
    # unconstrained and unchecked: the result is the best episode flown, and not the start
    assert a.best_eval == int(hist["aggregate"].idxmin()) and a.best_eval > 0
    assert a.train_aggregate == pytest.approx(hist["aggregate"].min())
    assert a.train_aggregate < a.start_train_aggregate == pytest.approx(hist["aggregate"].iloc[0])


class _Bowl:
    """A tuning problem without a flight: a quadratic bowl over three unit-cube gains, with
    the problem's budget and its evaluate() signature (what DLnT calls)."""

    def __init__(self, budget: int):
        self.space = SimpleNamespace(dim=3, start_unit=np.full(3, 0.5))
        self.budget, self.flown = budget, []

    @property
    def remaining(self) -> int:
        return self.budget - len(self.flown)

    def evaluate(self, u, phase=""):
        u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0)
        self.flown.append(phase)
        err = (u - np.array([0.8, 0.3, 0.6])) ** 2
        return np.array([*err, err.sum(), err[0] + err[1], err[2] + 0.1, 0.01]), 0.0


@pytest.mark.parametrize(("p", "tries_per_slot", "rejected_per_slot"), [(0.0, 1, 0), (1.0, 8, 8)])
def test_the_screen_tries_again_until_a_child_passes(
    monkeypatch, p, tries_per_slot, rejected_per_slot
):
    """A classifier that passes every child: one proposal per screened slot, none rejected;
    one that rejects every child: max_tries proposals per slot, all rejected, and the slot
    still flies (the most promising of them)."""
    assert len(OBJECTIVES) == 7
    monkeypatch.setattr(DLnT, "p_dominated", lambda self, clf, child, idx: p)
    problem = _Bowl(22)
    log = DLnT(problem, 3, SMALL).run()
    assert problem.flown == ["init"] * 6 + (["local"] * 4 + ["screened"] * 4) * 2
    assert log.screened_flown == 8
    assert log.proposed == 8 * tries_per_slot and log.rejected == 8 * rejected_per_slot


def test_the_screen_flies_the_child_least_likely_dominated(monkeypatch):
    """Of the tries of one slot, the child flown is the one the classifier gave the lowest
    probability of being dominated."""
    seen, flown = [], []
    draws = iter(np.random.default_rng(1).uniform(0.6, 1.0, 1000))

    def p_dominated(self, clf, child, idx):
        seen.append((next(draws), child.copy()))
        return seen[-1][0]

    def fly(self, parent, child, phase, idx=None):
        if phase == "screened":
            flown.append(child.copy())
            best = min(seen[-SMALL.max_tries :], key=lambda t: t[0])[1]
            assert np.array_equal(child, best)
        self._evaluate(child, phase)

    monkeypatch.setattr(DLnT, "p_dominated", p_dominated)
    monkeypatch.setattr(DLnT, "_fly", fly)
    DLnT(_Bowl(22), 3, SMALL).run()
    assert len(flown) == 8 and len(seen) == 8 * SMALL.max_tries


def test_same_seed_same_result_with_the_step_bound_constraint():
    """The configuration the benchmark uses (step bounds checked, constrained dominance)."""
    from tests.tuning.conftest import SHORT

    def run():
        return tune("roll", "dlnt", 10, 7, reference=SHORT, dlnt=SMALL)

    a, b = run(), run()
    pd.testing.assert_frame_equal(a.to_pandas(), b.to_pandas())
    assert a.best_gains == b.best_gains and a.info == b.info


def test_without_the_network_no_classifier_is_trained(monkeypatch):
    """network=False: no learning phase, no screening; every slot flies its first proposal."""

    def no_learning(self):
        raise AssertionError("learned without a network")

    monkeypatch.setattr(DLnT, "learn", no_learning)
    problem = _Bowl(22)
    log = DLnT(problem, 3, replace(SMALL, network=False)).run()
    assert problem.flown == ["init"] * 6 + ["local"] * 16
    assert log.proposed == log.rejected == log.learning_phases == 0
    assert log.pred_phase == []


def test_training_on_the_history_uses_every_action_flown():
    d = DLnT(_Bowl(30), 3, replace(SMALL, train_on="history"))
    d.run()
    pairs, labels = d.training_set()
    n = len(d.x)
    assert n == 30 and len(pairs) == len(labels) == n * (n - 1)
    buffer_pairs, _ = DLnT.training_set(_replace_config(d, train_on="buffer"))
    assert len(buffer_pairs) == SMALL.buffer_size * (SMALL.buffer_size - 1)


def _replace_config(d, **changes):
    d.config = replace(d.config, **changes)
    return d


def test_ranking_flies_the_child_of_the_highest_predicted_dominance(monkeypatch):
    """screen="rank": max_tries proposals per slot, the one the network ranks highest flown."""
    seen, flown = [], []
    draws = iter(np.random.default_rng(2).uniform(-1.0, 1.0, 1000))

    def predicted(self, clf, child, idx):
        seen.append((next(draws), child.copy()))
        return seen[-1][0]

    def fly(self, parent, child, phase, idx=None):
        if phase == "screened":
            flown.append(child.copy())
            best = max(seen[-SMALL.max_tries :], key=lambda t: t[0])[1]
            assert np.array_equal(child, best)
        self._evaluate(child, phase)

    monkeypatch.setattr(DLnT, "predicted_dominance", predicted)
    monkeypatch.setattr(DLnT, "_fly", fly)
    log = DLnT(_Bowl(22), 3, replace(SMALL, screen="rank")).run()
    assert len(flown) == 8 and len(seen) == 8 * SMALL.max_tries
    assert log.proposed == 8 * SMALL.max_tries and log.rejected == 8 * (SMALL.max_tries - 1)


def test_predictions_are_logged_without_changing_the_run():
    """Every child flown once a network exists has its prediction and its truth logged; the
    log draws nothing, so the flown actions are those of a run that does not log."""
    d = DLnT(_Bowl(22), 3, SMALL)
    log = d.run()
    # the local children of the second frame and the screened ones of both
    assert log.pred_phase == ["screened"] * 4 + ["local"] * 4 + ["screened"] * 4
    assert len(log.pred_p_dominated) == len(log.true_dominated) == len(log.true_elite) == 12
    assert all(0.0 <= p <= 1.0 for p in log.pred_p_dominated)
    assert all(-1.0 <= r <= 1.0 for r in log.pred_rank)

    quiet = DLnT(_Bowl(22), 3, SMALL)
    quiet._record_prediction = lambda *args: None
    quiet.run()
    assert np.array_equal(np.asarray(d.x), np.asarray(quiet.x))


def test_the_effort_weight_enters_the_scalar_reward():
    problem = _Bowl(22)
    problem.effort_weight = 2.0
    d = DLnT(problem, 3, SMALL)
    f = np.arange(7.0)
    assert d.reward(f)[0] == pytest.approx(sum(range(6)) + 2.0 * 6.0)
    with pytest.raises(ValueError, match="effort weight"):
        DLnT(problem, 3, replace(SMALL, scalar="relative_mean"))


def test_the_network_is_off_by_default():
    """docs/results.md: with and without it, DLnT was indistinguishable at equal budgets."""
    assert DLnTConfig().network is False
    problem = _Bowl(22)
    log = DLnT(problem, 3, replace(SMALL, network=DLnTConfig().network)).run()
    assert problem.flown == ["init"] * 6 + ["local"] * 16 and log.learning_phases == 0
