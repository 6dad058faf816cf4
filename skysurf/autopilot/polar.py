"""The glide polar an airframe FLIES in JSBSim, measured from settled closed-loop glides.

JSBSim cannot trim an unpowered glider, so every figure here comes from flight: the glider
starts at the commanded airspeed, the XML autopilot holds that airspeed on pitch with the
prop folded (`FlightMode.GLIDE`) and a bank angle on the ailerons, and once the glide has
settled its airspeed, sink rate and glide ratio are averaged over a window. Nothing is
computed from the model's coefficients.

Comparability: the autopilot holds TRUE airspeed, and the speeds of a polar scale with
1/sqrt(air density). Every glide of one polar therefore starts at the same altitude and
settles and measures for the same durations, so all samples lie in one altitude band
(reported per sample, with the density). The default band is the middle of the mission
altitudes (200-1000 m MSL): the speeds guidance commands there are the ones measured here.

Deterministic: no randomness anywhere, and every glide flies a fresh FDM, so a sample does
not depend on what was flown before it.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from skysurf.autopilot.autopilot import Autopilot, Setpoints
from skysurf.autopilot.modes import FlightMode, LateralMode
from skysurf.errors import AirframeError, FDMDivergedError
from skysurf.fdm.airframe import Airframe, resolve_airframe
from skysurf.fdm.glider import Glider, InitialState
from skysurf.units import DEG_PER_RAD, M_PER_FT

KG_M3_PER_SLUG_FT3 = 515.378818

# One polar, one altitude band: every glide starts here and flies the same durations.
START_ALT_M = 600.0
SETTLE_S = 30.0
MEASURE_S = 20.0
FDM_HZ = 120

# What "steady" means over the measurement window.
AIRSPEED_TOL_MPS = 0.15  # |mean airspeed - command|
AIRSPEED_STD_MAX_MPS = 0.05
SINK_STD_MAX_MPS = 0.05
BANK_TOL_RAD = math.radians(2.0)  # |mean bank - command|
SATURATION_MARGIN = 1e-3  # an output this close to its limit counts as on the limit

# The sweep.
DEFAULT_SPEEDS_MPS = tuple(float(v) for v in np.arange(6.0, 16.0 + 1e-9, 1.0))
STALL_RESOLUTION_MPS = 0.02  # bisection stops when the bracket is this narrow
STALL_SEARCH_FLOOR_MPS = 3.0
FINE_STEP_MPS = 0.15  # spacing of the refinement glides around an optimum
FINE_HALF_WIDTH_MPS = 0.6
CIRCLING_BANK_RAD = math.radians(30.0)
FIT_HALF_POINTS = 2  # points each side of the extreme used in the parabola fit


@dataclass(frozen=True)
class GlideSample:
    """One settled glide: means and spreads over the measurement window (SI)."""

    commanded_mps: float
    bank_rad: float
    airspeed_mps: float  # mean true airspeed
    sink_mps: float  # mean sink rate, positive down, from the vertical speed
    ld: float  # mean horizontal speed / mean sink
    airspeed_std_mps: float
    sink_std_mps: float
    alpha_rad: float
    elevator_rad: float
    roll_rad: float
    alt_m: float  # mean altitude over the window
    rho_kgpm3: float  # mean air density over the window
    steady: bool
    reason: str = ""  # why it is not steady ("" when steady)

    def to_dict(self) -> dict:
        return {k: _json_value(v) for k, v in asdict(self).items()}


@dataclass(frozen=True)
class Polar:
    """An airframe's flown glide polar and the figures guidance needs (SI)."""

    aircraft: str
    start_alt_m: float
    settle_s: float
    measure_s: float
    fdm_hz: int
    samples: tuple[GlideSample, ...]  # straight glides, by commanded speed
    circling_samples: tuple[GlideSample, ...]  # at circling_bank_rad, by commanded speed
    stall_mps: float  # lowest airspeed held in a steady straight glide
    stall_resolution_mps: float  # width of the final bisection bracket (commanded speed)
    min_sink_mps: float
    min_sink_speed_mps: float
    best_ld: float
    best_glide_speed_mps: float
    circling_bank_rad: float
    circling_sink_mps: float
    circling_speed_mps: float

    @property
    def steady_samples(self) -> tuple[GlideSample, ...]:
        return tuple(s for s in self.samples if s.steady)

    def _curve(self, field: str) -> tuple[np.ndarray, np.ndarray]:
        pts = sorted((s.airspeed_mps, getattr(s, field)) for s in self.steady_samples)
        return np.array([p[0] for p in pts]), np.array([p[1] for p in pts])

    def sink_at(self, airspeed_mps: float) -> float:
        """Straight-glide sink rate interpolated between steady samples."""
        v, y = self._curve("sink_mps")
        return float(np.interp(airspeed_mps, v, y, left=math.nan, right=math.nan))

    def ld_at(self, airspeed_mps: float) -> float:
        """Straight-glide L/D interpolated between steady samples."""
        v, y = self._curve("ld")
        return float(np.interp(airspeed_mps, v, y, left=math.nan, right=math.nan))

    def to_dict(self) -> dict:
        d = {
            k: _json_value(v)
            for k, v in asdict(self).items()
            if k not in ("samples", "circling_samples")
        }
        d["circling_bank_deg"] = self.circling_bank_rad * DEG_PER_RAD
        d["samples"] = [s.to_dict() for s in self.samples]
        d["circling_samples"] = [s.to_dict() for s in self.circling_samples]
        return d

    def format_table(self) -> str:
        steady = self.steady_samples
        alts = [s.alt_m for s in (*steady, *self.circling_samples) if s.steady]
        rhos = [s.rho_kgpm3 for s in (*steady, *self.circling_samples) if s.steady]
        bank_deg = self.circling_bank_rad * DEG_PER_RAD
        lines = [
            f"Glide polar of {self.aircraft}, flown in JSBSim (airspeed held on pitch, prop "
            f"folded; each glide from {self.start_alt_m:.0f} m, {self.settle_s:.0f} s settle, "
            f"{self.measure_s:.0f} s measured)",
            f"altitude band {min(alts):.0f}-{max(alts):.0f} m, "
            f"air density {min(rhos):.3f}-{max(rhos):.3f} kg/m^3; speeds are true airspeeds",
            f"  stall (lowest steady glide)  {self.stall_mps:6.2f} m/s"
            f"  (search resolution {self.stall_resolution_mps:.3f} m/s)",
            f"  minimum sink                 {self.min_sink_mps:6.3f} m/s"
            f"  at {self.min_sink_speed_mps:.2f} m/s",
            f"  best glide                   L/D {self.best_ld:5.2f}"
            f"  at {self.best_glide_speed_mps:.2f} m/s",
            f"  circling sink at {bank_deg:.0f} deg bank  {self.circling_sink_mps:6.3f} m/s"
            f"  at {self.circling_speed_mps:.2f} m/s",
            "",
            "   cmd    bank  airspeed    sink    L/D   std(v)  std(w)  alpha  elev    alt  steady",
            "   m/s     deg       m/s     m/s            m/s     m/s    deg   deg      m",
        ]
        for s in (*self.samples, *self.circling_samples):
            lines.append(
                f"{s.commanded_mps:6.2f} {s.bank_rad * DEG_PER_RAD:6.1f} {s.airspeed_mps:9.3f}"
                f" {s.sink_mps:7.3f} {s.ld:6.2f} {s.airspeed_std_mps:7.3f} {s.sink_std_mps:7.3f}"
                f" {s.alpha_rad * DEG_PER_RAD:6.2f} {s.elevator_rad * DEG_PER_RAD:5.1f}"
                f" {s.alt_m:6.0f}  {'yes' if s.steady else 'no: ' + s.reason}"
            )
        return "\n".join(lines)


def _json_value(v):
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def _airframe(aircraft: Airframe | str | Path | None) -> Airframe:
    return aircraft if isinstance(aircraft, Airframe) else resolve_airframe(aircraft)


def fly_glide(
    aircraft: Airframe | str | Path | None,
    airspeed_mps: float,
    *,
    bank_rad: float = 0.0,
    settle_s: float = SETTLE_S,
    measure_s: float = MEASURE_S,
    alt_m: float = START_ALT_M,
    fdm_hz: int = FDM_HZ,
) -> GlideSample:
    """Fly one glide at a commanded airspeed and bank; average it once it has settled.

    The glider starts level at the commanded airspeed and heading north, GLIDE mode (airspeed
    on pitch, throttle off) with bank hold engaged from the first step. After `settle_s` the
    state is read every FDM step for `measure_s`. A glide whose FDM diverges is returned as
    not steady rather than raised.
    """
    if airspeed_mps <= 0.0 or settle_s < 0.0 or measure_s <= 0.0:
        raise ValueError("airspeed and measure_s must be positive, settle_s non-negative")
    glider = Glider(_airframe(aircraft), fdm_hz=fdm_hz, name=f"polar-{airspeed_mps:.3f}")
    glider.reset(InitialState(alt_m=alt_m, tas_mps=airspeed_mps, bank_rad=bank_rad))
    ap = Autopilot(glider)
    ap.engage(FlightMode.GLIDE, LateralMode.BANK)
    ap.command(Setpoints(airspeed_mps=airspeed_mps, bank_rad=bank_rad))

    n = glider.property_node
    elev_cmd = n("ap/elevator-cmd-norm").get_raw
    elev_limit = n("ap/elevator-limit-norm").get_raw()
    pitch_cmd = n("ap/pitch-cmd-rad").get_raw
    pitch_lo, pitch_hi = n("ap/pitch-min-rad").get_raw(), n("ap/pitch-max-rad").get_raw()
    reads = (
        n("velocities/vtrue-fps").get_raw,
        n("velocities/v-down-fps").get_raw,
        n("velocities/v-north-fps").get_raw,
        n("velocities/v-east-fps").get_raw,
        n("aero/alpha-rad").get_raw,
        n("fcs/elevator-pos-rad").get_raw,
        n("attitude/phi-rad").get_raw,
        n("position/h-sl-meters").get_raw,
        n("atmosphere/rho-slugs_ft3").get_raw,
    )

    n_settle = round(settle_s * fdm_hz)
    n_measure = round(measure_s * fdm_hz)
    rows = np.empty((n_measure, len(reads)))
    saturated = False
    run = glider.jsbsim.run
    try:
        for _ in range(n_settle // fdm_hz):
            glider.step(fdm_hz)
            glider.check()
        glider.step(n_settle % fdm_hz)
        for i in range(n_measure):
            run()
            rows[i] = [r() for r in reads]
            e, p = elev_cmd(), pitch_cmd()
            if (
                abs(e) >= elev_limit - SATURATION_MARGIN
                or p <= pitch_lo + SATURATION_MARGIN
                or p >= pitch_hi - SATURATION_MARGIN
            ):
                saturated = True
            if i % fdm_hz == 0:
                glider.check()
        glider.check()
    except FDMDivergedError as exc:
        nan = math.nan
        return GlideSample(
            airspeed_mps, bank_rad, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan,
            steady=False, reason=f"diverged: {exc.reason}",
        )  # fmt: skip

    tas = rows[:, 0] * M_PER_FT
    sink = rows[:, 1] * M_PER_FT
    horiz = np.hypot(rows[:, 2], rows[:, 3]) * M_PER_FT
    v_mean, w_mean = float(tas.mean()), float(sink.mean())
    v_std, w_std = float(tas.std()), float(sink.std())
    roll = float(rows[:, 6].mean())
    reasons = []
    if abs(v_mean - airspeed_mps) > AIRSPEED_TOL_MPS:
        reasons.append(f"airspeed {v_mean:.2f} m/s")
    if v_std > AIRSPEED_STD_MAX_MPS or w_std > SINK_STD_MAX_MPS:
        reasons.append("not settled")
    if saturated:
        reasons.append("elevator or pitch on its limit")
    if abs(roll - bank_rad) > BANK_TOL_RAD:
        reasons.append(f"bank {roll * DEG_PER_RAD:.1f} deg")
    if w_mean <= 0.0:
        reasons.append("climbing")
    return GlideSample(
        commanded_mps=float(airspeed_mps),
        bank_rad=float(bank_rad),
        airspeed_mps=v_mean,
        sink_mps=w_mean,
        ld=float(horiz.mean()) / w_mean if w_mean > 0.0 else math.inf,
        airspeed_std_mps=v_std,
        sink_std_mps=w_std,
        alpha_rad=float(rows[:, 4].mean()),
        elevator_rad=float(rows[:, 5].mean()),
        roll_rad=roll,
        alt_m=float(rows[:, 7].mean()),
        rho_kgpm3=float(rows[:, 8].mean()) * KG_M3_PER_SLUG_FT3,
        steady=not reasons,
        reason="; ".join(reasons),
    )
