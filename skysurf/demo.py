"""The single-glider demonstration flight behind `skysurf run` (flight-core stage).

One glider on its JSBSim autopilot glides (heading hold toward a fixed, mature Gedeon
thermal whose position the demo is given), circles in it at 30 degrees of bank once it is
over the core, and climbs. The table shows what JSBSim flew: altitude, airspeed, bank, the
lift the field injected and the glider's vertical speed. The soaring state machine, which
finds thermals from its variometer alone, comes with the mission.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from skysurf.autopilot.autopilot import Autopilot, Setpoints
from skysurf.autopilot.modes import FlightMode, LateralMode
from skysurf.fdm.glider import Glider, InitialState
from skysurf.interfaces.rates import Rates
from skysurf.sim.flight import FlightLoop
from skysurf.units import G_MPS2
from skysurf.world.thermals import ThermalField, mature_thermal


@dataclass(frozen=True)
class DemoRow:
    t_s: float
    phase: str
    x_m: float
    y_m: float
    alt_m: float
    tas_mps: float
    bank_deg: float
    lift_mps: float
    vario_mps: float


def thermal_demo(
    aircraft: str | Path | None = None,
    *,
    duration_s: float = 180.0,
    thermal_xy_m: tuple[float, float] = (150.0, 400.0),
    thermal_core_mps: float = 3.0,
    thermal_radius_m: float = 80.0,
    glide_mps: float = 10.0,
    circle_mps: float = 8.5,
    bank_deg: float = 30.0,
    report_every_s: float = 5.0,
) -> list[DemoRow]:
    """Glide to the thermal, circle in it, climb; one row every `report_every_s`."""
    rates = Rates()
    glider = Glider(aircraft, fdm_hz=rates.fdm_hz, name="glider-1")
    glider.reset(InitialState(alt_m=500.0, tas_mps=glide_mps))
    ap = Autopilot(glider)
    tx, ty = thermal_xy_m
    ap.command(Setpoints(airspeed_mps=glide_mps, heading_rad=math.atan2(tx, ty)))
    ap.engage(FlightMode.GLIDE, LateralMode.HEADING)
    th = mature_thermal(1, tx, ty, thermal_radius_m, thermal_core_mps, duration_s)
    field = ThermalField([th])
    loop = FlightLoop([glider], field, rates)
    turn_radius_m = circle_mps**2 / (G_MPS2 * math.tan(math.radians(bank_deg)))
    phase = "glide"
    rows: list[DemoRow] = []
    per_row = round(report_every_s * rates.guidance_hz)
    n_guidance = round(duration_s * rates.guidance_hz)
    for k in range(n_guidance + 1):
        s = glider.state()
        if phase == "glide":
            dx, dy = tx - s.x_m, ty - s.y_m
            if math.hypot(dx, dy) <= turn_radius_m:
                phase = "circle"
                ap.command(Setpoints(airspeed_mps=circle_mps, bank_rad=math.radians(bank_deg)))
                ap.engage(FlightMode.GLIDE, LateralMode.BANK)
            else:
                ap.command(Setpoints(heading_rad=math.atan2(dx, dy)))
        if k % per_row == 0:
            lift = float(field.updraft_mps([s.x_m], [s.y_m], s.t_s)[0])
            rows.append(
                DemoRow(
                    s.t_s,
                    phase,
                    s.x_m,
                    s.y_m,
                    s.alt_m,
                    s.tas_mps,
                    math.degrees(s.roll_rad),
                    lift,
                    s.vu_mps,
                )
            )
        if k < n_guidance:
            loop.advance(rates.wind_ticks_per_guidance)
    return rows


def format_rows(rows: list[DemoRow]) -> str:
    head = (
        f"{'t_s':>6} {'phase':>7} {'x_m':>7} {'y_m':>7} {'alt_m':>7} {'tas_mps':>8} "
        f"{'bank_deg':>9} {'lift_mps':>9} {'vario_mps':>10}"
    )
    lines = [head]
    for r in rows:
        lines.append(
            f"{r.t_s:6.1f} {r.phase:>7} {r.x_m:7.1f} {r.y_m:7.1f} {r.alt_m:7.1f} "
            f"{r.tas_mps:8.2f} {r.bank_deg:9.1f} {r.lift_mps:9.2f} {r.vario_mps:10.2f}"
        )
    return "\n".join(lines)


@dataclass(frozen=True)
class Climb:
    """What the circling part of the demo achieved."""

    circled_s: float
    start_alt_m: float
    end_alt_m: float

    @property
    def rate_mps(self) -> float:
        return (self.end_alt_m - self.start_alt_m) / self.circled_s


def climb(rows: list[DemoRow]) -> Climb | None:
    """The climb from the first to the last circling row (None with fewer than two)."""
    circling = [r for r in rows if r.phase == "circle"]
    if len(circling) < 2:
        return None
    a, b = circling[0], circling[-1]
    return Climb(b.t_s - a.t_s, a.alt_m, b.alt_m)
