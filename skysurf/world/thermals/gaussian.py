"""The Gaussian updraft of ArduPilot's SITL soaring simulator.

``w = tau(t) * w0 * exp(-r^2 / R^2)``: w0 at the core, w0/e at r = R, no sink ring, so the
field has a net upward flux (as in ArduPilot's SITL thermals). It does not depend on altitude.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from skysurf.world.thermals.model import register_thermal_model

__all__ = ["GAUSSIAN", "GaussianModel"]

FloatArray = NDArray[np.float64]


class GaussianModel:
    """``profile(s) = exp(-s)`` with ``s = r^2 / R^2``; altitude is ignored."""

    name = "gaussian"
    far_s = 30.0  # exp(-30) < 1e-13: beyond sqrt(30) radii the term is nil in practice

    def profile(self, s: FloatArray, z_m: FloatArray | None) -> FloatArray:
        return np.exp(-s)

    def contribution_mps(self, amp_mps: float, s: float, z_m: float | None) -> float:
        return amp_mps * math.exp(-s)


GAUSSIAN = register_thermal_model(GaussianModel())
