"""A thermal's strength, radius and centre estimated from netto: a 4-state EKF.

The model is ArduPilot's soaring controller's (AP_Soaring, after Tabor, Guilliard and Kolobov,
"ArduSoar", IROS 2018): the netto a glider reads at (p_x, p_y) is a Gaussian updraft

    h(x) = W exp(-d^2 / R^2),   d^2 = (x_c - p_x)^2 + (y_c - p_y)^2,   x = [W, R, x_c, y_c]

plus white measurement noise of variance ``r``. The state is a random walk (the prediction is
the identity plus the drift of the core with the wind, and process noise ``q`` per update);
each netto sample is one scalar update. skysurf's code, written from the model; what differs
from ArduPilot's defaults is documented in docs/sensing.md (a looser prior on the strength, so
that W is estimated rather than held, and a smaller floor on R, since the paper's thermals are
50-100 m across at zero lift).

Pure Python on four states: about 20 us per update.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["EkfConfig", "ThermalEKF", "ThermalEstimate"]


@dataclass(frozen=True)
class EkfConfig:
    """Prior, noise and limits of the estimator (SI)."""

    strength0_mps: float = 2.0  # W at the start (ArduPilot: 2 m/s)
    radius0_m: float = 80.0  # R at the start (ArduPilot: 80 m)
    ahead_m: float = 5.0  # the first centre guess this far ahead (ArduPilot's SOAR_DIST_AHEAD)
    sigma_strength0_mps: float = 1.0  # prior standard deviations of W, R, and the centre
    sigma_radius0_m: float = 20.0
    sigma_centre0_m: float = 20.0
    q_strength_mps: float = 0.001  # process noise per update (ArduPilot's SOAR_Q1, SOAR_Q2)
    q_radius_m: float = 0.03
    q_centre_m: float = 0.03
    r_mps: float = 0.45  # measurement noise of netto (ArduPilot's SOAR_R)
    radius_min_m: float = 20.0  # R is kept above this (ArduPilot: 40 m)


@dataclass(frozen=True)
class ThermalEstimate:
    """The estimate now: strength (m/s at the core), radius, centre, and their 4x4 covariance
    (row-major, in the order W, R, x, y)."""

    strength_mps: float
    radius_m: float
    x_m: float
    y_m: float
    covariance: tuple[float, ...]
    updates: int

    @property
    def centre_sigma_m(self) -> float:
        """The centre's standard deviation (the root of the mean of its two variances)."""
        c = self.covariance
        return math.sqrt(max(0.5 * (c[10] + c[15]), 0.0))

    def climb_mps(self, circle_radius_m: float, circling_sink_mps: float) -> float:
        """The climb expected circling the estimated centre at this radius (ArduPilot's
        'thermalability'): the model's netto on the circle minus the circling sink."""
        s = (circle_radius_m / self.radius_m) ** 2
        return self.strength_mps * math.exp(-s) - circling_sink_mps


class ThermalEKF:
    """The estimator of one thermal: :meth:`start` where lift was met, :meth:`update` with each
    netto sample and the position it was read at."""

    __slots__ = ("_n", "_p", "_x", "cfg")

    def __init__(self, cfg: EkfConfig = EkfConfig()):
        self.cfg = cfg
        self._x = [0.0, 0.0, 0.0, 0.0]
        self._p = [0.0] * 16
        self._n = -1  # not started

    @property
    def started(self) -> bool:
        return self._n >= 0

    def start(self, x_m: float, y_m: float, heading_rad: float) -> None:
        """A new thermal, its centre guessed just ahead (heading clockwise from north)."""
        c = self.cfg
        self._x = [
            c.strength0_mps,
            c.radius0_m,
            x_m + c.ahead_m * math.sin(heading_rad),
            y_m + c.ahead_m * math.cos(heading_rad),
        ]
        p = [0.0] * 16
        for i, sd in enumerate(
            (c.sigma_strength0_mps, c.sigma_radius0_m, c.sigma_centre0_m, c.sigma_centre0_m)
        ):
            p[5 * i] = sd * sd
        self._p = p
        self._n = 0

    def stop(self) -> None:
        self._n = -1

    def update(
        self,
        netto_mps: float,
        x_m: float,
        y_m: float,
        drift_x_m: float = 0.0,
        drift_y_m: float = 0.0,
    ) -> None:
        """One netto sample read at (x_m, y_m); the core drifted by (drift_x_m, drift_y_m)
        since the last one."""
        if self._n < 0:
            raise RuntimeError("ThermalEKF.update before start")
        c, x, p = self.cfg, self._x, self._p
        x[2] += drift_x_m
        x[3] += drift_y_m
        for i, q in enumerate((c.q_strength_mps, c.q_radius_m, c.q_centre_m, c.q_centre_m)):
            p[5 * i] += q * q
        w, r = x[0], x[1]
        dx, dy = x[2] - x_m, x[3] - y_m
        d2 = dx * dx + dy * dy
        e = math.exp(-d2 / (r * r))
        h = (e, 2.0 * w * d2 * e / r**3, -2.0 * w * dx * e / (r * r), -2.0 * w * dy * e / (r * r))
        ph = [sum(p[4 * i + j] * h[j] for j in range(4)) for i in range(4)]
        s = sum(h[i] * ph[i] for i in range(4)) + c.r_mps * c.r_mps
        k = [v / s for v in ph]
        innovation = netto_mps - w * e
        for i in range(4):
            x[i] += k[i] * innovation
        x[1] = max(x[1], c.radius_min_m)
        for i in range(4):
            for j in range(4):
                p[4 * i + j] -= k[i] * ph[j]
        for i in range(4):  # keep P symmetric against round-off
            for j in range(i + 1, 4):
                m = 0.5 * (p[4 * i + j] + p[4 * j + i])
                p[4 * i + j] = p[4 * j + i] = m
        self._n += 1

    def estimate(self) -> ThermalEstimate:
        """The estimate now (raises before :meth:`start`)."""
        if self._n < 0:
            raise RuntimeError("ThermalEKF.estimate before start")
        w, r, x, y = self._x
        return ThermalEstimate(w, r, x, y, tuple(self._p), self._n)
