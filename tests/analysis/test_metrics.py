"""Unit tests of skysurf.analysis.metrics on small hand-built frames with hand-computed answers."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_array_equal

from skysurf.analysis.metrics import (
    decidedly_observed,
    f1_detection,
    f2_flight_time,
    f3_energy,
    monitoring_time_s,
    targets_seen_by_several,
    unique_targets_detected,
    unique_targets_per_glider,
)
from skysurf.units import G_MPS2

# --------------------------------------------------------------------------------------------
# fixtures
# --------------------------------------------------------------------------------------------


@pytest.fixture
def targets() -> pd.DataFrame:
    # alive: 1 on [0, 10), 2 on [2, 4), 3 on [0, 100)
    # N_t: t=1 -> 2, t=2 -> 3, t=3 -> 3, t=4 -> 2, t=5 -> 2
    return pd.DataFrame({"id": [1, 2, 3], "birth_s": [0.0, 2.0, 0.0], "life_s": [10.0, 2.0, 100.0]})


@pytest.fixture
def detections() -> pd.DataFrame:
    rows = [
        (0.0, 1, 3),  # t = 0: outside t = 1..T_s, ignored
        (1.0, 1, 1),  # t_m(1) = 0 -> p = 1: 1/2
        (1.0, 1, 1),  # duplicate row: counted once
        (2.0, 1, 1),  # t_m(1) = 1 < 2 -> p = 1: 1/3
        (2.0, 2, 1),  # same second, other glider: 1/3 (t_m grows by one second only)
        (3.0, 1, 1),  # t_m(1) = 2 -> decidedly observed, p = 0
        (3.0, 2, 2),  # t_m(2) = 0: 1/3
        (4.0, 2, 2),  # target 2 dead at t = 4: ignored
        (5.0, 1, 3),  # t_m(3) = 0 (the t = 0 row does not count): 1/2
        (6.0, 1, 3),  # beyond duration_s = 5: ignored
    ]
    return pd.DataFrame(rows, columns=["t_s", "glider_id", "target_id"])


def _telemetry(glider_id, alt_m, used_wh, remaining, airborne, mass_kg=2.0) -> pd.DataFrame:
    n = len(alt_m)
    return pd.DataFrame(
        {
            "glider_id": [glider_id] * n,
            "t_s": np.arange(n, dtype=float),
            "x_m": np.zeros(n),
            "y_m": np.zeros(n),
            "alt_m": alt_m,
            "battery_remaining_frac": remaining,
            "battery_used_wh": used_wh,
            "airborne": airborne,
            "mass_kg": [mass_kg] * n,
        }
    )


# --------------------------------------------------------------------------------------------
# F1
# --------------------------------------------------------------------------------------------


def test_f1_hand_computed(detections: pd.DataFrame, targets: pd.DataFrame) -> None:
    expected = 1 / 2 + 1 / 3 + 1 / 3 + 0.0 + 1 / 3 + 1 / 2
    assert f1_detection(detections, targets, tau_t_s=2.0, duration_s=5.0) == pytest.approx(expected)


def test_f1_non_integer_tau(detections: pd.DataFrame, targets: pd.DataFrame) -> None:
    # tau = 2.5: at t = 3 target 1 has t_m = 2 < 2.5, so p = 1 and max(2, 2.5) / 2.5 = 1.
    expected = 2.0 + 1 / 3
    assert f1_detection(detections, targets, 2.5, 5.0) == pytest.approx(expected)


def test_f1_duration_and_order_independence(detections, targets) -> None:
    shuffled = detections.sample(frac=1.0, random_state=1)
    assert f1_detection(shuffled, targets, 2.0, 5.0) == pytest.approx(2.0)
    # T_s = 6: the t = 6 row of target 3 now counts (t_m = 1 < 2; N_t(6) = 2)
    assert f1_detection(detections, targets, 2.0, 6.0) == pytest.approx(2.5)
    # t = 1 only
    assert f1_detection(detections, targets, 2.0, 1.0) == pytest.approx(0.5)


def test_f1_empty_and_errors(detections, targets) -> None:
    empty = detections.iloc[0:0]
    assert f1_detection(empty, targets, 30.0, 100.0) == 0.0
    unknown = pd.concat(
        [detections, pd.DataFrame({"t_s": [2.0], "glider_id": [1], "target_id": [99]})]
    )
    with pytest.raises(ValueError, match="99"):
        f1_detection(unknown, targets, 2.0, 5.0)
    with pytest.raises(ValueError, match="tau_t_s"):
        f1_detection(detections, targets, 0.0, 5.0)
    with pytest.raises(ValueError, match="duration_s"):
        f1_detection(detections, targets, 2.0, -1.0)
    with pytest.raises(ValueError, match="target_id"):
        f1_detection(detections.drop(columns="target_id"), targets, 2.0, 5.0)
    with pytest.raises(ValueError, match="decision ticks"):
        f1_detection(detections.assign(t_s=detections["t_s"] + 0.5), targets, 2.0, 5.0)


# --------------------------------------------------------------------------------------------
# F2
# --------------------------------------------------------------------------------------------


def test_f2_hand_computed() -> None:
    g1 = _telemetry(
        1,
        alt_m=[100.0] * 5,
        used_wh=[0.0] * 5,
        remaining=[1.0, 0.5, 0.2, 0.19, 0.19],  # >= 0.2 at t = 1, 2
        airborne=[True, True, True, True, False],
    )
    g2 = _telemetry(2, [100.0] * 5, [0.0] * 5, [1.0] * 5, [True] * 5)  # t = 1..4
    tel = pd.concat([g1, g2], ignore_index=True)
    assert f2_flight_time(tel, 0.2) == pytest.approx(3.0 / 3600.0)
    assert f2_flight_time(tel, 0.2, duration_s=2.0) == pytest.approx(2.0 / 3600.0)
    # a glider on the ground from the start (only its t = 0 row) still counts in N_u
    g3 = _telemetry(3, [0.0], [0.0], [1.0], [False])
    assert f2_flight_time(pd.concat([tel, g3]), 0.2) == pytest.approx(2.0 / 3600.0)
    # the reserve is on the remaining fraction: B_d = 0 counts every airborne second
    assert f2_flight_time(tel, 0.0) == pytest.approx(3.5 / 3600.0)


def test_f2_errors() -> None:
    tel = _telemetry(1, [0.0, 1.0], [0.0, 0.0], [1.0, 1.0], [True, True])
    with pytest.raises(ValueError, match="reserve_frac"):
        f2_flight_time(tel, 1.5)
    with pytest.raises(ValueError, match="same tick"):
        f2_flight_time(pd.concat([tel, tel]), 0.2)
    with pytest.raises(ValueError, match="airborne"):
        f2_flight_time(tel.drop(columns="airborne"), 0.2)
    with pytest.raises(ValueError, match="no rows"):
        f2_flight_time(tel.iloc[0:0], 0.2)


# --------------------------------------------------------------------------------------------
# F3
# --------------------------------------------------------------------------------------------


def test_f3_hand_computed() -> None:
    g1 = _telemetry(
        1,
        alt_m=[100.0, 110.0, 110.0, 120.0, 115.0],
        used_wh=[0.0, 0.0, 0.0, 0.5, 0.5],
        remaining=[1.0, 1.0, 1.0, 0.99, 0.99],
        airborne=[True] * 5,
        mass_kg=2.0,
    )
    # t=1: climb, no battery -> m g z / 3600 at z = 110; t=2: no climb; t=3: powered climb
    # of 0.5 Wh -> -lambda * 0.5; t=4: sink
    lam = 2.0
    g1_f3 = 2.0 * G_MPS2 * 110.0 / 3600.0 - lam * 0.5
    assert f3_energy(g1, lam) == pytest.approx(g1_f3)
    g2 = _telemetry(2, [50.0] * 5, [0.0] * 5, [1.0] * 5, [True] * 5)  # level: adds nothing
    tel = pd.concat([g2, g1], ignore_index=True).sample(frac=1.0, random_state=3)
    assert f3_energy(tel, lam) == pytest.approx(g1_f3 / 2.0)
    assert f3_energy(tel, lam, duration_s=2.0) == pytest.approx(2.0 * G_MPS2 * 110.0 / 7200.0)
    assert f3_energy(tel, 0.0) == pytest.approx(2.0 * G_MPS2 * 110.0 / 7200.0)


def test_f3_battery_drop_without_climb_costs_nothing() -> None:
    g = _telemetry(1, [100.0, 99.0, 98.0], [0.0, 1.0, 2.0], [1.0, 0.98, 0.96], [True] * 3)
    assert f3_energy(g, 1.0) == 0.0


# --------------------------------------------------------------------------------------------
# target counts
# --------------------------------------------------------------------------------------------


def test_target_counts(detections: pd.DataFrame) -> None:
    assert unique_targets_detected(detections) == 3
    per = unique_targets_per_glider(detections)
    assert per.to_dict() == {1: 2, 2: 2}  # glider 1: targets 1, 3; glider 2: targets 1, 2
    assert_array_equal(targets_seen_by_several(detections), [1])
    assert_array_equal(targets_seen_by_several(detections, min_gliders=1), [1, 2, 3])
    assert_array_equal(targets_seen_by_several(detections, min_gliders=3), [])
    # union seconds: target 1 at t = 1, 2, 3; target 2 at t = 3, 4; target 3 at t = 0, 5, 6
    assert monitoring_time_s(detections).to_dict() == {1: 3, 2: 2, 3: 3}
    assert_array_equal(decidedly_observed(detections, 3.0), [1, 3])
    assert_array_equal(decidedly_observed(detections, 2.0), [1, 2, 3])
    assert_array_equal(decidedly_observed(detections, 3.5), [])
    with pytest.raises(ValueError, match="min_gliders"):
        targets_seen_by_several(detections, min_gliders=0)


# --------------------------------------------------------------------------------------------
# decision ticks faster than 1 Hz: the same flight sampled twice as often gives the same figures
# --------------------------------------------------------------------------------------------


def _halved(frame: pd.DataFrame) -> pd.DataFrame:
    """Each row at t also at t - 0.5 s (the same state held over a 1-s step, ticked at 2 Hz)."""
    early = frame.assign(t_s=frame["t_s"] - 0.5)
    out = pd.concat([early[early.t_s > 0.0], frame], ignore_index=True)
    return out.sort_values(["glider_id", "t_s"], kind="stable", ignore_index=True)


def test_sub_second_ticks_weigh_each_tick_by_its_period(detections, targets) -> None:
    det = detections[detections.t_s >= 1.0].drop_duplicates()
    twice = _halved(det)
    assert monitoring_time_s(twice, 0.5).to_dict() == monitoring_time_s(det).to_dict()
    assert_array_equal(decidedly_observed(twice, 2.0, 0.5), decidedly_observed(det, 2.0))
    # F1: a target seen from t = 0.5 s reaches tau a tick earlier than one seen from 1 s;
    # the per-tick weight keeps the units, so a lone glider seeing one undecided target
    # for tau seconds scores tau / N_t at any rate
    one = pd.DataFrame({"id": [1], "birth_s": [0.0], "life_s": [100.0]})
    seen = pd.DataFrame({"t_s": [1.0, 2.0, 3.0, 4.0], "glider_id": 1, "target_id": 1})
    f1_1hz = f1_detection(seen, one, 2.0, 10.0)
    f1_2hz = f1_detection(_halved(seen), one, 2.0, 10.0, dt_s=0.5)
    assert f1_1hz == pytest.approx(2.0) and f1_2hz == pytest.approx(2.0)
    tel = pd.concat(
        [
            _telemetry(1, [0, 10, 20, 30], [0.0, 0.0, 0.0, 1.0], [1.0, 1.0, 0.5, 0.1], True),
            _telemetry(2, [5, 4, 3, 2], [0.0, 0.0, 0.0, 0.0], [1.0, 1.0, 1.0, 1.0], True),
        ],
        ignore_index=True,
    )
    assert f2_flight_time(_halved(tel), 0.2, dt_s=0.5) == pytest.approx(f2_flight_time(tel, 0.2))
    with pytest.raises(ValueError, match=r"every 0\.5 s"):
        f2_flight_time(tel.assign(t_s=tel.t_s + 0.25), 0.2, dt_s=0.5)
    with pytest.raises(ValueError, match="same tick"):
        f2_flight_time(pd.concat([tel, tel]), 0.2, dt_s=0.5)
    with pytest.raises(ValueError, match="dt_s"):
        f3_energy(tel, 1.0, dt_s=0.0)
