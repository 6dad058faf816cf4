"""Fly a set of gliders through a thermal field: the inner two rates of the multi-rate loop.

Per wind tick (`wind_hz`) and glider: read its position, evaluate the field there, write its
air-mass wind, step its FDM `fdm_hz / wind_hz` times; the wind is held in between. Gliders
are independent within one `advance` call, so each flies all of the call's ticks in turn.
The altitude is range-checked every tick (it is read anyway, and NaN fails the check); the
full envelope guard runs after each glider's ticks, before guidance reads its state.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from skysurf.errors import FDMDivergedError
from skysurf.fdm.glider import ALT_RANGE_M, Glider
from skysurf.interfaces.rates import Rates
from skysurf.world.thermals import ThermalField

MAX_GROUND_SPEED_MPS = 60.0  # bound on how far a glider moves within one advance() call


class FlightLoop:
    """Steps gliders and the wind field together at the configured rates."""

    def __init__(
        self,
        gliders: Sequence[Glider],
        field: ThermalField,
        rates: Rates | None = None,
        *,
        horizontal_wind_en_mps: tuple[float, float] = (0.0, 0.0),
    ):
        rates = rates or Rates()
        for g in gliders:
            if g.fdm_hz != rates.fdm_hz:
                raise ValueError(f"{g.name}: fdm_hz {g.fdm_hz} differs from the loop's")
        self.gliders = list(gliders)
        self.field = field
        self.rates = rates
        self.wind_en_mps = horizontal_wind_en_mps
        self._k = rates.fdm_steps_per_wind
        self.tick = 0
        self.active = [True] * len(self.gliders)
        self.updraft_mps = np.zeros(len(self.gliders))  # at each glider's last tick
        self._xs = np.zeros(len(self.gliders))
        self._ys = np.zeros(len(self.gliders))
        self._zs = np.zeros(len(self.gliders))
        self.diverged: dict[int, FDMDivergedError] = {}
        self.fdm_steps = 0  # glider-steps stepped so far (all active gliders)

    @property
    def t_s(self) -> float:
        return self.tick / self.rates.wind_hz

    def advance(self, n_ticks: int, after_glider: Callable[[int], None] | None = None) -> None:
        """Run n wind ticks. A glider whose FDM diverges is retired and recorded.

        Glider-major: each glider flies all n ticks before the next one starts (they do
        not interact within a call; the caller's guidance runs between calls). Per tick its
        position is read, the field evaluated there (over the thermals within reach of the
        glider at the call's start, `near_rows`), the wind written and
        the FDM stepped fdm_hz / wind_hz times. Keeping the Python work between FDM steps
        small keeps JSBSim's working set in the CPU caches. `after_glider(i)`, if given, runs
        right after glider i's ticks (the mission runs that glider's guidance there, while
        its FDM is still warm in the caches).
        """
        hz, k = self.rates.wind_hz, self._k
        alt_lo, alt_hi = ALT_RANGE_M
        field = self.field
        updraft = field.updraft_rows_mps
        sink = field.has_sink  # a field-wide term: evaluate even far from every thermal
        we, wn = self.wind_en_mps
        # thermals that can matter during this call: within reach of the glider's start
        margin_m = MAX_GROUND_SPEED_MPS * (n_ticks + 1) / hz
        t0 = self.tick
        for i, g in enumerate(self.gliders):
            if not self.active[i]:
                continue
            position = g.position_m
            set_wind = g.set_wind_enu
            step = g.step
            x, y, z = position()
            rows = field.near_rows(x, y, t0 / hz, margin_m, z)
            w = 0.0
            try:
                for tick in range(t0, t0 + n_ticks):
                    x, y, z = position()
                    if not alt_lo <= z <= alt_hi:  # also false for NaN
                        raise FDMDivergedError(g.name, g.time_s, f"altitude {z:.3g} m")
                    w = updraft(rows, x, y, tick / hz, z) if rows or sink else 0.0
                    set_wind(we, wn, w)
                    step(k)
                    self.fdm_steps += k
                g.check()  # the full envelope guard, before anyone reads this state
            except FDMDivergedError as exc:
                self.retire(i, exc)
            self._xs[i], self._ys[i], self._zs[i] = x, y, z
            self.updraft_mps[i] = w
            if after_glider is not None and self.active[i]:
                after_glider(i)
        self.tick = t0 + n_ticks

    @property
    def positions_m(self) -> np.ndarray:
        """Positions (x, y, alt) read at the start of the last tick, one row per glider."""
        return np.column_stack([self._xs, self._ys, self._zs])

    def retire(self, index: int, reason: FDMDivergedError) -> None:
        """Stop stepping a glider whose FDM diverged and keep the reason."""
        self.active[index] = False
        self.diverged[index] = reason

    def retire_quietly(self, index: int) -> None:
        """Stop stepping a glider that ended its mission (e.g. at its battery reserve)."""
        self.active[index] = False
