"""Step responses of the XML autopilot channels, flown in closed loop in JSBSim.

A step on one channel's setpoint from a settled operating point; the recorded response is
measured with python-control's `step_info` (response shifted by its pre-step value, time
shifted so the step is at 0, `final_output` = the commanded step, settling in a 2 % band of
the step size). The record lasts at least three times the channel's settling bound.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from skysurf.autopilot.autopilot import Autopilot, Setpoints
from skysurf.autopilot.inner_loops import require
from skysurf.autopilot.modes import FlightMode, LateralMode
from skysurf.fdm.airframe import Airframe, resolve_airframe
from skysurf.fdm.glider import Glider, InitialState

RECORD_HZ = 60
SURFACES = ("fcs/elevator-pos-norm", "fcs/left-aileron-pos-norm", "fcs/rudder-pos-norm")
SURFACE_LIMIT = 0.98  # |normalised deflection| at or above this counts as resting on a limit


@dataclass(frozen=True)
class StepSpec:
    """One channel's step test: operating point, step, bounds the issue sets."""

    channel: str
    signal: str  # what is recorded, in SI (a key of the recorder)
    unit: str
    step: float  # step size in SI
    settle_bound_s: float
    overshoot_bound_pct: float = 20.0
    airspeed_mps: float = 11.0
    powered: bool = False


SPECS: dict[str, StepSpec] = {
    "roll": StepSpec("roll", "roll_rad", "rad", math.radians(20.0), 8.0),
    "pitch": StepSpec("pitch", "pitch_rad", "rad", math.radians(3.0), 8.0),
    "heading": StepSpec("heading", "heading_rad", "rad", math.radians(30.0), 15.0),
    "altitude": StepSpec("altitude", "alt_m", "m", 20.0, 30.0, airspeed_mps=10.0, powered=True),
    "airspeed": StepSpec("airspeed", "tas_mps", "m/s", 2.0, 15.0, airspeed_mps=10.0, powered=True),
}


@dataclass(frozen=True)
class StepResult:
    """Metrics of one step response, and the time series behind them."""

    channel: str
    unit: str
    step: float
    rise_time_s: float
    settling_time_s: float
    overshoot_pct: float
    steady_state_error: float
    settle_bound_s: float
    overshoot_bound_pct: float
    actuators_at_limit: tuple[str, ...]
    t_s: np.ndarray = field(repr=False)
    response: np.ndarray = field(repr=False)
    command: np.ndarray = field(repr=False)
    actuators: dict[str, np.ndarray] = field(repr=False, default_factory=dict)

    @property
    def ok(self) -> bool:
        return (
            self.settling_time_s <= self.settle_bound_s
            and self.overshoot_pct <= self.overshoot_bound_pct
            and not self.actuators_at_limit
        )

    def to_dict(self) -> dict:
        return {
            "channel": self.channel,
            "unit": self.unit,
            "step": self.step,
            "rise_time_s": self.rise_time_s,
            "settling_time_s": self.settling_time_s,
            "overshoot_pct": self.overshoot_pct,
            "steady_state_error": self.steady_state_error,
            "steady_state_error_pct": 100.0 * abs(self.steady_state_error) / abs(self.step),
            "settle_bound_s": self.settle_bound_s,
            "overshoot_bound_pct": self.overshoot_bound_pct,
            "actuators_at_limit": list(self.actuators_at_limit),
            "ok": self.ok,
        }

    def to_pandas(self):
        import pandas as pd

        data = {"t_s": self.t_s, "command": self.command, "response": self.response}
        data.update(self.actuators)
        return pd.DataFrame(data)


def _operating_point(glider: Glider, ap: Autopilot, spec: StepSpec) -> None:
    """Reset and settle the glider where the step starts."""
    glider.reset(InitialState(alt_m=800.0, tas_mps=spec.airspeed_mps))
    if spec.powered:
        ap.command(Setpoints(altitude_m=800.0, airspeed_mps=spec.airspeed_mps, bank_rad=0.0))
        ap.engage(FlightMode.POWERED_LEVEL, LateralMode.BANK)
    else:
        ap.command(Setpoints(airspeed_mps=spec.airspeed_mps, bank_rad=0.0))
        ap.engage(FlightMode.GLIDE, LateralMode.BANK)
    glider.step(40 * glider.fdm_hz)
    s = glider.state()
    if spec.channel == "pitch":
        ap.command(Setpoints(pitch_rad=s.pitch_rad))
        ap.engage(FlightMode.GLIDE, glide_pitch_hold=True)
    elif spec.channel == "heading":
        ap.command(Setpoints(heading_rad=s.heading_rad))
        ap.engage(ap.mode, LateralMode.HEADING)
    elif spec.channel == "altitude":
        ap.command(Setpoints(altitude_m=s.alt_m))
    glider.step(10 * glider.fdm_hz)


def _signal(glider: Glider, key: str) -> float:
    return getattr(glider.state(), key)


def _apply_step(glider: Glider, ap: Autopilot, spec: StepSpec) -> float:
    """Command the step; returns the new commanded value."""
    if spec.channel == "roll":
        target = spec.step
        ap.command(Setpoints(bank_rad=target))
    elif spec.channel == "pitch":
        target = glider.get("ap/pitch-setpoint-rad") + spec.step
        ap.command(Setpoints(pitch_rad=target))
    elif spec.channel == "heading":
        target = glider.get("ap/heading-setpoint-rad") + spec.step
        ap.command(Setpoints(heading_rad=target))
    elif spec.channel == "altitude":
        target = glider.get("ap/altitude-setpoint-m") + spec.step
        ap.command(Setpoints(altitude_m=target))
    else:
        target = spec.airspeed_mps + spec.step
        ap.command(Setpoints(airspeed_mps=target))
    return target


def measure_step(
    channel: str,
    aircraft: Airframe | str | Path | None = None,
    *,
    gains: dict[str, float] | None = None,
    record_factor: float = 3.0,
    fdm_hz: int = 120,
    inner_loop: str = "pid",
) -> StepResult:
    """Fly one channel's step test in JSBSim at `fdm_hz` (a multiple of RECORD_HZ), with the
    registered `inner_loop` flying the attitude channels, and measure it with
    control.step_info."""
    if fdm_hz % RECORD_HZ:
        raise ValueError(f"fdm_hz {fdm_hz} is not a multiple of the record rate {RECORD_HZ} Hz")
    spec = SPECS[channel]
    af = aircraft if isinstance(aircraft, Airframe) else resolve_airframe(aircraft)
    require(inner_loop, af.folder)  # before JSBSim reads it
    glider = Glider(af, fdm_hz=fdm_hz, name=f"step-{channel}")
    ap = Autopilot(glider, inner_loop)
    if gains:
        ap.set_gains(gains)
    _operating_point(glider, ap, spec)

    every = glider.fdm_hz // RECORD_HZ
    pre = []
    for _ in range(RECORD_HZ):  # one second before the step
        glider.step(every)
        pre.append(_signal(glider, spec.signal))
    pre = np.asarray(pre)
    y0 = float(np.mean(pre))
    target = _apply_step(glider, ap, spec)
    n = round(record_factor * spec.settle_bound_s * RECORD_HZ) + 1
    t = np.arange(n) / RECORD_HZ
    y = np.empty(n)
    acts = {name: np.empty(n) for name in (*SURFACES, "fcs/throttle-applied-norm")}
    y[0] = _signal(glider, spec.signal)
    for name in acts:
        acts[name][0] = glider.get(name)
    for i in range(1, n):
        glider.step(every)
        y[i] = _signal(glider, spec.signal)
        for name in acts:
            acts[name][i] = glider.get(name)
        if i % RECORD_HZ == 0:
            glider.check()
    if channel == "heading":  # unwrap pre-step and response together, then re-centre
        whole = np.unwrap(np.concatenate([pre, y]))
        pre_u, y = whole[: len(pre)], whole[len(pre) :]
        y0 = float(np.mean(pre_u))
        target = y0 + spec.step
    # control.step_info assumes the response starts at 0: shift by the pre-step value.
    import control  # here, not at the top: it pulls in scipy.signal and matplotlib (~2 s)

    final = target - y0
    info = control.step_info(y - y0, t, SettlingTimeThreshold=0.02, final_output=final)
    tail = slice(int(0.8 * n), n)
    sse = float(np.mean(y[tail]) - target)
    at_limit = []
    for name in SURFACES:
        if np.mean(np.abs(acts[name][tail])) >= SURFACE_LIMIT:
            at_limit.append(name)
    thr = acts["fcs/throttle-applied-norm"][tail]
    if spec.powered and (np.mean(thr) >= 0.99 or np.mean(thr) <= 0.01):
        at_limit.append("fcs/throttle-applied-norm")
    return StepResult(
        channel=channel,
        unit=spec.unit,
        step=spec.step,
        rise_time_s=float(info["RiseTime"]),
        settling_time_s=float(info["SettlingTime"]),
        overshoot_pct=float(info["Overshoot"]),
        steady_state_error=sse,
        settle_bound_s=spec.settle_bound_s,
        overshoot_bound_pct=spec.overshoot_bound_pct,
        actuators_at_limit=tuple(at_limit),
        t_s=t,
        response=y,
        command=np.full(n, target),
        actuators=acts,
    )


def plot_step(result: StepResult, path: str | Path) -> Path:
    """PNG of command against response, with the 2 % settling band and the settling time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scale = math.degrees(1.0) if result.unit == "rad" else 1.0
    unit = "deg" if result.unit == "rad" else result.unit
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True, height_ratios=[3, 1.4])
    ax.plot(result.t_s, result.command * scale, "k--", label="command")
    ax.plot(result.t_s, result.response * scale, "C0", label="response (JSBSim)")
    band = 0.02 * abs(result.step) * scale
    ax.axhspan(
        result.command[-1] * scale - band,
        result.command[-1] * scale + band,
        color="C2",
        alpha=0.15,
        label="2 % band",
    )
    if math.isfinite(result.settling_time_s):
        ax.axvline(result.settling_time_s, color="C2", lw=0.8)
    ax.set_ylabel(f"{result.channel} [{unit}]")
    ax.set_title(
        f"{result.channel} step: rise {result.rise_time_s:.2f} s, settle "
        f"{result.settling_time_s:.2f} s, overshoot {result.overshoot_pct:.1f} %"
    )
    ax.legend(loc="best")
    ax.grid(alpha=0.3)
    for name, series in result.actuators.items():
        ax2.plot(result.t_s, series, label=name.split("/")[-1])
    ax2.set_ylim(-1.05, 1.05)
    ax2.set_xlabel("time since step [s]")
    ax2.set_ylabel("actuator [norm]")
    ax2.legend(loc="best", fontsize=7)
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
