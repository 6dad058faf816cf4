"""The sensor and radio faults: sensor models of the sensed-state layer and radio links that act
while their fault (a :class:`~skysurf.interfaces.faults.FaultState`, the mission's
:class:`~skysurf.faults.Strike`) is active.

Each model keeps what it reported at the last instant it was asked, so several senses at one
instant (guidance, decision, broadcast, manager) read the same values, and a model draws its
random numbers from its own keyed stream only while its fault acts: without the fault, or
before it strikes, the sensed state is exactly the one without the model.

GPS faults act on the horizontal fix (``x_m``, ``y_m``, ``ve_mps``, ``vn_mps``): altitude is
the air-data (barometric) channel's, which the vario and the altitude loop read, so it is left
alone. A dropout holds the last fix (position and ground velocity) until the fix returns: the
brain is not told, and does not dead-reckon.
"""

from __future__ import annotations

import math

import numpy as np

from skysurf.interfaces.faults import FaultState
from skysurf.interfaces.state import GliderState, SensedState

__all__ = ["GpsDropout", "GpsNoise", "LossyLink", "SilentLink", "VarioBias", "VarioNoise"]


class VarioBias:
    """Adds ``value`` m/s to the vario's reading while the fault acts."""

    needs_vario = True  # acts on an instrument's reading (the mission adds an ideal one)

    def __init__(self, strike: FaultState):
        self.strike = strike

    def apply(self, sensed: SensedState, truth: GliderState) -> SensedState:
        if not self.strike.active:
            return sensed
        return sensed._replace(vario_mps=sensed.vario_mps + self.strike.value)


class VarioNoise:
    """Adds white Gaussian noise of standard deviation ``value`` m/s to the vario's reading,
    one draw per sample instant, while the fault acts."""

    needs_vario = True
    __slots__ = ("_noise", "_rng", "_t_s", "strike")

    def __init__(self, strike: FaultState, rng: np.random.Generator):
        self.strike, self._rng = strike, rng
        self._t_s, self._noise = math.nan, 0.0

    def apply(self, sensed: SensedState, truth: GliderState) -> SensedState:
        if not self.strike.active:
            return sensed
        if truth.t_s != self._t_s:
            self._t_s = truth.t_s
            self._noise = self.strike.value * float(self._rng.standard_normal())
        return sensed._replace(vario_mps=sensed.vario_mps + self._noise)


class GpsNoise:
    """Adds white Gaussian noise of standard deviation ``value`` m to each horizontal position
    coordinate, one fix per sample instant, while the fault acts."""

    __slots__ = ("_dx", "_dy", "_rng", "_t_s", "strike")

    def __init__(self, strike: FaultState, rng: np.random.Generator):
        self.strike, self._rng = strike, rng
        self._t_s, self._dx, self._dy = math.nan, 0.0, 0.0

    def apply(self, sensed: SensedState, truth: GliderState) -> SensedState:
        if not self.strike.active:
            return sensed
        if truth.t_s != self._t_s:
            self._t_s = truth.t_s
            d = self.strike.value * self._rng.standard_normal(2)
            self._dx, self._dy = float(d[0]), float(d[1])
        return sensed._replace(x_m=sensed.x_m + self._dx, y_m=sensed.y_m + self._dy)


class GpsDropout:
    """No new fix while the fault acts: the last fix before it (position and ground velocity)
    is held."""

    __slots__ = ("_fix", "strike")

    def __init__(self, strike: FaultState):
        self.strike = strike
        self._fix: tuple[float, float, float, float] | None = None

    def apply(self, sensed: SensedState, truth: GliderState) -> SensedState:
        if not self.strike.active or self._fix is None:
            self._fix = (sensed.x_m, sensed.y_m, sensed.ve_mps, sensed.vn_mps)
            return sensed
        x, y, ve, vn = self._fix
        return sensed._replace(x_m=x, y_m=y, ve_mps=ve, vn_mps=vn)


class SilentLink:
    """The glider neither sends nor hears while the fault acts."""

    def __init__(self, strike: FaultState):
        self.strike = strike

    def drops(self) -> bool:
        return self.strike.active


class LossyLink:
    """Each message the glider sends or should hear is lost with probability ``value`` while
    the fault acts (one draw per message, from the fault's own stream)."""

    def __init__(self, strike: FaultState, rng: np.random.Generator):
        self.strike, self._rng = strike, rng

    def drops(self) -> bool:
        return self.strike.active and float(self._rng.random()) < self.strike.value
