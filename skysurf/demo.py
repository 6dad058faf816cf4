"""The single-glider demonstration flight behind `skysurf run` (flight-core stage).

One glider, controls fixed at trim, glides through one fixed mature Gedeon thermal on its
track. The table shows what JSBSim flew: altitude, airspeed, the lift the field injected
and the glider's vertical speed.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from skysurf.fdm.glider import Glider, InitialState
from skysurf.sim.flight import FlightLoop
from skysurf.sim.rates import Rates
from skysurf.world.thermals import ThermalField, mature_thermal


@dataclass(frozen=True)
class DemoRow:
    t_s: float
    x_m: float
    y_m: float
    alt_m: float
    tas_mps: float
    lift_mps: float
    vario_mps: float
    roll_deg: float


def hands_off_demo(
    aircraft: str | Path | None = None,
    *,
    duration_s: float = 90.0,
    thermal_y_m: float = 300.0,
    thermal_core_mps: float = 3.0,
    thermal_radius_m: float = 80.0,
    report_every_s: float = 5.0,
) -> list[DemoRow]:
    """Fly the hands-off demo and return one row every `report_every_s`."""
    rates = Rates()
    glider = Glider(aircraft, fdm_hz=rates.fdm_hz, name="glider-1")
    glider.reset(InitialState(x_m=0.0, y_m=0.0, alt_m=500.0, tas_mps=10.0, heading_rad=0.0))
    field = ThermalField(
        [mature_thermal(1, 0.0, thermal_y_m, thermal_radius_m, thermal_core_mps, duration_s)]
    )
    loop = FlightLoop([glider], field, rates)
    per_row = round(report_every_s * rates.wind_hz)
    rows = []
    for _ in range(round(duration_s / report_every_s) + 1):
        s = glider.state()
        lift = field.updraft_mps([s.x_m], [s.y_m], s.t_s)[0]
        rows.append(
            DemoRow(s.t_s, s.x_m, s.y_m, s.alt_m, s.tas_mps, lift, s.vu_mps, s.roll_rad * 57.29578)
        )
        loop.advance(per_row)
    return rows[:-1] if len(rows) > 1 and rows[-1].t_s > duration_s + 1e-6 else rows


def format_rows(rows: list[DemoRow]) -> str:
    head = f"{'t_s':>6} {'x_m':>7} {'y_m':>7} {'alt_m':>7} {'tas_mps':>8} {'lift_mps':>9} "
    head += f"{'vario_mps':>10} {'bank_deg':>9}"
    lines = [head]
    for r in rows:
        lines.append(
            f"{r.t_s:6.1f} {r.x_m:7.1f} {r.y_m:7.1f} {r.alt_m:7.1f} {r.tas_mps:8.2f} "
            f"{r.lift_mps:9.2f} {r.vario_mps:10.2f} {r.roll_deg:9.2f}"
        )
    return "\n".join(lines)
