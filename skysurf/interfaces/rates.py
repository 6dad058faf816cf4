"""The loop's rates: FDM, wind field, guidance and decisions, checked to divide evenly."""

from __future__ import annotations

import itertools
from dataclasses import dataclass


@dataclass(frozen=True)
class Rates:
    """Loop rates in Hz. Each slower rate must divide the one above it evenly."""

    fdm_hz: int = 120
    wind_hz: int = 30
    guidance_hz: int = 10
    decision_hz: int = 1

    def __post_init__(self) -> None:
        chain = [
            ("fdm_hz", self.fdm_hz),
            ("wind_hz", self.wind_hz),
            ("guidance_hz", self.guidance_hz),
            ("decision_hz", self.decision_hz),
        ]
        for name, hz in chain:
            if not isinstance(hz, int) or hz <= 0:
                raise ValueError(f"{name} must be a positive integer, got {hz!r}")
        for (fast_name, fast), (slow_name, slow) in itertools.pairwise(chain):
            if slow > fast or fast % slow:
                raise ValueError(f"{slow_name}={slow} must divide {fast_name}={fast} evenly")

    @property
    def fdm_steps_per_wind(self) -> int:
        return self.fdm_hz // self.wind_hz

    @property
    def wind_ticks_per_guidance(self) -> int:
        return self.wind_hz // self.guidance_hz

    @property
    def guidance_ticks_per_decision(self) -> int:
        return self.guidance_hz // self.decision_hz
