"""The detection tool's definitions on synthetic telemetry."""

from __future__ import annotations

import numpy as np
import pandas as pd

from skysurf.analysis.lift_detection import _climb, encounters, firings


def _tel(lift, state="follow_coverage", throttle=0.0):
    n = len(lift)
    states = state if isinstance(state, list) else [state] * n
    return pd.DataFrame(
        {
            "t_s": np.arange(n, dtype=float),
            "lift_true_mps": np.asarray(lift, dtype=float),
            "throttle": np.full(n, throttle),
            "state": states,
            "airborne": np.ones(n, dtype=bool),
            "alt_m": 500.0 + np.arange(n, dtype=float),
        }
    )


def test_an_encounter_is_five_seconds_of_usable_lift_with_the_motor_off():
    lift = [0.0] * 10 + [0.6] * 5 + [0.0] * 10 + [0.6] * 4 + [0.0] * 10 + [0.49] * 20
    assert encounters(_tel(lift), 1.0) == [(10.0, 14.0)]
    assert encounters(_tel(lift, throttle=0.5), 1.0) == []


def test_no_encounter_while_already_circling_in_lift():
    lift = [0.0] * 10 + [1.0] * 10
    states = ["exploit"] * 20
    assert encounters(_tel(lift, states), 1.0) == []
    states = ["follow_coverage"] * 8 + ["first_turn"] * 12  # fired on the rising edge
    assert encounters(_tel(lift, states), 1.0) == [(10.0, 19.0)]


def test_firings_are_first_turns_on_lift_met():
    ev = pd.DataFrame(
        {
            "t_s": [5.0, 9.0, 12.0],
            "glider_id": [1, 1, 2],
            "kind": ["state", "state", "state"],
            "to_state": ["first_turn", "first_turn", "first_turn"],
            "reason": ["lift met (vario above expected sink)", "mapped lift", "lift met (x)"],
        }
    )
    assert list(firings(ev, 1)) == [5.0]


def test_centring_time_and_climb():
    """Fired at t = 10 into 1 m/s, the core's 3 m/s from t = 30: the 15 s mean first reaches
    80 % of its best (2.4 of 3 m/s) with 11 samples of the core in it, at t = 40."""
    lift = [0.0] * 10 + [1.0] * 20 + [3.0] * 40 + [0.0] * 5
    states = ["follow_coverage"] * 10 + ["exploit"] * 60 + ["follow_coverage"] * 5
    centring, rate = _climb(_tel(lift, states), 10.0, 1.0)
    assert centring == 30.0
    assert rate == 1.0
