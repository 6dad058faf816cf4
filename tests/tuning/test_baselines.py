"""Baselines at a tiny budget: NSGA-III (pymoo), REMO (ddmtolab, no skip) and the defaults."""

from __future__ import annotations

import numpy as np
import pytest

from skysurf.tuning.runner import tune


@pytest.mark.parametrize(("method", "budget"), [("nsga3", 30), ("remo", 34), ("default", 1)])
def test_baseline_runs_within_budget(short_reference, method, budget):
    import torch  # here, not at the top: collecting the unit tier need not load torch

    np_before = np.random.get_state()[1].copy()
    torch_before = torch.random.get_rng_state().clone()
    r = tune("roll", method, budget, 2, reference=short_reference)
    hist = r.to_pandas()
    assert len(hist) == budget  # requests past the budget are never flown
    assert r.info["requests"] >= budget
    assert set(hist["phase"]) == {method}
    assert hist["violation"].notna().all()
    assert r.steps_ok  # the selection only keeps gains that meet the step bounds
    # the result is the best episode flown within the step bounds, not the runner's fallback
    # to the start gains (best_eval -1); the searches beat the start, the defaults are it
    ok = hist[hist["steps_ok"].astype(bool) & ~hist["diverged"].astype(bool)]
    assert r.best_eval == int(ok["aggregate"].idxmin()) >= 0
    assert r.train_aggregate == pytest.approx(hist["aggregate"].iloc[r.best_eval])
    if method == "default":
        assert r.best_gains == r.start_gains
        assert r.train_aggregate == pytest.approx(r.start_train_aggregate)
    else:
        assert r.train_aggregate < r.start_train_aggregate
    # REMO's global generators are restored: our process's streams are untouched
    np.testing.assert_array_equal(np.random.get_state()[1], np_before)
    assert torch.equal(torch.random.get_rng_state(), torch_before)


def test_remo_is_seeded_from_outside(short_reference):
    """REMO draws from the global generators; seeded by us, its design repeats exactly (its
    32 initial points for 3 gains; no surrogate iteration at this budget, to stay fast)."""
    kw = {"reference": short_reference, "constrained": False, "check_steps": False}
    a, b = tune("roll", "remo", 32, 3, **kw), tune("roll", "remo", 32, 3, **kw)
    c = tune("roll", "remo", 32, 4, **kw)
    cols = ["u0", "u1", "u2"]
    np.testing.assert_array_equal(a.to_pandas()[cols], b.to_pandas()[cols])
    assert not np.array_equal(a.to_pandas()[cols], c.to_pandas()[cols])
