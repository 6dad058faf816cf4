"""The effort weight: the user's price of control effort in the tuning goal."""

from __future__ import annotations

from types import SimpleNamespace

import pandas as pd
import pytest

from skysurf.tuning.results import select_best
from tests.tuning.test_cli_tune import run_cli


def _problem(effort_weight: float) -> SimpleNamespace:
    hist = pd.DataFrame(
        {
            "eval": [0, 1, 2],
            "ap/roll-kp": [1.0, 2.0, 3.0],
            "aggregate": [1.0, 0.9, 0.95],
            "effort": [0.5, 1.5, 0.6],
            "diverged": [False] * 3,
            "steps_ok": [True] * 3,
        }
    )
    return SimpleNamespace(
        history=lambda: hist,
        constrained=True,
        space=SimpleNamespace(names=["ap/roll-kp"]),
        effort_weight=effort_weight,
    )


@pytest.mark.parametrize(("w", "best"), [(0.0, 1), (0.1, 2), (1.0, 0)])
def test_the_selection_prices_effort_by_the_weight(w, best):
    """0: the least tracking error; 0.1: 0.95 + 0.06 beats 0.9 + 0.15; 1: the calmest."""
    assert select_best(_problem(w), check_steps=False).eval_index == best


@pytest.mark.parametrize("value", ["-1", "nan", "inf"])
def test_a_bad_effort_weight_is_one_line(tmp_path, value):
    proc = run_cli("tune", "--effort-weight", value, "--out", str(tmp_path / "x"))
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "--effort-weight" in lines[0] and "Traceback" not in proc.stderr
