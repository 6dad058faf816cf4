"""A campaign beside the paper: the acceptance comparisons of the cooperation issue as numbers.

Per strategy and fleet size (mean over seeds): unique targets, thermal climb and motor time
per glider (minutes, % of the mission and % of the time airborne), hours airborne; then the
ratios of each proposed variant to every baseline, beside the paper's figures (paper-notes
section 2, tab_flight_time) and the oracle bound. Prints Markdown.

    python tools/campaign_vs_paper.py CAMPAIGN_DIR
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd

from skysurf.experiments.tables import load_campaign, strategy_order

PROPOSED = ("proposed-rho1", "proposed-rho0")
BASELINES = ("semi-cooperative", "non-cooperative", "zero-knowledge")
# tab_flight_time of the paper, as paper-notes section 2 computes it (% of the 6-h mission)
PAPER = {
    "proposed-rho1": (17.5, 1.87),
    "proposed-rho0": (19.1, 1.75),
    "semi-cooperative": (6.4, 3.98),
    "non-cooperative": (5.8, 4.03),
    "zero-knowledge": (6.8, 3.96),
}


def per_fleet(runs: pd.DataFrame, gliders: pd.DataFrame) -> pd.DataFrame:
    """One row per (strategy, fleet size): means over seeds of the run and glider figures."""
    ok = runs[runs.status != "error"]
    g = gliders[gliders.run_id.isin(ok.run_id)].copy()
    g["climb_min"] = g.thermal_climb_s / 60.0
    g["motor_min"] = g.engine_s / 60.0
    g["airborne_h"] = g.airborne_s / 3600.0
    g["climb_pct"] = 100.0 * g.thermal_climb_s / g.duration_s
    g["motor_pct"] = 100.0 * g.engine_s / g.duration_s
    g["climb_pct_airborne"] = 100.0 * g.thermal_climb_s / g.airborne_s
    g["motor_pct_airborne"] = 100.0 * g.engine_s / g.airborne_s
    g["at_reserve_pct"] = 100.0 * (g.status == "battery_reserve")
    cols = [
        "climb_min",
        "motor_min",
        "airborne_h",
        "climb_pct",
        "motor_pct",
        "climb_pct_airborne",
        "motor_pct_airborne",
        "at_reserve_pct",
    ]
    per_glider = g.groupby(["strategy", "n_gliders"])[cols].mean()
    targets = ok.groupby(["strategy", "n_gliders"]).targets_detected_unique.mean()
    seeds = ok.groupby(["strategy", "n_gliders"]).seed.nunique().rename("seeds")
    return pd.concat([targets.rename("targets"), per_glider, seeds], axis=1)


def _outcome(to: list[str], why: list[str], i: int) -> str:
    """What came of the go_to_mapped_lift leg that starts at transition i: the transitions
    that follow it, up to the climb (a first turn or searching orbit may come between)."""
    nxt = to[i + 1 : i + 4]
    if not nxt:
        return "other"
    first, reason = nxt[0], why[i + 1]
    if first in ("exploit", "chase_lift"):
        return "climbed"
    if first in ("first_turn", "searching_orbit"):
        rest = [s for s in nxt[1:] if s != "first_turn"]
        if rest and rest[0] in ("exploit", "chase_lift"):
            return "climbed"
        return "lift rejected" if first == "first_turn" else "not found at its position"
    if "faded" in reason:
        return "faded from the map"
    if "taken" in reason:
        return "taken by another glider"
    if first == "engine":
        return "Z_min reached on the way"
    return "other"


def goto_outcomes(campaign_dir: str) -> pd.DataFrame:
    """Every go_to_mapped_lift leg of every run and how it ended (a first turn that turned
    into a climb counts as climbed): strategies down, outcomes across, counts."""
    rows = []
    for events in sorted(Path(campaign_dir).glob("runs/*/events.parquet")):
        ev = pd.read_parquet(events, columns=["t_s", "glider_id", "kind", "to_state", "reason"])
        strategy = events.parent.name[2:].rsplit("_g", 1)[0]
        st = ev[ev.kind == "state"].sort_values(["glider_id", "t_s"], kind="stable")
        for _, gs in st.groupby("glider_id"):
            to, why = gs.to_state.tolist(), gs.reason.tolist()
            for i, state in enumerate(to[:-1]):
                if state == "go_to_mapped_lift":
                    rows.append((strategy, _outcome(to, why, i)))
    df = pd.DataFrame(rows, columns=["strategy", "outcome"])
    if df.empty:
        return df
    table = df.groupby(["strategy", "outcome"]).size().unstack(fill_value=0)
    return table.loc[[s for s in strategy_order(table.index)]]


def _ratio(a: float, b: float, d: int) -> str:
    """a / b, or "-" when b is zero (nothing to compare with)."""
    return "-" if b == 0 or pd.isna(b) else f"{a / b:.{d}f}"


def _fmt(x: float, d: int = 1) -> str:
    return "-" if pd.isna(x) else f"{x:.{d}f}"


def report(campaign_dir: str) -> str:
    runs, gliders = load_campaign(campaign_dir)
    t = per_fleet(runs, gliders)
    strategies = [s for s in strategy_order(t.index.get_level_values(0).unique())]
    fleets = sorted(t.index.get_level_values(1).unique())
    out = [
        f"Campaign {campaign_dir}: {len(runs)} runs, {int((runs.status == 'error').sum())} failed.",
        "",
    ]

    def grid(title: str, col: str, d: int = 1) -> None:
        out.append(f"**{title}** (mean over seeds)")
        out.append("")
        out.append("| gliders | " + " | ".join(strategies) + " |")
        out.append("|---:|" + "---:|" * len(strategies))
        for n in fleets:
            row = [_fmt(t[col].get((s, n), float("nan")), d) for s in strategies]
            out.append(f"| {n} | " + " | ".join(row) + " |")
        out.append("")

    grid("Unique targets detected by the fleet", "targets", 0)
    grid("Thermal climb per glider, minutes", "climb_min")
    grid("Motor per glider, minutes", "motor_min")
    grid("Hours airborne per glider", "airborne_h", 2)
    grid("Gliders that ended at the battery reserve, %", "at_reserve_pct", 0)
    grid("Motor, % of the time airborne", "motor_pct_airborne", 2)

    out.append("**Against the paper** (all fleet sizes pooled; % of the 6-h mission)")
    out.append("")
    out.append(
        "| strategy | climb % | paper climb % | motor % | paper motor % | climb % airborne"
        " | motor % airborne |"
    )
    out.append("|---|---:|---:|---:|---:|---:|---:|")
    pooled = t.groupby(level=0).mean()
    for s in strategies:
        pc, pm = PAPER.get(s, (float("nan"), float("nan")))
        r = pooled.loc[s]
        out.append(
            f"| {s} | {_fmt(r.climb_pct, 2)} | {_fmt(pc)} | {_fmt(r.motor_pct, 2)} | {_fmt(pm, 2)}"
            f" | {_fmt(r.climb_pct_airborne, 2)} | {_fmt(r.motor_pct_airborne, 2)} |"
        )
    out.append("")

    out.append(
        "**Acceptance comparisons**: each proposed variant against every baseline, per fleet size"
    )
    out.append("")
    out.append(
        "| proposed | fleet | targets / best baseline | climb min / best baseline"
        " | motor min / least baseline | motor % airborne / least baseline |"
    )
    out.append("|---|---:|---:|---:|---:|---:|")
    verdict = {"targets": True, "climb": True, "motor": True, "motor_airborne": True}
    for p in PROPOSED:
        if p not in strategies:
            continue
        for n in fleets:
            b = [x for x in BASELINES if (x, n) in t.index]
            if (p, n) not in t.index or not b:
                continue
            row = t.loc[(p, n)]
            bt = max(t.loc[(x, n)].targets for x in b)
            bc = max(t.loc[(x, n)].climb_min for x in b)
            bm = min(t.loc[(x, n)].motor_min for x in b)
            ba = min(t.loc[(x, n)].motor_pct_airborne for x in b)
            verdict["targets"] &= bool(row.targets > bt)
            verdict["climb"] &= bool(row.climb_min > bc)
            verdict["motor"] &= bool(row.motor_min < bm)
            verdict["motor_airborne"] &= bool(row.motor_pct_airborne < ba)
            out.append(
                f"| {p} | {n} | {_ratio(row.targets, bt, 2)} | {_ratio(row.climb_min, bc, 2)} |"
                f" {_ratio(row.motor_min, bm, 3)} | {_ratio(row.motor_pct_airborne, ba, 3)} |"
            )
    out.append("")
    out.append(
        "Holds at every fleet size: more unique targets {targets}; more thermal climb {climb};"
        " fewer motor minutes {motor}; less motor per hour airborne {motor_airborne}.".format(
            **{k: "yes" if v else "NO" for k, v in verdict.items()}
        )
    )
    reserve = pooled.drop(index="oracle", errors="ignore").at_reserve_pct
    if len(reserve) and reserve.min() >= 95.0:
        out.append(
            f"Caveat: {reserve.min():.0f}-{reserve.max():.0f} % of the gliders of every strategy"
            " but the oracle ended at their battery reserve, so their motor minutes are set by"
            " the battery (its usable energy over the climb power), not by the strategy."
        )
    if "oracle" in strategies:
        o = pooled.loc["oracle"]
        beaten = [
            s
            for s in strategies
            if s != "oracle"
            and (pooled.loc[s].climb_min > o.climb_min or pooled.loc[s].motor_min < o.motor_min)
        ]
        out.append(
            f"Oracle (pooled): climb {o.climb_min:.1f} min, motor {o.motor_min:.1f} min per glider,"
            f" {o.airborne_h:.2f} h airborne; strategies beating it on climb or motor:"
            f" {', '.join(beaten) if beaten else 'none'}."
        )
    legs = goto_outcomes(campaign_dir)
    if not legs.empty:
        out.append("")
        out.append("**Flights to a mapped lift and how they ended** (all runs)")
        out.append("")
        cols = list(legs.columns)
        out.append("| strategy | legs | " + " | ".join(cols) + " |")
        out.append("|---|---:|" + "---:|" * len(cols))
        for name, r in legs.iterrows():
            out.append(
                f"| {name} | {int(r.sum())} | " + " | ".join(str(int(r[c])) for c in cols) + " |"
            )
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("campaign_dir")
    args = ap.parse_args(argv)
    print(report(args.campaign_dir))
    return 0


if __name__ == "__main__":
    sys.exit(main())
