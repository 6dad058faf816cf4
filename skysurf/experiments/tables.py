"""The paper's tables from a campaign's runs.parquet and gliders.parquet.

Each table is a long DataFrame with one row per (strategy, fleet size) and numeric columns
(``<figure>_mean``, ``_min``, ``_max``), written as CSV; the Markdown version is laid out
as in the paper: fleet sizes down, strategies across (in the registry's order: the paper's
five, the oracle beside them, then plug-ins), one sub-table per figure.
Failed runs (status "error") are left out of every figure; ``n_runs`` counts those used.

- flight_time: thermal-climb and motor minutes per glider, mean (min-max) over gliders and
  seeds, and as % of the mission (its duration_s)
- updrafts: updrafts spawned, detected and exploited (mean over seeds)
- targets: unique targets detected, total and per glider (total / fleet size), and targets
  seen by several (>= 2) gliders
- battery: battery remaining (% of capacity) and used (Wh) per glider
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import pandas as pd

__all__ = [
    "TABLES",
    "battery_table",
    "campaign_tables",
    "flight_time_table",
    "load_campaign",
    "strategy_order",
    "summary_frame",
    "summary_text",
    "targets_table",
    "updrafts_table",
    "write_tables",
]

KEY = ["strategy", "n_gliders"]
TABLES = ("flight_time", "updrafts", "targets", "battery")


def load_campaign(campaign_dir: str | Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    """runs.parquet and gliders.parquet of a campaign folder."""
    d = Path(campaign_dir)
    return pd.read_parquet(d / "runs.parquet"), pd.read_parquet(d / "gliders.parquet")


def strategy_order(names) -> list[str]:
    """The strategies in their registration order (the paper's five, the oracle, then
    plug-ins), then any unregistered ones alphabetically."""
    from skysurf.cooperation.strategies import STRATEGIES

    canon = list(STRATEGIES.names())
    present = list(dict.fromkeys(names))
    return [s for s in canon if s in present] + sorted(s for s in present if s not in canon)


def _usable(runs: pd.DataFrame) -> pd.DataFrame:
    if runs.empty or "status" not in runs:
        return runs.iloc[0:0]
    return runs[runs["status"] != "error"]


def _ordered(df: pd.DataFrame) -> pd.DataFrame:
    if df.empty:
        return df.reset_index(drop=True)
    rank = {s: i for i, s in enumerate(strategy_order(df["strategy"]))}
    out = df.assign(_rank=df["strategy"].map(rank)).sort_values(["_rank", "n_gliders"])
    return out.drop(columns="_rank").reset_index(drop=True)


def _empty(spec: dict[str, tuple[str, str]]) -> pd.DataFrame:
    cols = {"strategy": pd.Series(dtype=object), "n_gliders": pd.Series(dtype="int64")}
    return pd.DataFrame({**cols, **{c: pd.Series(dtype=float) for c in spec}})


def _agg(df: pd.DataFrame, spec: dict[str, tuple[str, str]]) -> pd.DataFrame:
    if df.empty:
        return _empty(spec)
    return _ordered(df.groupby(KEY, sort=False).agg(**spec).reset_index())


def _mmm(name: str, col: str) -> dict[str, tuple[str, str]]:
    return {f"{name}_{f}": (col, f) for f in ("mean", "min", "max")}


def _glider_frame(runs: pd.DataFrame, gliders: pd.DataFrame) -> pd.DataFrame:
    """Glider rows of the usable runs, with the mission duration."""
    ok = _usable(runs)
    if ok.empty or gliders.empty:
        return gliders.iloc[0:0]
    g = gliders[gliders["run_id"].isin(ok["run_id"])]
    if "duration_s" not in g or g["duration_s"].isna().any():
        dur = ok.set_index("run_id")["duration_s"]
        g = g.assign(duration_s=g["run_id"].map(dur))
    return g


MOTOR = ("motor_pct_mean",)


def _optional(g: pd.DataFrame, col: str) -> pd.Series:
    """A glider figure that older run folders lack: NaN where unmeasured."""
    if col not in g:
        return pd.Series(float("nan"), index=g.index)
    return pd.to_numeric(g[col], errors="coerce").astype(float)


def flight_time_table(runs: pd.DataFrame, gliders: pd.DataFrame) -> pd.DataFrame:
    """Thermal-climb and motor time per glider: minutes and % of the mission, mean (min-max)
    over the gliders and seeds of each (strategy, fleet size). Beside the paper-era climb
    time (any positive vertical speed while soaring), the honest figures: the height gained
    in thermals (m) and the % of the mission at a 30 s mean climb of at least w_c_min."""
    spec = {
        "n_runs": ("run_id", "nunique"),
        "n_glider_missions": ("run_id", "size"),
        **_mmm("airborne_h", "airborne_h"),
        **_mmm("climb_min", "climb_min"),
        **_mmm("climb_pct", "climb_pct"),
        **_mmm("gain_m", "gain_m"),
        **_mmm("strong_pct", "strong_pct"),
        **_mmm("motor_min", "motor_min"),
        **_mmm("motor_pct", "motor_pct"),
    }
    g = _glider_frame(runs, gliders)
    if g.empty:
        return _empty(spec)
    g = g.assign(
        airborne_h=_optional(g, "airborne_s") / 3600.0,
        climb_min=g["thermal_climb_s"] / 60.0,
        motor_min=g["engine_s"] / 60.0,
        climb_pct=100.0 * g["thermal_climb_s"] / g["duration_s"],
        motor_pct=100.0 * g["engine_s"] / g["duration_s"],
        gain_m=_optional(g, "thermal_gain_m"),
        strong_pct=100.0 * _optional(g, "strong_climb_s") / g["duration_s"],
    )
    return _agg(g, spec)


def updrafts_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Updrafts spawned, detected and exploited by the fleet (distinct thermals): mean, min
    and max over seeds; the detected share of the spawned and the exploited share of the
    detected, in %."""
    spec = {
        "n_runs": ("run_id", "nunique"),
        "updrafts_spawned_mean": ("updrafts_spawned", "mean"),
        **_mmm("updrafts_detected", "updrafts_detected"),
        **_mmm("updrafts_exploited", "updrafts_exploited"),
        "detected_pct_mean": ("detected_pct", "mean"),
        "exploited_pct_of_detected_mean": ("exploited_pct_of_detected", "mean"),
    }
    r = _usable(runs)
    if r.empty:
        return _empty(spec)
    r = r.assign(
        detected_pct=_pct(r, "updrafts_detected", "updrafts_spawned"),
        exploited_pct_of_detected=_pct(r, "updrafts_exploited", "updrafts_detected"),
    )
    return _agg(r, spec)


def _pct(df: pd.DataFrame, num: str, den: str) -> pd.Series:
    if df.empty:
        return pd.Series(dtype=float)
    d = df[den].astype(float)
    return (100.0 * df[num].astype(float) / d.where(d > 0)).astype(float)


def seen_by_several(runs: pd.DataFrame, campaign_dir: str | Path | None = None) -> pd.Series:
    """Targets seen by at least two gliders, per run (indexed like ``runs``): the runs'
    column when it has the value, otherwise computed from runs/<run_id>/detections.parquet
    of ``campaign_dir`` (NaN where neither is available)."""
    if "targets_seen_by_several" in runs:
        col = pd.to_numeric(runs["targets_seen_by_several"], errors="coerce").astype(float)
    else:
        col = pd.Series(math.nan, index=runs.index, dtype=float)
    if campaign_dir is not None and col.isna().any():
        from skysurf.runfolder import RunFolder, names

        for idx in col.index[col.isna()]:
            folder = Path(campaign_dir) / "runs" / str(runs.at[idx, "run_id"])
            if (folder / names.DETECTIONS).is_file():
                run = RunFolder.open(folder, finished=False)
                col.at[idx] = float(run.targets_seen_by_several)
    return col


def targets_table(runs: pd.DataFrame, campaign_dir: str | Path | None = None) -> pd.DataFrame:
    """Unique targets detected by the fleet (mean, min, max over seeds), per glider (total /
    fleet size), as % of the targets spawned, and targets seen by several gliders."""
    spec = {
        "n_runs": ("run_id", "nunique"),
        "targets_spawned_mean": ("targets_spawned", "mean"),
        **_mmm("detected", "targets_detected_unique"),
        "detected_per_glider_mean": ("per_glider", "mean"),
        "detected_pct_mean": ("detected_pct", "mean"),
        "seen_by_several_mean": ("several", "mean"),
        "seen_by_several_pct_mean": ("several_pct", "mean"),
    }
    r = _usable(runs)
    if r.empty:
        return _empty(spec)
    r = r.assign(
        per_glider=r["targets_detected_unique"] / r["n_gliders"],
        detected_pct=_pct(r, "targets_detected_unique", "targets_spawned"),
        several=seen_by_several(r, campaign_dir),
    )
    r = r.assign(several_pct=_pct(r, "several", "targets_detected_unique"))
    return _agg(r, spec)


def battery_table(runs: pd.DataFrame, gliders: pd.DataFrame) -> pd.DataFrame:
    """Battery remaining at the end (% of capacity) and energy used (Wh) per glider: mean
    (min-max) over the gliders and seeds."""
    spec = {
        "n_runs": ("run_id", "nunique"),
        **_mmm("remaining_pct", "remaining_pct"),
        **_mmm("used_wh", "battery_used_wh"),
    }
    g = _glider_frame(runs, gliders)
    if g.empty:
        return _empty(spec)
    g = g.assign(remaining_pct=100.0 * g["battery_remaining_frac"])
    return _agg(g, spec)


def campaign_tables(
    runs: pd.DataFrame, gliders: pd.DataFrame, campaign_dir: str | Path | None = None
) -> dict[str, pd.DataFrame]:
    """Every table by name (TABLES)."""
    return {
        "flight_time": flight_time_table(runs, gliders),
        "updrafts": updrafts_table(runs),
        "targets": targets_table(runs, campaign_dir),
        "battery": battery_table(runs, gliders),
    }


# --------------------------------------------------------------------------------------------
# Markdown
# --------------------------------------------------------------------------------------------


def _f(x, digits: int = 1) -> str:
    try:
        v = float(x)
    except (TypeError, ValueError):
        return "-"
    return "-" if math.isnan(v) else f"{v:.{digits}f}"


def _range(prefix: str, digits: int = 1) -> Callable[[pd.Series], str]:
    def cell(row: pd.Series) -> str:
        return (
            f"{_f(row[f'{prefix}_mean'], digits)} "
            f"({_f(row[f'{prefix}_min'], digits)}-{_f(row[f'{prefix}_max'], digits)})"
        )

    return cell


def _one(col: str, digits: int = 1) -> Callable[[pd.Series], str]:
    return lambda row: _f(row[col], digits)


SECTIONS: dict[str, list[tuple[str, Callable[[pd.Series], str]]]] = {
    "flight_time": [
        ("Thermal climb per glider, minutes: mean (min-max)", _range("climb_min")),
        ("Thermal climb per glider, % of the mission: mean (min-max)", _range("climb_pct")),
        ("Motor on per glider, minutes: mean (min-max)", _range("motor_min")),
        ("Motor on per glider, % of the mission: mean (min-max)", _range("motor_pct")),
    ],
    "updrafts": [
        ("Updrafts spawned (mean over seeds)", _one("updrafts_spawned_mean")),
        ("Updrafts detected by the fleet: mean (min-max) over seeds", _range("updrafts_detected")),
        (
            "Updrafts exploited by the fleet: mean (min-max) over seeds",
            _range("updrafts_exploited"),
        ),
        ("Updrafts detected, % of spawned (mean)", _one("detected_pct_mean")),
        ("Updrafts exploited, % of detected (mean)", _one("exploited_pct_of_detected_mean")),
    ],
    "targets": [
        ("Targets spawned (mean over seeds)", _one("targets_spawned_mean")),
        ("Unique targets detected by the fleet: mean (min-max) over seeds", _range("detected")),
        ("Unique targets detected per glider (mean)", _one("detected_per_glider_mean")),
        ("Unique targets detected, % of spawned (mean)", _one("detected_pct_mean")),
        ("Targets seen by several gliders (mean)", _one("seen_by_several_mean")),
        (
            "Targets seen by several gliders, % of detected (mean)",
            _one("seen_by_several_pct_mean"),
        ),
    ],
    "battery": [
        ("Battery remaining per glider, %: mean (min-max)", _range("remaining_pct")),
        ("Battery used per glider, Wh: mean (min-max)", _range("used_wh", 2)),
    ],
}

TITLES = {
    "flight_time": "Flight time: unpowered (thermal) and powered (motor) climbs",
    "updrafts": "Updrafts detected and exploited",
    "targets": "Targets detected",
    "battery": "Battery",
}


def _pipe_table(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---:" for _ in header) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def table_markdown(name: str, table: pd.DataFrame) -> str:
    """A table as Markdown: one sub-table per figure, fleet sizes down, strategies across."""
    out = [f"## {TITLES.get(name, name)}", ""]
    if table.empty:
        return "\n".join([*out, "No finished runs.", ""])
    strategies = strategy_order(table["strategy"])
    fleets = sorted(table["n_gliders"].unique())
    by_key = {(r.strategy, r.n_gliders): r for r in (row for _, row in table.iterrows())}
    runs_note = ", ".join(
        f"{s}: {int(table[table.strategy == s].n_runs.sum())}" for s in strategies
    )
    out += [f"Runs used per strategy: {runs_note}.", ""]
    for title, cell in SECTIONS[name]:
        rows = [
            [str(n)] + [cell(by_key[(s, n)]) if (s, n) in by_key else "-" for s in strategies]
            for n in fleets
        ]
        out += [f"### {title}", "", _pipe_table(["gliders", *strategies], rows), ""]
    return "\n".join(out)


def write_tables(campaign_dir: str | Path) -> dict[str, Path]:
    """Write tables/<name>.csv and tables/<name>.md for every table; return the CSV paths."""
    from skysurf.atomic import write_atomic

    d = Path(campaign_dir)
    runs, gliders = load_campaign(d)
    out = d / "tables"
    out.mkdir(parents=True, exist_ok=True)
    paths = {}
    for name, table in campaign_tables(runs, gliders, d).items():
        csv = out / f"{name}.csv"
        write_atomic(csv, table.to_csv(index=False).encode("utf-8"))
        write_atomic(out / f"{name}.md", table_markdown(name, table).encode("utf-8"))
        paths[name] = csv
    return paths


# --------------------------------------------------------------------------------------------
# The console summary
# --------------------------------------------------------------------------------------------


def summary_frame(runs: pd.DataFrame, gliders: pd.DataFrame) -> pd.DataFrame:
    """One line per (strategy, fleet size): runs ok and failed, F1-F3, climb and motor % of
    the mission, unique targets, battery remaining % (means)."""
    if runs.empty:
        return pd.DataFrame(columns=[*KEY, "ok", "failed"])
    counts = (
        runs.assign(failed=runs["status"] == "error", ok=runs["status"] != "error")
        .groupby(KEY, sort=False)[["ok", "failed"]]
        .sum()
        .reset_index()
    )
    r = _usable(runs)
    figures = _agg(
        r,
        {
            "F1": ("F1", "mean"),
            "F2": ("F2", "mean"),
            "F3": ("F3", "mean"),
            "targets": ("targets_detected_unique", "mean"),
        },
    )
    ft = flight_time_table(runs, gliders)[
        [*KEY, "airborne_h_mean", "climb_pct_mean", "gain_m_mean", "strong_pct_mean", *MOTOR]
    ]
    bt = battery_table(runs, gliders)[[*KEY, "remaining_pct_mean"]]
    out = counts
    for part in (figures, ft, bt):
        out = out.merge(part, on=KEY, how="left")
    out = out.rename(
        columns={
            "airborne_h_mean": "airborne_h",
            "climb_pct_mean": "climb_%",
            "gain_m_mean": "gain_m",
            "strong_pct_mean": "strong_%",
            "motor_pct_mean": "motor_%",
            "remaining_pct_mean": "batt_left_%",
        }
    )
    return _ordered(out)


def summary_text(runs: pd.DataFrame, gliders: pd.DataFrame) -> str:
    """summary_frame as fixed-width text for the console."""
    df = summary_frame(runs, gliders)
    if df.empty:
        return "no runs"
    df = df.rename(columns={"n_gliders": "gliders"})
    return df.to_string(index=False, float_format=lambda v: f"{v:.3g}", na_rep="-")
