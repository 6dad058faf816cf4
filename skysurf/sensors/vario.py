"""The total-energy variometer and the lift detector (Eq. energy; Alg. 1 eta_lift).

Total energy per unit weight (an "energy height", m): E = V_a^2 / (2 g) + z. Its rates, with
the printed typos of Eq. energy corrected:

    dE/dt   = V_a dV_a/dt / g + dz/dt                                   (m/s)
    d2E/dt2 = ((dV_a/dt)^2 + V_a d2V_a/dt2) / g + d2z/dt2               (m/s^2)

The vario reads only the glider's own state (true airspeed and altitude from its FDM), never
the world. In still air dE/dt is minus the glider's sink rate; in a thermal it rises by the
air-mass lift, whatever the pilot does with speed (a pull-up trades speed for height and
leaves E unchanged, which is why the energy compensation matters).

Filter (``TotalEnergyVario``), documented because guidance tunes against it: at each sample
k, E_k is formed from (tas, alt); the raw rate is the backward difference
d_k = (E_k - E_{k-1}) / dt_k; it is smoothed by a first-order low-pass (exponential smoothing,
the exact discretisation of 1 / (tau s + 1)) e_dot_k = e_dot_{k-1} + a (d_k - e_dot_{k-1}),
a = 1 - exp(-dt_k / tau). E_ddot is the same: the backward difference of the smoothed e_dot,
smoothed by a second low-pass of the same tau. Both are exact in steady state: a constant
dE/dt (a steady climb) reads exactly, and a ramp of dE/dt reads with a constant delay
(``lag_s``, about tau) on e_dot while e_ddot reads its slope exactly. The first sample
initialises E only (readings 0); the second initialises e_dot to its raw difference (no
start-up transient from zero). Deterministic, pure Python, about 1-2 us per update.

``LiftDetector``: lift is met when the netto reading, e_dot plus the expected still-air sink
of the glider's own polar at its airspeed and bank (sink positive down), exceeds a threshold
(default 0.3 m/s) continuously for a window (default 2 s). The polar
is a callable given to the detector, or the caller passes netto itself.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

from skysurf.units import G_MPS2

__all__ = [
    "LiftDetector",
    "LiftReading",
    "TotalEnergyVario",
    "VarioReading",
    "energy_accel_mps2",
    "energy_height_m",
    "energy_rate_mps",
]

# Slack on the time comparisons of the detector window (samples at k * dt in floating point).
_TIME_SLACK_S = 1e-9


# --------------------------------------------------------------------------------------------
# Eq. energy (corrected), analytic forms
# --------------------------------------------------------------------------------------------


def energy_height_m(tas_mps: float, alt_m: float) -> float:
    """Total energy per unit weight E = V_a^2 / (2 g) + z (m)."""
    return tas_mps * tas_mps / (2.0 * G_MPS2) + alt_m


def energy_rate_mps(tas_mps: float, tas_dot_mps2: float, climb_mps: float) -> float:
    """dE/dt = V_a dV_a/dt / g + dz/dt (m/s), with ``climb_mps`` = dz/dt (up positive)."""
    return tas_mps * tas_dot_mps2 / G_MPS2 + climb_mps


def energy_accel_mps2(
    tas_mps: float, tas_dot_mps2: float, tas_ddot_mps3: float, climb_accel_mps2: float
) -> float:
    """d2E/dt2 = ((dV_a/dt)^2 + V_a d2V_a/dt2) / g + d2z/dt2 (m/s^2)."""
    return (tas_dot_mps2 * tas_dot_mps2 + tas_mps * tas_ddot_mps3) / G_MPS2 + climb_accel_mps2


# --------------------------------------------------------------------------------------------
# Total-energy variometer
# --------------------------------------------------------------------------------------------


class VarioReading(NamedTuple):
    """One vario output: energy height E (m), smoothed dE/dt (m/s) and d2E/dt2 (m/s^2)."""

    t_s: float
    energy_m: float
    e_dot_mps: float
    e_ddot_mps2: float


class TotalEnergyVario:
    """Total-energy variometer fed the glider's own (t_s, tas_mps, alt_m) at ``sample_hz``.

    ``tau_s`` is the time constant (s) of both first-order low-passes (see the module
    docstring for the filter). Times must strictly increase; a sample off the nominal period
    (a skipped tick) is handled with its actual dt.
    """

    __slots__ = (
        "_alpha_nom",
        "_dt_nom_s",
        "_e_ddot",
        "_e_dot",
        "_energy",
        "_n",
        "_sample_hz",
        "_t_s",
        "_tau_s",
    )

    def __init__(self, sample_hz: float, tau_s: float = 1.0) -> None:
        if not (math.isfinite(sample_hz) and sample_hz > 0.0):
            raise ValueError(f"TotalEnergyVario: sample_hz must be > 0, got {sample_hz!r}")
        if not (math.isfinite(tau_s) and tau_s > 0.0):
            raise ValueError(f"TotalEnergyVario: tau_s must be > 0, got {tau_s!r}")
        self._sample_hz = float(sample_hz)
        self._tau_s = float(tau_s)
        self._dt_nom_s = 1.0 / self._sample_hz
        self._alpha_nom = -math.expm1(-self._dt_nom_s / self._tau_s)
        self.reset()

    @property
    def sample_hz(self) -> float:
        """Nominal sample rate (Hz)."""
        return self._sample_hz

    @property
    def tau_s(self) -> float:
        """Time constant of each low-pass (s)."""
        return self._tau_s

    @property
    def lag_s(self) -> float:
        """Steady delay (s) of e_dot behind the true dE/dt on a ramp at the nominal rate:
        dt / 2 (backward difference) + dt (1 - a) / a (low-pass), about tau. e_ddot lags the
        true d2E/dt2 by twice this."""
        a = self._alpha_nom
        return self._dt_nom_s * (0.5 + (1.0 - a) / a)

    def reset(self) -> None:
        """Forget all samples (the next update starts afresh)."""
        self._n = 0
        self._t_s = -math.inf
        self._energy = 0.0
        self._e_dot = 0.0
        self._e_ddot = 0.0

    def update(self, t_s: float, tas_mps: float, alt_m: float) -> VarioReading:
        """Feed one sample of the glider's own state; return the smoothed reading."""
        energy = tas_mps * tas_mps / (2.0 * G_MPS2) + alt_m
        if not (math.isfinite(energy) and math.isfinite(t_s)):
            raise ValueError(
                f"TotalEnergyVario: non-finite sample t_s={t_s!r}, tas_mps={tas_mps!r}, "
                f"alt_m={alt_m!r}"
            )
        n = self._n
        if n == 0:
            self._n = 1
            self._t_s = t_s
            self._energy = energy
            return VarioReading(t_s, energy, 0.0, 0.0)
        dt = t_s - self._t_s
        if not dt > 0.0:
            raise ValueError(f"TotalEnergyVario: t_s must increase ({t_s!r} after {self._t_s!r})")
        if abs(dt - self._dt_nom_s) <= 1e-9 * self._dt_nom_s:
            a = self._alpha_nom
        else:
            a = -math.expm1(-dt / self._tau_s)
        raw = (energy - self._energy) / dt
        prev_e_dot = self._e_dot
        if n == 1:
            e_dot = raw
            e_ddot = 0.0
            self._n = 2
        else:
            e_dot = prev_e_dot + a * (raw - prev_e_dot)
            raw_dd = (e_dot - prev_e_dot) / dt
            if n == 2:
                e_ddot = raw_dd
                self._n = 3
            else:
                e_ddot = self._e_ddot + a * (raw_dd - self._e_ddot)
        self._t_s = t_s
        self._energy = energy
        self._e_dot = e_dot
        self._e_ddot = e_ddot
        return VarioReading(t_s, energy, e_dot, e_ddot)

    def update_reading(self, t_s: float, e_dot_mps: float) -> VarioReading:
        """Feed an instrument's own dE/dt reading (already lagged by its time constant):
        e_dot is the reading, e_ddot its smoothed backward difference as in :meth:`update`;
        the energy height is not known (NaN)."""
        if not (math.isfinite(e_dot_mps) and math.isfinite(t_s)):
            raise ValueError(f"TotalEnergyVario: non-finite reading {e_dot_mps!r} at {t_s!r}")
        n = self._n
        if n == 0:
            e_ddot = 0.0
            self._n = 2
        else:
            dt = t_s - self._t_s
            if not dt > 0.0:
                raise ValueError(f"TotalEnergyVario: t_s must increase ({t_s!r})")
            raw_dd = (e_dot_mps - self._e_dot) / dt
            if n == 2:
                e_ddot = raw_dd
                self._n = 3
            else:
                a = -math.expm1(-dt / self._tau_s)
                e_ddot = self._e_ddot + a * (raw_dd - self._e_ddot)
        self._t_s = t_s
        self._energy = math.nan
        self._e_dot = e_dot_mps
        self._e_ddot = e_ddot
        return VarioReading(t_s, math.nan, e_dot_mps, e_ddot)


# --------------------------------------------------------------------------------------------
# Lift detector
# --------------------------------------------------------------------------------------------


class LiftReading(NamedTuple):
    """One detector output: netto (m/s, air-mass vertical speed estimate), whether lift is
    met now (``in_lift``) and whether this reading is the one where it became met
    (``onset``, True once per lift episode)."""

    t_s: float
    netto_mps: float
    in_lift: bool
    onset: bool


SinkModel = Callable[[float, float], float]
"""Expected still-air sink (m/s, positive down) at (tas_mps, bank_rad): the flown polar."""


class LiftDetector:
    """eta_lift of Alg. 1: netto = e_dot + expected_sink(tas, bank) above ``threshold_mps``
    for at least ``window_s`` without interruption.

    ``expected_sink`` is the flown polar, a callable (tas_mps, bank_rad) -> still-air sink
    rate (m/s, positive down). Without one (None), the caller compensates: the value passed
    as ``e_dot_mps`` is taken as netto already and ``tas_mps``/``bank_rad`` are unused.

    A run starts at the first reading whose netto exceeds the threshold (strictly) and ends at
    the first one that does not; ``in_lift`` is True on the readings of a run that are at
    least ``window_s`` after its start, and ``onset`` on the first of them (once per run).
    With readings at 10 Hz and the 2 s default that is the 21st consecutive reading above
    the threshold.
    """

    __slots__ = ("_expected_sink", "_in_lift", "_run_start_s", "_t_s", "threshold_mps", "window_s")

    def __init__(
        self,
        threshold_mps: float = 0.3,
        window_s: float = 2.0,
        expected_sink: SinkModel | None = None,
    ) -> None:
        if expected_sink is not None and not callable(expected_sink):
            raise TypeError("LiftDetector: expected_sink must be a callable (tas_mps, bank_rad)")
        if not math.isfinite(threshold_mps):
            raise ValueError(f"LiftDetector: threshold_mps must be finite, got {threshold_mps!r}")
        if not (math.isfinite(window_s) and window_s >= 0.0):
            raise ValueError(f"LiftDetector: window_s must be >= 0, got {window_s!r}")
        self._expected_sink = expected_sink
        self.threshold_mps = float(threshold_mps)
        self.window_s = float(window_s)
        self.reset()

    def reset(self) -> None:
        """Forget the current run (e.g. after leaving a thermal on purpose)."""
        self._run_start_s: float | None = None
        self._in_lift = False
        self._t_s = -math.inf

    @property
    def in_lift(self) -> bool:
        """State after the last reading."""
        return self._in_lift

    def update(
        self, t_s: float, e_dot_mps: float, tas_mps: float = 0.0, bank_rad: float = 0.0
    ) -> LiftReading:
        """Feed one vario reading (m/s) with the airspeed (m/s) and bank (rad) it was flown at;
        with no ``expected_sink``, ``e_dot_mps`` is the netto reading itself."""
        if not t_s > self._t_s:
            raise ValueError(f"LiftDetector: t_s must increase ({t_s!r} after {self._t_s!r})")
        self._t_s = t_s
        sink = self._expected_sink
        netto = e_dot_mps if sink is None else e_dot_mps + float(sink(tas_mps, bank_rad))
        was = self._in_lift
        if netto > self.threshold_mps:
            if self._run_start_s is None:
                self._run_start_s = t_s
            now = t_s - self._run_start_s >= self.window_s - _TIME_SLACK_S
        else:
            self._run_start_s = None
            now = False
        self._in_lift = now
        return LiftReading(t_s, netto, now, now and not was)
