"""HwH's parameters and what it asks of the no-fly zones."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from skysurf.units import G_MPS2

FAR_M = 1e12
INFEASIBLE = 1e9


class ZoneMap(Protocol):
    """What HwH asks of the no-fly zones (``skysurf.world.nofly.NoFlyZones`` provides it)."""

    def __len__(self) -> int: ...
    def within(self, x_m: float, y_m: float, range_m: float) -> list[int]: ...
    def subset(self, indices: Sequence[int]) -> ZoneMap: ...
    def corners(self, margin_m: float) -> NDArray[np.float64]: ...
    def buffer(self, margin_m: float) -> Any: ...
    def segments_clear(self, a: ArrayLike, b: ArrayLike, margin_m: float = 0.0) -> NDArray: ...


@dataclass(frozen=True, kw_only=True)
class HwHConfig:
    """HwH's horizons, safety radius, flight limits and search parameters (SI units)."""

    v_min_mps: float
    v_max_mps: float
    v_cruise_mps: float
    turn_rate_max_rad_s: float  # eq_const5 at cruise airspeed (see from_bank)
    hop_s: float = 1.0  # Delta_t of a hop (the decision period)
    horizon_m: float = 500.0  # H_L
    horizon_s: float = 60.0  # H_T
    visibility_m: float | None = None  # perception range of the zones; None: H_L
    r_safe_m: float = 30.0  # 3-D safety radius
    rho: float = 1.0  # safety threshold of Eq. path1
    zone_margin_m: float | None = None  # clearance from zone edges; None: R_safe
    separation_buffer_m: float = 5.0  # hard separation = R_safe + this
    step_s: float = 0.5  # integration step of candidate trajectories
    n_speeds: int = 3  # airspeeds tried in [V_min, V_max] (cruise always among them)
    first_legs: int = 4  # best first corners tried as sub-destinations
    offsets_rad: tuple[float, ...] = (0.35, 0.79, 1.57)  # evasion heading offsets (each side)
    holds_s: tuple[float, ...] = (8.0, 20.0)  # how long an evasion heading is held
    safety_weight_m: float = 500.0  # metres of length one unit of Eq. path1 is worth
    speed_weight_m_per_mps: float = 1.0  # small preference for cruise airspeed

    def __post_init__(self) -> None:
        if not (0.0 < self.v_min_mps <= self.v_cruise_mps <= self.v_max_mps):
            raise ValueError("need 0 < v_min_mps <= v_cruise_mps <= v_max_mps")
        positive = ("turn_rate_max_rad_s", "hop_s", "horizon_m", "horizon_s", "step_s")
        for name in positive:
            if not getattr(self, name) > 0.0:
                raise ValueError(f"{name} must be > 0")
        if self.r_safe_m < 0.0 or self.rho <= 0.0 or self.separation_buffer_m < 0.0:
            raise ValueError("need r_safe_m >= 0, rho > 0, separation_buffer_m >= 0")
        if self.visibility_m is not None and self.visibility_m <= 0.0:
            raise ValueError("visibility_m must be > 0")
        if self.zone_margin_m is not None and self.zone_margin_m < 0.0:
            raise ValueError("zone_margin_m must be >= 0")
        if self.n_speeds < 1 or self.first_legs < 1:
            raise ValueError("n_speeds and first_legs must be >= 1")
        ratio = self.hop_s / self.step_s
        if ratio < 1.0 - 1e-9 or abs(ratio - round(ratio)) > 1e-9:
            raise ValueError("hop_s must be a whole multiple of step_s")

    @classmethod
    def from_bank(
        cls,
        *,
        bank_max_rad: float,
        v_min_mps: float,
        v_max_mps: float,
        v_cruise_mps: float,
        **kwargs: Any,
    ) -> HwHConfig:
        """Turn-rate limit from the bank limit: psi_dot = g tan(bank) / V at cruise (eq_const5)."""
        if not 0.0 < bank_max_rad < math.pi / 2:
            raise ValueError("bank_max_rad must be in (0, pi/2)")
        rate = G_MPS2 * math.tan(bank_max_rad) / v_cruise_mps
        return cls(
            v_min_mps=v_min_mps,
            v_max_mps=v_max_mps,
            v_cruise_mps=v_cruise_mps,
            turn_rate_max_rad_s=rate,
            **kwargs,
        )

    @property
    def visibility(self) -> float:
        return self.horizon_m if self.visibility_m is None else self.visibility_m

    @property
    def margin_m(self) -> float:
        return self.r_safe_m if self.zone_margin_m is None else self.zone_margin_m

    @property
    def separation_m(self) -> float:
        """Hard minimum 3-D distance to another glider."""
        return self.r_safe_m + self.separation_buffer_m

    def speeds(self) -> NDArray[np.float64]:
        """The airspeeds the tree tries: cruise first, then spread over [V_min, V_max]."""
        grid = np.linspace(self.v_min_mps, self.v_max_mps, self.n_speeds)
        rest = [v for v in grid if abs(v - self.v_cruise_mps) > 1e-9]
        return np.array([self.v_cruise_mps, *rest])

    def turn_rate(self, v_mps: ArrayLike) -> NDArray[np.float64]:
        """Turn-rate limit at an airspeed: the same bank, so the rate scales with 1/V."""
        v = np.asarray(v_mps, dtype=float)
        return self.turn_rate_max_rad_s * np.minimum(1.0, self.v_cruise_mps / v)

    def look_ahead_s(self, v_mps: float) -> float:
        return min(self.horizon_s, self.horizon_m / v_mps)
