"""Thermal updrafts: the Gedeon model, the thermal lifecycle, a field of thermals and a spawner.

The paper's world (skysurf paper Sec. 3 and 5; reading notes sec. 3 "World"): each thermal is
a Gedeon updraft ``w = tau(t) * V_w0 * exp(-r^2/r_w^2) * (1 - r^2/r_w^2)`` with
``r^2 = dx^2 + dy^2`` (the printed minus sign is a typo), centred at a point that drifts with
the horizontal wind, and a lifecycle ``tau`` that is piecewise linear over formation, growing,
maturity and fade-off in the ratio 1:2:5:2 of the thermal's life. Thermals are born by a
Poisson process over the region of interest and the spawner is pre-warmed, so the field is
already stationary at t = 0.

Frame and units: local flat-earth frame, x east, y north, metres; times in seconds of
simulated time; speeds in m/s. Randomness only through a caller's ``numpy.random.Generator``.

Speed (``ThermalField.updraft_mps`` at 6 positions in the 6 h paper field, 598 thermals of
which 13 alive; timeit, Python 3.11, numpy 2.4, development container): ~10 us per call
without wind and ~11 us with wind while the live set is unchanged (the usual case: it changes
about every 18 s of simulated time); ~19 us on a call that re-selects the live set; a 30 Hz
sweep over the whole 6 h averages ~11 us per call. A ``HeldField`` hit costs ~0.5 us. The live
set is cached with the time interval over which it is valid, so the per-call cost does not
grow with the total number of thermals.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from skysurf.world._checks import check_finite as _check_finite
from skysurf.world._checks import prewarmed_births

__all__ = [
    "PHASE_FRACTIONS",
    "HeldField",
    "Thermal",
    "ThermalField",
    "ThermalPhase",
    "ThermalSpawnConfig",
    "gedeon_updraft_mps",
    "lifecycle_tau",
    "mature_thermal",
    "spawn_thermals",
    "thermal_phase",
]

FloatArray = NDArray[np.float64]


# --------------------------------------------------------------------------------------------
# Gedeon updraft and lifecycle
# --------------------------------------------------------------------------------------------


def gedeon_updraft_mps(r_m: ArrayLike, radius_m: ArrayLike, core_mps: ArrayLike) -> FloatArray:
    """Gedeon updraft at distance ``r_m`` from the core: V_w0 exp(-r^2/r_w^2) (1 - r^2/r_w^2).

    V_w0 (``core_mps``) at the core, 0 at r = r_w (``radius_m``), a sink ring with its minimum
    -V_w0 exp(-2) at r = sqrt(2) r_w, and zero net flux over the plane. Broadcasts.
    """
    r = np.asarray(r_m, dtype=float)
    s = (r * r) / np.square(np.asarray(radius_m, dtype=float))
    return np.asarray(core_mps, dtype=float) * np.exp(-s) * (1.0 - s)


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


# --------------------------------------------------------------------------------------------
# One thermal
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Thermal:
    """One thermal: Gedeon updraft of radius r_w and core V_w0 with a lifecycle.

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


# --------------------------------------------------------------------------------------------
# A field of thermals
# --------------------------------------------------------------------------------------------


_FAR_S = 30.0  # (r / r_w)^2 beyond which a thermal's updraft is taken as zero


class ThermalField:
    """The vertical wind of a set of thermals: the sum of all live thermals' updrafts.

    Thermal parameters are held as numpy arrays sorted by birth. The live set and the time
    interval over which it stays unchanged are cached, so repeated calls at nearby times
    cost one interval check plus one vectorised (positions x live thermals) evaluation.
    """

    def __init__(
        self,
        thermals: Sequence[Thermal],
        wind_en_mps: tuple[float, float] = (0.0, 0.0),
    ) -> None:
        ordered = sorted(thermals, key=lambda th: (th.birth_s, th.id))
        ids = [th.id for th in ordered]
        if len(set(ids)) != len(ids):
            raise ValueError("ThermalField: thermal ids must be unique")
        wind_e, wind_n = (float(v) for v in wind_en_mps)
        _check_finite("ThermalField", wind_east_mps=wind_e, wind_north_mps=wind_n)
        self._thermals = tuple(ordered)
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

    # -- container protocol ------------------------------------------------------------------
    @property
    def thermals(self) -> tuple[Thermal, ...]:
        """All thermals, sorted by birth."""
        return self._thermals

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
                (math.sqrt(_FAR_S) * self._radius_m[idx]).tolist(),  # reach of the updraft
                strict=True,
            )
        )

    def live(self, t_s: float) -> list[Thermal]:
        """Thermals alive at ``t_s``, in birth order."""
        if not self._cache_lo_s <= t_s < self._cache_hi_s:
            self._select(t_s)
        return [self._thermals[i] for i in self._cache_idx]

    # -- evaluation --------------------------------------------------------------------------
    def updraft_mps(self, x_m: ArrayLike, y_m: ArrayLike, t_s: float) -> FloatArray:
        """Vertical wind (m/s, up positive) at positions (``x_m``, ``y_m``) at time ``t_s``.

        Sum over all live thermals in one vectorised (positions x live thermals) evaluation;
        the result has the broadcast shape of ``x_m`` and ``y_m``.
        """
        x = np.asarray(x_m, dtype=float)
        y = np.asarray(y_m, dtype=float)
        if x.shape != y.shape:
            x, y = np.broadcast_arrays(x, y)
        if not self._cache_lo_s <= t_s < self._cache_hi_s:
            self._select(t_s)
        if self._cache_idx.size == 0:
            return np.zeros(x.shape)
        cx, cy, inv_r2, core, birth_over_life, inv_life = self._cache_arrays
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
        dx *= inv_r2  # s = r^2 / r_w^2, in place
        return ((np.exp(-dx) * (1.0 - dx)) @ amp).reshape(x.shape)

    def updraft_at_mps(self, x_m: float, y_m: float, t_s: float) -> float:
        """Vertical wind at one position: the loop's fast path, in plain Python.

        The live set is cached as plain tuples; a thermal farther than sqrt(30) radii is
        skipped, where its Gedeon term is below 3e-12 of its core (exact for any purpose).
        Touching little memory matters: heavy work between FDM steps evicts JSBSim's working
        set from the CPU caches and slows JSBSim itself (measured: about 2x).
        """
        if not self._cache_lo_s <= t_s < self._cache_hi_s:
            self._select(t_s)
        return self.updraft_rows_mps(self._cache_rows, x_m, y_m, t_s)

    def near_rows(self, x_m: float, y_m: float, t_s: float, margin_m: float) -> tuple:
        """Live thermals whose updraft can reach within `margin_m` of a point (for a short
        window of `updraft_rows_mps` calls): beyond sqrt(30) radii plus the margin a
        thermal contributes nothing. A thermal born inside the window starts at tau = 0."""
        if not self._cache_lo_s <= t_s < self._cache_hi_s:
            self._select(t_s)
        we, wn = self._wind_en_mps
        x = x_m - we * t_s
        y = y_m - wn * t_s
        return tuple(
            row
            for row in self._cache_rows
            if (x - row[0]) ** 2 + (y - row[1]) ** 2 < (row[6] + margin_m) ** 2
        )

    def updraft_rows_mps(self, rows: tuple, x_m: float, y_m: float, t_s: float) -> float:
        """`updraft_at_mps` restricted to `rows` from `near_rows`."""
        we, wn = self._wind_en_mps
        total = 0.0
        for cx, cy, inv_r2, core, birth, life, _reach in rows:
            dx = x_m - cx - we * t_s
            dy = y_m - cy - wn * t_s
            s = (dx * dx + dy * dy) * inv_r2
            if s < _FAR_S:
                total += _tau_scalar(t_s - birth, life) * core * math.exp(-s) * (1.0 - s)
        return total

    def updraft_scalar_mps(self, x_m: float, y_m: float, t_s: float) -> float:
        """Plain-Python reference of ``updraft_mps`` at one position (used by tests)."""
        total = 0.0
        for th in self._thermals:
            if not th.is_alive(t_s):
                continue
            cx, cy = th.centre_at(t_s, self._wind_en_mps)
            s = ((x_m - cx) ** 2 + (y_m - cy) ** 2) / th.radius_m**2
            tau = _tau_scalar(t_s - th.birth_s, th.life_s)
            total += tau * th.core_mps * math.exp(-s) * (1.0 - s)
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


# --------------------------------------------------------------------------------------------
# Spawner
# --------------------------------------------------------------------------------------------

# The paper has 598 thermals over 6 h in 6 km x 6 km. With pre-warming, the thermals whose
# life overlaps [0, T] are those born in [-life, T], so the expected count is
# rate * area * (T + mean life) = rate * 36 km2 * (6 h + 480 s) -> rate = 2.708 / km2 / h;
# the mean number alive is then rate * area * mean life = 13.0.
_PAPER_RATE_PER_KM2_H = 598.0 / (36.0 * (6.0 + 480.0 / 3600.0))


@dataclass(frozen=True)
class ThermalSpawnConfig:
    """Parameters of the thermal birth process (defaults: the paper scenario).

    Thermals are born by a Poisson process of ``rate_per_km2_h`` per km2 per hour over the
    region [x_min_m, x_max_m] x [y_min_m, y_max_m], with uniform radius, core strength and
    life in the given ranges. If ``min_separation_m`` > 0, a candidate centre closer than
    that to a thermal alive at its birth is redrawn, up to ``max_placement_tries`` draws in
    all; a candidate that never fits is dropped.
    """

    x_min_m: float = 0.0
    y_min_m: float = 0.0
    x_max_m: float = 6000.0
    y_max_m: float = 6000.0
    life_min_s: float = 360.0
    life_max_s: float = 600.0
    radius_min_m: float = 50.0
    radius_max_m: float = 100.0
    core_min_mps: float = 0.1
    core_max_mps: float = 4.0
    rate_per_km2_h: float = _PAPER_RATE_PER_KM2_H
    min_separation_m: float = 0.0
    max_placement_tries: int = 20

    def __post_init__(self) -> None:
        name = type(self).__name__
        floats = {k: getattr(self, k) for k in self.__dataclass_fields__}
        del floats["max_placement_tries"]
        _check_finite(name, **floats)

        def fail(field: str, rule: str) -> None:
            raise ValueError(f"{name}.{field} {rule}")

        for lo, hi in (
            ("x_min_m", "x_max_m"),
            ("y_min_m", "y_max_m"),
        ):
            if not getattr(self, lo) < getattr(self, hi):
                fail(lo, f"({getattr(self, lo)}) must be < {hi} ({getattr(self, hi)})")
        for lo, hi in (
            ("life_min_s", "life_max_s"),
            ("radius_min_m", "radius_max_m"),
            ("core_min_mps", "core_max_mps"),
        ):
            if not getattr(self, lo) <= getattr(self, hi):
                fail(lo, f"({getattr(self, lo)}) must be <= {hi} ({getattr(self, hi)})")
        if not self.life_min_s > 0.0:
            fail("life_min_s", f"({self.life_min_s}) must be > 0")
        if not self.radius_min_m > 0.0:
            fail("radius_min_m", f"({self.radius_min_m}) must be > 0")
        if not self.core_min_mps >= 0.0:
            fail("core_min_mps", f"({self.core_min_mps}) must be >= 0")
        if not self.rate_per_km2_h >= 0.0:
            fail("rate_per_km2_h", f"({self.rate_per_km2_h}) must be >= 0")
        if not self.min_separation_m >= 0.0:
            fail("min_separation_m", f"({self.min_separation_m}) must be >= 0")
        tries = self.max_placement_tries
        if isinstance(tries, bool) or not isinstance(tries, int) or tries < 1:
            fail("max_placement_tries", f"({tries!r}) must be an integer >= 1")

    @property
    def area_km2(self) -> float:
        """Area of the spawn region."""
        return (self.x_max_m - self.x_min_m) * (self.y_max_m - self.y_min_m) / 1e6

    @property
    def mean_alive(self) -> float:
        """Expected number of thermals alive at any time (without separation rejections)."""
        mean_life_s = 0.5 * (self.life_min_s + self.life_max_s)
        return self.rate_per_km2_h * self.area_km2 * mean_life_s / 3600.0

    def expected_count(self, duration_s: float) -> float:
        """Expected number of thermals whose life overlaps [0, duration_s]."""
        mean_life_s = 0.5 * (self.life_min_s + self.life_max_s)
        return self.rate_per_km2_h * self.area_km2 * (duration_s + mean_life_s) / 3600.0


def spawn_thermals(
    config: ThermalSpawnConfig,
    duration_s: float,
    rng: np.random.Generator,
    *,
    wind_en_mps: tuple[float, float] = (0.0, 0.0),
) -> list[Thermal]:
    """Thermals whose life overlaps [0, duration_s], from a pre-warmed Poisson birth process.

    Births run from -life_max_s (so the field is stationary at t = 0) to duration_s; ids are
    1..N in birth order. The same generator state gives bit-identical output. ``wind_en_mps``
    is used only by the separation check, to compare a candidate with drifted centres.
    """
    if not isinstance(rng, np.random.Generator):
        raise TypeError("spawn_thermals: rng must be a numpy.random.Generator")
    if not (math.isfinite(duration_s) and duration_s > 0.0):
        raise ValueError(f"spawn_thermals: duration_s must be > 0, got {duration_s!r}")
    c = config
    n, birth_s, life_s = prewarmed_births(
        rng, c.rate_per_km2_h, c.area_km2, duration_s, c.life_min_s, c.life_max_s
    )
    radius_m = rng.uniform(c.radius_min_m, c.radius_max_m, n)
    core_mps = rng.uniform(c.core_min_mps, c.core_max_mps, n)
    x_m = rng.uniform(c.x_min_m, c.x_max_m, n)
    y_m = rng.uniform(c.y_min_m, c.y_max_m, n)
    keep = birth_s + life_s > 0.0
    if c.min_separation_m > 0.0:
        keep &= _separate(c, birth_s, life_s, x_m, y_m, rng, wind_en_mps)
    out: list[Thermal] = []
    for i in np.flatnonzero(keep):
        out.append(
            Thermal(
                id=len(out) + 1,
                x_m=float(x_m[i]),
                y_m=float(y_m[i]),
                radius_m=float(radius_m[i]),
                core_mps=float(core_mps[i]),
                birth_s=float(birth_s[i]),
                life_s=float(life_s[i]),
            )
        )
    return out


def _separate(
    c: ThermalSpawnConfig,
    birth_s: FloatArray,
    life_s: FloatArray,
    x_m: FloatArray,
    y_m: FloatArray,
    rng: np.random.Generator,
    wind_en_mps: tuple[float, float],
) -> NDArray[np.bool_]:
    """Redraw (in place) centres too close to an accepted thermal alive at the candidate's
    birth; return the mask of accepted candidates (False: no fit within the tries)."""
    we, wn = wind_en_mps
    accepted = np.zeros(len(birth_s), dtype=bool)
    death_s = birth_s + life_s
    sep2 = c.min_separation_m**2
    for i in range(len(birth_s)):
        others = np.flatnonzero(accepted[:i] & (death_s[:i] > birth_s[i]))
        dt = birth_s[i] - birth_s[others]
        ox = x_m[others] + we * dt
        oy = y_m[others] + wn * dt
        for attempt in range(c.max_placement_tries):
            if attempt > 0:
                x_m[i] = rng.uniform(c.x_min_m, c.x_max_m)
                y_m[i] = rng.uniform(c.y_min_m, c.y_max_m)
            if others.size == 0 or np.min((ox - x_m[i]) ** 2 + (oy - y_m[i]) ** 2) >= sep2:
                accepted[i] = True
                break
    return accepted
