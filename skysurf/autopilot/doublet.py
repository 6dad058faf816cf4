"""Body-rate doublets of the dynamic-inversion inner loop, against its designed response.

The ``sdre`` inner loop (``Systems/ap_sdre.xml``) makes each body rate follow its command
as a first-order lag of time constant ``ap/sdre/tau-{p,q,r}-s``. A doublet holds the other
two rates and commands +A for T seconds, then -A for T, then 0. The response is compared
with the designed one (the command through the first-order lag): the achieved time
constant is the one whose first-order response fits the measured rate best (least squares),
and the peak error is the largest departure from the designed response, as a fraction of A.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from skysurf.autopilot.autopilot import Autopilot, Setpoints
from skysurf.autopilot.modes import FlightMode, LateralMode
from skysurf.fdm.glider import Glider, InitialState

AXES = ("p", "q", "r")
AMPLITUDE_RADPS = {"p": 0.3, "q": 0.1, "r": 0.1}
RATE_PROPS = {a: f"velocities/{a}-rad_sec" for a in AXES}


@dataclass(frozen=True)
class DoubletResult:
    """One axis's doublet: designed and achieved time constants, peak error."""

    axis: str
    amplitude_radps: float
    tau_design_s: float
    tau_achieved_s: float
    peak_error_frac: float
    t_s: np.ndarray = field(repr=False)
    command: np.ndarray = field(repr=False)
    response: np.ndarray = field(repr=False)
    designed: np.ndarray = field(repr=False)

    @property
    def tau_error_frac(self) -> float:
        return self.tau_achieved_s / self.tau_design_s - 1.0

    def to_dict(self) -> dict:
        return {
            "axis": self.axis,
            "amplitude_radps": self.amplitude_radps,
            "tau_design_s": self.tau_design_s,
            "tau_achieved_s": self.tau_achieved_s,
            "tau_error_pct": 100.0 * self.tau_error_frac,
            "peak_error_pct": 100.0 * self.peak_error_frac,
        }


def first_order(u: np.ndarray, y0: float, tau_s: float, dt_s: float) -> np.ndarray:
    """The exact discretisation of y' = (u - y) / tau for u held over each sample."""
    a = np.exp(-dt_s / tau_s)
    y = np.empty_like(u)
    prev = y0
    for i, ui in enumerate(u):
        y[i] = prev
        prev = a * prev + (1.0 - a) * ui
    return y


def measure_doublet(
    axis: str,
    aircraft: str | Path | None = None,
    *,
    half_s: float = 1.0,
    amplitude_radps: float | None = None,
    fdm_hz: int = 120,
) -> DoubletResult:
    """Fly a doublet on one body rate with the sdre inner loop in rate hold."""
    amp = AMPLITUDE_RADPS[axis] if amplitude_radps is None else amplitude_radps
    g = Glider(aircraft, fdm_hz=fdm_hz, name=f"doublet-{axis}")
    ap = Autopilot(g, "sdre")
    g.reset(InitialState(alt_m=800.0, tas_mps=11.0))
    ap.command(Setpoints(airspeed_mps=11.0, bank_rad=0.0))
    ap.engage(FlightMode.GLIDE, LateralMode.BANK)
    g.step(20 * g.fdm_hz)
    hold = {a: g.get(RATE_PROPS[a]) for a in AXES}
    for a in AXES:
        g.set(f"ap/sdre/{a}-setpoint-radps", hold[a])
    g.set("ap/sdre/rate-hold", 1.0)
    g.step(g.fdm_hz // 2)
    tau = g.get(f"ap/sdre/tau-{axis}-s")
    base = hold[axis]
    n_half = round(half_s * g.fdm_hz)
    cmd = np.concatenate(
        [np.full(n_half, base + amp), np.full(n_half, base - amp), np.full(2 * n_half, base)]
    )
    y = np.empty_like(cmd)
    y0 = g.get(RATE_PROPS[axis])
    sp = g.property_node(f"ap/sdre/{axis}-setpoint-radps")
    rate = g.property_node(RATE_PROPS[axis])
    for i, c in enumerate(cmd):
        sp.set_raw(c)
        g.step(1)
        y[i] = rate.get_raw()
    g.check()
    dt = g.dt_s
    # y[i] is the rate after step i, driven by cmd[0..i]: the designed response one step on
    designed = first_order(cmd, y0, tau, dt)[1:]
    designed = np.append(designed, designed[-1])
    taus = np.linspace(0.5 * tau, 2.0 * tau, 301)
    costs = []
    for t in taus:
        d = first_order(cmd, y0, t, dt)[1:]
        d = np.append(d, d[-1])
        costs.append(float(np.sum((y - d) ** 2)))
    return DoubletResult(
        axis=axis,
        amplitude_radps=amp,
        tau_design_s=tau,
        tau_achieved_s=float(taus[int(np.argmin(costs))]),
        peak_error_frac=float(np.max(np.abs(y - designed)) / amp),
        t_s=np.arange(len(cmd)) * dt,
        command=cmd,
        response=y,
        designed=designed,
    )
