"""The thermal lifecycle, common to every thermal model: phases and the factor tau(t).

tau is piecewise linear over formation, growing, maturity and fade-off in the ratio 1:2:5:2
of the thermal's life (the paper's "1 %, 2 %, 5 % and 2 %", read as a ratio): 0 -> 0.2 -> 1,
held at 1, then back to 0. A thermal's vertical wind is tau times its model's profile.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["PHASE_FRACTIONS", "ThermalPhase", "lifecycle_tau", "thermal_phase"]

FloatArray = NDArray[np.float64]


class ThermalPhase(enum.Enum):
    """Where a thermal is in its life; UNBORN and DEAD lie outside [birth, death)."""

    UNBORN = "unborn"
    FORMATION = "formation"
    GROWING = "growing"
    MATURITY = "maturity"
    FADE_OFF = "fade_off"
    DEAD = "dead"


_PHASE_RATIO = (1, 2, 5, 2)  # the paper's "1 %, 2 %, 5 % and 2 %", read as a ratio
_LIVE_PHASES = (
    ThermalPhase.FORMATION,
    ThermalPhase.GROWING,
    ThermalPhase.MATURITY,
    ThermalPhase.FADE_OFF,
)

PHASE_FRACTIONS: Mapping[ThermalPhase, float] = MappingProxyType(
    {p: r / sum(_PHASE_RATIO) for p, r in zip(_LIVE_PHASES, _PHASE_RATIO, strict=True)}
)
"""Fraction of a thermal's life spent in each live phase (0.1, 0.2, 0.5, 0.2), in order."""

# Phase boundaries as fractions of the life (0, 0.1, 0.3, 0.8, 1) and tau at each of them.
_PHASE_START_FRAC = tuple(sum(_PHASE_RATIO[:i]) / sum(_PHASE_RATIO) for i in range(5))
_TAU_KNOTS_FRAC = np.array(_PHASE_START_FRAC)
_TAU_KNOTS_VALUE = np.array([0.0, 0.2, 1.0, 1.0, 0.0])


def lifecycle_tau(age_s: ArrayLike, life_s: ArrayLike) -> FloatArray:
    """Lifecycle factor tau in [0, 1] of a thermal of age ``age_s`` and total life ``life_s``.

    Piecewise linear: 0 -> 0.2 over formation (10 % of life), 0.2 -> 1 over growing (20 %),
    1 over maturity (50 %), 1 -> 0 over fade-off (20 %); 0 before birth and after death.
    Broadcasts; ``life_s`` must be positive.
    """
    frac = np.asarray(age_s, dtype=float) / np.asarray(life_s, dtype=float)
    return np.interp(frac, _TAU_KNOTS_FRAC, _TAU_KNOTS_VALUE, left=0.0, right=0.0)


def thermal_phase(age_s: float, life_s: float) -> ThermalPhase:
    """Phase of a thermal of age ``age_s`` (s since birth) and life ``life_s`` (scalar)."""
    if age_s < 0.0:
        return ThermalPhase.UNBORN
    frac = age_s / life_s
    for phase, end_frac in zip(_LIVE_PHASES, _PHASE_START_FRAC[1:], strict=True):
        if frac < end_frac:
            return phase
    return ThermalPhase.DEAD


def _tau_scalar(age_s: float, life_s: float) -> float:
    """Plain-Python tau, written out phase by phase (the reference ``lifecycle_tau`` is tested
    against)."""
    phase = thermal_phase(age_s, life_s)
    if phase in (ThermalPhase.UNBORN, ThermalPhase.DEAD):
        return 0.0
    frac = age_s / life_s
    f1, f2, f3 = _PHASE_START_FRAC[1:4]
    if phase is ThermalPhase.FORMATION:
        return 0.2 * frac / f1
    if phase is ThermalPhase.GROWING:
        return 0.2 + 0.8 * (frac - f1) / (f2 - f1)
    if phase is ThermalPhase.MATURITY:
        return 1.0
    return 1.0 - (frac - f3) / (1.0 - f3)
