"""Unit tests of skysurf.sensors: camera footprint, total-energy vario, lift detector."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from skysurf.sensors import (
    Camera,
    CameraObservation,
    LiftDetector,
    TotalEnergyVario,
    energy_accel_mps2,
    energy_height_m,
    energy_rate_mps,
    footprint_radius_m,
)
from skysurf.units import G_MPS2
from skysurf.world.targets import Target, TargetField, TargetSpawnConfig, spawn_targets

HZ = 10.0
DT_S = 1.0 / HZ


# --------------------------------------------------------------------------------------------
# Camera
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("alt_m", "fov_deg", "expected_m"),
    [
        (100.0, 90.0, 100.0),
        (300.0, 60.0, 300.0 / math.sqrt(3.0)),
        (0.0, 60.0, 0.0),
        (-20.0, 60.0, 0.0),
        (1000.0, 120.0, 1000.0 * math.sqrt(3.0)),
    ],
)
def test_footprint_radius(alt_m: float, fov_deg: float, expected_m: float) -> None:
    assert_allclose(footprint_radius_m(alt_m, fov_deg), expected_m, rtol=1e-12, atol=1e-12)
    assert_allclose(Camera(fov_deg).radius_m(alt_m), expected_m, rtol=1e-12, atol=1e-12)


def test_footprint_radius_broadcasts_and_validates() -> None:
    assert_allclose(footprint_radius_m(np.array([-1.0, 0.0, 2.0]), 90.0), [0.0, 0.0, 2.0])
    for bad in (0.0, 180.0, -5.0, math.nan):
        with pytest.raises(ValueError, match="fov_deg"):
            footprint_radius_m(100.0, bad)
        with pytest.raises(ValueError, match="fov_deg"):
            Camera(bad)


def test_camera_sees_only_live_targets_inside_the_footprint() -> None:
    cam = Camera(fov_deg=90.0)
    r = cam.radius_m(100.0)  # 100 m up to round-off (tan 45 deg)
    field = TargetField(
        [
            Target(1, r, 0.0, 0.0, 100.0),  # on the edge: inside
            Target(2, 0.0, 100.01, 0.0, 100.0),  # just outside
            Target(3, 10.0, 10.0, 50.0, 100.0),  # inside but not born yet at t = 20
            Target(4, -30.0, 40.0, 0.0, 10.0),  # inside but dead at t = 20
            Target(5, -60.0, -60.0, 0.0, 100.0),  # inside
        ]
    )
    obs = cam.observe(field, 0.0, 0.0, 100.0, 20.0)
    assert obs == CameraObservation(20.0, r, (1, 5), ((r, 0.0), (-60.0, -60.0)))
    assert not obs.empty
    assert cam.observe(field, 0.0, 0.0, 100.0, 60.0).target_ids == (1, 5, 3)  # birth order
    on_ground = cam.observe(field, r, 0.0, -1.0, 20.0)
    assert on_ground.radius_m == 0.0 and on_ground.target_ids == (1,)  # directly below
    assert cam.observe(field, 5000.0, 0.0, 100.0, 20.0).empty
    with pytest.raises(dataclasses.FrozenInstanceError):
        obs.radius_m = 3.0  # type: ignore[misc]


def test_camera_matches_brute_force_on_the_paper_field() -> None:
    field = TargetField(spawn_targets(TargetSpawnConfig(), 3600.0, np.random.default_rng(3)))
    cam = Camera(60.0)
    rng = np.random.default_rng(4)
    for t_s in range(0, 3600, 7):
        x, y = rng.uniform(0.0, 6000.0, 2)
        alt = rng.uniform(150.0, 1000.0)
        obs = cam.observe(field, float(x), float(y), float(alt), float(t_s))
        r = alt * math.tan(math.radians(30.0))
        assert obs.radius_m == pytest.approx(r)
        expect = [
            tg
            for tg in field.targets
            if tg.is_alive(t_s) and math.hypot(tg.x_m - x, tg.y_m - y) <= r
        ]
        assert obs.target_ids == tuple(tg.id for tg in expect)
        assert obs.positions == tuple((tg.x_m, tg.y_m) for tg in expect)


# --------------------------------------------------------------------------------------------
# Energy formulas
# --------------------------------------------------------------------------------------------


def test_energy_formulas() -> None:
    assert energy_height_m(10.0, 100.0) == pytest.approx(100.0 + 100.0 / (2 * G_MPS2))
    assert energy_rate_mps(15.0, 0.5, -0.7) == pytest.approx(15.0 * 0.5 / G_MPS2 - 0.7)
    assert energy_accel_mps2(15.0, 0.5, 0.1, 0.2) == pytest.approx((0.25 + 1.5) / G_MPS2 + 0.2)


# --------------------------------------------------------------------------------------------
# Vario
# --------------------------------------------------------------------------------------------


def _fly(vario: TotalEnergyVario, duration_s: float, tas, alt):
    out = []
    for k in range(round(duration_s * HZ) + 1):
        t = k * DT_S
        out.append(vario.update(t, tas(t), alt(t)))
    return out


def test_vario_steady_climb_reads_two() -> None:
    readings = _fly(TotalEnergyVario(HZ, tau_s=1.0), 20.0, lambda t: 14.0, lambda t: 2.0 * t)
    assert readings[0].e_dot_mps == 0.0  # first sample: nothing to differentiate yet
    assert_allclose([r.e_dot_mps for r in readings[1:]], 2.0, rtol=1e-9)
    assert_allclose(readings[-1].e_ddot_mps2, 0.0, atol=1e-9)
    assert readings[-1].energy_m == pytest.approx(40.0 + 14.0**2 / (2 * G_MPS2))


def test_vario_speed_change_at_constant_altitude() -> None:
    # V^2 = V0^2 + 2 c t, so V dV/dt = c exactly: e_dot must read c / g.
    c = 3.0
    readings = _fly(
        TotalEnergyVario(HZ, tau_s=1.0),
        20.0,
        lambda t: math.sqrt(100.0 + 2 * c * t),
        lambda t: 500.0,
    )
    assert_allclose(readings[-1].e_dot_mps, c / G_MPS2, rtol=1e-9)
    # A linear speed change V = V0 + a t: e_dot = V a / g, read with the filter's delay.
    a = 0.5
    vario = TotalEnergyVario(HZ, tau_s=0.8)
    readings = _fly(vario, 30.0, lambda t: 10.0 + a * t, lambda t: 500.0)
    t_end = readings[-1].t_s
    assert_allclose(
        readings[-1].e_dot_mps, (10.0 + a * (t_end - vario.lag_s)) * a / G_MPS2, rtol=1e-9
    )
    assert_allclose(readings[-1].e_ddot_mps2, a * a / G_MPS2, rtol=1e-9)


def test_vario_speed_for_height_trade_reads_zero() -> None:
    # A zoom climb at constant total energy: the TE vario does not show it.
    e0 = 500.0 + 15.0**2 / (2 * G_MPS2)

    def alt(t):
        return 500.0 + 5.0 * math.sin(0.5 * t)

    def tas(t):
        return math.sqrt(2 * G_MPS2 * (e0 - alt(t)))

    readings = _fly(TotalEnergyVario(HZ), 20.0, tas, alt)
    assert max(abs(r.e_dot_mps) for r in readings) < 1e-9


def test_vario_e_ddot_of_a_ramp() -> None:
    # dE/dt = 0.3 t (z = 0.15 t^2): e_ddot -> 0.3 and e_dot lags the ramp by lag_s.
    vario = TotalEnergyVario(HZ, tau_s=1.5)
    readings = _fly(vario, 40.0, lambda t: 12.0, lambda t: 0.15 * t * t)
    assert_allclose(readings[-1].e_ddot_mps2, 0.3, rtol=1e-6)
    assert_allclose(readings[-1].e_dot_mps, 0.3 * (40.0 - vario.lag_s), rtol=1e-6)
    assert vario.lag_s == pytest.approx(1.5, abs=0.01)


def test_vario_is_deterministic_and_resets() -> None:
    def run(v):
        return _fly(v, 5.0, lambda t: 12.0 + math.sin(t), lambda t: 300.0 + math.cos(3 * t))

    v = TotalEnergyVario(HZ)
    first = run(v)
    v.reset()
    assert run(v) == first == run(TotalEnergyVario(HZ))


def test_vario_handles_a_skipped_tick_and_rejects_bad_input() -> None:
    v = TotalEnergyVario(HZ)
    v.update(0.0, 12.0, 100.0)
    v.update(0.1, 12.0, 100.2)
    assert v.update(0.4, 12.0, 100.8).e_dot_mps == pytest.approx(2.0)
    with pytest.raises(ValueError, match="increase"):
        v.update(0.4, 12.0, 100.8)
    with pytest.raises(ValueError, match="non-finite"):
        v.update(0.5, math.nan, 100.8)
    for kwargs in ({"sample_hz": 0.0}, {"sample_hz": 10.0, "tau_s": 0.0}):
        with pytest.raises(ValueError):
            TotalEnergyVario(**kwargs)


# --------------------------------------------------------------------------------------------
# Lift detector
# --------------------------------------------------------------------------------------------


def _sink(tas_mps: float, bank_rad: float) -> float:
    """A toy polar: 0.5 m/s at 12 m/s wings level, more in a bank."""
    return 0.5 * (tas_mps / 12.0) ** 2 / math.cos(bank_rad)


def _detect(det: LiftDetector, netto_of_t, duration_s: float, bank_rad: float = 0.0):
    out = []
    for k in range(round(duration_s * HZ) + 1):
        t = k * DT_S
        e_dot = netto_of_t(t) - _sink(12.0, bank_rad)
        out.append(det.update(t, e_dot, 12.0, bank_rad))
    return out


def test_detector_needs_the_full_window_and_fires_onset_once() -> None:
    det = LiftDetector(threshold_mps=0.3, window_s=2.0, expected_sink=_sink)
    readings = _detect(det, lambda t: 1.0 if t >= 1.0 - 1e-9 else 0.0, 10.0, bank_rad=0.5)
    assert_allclose([r.netto_mps for r in readings if r.t_s > 1.05], 1.0, rtol=1e-12)
    first_in = next(r for r in readings if r.in_lift)
    assert first_in.t_s == pytest.approx(3.0)  # 1 s start + 2 s window, the 21st sample above
    assert first_in.onset
    assert sum(r.onset for r in readings) == 1
    assert all(r.in_lift for r in readings if r.t_s >= 3.0 - 1e-9)
    assert not any(r.in_lift for r in readings if r.t_s < 3.0 - 1e-9)
    assert det.in_lift


def test_detector_rejects_a_short_spike_and_restarts_the_window() -> None:
    det = LiftDetector(expected_sink=_sink)

    def netto(t: float) -> float:
        if 1.0 <= t < 2.9:  # 1.9 s of strong lift
            return 3.0
        if 2.9 <= t < 3.0:  # one dip below the threshold
            return 0.2
        if 3.0 <= t < 4.5:  # 1.5 s more
            return 3.0
        return 0.0

    readings = _detect(det, netto, 8.0)
    assert not any(r.in_lift or r.onset for r in readings)


def test_detector_fires_again_in_a_new_episode() -> None:
    det = LiftDetector(window_s=1.0, expected_sink=_sink)
    readings = _detect(det, lambda t: 1.0 if (1 <= t < 4 or 6 <= t < 9) else 0.0, 12.0)
    onsets = [r.t_s for r in readings if r.onset]
    assert_allclose(onsets, [2.0, 7.0], atol=1e-9)


def test_detector_threshold_is_strict_and_validates() -> None:
    det = LiftDetector(0.3, 0.0)  # no polar: the caller passes netto
    assert not det.update(0.0, 0.3, 12.0, 0.0).in_lift
    r = det.update(0.1, 0.31, 12.0, 0.0)
    assert r.in_lift and r.onset
    with pytest.raises(ValueError, match="increase"):
        det.update(0.1, 0.31, 12.0, 0.0)
    with pytest.raises(TypeError):
        LiftDetector(expected_sink=0.5)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="window_s"):
        LiftDetector(window_s=-1.0)


def test_vario_and_detector_together_find_a_thermal() -> None:
    # Glide at 12 m/s sinking 0.5 m/s, then enter 1.5 m/s of lift at t = 10 s.
    vario = TotalEnergyVario(HZ, tau_s=1.0)
    det = LiftDetector(expected_sink=_sink)
    alt = 500.0
    onsets = []
    for k in range(301):
        t = k * DT_S
        if k:
            alt += DT_S * (-0.5 + (1.5 if t > 10.0 else 0.0))
        reading = vario.update(t, 12.0, alt)
        lift = det.update(t, reading.e_dot_mps, 12.0, 0.0)
        if lift.onset:
            onsets.append(t)
    assert len(onsets) == 1
    assert 12.0 < onsets[0] < 13.0  # 2 s window plus the vario's rise to 0.3 m/s
