"""The heading hold with its setpoint nearly behind the glider, in JSBSim on the real airframe.

At about 180 deg of error the wrapped error's sign is decided by a few degrees of yaw; the
aileron's adverse yaw supplies them, so without the turn latch (Systems/ap_heading.xml) the
bank command flips between +45 and -45 deg every few frames, the roll never builds and, in a
6-h mission, the control watch retired a healthy glider (oracle, 6 gliders, seed 3). With
it the first turn chosen is held: one sign of command, and the glider comes round.
"""

from __future__ import annotations

import math

import pytest

from skysurf.autopilot.autopilot import Autopilot, Setpoints
from skysurf.autopilot.modes import FlightMode, LateralMode
from skysurf.fdm.glider import Glider, InitialState
from skysurf.guidance.waypoints import bearing_rad
from skysurf.sim.flight import FlightLoop
from skysurf.sim.health import ControlWatch
from skysurf.world.thermals import ThermalField

pytestmark = pytest.mark.flight

WIND_HZ, GUIDANCE_HZ = 30, 10
V_MPS = 9.5
PSI0_DEG = 5.0


def _gliding(psi_deg: float) -> tuple[Glider, Autopilot, FlightLoop]:
    """A glider in heading hold on ``psi_deg``, settled for 10 s of straight glide."""
    g = Glider()
    g.reset(InitialState(alt_m=600.0, tas_mps=V_MPS, heading_rad=math.radians(psi_deg)))
    ap = Autopilot(g)
    ap.command(Setpoints(airspeed_mps=V_MPS, heading_rad=math.radians(psi_deg)))
    ap.engage(FlightMode.GLIDE, LateralMode.HEADING)
    loop = FlightLoop([g], ThermalField([]))
    loop.advance(10 * WIND_HZ)
    return g, ap, loop


def _turn_back(offset_deg: float, seconds: float = 30.0):
    """Glide straight on PSI0 for 10 s, then head for a point 300 m behind the glider (offset
    by ``offset_deg`` from dead astern), the bearing renewed at the guidance rate as the
    mission does. Returns the bank commands, the glider's last heading error and whether
    the control watch fired."""
    g, ap, loop = _gliding(PSI0_DEG)
    s = g.state()
    astern = math.radians(PSI0_DEG + 180.0 + offset_deg)
    goal = (s.x_m + 300.0 * math.sin(astern), s.y_m + 300.0 * math.cos(astern))
    watch, fired, cmds = ControlWatch(), False, []
    for k in range(int(seconds * GUIDANCE_HZ)):
        s = g.state()
        ap.command(Setpoints(airspeed_mps=V_MPS, heading_rad=bearing_rad((s.x_m, s.y_m), goal)))
        for _ in range(WIND_HZ // GUIDANCE_HZ):
            loop.advance(1)
            cmds.append(g.get("ap/heading-bank-cmd-rad"))
        s = g.state()
        if k % GUIDANCE_HZ == 0:  # the decision tick feeds the watch
            fired |= watch.update(s.t_s, g.get("ap/bank-cmd-rad"), s.roll_rad)
    error = math.remainder(bearing_rad((s.x_m, s.y_m), goal) - s.heading_rad, math.tau)
    return cmds, error, fired


def _saturated_flips(cmds: list[float], limit_rad: float = math.radians(40.0)) -> int:
    flips, last = 0, 0.0
    for c in cmds:
        if abs(c) >= limit_rad:
            flips += last * c < 0
            last = c
    return flips


@pytest.mark.parametrize("offset_deg", [-2.5, 0.0, 2.5])
def test_a_setpoint_behind_the_glider_is_flown_round_in_one_turn(offset_deg):
    cmds, error, fired = _turn_back(offset_deg)
    assert _saturated_flips(cmds) == 0  # one turn, never a flip between the bank limits
    assert abs(error) < math.radians(5.0)  # on the new heading, 30 s later
    assert not fired


def test_a_setpoint_within_the_latch_still_takes_the_short_way():
    """Short of 150 deg the latch is idle: 120 deg to the left is a left turn."""
    g, ap, loop = _gliding(0.0)
    ap.command(Setpoints(airspeed_mps=V_MPS, heading_rad=math.radians(-120.0)))
    loop.advance(WIND_HZ)
    assert g.get("ap/heading-bank-cmd-rad") < -math.radians(30.0)
