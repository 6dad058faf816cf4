"""One thermal: where and when it lives, how wide and strong it is (any thermal model)."""

from __future__ import annotations

from dataclasses import dataclass

from skysurf.world._checks import check_finite as _check_finite
from skysurf.world.thermals.lifecycle import (
    _PHASE_START_FRAC,
    PHASE_FRACTIONS,
    ThermalPhase,
    lifecycle_tau,
)

__all__ = ["Thermal", "mature_thermal"]


@dataclass(frozen=True)
class Thermal:
    """One thermal: radius ``radius_m`` and core strength ``core_mps`` with a lifecycle.

    What radius and core mean is up to the field's thermal model (for Gedeon: the radius of
    the zero-lift ring r_w and the core updraft V_w0).

    ``x_m``, ``y_m`` are the centre at birth (x east, y north); the centre then drifts with
    the horizontal wind. The thermal is alive on [birth_s, birth_s + life_s).
    """

    id: int
    x_m: float
    y_m: float
    radius_m: float
    core_mps: float
    birth_s: float
    life_s: float

    def __post_init__(self) -> None:
        _check_finite(
            "Thermal",
            x_m=self.x_m,
            y_m=self.y_m,
            radius_m=self.radius_m,
            core_mps=self.core_mps,
            birth_s=self.birth_s,
            life_s=self.life_s,
        )
        if self.radius_m <= 0.0:
            raise ValueError(f"Thermal.radius_m must be > 0, got {self.radius_m!r}")
        if self.life_s <= 0.0:
            raise ValueError(f"Thermal.life_s must be > 0, got {self.life_s!r}")

    @property
    def death_s(self) -> float:
        """Time at which the thermal has faded out completely."""
        return self.birth_s + self.life_s

    def centre_at(
        self, t_s: float, wind_en_mps: tuple[float, float] = (0.0, 0.0)
    ) -> tuple[float, float]:
        """Centre (x_m, y_m) at time ``t_s``, drifted by the horizontal wind since birth."""
        dt_s = t_s - self.birth_s
        return (self.x_m + wind_en_mps[0] * dt_s, self.y_m + wind_en_mps[1] * dt_s)

    def is_alive(self, t_s: float) -> bool:
        """True on [birth_s, birth_s + life_s)."""
        return self.birth_s <= t_s < self.death_s

    def tau_at(self, t_s: float) -> float:
        """Lifecycle factor at time ``t_s``."""
        return float(lifecycle_tau(t_s - self.birth_s, self.life_s))


def mature_thermal(
    id: int,
    x_m: float,
    y_m: float,
    radius_m: float,
    core_mps: float,
    duration_s: float,
    *,
    wind_en_mps: tuple[float, float] = (0.0, 0.0),
    margin_s: float = 1.0,
) -> Thermal:
    """A thermal at full strength (tau == 1) over the whole window [0, duration_s].

    Birth and life are chosen so that the maturity phase covers [-margin_s, duration_s +
    margin_s]. ``x_m``, ``y_m`` are the centre at t = 0 (the birth centre is moved upwind so
    that the drifting thermal is there at t = 0). For scenarios that list fixed thermals.
    """
    if not duration_s > 0.0:
        raise ValueError(f"mature_thermal: duration_s must be > 0, got {duration_s!r}")
    if not margin_s > 0.0:
        raise ValueError(f"mature_thermal: margin_s must be > 0, got {margin_s!r}")
    maturity_s = duration_s + 2.0 * margin_s
    life_s = maturity_s / PHASE_FRACTIONS[ThermalPhase.MATURITY]
    birth_s = -margin_s - _PHASE_START_FRAC[2] * life_s
    return Thermal(
        id=id,
        x_m=x_m + wind_en_mps[0] * birth_s,
        y_m=y_m + wind_en_mps[1] * birth_s,
        radius_m=radius_m,
        core_mps=core_mps,
        birth_s=birth_s,
        life_s=life_s,
    )
