"""One tuning episode: a candidate's gains flown on a reference in closed loop in JSBSim.

Every episode builds a fresh `Glider` (about 4 ms), so its score is a pure function of the
gains and the reference: the order in which a tuner evaluates candidates changes nothing.
The glider settles at the reference's operating point, then flies the segments back to back;
commands and the light seeded gust are written at the guidance rate, the response is
sampled at `record_hz`. Each tracked signal's score is its integrated absolute error divided
by the segment's amplitude and by the time it was scored (dimensionless; 0.1 means an
average error of a tenth of the step). Control effort is the total variation of the four
actuators (aileron, elevator, rudder, throttle) per scored second (normalised units per s).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from skysurf.autopilot.autopilot import Autopilot, Setpoints
from skysurf.autopilot.modes import FlightMode, LateralMode
from skysurf.errors import FDMDivergedError
from skysurf.fdm.airframe import Airframe, resolve_airframe
from skysurf.fdm.glider import Glider, InitialState
from skysurf.guidance.waypoints import Route, bearing_rad
from skysurf.seeds import stream
from skysurf.tuning.reference import OBJECTIVES, TRACKED, Reference, SegmentMode, Signal

ACTUATORS = (
    "fcs/left-aileron-pos-norm",
    "fcs/elevator-pos-norm",
    "fcs/rudder-pos-norm",
    "fcs/throttle-applied-norm",
)
_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class EpisodeConfig:
    """Rates and caps of an episode."""

    fdm_hz: int = 120  # the FDM rate the episode and its step checks fly at
    record_hz: int = 40  # response sampling (divides fdm_hz)
    guidance_hz: int = 10  # commands, path guidance and gusts (divides record_hz)
    error_cap: float = 5.0  # a sample's normalised error counts at most this much
    diverged_effort: float = 10.0  # effort score of an episode whose FDM diverged
    floor_alt_m: float = 100.0  # below this the candidate counts as diverged
    route_accept_m: float = 30.0
    inner_loop: str = "pid"  # the registered inner loop under the tuned outer gains


@dataclass
class Episode:
    """Scores of one episode and (if recorded) its time series."""

    scores: dict[str, float]
    diverged: bool
    reason: str = ""
    series: dict[str, np.ndarray] = field(default_factory=dict, repr=False)

    @property
    def objectives(self) -> np.ndarray:
        return np.asarray([self.scores[k] for k in OBJECTIVES])

    @property
    def aggregate(self) -> float:
        """Aggregate tracking error: the sum of the six normalised errors."""
        return float(sum(self.scores[k] for k in TRACKED))


def _wrap_pi(a: np.ndarray) -> np.ndarray:
    return (a + math.pi) % _TWO_PI - math.pi


def _gusts(ref: Reference, n: int, dt_s: float) -> np.ndarray:
    """An Ornstein-Uhlenbeck gust (east, north, up) per guidance tick, from the gust seed."""
    rng = stream(ref.gust_seed, "tuning/gust")
    a = math.exp(-dt_s / ref.gust_tau_s)
    sd = np.array([1.0, 1.0, 0.5]) * ref.gust_sd_mps
    out = np.zeros((n, 3))
    w = rng.normal(size=3) * sd
    noise = rng.normal(size=(n, 3)) * sd * math.sqrt(1.0 - a * a)
    for k in range(n):
        out[k] = w
        w = a * w + noise[k]
    return out


def _path_distance(x: np.ndarray, y: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Distance from each (x, y) to a polyline (rows of points), vectorised over samples."""
    p = np.column_stack([x, y])
    best = np.full(len(p), np.inf)
    for a, b in itertools.pairwise(poly):
        ab = b - a
        t = np.clip(((p - a) @ ab) / float(ab @ ab), 0.0, 1.0)
        d = np.hypot(*(p - (a + t[:, None] * ab)).T)
        best = np.minimum(best, d)
    return best


class _Commander:
    """Turns the segment schedule into autopilot modes and setpoints, tick by tick."""

    def __init__(self, ap: Autopilot, ref: Reference, accept_m: float):
        self.ap = ap
        self.ref = ref
        self.accept_m = accept_m
        self.index = -1
        self.base = 0.0
        self.cmd = {"bank": 0.0, "pitch": 0.0, "heading": 0.0, "alt": ref.alt_m}
        self.cmd["va"] = ref.airspeed_mps
        self.route: Route | None = None
        self.polylines: dict[int, np.ndarray] = {}

    def begin(self, index: int, state) -> None:
        """Engage a segment's mode and capture the values its steps are relative to."""
        seg = self.ref.segments[index]
        ap, c = self.ap, self.cmd
        self.index = index
        c["bank"] = 0.0
        c["va"] = self.ref.airspeed_mps
        if seg.mode is SegmentMode.GLIDE_BANK:
            ap.engage(FlightMode.GLIDE, LateralMode.BANK)
        elif seg.mode is SegmentMode.GLIDE_PITCH:
            c["pitch"] = state.pitch_rad
            ap.engage(FlightMode.GLIDE, LateralMode.BANK, glide_pitch_hold=True)
        elif seg.mode is SegmentMode.GLIDE_HEADING:
            c["heading"] = state.heading_rad
            ap.engage(FlightMode.GLIDE, LateralMode.HEADING)
        else:
            c["heading"] = state.heading_rad
            c["alt"] = state.alt_m
            ap.engage(FlightMode.POWERED_LEVEL, LateralMode.HEADING)
        self.base = {
            Signal.PHI: 0.0,
            Signal.THETA: c["pitch"],
            Signal.PSI: c["heading"],
            Signal.Z: c["alt"],
            Signal.VA: c["va"],
            Signal.PATH: 0.0,
        }[seg.signal]
        self.route = None
        if seg.signal is Signal.PATH:
            track = math.atan2(state.ve_mps, state.vn_mps)
            along = np.array([math.sin(track), math.cos(track)])  # east, north
            right = np.array([math.cos(track), -math.sin(track)])
            origin = np.array([state.x_m, state.y_m])
            pts = [(0.0, seg.cross_offset_m), *seg.route]
            poly = np.array([origin + a * along + r * right for a, r in pts])
            self.polylines[index] = poly
            self.route = Route.of([tuple(p) for p in poly[1:]], self.accept_m)

    def tick(self, t_seg_s: float, state) -> None:
        """Apply the steps due at `t_seg_s` and the path guidance, then write the setpoints."""
        seg = self.ref.segments[self.index]
        c = self.cmd
        offset = 0.0
        for t0, v in seg.steps:
            if t_seg_s + 1e-9 >= t0:
                offset = v
        key = {
            Signal.PHI: "bank",
            Signal.THETA: "pitch",
            Signal.PSI: "heading",
            Signal.Z: "alt",
            Signal.VA: "va",
        }.get(seg.signal)
        if key is not None:
            c[key] = self.base + offset
        if self.route is not None:
            xy = (state.x_m, state.y_m)
            self.route.advance(xy)
            if not self.route.done:
                c["heading"] = bearing_rad(xy, self.route.target)
        self.ap.command(
            Setpoints(
                bank_rad=c["bank"],
                heading_rad=c["heading"],
                pitch_rad=c["pitch"],
                altitude_m=c["alt"],
                airspeed_mps=c["va"],
            )
        )


def fly_episode(
    reference: Reference,
    gains: dict[str, float] | None = None,
    airframe: Airframe | str | None = None,
    *,
    config: EpisodeConfig | None = None,
    record: bool = False,
) -> Episode:
    """Fly `reference` with `gains` (others at the airframe's defaults) and score it."""
    cfg = config or EpisodeConfig()
    af = airframe if isinstance(airframe, Airframe) else resolve_airframe(airframe)
    if cfg.fdm_hz % cfg.record_hz:
        raise ValueError(f"record_hz {cfg.record_hz} does not divide fdm_hz {cfg.fdm_hz}")
    glider = Glider(af, fdm_hz=cfg.fdm_hz, name="tuning")
    ap = Autopilot(glider, cfg.inner_loop)
    if gains:
        ap.set_gains(gains)
    ref = reference
    glider.reset(InitialState(alt_m=ref.alt_m, tas_mps=ref.airspeed_mps))
    ap.command(Setpoints(bank_rad=0.0, airspeed_mps=ref.airspeed_mps))
    ap.engage(FlightMode.GLIDE, LateralMode.BANK)

    fdm_hz = glider.fdm_hz
    per_rec = fdm_hz // cfg.record_hz
    rec_per_guid = cfg.record_hz // cfg.guidance_hz
    n_guid = round(ref.duration_s * cfg.guidance_hz)
    settle_ticks = round(ref.settle_s * cfg.guidance_hz)
    seg_start = [settle_ticks]
    for seg in ref.segments:
        seg_start.append(seg_start[-1] + round(seg.duration_s * cfg.guidance_hz))
    gust = _gusts(ref, n_guid, 1.0 / cfg.guidance_hz)
    n_rec = n_guid * rec_per_guid
    cols = ("t_s", "seg", "roll", "pitch", "heading", "alt", "tas", "x", "y")
    cmds = ("bank_cmd", "pitch_cmd", "heading_cmd", "alt_cmd", "va_cmd")
    data = {k: np.full(n_rec, np.nan) for k in (*cols, *cmds, *ACTUATORS)}
    data["seg"][:] = -1
    act_nodes = [glider.property_node(p).get_raw for p in ACTUATORS]
    commander = _Commander(ap, ref, cfg.route_accept_m)

    diverged, reason, k_rec = False, "", 0
    seg_index = -1
    try:
        for k in range(n_guid):
            s = glider.state()
            if s.alt_m < cfg.floor_alt_m:
                raise FDMDivergedError("tuning", s.t_s, f"altitude {s.alt_m:.0f} m below floor")
            if seg_index + 1 < len(ref.segments) and k >= seg_start[seg_index + 1]:
                seg_index += 1
                commander.begin(seg_index, s)
            if seg_index >= 0:
                commander.tick((k - seg_start[seg_index]) / cfg.guidance_hz, s)
            glider.set_wind_enu(*gust[k])
            c = commander.cmd
            for _ in range(rec_per_guid):
                glider.step(per_rec)
                s = glider.state()
                row = (s.t_s, seg_index, s.roll_rad, s.pitch_rad, s.heading_rad, s.alt_m)
                row += (s.tas_mps, s.x_m, s.y_m, c["bank"], c["pitch"], c["heading"])
                row += (c["alt"], c["va"], *(get() for get in act_nodes))
                for name, v in zip(data, row, strict=True):
                    data[name][k_rec] = v
                k_rec += 1
            glider.check()
    except FDMDivergedError as exc:
        diverged, reason = True, exc.reason

    scores = _score(ref, data, k_rec, commander.polylines, cfg)
    if diverged:
        scores["effort"] = max(scores["effort"], cfg.diverged_effort)
    series = {}
    if record:
        series = {k: v[:k_rec].copy() for k, v in data.items()}
        series["ref_polylines"] = commander.polylines
    return Episode(scores=scores, diverged=diverged, reason=reason, series=series)


def _score(ref: Reference, data: dict, n_done: int, polylines: dict, cfg: EpisodeConfig) -> dict:
    """Normalised IAE per signal and effort; samples not flown (divergence) count at the cap."""
    dt = 1.0 / cfg.record_hz
    seg = data["seg"]
    iae = {k: 0.0 for k in TRACKED}
    time_s = {k: 0.0 for k in TRACKED}
    for i, segment in enumerate(ref.segments):
        key = segment.signal.value
        n_seg = round(segment.duration_s * cfg.record_hz)
        mask = seg[:n_done] == i
        if segment.signal is Signal.PATH:
            poly = polylines.get(i)
            err = (
                _path_distance(data["x"][:n_done][mask], data["y"][:n_done][mask], poly)
                if poly is not None
                else np.zeros(0)
            )
        else:
            meas, cmd = {
                Signal.PHI: ("roll", "bank_cmd"),
                Signal.THETA: ("pitch", "pitch_cmd"),
                Signal.PSI: ("heading", "heading_cmd"),
                Signal.Z: ("alt", "alt_cmd"),
                Signal.VA: ("tas", "va_cmd"),
            }[segment.signal]
            err = data[cmd][:n_done][mask] - data[meas][:n_done][mask]
            if segment.signal is Signal.PSI:
                err = _wrap_pi(err)
        norm = np.minimum(np.abs(err) / segment.amplitude, cfg.error_cap)
        missing = max(n_seg - len(norm), 0)
        iae[key] += (float(np.sum(norm)) + missing * cfg.error_cap) * dt
        time_s[key] += n_seg * dt
    scores = {k: iae[k] / time_s[k] if time_s[k] > 0 else 0.0 for k in TRACKED}
    scored = seg[:n_done] >= 0
    total_var = 0.0
    for name in ACTUATORS:
        u = data[name][:n_done][scored]
        if len(u) > 1:
            total_var += float(np.sum(np.abs(np.diff(u))))
    n_scored = max(int(np.sum(scored)), 1)
    scores["effort"] = total_var / (n_scored * dt)
    return scores
