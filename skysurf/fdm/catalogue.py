"""Every JSBSim property skysurf reads or writes, declared once with its SI conversion.

Each entry names the SI quantity skysurf uses (unit in the name), the JSBSim path, the
factor that turns the JSBSim value into SI, and whether skysurf writes it. After a model
loads, `Glider` checks that every entry exists (JSBSim silently creates a property that is
written but missing, so a typo would otherwise fly on unnoticed) and caches its node.
"""

from __future__ import annotations

from dataclasses import dataclass

from skysurf.units import M_PER_FT


@dataclass(frozen=True)
class PropertySpec:
    """One JSBSim property: `si = jsbsim * to_si`; `writable` if skysurf sets it."""

    key: str
    path: str
    to_si: float = 1.0
    writable: bool = False
    doc: str = ""


_P = PropertySpec

CATALOGUE: tuple[PropertySpec, ...] = (
    _P("t_s", "simulation/sim-time-sec", doc="simulation time"),
    _P("lat_rad", "position/lat-geod-rad", doc="geodetic latitude"),
    _P("lon_rad", "position/long-gc-rad", doc="longitude"),
    _P("alt_m", "position/h-sl-meters", doc="altitude above sea level"),
    _P("tas_mps", "velocities/vtrue-fps", M_PER_FT, doc="true airspeed"),
    _P("vn_mps", "velocities/v-north-fps", M_PER_FT, doc="inertial velocity, north"),
    _P("ve_mps", "velocities/v-east-fps", M_PER_FT, doc="inertial velocity, east"),
    _P("vd_mps", "velocities/v-down-fps", M_PER_FT, doc="inertial velocity, down"),
    _P("roll_rad", "attitude/phi-rad", doc="bank angle"),
    _P("pitch_rad", "attitude/theta-rad", doc="pitch angle"),
    _P("heading_rad", "attitude/psi-rad", doc="true heading"),
    _P("p_radps", "velocities/p-rad_sec", doc="body roll rate"),
    _P("q_radps", "velocities/q-rad_sec", doc="body pitch rate"),
    _P("r_radps", "velocities/r-rad_sec", doc="body yaw rate"),
    _P("alpha_rad", "aero/alpha-rad", doc="angle of attack"),
    _P("beta_rad", "aero/beta-rad", doc="sideslip angle"),
    _P("load_factor", "forces/load-factor", doc="normal load factor"),
    _P("elevator_rad", "fcs/elevator-pos-rad", doc="elevator deflection"),
    _P("aileron_rad", "fcs/left-aileron-pos-rad", doc="aileron deflection"),
    _P("rudder_rad", "fcs/rudder-pos-rad", doc="rudder deflection"),
    _P("throttle_applied", "fcs/throttle-applied-norm", doc="throttle the motor receives"),
    _P("motor_current_a", "propulsion/engine[0]/current-amperes", doc="motor current"),
    _P("battery_power_w", "electrical/battery/power-w", doc="electrical power drawn"),
    _P("battery_used_wh", "electrical/battery/energy-used-wh", doc="energy drawn so far"),
    _P("battery_soc", "electrical/battery/soc", doc="state of charge"),
    _P("battery_capacity_wh", "electrical/battery/capacity-wh", writable=True),
    _P("battery_volts", "electrical/battery/volts", writable=True),
    _P("wind_north_mps", "atmosphere/wind-north-fps", M_PER_FT, writable=True),
    _P("wind_east_mps", "atmosphere/wind-east-fps", M_PER_FT, writable=True),
    _P("wind_down_mps", "atmosphere/wind-down-fps", M_PER_FT, writable=True),
    _P("elevator_cmd", "fcs/elevator-cmd-norm", writable=True, doc="pilot elevator [-1, 1]"),
    _P("aileron_cmd", "fcs/aileron-cmd-norm", writable=True, doc="pilot aileron [-1, 1]"),
    _P("rudder_cmd", "fcs/rudder-cmd-norm", writable=True, doc="pilot rudder [-1, 1]"),
    _P("throttle_cmd", "fcs/throttle-cmd-norm", writable=True, doc="pilot throttle [0, 1]"),
    _P("pitch_trim_cmd", "fcs/pitch-trim-cmd-norm", writable=True, doc="elevator trim [-1, 1]"),
)

BY_KEY: dict[str, PropertySpec] = {p.key: p for p in CATALOGUE}
