"""Energy sensing: the total-energy variometer, the netto it implies, and lift onsets.

Read at the guidance rate from the glider's own state only. While the motor runs, and for a
few vario time constants after it stops, the motor's energy is not lift: the vario starts
afresh and the detector stays quiet.
"""

from __future__ import annotations

import math

from skysurf.guidance.polar_model import PolarModel
from skysurf.interfaces.state import SensedState
from skysurf.sensors.vario import LiftDetector, TotalEnergyVario

VARIO_SETTLE_TAUS = 3.0  # vario time constants the lift detector waits after the motor stops


class NettoTrigger:
    """The ekf sensing's lift trigger: netto low-passed with time constant ``tau_s`` (as
    ArduPilot's soaring controller filters its vario before its SOAR_VSPEED test) fires once
    when it rises above ``threshold_mps``, and re-arms once it falls below half of that."""

    __slots__ = ("_armed", "_t_s", "filtered_mps", "tau_s", "threshold_mps")

    def __init__(self, threshold_mps: float, tau_s: float):
        self.threshold_mps = threshold_mps
        self.tau_s = tau_s
        self.reset()

    def reset(self) -> None:
        self.filtered_mps = 0.0
        self._armed = True
        self._t_s = math.nan

    @property
    def above(self) -> bool:
        """The filtered netto is above the threshold now (the level an onset rises through)."""
        return self.filtered_mps > self.threshold_mps

    def update(self, t_s: float, netto_mps: float) -> bool:
        """One netto sample; True on the sample where lift is met."""
        if not math.isnan(self._t_s):  # from 0 at the first sample: no start-up transient
            a = -math.expm1(-(t_s - self._t_s) / self.tau_s)
            self.filtered_mps += a * (netto_mps - self.filtered_mps)
        self._t_s = t_s
        if self._armed and self.filtered_mps > self.threshold_mps:
            self._armed = False
            return True
        if not self._armed and self.filtered_mps < 0.5 * self.threshold_mps:
            self._armed = True
        return False


class EnergySensor:
    """The vario and lift detector of one glider, and what they read last. With a
    ``trigger`` (ekf sensing) lift onsets come from it instead of the paper's detector."""

    def __init__(
        self,
        polar: PolarModel,
        guidance_hz: int,
        threshold_mps: float,
        window_s: float,
        trigger: NettoTrigger | None = None,
    ):
        self.polar = polar
        self.vario = TotalEnergyVario(sample_hz=guidance_hz)
        self.detector = LiftDetector(threshold_mps, window_s)
        self.trigger = trigger
        self.motor_stopped_s = -math.inf  # when the motor last stopped (vario settling)
        self.netto_mps = 0.0  # the air mass's vertical speed (positive up; 0 while settling)
        self.e_ddot_mps2 = 0.0  # the total energy's second derivative (centring)
        self.lift_onset = False  # the detector fired since the last decision took it

    @property
    def in_lift(self) -> bool:
        """The detector holds lift now: the level whose rising edge is an onset (the paper's
        detector in a run of at least its window; the EKF's trigger above its threshold)."""
        if self.trigger is not None:
            return self.trigger.above
        return self.detector.in_lift

    def update(self, s: SensedState) -> None:
        """One guidance-rate sample of the vario; netto and the onset flag follow."""
        if s.throttle > 0.0:
            # the motor's energy is no lift: the vario says nothing while it runs and starts
            # afresh once it stops (its filter would otherwise carry the powered climb into
            # the glide and report it as lift), after settling for a few time constants
            self.vario.reset()
            self.motor_stopped_s = s.t_s
        if math.isnan(s.vario_mps):  # no instrument model: dE/dt from airspeed and altitude
            reading = self.vario.update(s.t_s, s.tas_mps, s.alt_m)
        else:  # the instrument's reading, with its own noise, lag and bias
            reading = self.vario.update_reading(s.t_s, s.vario_mps)
        e_dot, self.e_ddot_mps2 = reading.e_dot_mps, reading.e_ddot_mps2
        expected_sink = self.polar.sink_mps_at(s.tas_mps, s.roll_rad)
        if s.t_s - self.motor_stopped_s < VARIO_SETTLE_TAUS * self.vario.tau_s:
            self.detector.reset()
            if self.trigger is not None:
                self.trigger.reset()
            self.netto_mps = 0.0
        else:
            lift = self.detector.update(s.t_s, e_dot + expected_sink)
            self.netto_mps = lift.netto_mps
            onset = lift.onset
            if self.trigger is not None:
                onset = self.trigger.update(s.t_s, lift.netto_mps)
            self.lift_onset = self.lift_onset or onset
