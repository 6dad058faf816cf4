"""Alg. 1's thresholds: what the brain decides by, and the one place their defaults are written.

The scenario schema's [soaring] section takes its defaults from here, the mission builds one
:class:`Thresholds` per glider from that section, and the manager's and the strategies' rules
read the same fields, so each number (Z = 400 m, the 20 % reserve, ...) is written once.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

__all__ = ["Thresholds"]


@dataclass(frozen=True)
class Thresholds:
    """Alg. 1's thresholds (SI), from the scenario's [soaring] section; the defaults are the
    paper's values or skysurf's where the paper is silent (docs/design.md)."""

    z_min_m: float = 200.0
    z_m: float = 400.0
    z_max_m: float = 1000.0
    delta_map_m: float = 1500.0
    delta_l_s: float = 120.0
    w_c_min_mps: float = 0.5
    reserve_frac: float = 0.2
    first_turn_timeout_s: float = 60.0
    weak_window_s: float = 30.0
    chase_timeout_s: float = 180.0
    arrive_m: float = 60.0
    # go to a mapped lift above Z only for at least this expected altitude gain (our decision)
    mapped_lift_min_gain_m: float = 150.0

    @classmethod
    def from_section(cls, soaring: Any) -> Thresholds:
        """The thresholds a scenario's [soaring] section sets (every field of the same name);
        the others keep their defaults."""
        return cls(
            **{f.name: getattr(soaring, f.name) for f in fields(cls) if hasattr(soaring, f.name)}
        )
