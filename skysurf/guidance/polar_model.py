"""The flown polar as guidance uses it: sink at any airspeed and bank, and speeds to fly.

Built from the steady straight glides that `skysurf polar` flew in JSBSim (arrays only, so
the brain never touches an FDM). A banked sink follows the usual load-factor scaling:
at bank phi, n = 1/cos(phi), w(V, phi) = n^1.5 w_straight(V / sqrt(n)).
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field

import numpy as np

# Speed-to-fly depends on MC and netto only through (MC - netto): tabulated once over this
# range (m/s) at this step, then interpolated, so guidance pays microseconds per call.
_STF_RANGE_MPS = (-2.0, 8.0)
_STF_STEP_MPS = 0.02


@dataclass(frozen=True)
class PolarModel:
    """Straight-glide sink rate (positive down) against true airspeed, plus the stall."""

    airspeed_mps: tuple[float, ...]
    sink_mps: tuple[float, ...]
    stall_mps: float
    _stf: tuple[float, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if len(self.airspeed_mps) < 3 or len(self.airspeed_mps) != len(self.sink_mps):
            raise ValueError("PolarModel needs at least 3 (airspeed, sink) samples")
        if list(self.airspeed_mps) != sorted(self.airspeed_mps):
            raise ValueError("PolarModel airspeeds must be increasing")
        v = np.linspace(self.airspeed_mps[0], self.airspeed_mps[-1], 400)
        w = np.interp(v, self.airspeed_mps, self.sink_mps)
        lo, hi = _STF_RANGE_MPS
        m = np.arange(lo, hi + _STF_STEP_MPS / 2, _STF_STEP_MPS)
        best = v[np.argmin((w[None, :] + m[:, None]) / v[None, :], axis=1)]
        object.__setattr__(self, "_stf", tuple(float(x) for x in best))

    @classmethod
    def from_polar(cls, polar) -> PolarModel:
        """From a flown `skysurf.autopilot.polar.Polar` (its steady straight samples)."""
        pts = sorted((s.airspeed_mps, s.sink_mps) for s in polar.steady_samples)
        return cls(tuple(p[0] for p in pts), tuple(p[1] for p in pts), polar.stall_mps)

    def sink_straight_mps(self, tas_mps: float) -> float:
        """Straight sink, linear between samples; beyond them the end slopes are extended."""
        v, w = self.airspeed_mps, self.sink_mps
        i = bisect.bisect_right(v, tas_mps)
        i = min(max(i, 1), len(v) - 1)
        return w[i - 1] + (w[i] - w[i - 1]) * (tas_mps - v[i - 1]) / (v[i] - v[i - 1])

    def sink_mps_at(self, tas_mps: float, bank_rad: float = 0.0) -> float:
        """Expected sink at an airspeed and bank (positive down)."""
        n = 1.0 / max(math.cos(bank_rad), 0.2)
        return n**1.5 * self.sink_straight_mps(tas_mps / math.sqrt(n))

    def speed_to_fly_mps(self, macready_mps: float = 0.0, *, netto_mps: float = 0.0) -> float:
        """MacCready speed: the airspeed minimising time per distance for an expected climb.

        Minimises (sink(V) - netto + MC) / V over the flown speeds; MC = 0 gives best glide.
        Read from a table over (MC - netto), linearly interpolated.
        """
        lo, hi = _STF_RANGE_MPS
        m = min(max(macready_mps - netto_mps, lo), hi)
        x = (m - lo) / _STF_STEP_MPS
        i = min(int(x), len(self._stf) - 2)
        return self._stf[i] + (self._stf[i + 1] - self._stf[i]) * (x - i)

    @property
    def best_glide_mps(self) -> float:
        return self.speed_to_fly_mps(0.0)

    @property
    def min_sink_speed_mps(self) -> float:
        return float(self.airspeed_mps[int(np.argmin(self.sink_mps))])

    def circling_speed_mps(self, bank_rad: float, margin: float = 1.08) -> float:
        """Airspeed for circling at a bank: min-sink speed scaled by sqrt(n), with a margin
        over the banked stall so the turn is never flown on the stall."""
        n = 1.0 / math.cos(bank_rad)
        return max(self.min_sink_speed_mps * math.sqrt(n), margin * self.stall_mps * math.sqrt(n))
