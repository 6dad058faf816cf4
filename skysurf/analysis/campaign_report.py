"""The report of a campaign folder: box plots of each metric against fleet size per strategy,
the paper's tables, and one page (Markdown and HTML) tying them together.

A pure function of the folder that :mod:`skysurf.experiments.campaign` writes (campaign.json,
runs.parquet, gliders.parquet, runs/<run_id>/summary.json); it never flies anything.
``write_campaign_report(campaign_dir)`` refreshes ``tables/`` with
:func:`skysurf.experiments.tables.write_tables` and writes into ``campaign_dir/report/``:

- one PNG per entry of :data:`CAMPAIGN_FIGURES` (``box_targets.png``, ...): one panel per
  metric, fleet sizes along x, one box per strategy in each fleet group. Fleet-level metrics
  (one value per run) are boxed over seeds; per-glider metrics over gliders and seeds, as the
  paper's tables pool its glider-missions. The oracle (the upper bound: the only strategy
  handed the live thermals) stands beside the others, grey and hatched;
- ``report.md`` and ``report.html``: the campaign's spec, a summary table, every figure, then
  the paper's tables (the sections of :mod:`skysurf.experiments.tables`).

Failed runs (status "error") are left out of every box and table and listed on the page.
The constraints (network connected, footprints overlapping, minimum separation) are nested
in each run's summary.json, not in runs.parquet: they are read from the run folders when the
aggregate lacks them. Box artists carry gids (``box-<metric>-<strategy>-<n>``,
``median-...``, ``points-...``) so tests find the plotted data without relying on draw order.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import Enum
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.patches import Patch
from matplotlib.ticker import MaxNLocator

from skysurf.analysis.page import (
    REPORT_DIR,
    Block,
    FigureRef,
    Page,
    Paragraph,
    Table,
    render_html,
    render_markdown,
    save_figure,
)
from skysurf.analysis.plots import new_figure, no_data
from skysurf.atomic import write_atomic
from skysurf.errors import InputError
from skysurf.experiments.tables import (
    TABLES,
    campaign_tables,
    load_campaign,
    strategy_order,
    summary_frame,
    write_tables,
)
from skysurf.runfolder import RunFolder

__all__ = [
    "CAMPAIGN_FIGURES",
    "METRICS",
    "ORACLE",
    "CampaignData",
    "CampaignFigure",
    "Level",
    "MetricSpec",
    "box_figure",
    "campaign_page",
    "display_name",
    "is_campaign_dir",
    "load_campaign_data",
    "strategy_colour",
    "write_campaign_report",
]

ORACLE = "oracle"
CONSTRAINT_KEYS = ("network_connected_frac", "fov_overlap_frac", "min_separation_m")
"""Constraint figures of summary.json["constraints"] that the report plots."""

_OTHER_COLOURS = ("#8c564b", "#e377c2", "#bcbd22", "#7f7f7f")
_GROUP_WIDTH = 0.8  # share of a fleet group's unit width filled by its boxes


def strategy_colour(name: str, others: Sequence[str] = ()) -> str:
    """The box colour of a strategy: its registered colour (one per strategy, the same in
    every figure); names no longer registered cycle a spare palette."""
    from skysurf.cooperation.strategies import STRATEGIES

    if name in STRATEGIES:
        return STRATEGIES[name].colour
    extra = [s for s in others if s not in STRATEGIES]
    k = extra.index(name) if name in extra else 0
    return _OTHER_COLOURS[k % len(_OTHER_COLOURS)]


def display_name(strategy: str) -> str:
    """The strategy as labelled on figures and tables (the oracle marked as the bound)."""
    return "oracle (upper bound)" if strategy == ORACLE else strategy


# --------------------------------------------------------------------------------------------
# Metrics and figures
# --------------------------------------------------------------------------------------------


class Level(Enum):
    """Where a metric's values come from: one per run, or one per glider of a run."""

    RUN = "run"
    GLIDER = "glider"


@dataclass(frozen=True)
class MetricSpec:
    """One boxed quantity: its key, panel title, unit, level and how to read it."""

    key: str
    title: str
    unit: str
    level: Level
    value: Callable[[pd.DataFrame], pd.Series]
    lo_bound: float | None = 0.0  # the smallest value the quantity can take (axis floor)
    hi_bound: float | None = None  # the largest (100 for a percentage)
    integer: bool = False  # counts: integer ticks
    log_if_wide: bool = False  # log y axis when the values span more than 30x


def _col(name: str, scale: float = 1.0) -> Callable[[pd.DataFrame], pd.Series]:
    def read(df: pd.DataFrame) -> pd.Series:
        if name not in df:
            return pd.Series(math.nan, index=df.index, dtype=float)
        return scale * pd.to_numeric(df[name], errors="coerce").astype(float)

    return read


METRICS: dict[str, MetricSpec] = {
    m.key: m
    for m in (
        MetricSpec(
            "targets_detected_unique",
            "Unique targets detected by the fleet",
            "targets",
            Level.RUN,
            _col("targets_detected_unique"),
            integer=True,
        ),
        MetricSpec(
            "thermal_climb_min",
            "Thermal climb per glider",
            "min",
            Level.GLIDER,
            _col("thermal_climb_s", 1.0 / 60.0),
        ),
        MetricSpec(
            "thermal_gain_m",
            "Height gained in thermals per glider",
            "m",
            Level.GLIDER,
            _col("thermal_gain_m"),
        ),
        MetricSpec(
            "strong_climb_min",
            "Time at a 30 s mean climb >= w_c_min per glider",
            "min",
            Level.GLIDER,
            _col("strong_climb_s", 1.0 / 60.0),
        ),
        MetricSpec(
            "motor_min", "Motor on per glider", "min", Level.GLIDER, _col("engine_s", 1.0 / 60.0)
        ),
        MetricSpec(
            "updrafts_detected",
            "Updrafts detected by the fleet",
            "updrafts",
            Level.RUN,
            _col("updrafts_detected"),
            integer=True,
        ),
        MetricSpec(
            "updrafts_exploited",
            "Updrafts exploited by the fleet",
            "updrafts",
            Level.RUN,
            _col("updrafts_exploited"),
            integer=True,
        ),
        MetricSpec(
            "battery_remaining_pct",
            "Battery remaining per glider at the end",
            "% of capacity",
            Level.GLIDER,
            _col("battery_remaining_frac", 100.0),
            hi_bound=100.0,
        ),
        MetricSpec("F1", "F1, detection objective", "dimensionless", Level.RUN, _col("F1")),
        MetricSpec(
            "F2", "F2, flight time above the reserve per glider", "h", Level.RUN, _col("F2")
        ),
        MetricSpec(
            "F3", "F3, energy objective per glider", "Wh", Level.RUN, _col("F3"), lo_bound=None
        ),
        MetricSpec(
            "network_connected_pct",
            "Radio network connected",
            "% of the time",
            Level.RUN,
            _col("network_connected_frac", 100.0),
            hi_bound=100.0,
        ),
        MetricSpec(
            "fov_overlap_pct",
            "Camera footprints overlapping",
            "% of the time",
            Level.RUN,
            _col("fov_overlap_frac", 100.0),
            hi_bound=100.0,
        ),
        MetricSpec(
            "min_separation_m",
            "Minimum 3-D separation between gliders",
            "m",
            Level.RUN,
            _col("min_separation_m"),
            log_if_wide=True,
        ),
    )
}


@dataclass(frozen=True)
class CampaignFigure:
    """A figure of the campaign report: its file stem, title, panels and caption."""

    stem: str
    title: str
    metrics: tuple[str, ...]
    caption: str


_BOX_NOTE = (
    " Boxes: quartiles, whiskers to the extremes, black line the median, dots the values;"
    " the hatched grey box is the oracle, the upper bound."
)

CAMPAIGN_FIGURES: tuple[CampaignFigure, ...] = (
    CampaignFigure(
        "box_targets",
        "Targets detected",
        ("targets_detected_unique",),
        "Unique targets detected by the whole fleet, one value per run (over seeds)." + _BOX_NOTE,
    ),
    CampaignFigure(
        "box_flight_time",
        "Thermal climb and motor time",
        ("thermal_climb_min", "motor_min"),
        "Minutes of thermal climb and of motor run per glider, one value per glider-mission"
        " (over gliders and seeds)." + _BOX_NOTE,
    ),
    CampaignFigure(
        "box_honest_climb",
        "Height gained and strong climb",
        ("thermal_gain_m", "strong_climb_min"),
        "Height gained in thermals (net gain of each soaring episode) and minutes at a 30 s"
        " mean climb of at least w_c_min, per glider-mission (over gliders and seeds)." + _BOX_NOTE,
    ),
    CampaignFigure(
        "box_updrafts",
        "Updrafts detected and exploited",
        ("updrafts_detected", "updrafts_exploited"),
        "Distinct updrafts the fleet detected and exploited, one value per run (over seeds)."
        + _BOX_NOTE,
    ),
    CampaignFigure(
        "box_battery",
        "Battery remaining",
        ("battery_remaining_pct",),
        "Battery remaining per glider at the end of its mission, one value per glider-mission"
        " (over gliders and seeds); the reserve B_d is dashed, or noted when it lies far below"
        " the boxes." + _BOX_NOTE,
    ),
    CampaignFigure(
        "box_objectives",
        "Objectives F1, F2, F3",
        ("F1", "F2", "F3"),
        "The paper's objectives per run (over seeds): F1 detection, F2 flight time above the"
        " reserve (h per glider), F3 energy (Wh per glider)." + _BOX_NOTE,
    ),
    CampaignFigure(
        "box_constraints",
        "Constraints",
        ("network_connected_pct", "fov_overlap_pct", "min_separation_m"),
        "Measured constraints per run (over seeds): share of the decision ticks with the radio"
        " network connected and with camera footprints overlapping, and the smallest 3-D"
        " distance between two gliders over the mission." + _BOX_NOTE,
    ),
)


# --------------------------------------------------------------------------------------------
# Loading
# --------------------------------------------------------------------------------------------


def is_campaign_dir(path: str | Path) -> bool:
    """True for a folder the campaign runner wrote (campaign.json and runs.parquet)."""
    d = Path(path)
    return (d / "campaign.json").is_file() and (d / "runs.parquet").is_file()


@dataclass(frozen=True, eq=False)
class CampaignData:
    """A campaign folder in memory: its spec, all runs (failed ones too) and glider rows."""

    folder: Path
    meta: dict
    runs: pd.DataFrame
    gliders: pd.DataFrame
    reserve_pct: float | None = None
    r_safe_m: float | None = None

    @property
    def usable_runs(self) -> pd.DataFrame:
        if self.runs.empty or "status" not in self.runs:
            return self.runs.iloc[0:0]
        return self.runs[self.runs["status"] != "error"]

    @property
    def failed_runs(self) -> pd.DataFrame:
        if self.runs.empty or "status" not in self.runs:
            return self.runs.iloc[0:0]
        return self.runs[self.runs["status"] == "error"]

    @property
    def strategies(self) -> list[str]:
        names = list(self.meta.get("strategies") or []) + list(self.runs.get("strategy", []))
        return strategy_order(names)

    @property
    def fleet(self) -> list[int]:
        sizes = list(self.meta.get("fleet") or []) + list(self.runs.get("n_gliders", []))
        return sorted({int(n) for n in sizes})

    def values(self, metric: MetricSpec) -> pd.DataFrame:
        """strategy, n_gliders, seed and value of ``metric`` over the usable runs (one row per
        run or per glider of a run, as its level says)."""
        ok = self.usable_runs
        if metric.level is Level.RUN:
            df = ok
        elif ok.empty or self.gliders.empty:
            df = self.gliders.iloc[0:0]
        else:
            df = self.gliders[self.gliders["run_id"].isin(ok["run_id"])]
        cols = ["strategy", "n_gliders", "seed"]
        out = df[cols].copy() if set(cols) <= set(df.columns) else pd.DataFrame(columns=cols)
        out["value"] = metric.value(df).to_numpy(dtype=float) if len(df) else []
        return out.reset_index(drop=True)


def _constraint_frame(folder: Path, runs: pd.DataFrame) -> pd.DataFrame:
    """runs with the constraint columns filled from each run's summary where the
    aggregate lacks them (runs.parquet keeps only a summary's scalars)."""
    out = runs.copy()
    for key in CONSTRAINT_KEYS:
        if key not in out:
            out[key] = math.nan
        out[key] = pd.to_numeric(out[key], errors="coerce").astype(float)
    if out.empty:
        return out
    need = out[list(CONSTRAINT_KEYS)].isna().any(axis=1)
    if "status" in out:
        need &= out["status"] != "error"
    for idx in out.index[need]:
        try:
            run = RunFolder.open(folder / "runs" / str(out.at[idx, "run_id"]))
        except InputError:  # not finished, or a summary without them: not recorded
            continue
        for key in CONSTRAINT_KEYS:
            v = getattr(run.summary.constraints, key)
            if math.isnan(out.at[idx, key]) and isinstance(v, int | float):
                out.at[idx, key] = float(v)
    return out


def _limits(folder: Path, runs: pd.DataFrame) -> tuple[float | None, float | None]:
    """The battery reserve B_d (%) and R_safe (m) of the campaign's resolved scenario (first
    run folder), drawn as limits on their panels."""
    from skysurf.config.loader import load_scenario

    for run_id in runs.get("run_id", []):
        path = folder / "runs" / str(run_id) / "scenario.toml"
        if path.is_file():
            try:
                soaring = load_scenario(path).soaring
            except (InputError, OSError, ValueError):
                return None, None
            return 100.0 * float(soaring.reserve_frac), float(soaring.r_safe_m)
    return None, None


def load_campaign_data(campaign_dir: str | Path) -> CampaignData:
    """Read a campaign folder (InputError if it is not one or its files are unreadable)."""
    d = Path(campaign_dir)
    if not is_campaign_dir(d):
        raise InputError(d, "not a campaign folder (no campaign.json and runs.parquet)")
    try:
        meta = json.loads((d / "campaign.json").read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise InputError(d / "campaign.json", f"unreadable: {exc}") from None
    try:
        runs, gliders = load_campaign(d)
    except (OSError, ValueError) as exc:
        raise InputError(d, f"unreadable campaign aggregate: {exc}") from None
    runs = _constraint_frame(d, runs)
    ok = runs[runs["status"] != "error"] if "status" in runs else runs
    return CampaignData(d, meta, runs, gliders, *_limits(d, ok))


# --------------------------------------------------------------------------------------------
# Box plots
# --------------------------------------------------------------------------------------------


def _positions(n_strategies: int) -> np.ndarray:
    """Offsets of the boxes inside a fleet group (group centre 0, unit width)."""
    w = _GROUP_WIDTH / max(n_strategies, 1)
    return (np.arange(n_strategies) - 0.5 * (n_strategies - 1)) * w


def _spread(k: int, half_width: float) -> np.ndarray:
    """Fixed horizontal offsets for k dots inside a box (no randomness: same picture twice)."""
    return np.zeros(1) if k <= 1 else np.linspace(-half_width, half_width, k)


def _box_style(strategy: str, strategies: Sequence[str]) -> dict:
    if strategy == ORACLE:
        return {"facecolor": strategy_colour(ORACLE), "edgecolor": "0.2", "hatch": "///"}
    return {"facecolor": strategy_colour(strategy, strategies), "edgecolor": "0.15"}


def _dot_colour(strategy: str, strategies: Sequence[str]) -> str:
    """Dots take the strategy's colour (a darker grey for the oracle), so a box that has
    collapsed to a line still says whose it is."""
    return "0.45" if strategy == ORACLE else strategy_colour(strategy, strategies)


def _y_range(metric: MetricSpec, lo: float, hi: float) -> tuple[bool, float, float]:
    """(log scale?, y_min, y_max) for values in [lo, hi]: a 7 % margin (a log axis when the
    values are positive and span more than 30x), kept within the quantity's bounds; a
    constant is centred in a small band."""
    if metric.log_if_wide and lo > 0.0 and hi / lo > 30.0:
        return True, lo / 1.5, hi * 1.5
    pad = 0.07 * (hi - lo) if hi > lo else (0.1 * abs(lo) if lo != 0.0 else 1.0)
    y0, y1 = lo - pad, hi + pad
    small = 0.02 * (y1 - y0)
    if metric.lo_bound is not None:
        y0 = max(y0, metric.lo_bound - small)
    if metric.hi_bound is not None:
        y1 = min(y1, metric.hi_bound + small)
    return False, y0, y1


def _draw_panel(ax, data: CampaignData, metric: MetricSpec, strategies, fleet) -> None:
    vals = data.values(metric)
    finite = vals[np.isfinite(vals["value"])]
    offsets = _positions(len(strategies))
    box_w = 0.85 * _GROUP_WIDTH / max(len(strategies), 1)
    ax.set_xlim(-0.5, len(fleet) - 0.5)
    for i in range(1, len(fleet)):
        ax.axvline(i - 0.5, color="0.85", lw=0.8, zorder=0)
    ax.set_xticks(range(len(fleet)), [str(n) for n in fleet])
    ax.set_ylabel(metric.unit if metric.unit != "dimensionless" else "(dimensionless)")
    level = "per run, over seeds" if metric.level is Level.RUN else "per glider-mission"
    title_kw = {"fontsize": 10, "loc": "left"}
    ax.set_title(f"{metric.title} ({level})", **title_kw)
    ax.grid(True, axis="y", alpha=0.3)
    if finite.empty:
        no_data(ax, f"{metric.title}: not recorded in this campaign's runs")
        ax.set_ylim(0.0, 1.0)
        return
    missing: list[float] = []
    for i, n in enumerate(fleet):
        for j, s in enumerate(strategies):
            x = i + offsets[j]
            cell = finite[(finite["strategy"] == s) & (finite["n_gliders"] == n)]
            if cell.empty:
                missing.append(x)
                continue
            y = cell.sort_values("seed", kind="stable")["value"].to_numpy(dtype=float)
            style = _box_style(s, strategies)
            parts = ax.boxplot(
                [y],
                positions=[x],
                widths=box_w,
                whis=(0, 100),
                patch_artist=True,
                showfliers=False,
                manage_ticks=False,
                medianprops={"color": "black", "lw": 1.6},
                whiskerprops={"color": "0.25", "lw": 1.0},
                capprops={"color": "0.25", "lw": 1.0},
                boxprops={"lw": 1.0, **style},
            )
            tag = f"{metric.key}-{s}-{n}"
            parts["boxes"][0].set_gid(f"box-{tag}")
            parts["medians"][0].set_gid(f"median-{tag}")
            ax.scatter(
                x + _spread(len(y), 0.3 * box_w),
                y,
                s=16,
                color=_dot_colour(s, strategies),
                edgecolors="black",
                linewidths=0.6,
                zorder=5,
                gid=f"points-{tag}",
            )
    v = finite["value"].to_numpy(dtype=float)
    log, lo, hi = _y_range(metric, float(v.min()), float(v.max()))
    if log:
        ax.set_yscale("log")
        ax.set_ylabel(f"{metric.unit} (log scale)")
    ax.set_ylim(lo, hi)
    if metric.integer and not log:
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    if v.min() == v.max():  # every value the same: say so in the title
        who = "run" if metric.level is Level.RUN else "glider-mission"
        ax.set_title(f"{ax.get_title(loc='left')}: {v.min():.4g} in every {who}", **title_kw)
    for x in missing:
        ax.text(
            x,
            0.04,
            "no run",
            transform=ax.get_xaxis_transform(),
            ha="center",
            va="bottom",
            fontsize=7,
            color="0.4",
            rotation=90,
        )


def _limit_line(ax, value: float, label: str) -> None:
    """A limit (the battery reserve B_d, R_safe) as a dashed line, or a note when it lies far
    below the data (stretching the axis to it would squash the boxes into a strip)."""
    lo, hi = ax.get_ylim()
    log = ax.get_yscale() == "log"
    near = value >= lo / 3.0 if log else value >= lo - 0.5 * (hi - lo)
    if near and (value > 0.0 or not log):
        ax.axhline(value, color="crimson", ls="--", lw=1.0)
        ax.set_ylim(min(lo, value / 1.1 if log else value - 0.03 * (hi - lo)), hi)
        ax.annotate(
            label,
            (0.0, value),
            xycoords=("axes fraction", "data"),
            xytext=(4, 3),
            textcoords="offset points",
            fontsize=8,
            color="crimson",
        )
    else:
        ax.text(
            0.01,
            0.03,
            f"{label} (below this axis)",
            transform=ax.transAxes,
            fontsize=8,
            color="crimson",
        )


def box_figure(data: CampaignData, spec: CampaignFigure) -> Figure:
    """One panel per metric of ``spec``: fleet sizes along x, one box per strategy."""
    strategies, fleet = data.strategies, data.fleet
    k = len(spec.metrics)
    width = min(16.0, max(9.0, 2.0 + 0.45 * len(strategies) * len(fleet)))
    fig = new_figure((width, 0.9 + 3.3 * k))
    axes = fig.subplots(k, 1, sharex=True, squeeze=False)[:, 0]
    for ax, key in zip(axes, spec.metrics, strict=True):
        ax.set_gid(f"panel-{key}")
        _draw_panel(ax, data, METRICS[key], strategies, fleet)
        if key == "battery_remaining_pct" and data.reserve_pct is not None:
            _limit_line(ax, data.reserve_pct, f"reserve B_d {data.reserve_pct:g} %")
        if key == "min_separation_m" and data.r_safe_m is not None:
            _limit_line(ax, data.r_safe_m, f"R_safe {data.r_safe_m:g} m")
    axes[-1].set_xlabel("fleet size (gliders)")
    handles = [
        Patch(label=display_name(s), lw=1.0, **_box_style(s, strategies)) for s in strategies
    ]
    fig.legend(handles=handles, loc="outside lower center", ncol=min(len(handles), 6), fontsize=9)
    name = data.meta.get("scenario_name") or data.folder.name
    fig.suptitle(f"{spec.title} — campaign {data.folder.name} (scenario {name})", fontsize=11)
    return fig


# --------------------------------------------------------------------------------------------
# The page
# --------------------------------------------------------------------------------------------


def _f(v, digits: int = 1) -> str:
    try:
        x = float(v)
    except (TypeError, ValueError):
        return "–"
    return "–" if math.isnan(x) else f"{x:.{digits}f}"


def _summary_table(data: CampaignData) -> Table:
    """One row per (strategy, fleet size): runs, F1-F3, targets, climb, motor, battery and
    the constraints (means over the usable runs; the separation is the smallest)."""
    frame = summary_frame(data.runs, data.gliders)
    ok = data.usable_runs
    cons = (
        ok.groupby(["strategy", "n_gliders"])
        .agg(conn=("network_connected_frac", "mean"), sep=("min_separation_m", "min"))
        .reset_index()
        if not ok.empty
        else pd.DataFrame(columns=["strategy", "n_gliders", "conn", "sep"])
    )
    frame = frame.merge(cons, on=["strategy", "n_gliders"], how="left")
    header = (
        "strategy",
        "gliders",
        "runs ok",
        "failed",
        "F1",
        "F2 (h)",
        "F3 (Wh)",
        "unique targets",
        "thermal climb (% of mission)",
        "motor (% of mission)",
        "battery left (%)",
        "network connected (% of time)",
        "min separation (m)",
    )
    rows = []
    for r in frame.to_dict("records"):
        rows.append(
            (
                display_name(str(r["strategy"])),
                str(int(r["n_gliders"])),
                str(int(r.get("ok", 0))),
                str(int(r.get("failed", 0))),
                _f(r.get("F1"), 2),
                _f(r.get("F2"), 2),
                _f(r.get("F3"), 1),
                _f(r.get("targets"), 1),
                _f(r.get("climb_%"), 1),
                _f(r.get("motor_%"), 1),
                _f(r.get("batt_left_%"), 1),
                _f(100.0 * r["conn"] if r.get("conn") is not None else None, 1),
                _f(r.get("sep"), 1),
            )
        )
    return Table("Summary: means over the finished runs of each cell", header, tuple(rows))


def _paper_tables(data: CampaignData) -> list[Table]:
    """The paper's tables (skysurf.experiments.tables) as page tables, one per figure:
    fleet sizes down, strategies across, the oracle marked as the bound."""
    from skysurf.experiments.tables import SECTIONS, TITLES

    out = []
    tables = campaign_tables(data.runs, data.gliders, data.folder)
    for name in TABLES:
        table = tables[name]
        if table.empty:
            out.append(Table(TITLES.get(name, name), ("note",), (("No finished runs.",),)))
            continue
        strategies = strategy_order(table["strategy"])
        fleet = sorted(int(n) for n in table["n_gliders"].unique())
        by_key = {
            (r["strategy"], int(r["n_gliders"])): pd.Series(r) for r in table.to_dict("records")
        }
        header = ("gliders", *(display_name(s) for s in strategies))
        for title, cell in SECTIONS[name]:
            rows = tuple(
                (str(n), *(cell(by_key[(s, n)]) if (s, n) in by_key else "–" for s in strategies))
                for n in fleet
            )
            out.append(Table(f"{TITLES.get(name, name)}: {title}", header, rows))
    return out


def _intro(data: CampaignData) -> list[Paragraph]:
    m = data.meta
    ok, failed = data.usable_runs, data.failed_runs
    dur_h = m.get("duration_h")
    if dur_h is None and "duration_s" in ok and len(ok):
        dur_h = float(ok["duration_s"].max()) / 3600.0
    seeds = m.get("seeds") or sorted({int(s) for s in data.runs.get("seed", [])})
    n_planned = m.get("n_runs", len(data.runs))
    text = (
        f"Scenario {m.get('scenario_name', '?')} ({m.get('scenario', '?')}); strategies "
        f"{', '.join(data.strategies)}; fleet sizes {', '.join(map(str, data.fleet))}; "
        f"{len(seeds)} seeds; missions of {_f(dur_h, 2)} h. "
        f"{len(ok)} of {n_planned} runs finished, {len(failed)} failed; campaign status "
        f"{m.get('status', '?')}."
    )
    paras = [Paragraph(text)]
    if ORACLE in data.strategies:
        paras.append(
            Paragraph(
                "The oracle is the upper bound, not a competitor: the same gliders handed every"
                " live thermal by the simulator. It bounds what knowing the lift can give; it"
                " need not top every box (time spent climbing is time not spent covering). Its"
                " boxes are grey and hatched and its columns read 'oracle (upper bound)'."
            )
        )
    if len(failed):
        rows = failed.head(10).to_dict("records")
        items = [f"{r['run_id']}: {r.get('error') or 'error'}" for r in rows]
        more = f" ... and {len(failed) - 10} more." if len(failed) > 10 else ""
        paras.append(Paragraph("Failed runs (left out): " + "; ".join(items) + more))
    return paras


def campaign_page(
    data: CampaignData, figures: Sequence[tuple[CampaignFigure, Path]], base: Path
) -> Page:
    """The campaign's page; figure paths are made relative to ``base`` (the page's folder)."""
    blocks: list[Block] = [*_intro(data), _summary_table(data)]
    for spec, path in figures:
        rel = os.path.relpath(path, base).replace(os.sep, "/")
        blocks.append(FigureRef(spec.title, rel, spec.caption))
    blocks.append(
        Paragraph(
            "The paper's tables follow (mean (min-max) over the seeds, or over gliders and"
            " seeds for per-glider figures); the same tables are in "
            + ", ".join(f"../tables/{n}.csv" for n in TABLES)
            + " and the matching .md files."
        )
    )
    blocks += _paper_tables(data)
    return Page(f"skysurf campaign report: {data.folder.name}", tuple(blocks))


def write_campaign_report(campaign_dir: str | Path) -> Path:
    """Refresh tables/, write the box plots, report.md and report.html of a campaign folder
    into ``campaign_dir/report/``; return the path of report.md."""
    from skysurf.analysis.learning import campaign_learning

    d = Path(campaign_dir)
    data = load_campaign_data(d)
    write_tables(d)
    out = d / REPORT_DIR
    out.mkdir(parents=True, exist_ok=True)
    figures = []
    for spec in CAMPAIGN_FIGURES:
        fig = box_figure(data, spec)
        figures.append((spec, save_figure(fig, out / f"{spec.stem}.png")))
        fig.clear()
    page = campaign_page(data, figures, out)
    learning = campaign_learning(data, out)
    if learning:
        page = Page(page.title, (*page.blocks, *learning))
    write_atomic(out / "report.md", render_markdown(page).encode("utf-8"))
    write_atomic(out / "report.html", render_html(page).encode("utf-8"))
    return out / "report.md"
