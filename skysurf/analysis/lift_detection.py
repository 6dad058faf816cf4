"""Lift detection measured against the truth, from a finished run folder.

The truth is the telemetry's ``lift_true_mps``: the world's thermal updraft at the glider
(JSBSim's turbulence is not in it: a gust is not lift). At the telemetry rate, per glider:

- **usable lift encounter**: a run of samples with a true updraft of at least 0.5 m/s, the
  motor off and the mission not ended, lasting at least 5 s of the glider's path, with the
  glider not circling in lift (first turn, exploit, chase) 5 s before it begins;
- **firing**: the state machine acting on the lift detector (a transition to ``first_turn``
  "lift met"); an encounter is **detected** when one falls within 10 s of its start (or up
  to 5 s before it: a detector may fire on the rising edge, where the updraft is still
  below 0.5 m/s);
- **false alarm**: a firing with a true updraft below 0.5 m/s at every sample within 5 s of
  it, before and after; counted per glider-hour of motor-off flight before the mission's end;
- **centring time** of a detected encounter: from the firing to the first sample at which the
  true updraft's one-circle (15 s) running mean reaches 80 % of its best over the climb
  (the soaring states that follow the firing); censored when never;
- **mean climb**: the height gained over that climb divided by its length.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from skysurf.runfolder import RunFolder

USABLE_MPS = 0.5
MIN_ENCOUNTER_S = 5.0
DETECT_WITHIN_S = 10.0
LOOKBACK_S = 5.0  # the rising edge before an encounter; the window round a false alarm
CIRCLE_S = 15.0
CENTRED_FRAC = 0.8
SOARING = ("first_turn", "exploit", "chase_lift")

__all__ = ["DetectionCounts", "detection_counts", "encounters", "firings"]


@dataclass
class DetectionCounts:
    """The tallies of one run (or of several, summed)."""

    encounters: int = 0
    detected: int = 0
    false_alarms: int = 0
    firings: int = 0
    glide_h: float = 0.0
    centring_s: list[float] | None = None  # of detected encounters that were centred
    uncentred: int = 0  # detected encounters never centred
    climbs_mps: list[float] | None = None

    def __post_init__(self) -> None:
        self.centring_s = list(self.centring_s or [])
        self.climbs_mps = list(self.climbs_mps or [])

    def __add__(self, other: DetectionCounts) -> DetectionCounts:
        return DetectionCounts(
            self.encounters + other.encounters,
            self.detected + other.detected,
            self.false_alarms + other.false_alarms,
            self.firings + other.firings,
            self.glide_h + other.glide_h,
            self.centring_s + other.centring_s,
            self.uncentred + other.uncentred,
            self.climbs_mps + other.climbs_mps,
        )


def encounters(tel: pd.DataFrame, dt_s: float) -> list[tuple[float, float]]:
    """(start, end) of one glider's usable-lift encounters (telemetry of that glider)."""
    ok = (
        (tel.lift_true_mps.to_numpy() >= USABLE_MPS)
        & (tel.throttle.to_numpy() == 0.0)
        & (tel.state.to_numpy() != "mission_ended")
        & tel.airborne.to_numpy()
    )
    t = tel.t_s.to_numpy()
    state = tel.state.to_numpy()
    out, k, n = [], 0, len(t)
    while k < n:
        if not ok[k]:
            k += 1
            continue
        j = k
        while j + 1 < n and ok[j + 1]:
            j += 1
        before = max(0, k - round(LOOKBACK_S / dt_s))
        if (j - k + 1) * dt_s >= MIN_ENCOUNTER_S - 1e-9 and state[before] not in SOARING:
            out.append((float(t[k]), float(t[j])))
        k = j + 1
    return out


def firings(events: pd.DataFrame, glider_id: int) -> np.ndarray:
    """Times at which one glider's detector made it start a first turn."""
    ev = events[(events.kind == "state") & (events.glider_id == glider_id)]
    fired = ev[(ev.to_state == "first_turn") & ev.reason.str.startswith("lift met")]
    return fired.t_s.to_numpy(dtype=float)


def _climb(tel: pd.DataFrame, t_fire: float, dt_s: float) -> tuple[float | None, float | None]:
    """(centring time or None, mean climb or None) of the climb that began at t_fire."""
    after = tel[tel.t_s >= t_fire]
    soaring = after.state.isin(SOARING).to_numpy()
    if not len(after) or not soaring[0]:
        return None, None
    end = int(np.argmin(soaring)) if not soaring.all() else len(after)
    climb = after.iloc[:end]
    if len(climb) < 2:
        return None, None
    span = float(climb.t_s.iloc[-1] - climb.t_s.iloc[0])
    rate = float(climb.alt_m.iloc[-1] - climb.alt_m.iloc[0]) / span
    window = max(1, round(CIRCLE_S / dt_s))
    mean = climb.lift_true_mps.rolling(window, min_periods=window).mean().to_numpy()
    if np.isnan(mean).all():
        return None, rate
    best = np.nanmax(mean)
    hit = np.flatnonzero(mean >= CENTRED_FRAC * best) if best > 0 else []
    if not len(hit):
        return None, rate
    return float(climb.t_s.iloc[hit[0]] - t_fire), rate


def detection_counts(run: RunFolder) -> DetectionCounts:
    """Encounters, detections, false alarms, centring times and climbs of one run."""
    tel, ev, dt = run.telemetry, run.events, run.telemetry_period_s
    total = DetectionCounts()
    for gid, g in tel.groupby("glider_id", sort=True):
        g = g.sort_values("t_s")
        fired = firings(ev, int(gid))
        c = DetectionCounts(firings=len(fired))
        gliding = (g.throttle == 0.0) & (g.state != "mission_ended") & g.airborne
        c.glide_h = float(gliding.sum()) * dt / 3600.0
        t, lift = g.t_s.to_numpy(), g.lift_true_mps.to_numpy()
        for tf in fired:
            look = (t >= tf - LOOKBACK_S) & (t <= tf + LOOKBACK_S)
            if look.any() and (lift[look] < USABLE_MPS).all():
                c.false_alarms += 1
        for start, _ in encounters(g, dt):
            c.encounters += 1
            lo, hi = start - LOOKBACK_S - 1e-9, start + DETECT_WITHIN_S + 1e-9
            hit = fired[(fired >= lo) & (fired <= hi)]
            if not len(hit):
                continue
            c.detected += 1
            centring, rate = _climb(g, float(hit[0]), dt)
            if centring is None:
                c.uncentred += 1
            else:
                c.centring_s.append(centring)
            if rate is not None:
                c.climbs_mps.append(rate)
        total = total + c
    return total


def core_centring_s(run: RunFolder, core_xy: tuple[float, float], within_m: float = 20.0):
    """For a run round one fixed thermal core: per glider, the first detected encounter's time
    from firing until the glider's one-circle (15 s) mean position is within ``within_m`` of
    the core (None: never, or no detected encounter), and that climb's mean rate."""
    tel, ev, dt = run.telemetry, run.events, run.telemetry_period_s
    out = []
    for gid, g in tel.groupby("glider_id", sort=True):
        g = g.sort_values("t_s")
        fired = firings(ev, int(gid))
        hit = None
        for start, _ in encounters(g, dt):
            near = fired[(fired >= start - LOOKBACK_S) & (fired <= start + DETECT_WITHIN_S)]
            if len(near):
                hit = float(near[0])
                break
        if hit is None:
            out.append((None, None))
            continue
        after = g[g.t_s >= hit]
        soaring = after.state.isin(SOARING).to_numpy()
        end = int(np.argmin(soaring)) if not soaring.all() else len(after)
        climb = after.iloc[:end]
        window = max(1, round(CIRCLE_S / dt))
        mx = climb.x_m.rolling(window, min_periods=window).mean().to_numpy()
        my = climb.y_m.rolling(window, min_periods=window).mean().to_numpy()
        ok = np.flatnonzero(np.hypot(mx - core_xy[0], my - core_xy[1]) <= within_m)
        _, rate = _climb(g, hit, dt)
        out.append((float(climb.t_s.iloc[ok[0]] - hit) if len(ok) else None, rate))
    return out
