"""DLnT: deterministic for a seed, learns and screens, stays within the budget."""

from __future__ import annotations

import pandas as pd
import pytest

from skysurf.tuning.dlnt import DLnTConfig
from skysurf.tuning.runner import tune

SMALL = DLnTConfig(n_initial=6, buffer_size=8, l_t=4, d_t=4)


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
    assert 0 <= info["rejected"] <= info["proposed"] - info["screened_flown"] + 8
    assert info["rejected_share"] == pytest.approx(info["rejected"] / info["proposed"])
    assert a.train_aggregate <= a.start_train_aggregate


def test_same_seed_same_result_with_the_step_bound_constraint():
    """The configuration the benchmark uses (step bounds checked, constrained dominance)."""
    from tests.tuning.conftest import SHORT

    def run():
        return tune("roll", "dlnt", 10, 7, reference=SHORT, dlnt=SMALL)

    a, b = run(), run()
    pd.testing.assert_frame_equal(a.to_pandas(), b.to_pandas())
    assert a.best_gains == b.best_gains and a.info == b.info
