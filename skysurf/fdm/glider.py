"""`Glider`: one JSBSim FGFDMExec flying one airframe folder, spoken to in SI and the local frame.

The adapter is the only place (with the rest of `skysurf.fdm`) that imports jsbsim or sees
feet. It loads any airframe folder, checks the property catalogue, silences JSBSim's own
output, sets initial conditions in the local east-north-up frame, injects the air-mass wind,
sets JSBSim's own turbulence if asked (`skysurf.fdm.turbulence`), and guards the state: a
glider that stops being finite or leaves the envelope raises `FDMDivergedError` instead of
flying NaNs. Hot-path access uses cached property nodes.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import jsbsim

from skysurf.errors import AirframeError, FDMDivergedError
from skysurf.fdm.airframe import Airframe, resolve_airframe
from skysurf.fdm.catalogue import BY_KEY, CATALOGUE, PropertySpec
from skysurf.fdm.quiet import captured_native_output
from skysurf.fdm.turbulence import Turbulence
from skysurf.geo import GeodeticOrigin
from skysurf.interfaces.state import GliderState
from skysurf.units import FT_PER_M, KG_PER_SLUG, M_PER_FT

JSBSIM_VERSION: str = jsbsim.__version__
"""The JSBSim release flying the gliders (a run's manifest records it)."""

# JSBSim integrator codes (FGPropagate): 3 = Adams-Bashforth 2nd order.
INTEGRATORS = {
    "simulation/integrator/rate/rotational": 3,
    "simulation/integrator/rate/translational": 3,
    "simulation/integrator/position/rotational": 3,
    "simulation/integrator/position/translational": 3,
}

# Envelope beyond which a state is not flight any more but a numerical failure.
MAX_TAS_MPS = 100.0
MAX_RATE_RADPS = 40.0
ALT_RANGE_M = (-500.0, 20000.0)
_MAX_TAS_FPS = MAX_TAS_MPS * FT_PER_M
_MAX_RATE_SQ = MAX_RATE_RADPS**2


@dataclass(frozen=True)
class InitialState:
    """Initial conditions in the local frame: position, airspeed, attitude (SI)."""

    x_m: float = 0.0
    y_m: float = 0.0
    alt_m: float = 500.0
    tas_mps: float = 10.0
    heading_rad: float = 0.0
    bank_rad: float = 0.0
    flight_path_rad: float = 0.0


class _Node:
    """A cached JSBSim property node with its SI factor."""

    __slots__ = ("get_raw", "path", "set_raw", "to_si")

    def __init__(self, node, path: str, to_si: float):
        self.path = path
        self.to_si = to_si
        self.get_raw = node.get_double_value
        self.set_raw = node.set_double_value

    def get(self) -> float:
        return self.get_raw() * self.to_si

    def set(self, value_si: float) -> None:
        self.set_raw(value_si / self.to_si)


class Glider:
    """One glider: a JSBSim FDM of one airframe folder, with SI in and out.

    Several gliders live happily in one process; each owns its FGFDMExec.
    """

    def __init__(
        self,
        airframe: Airframe | str | Path | None = None,
        *,
        fdm_hz: int = 120,
        origin: GeodeticOrigin | None = None,
        name: str = "glider",
        seed: int | None = None,
        battery_wh: float | None = None,
        extra_properties: Iterable[PropertySpec] = (),
        turbulence: Turbulence | None = None,
    ):
        if fdm_hz <= 0:
            raise ValueError("fdm_hz must be positive")
        self.airframe = airframe if isinstance(airframe, Airframe) else resolve_airframe(airframe)
        self.name = name
        self.fdm_hz = int(fdm_hz)
        self.dt_s = 1.0 / self.fdm_hz
        self.origin = origin or GeodeticOrigin()
        self._east_m_per_rad, self._north_m_per_rad = self.origin.scale_m_per_rad()
        self._lat0_rad = math.radians(self.origin.lat_deg)
        self._lon0_rad = math.radians(self.origin.lon_deg)
        self._fdm = self._load()
        self._pm = self._fdm.get_property_manager()
        for path, code in INTEGRATORS.items():
            self._fdm[path] = code
        if seed is not None:
            self._fdm["simulation/randomseed"] = int(seed) % 2**31
        self.turbulence = turbulence
        if turbulence is not None:
            for path, value in turbulence.properties().items():
                self._fdm[path] = value
        self._nodes: dict[str, _Node] = {}
        for spec in (*CATALOGUE, *extra_properties):
            self._nodes[spec.key] = self._node(spec.path, spec.to_si)
        meta = self.airframe.metadata
        self.metadata = meta
        self._nodes["battery_capacity_wh"].set(
            battery_wh if battery_wh is not None else meta.battery.capacity_wh
        )
        self._nodes["battery_volts"].set(meta.battery.volts)
        self._wind_enu = (math.nan, math.nan, math.nan)
        self._bind_hot_path()
        self._run = self._fdm.run

    # ---- loading -------------------------------------------------------------------------
    def _load(self):
        """A new FGFDMExec with the model loaded at this glider's time step.

        The step is set BEFORE the model loads: JSBSim's FCS components (PIDs, filters,
        integrators, the battery's among them) take their dt when they are built, so a step
        set afterwards moves the rigid body but leaves them integrating with 1/120 s.
        """
        af = self.airframe
        exc_line = "JSBSim could not load it"
        with captured_native_output() as out:
            try:
                fdm = jsbsim.FGFDMExec(str(af.folder.parent))
                fdm.set_debug_level(0)
                fdm.set_dt(self.dt_s)
                ok = fdm.load_model_with_paths(
                    af.name,
                    str(af.folder.parent),
                    str(af.engines_dir),
                    str(af.systems_dir),
                    True,
                )
            except Exception as exc:  # JSBSim's BaseError family and friends
                ok = False
                err = str(exc).strip().splitlines()
                exc_line = err[-1].strip() if err else type(exc).__name__
        if not ok:
            lines = out.meaningful_lines()
            detail = lines[-1] if lines else exc_line
            raise AirframeError(af.model_xml, f"JSBSim could not load the model: {detail}")
        return fdm

    def _node(self, path: str, to_si: float = 1.0) -> _Node:
        if not self._pm.hasNode(path):
            raise AirframeError(
                self.airframe.model_xml,
                f"property '{path}' does not exist after load; skysurf needs it",
            )
        return _Node(self._pm.get_node(path, False), path, to_si)

    def _bind_hot_path(self) -> None:
        n = self._nodes
        self._get_lat = n["lat_rad"].get_raw
        self._get_lon = n["lon_rad"].get_raw
        self._get_alt = n["alt_m"].get_raw
        self._get_tas_fps = n["tas_mps"].get_raw
        self._get_p = n["p_radps"].get_raw
        self._get_q = n["q_radps"].get_raw
        self._get_r = n["r_radps"].get_raw
        self._get_roll = n["roll_rad"].get_raw
        self._get_pitch = n["pitch_rad"].get_raw
        self._get_battery = n["battery_used_wh"].get_raw
        # in GliderState's field order
        self._state_getters = tuple(
            n[k].get_raw
            for k in (
                "t_s",
                "lon_rad",
                "lat_rad",
                "alt_m",
                "tas_mps",
                "ve_mps",
                "vn_mps",
                "vd_mps",
                "roll_rad",
                "pitch_rad",
                "heading_rad",
                "p_radps",
                "q_radps",
                "r_radps",
                "alpha_rad",
                "beta_rad",
                "throttle_applied",
                "motor_current_a",
                "battery_power_w",
                "battery_used_wh",
                "battery_soc",
            )
        )
        self._set_wn = n["wind_north_mps"].set_raw
        self._set_we = n["wind_east_mps"].set_raw
        self._set_wd = n["wind_down_mps"].set_raw

    # ---- initial conditions --------------------------------------------------------------
    def reset(self, initial: InitialState) -> None:
        """Place the glider at `initial` (local frame, SI) and initialise JSBSim there."""
        lat, lon = self.origin.to_geodetic_rad(initial.x_m, initial.y_m)
        f = self._fdm
        f["ic/lat-geod-rad"] = lat
        f["ic/long-gc-rad"] = lon
        f["ic/terrain-elevation-ft"] = self.origin.alt_m * FT_PER_M
        f["ic/h-sl-ft"] = initial.alt_m * FT_PER_M
        f["ic/vt-fps"] = initial.tas_mps * FT_PER_M
        f["ic/psi-true-rad"] = initial.heading_rad
        f["ic/phi-rad"] = initial.bank_rad
        f["ic/gamma-rad"] = initial.flight_path_rad
        self.set_wind_enu(0.0, 0.0, 0.0)
        with captured_native_output():
            f.run_ic()
        self.check()

    # ---- inputs --------------------------------------------------------------------------
    def set_wind_enu(self, east_mps: float, north_mps: float, up_mps: float) -> None:
        """Set the air-mass velocity (east, north, up; m/s). An updraft is a positive up.

        Only components that changed are written: in the loop the updraft changes every
        wind tick while a horizontal wind, if any, is constant.
        """
        e0, n0, u0 = self._wind_enu
        if up_mps != u0:
            self._set_wd(-up_mps * FT_PER_M)
        if east_mps != e0 or north_mps != n0:
            self._set_we(east_mps * FT_PER_M)
            self._set_wn(north_mps * FT_PER_M)
        self._wind_enu = (east_mps, north_mps, up_mps)

    def set_controls(
        self,
        *,
        elevator: float | None = None,
        aileron: float | None = None,
        rudder: float | None = None,
        throttle: float | None = None,
        pitch_trim: float | None = None,
    ) -> None:
        """Set normalised pilot commands (surfaces in [-1, 1], throttle in [0, 1])."""
        for key, v in (
            ("elevator_cmd", elevator),
            ("aileron_cmd", aileron),
            ("rudder_cmd", rudder),
            ("throttle_cmd", throttle),
            ("pitch_trim_cmd", pitch_trim),
        ):
            if v is not None:
                self._nodes[key].set_raw(float(v))

    def property_node(self, path: str) -> _Node:
        """A checked, cached node for any existing JSBSim property (modes, gains, setpoints)."""
        node = self._nodes.get(path)
        if node is None:
            node = self._node(path)
            self._nodes[path] = node
        return node

    def get(self, path_or_key: str) -> float:
        """Read a catalogued quantity in SI (by key) or any existing property raw (by path)."""
        if path_or_key in BY_KEY:
            return self._nodes[path_or_key].get()
        return self.property_node(path_or_key).get_raw()

    def set(self, path: str, value: float) -> None:
        """Write an existing JSBSim property (raw units); writing a missing one is an error."""
        self.property_node(path).set_raw(float(value))

    # ---- stepping ------------------------------------------------------------------------
    def step(self, n_steps: int = 1) -> None:
        """Advance n FDM steps (1/fdm_hz each). The guard runs in `check`, not per step."""
        run = self._run
        for _ in range(n_steps):
            run()

    def position_m(self) -> tuple[float, float, float]:
        """(x east, y north, altitude) in metres: three node reads, for the wind loop."""
        return (
            (self._get_lon() - self._lon0_rad) * self._east_m_per_rad,
            (self._get_lat() - self._lat0_rad) * self._north_m_per_rad,
            self._get_alt(),
        )

    def check(self) -> None:
        """Raise FDMDivergedError if the state is not finite or has left the envelope.

        One chained comparison on raw values (False for NaN too); the reason is worked out
        only on failure, so the guard is cheap enough for the guidance rate.
        """
        alt_m = self._get_alt()
        tas_fps = self._get_tas_fps()
        rates = self._get_p() ** 2 + self._get_q() ** 2 + self._get_r() ** 2
        if (
            ALT_RANGE_M[0] <= alt_m <= ALT_RANGE_M[1]
            and tas_fps <= _MAX_TAS_FPS
            and rates <= _MAX_RATE_SQ
            and math.isfinite(self._get_roll() + self._get_pitch() + self._get_battery())
        ):
            return
        raise FDMDivergedError(self.name, self.time_s, self._divergence_reason())

    def _divergence_reason(self) -> str:
        n = self._nodes
        vals = {
            k: n[k].get()
            for k in ("alt_m", "tas_mps", "roll_rad", "pitch_rad", "p_radps", "q_radps", "r_radps")
        }
        if not all(math.isfinite(v) for v in vals.values()):
            return "state is not finite"
        if not ALT_RANGE_M[0] <= vals["alt_m"] <= ALT_RANGE_M[1]:
            return f"altitude {vals['alt_m']:.0f} m out of range"
        if vals["tas_mps"] > MAX_TAS_MPS:
            return f"airspeed {vals['tas_mps']:.0f} m/s out of range"
        return "body rates out of range"

    # ---- outputs -------------------------------------------------------------------------
    @property
    def time_s(self) -> float:
        return self._nodes["t_s"].get_raw()

    def state(self) -> GliderState:
        """The full SI state (about 20 cached-node reads; built positionally because guidance
        calls it for every glider at guidance_hz)."""
        g = self._state_getters
        f = M_PER_FT
        return GliderState(
            g[0](),
            (g[1]() - self._lon0_rad) * self._east_m_per_rad,
            (g[2]() - self._lat0_rad) * self._north_m_per_rad,
            g[3](),
            g[4]() * f,
            g[5]() * f,
            g[6]() * f,
            -g[7]() * f,
            g[8](),
            g[9](),
            g[10](),
            g[11](),
            g[12](),
            g[13](),
            g[14](),
            g[15](),
            g[16](),
            g[17](),
            g[18](),
            g[19](),
            g[20](),
        )

    def turbulence_enu_mps(self) -> tuple[float, float, float]:
        """JSBSim's turbulence velocity now (east, north, up; m/s): zero without turbulence."""
        f = self._fdm
        return (
            f["atmosphere/turb-east-fps"] * M_PER_FT,
            f["atmosphere/turb-north-fps"] * M_PER_FT,
            -f["atmosphere/turb-down-fps"] * M_PER_FT,
        )

    def mass_kg(self) -> float:
        """The aircraft's mass now (JSBSim's inertia/mass-slugs, in kg)."""
        return self.get("inertia/mass-slugs") * KG_PER_SLUG

    @property
    def jsbsim(self):
        """The underlying FGFDMExec (for tools and tests that compare against bare JSBSim)."""
        return self._fdm
