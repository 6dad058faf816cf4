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


@pytest.mark.flight
def test_a_result_weighs_effort_into_its_goal_and_its_verdict(short_reference):
    """tune(..., effort_weight=W): the goal of the best and of the start gains is aggregate
    tracking error + W x effort, both flown on the training reference, and `improved` compares
    goals (with W = 0 the goal is the aggregate itself)."""
    from skysurf.tuning.episode import fly_episode
    from skysurf.tuning.runner import tune

    w = 2.0
    r = tune("roll", "dlnt", 4, 1, reference=short_reference, effort_weight=w, check_steps=False)
    start = fly_episode(short_reference, r.start_gains)
    assert r.start_train_effort == start.scores["effort"] > 0.0
    assert r.start_train_goal == pytest.approx(start.aggregate + w * start.scores["effort"])
    assert r.train_goal == pytest.approx(r.train_aggregate + w * r.train_effort)
    assert r.improved == (not r.fallback and r.train_goal < r.start_train_goal)
    assert r.summary()["effort_weight"] == w
    plain = tune("roll", "dlnt", 4, 1, reference=short_reference, check_steps=False)
    assert plain.train_goal == plain.train_aggregate and plain.effort_weight == 0.0


@pytest.mark.flight
def test_the_periodic_tuner_judges_on_the_weighted_goal(short_reference):
    """[tuning] effort_weight reaches the tuner: a horizon's before / after are goals."""
    from skysurf.autopilot.autopilot import Autopilot, Setpoints
    from skysurf.autopilot.modes import FlightMode, LateralMode
    from skysurf.fdm.glider import Glider, InitialState
    from skysurf.tuning.periodic import PeriodicTuner, PeriodicTuningConfig

    def horizon(w: float):
        glider = Glider(name="glider-1")
        glider.reset(InitialState(alt_m=700.0, tas_mps=11.0))
        ap = Autopilot(glider)
        ap.command(Setpoints(airspeed_mps=11.0, bank_rad=0.0))
        ap.engage(FlightMode.GLIDE, LateralMode.BANK)
        glider.step(glider.fdm_hz)
        cfg = PeriodicTuningConfig(
            enabled=True,
            period_s=1.0,
            channel="roll",
            budget=3,
            effort_weight=w,
            check_steps=False,
            reference=short_reference,
        )
        tuner = PeriodicTuner(cfg, name="glider-1")
        tuner.maybe_tune(1.0, ap)
        return tuner.events[0]

    plain, weighed = horizon(0.0), horizon(3.0)
    assert weighed.before > plain.before + 0.1  # the start gains' effort, priced in
    assert weighed.accepted == (weighed.after < weighed.before)


def test_the_scenario_key_reaches_the_tuner_and_a_bad_one_is_one_line(tmp_path):
    from skysurf.config.loader import parse_scenario
    from skysurf.sim.build import _tuner

    base = {"name": "t", "tuning": {"enabled": True, "effort_weight": 0.5}}
    assert _tuner(parse_scenario(base, "t.toml"), "glider-1").config.effort_weight == 0.5
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "t"\n[tuning]\nenabled = true\neffort_weight = -1.0\n')
    proc = run_cli("run", str(bad), "--out", str(tmp_path / "out"))
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "bad.toml" in lines[0] and "effort_weight" in lines[0]
    assert not (tmp_path / "out").exists()
