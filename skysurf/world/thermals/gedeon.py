"""The Gedeon updraft, the paper's thermal model and the default.

``w = tau(t) * V_w0 * exp(-r^2/r_w^2) * (1 - r^2/r_w^2)`` (skysurf paper Sec. 3; the printed
minus sign in ``r^2 = dx^2 + dy^2`` is a typo): V_w0 at the core, zero at r = r_w, a sink
ring with its minimum -V_w0 exp(-2) at r = sqrt(2) r_w, and zero net flux over the plane. It
does not depend on altitude.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from skysurf.world.thermals.model import register_thermal_model

__all__ = ["GEDEON", "GedeonModel", "gedeon_updraft_mps"]

FloatArray = NDArray[np.float64]


def gedeon_updraft_mps(r_m: ArrayLike, radius_m: ArrayLike, core_mps: ArrayLike) -> FloatArray:
    """Gedeon updraft at distance ``r_m`` from the core: V_w0 exp(-r^2/r_w^2) (1 - r^2/r_w^2).

    V_w0 (``core_mps``) at the core, 0 at r = r_w (``radius_m``), a sink ring with its minimum
    -V_w0 exp(-2) at r = sqrt(2) r_w, and zero net flux over the plane. Broadcasts.
    """
    r = np.asarray(r_m, dtype=float)
    s = (r * r) / np.square(np.asarray(radius_m, dtype=float))
    return np.asarray(core_mps, dtype=float) * np.exp(-s) * (1.0 - s)


class GedeonModel:
    """``profile(s) = exp(-s) (1 - s)`` with ``s = r^2 / r_w^2``; altitude is ignored."""

    name = "gedeon"
    far_s = 30.0  # beyond sqrt(30) radii the term is below 3e-12 of the core: exact in practice

    def profile(self, s: FloatArray, z_m: FloatArray | None) -> FloatArray:
        return np.exp(-s) * (1.0 - s)

    def contribution_mps(self, amp_mps: float, s: float, z_m: float | None) -> float:
        return amp_mps * math.exp(-s) * (1.0 - s)


GEDEON = register_thermal_model(GedeonModel())
