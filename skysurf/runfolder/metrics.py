"""Mission metrics: the paper's objective functions F1, F2, F3 and target counts.

Pure functions of a run's data (pandas DataFrames); they never touch a live simulation. The
paper's sums over t = 1..T_s run over the decision ticks of the run, every ``dt_s`` seconds
(the decision period, 1 s in the paper and by default): one row of a table stands for one tick,
and every per-second quantity is weighted by ``dt_s`` so that a figure does not depend on the
decision rate (at 1 Hz the weight is 1 and the sums are the paper's).

Inputs (column names are the contract; extra columns are ignored):

- telemetry, one row per decision tick and glider: ``glider_id``, ``t_s`` (s), ``x_m``,
  ``y_m``, ``alt_m`` (m; the paper's z, height above the flat ground at 0 m),
  ``battery_remaining_frac`` (0..1), ``battery_used_wh`` (Wh drawn since the start,
  cumulative), ``airborne`` (bool), ``mass_kg`` (kg).
- detections: ``t_s``, ``glider_id``, ``target_id``; one row per decision tick a target is
  inside a glider's camera footprint (d_tij = 1).
- targets: ``id``, ``birth_s``, ``life_s``; a target is alive on [birth_s, birth_s + life_s).

Times are rounded to ticks (a value more than 1 ms off a multiple of ``dt_s`` is an error); a
column missing from a frame is an error naming it.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from skysurf.runfolder.rows import DetectionRow, TelemetryRow, WorldRow, columns
from skysurf.units import G_MPS2, J_PER_WH

__all__ = [
    "DETECTION_COLUMNS",
    "TARGET_COLUMNS",
    "TELEMETRY_COLUMNS",
    "decidedly_observed",
    "f1_detection",
    "f2_flight_time",
    "f3_energy",
    "monitoring_time_s",
    "targets_seen_by_several",
    "unique_targets_detected",
    "unique_targets_per_glider",
]

_NEEDED_TELEMETRY = {
    "glider_id",
    "t_s",
    "x_m",
    "y_m",
    "alt_m",
    "battery_remaining_frac",
    "battery_used_wh",
    "airborne",
    "mass_kg",
}
TELEMETRY_COLUMNS = tuple(c for c in columns(TelemetryRow) if c in _NEEDED_TELEMETRY)
"""The telemetry columns F2 and F3 read (a subset of the run folder's)."""
DETECTION_COLUMNS = columns(DetectionRow)
TARGET_COLUMNS = tuple(c for c in columns(WorldRow) if c in {"id", "birth_s", "life_s"})
"""The world columns F1 reads of the targets."""

_SECOND_SLACK_S = 1e-3


# --------------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------------


def _require(frame: pd.DataFrame, columns: tuple[str, ...], name: str) -> None:
    missing = [c for c in columns if c not in frame.columns]
    if missing:
        raise ValueError(f"{name}: missing column(s) {', '.join(missing)}")


def _ticks(t_s: pd.Series, dt_s: float, name: str) -> NDArray[np.int64]:
    """The tick index of each time (t_s / dt_s, whole), or a ValueError off the tick grid."""
    t = np.asarray(t_s, dtype=float)
    k = np.rint(t / dt_s)
    if t.size and not np.all(np.abs(t - k * dt_s) <= _SECOND_SLACK_S):
        raise ValueError(f"{name}: t_s must be on the decision ticks (every {dt_s:g} s)")
    return k.astype(np.int64)


def _check_positive(name: str, value: float) -> float:
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return float(value)


def _last_tick(duration_s: float | None, dt_s: float) -> int | None:
    if duration_s is None:
        return None
    return math.floor((_check_positive("duration_s", duration_s) + _SECOND_SLACK_S) / dt_s)


def _detection_ticks(detections: pd.DataFrame, dt_s: float) -> pd.DataFrame:
    """Detections as integer (sec, glider_id, target_id), ``sec`` the tick index, duplicates
    dropped."""
    _require(detections, DETECTION_COLUMNS, "detections")
    return pd.DataFrame(
        {
            "sec": _ticks(detections["t_s"], dt_s, "detections"),
            "glider_id": detections["glider_id"].to_numpy(),
            "target_id": detections["target_id"].to_numpy(),
        }
    ).drop_duplicates(ignore_index=True)


def _telemetry_steps(
    telemetry: pd.DataFrame, duration_s: float | None, dt_s: float
) -> pd.DataFrame:
    """Telemetry sorted by (glider, tick) with ``sec`` the tick index; rejects two rows of a
    glider at the same tick."""
    _require(telemetry, TELEMETRY_COLUMNS, "telemetry")
    if len(telemetry) == 0:
        raise ValueError("telemetry: no rows")
    tel = telemetry.assign(sec=_ticks(telemetry["t_s"], dt_s, "telemetry"))
    if tel.duplicated(["glider_id", "sec"]).any():
        raise ValueError("telemetry: more than one row for a glider at the same tick")
    tel = tel.sort_values(["glider_id", "sec"], kind="stable", ignore_index=True)
    last = _last_tick(duration_s, dt_s)
    if last is not None:
        tel = tel[tel["sec"] <= last]
    return tel


def _per_glider_mean(values: pd.Series, glider_id: pd.Series, all_gliders: pd.Index) -> float:
    """Sum per glider, then mean over every glider of ``all_gliders`` (N_u)."""
    per_glider = values.groupby(glider_id.to_numpy()).sum().reindex(all_gliders, fill_value=0)
    return float(per_glider.mean())


# --------------------------------------------------------------------------------------------
# target counts
# --------------------------------------------------------------------------------------------


def monitoring_time_s(detections: pd.DataFrame, dt_s: float = 1.0) -> pd.Series:
    """Accumulated monitoring time t_m (s) of each detected target: the number of distinct
    decision ticks in which it was inside at least one glider's footprint (two gliders seeing
    it at the same tick count that tick once), times ``dt_s``. Indexed by ``target_id``,
    ascending; whole seconds (int) at the default 1-s tick."""
    dt = _check_positive("dt_s", dt_s)
    det = _detection_ticks(detections, dt)
    out = det.drop_duplicates(["target_id", "sec"]).groupby("target_id")["sec"].size()
    out = out.rename("monitoring_s").astype(np.int64)
    return out if dt == 1.0 else (out * dt).astype(float)


def unique_targets_detected(detections: pd.DataFrame) -> int:
    """Number of distinct targets (count) that were inside any glider's footprint at least
    once."""
    _require(detections, DETECTION_COLUMNS, "detections")
    return int(detections["target_id"].nunique())


def unique_targets_per_glider(detections: pd.DataFrame) -> pd.Series:
    """Number of distinct targets (count) each glider had inside its footprint at least once,
    indexed by ``glider_id`` (only gliders with a detection appear)."""
    _require(detections, DETECTION_COLUMNS, "detections")
    out = detections.groupby("glider_id")["target_id"].nunique()
    return out.rename("targets_detected_unique").astype(np.int64)


def targets_seen_by_several(detections: pd.DataFrame, min_gliders: int = 2) -> NDArray[np.int64]:
    """Ids (ascending) of the targets seen by at least ``min_gliders`` distinct gliders, at any
    times (not necessarily together)."""
    _require(detections, DETECTION_COLUMNS, "detections")
    if isinstance(min_gliders, bool) or not isinstance(min_gliders, int) or min_gliders < 1:
        raise ValueError(f"min_gliders must be an integer >= 1, got {min_gliders!r}")
    n = detections.groupby("target_id")["glider_id"].nunique()
    return np.sort(n.index[n >= min_gliders].to_numpy(dtype=np.int64))


def decidedly_observed(
    detections: pd.DataFrame, tau_t_s: float, dt_s: float = 1.0
) -> NDArray[np.int64]:
    """Ids (ascending) of the targets decidedly observed: accumulated monitoring time
    (``monitoring_time_s``, s) of at least ``tau_t_s`` (s)."""
    tau = _check_positive("tau_t_s", tau_t_s)
    t_m = monitoring_time_s(detections, dt_s)
    return np.sort(t_m.index[t_m >= tau].to_numpy(dtype=np.int64))


# --------------------------------------------------------------------------------------------
# F1: detection
# --------------------------------------------------------------------------------------------


def f1_detection(
    detections: pd.DataFrame,
    targets: pd.DataFrame,
    tau_t_s: float,
    duration_s: float,
    *,
    dt_s: float = 1.0,
) -> float:
    """Eq. F1 as printed:

        F1 = sum_{t=1}^{T_s} 1 / (tau_t N_t(t)) sum_{i=1}^{N_t(t)} sum_{j=1}^{N_u}
             p_tij d_tij max(t_m_i, tau_t)

    How it is read:

    - t runs over the whole seconds 1..T_s, T_s = floor(``duration_s``); detection rows
      outside that range are ignored. N_t(t) is the number of targets alive at t
      (birth_s <= t < birth_s + life_s) from ``targets``; a second with N_t(t) = 0 adds 0.
    - i runs over the targets alive at t, j over the gliders; d_tij = 1 when a detection row
      (t, j, i) exists (duplicate rows count once; rows of a target not alive at t are
      outside the sum and ignored; an id not in ``targets`` is an error).
    - t_m_i(t) is the accumulated monitoring time of target i *before* second t: the number
      of earlier seconds (within 1..T_s, target alive) in which it was inside at least one
      footprint (``monitoring_time_s``, counted up to t - 1). L_t, the list of previously
      detected targets, holds the targets with t_m_i(t) > 0.
    - p_tij = 1 if i is not in L_t (t_m = 0) or is in it with t_m_i(t) < tau_t, i.e.
      p_tij = [t_m_i(t) < tau_t]: the target is not yet decidedly observed. It does not
      depend on j, so two gliders seeing an undecided target in the same second both count.
    - max(t_m_i, tau_t) is evaluated literally; wherever p_tij = 1 it equals tau_t (since then
      t_m < tau_t), so it cancels the 1/tau_t and each term is p d / N_t(t). A target seen by
      one glider at a time thus contributes at most ceil(tau_t) seconds, each worth 1/N_t(t).

    Unit: dimensionless (a sum over 1 s steps of fractions of the live targets; numerically,
    target-seconds of useful observation per live target). ``tau_t_s`` and ``duration_s``
    in seconds. With a decision period ``dt_s`` other than 1 s, t runs over the ticks
    dt, 2 dt, ..., T_s, t_m counts ticks times ``dt_s`` and each term is weighted by ``dt_s``.
    """
    tau = _check_positive("tau_t_s", tau_t_s)
    dt = _check_positive("dt_s", dt_s)
    last = _last_tick(duration_s, dt)
    _require(targets, TARGET_COLUMNS, "targets")
    det = _detection_ticks(detections, dt)
    det = det[(det["sec"] >= 1) & (det["sec"] <= last)]

    tg_ids = pd.Index(targets["id"].to_numpy())
    if not tg_ids.is_unique:
        raise ValueError("targets: ids must be unique")
    birth = targets["birth_s"].to_numpy(dtype=float)
    death = birth + targets["life_s"].to_numpy(dtype=float)
    where = tg_ids.get_indexer(det["target_id"].to_numpy())
    if np.any(where < 0):
        unknown = sorted(set(det["target_id"].to_numpy()[where < 0].tolist()))
        raise ValueError(f"detections: target ids not in targets: {unknown[:10]}")
    sec = det["sec"].to_numpy() * dt if dt != 1.0 else det["sec"].to_numpy()
    alive = (birth[where] <= sec) & (sec < death[where])
    det = det[alive]
    if det.empty:
        return 0.0

    # t_m before each second: rank of the second among the target's union seconds.
    union = det[["target_id", "sec"]].drop_duplicates().sort_values(["target_id", "sec"])
    union = union.assign(t_m=union.groupby("target_id").cumcount().to_numpy(dtype=float) * dt)
    rows = det.merge(union, on=["target_id", "sec"], how="left", validate="many_to_one")
    t_m = rows["t_m"].to_numpy()
    p = t_m < tau
    sec = rows["sec"].to_numpy() * dt if dt != 1.0 else rows["sec"].to_numpy()
    births = np.sort(birth)
    deaths = np.sort(death)
    n_alive = np.searchsorted(births, sec, side="right") - np.searchsorted(
        deaths, sec, side="right"
    )
    terms = p * np.maximum(t_m, tau) / (tau * n_alive) * dt
    return float(terms.sum())


# --------------------------------------------------------------------------------------------
# F2: flight time
# --------------------------------------------------------------------------------------------


def f2_flight_time(
    telemetry: pd.DataFrame,
    reserve_frac: float,
    *,
    duration_s: float | None = None,
    dt_s: float = 1.0,
) -> float:
    """Eq. F2, F2 = (1/N_u) sum_i sum_{t=1}^{T_s} k_ti / 3600, with skysurf's reading of k_ti:
    1 in a second in which glider i is airborne with its *remaining* battery fraction at
    least ``reserve_frac`` (B_d, 0..1), else 0 (the printed k_ti tests the consumed fraction,
    which contradicts the text).

    Seconds t >= 1 (the row at t = 0 is the initial state, not a step), up to
    ``duration_s`` if given. N_u is the number of gliders in ``telemetry``. Unit: hours
    (mean flight time per glider above the reserve). Duplicate (glider, tick) rows are an
    error. With a decision period ``dt_s``, each tick counts ``dt_s`` seconds.
    """
    if not (math.isfinite(reserve_frac) and 0.0 <= reserve_frac <= 1.0):
        raise ValueError(f"reserve_frac must be in [0, 1], got {reserve_frac!r}")
    dt = _check_positive("dt_s", dt_s)
    tel = _telemetry_steps(telemetry, duration_s, dt)
    gliders = pd.Index(pd.unique(telemetry["glider_id"]))
    tel = tel[tel["sec"] >= 1]
    k = tel["airborne"].astype(bool) & (tel["battery_remaining_frac"] >= reserve_frac)
    return _per_glider_mean(k.astype(float) / 3600.0 * dt, tel["glider_id"], gliders)


# --------------------------------------------------------------------------------------------
# F3: energy
# --------------------------------------------------------------------------------------------


def f3_energy(
    telemetry: pd.DataFrame,
    lambda_penalty: float,
    *,
    duration_s: float | None = None,
    dt_s: float = 1.0,
) -> float:
    """Eq. F3 as printed:

        F3 = (1/N_u) sum_i sum_{t=1}^{T_s} c_ti ((1 - q_ti) m g z_ti / 3600 - q_ti lambda b_ti)

    - c_ti = 1 if glider i's altitude rose since t - 1 (z_ti > z_(t-1)i), else 0.
    - q_ti = 1 if its battery went down since t - 1 (battery_used_wh rose), else 0.
    - b_ti = battery energy used in that second, battery_used_wh(t) - battery_used_wh(t-1)
      (Wh); m = mass_kg at t (kg), g = 9.80665 m/s^2, z = alt_m at t (m); m g z / 3600 is the
      potential energy in Wh (J / 3600).
    - "t - 1" is the glider's previous telemetry row (one second earlier at 1 Hz); the
      glider's first row has none and adds nothing. Terms at t >= 1 (the row at t = 0 serves
      only as the predecessor of t = 1), up to ``duration_s`` if given.

    So F3 rewards every second of unpowered climb with the potential energy then held and
    charges lambda (``lambda_penalty``, Wh per Wh, dimensionless) times the battery energy of
    every second of powered climb. N_u is the number of gliders in ``telemetry``. Unit: Wh
    (per glider, mean over gliders).

    With a decision period ``dt_s``, "t - 1" is the previous tick; the potential-energy reward
    is per second of unpowered climb, so weighted by ``dt_s``; the battery term is the energy
    drawn since the previous tick, which needs no weight.
    """
    if not math.isfinite(lambda_penalty):
        raise ValueError(f"lambda_penalty must be finite, got {lambda_penalty!r}")
    dt = _check_positive("dt_s", dt_s)
    tel = _telemetry_steps(telemetry, duration_s, dt)
    gliders = pd.Index(pd.unique(telemetry["glider_id"]))
    by = tel.groupby("glider_id", sort=False)
    d_alt = by["alt_m"].diff()
    b_wh = by["battery_used_wh"].diff()
    has_prev = d_alt.notna() & (tel["sec"] >= 1)
    c = (d_alt > 0.0) & has_prev
    q = (b_wh > 0.0) & has_prev
    pe_wh = tel["mass_kg"] * G_MPS2 * tel["alt_m"] / J_PER_WH * dt
    term = np.where(c, np.where(q, -lambda_penalty * b_wh.fillna(0.0), pe_wh), 0.0)
    return _per_glider_mean(pd.Series(term, index=tel.index), tel["glider_id"], gliders)
