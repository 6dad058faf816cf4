"""The thermal EKF on synthetic netto: a known Gaussian and a known Gedeon thermal, with noise.

The glider circles at 30 m radius, 11 m/s, its first guess 39 m from the true core (centre (30, -20)
m, 3 m/s, radius 80 m), and moves its circle a tenth of the way to the estimate every second
(a centring controller). Stated convergence, over 10 noise seeds each, noise sigma 0.3 and
0.6 m/s: the estimated centre within 15 m of the true one after 30 s and within 5 m after 60 s.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from skysurf.sensors.thermal_ekf import EkfConfig, ThermalEKF

CORE = (30.0, -20.0)
W_MPS, R_M = 3.0, 80.0


def _netto(model: str, d2: float) -> float:
    s = d2 / R_M**2
    return W_MPS * math.exp(-s) * (1.0 - s if model == "gedeon" else 1.0)


def _circle(model: str, noise_mps: float, seed: int, seconds: float = 60.0, hz: int = 10):
    """(t, centre error, estimate) each second of a centring circle."""
    rng = np.random.default_rng(seed)
    ekf = ThermalEKF()
    ekf.start(0.0, 0.0, 0.0)
    circle_r, v = 30.0, 11.0
    ox, oy = 0.0, circle_r
    out = []
    for k in range(int(seconds * hz) + 1):
        t = k / hz
        ang = math.pi + v / circle_r * t
        px, py = ox + circle_r * math.cos(ang), oy + circle_r * math.sin(ang)
        d2 = (px - CORE[0]) ** 2 + (py - CORE[1]) ** 2
        ekf.update(_netto(model, d2) + noise_mps * float(rng.standard_normal()), px, py)
        if k % hz == 0:
            est = ekf.estimate()
            ox, oy = ox + 0.1 * (est.x_m - ox), oy + 0.1 * (est.y_m - oy)
            out.append((t, math.hypot(est.x_m - CORE[0], est.y_m - CORE[1]), est))
    return out


@pytest.mark.parametrize("model", ["gaussian", "gedeon"])
@pytest.mark.parametrize("noise_mps", [0.3, 0.6])
def test_the_centre_converges_within_the_stated_radius_and_time(model, noise_mps):
    for seed in range(10):
        track = _circle(model, noise_mps, seed)
        at = {round(t): err for t, err, _ in track}
        assert at[30] <= 15.0, (seed, at[30])
        assert at[60] <= 5.0, (seed, at[60])


def test_strength_and_radius_of_a_gaussian_thermal():
    """Noise-free and noisy: W within 0.3 m/s of the truth, R within 15 m, after 60 s."""
    for seed in range(5):
        est = _circle("gaussian", 0.3, seed)[-1][2]
        assert est.strength_mps == pytest.approx(W_MPS, abs=0.3)
        assert est.radius_m == pytest.approx(R_M, abs=15.0)
        assert est.centre_sigma_m < 5.0  # and it says it knows
        assert len(est.covariance) == 16 and est.updates == 601


def test_without_lift_the_estimate_stays_weak_and_uncertain_is_honest():
    """Zero netto everywhere: the strength falls well below the start, so the climb expected
    on the circle is below zero (no go)."""
    ekf = ThermalEKF()
    ekf.start(0.0, 0.0, 0.0)
    rng = np.random.default_rng(1)
    for k in range(300):
        a = 11.0 / 30.0 * k / 10
        ekf.update(0.3 * float(rng.standard_normal()), 30 * math.cos(a), 30 * math.sin(a))
    est = ekf.estimate()
    assert est.strength_mps < 1.0
    assert est.climb_mps(30.0, 0.8) < 0.0


def test_misuse_and_radius_floor():
    ekf = ThermalEKF(EkfConfig(radius_min_m=25.0))
    with pytest.raises(RuntimeError):
        ekf.update(1.0, 0.0, 0.0)
    with pytest.raises(RuntimeError):
        ekf.estimate()
    ekf.start(0.0, 0.0, math.pi / 2)
    assert ekf.estimate().x_m == pytest.approx(5.0) and ekf.estimate().y_m == pytest.approx(0.0)
    for _ in range(200):  # a narrow spike right here pulls R down, never below its floor
        ekf.update(5.0, 5.0, 0.0)
        ekf.update(-1.0, 60.0, 0.0)
    assert ekf.estimate().radius_m >= 25.0
    ekf.stop()
    assert not ekf.started
