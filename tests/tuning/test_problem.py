"""The tuning problem: search space, objectives on known cases, budget, closed-loop scores."""

from __future__ import annotations

import math

import numpy as np
import pytest

from skysurf.tuning.episode import EpisodeConfig, _score, fly_episode
from skysurf.tuning.problem import OVER_BUDGET, TuningProblem, airframe_gains, violation
from skysurf.tuning.reference import OBJECTIVES, TRACKED, Reference, Segment, SegmentMode, Signal
from skysurf.tuning.space import SPAN, SearchSpace, gain_bounds


def test_space_brackets_the_start_gains():
    start = airframe_gains()
    space = SearchSpace.for_channel("all", start)
    assert space.dim == 19
    for lo, hi, g in zip(space.low, space.high, space.start, strict=True):
        assert lo <= g <= hi
        if g > 0:  # a term in use stays in use
            assert (lo, hi) == pytest.approx((g / SPAN, g * SPAN))
    assert space.gains(space.start_unit) == pytest.approx({n: start[n] for n in space.names})
    assert gain_bounds("ap/heading-ki", 0.0)[0] == 0.0
    assert SearchSpace.for_channel("roll", start).names == (
        "ap/roll-kp",
        "ap/roll-ki",
        "ap/roll-kd",
    )


def _known_case():
    """A 2 s PHI segment (20 deg step) and a 2 s PATH segment (25 m offset), 40 Hz."""
    ref = Reference(
        name="known",
        segments=(
            Segment(Signal.PHI, SegmentMode.GLIDE_BANK, 2.0, ((0.0, math.radians(20.0)),)),
            Segment(
                Signal.PATH,
                SegmentMode.GLIDE_HEADING,
                2.0,
                route=((100.0, 25.0),),
                cross_offset_m=25.0,
            ),
        ),
        settle_s=0.0,
    )
    n = 160
    seg = np.repeat([0, 1], 80).astype(float)
    data = {k: np.zeros(n) for k in ("roll", "bank_cmd", "x", "y")}
    data["seg"] = seg
    data["bank_cmd"][:80] = math.radians(20.0)
    data["roll"][:80] = math.radians(5.0)  # 15 deg short of a 20 deg step: 0.75
    data["x"][80:] = 12.5  # 12.5 m west of the reference line x = 25 m
    data["y"][80:] = np.linspace(0.0, 50.0, 80)
    for name in (
        "fcs/left-aileron-pos-norm",
        "fcs/elevator-pos-norm",
        "fcs/rudder-pos-norm",
        "fcs/throttle-applied-norm",
    ):
        data[name] = np.zeros(n)
    data["fcs/left-aileron-pos-norm"] = np.where(np.arange(n) % 2 == 0, 0.1, -0.1)
    poly = {1: np.array([[25.0, 0.0], [25.0, 100.0]])}  # a line north, 25 m east
    return ref, data, poly


def test_objectives_on_a_known_case():
    ref, data, poly = _known_case()
    scores = _score(ref, data, 160, poly, EpisodeConfig())
    assert scores["e_phi"] == pytest.approx(0.75)
    assert scores["e_path"] == pytest.approx(12.5 / 25.0)
    for k in ("e_theta", "e_psi", "e_z", "e_Va"):
        assert scores[k] == 0.0  # not in this reference
    # the aileron flips by 0.2 every sample at 40 Hz: total variation 159 * 0.2 in 4 s
    assert scores["effort"] == pytest.approx(159 * 0.2 / 4.0)


def test_unflown_samples_count_at_the_cap():
    ref, data, poly = _known_case()
    cfg = EpisodeConfig()
    scores = _score(ref, data, 40, poly, cfg)  # diverged after 1 s of the 2 s PHI segment
    assert scores["e_phi"] == pytest.approx((0.75 * 40 + cfg.error_cap * 40) / 80)
    assert scores["e_path"] == pytest.approx(cfg.error_cap)


def test_violation_measures_excess_over_the_bounds():
    ok = {
        "settling_time_s": 4.0,
        "settle_bound_s": 8.0,
        "overshoot_pct": 5.0,
        "overshoot_bound_pct": 20.0,
        "actuators_at_limit": [],
    }
    assert violation([ok]) == 0.0
    slow = dict(ok, settling_time_s=12.0)
    never = dict(ok, settling_time_s=math.nan)
    wild = dict(ok, overshoot_pct=30.0, actuators_at_limit=["fcs/elevator-pos-norm"])
    assert violation([slow]) == pytest.approx(0.5)
    assert violation([never]) == pytest.approx(1.0)
    assert violation([ok, wild]) == pytest.approx(0.5 + 1.0)


def test_closed_loop_scores_rank_a_detuned_roll_loop_worse(short_reference):
    start = airframe_gains()
    good = fly_episode(short_reference, start)
    slow = fly_episode(short_reference, dict(start, **{"ap/roll-kp": 1.0, "ap/roll-ki": 0.0}))
    assert not good.diverged and not slow.diverged
    assert set(good.scores) == set(OBJECTIVES)
    assert good.aggregate == pytest.approx(sum(good.scores[k] for k in TRACKED))
    assert slow.scores["e_phi"] > 1.5 * good.scores["e_phi"]
    again = fly_episode(short_reference, start)
    assert again.scores == good.scores  # an episode is a pure function of gains and reference


def test_budget_is_exact(short_reference):
    p = TuningProblem("roll", 2, reference=short_reference, constrained=False)
    u = p.space.start_unit
    f0, v0 = p.evaluate(u)
    p.evaluate(u)
    f2, v2 = p.evaluate(u)  # past the budget: not flown, not recorded
    assert p.n_evals == 2 and p.requests == 3
    assert np.all(f2 == OVER_BUDGET) and v2 == OVER_BUDGET
    assert v0 == 0.0 and f0.shape == (len(OBJECTIVES),)
    hist = p.history()
    assert list(hist["eval"]) == [0, 1]
