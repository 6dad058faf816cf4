"""Thermal centring: the paper's turn-rate law (Eq. turn_cmd) turned into a bank command.

psi_dot_cmd = V / R_cmd - K_psi * E_ddot: circle at the radius R_cmd, widen the turn while
the total energy rate is rising (heading into stronger lift) and tighten it while it falls,
which walks the circle onto the core. The bank that gives a turn rate at airspeed V in a
coordinated turn is atan(V psi_dot / g).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from skysurf.units import G_MPS2


@dataclass(frozen=True)
class CentringLaw:
    """Gains and limits of the centring law (SI; a right-hand turn is positive)."""

    k_psi: float = 0.25  # rad/s of turn rate per m/s^2 of E_ddot
    bank_min_rad: float = math.radians(12.0)
    bank_max_rad: float = math.radians(45.0)

    def turn_rate_radps(self, tas_mps: float, radius_m: float, e_ddot_mps2: float) -> float:
        return tas_mps / radius_m - self.k_psi * e_ddot_mps2

    def bank_rad(
        self, tas_mps: float, radius_m: float, e_ddot_mps2: float, direction: int = 1
    ) -> float:
        """Bank command for the turn direction (+1 right, -1 left), within the limits."""
        psi_dot = self.turn_rate_radps(tas_mps, radius_m, e_ddot_mps2)
        bank = math.atan(max(tas_mps, 1.0) * max(psi_dot, 0.0) / G_MPS2)
        return direction * min(max(bank, self.bank_min_rad), self.bank_max_rad)


def turn_radius_m(tas_mps: float, bank_rad: float) -> float:
    """Radius of a coordinated turn."""
    return tas_mps**2 / (G_MPS2 * math.tan(abs(bank_rad)))


def circling_radius_m(thermal_radius_m: float, tas_mps: float, bank_max_rad: float) -> float:
    """R_cmd: about 0.3 r_w, never below the turn radius at the bank limit."""
    return max(0.3 * thermal_radius_m, turn_radius_m(tas_mps, bank_max_rad))
