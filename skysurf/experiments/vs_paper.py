"""A campaign beside the paper: the acceptance comparisons of the cooperation issue as numbers.

Per strategy and fleet size (mean over seeds): unique targets, thermal climb and motor time
per glider (minutes, % of the mission and % of the time airborne), hours airborne; then the
ratios of each proposed variant to every baseline, beside the paper's figures (its table of
flight time, tab_flight_time) and the oracle bound; each proposed-minus-baseline difference in
climb and motor minutes with its bootstrap interval over the runs; how the flights to mapped
lifts ended; from the truth, how often gliders fly into usable lift at all; how often two
gliders see the same target; how many new targets an hour each way of flying finds; and how
many others are near enough to use a lift one of them shares (the last five from
:mod:`skysurf.experiments.lift_use`). Prints Markdown.

    python -m skysurf.experiments.vs_paper CAMPAIGN_DIR
"""

from __future__ import annotations

import argparse
import sys

import numpy as np
import pandas as pd

from skysurf.experiments.lift_use import (
    lift_met_table,
    lift_neighbours,
    mapped_lift_tables,
    new_targets_table,
)
from skysurf.experiments.markdown import fleet_grid, fmt, ratio, titled
from skysurf.experiments.tables import load_campaign, strategy_order

PROPOSED = ("proposed-rho1", "proposed-rho0")
BASELINES = ("semi-cooperative", "non-cooperative", "zero-knowledge")
# tab_flight_time of the paper: thermal climb and motor, % of the 6-h mission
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


def difference_ci(
    runs: pd.DataFrame,
    gliders: pd.DataFrame,
    a: str,
    b: str,
    col: str = "thermal_climb_s",
    n_boot: int = 4000,
    seed: int = 0,
) -> tuple[float, float, float]:
    """Mean over fleet sizes of (a's per-glider mean minus b's) in minutes of ``col``, and its
    95 % bootstrap interval: runs (seeds) are resampled with replacement within each strategy
    and fleet size (the gliders of one run share its weather, so the run is the unit)."""
    ok = runs[runs.status != "error"]
    g = gliders[gliders.run_id.isin(ok.run_id)]
    per_run = g.groupby(["strategy", "n_gliders", "run_id"])[col].mean() / 60.0
    fleets = sorted(
        set(per_run.loc[a].index.get_level_values(0))
        & set(per_run.loc[b].index.get_level_values(0))
    )
    if not fleets:
        return float("nan"), float("nan"), float("nan")
    rng = np.random.default_rng(seed)

    def cells(s: str) -> list[np.ndarray]:
        return [per_run.loc[(s, n)].to_numpy() for n in fleets]

    ca, cb = cells(a), cells(b)
    point = float(np.mean([x.mean() - y.mean() for x, y in zip(ca, cb, strict=True)]))
    boots = np.zeros(n_boot)
    for x, y in zip(ca, cb, strict=True):
        boots += rng.choice(x, (n_boot, len(x))).mean(1) - rng.choice(y, (n_boot, len(y))).mean(1)
    lo, hi = np.percentile(boots / len(fleets), [2.5, 97.5])
    return point, float(lo), float(hi)


def targets_same_worlds(runs: pd.DataFrame) -> pd.DataFrame:
    """Per (proposed variant, fleet size): unique targets over the best baseline's *in the same
    world* (one seed gives every strategy the same thermals and targets), one ratio per seed;
    the mean, lowest and highest ratio and the seeds won. Paired by world, the ratio is free of
    the seed-to-seed spread of the field itself."""
    ok = runs[runs.status != "error"]
    t = ok.set_index(["strategy", "n_gliders", "seed"]).targets_detected_unique
    rows = []
    for p in PROPOSED:
        if p not in t.index.get_level_values(0):
            continue
        for (n, seed), mine in t.loc[p].items():
            base = [t.get((b, n, seed)) for b in BASELINES]
            base = [x for x in base if x is not None and not pd.isna(x)]
            if base and max(base) > 0:
                rows.append((p, n, seed, mine / max(base)))
    df = pd.DataFrame(rows, columns=["proposed", "n_gliders", "seed", "ratio"])
    if df.empty:
        return df
    g = df.groupby(["proposed", "n_gliders"]).ratio.agg(
        mean="mean", low="min", high="max", won=lambda r: int((r > 1.0).sum()), seeds="size"
    )
    order = sorted(g.index, key=lambda k: (PROPOSED.index(k[0]), k[1]))
    return g.loc[order]


def redundancy(runs: pd.DataFrame, gliders: pd.DataFrame) -> pd.DataFrame:
    """Per (strategy, fleet size), mean over seeds: the targets each glider detected, summed
    over the fleet, over the fleet's unique targets (1: no target seen by two gliders)."""
    ok = runs[runs.status != "error"].set_index("run_id")
    summed = gliders[gliders.run_id.isin(ok.index)].groupby("run_id").targets_detected_unique.sum()
    ratio = summed / ok.targets_detected_unique.reindex(summed.index).where(lambda x: x > 0)
    key = ok.loc[ratio.index, ["strategy", "n_gliders"]]
    return ratio.groupby([key.strategy, key.n_gliders]).mean().unstack(0)


def _grid(out: list[str], t: pd.DataFrame, title: str, col: str, d: int = 1) -> None:
    """A fleet-size x strategy table of one per_fleet column, means over seeds."""
    strategies = strategy_order(t.index.get_level_values(0).unique())
    fleets = sorted(t.index.get_level_values(1).unique())
    out.append(f"**{title}** (mean over seeds)")
    out.append("")
    out.append("| gliders | " + " | ".join(strategies) + " |")
    out.append("|---:|" + "---:|" * len(strategies))
    for n in fleets:
        row = [fmt(t[col].get((s, n), float("nan")), d) for s in strategies]
        out.append(f"| {n} | " + " | ".join(row) + " |")
    out.append("")


def _against_the_paper(out: list[str], pooled: pd.DataFrame, strategies: list[str]) -> None:
    out.append("**Against the paper** (all fleet sizes pooled; % of the 6-h mission)")
    out.append("")
    out.append(
        "| strategy | climb % | paper climb % | motor % | paper motor % | climb % airborne"
        " | motor % airborne |"
    )
    out.append("|---|---:|---:|---:|---:|---:|---:|")
    for s in strategies:
        pc, pm = PAPER.get(s, (float("nan"), float("nan")))
        r = pooled.loc[s]
        out.append(
            f"| {s} | {fmt(r.climb_pct, 2)} | {fmt(pc)} | {fmt(r.motor_pct, 2)} | {fmt(pm, 2)}"
            f" | {fmt(r.climb_pct_airborne, 2)} | {fmt(r.motor_pct_airborne, 2)} |"
        )
    out.append("")


def _acceptance(out: list[str], t: pd.DataFrame, strategies: list[str]) -> None:
    """Each proposed variant against the best baseline per fleet size, and the verdict."""
    fleets = sorted(t.index.get_level_values(1).unique())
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
                f"| {p} | {n} | {ratio(row.targets, bt, 2)} | {ratio(row.climb_min, bc, 2)} |"
                f" {ratio(row.motor_min, bm, 3)} | {ratio(row.motor_pct_airborne, ba, 3)} |"
            )
    out.append("")
    out.append(
        "Holds at every fleet size: more unique targets {targets}; more thermal climb {climb};"
        " fewer motor minutes {motor}; less motor per hour airborne {motor_airborne}.".format(
            **{k: "yes" if v else "NO" for k, v in verdict.items()}
        )
    )


def _same_worlds(out: list[str], runs: pd.DataFrame) -> None:
    same = targets_same_worlds(runs)
    if same.empty:
        return
    titled(
        out,
        "**Unique targets in the same worlds**: per seed, proposed / the best baseline on"
        " that seed (every strategy flies the same thermals and targets)",
    )
    out.append("| proposed | fleet | mean | lowest | highest | seeds won |")
    out.append("|---|---:|---:|---:|---:|---:|")
    for (p, n), r in same.iterrows():
        out.append(
            f"| {p} | {n} | {r['mean']:.2f} | {r.low:.2f} | {r.high:.2f}"
            f" | {int(r.won)} of {int(r.seeds)} |"
        )


def _differences(out, runs: pd.DataFrame, gliders: pd.DataFrame, strategies: list[str]) -> None:
    pairs = [(p, x) for p in PROPOSED for x in BASELINES if p in strategies and x in strategies]
    if not pairs:
        return
    titled(
        out,
        "**Differences beside the seed noise**: proposed minus baseline, minutes per glider"
        " (mean over fleet sizes), with the 95 % bootstrap interval over the runs",
    )
    out.append("| proposed | baseline | climb | interval | motor | interval |")
    out.append("|---|---|---:|---|---:|---|")
    for p, x in pairs:
        c, clo, chi = difference_ci(runs, gliders, p, x, "thermal_climb_s")
        m, mlo, mhi = difference_ci(runs, gliders, p, x, "engine_s")
        out.append(
            f"| {p} | {x} | {fmt(c, 2)} | [{fmt(clo, 2)}, {fmt(chi, 2)}] | {fmt(m, 2)}"
            f" | [{fmt(mlo, 2)}, {fmt(mhi, 2)}] |"
        )
    out.append("")


def _reserve_and_oracle(out: list[str], pooled: pd.DataFrame, strategies: list[str]) -> None:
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


def report(campaign_dir: str) -> str:
    """The whole comparison as Markdown."""
    runs, gliders = load_campaign(campaign_dir)
    t = per_fleet(runs, gliders)
    strategies = strategy_order(t.index.get_level_values(0).unique())
    pooled = t.groupby(level=0).mean()
    failed = int((runs.status == "error").sum())
    out = [f"Campaign {campaign_dir}: {len(runs)} runs, {failed} failed.", ""]
    _grid(out, t, "Unique targets detected by the fleet", "targets", 0)
    _grid(out, t, "Thermal climb per glider, minutes", "climb_min")
    _grid(out, t, "Motor per glider, minutes", "motor_min")
    _grid(out, t, "Hours airborne per glider", "airborne_h", 2)
    _grid(out, t, "Gliders that ended at the battery reserve, %", "at_reserve_pct", 0)
    _grid(out, t, "Motor, % of the time airborne", "motor_pct_airborne", 2)
    _against_the_paper(out, pooled, strategies)
    _acceptance(out, t, strategies)
    _same_worlds(out, runs)
    _differences(out, runs, gliders, strategies)
    _reserve_and_oracle(out, pooled, strategies)
    mapped_lift_tables(out, campaign_dir)
    lift_met_table(out, campaign_dir)
    fleet_grid(
        out,
        "**Targets seen twice**: targets summed over a fleet's gliders / its unique targets"
        " (mean over seeds; 1 = no target seen by two gliders)",
        redundancy(runs, gliders),
        2,
    )
    new_targets_table(out, campaign_dir)
    fleet_grid(
        out,
        "**Others within Delta_map when lift is met**, % of the other airborne gliders"
        " within 1.5 km of a glider at its first turn (who a shared lift could serve)",
        lift_neighbours(campaign_dir).drop(columns="oracle", errors="ignore"),
        0,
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
