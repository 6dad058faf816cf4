"""A field of thermals: the sum of the live thermals' updrafts, in a vectorised and a scalar path.

The field is common to every thermal model (:mod:`.model`): it keeps the live set, applies
the lifecycle factor tau(t) and drifts each core with the horizontal wind; the model gives
the shape of one updraft. Frame and units: local flat-earth frame, x east, y north, metres;
times in seconds of simulated time; speeds in m/s.

Speed (``ThermalField.updraft_mps`` at 6 positions in the 6 h paper field, 598 thermals of
which 13 alive; timeit, Python 3.11, numpy 2.4): ~10 us per call without wind and ~11 us with
wind while the live set is unchanged (the usual case: it changes about every 18 s of simulated
time); ~19 us on a call that re-selects the live set; a 30 Hz sweep over the whole 6 h averages
~11 us per call. A ``HeldField`` hit costs ~0.5 us. The live set is cached with the time
interval over which it is valid, so the per-call cost does not grow with the total number of
thermals.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from skysurf.world._checks import check_finite as _check_finite
from skysurf.world.thermals.gedeon import GEDEON
from skysurf.world.thermals.lifecycle import _TAU_KNOTS_FRAC, _TAU_KNOTS_VALUE, _tau_scalar
from skysurf.world.thermals.model import ThermalModel, model_sink
from skysurf.world.thermals.thermal import Thermal

__all__ = ["HeldField", "ThermalField"]

FloatArray = NDArray[np.float64]


class ThermalField:
    """The vertical wind of a set of thermals: the sum of all live thermals' updrafts.

    ``model`` shapes each updraft (default: Gedeon, the paper's). Thermal parameters are held
    as numpy arrays sorted by birth. The live set and the time interval over which it stays
    unchanged are cached, so repeated calls at nearby times cost one interval check plus one
    vectorised (positions x live thermals) evaluation.
    """

    def __init__(
        self,
        thermals: Sequence[Thermal],
        wind_en_mps: tuple[float, float] = (0.0, 0.0),
        model: ThermalModel = GEDEON,
        *,
        lean_rise_mps: float | None = None,
        ground_alt_m: float = 0.0,
    ) -> None:
        ordered = sorted(thermals, key=lambda th: (th.birth_s, th.id))
        ids = [th.id for th in ordered]
        if len(set(ids)) != len(ids):
            raise ValueError("ThermalField: thermal ids must be unique")
        wind_e, wind_n = (float(v) for v in wind_en_mps)
        _check_finite("ThermalField", wind_east_mps=wind_e, wind_north_mps=wind_n)
        self._thermals = tuple(ordered)
        self._model = model
        self._far_s = float(model.far_s)
        self._sink = model_sink(model)  # a field-wide term (Allen's environmental sink) or None
        if lean_rise_mps is not None and not (math.isfinite(lean_rise_mps) and lean_rise_mps > 0):
            raise ValueError(f"ThermalField.lean_rise_mps must be > 0, got {lean_rise_mps!r}")
        # lean: the core at height h above ground sits wind * h / lean_rise_mps downwind of
        # its foot, i.e. the field at (x, y, z) is the unleaned field at (x, y) - that offset
        self._lean = None if lean_rise_mps is None else 1.0 / float(lean_rise_mps)
        self._ground_alt_m = float(ground_alt_m)
        self._wind_en_mps = (wind_e, wind_n)
        self._id = np.array(ids, dtype=np.int64)
        self._x0_m = np.array([th.x_m for th in ordered], dtype=float)
        self._y0_m = np.array([th.y_m for th in ordered], dtype=float)
        self._radius_m = np.array([th.radius_m for th in ordered], dtype=float)
        self._core_mps = np.array([th.core_mps for th in ordered], dtype=float)
        self._birth_s = np.array([th.birth_s for th in ordered], dtype=float)
        self._life_s = np.array([th.life_s for th in ordered], dtype=float)
        self._death_s = self._birth_s + self._life_s
        self._inv_r2 = 1.0 / np.square(self._radius_m)
        # Centre at t is x0 + w (t - birth) = (x0 - w birth) + w t: keep the t-free part.
        self._drifts = wind_e != 0.0 or wind_n != 0.0
        self._cx_ref_m = self._x0_m - wind_e * self._birth_s
        self._cy_ref_m = self._y0_m - wind_n * self._birth_s
        # All event times (births and deaths), sorted: the live set is constant in between.
        self._events_s = np.unique(np.concatenate([self._birth_s, self._death_s]))
        self._cache_lo_s = math.inf  # live set valid on [lo, hi)
        self._cache_hi_s = -math.inf
        self._cache_idx = np.empty(0, dtype=np.intp)
        self._cache_arrays: tuple[FloatArray, ...] = ()
        self._cache_rows: tuple[tuple[float, ...], ...] = ()
        self._amp_t_s = math.nan
        self._amp_sum = 0.0

    # -- container protocol ------------------------------------------------------------------
    @property
    def thermals(self) -> tuple[Thermal, ...]:
        """All thermals, sorted by birth."""
        return self._thermals

    @property
    def model(self) -> ThermalModel:
        """The thermal model that shapes every updraft of this field."""
        return self._model

    @property
    def has_sink(self) -> bool:
        """Whether the model adds a field-wide term (so a point far from every thermal may
        still see vertical wind)."""
        return self._sink is not None

    @property
    def wind_en_mps(self) -> tuple[float, float]:
        """Horizontal wind (east, north) the thermals drift with."""
        return self._wind_en_mps

    def __len__(self) -> int:
        return len(self._thermals)

    # -- live set ----------------------------------------------------------------------------
    def _select(self, t_s: float) -> None:
        """Select the thermals alive at ``t_s`` and cache them with the interval [lo, hi)
        between the surrounding birth/death events, over which the live set is unchanged."""
        idx = np.flatnonzero((self._birth_s <= t_s) & (t_s < self._death_s))
        k = int(np.searchsorted(self._events_s, t_s, side="right"))
        self._cache_lo_s = float(self._events_s[k - 1]) if k > 0 else -math.inf
        self._cache_hi_s = float(self._events_s[k]) if k < len(self._events_s) else math.inf
        self._cache_idx = idx
        self._amp_t_s = math.nan  # amplitude_sum_mps's one-entry cache
        inv_life = 1.0 / self._life_s[idx]
        self._cache_arrays = (
            self._cx_ref_m[idx],
            self._cy_ref_m[idx],
            self._inv_r2[idx],
            self._core_mps[idx],
            self._birth_s[idx] * inv_life,
            inv_life,
        )
        self._cache_rows = tuple(
            zip(
                self._cx_ref_m[idx].tolist(),
                self._cy_ref_m[idx].tolist(),
                self._inv_r2[idx].tolist(),
                self._core_mps[idx].tolist(),
                self._birth_s[idx].tolist(),
                self._life_s[idx].tolist(),
                (math.sqrt(self._far_s) * self._radius_m[idx]).tolist(),  # reach of the updraft
                strict=True,
            )
        )

    def lean_offset_m(self, z_m: float) -> tuple[float, float]:
        """How far downwind (east, north) the cores sit at altitude ``z_m`` (0 without lean)."""
        if self._lean is None:
            return (0.0, 0.0)
        k = max(z_m - self._ground_alt_m, 0.0) * self._lean
        return (self._wind_en_mps[0] * k, self._wind_en_mps[1] * k)

    def live(self, t_s: float) -> list[Thermal]:
        """Thermals alive at ``t_s``, in birth order."""
        if not self._cache_lo_s <= t_s < self._cache_hi_s:
            self._select(t_s)
        return [self._thermals[i] for i in self._cache_idx]

    # -- evaluation --------------------------------------------------------------------------
    def updraft_mps(
        self, x_m: ArrayLike, y_m: ArrayLike, t_s: float, z_m: ArrayLike | None = None
    ) -> FloatArray:
        """Vertical wind (m/s, up positive) at positions (``x_m``, ``y_m``) at time ``t_s``.

        Sum over all live thermals in one vectorised (positions x live thermals) evaluation;
        the result has the broadcast shape of ``x_m`` and ``y_m``. ``z_m`` (altitudes, same
        shape) is passed to the model; the default model ignores it.
        """
        x = np.asarray(x_m, dtype=float)
        y = np.asarray(y_m, dtype=float)
        if x.shape != y.shape:
            x, y = np.broadcast_arrays(x, y)
        if not self._cache_lo_s <= t_s < self._cache_hi_s:
            self._select(t_s)
        if self._cache_idx.size == 0:
            return np.zeros(x.shape)
        if self._sink is not None:
            z = None if z_m is None else np.broadcast_to(np.asarray(z_m, dtype=float), x.shape)
            sink = self._sink(self.amplitude_sum_mps(t_s), x, y, z)
            return self._updraft_mps(x, y, t_s, z_m) + sink
        return self._updraft_mps(x, y, t_s, z_m)

    def _updraft_mps(
        self, x: FloatArray, y: FloatArray, t_s: float, z_m: ArrayLike | None
    ) -> FloatArray:
        """The sum of the live thermals' updrafts (the live set selected for ``t_s``)."""
        cx, cy, inv_r2, core, birth_over_life, inv_life = self._cache_arrays
        if self._lean is not None and z_m is not None:
            h = np.maximum(
                np.broadcast_to(np.asarray(z_m, dtype=float), x.shape) - self._ground_alt_m, 0.0
            )
            x = x - self._wind_en_mps[0] * self._lean * h
            y = y - self._wind_en_mps[1] * self._lean * h
        amp = core * np.interp(
            t_s * inv_life - birth_over_life, _TAU_KNOTS_FRAC, _TAU_KNOTS_VALUE, 0.0, 0.0
        )
        if self._drifts:
            cx = cx + self._wind_en_mps[0] * t_s
            cy = cy + self._wind_en_mps[1] * t_s
        dx = x.reshape(-1, 1) - cx
        dy = y.reshape(-1, 1) - cy
        dx *= dx
        dy *= dy
        dx += dy
        dx *= inv_r2  # s = r^2 / radius^2, in place
        z = None if z_m is None else np.broadcast_to(np.asarray(z_m, dtype=float), x.shape)
        profile = self._model.profile(dx, None if z is None else z.reshape(-1, 1))
        return (profile @ amp).reshape(x.shape)

    def amplitude_sum_mps(self, t_s: float) -> float:
        """Sum of the live thermals' amplitudes tau(t) core at ``t_s`` (the flux a field-wide
        sink balances)."""
        if not self._cache_lo_s <= t_s < self._cache_hi_s:
            self._select(t_s)
        if self._cache_idx.size == 0:
            return 0.0
        if t_s == self._amp_t_s:
            return self._amp_sum
        _, _, _, core, birth_over_life, inv_life = self._cache_arrays
        tau = np.interp(
            t_s * inv_life - birth_over_life, _TAU_KNOTS_FRAC, _TAU_KNOTS_VALUE, 0.0, 0.0
        )
        self._amp_t_s, self._amp_sum = t_s, float(core @ tau)
        return self._amp_sum

    def updraft_at_mps(self, x_m: float, y_m: float, t_s: float, z_m: float | None = None) -> float:
        """Vertical wind at one position: the loop's fast path, in plain Python.

        The live set is cached as plain tuples; a thermal farther than sqrt(far_s) radii is
        skipped, where the model's term is negligible (for Gedeon below 3e-12 of its core).
        Touching little memory matters: heavy work between FDM steps evicts JSBSim's working
        set from the CPU caches and slows JSBSim itself (measured: about 2x).
        """
        if not self._cache_lo_s <= t_s < self._cache_hi_s:
            self._select(t_s)
        return self.updraft_rows_mps(self._cache_rows, x_m, y_m, t_s, z_m)

    def near_rows(
        self, x_m: float, y_m: float, t_s: float, margin_m: float, z_m: float | None = None
    ) -> tuple:
        """Live thermals whose updraft can reach within `margin_m` of a point (for a short
        window of `updraft_rows_mps` calls): beyond sqrt(far_s) radii plus the margin a
        thermal contributes nothing. A thermal born inside the window starts at tau = 0.
        With lean, ``z_m`` places the cores, and the margin grows by the lean a climb or
        descent over it can add."""
        if not self._cache_lo_s <= t_s < self._cache_hi_s:
            self._select(t_s)
        we, wn = self._wind_en_mps
        x = x_m - we * t_s
        y = y_m - wn * t_s
        if self._lean is not None and z_m is not None:
            ex, ey = self.lean_offset_m(z_m)
            x, y = x - ex, y - ey
            margin_m += margin_m * math.hypot(we, wn) * self._lean
        return tuple(
            row
            for row in self._cache_rows
            if (x - row[0]) ** 2 + (y - row[1]) ** 2 < (row[6] + margin_m) ** 2
        )

    def updraft_rows_mps(
        self, rows: tuple, x_m: float, y_m: float, t_s: float, z_m: float | None = None
    ) -> float:
        """`updraft_at_mps` restricted to `rows` from `near_rows`."""
        we, wn = self._wind_en_mps
        px, py = x_m, y_m  # where the cores are looked for (leaned)
        if self._lean is not None and z_m is not None:
            ex, ey = self.lean_offset_m(z_m)
            px, py = x_m - ex, y_m - ey
        far_s = self._far_s
        contribution = self._model.contribution_mps
        total = 0.0
        for cx, cy, inv_r2, core, birth, life, _reach in rows:
            dx = px - cx - we * t_s
            dy = py - cy - wn * t_s
            s = (dx * dx + dy * dy) * inv_r2
            if s < far_s:
                total += contribution(_tau_scalar(t_s - birth, life) * core, s, z_m)
        if self._sink is not None:
            total += float(self._sink(self.amplitude_sum_mps(t_s), x_m, y_m, z_m))
        return total

    def updraft_scalar_mps(
        self, x_m: float, y_m: float, t_s: float, z_m: float | None = None
    ) -> float:
        """Plain-Python reference of ``updraft_mps`` at one position (used by tests)."""
        total = 0.0
        ex, ey = (0.0, 0.0) if z_m is None else self.lean_offset_m(z_m)
        for th in self._thermals:
            if not th.is_alive(t_s):
                continue
            cx, cy = th.centre_at(t_s, self._wind_en_mps)
            s = ((x_m - ex - cx) ** 2 + (y_m - ey - cy) ** 2) / th.radius_m**2
            tau = _tau_scalar(t_s - th.birth_s, th.life_s)
            total += self._model.contribution_mps(tau * th.core_mps, s, z_m)
        if self._sink is not None:
            amp = sum(th.tau_at(t_s) * th.core_mps for th in self._thermals if th.is_alive(t_s))
            total += float(self._sink(amp, x_m, y_m, z_m))
        return total


class HeldField:
    """A field sampled at its own rate ``wind_hz`` and held in between (zero-order hold).

    ``sample`` re-evaluates the wrapped field only when ``t_s`` falls in a different tick
    ``floor(t_s * wind_hz)`` than the last evaluation (or the number of positions changed);
    otherwise it returns the held values. Ticks are compared as integers; a relative slack
    of 1e-9 tick absorbs the round-off of times computed as ``step * dt``.
    """

    _TICK_SLACK = 1e-9

    def __init__(self, field: ThermalField, wind_hz: float) -> None:
        if not (math.isfinite(wind_hz) and wind_hz > 0.0):
            raise ValueError(f"HeldField.wind_hz must be a positive number, got {wind_hz!r}")
        self._field = field
        self._wind_hz = float(wind_hz)
        self._tick: int | None = None
        self._held: FloatArray | None = None
        self._shapes: tuple[tuple[int, ...], tuple[int, ...]] | None = None

    @property
    def field(self) -> ThermalField:
        """The wrapped field."""
        return self._field

    @property
    def wind_hz(self) -> float:
        """Evaluation rate of the held field."""
        return self._wind_hz

    @property
    def evaluated_tick(self) -> int | None:
        """Tick index of the last evaluation (None before the first)."""
        return self._tick

    def tick_index(self, t_s: float) -> int:
        """Index of the 1/wind_hz tick that contains ``t_s``."""
        return math.floor(t_s * self._wind_hz + self._TICK_SLACK)

    def sample(self, x_m: ArrayLike, y_m: ArrayLike, t_s: float) -> FloatArray:
        """Field values at the positions, re-evaluated at most once per tick (read-only)."""
        tick = self.tick_index(t_s)
        shapes = (np.shape(x_m), np.shape(y_m))
        held = self._held
        if held is None or tick != self._tick or shapes != self._shapes:
            held = self._field.updraft_mps(x_m, y_m, t_s)
            held.flags.writeable = False
            self._held = held
            self._tick = tick
            self._shapes = shapes
        return held
