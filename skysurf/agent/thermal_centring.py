"""ekf sensing's climb: the thermal EKF fed while circling, and the circle flown round its centre.

While a glider circles in lift (first turn, exploit, chase) every guidance-rate netto sample
updates the EKF (:mod:`skysurf.sensors.thermal_ekf`) at the glider's position. The EKF then
decides three things instead of the paper's law and orbit:

- **centring**: the glider circles the estimated centre, at the radius whose expected climb on
  the model (W exp(-r^2/R^2) minus the polar's sink at that radius's bank) is best; the bank is
  the coordinated bank of that circle plus corrections from the distance to the circle and the
  speed away from its centre, always turning the circling way (a second-order radial loop of
  about 0.2 rad/s, damped 0.8, so that a circle well off the estimate is flown onto it);
- **go / no-go**: the climb expected on that circle is the first turn's w_c;
- **sharing**: the lift feature a glider keeps and shares sits at the estimated centre, with the
  estimated radius (as a Gedeon r_w, the Gaussian's R / 0.66: both halve at the same distance).
"""

from __future__ import annotations

import math
from collections import deque

from skysurf.guidance.centring import turn_radius_m
from skysurf.guidance.polar_model import PolarModel
from skysurf.interfaces.state import SensedState
from skysurf.sensors.thermal_ekf import EkfConfig, ThermalEKF, ThermalEstimate
from skysurf.units import G_MPS2

GAUSS_TO_GEDEON = 1.0 / 0.66  # R_gedeon / R_gauss at equal half-strength distance
# radial loop: e'' = -V K_D e - V K_V e' (e = distance to the circle): 0.2 rad/s, damping 0.8
K_DIST_PER_M_S = 0.0036  # turn rate (rad/s) per metre outside the circle
K_RADIAL_PER_M = 0.029  # turn rate (rad/s) per m/s of speed away from the centre
_RADII = 12  # candidate circle radii searched between the tightest turn and R


class EkfCentring:
    """One glider's estimator and the circle it commands from it."""

    def __init__(
        self,
        cfg: EkfConfig,
        polar: PolarModel,
        bank_min_rad: float,
        bank_max_rad: float,
        lag_s: float = 0.0,
    ):
        self.ekf = ThermalEKF(cfg)
        self.lag_s = lag_s  # the vario's delay: netto is paired with the position then
        self._track: deque[tuple[float, float, float]] = deque(maxlen=64)
        self.polar = polar
        self.bank_min_rad = bank_min_rad
        self.bank_max_rad = bank_max_rad

    @property
    def active(self) -> bool:
        return self.ekf.started

    def start(self, s: SensedState) -> None:
        self.ekf.start(s.x_m, s.y_m, s.heading_rad)
        self._track.clear()

    def stop(self) -> None:
        self.ekf.stop()

    def update(self, s: SensedState, netto_mps: float) -> None:
        """One netto sample, paired with where the glider was one vario delay ago."""
        track = self._track
        track.append((s.t_s, s.x_m, s.y_m))
        t_then = s.t_s - self.lag_s
        x, y = s.x_m, s.y_m
        for t, tx, ty in reversed(track):
            x, y = tx, ty
            if t <= t_then + 1e-9:
                break
        self.ekf.update(netto_mps, x, y)

    def estimate(self) -> ThermalEstimate:
        return self.ekf.estimate()

    def core_radius_m(self) -> float:
        """The estimated radius as a Gedeon r_w (the lift map's and the paper's radius)."""
        return self.estimate().radius_m * GAUSS_TO_GEDEON

    def best_circle(self, tas_mps: float) -> tuple[float, float]:
        """(radius, expected climb) of the best circle round the estimate at this airspeed."""
        est = self.estimate()
        r_min = turn_radius_m(tas_mps, self.bank_max_rad)
        r_max = max(est.radius_m, r_min)
        best = (r_min, -math.inf)
        for k in range(_RADII + 1):
            r = r_min + (r_max - r_min) * k / _RADII
            bank = math.atan(tas_mps * tas_mps / (G_MPS2 * r))
            climb = est.climb_mps(r, self.polar.sink_mps_at(tas_mps, bank))
            if climb > best[1]:
                best = (r, climb)
        return best

    def bank_rad(self, s: SensedState, tas_mps: float, direction: int) -> float:
        """The bank that flies the best circle round the estimated centre."""
        est = self.estimate()
        radius, _ = self.best_circle(tas_mps)
        dx, dy = s.x_m - est.x_m, s.y_m - est.y_m
        d = math.hypot(dx, dy)
        v_out = (s.ve_mps * dx + s.vn_mps * dy) / d if d > 1e-6 else 0.0
        psi_dot = tas_mps / radius + K_DIST_PER_M_S * (d - radius) + K_RADIAL_PER_M * v_out
        bank = math.atan(max(s.tas_mps, 1.0) * psi_dot / G_MPS2)
        return direction * min(max(bank, self.bank_min_rad), self.bank_max_rad)
