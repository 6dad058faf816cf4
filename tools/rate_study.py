"""The fdm_hz convergence study: deterministic figures at several FDM rates, against the highest.

Each rate flies, from scratch and with no randomness:

- the glide polar (stall, minimum sink and its speed, best L/D and its speed, circling sink);
- the five step responses (settling time and overshoot of roll, pitch, heading, altitude and
  airspeed);
- a thermal climb: 100 s circling at 30 deg bank in a mature 3 m/s, 80 m thermal, the climb
  rate over 60 s after 30 s of settling (tests/autopilot/test_climbs.py's set-up);
- a powered climb: 60 s at 11 m/s on full climb power, the climb rate and the energy per
  100 m.

It prints one markdown table: each figure at each rate and its difference from the highest
rate in percent (an overshoot near zero is compared in points, not percent).

    python tools/rate_study.py [--rates 60,120,240,480]
"""

from __future__ import annotations

import argparse
import math

from skysurf.autopilot.autopilot import Autopilot, Setpoints
from skysurf.autopilot.modes import FlightMode, LateralMode
from skysurf.autopilot.polar import fly_polar
from skysurf.autopilot.steps import SPECS, measure_step
from skysurf.fdm.glider import Glider, InitialState
from skysurf.interfaces.rates import Rates
from skysurf.sim.flight import FlightLoop
from skysurf.world.thermals import ThermalField, mature_thermal

G = 9.80665


def thermal_climb_mps(hz: int) -> float:
    bank, v = math.radians(30.0), 8.5
    radius = v * v / (G * math.tan(bank))
    g = Glider(fdm_hz=hz)
    g.reset(InitialState(x_m=-radius, y_m=0.0, alt_m=600.0, tas_mps=v))
    ap = Autopilot(g)
    ap.command(Setpoints(airspeed_mps=v, bank_rad=bank))
    ap.engage(FlightMode.GLIDE, LateralMode.BANK)
    th = mature_thermal(1, 0.0, 0.0, radius_m=80.0, core_mps=3.0, duration_s=200.0)
    rates = Rates(fdm_hz=hz, wind_hz=30, guidance_hz=10, decision_hz=1)
    loop = FlightLoop([g], ThermalField([th]), rates)
    states = []
    for _ in range(100):
        loop.advance(30)
        states.append(g.state())
    a, b = states[30], states[89]
    return (b.alt_m - a.alt_m) / (b.t_s - a.t_s)


def powered_climb(hz: int) -> tuple[float, float]:
    g = Glider(fdm_hz=hz)
    g.reset(InitialState(alt_m=300.0, tas_mps=11.0))
    ap = Autopilot(g)
    ap.command(Setpoints(airspeed_mps=11.0, bank_rad=0.0))
    ap.engage(FlightMode.POWERED_CLIMB, LateralMode.BANK)
    g.step(10 * hz)
    s0 = g.state()
    g.step(60 * hz)
    s1 = g.state()
    climb = (s1.alt_m - s0.alt_m) / (s1.t_s - s0.t_s)
    wh = (s1.battery_used_wh - s0.battery_used_wh) / (s1.alt_m - s0.alt_m) * 100.0
    return climb, wh


def figures(hz: int) -> dict[str, float]:
    p = fly_polar(fdm_hz=hz)
    out = {
        "polar: stall (m/s)": p.stall_mps,
        "polar: min sink (m/s)": p.min_sink_mps,
        "polar: min-sink speed (m/s)": p.min_sink_speed_mps,
        "polar: best L/D": p.best_ld,
        "polar: best-glide speed (m/s)": p.best_glide_speed_mps,
        "polar: circling sink (m/s)": p.circling_sink_mps,
    }
    for ch in SPECS:
        r = measure_step(ch, fdm_hz=hz)
        out[f"step {ch}: settling (s)"] = r.settling_time_s
        out[f"step {ch}: overshoot (%)"] = r.overshoot_pct
    out["thermal climb (m/s)"] = thermal_climb_mps(hz)
    climb, wh = powered_climb(hz)
    out["powered climb (m/s)"] = climb
    out["powered climb (Wh/100 m)"] = wh
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rates", default="60,120,240,480")
    args = ap.parse_args()
    rates = [int(x) for x in args.rates.split(",")]
    ref_hz = max(rates)
    table = {hz: figures(hz) for hz in rates}
    ref = table[ref_hz]
    head = " | ".join(f"{hz} Hz" for hz in rates)
    print(f"| figure | {head} |")
    print("|---|" + "---|" * len(rates))
    for name in ref:
        cells = []
        for hz in rates:
            v = table[hz][name]
            if hz == ref_hz:
                cells.append(f"{v:.4g}")
            elif "overshoot" in name:
                cells.append(f"{v:.4g} ({v - ref[name]:+.2f} pt)")
            else:
                cells.append(f"{v:.4g} ({100.0 * (v - ref[name]) / ref[name]:+.2f} %)")
        print(f"| {name} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
