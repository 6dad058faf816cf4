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
from collections.abc import Callable, Sequence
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


class _Flights:
    """Every glide of one polar: same airframe, altitude and durations; each flown once."""

    def __init__(
        self, airframe: Airframe, *, alt_m: float, settle_s: float, measure_s: float, fdm_hz: int
    ):
        self.airframe = airframe
        self.kw = {"alt_m": alt_m, "settle_s": settle_s, "measure_s": measure_s, "fdm_hz": fdm_hz}
        self.flown: dict[tuple[float, float], GlideSample] = {}

    def __call__(self, airspeed_mps: float, bank_rad: float = 0.0) -> GlideSample:
        key = (round(airspeed_mps, 6), round(bank_rad, 6))
        if key not in self.flown:
            self.flown[key] = fly_glide(self.airframe, airspeed_mps, bank_rad=bank_rad, **self.kw)
        return self.flown[key]

    def samples(self, bank_rad: float) -> tuple[GlideSample, ...]:
        key = round(bank_rad, 6)
        return tuple(s for (_, b), s in sorted(self.flown.items()) if b == key)


def _stall(fly: _Flights, lowest_steady: float) -> tuple[GlideSample, float]:
    """Bisect the commanded speed between the lowest steady glide and an unsteady one below.

    Returns the lowest steady glide found and the final bracket width. Below the stall the
    glide is not steady (it departs, or cannot hold the commanded speed); above it, it is.
    """
    hi = lowest_steady
    lo = max(STALL_SEARCH_FLOOR_MPS, hi - 1.0)
    below = [s.commanded_mps for s in fly.samples(0.0) if not s.steady and s.commanded_mps < hi]
    if below:
        lo = max(below)
    while fly(lo).steady:  # the sweep started above the stall: step down until it fails
        hi = lo
        if lo <= STALL_SEARCH_FLOOR_MPS:
            raise AirframeError(
                fly.airframe.model_xml,
                f"steady glide even at {lo:.1f} m/s: no stall found above the search floor",
            )
        lo = max(STALL_SEARCH_FLOOR_MPS, lo - 0.5)
    while hi - lo > STALL_RESOLUTION_MPS:
        mid = 0.5 * (lo + hi)
        if fly(mid).steady:
            hi = mid
        else:
            lo = mid
    return fly(hi), hi - lo


def _extreme(
    samples: Sequence[GlideSample], value: Callable[[GlideSample], float], sign: float
) -> tuple[float, float, int, int]:
    """The extreme of sign*value over steady samples (by airspeed), refined by a parabola.

    Returns (airspeed, value, index of the best sample, number of steady samples). The fit
    uses the best sample and up to FIT_HALF_POINTS steady neighbours each side; its vertex
    is taken only if the parabola curves the right way and the vertex lies inside the
    fitted points, otherwise the best sample itself.
    """
    pts = sorted((s.airspeed_mps, value(s)) for s in samples if s.steady)
    if len(pts) < 3:
        raise ValueError("fewer than three steady glides to fit")
    v = np.array([p[0] for p in pts])
    y = np.array([p[1] for p in pts])
    i = int(np.argmax(sign * y))
    j0, j1 = max(0, i - FIT_HALF_POINTS), min(len(v), i + FIT_HALF_POINTS + 1)
    best_v, best_y = float(v[i]), float(y[i])
    if j1 - j0 >= 3:
        x0 = v[i]
        a, b, c = np.polyfit(v[j0:j1] - x0, y[j0:j1], 2)
        if sign * a < 0.0:
            xv = -b / (2.0 * a)
            if v[j0] <= x0 + xv <= v[j1 - 1]:
                best_v, best_y = float(x0 + xv), float(c - b * b / (4.0 * a))
    return best_v, best_y, i, len(v)


def _refine(
    fly: _Flights,
    centre_mps: float,
    value: Callable[[GlideSample], float],
    sign: float,
    *,
    bank_rad: float = 0.0,
    floor_mps: float = 0.0,
) -> tuple[float, float]:
    """Fly a fine grid around `centre_mps` and return the refined extreme (speed, value).

    The grid is extended upward while the best steady glide is its fastest one; its lower
    end never goes below `floor_mps` (the stall), where a best point at the edge is a true
    boundary optimum.
    """
    n = round(FINE_HALF_WIDTH_MPS / FINE_STEP_MPS)
    ks = range(-n, n + 1)
    top = centre_mps + n * FINE_STEP_MPS
    for _ in range(6):
        for k in ks:
            v = centre_mps + k * FINE_STEP_MPS
            if v >= floor_mps:
                fly(v, bank_rad)
        near = [
            s
            for s in fly.samples(bank_rad)
            if centre_mps - (n + 0.5) * FINE_STEP_MPS <= s.commanded_mps <= top + 1e-9
        ]
        best_v, best_y, i, count = _extreme(near, value, sign)
        if i < count - 1:
            return best_v, best_y
        ks = range(n + 1, n + 4)  # the optimum is at the top of the grid: go further up
        n += 3
        top = centre_mps + n * FINE_STEP_MPS
    return best_v, best_y


def fly_polar(
    aircraft: Airframe | str | Path | None = None,
    *,
    speeds_mps: Sequence[float] | None = None,
    alt_m: float = START_ALT_M,
    settle_s: float = SETTLE_S,
    measure_s: float = MEASURE_S,
    circling_bank_rad: float | None = None,
    fdm_hz: int = FDM_HZ,
) -> Polar:
    """Fly an airframe's glide polar in JSBSim (default: the bundled Phoenix 2400), every
    glide at `fdm_hz` (the scenario's FDM rate: the polar is the one the mission flies).

    1. straight glides at `speeds_mps` (default 6-16 m/s every 1 m/s);
    2. the stall: bisection on the commanded speed down to STALL_RESOLUTION_MPS;
    3. minimum sink and best L/D: fine glides (FINE_STEP_MPS apart) around the coarse
       optimum, refined by a parabola through the points around it;
    4. circling sink at `circling_bank_rad` (default: the airframe's circling bank): glides
       from the straight min-sink speed times sqrt(1/cos(bank)) upward, minimum refined the
       same way.
    """
    af = _airframe(aircraft)
    if circling_bank_rad is None:
        circling_bank_rad = math.radians(af.metadata.guidance.circling_bank_deg)
    speeds = DEFAULT_SPEEDS_MPS if speeds_mps is None else tuple(float(v) for v in speeds_mps)
    if not speeds or min(speeds) <= 0.0:
        raise ValueError("speeds_mps must hold positive airspeeds")
    fly = _Flights(af, alt_m=alt_m, settle_s=settle_s, measure_s=measure_s, fdm_hz=fdm_hz)
    for v in speeds:
        fly(v)
    steady = [s for s in fly.samples(0.0) if s.steady]
    if len(steady) < 3:
        raise AirframeError(
            af.model_xml,
            f"only {len(steady)} steady glides between {min(speeds):.1f} and "
            f"{max(speeds):.1f} m/s; the polar needs at least three",
        )

    stall, stall_res = _stall(fly, min(s.commanded_mps for s in steady))
    floor = stall.commanded_mps

    def sink(s: GlideSample) -> float:
        return s.sink_mps

    def ld(s: GlideSample) -> float:
        return s.ld

    coarse = [s for s in fly.samples(0.0) if s.steady]
    centre = min(coarse, key=sink).commanded_mps
    min_sink_v, min_sink = _refine(fly, centre, sink, -1.0, floor_mps=floor)
    centre = max(coarse, key=ld).commanded_mps
    best_v, best_ld = _refine(fly, centre, ld, +1.0, floor_mps=floor)

    # Circling: the stall and the min-sink speed rise by sqrt(load factor) = sqrt(1/cos).
    scale = math.sqrt(1.0 / math.cos(circling_bank_rad))
    centre = min_sink_v * scale
    circ_v, circ_sink = _refine(
        fly, centre, sink, -1.0, bank_rad=circling_bank_rad, floor_mps=floor * scale
    )

    return Polar(
        aircraft=af.name,
        start_alt_m=float(alt_m),
        settle_s=float(settle_s),
        measure_s=float(measure_s),
        fdm_hz=int(fdm_hz),
        samples=fly.samples(0.0),
        circling_samples=fly.samples(circling_bank_rad),
        stall_mps=stall.airspeed_mps,
        stall_resolution_mps=stall_res,
        min_sink_mps=min_sink,
        min_sink_speed_mps=min_sink_v,
        best_ld=best_ld,
        best_glide_speed_mps=best_v,
        circling_bank_rad=float(circling_bank_rad),
        circling_sink_mps=circ_sink,
        circling_speed_mps=circ_v,
    )
