"""The learning curve: altitude gained in thermals per glider-hour airborne, hour by hour.

With thermals that recur at ground sources, a glider fleet that remembers where lift was
should climb more per hour as the mission goes on. From the telemetry table alone (one row
per glider and telemetry period):

- a glider-hour airborne is 3600 s of rows with ``airborne`` true, counted in the hour
  ``floor(t / 3600)`` the row falls in; a glider is aloft in an hour if it has such a row;
- the altitude gained in thermals is the sum, over consecutive rows of one glider whose first
  row is in a soaring state (first_turn, exploit, chase_lift) with the motor off
  (``throttle == 0``), of the altitude change to the next row: net, so an evaluation orbit
  that loses height counts against it;
- the curve is, per hour, that gain over the glider-hours airborne in the hour.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from skysurf.analysis.figure_kit import new_figure
from skysurf.interfaces.states import SOARING

__all__ = [
    "COLUMNS",
    "campaign_curves",
    "campaign_learning",
    "hourly_climb",
    "learning_figure",
    "learning_table_rows",
    "pooled_curve",
]

COLUMNS = ("hour", "gliders_aloft", "glider_h", "thermal_gain_m", "gain_m_per_glider_h")
_SOARING = frozenset(s.value for s in SOARING)


def hourly_climb(telemetry: pd.DataFrame, period_s: float, duration_s: float) -> pd.DataFrame:
    """One row per mission hour (the last one may be partial): the columns of ``COLUMNS``."""
    n_hours = max(1, int(np.ceil(duration_s / 3600.0 - 1e-9)))
    gain = np.zeros(n_hours)
    rows_up = np.zeros(n_hours)
    aloft: list[set[int]] = [set() for _ in range(n_hours)]
    for gid, g in telemetry.groupby("glider_id", sort=True):
        g = g.sort_values("t_s", kind="stable")
        t = g["t_s"].to_numpy(dtype=float)
        hour = np.minimum((t // 3600.0).astype(int), n_hours - 1)
        up = g["airborne"].to_numpy(dtype=bool)
        np.add.at(rows_up, hour[up], 1.0)
        for h in np.unique(hour[up]):
            aloft[int(h)].add(int(gid))
        alt = g["alt_m"].to_numpy(dtype=float)
        soaring = g["state"].isin(_SOARING).to_numpy() & (g["throttle"].to_numpy() == 0.0)
        step = np.diff(alt)
        take = soaring[:-1] & up[:-1] & up[1:]
        np.add.at(gain, hour[:-1][take], step[take])
    glider_h = rows_up * period_s / 3600.0
    with np.errstate(invalid="ignore", divide="ignore"):
        rate = np.where(glider_h > 0.0, gain / glider_h, np.nan)
    return pd.DataFrame(
        {
            "hour": np.arange(1, n_hours + 1),
            "gliders_aloft": [len(a) for a in aloft],
            "glider_h": glider_h,
            "thermal_gain_m": gain,
            "gain_m_per_glider_h": rate,
        }
    )


def learning_table_rows(curve: pd.DataFrame) -> tuple[tuple[str, ...], ...]:
    """The curve as table rows (hour, aloft, glider-h, gain, gain per glider-h)."""
    return tuple(
        (
            str(int(r.hour)),
            str(int(r.gliders_aloft)),
            f"{r.glider_h:.2f}",
            f"{r.thermal_gain_m:.0f}",
            "-" if np.isnan(r.gain_m_per_glider_h) else f"{r.gain_m_per_glider_h:.0f}",
        )
        for r in curve.itertuples(index=False)
    )


def learning_figure(curves: Mapping[str, pd.DataFrame], title: str) -> Figure:
    """Gain per glider-hour (top) and gliders aloft (bottom) per hour, one line per curve
    (a strategy, or one run); a curve with a ``gain_lo``/``gain_hi`` pair draws its spread."""
    fig = new_figure((7.2, 5.6))
    top, bottom = fig.subplots(2, 1, sharex=True, height_ratios=(2, 1))
    for name, c in curves.items():
        (line,) = top.plot(
            c["hour"], c["gain_m_per_glider_h"], "o-", label=name, gid=f"learning-{name}"
        )
        if {"gain_lo", "gain_hi"} <= set(c.columns):
            top.fill_between(
                c["hour"], c["gain_lo"], c["gain_hi"], color=line.get_color(), alpha=0.15, lw=0
            )
        bottom.plot(c["hour"], c["gliders_aloft"], "o-", color=line.get_color())
    top.set_ylabel("thermal gain (m per glider-hour)")
    top.axhline(0.0, color="k", lw=0.6)
    top.legend(fontsize=7)
    top.set_title(title, fontsize=9)
    bottom.set_ylabel("gliders aloft")
    bottom.set_xlabel("mission hour")
    bottom.set_ylim(bottom=0)
    return fig


def pooled_curve(curves: list[pd.DataFrame]) -> pd.DataFrame:
    """Several runs' curves (seeds) as one: gain over glider-hours pooled per hour, the
    seeds' lowest and highest rate as ``gain_lo``/``gain_hi``, gliders aloft averaged."""
    n = max(len(c) for c in curves)
    cols = {k: np.full((len(curves), n), np.nan) for k in COLUMNS[1:]}
    for i, c in enumerate(curves):
        for k in cols:
            cols[k][i, : len(c)] = c[k].to_numpy(dtype=float)
    gain = np.nansum(cols["thermal_gain_m"], axis=0)
    hours = np.nansum(cols["glider_h"], axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        rate = np.where(hours > 0.0, gain / hours, np.nan)
    per_run = cols["gain_m_per_glider_h"]
    some = ~np.all(np.isnan(per_run), axis=0)
    lo = np.full(n, np.nan)
    hi = np.full(n, np.nan)
    lo[some] = np.nanmin(per_run[:, some], axis=0)
    hi[some] = np.nanmax(per_run[:, some], axis=0)
    return pd.DataFrame(
        {
            "hour": np.arange(1, n + 1),
            "gliders_aloft": np.nanmean(cols["gliders_aloft"], axis=0),
            "glider_h": hours,
            "thermal_gain_m": gain,
            "gain_m_per_glider_h": rate,
            "gain_lo": lo,
            "gain_hi": hi,
        }
    )


def campaign_curves(data) -> dict[str, pd.DataFrame]:
    """Each strategy's learning curve (:mod:`skysurf.analysis.learning`) pooled over its
    seeds, from the usable runs' telemetry; keyed ``strategy`` or, with several fleet sizes,
    ``strategy (n)``."""
    from skysurf.errors import InputError
    from skysurf.runfolder import RunFolder

    ok = data.usable_runs
    if ok.empty:
        return {}
    several = ok["n_gliders"].nunique() > 1
    out = {}
    for (strategy, n), group in ok.groupby(["strategy", "n_gliders"], sort=False):
        curves = []
        for run_id in group["run_id"]:
            try:
                run = RunFolder.open(data.folder / "runs" / str(run_id))
                tel = run.telemetry
            except InputError:  # a run folder without its telemetry: no curve from it
                continue
            curves.append(hourly_climb(tel, run.telemetry_period_s, run.duration_s))
        if curves:
            out[f"{strategy} ({n})" if several else str(strategy)] = pooled_curve(curves)
    order = {name: k for k, name in enumerate(data.strategies)}
    return dict(sorted(out.items(), key=lambda kv: order.get(kv[0].split(" (")[0], 99)))


def campaign_learning(data, out: Path) -> list:
    """The learning-curve figure and table of a campaign (a ``CampaignData``; none without
    usable runs)."""
    from skysurf.analysis.page import FigureRef, Table, save_figure

    curves = campaign_curves(data)
    if not curves:
        return []
    fig = learning_figure(curves, f"Learning curve — {data.folder.name}")
    path = save_figure(fig, out / "learning.png")
    fig.clear()
    n_hours = max(len(c) for c in curves.values())
    header = ("strategy", *(f"h{h}" for h in range(1, n_hours + 1)))
    rows = []
    for name, c in curves.items():
        cells = [
            "-"
            if np.isnan(r.gain_m_per_glider_h)
            else f"{r.gain_m_per_glider_h:.0f} ({r.gliders_aloft:.1f})"
            for r in c.itertuples(index=False)
        ]
        rows.append((name, *cells, *[""] * (n_hours - len(cells))))
    return [
        FigureRef(
            "Learning curve",
            os.path.relpath(path, out).replace(os.sep, "/"),
            "Altitude gained in thermals per glider-hour airborne, hour by hour, pooled over the"
            " seeds (band: the seeds' lowest and highest), and the gliders aloft (mean).",
        ),
        Table(
            "Learning curve: m gained in thermals per glider-hour (gliders aloft)",
            header,
            tuple(rows),
        ),
    ]
