"""Fly a set of gliders through a thermal field: the inner two rates of the multi-rate loop.

Per wind tick (`wind_hz`): read every glider's position, evaluate the field once for all of
them (one vectorised call), write each glider's air-mass wind, then step each FDM
`fdm_hz / wind_hz` times. The wind is held between evaluations. Finiteness of the position
is checked every tick (it is read anyway); the full envelope guard runs at `check_hz`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from skysurf.errors import FDMDivergedError
from skysurf.fdm.glider import Glider
from skysurf.sim.rates import Rates
from skysurf.world.thermals import ThermalField


class FlightLoop:
    """Steps gliders and the wind field together at the configured rates."""

    def __init__(
        self,
        gliders: Sequence[Glider],
        field: ThermalField,
        rates: Rates | None = None,
        *,
        horizontal_wind_en_mps: tuple[float, float] = (0.0, 0.0),
        check_hz: int = 10,
    ):
        rates = rates or Rates()
        for g in gliders:
            if g.fdm_hz != rates.fdm_hz:
                raise ValueError(f"{g.name}: fdm_hz {g.fdm_hz} differs from the loop's")
        if rates.wind_hz % check_hz:
            raise ValueError(f"check_hz={check_hz} must divide wind_hz={rates.wind_hz}")
        self.gliders = list(gliders)
        self.field = field
        self.rates = rates
        self.wind_en_mps = horizontal_wind_en_mps
        self._k = rates.fdm_steps_per_wind
        self._check_every = rates.wind_hz // check_hz
        self.tick = 0
        self.active = [True] * len(self.gliders)
        self.updraft_mps = np.zeros(len(self.gliders))
        self._xs = np.zeros(len(self.gliders))
        self._ys = np.zeros(len(self.gliders))
        self._zs = np.zeros(len(self.gliders))
        self.diverged: dict[int, FDMDivergedError] = {}
        self.fdm_steps = 0  # glider-steps stepped so far (all active gliders)

    @property
    def t_s(self) -> float:
        return self.tick / self.rates.wind_hz

    def advance(self, n_ticks: int) -> None:
        """Run n wind ticks. A glider whose FDM diverges is retired and recorded."""
        gliders, active = self.gliders, self.active
        xs, ys, zs = self._xs, self._ys, self._zs
        we, wn = self.wind_en_mps
        k, hz, check_every = self._k, self.rates.wind_hz, self._check_every
        updraft = self.field.updraft_mps
        idx = range(len(gliders))
        steps = self.fdm_steps
        for _ in range(n_ticks):
            for i in idx:
                if active[i]:
                    xs[i], ys[i], zs[i] = gliders[i].position_m()
            w = updraft(xs, ys, self.tick / hz)
            full_check = self.tick % check_every == 0
            for i in idx:
                if not active[i]:
                    continue
                g = gliders[i]
                try:
                    if full_check:
                        g.check()
                    elif not math.isfinite(zs[i]):
                        raise FDMDivergedError(g.name, g.time_s, "state is not finite")
                except FDMDivergedError as exc:
                    self.retire(i, exc)
                    continue
                g.set_wind_enu(we, wn, float(w[i]))
                g.step(k)
                steps += k
            self.tick += 1
        self.updraft_mps = w if n_ticks else self.updraft_mps
        self.fdm_steps = steps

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
