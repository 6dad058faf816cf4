"""JSBSim's own atmospheric turbulence (FGWinds), set once per glider before its first step.

skysurf does not model turbulence in Python: JSBSim's MIL-F-8785C / MIL-HDBK-1797 Dryden
forms (``atmosphere/turb-type`` 3, "milspec", or 4, "tustin") run inside the FDM and add a
gust velocity and gust body rates to the air mass skysurf sets. Their intensity follows the
milspec: below 1000 ft above ground sigma_w = 0.1 W20 (the wind at 20 ft); above 2000 ft it is
read off the probability-of-exceedance curve picked by ``severity`` (1-7; 3 is the milspec's
"light", 4 "moderate", 6 "severe"); in between it is interpolated. Scale lengths grow with
height up to 1750 ft.

The gusts draw from a generator of their own (``atmosphere/randomseed``, which makes FGWinds
build one instead of sharing the FDM's), so one scenario seed gives one gust history.
"""

from __future__ import annotations

from dataclasses import dataclass

from skysurf.units import FT_PER_M

__all__ = ["TURB_TYPES", "Turbulence"]

TURB_TYPES = {"milspec": 3, "tustin": 4}
"""The Dryden implementations of FGWinds by name, and their ``atmosphere/turb-type``."""


@dataclass(frozen=True)
class Turbulence:
    """One glider's turbulence: the model, its milspec severity, W20 and the gusts' seed."""

    model: str
    severity: int
    wind_at_20ft_mps: float
    seed: int

    def __post_init__(self) -> None:
        if self.model not in TURB_TYPES:
            raise ValueError(f"Turbulence: model must be one of {sorted(TURB_TYPES)}")
        if not 1 <= self.severity <= 7:
            raise ValueError(f"Turbulence: severity must lie in 1..7, got {self.severity}")
        if not self.wind_at_20ft_mps >= 0.0:
            raise ValueError("Turbulence: wind_at_20ft_mps must be >= 0")

    def properties(self) -> dict[str, float]:
        """The JSBSim properties to write once, the seed first (it rebuilds the generator)."""
        return {
            "atmosphere/randomseed": float(self.seed % 2**31),
            "atmosphere/turb-type": float(TURB_TYPES[self.model]),
            "atmosphere/turbulence/milspec/severity": float(self.severity),
            "atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps": self.wind_at_20ft_mps
            * FT_PER_M,
        }
