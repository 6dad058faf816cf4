"""The honest climb figures on hand-made telemetry: expected values worked out by hand."""

import pandas as pd
import pytest

from skysurf.runfolder.climb import soaring_episodes, strong_climb_s, thermal_gain_m


def _tel(states, alts, throttle=None):
    n = len(states)
    return pd.DataFrame(
        {
            "t_s": [float(i) for i in range(n)],
            "alt_m": [float(a) for a in alts],
            "state": states,
            "throttle": throttle if throttle is not None else [0.0] * n,
        }
    )


def test_gain_counts_net_positive_episodes_only():
    # glide, a 4-tick climb 100 -> 130 (+30), glide, a 3-tick sinking circle 140 -> 120 (0)
    states = ["follow_coverage", "first_turn", "exploit", "exploit", "exploit"]
    states += ["follow_coverage", "chase_lift", "chase_lift", "chase_lift"]
    alts = [105, 100, 110, 120, 130, 135, 140, 130, 120]
    tel = _tel(states, alts)
    assert [(e.start, e.stop) for e in soaring_episodes(tel)] == [(1, 5), (6, 9)]
    assert thermal_gain_m(tel) == pytest.approx(30.0)


def test_motor_on_is_no_thermal_climb():
    tel = _tel(["exploit"] * 4, [100, 120, 140, 160], throttle=[0.0, 0.0, 1.0, 1.0])
    assert thermal_gain_m(tel) == pytest.approx(20.0)


def test_strong_climb_counts_the_windows_at_w_c_min():
    # 1 s ticks, window 3 s, w_c_min 1 m/s: climb 1.5 m/s for 6 s, then 0.2 m/s for 6 s
    alts = [0, 1.5, 3, 4.5, 6, 7.5, 9, 9.2, 9.4, 9.6, 9.8, 10.0, 10.2]
    tel = _tel(["exploit"] * len(alts), alts)
    # windows [j, j+3] with mean >= 1: j = 0..3 (j=4: (9.6-6)/3 = 1.2 ok; j=5: (9.8-7.5)/3
    # = 0.77 no); so j = 0..4, covering the intervals 0..6: 7 s
    assert strong_climb_s(tel, 1.0, 1.0, window_s=3.0) == pytest.approx(7.0)
    # nothing reaches 2 m/s; an episode shorter than the window never counts
    assert strong_climb_s(tel, 2.0, 1.0, window_s=3.0) == 0.0
    assert strong_climb_s(tel.iloc[:3], 0.1, 1.0, window_s=3.0) == 0.0


def test_strong_climb_weak_lift_circling_is_not_climbing():
    # circling 60 s at +0.3 m/s: thermal_climb_s would count all of it, strong climb none
    alts = [0.3 * i for i in range(61)]
    tel = _tel(["exploit"] * 61, alts)
    assert strong_climb_s(tel, 0.5, 1.0) == 0.0
    assert thermal_gain_m(tel) == pytest.approx(18.0)
