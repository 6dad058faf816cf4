"""The variometer as an instrument: its noise, its time constant and its bias.

A sensor model of the sensed-state layer (:mod:`skysurf.sensors.sensed`). It reads the
glider's true total energy E = V^2 / (2 g) + z from the truth at each sample, differences it
(the true dE/dt over the sample), and reports what a total-energy vario would show:

    l_k = l_{k-1} + a (d_k + q n_k - l_{k-1}),   r_k = l_k + b,   a = 1 - exp(-dt / tau)

in which r_k is the reading, d_k the true rate, n_k a standard normal draw, b the bias and q
chosen so that the noise on the reading has the standard deviation ``noise_mps``
(q = sigma sqrt((2 - a) / a)): white noise coloured by the instrument's own first-order lag
of time constant ``tau_s``. The reading goes into the sensed state's ``vario_mps``; a brain
that finds it there uses it instead of forming dE/dt from its airspeed and altitude. Without
this model ``vario_mps`` stays NaN and the flight is exactly the one without it. Realistic
values for a small UAV's total-energy vario, and where they come from: docs/sensing.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from skysurf.interfaces.state import GliderState, SensedState
from skysurf.units import G_MPS2

__all__ = ["VarioInstrument", "VarioSpec"]


@dataclass(frozen=True)
class VarioSpec:
    """The instrument's error model (SI): noise standard deviation, time constant, bias."""

    noise_mps: float = 0.0
    tau_s: float = 1.0
    bias_mps: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.noise_mps) and self.noise_mps >= 0.0):
            raise ValueError(f"VarioSpec: noise_mps must be >= 0, got {self.noise_mps!r}")
        if not (math.isfinite(self.tau_s) and self.tau_s > 0.0):
            raise ValueError(f"VarioSpec: tau_s must be > 0, got {self.tau_s!r}")
        if not math.isfinite(self.bias_mps):
            raise ValueError(f"VarioSpec: bias_mps must be finite, got {self.bias_mps!r}")


class VarioInstrument:
    """One glider's total-energy vario: a :class:`~skysurf.sensors.sensed.SensorModel` that
    fills ``vario_mps``. Sampled whenever the state is sensed; several senses at one instant
    return the same reading, so the reading depends on the sample times only."""

    __slots__ = ("_energy", "_lag", "_reading", "_rng", "_t_s", "spec")
    is_vario = True  # the vario instrument of the stack (a vario fault acts on its reading)

    def __init__(self, spec: VarioSpec, rng: np.random.Generator):
        self.spec = spec
        self._rng = rng
        self._t_s = math.nan
        self._energy = math.nan
        self._lag = 0.0  # the lagged true rate plus noise (the reading without its bias)
        self._reading = spec.bias_mps

    def _sample(self, truth: GliderState) -> float:
        energy = truth.tas_mps * truth.tas_mps / (2.0 * G_MPS2) + truth.alt_m
        t = truth.t_s
        if math.isnan(self._t_s):
            self._t_s, self._energy = t, energy
            return self._reading
        dt = t - self._t_s
        if dt <= 0.0:
            return self._reading
        spec = self.spec
        a = -math.expm1(-dt / spec.tau_s)
        rate = (energy - self._energy) / dt
        if spec.noise_mps > 0.0:
            rate += spec.noise_mps * math.sqrt((2.0 - a) / a) * float(self._rng.standard_normal())
        self._lag += a * (rate - self._lag)
        self._t_s, self._energy = t, energy
        self._reading = self._lag + spec.bias_mps
        return self._reading

    def apply(self, sensed: SensedState, truth: GliderState) -> SensedState:
        """The sensed state with this instrument's reading in ``vario_mps``."""
        return sensed._replace(vario_mps=self._sample(truth))
