"""A campaign beside the paper: the acceptance comparisons of the cooperation issue as numbers.

Per strategy and fleet size (mean over seeds): unique targets, thermal climb and motor time
per glider (minutes, % of the mission and % of the time airborne), hours airborne; then the
ratios of each proposed variant to every baseline, beside the paper's figures (its table of
flight time, tab_flight_time) and the oracle bound; each proposed-minus-baseline difference in
climb and motor minutes with its bootstrap interval over the runs; how the flights to mapped
lifts ended; from the truth, how often gliders fly into usable lift at all; how often two
gliders see the same target; how many new targets an hour each way of flying finds; and how
many others are near enough to use a lift one of them shares. Prints Markdown.

    python -m skysurf.experiments.vs_paper CAMPAIGN_DIR
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from skysurf.agent.states import SOARING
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


def _run_key(run_dir: Path) -> tuple[str, int]:
    """(strategy, fleet size) of a campaign run folder named s-STRATEGY_gN_seedK."""
    strategy, rest = run_dir.name[2:].rsplit("_g", 1)
    return strategy, int(rest.split("_")[0])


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


def _legs(events: Path):
    """Every go_to_mapped_lift leg of one run: (glider id, its outcome, the time it ended)."""
    ev = pd.read_parquet(events, columns=["t_s", "glider_id", "kind", "to_state", "reason"])
    st = ev[ev.kind == "state"].sort_values(["glider_id", "t_s"], kind="stable")
    for g, gs in st.groupby("glider_id"):
        to, why, ts = gs.to_state.tolist(), gs.reason.tolist(), gs.t_s.tolist()
        for i, state in enumerate(to[:-1]):
            if state == "go_to_mapped_lift":
                yield g, _outcome(to, why, i), ts[i + 1]


def goto_outcomes(campaign_dir: str) -> pd.DataFrame:
    """Every go_to_mapped_lift leg of every run and how it ended (a first turn that turned
    into a climb counts as climbed): strategies down, outcomes across, counts."""
    rows = []
    for events in sorted(Path(campaign_dir).glob("runs/*/events.parquet")):
        strategy = _run_key(events.parent)[0]
        rows += [(strategy, outcome) for _, outcome, _ in _legs(events)]
    df = pd.DataFrame(rows, columns=["strategy", "outcome"])
    if df.empty:
        return df
    table = df.groupby(["strategy", "outcome"]).size().unstack(fill_value=0)
    return table.loc[[s for s in strategy_order(table.index)]]


def thermal_at_arrival(
    world: pd.DataFrame, t_s: float, x_m: float, y_m: float, margin_m: float = 100.0
) -> tuple[str, float]:
    """From the truth: at a glider's arrival (t_s, x, y) at a mapped lift it did not find, was
    a thermal still alive there (within its radius plus ``margin_m``; returns its remaining
    life in s), or had one within 400 m died in the 15 min before ("died first"), or neither?"""
    th = world[world.kind == "thermal"]
    dist = np.hypot(th.x_m - x_m, th.y_m - y_m)
    end = th.birth_s + th.life_s
    alive = (th.birth_s <= t_s) & (end >= t_s) & (dist <= th.radius_m + margin_m)
    if alive.any():
        return "alive there", float((end - t_s)[alive].max())
    if ((dist <= 400.0) & (end < t_s) & (end > t_s - 900.0)).any():
        return "died first", float("nan")
    return "none near", float("nan")


def not_found_causes(campaign_dir: str) -> pd.DataFrame:
    """Per strategy, the legs "not found at its position" (goto_outcomes): how many had their
    thermal die before the glider arrived, how many arrived with it still alive (and the
    median life it had left), and how many had no thermal near at all."""
    rows = []
    for events in sorted(Path(campaign_dir).glob("runs/*/events.parquet")):
        world = pd.read_parquet(events.with_name("world.parquet"))
        tel = pd.read_parquet(
            events.with_name("telemetry.parquet"), columns=["t_s", "glider_id", "x_m", "y_m"]
        ).set_index(["t_s", "glider_id"])
        strategy = _run_key(events.parent)[0]
        for g, outcome, t_end in _legs(events):
            key = (float(int(t_end)), g)  # the 1-Hz row of the arrival
            if outcome != "not found at its position" or key not in tel.index:
                continue
            x, y = tel.loc[key, ["x_m", "y_m"]]
            rows.append((strategy, *thermal_at_arrival(world, t_end, x, y)))
    df = pd.DataFrame(rows, columns=["strategy", "cause", "life_left_s"])
    if df.empty:
        return df
    table = df.groupby(["strategy", "cause"]).size().unstack(fill_value=0)
    table["median_life_left_s"] = df.groupby("strategy").life_left_s.median()
    return table.loc[[s for s in strategy_order(table.index)]]


LIFT_STATES = tuple(sorted(s.value for s in SOARING))  # first turn, exploit, chase lift


def fresh_encounters(tel: pd.DataFrame, lift_mps: float, window_s: float = 30.0) -> dict:
    """Thermal encounters from the truth in one run's 1-Hz telemetry: a glider airborne and not
    already in a lift state enters true lift above ``lift_mps``. Counts them, those followed by
    a lift state within ``window_s`` (detected) and those met with the motor on (vario off)."""
    n = found = on_motor = 0
    for _, d in tel[tel.airborne].groupby("glider_id"):
        d = d.sort_values("t_s", kind="stable")
        t, st = d.t_s.to_numpy(), d.state.to_numpy()
        on = d.lift_true_mps.to_numpy() > lift_mps
        in_lift = pd.Series(st).isin(LIFT_STATES).to_numpy()
        for i in (on & ~pd.Series(on).shift(fill_value=False).to_numpy()).nonzero()[0]:
            if in_lift[i]:
                continue
            n += 1
            j = t.searchsorted(t[i] + window_s, side="right")
            if in_lift[i:j].any():
                found += 1
            elif st[i] == "engine":
                on_motor += 1
    return {"encounters": n, "detected": found, "on_motor": on_motor}


def encounters(campaign_dir: str, lift_mps: float = 0.5) -> pd.DataFrame:
    """Per strategy over all runs: hours airborne, fresh encounters with true lift above
    ``lift_mps`` per glider-hour, and the shares detected and met on the motor. It measures
    how often a glider flies into usable lift at all, whatever it then does."""
    rows = []
    for path in sorted(Path(campaign_dir).glob("runs/*/telemetry.parquet")):
        tel = pd.read_parquet(
            path, columns=["t_s", "glider_id", "airborne", "lift_true_mps", "state"]
        )
        strategy = _run_key(path.parent)[0]
        hours = float(tel.airborne.sum()) / 3600.0  # 1-Hz rows
        rows.append({"strategy": strategy, "hours": hours, **fresh_encounters(tel, lift_mps)})
    df = pd.DataFrame(rows)
    if df.empty:
        return df
    g = df.groupby("strategy")[["hours", "encounters", "detected", "on_motor"]].sum()
    g["per_glider_hour"] = g.encounters / g.hours
    g["detected_pct"] = 100.0 * g.detected / g.encounters.where(g.encounters > 0)
    g["on_motor_pct"] = 100.0 * g.on_motor / g.encounters.where(g.encounters > 0)
    return g.loc[[s for s in strategy_order(g.index)]]


def neighbours_at_lift(ev: pd.DataFrame, tel: pd.DataFrame, radius_m: float) -> tuple[int, int]:
    """At every first turn (lift met) of one run: how many of the other airborne gliders were
    within ``radius_m`` (could use that lift if it were shared), and how many there were."""
    turns = ev[(ev.kind == "state") & (ev.to_state == "first_turn")]
    air = tel[tel.airborne]
    frames = {t: d for t, d in air.groupby("t_s")}
    near = total = 0
    for _, e in turns.iterrows():
        d = frames.get(float(int(e.t_s)))  # the 1-Hz telemetry frame of that second
        if d is None:
            continue
        me = d[d.glider_id == e.glider_id]
        if me.empty:
            continue
        others = d[d.glider_id != e.glider_id]
        dist = ((others.x_m - me.x_m.iloc[0]) ** 2 + (others.y_m - me.y_m.iloc[0]) ** 2) ** 0.5
        near += int((dist <= radius_m).sum())
        total += len(others)
    return near, total


def lift_neighbours(campaign_dir: str, radius_m: float = 1500.0) -> pd.DataFrame:
    """Per strategy and fleet size: the share of the other gliders within ``radius_m``
    (Delta_map) of a glider when it meets lift: how much a shared lift can help at all."""
    rows = []
    for path in sorted(Path(campaign_dir).glob("runs/*/events.parquet")):
        ev = pd.read_parquet(path, columns=["t_s", "glider_id", "kind", "to_state"])
        tel = pd.read_parquet(
            path.with_name("telemetry.parquet"),
            columns=["t_s", "glider_id", "x_m", "y_m", "airborne"],
        )
        near, total = neighbours_at_lift(ev, tel, radius_m)
        rows.append((*_run_key(path.parent), near, total))
    df = pd.DataFrame(rows, columns=["strategy", "n_gliders", "near", "total"])
    if df.empty:
        return df
    g = df.groupby(["strategy", "n_gliders"])[["near", "total"]].sum()
    return (100.0 * g.near / g.total.where(g.total > 0)).unstack(0)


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


def _activity(tel: pd.DataFrame) -> pd.Series:
    """The coverage task while following coverage, else the soaring state."""
    cov = tel.state == "follow_coverage"
    return tel.state.where(~cov, "cover:" + tel.task.astype(str))


def detection_rates(campaign_dir: str) -> pd.DataFrame:
    """Per strategy (all runs) and activity: share of the glider-time airborne, and the targets
    a glider detects for the first time per hour spent in it (one glider's new targets, so
    what another glider saw first still counts): how productive each way of flying is."""
    rows = []
    for path in sorted(Path(campaign_dir).glob("runs/*/telemetry.parquet")):
        tel = pd.read_parquet(path, columns=["t_s", "glider_id", "state", "task", "airborne"])
        tel = tel[tel.airborne].copy()
        tel["activity"] = _activity(tel)
        det = pd.read_parquet(path.with_name("detections.parquet"))
        first = det.groupby(["glider_id", "target_id"]).t_s.min().reset_index()
        first["t_s"] = np.floor(first.t_s)  # the 1-Hz telemetry row of that second
        hit = first.merge(tel[["t_s", "glider_id", "activity"]], on=["t_s", "glider_id"])
        seconds = tel.groupby("activity").size()
        new = hit.groupby("activity").size().reindex(seconds.index, fill_value=0)
        strategy = _run_key(path.parent)[0]
        for act in seconds.index:
            rows.append((strategy, act, int(seconds[act]), int(new[act])))
    df = pd.DataFrame(rows, columns=["strategy", "activity", "seconds", "new"])
    if df.empty:
        return df
    g = df.groupby(["strategy", "activity"])[["seconds", "new"]].sum()
    g["share_pct"] = 100.0 * g.seconds / g.groupby(level=0).seconds.transform("sum")
    g["per_hour"] = 3600.0 * g.new / g.seconds
    return g


def _ratio(a: float, b: float, d: int) -> str:
    """a / b, or "-" when b is zero (nothing to compare with)."""
    return "-" if b == 0 or pd.isna(b) else f"{a / b:.{d}f}"


def _fmt(x: float, d: int = 1) -> str:
    return "-" if pd.isna(x) else f"{x:.{d}f}"


def _titled(out: list[str], title: str) -> None:
    """Append a section title between blank lines."""
    out += ["", title, ""]


def _fleet_grid(out: list[str], title: str, frame: pd.DataFrame, digits: int) -> None:
    """Append a fleet-size x strategy table (rows: fleet sizes, columns: strategies)."""
    if frame.empty:
        return
    cols = [c for c in strategy_order(frame.columns)]
    out += ["", title, "", "| gliders | " + " | ".join(cols) + " |", "|---:|" + "---:|" * len(cols)]
    for n, r in frame.iterrows():
        out.append(f"| {n} | " + " | ".join(_fmt(r[c], digits) for c in cols) + " |")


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
    same = targets_same_worlds(runs)
    if not same.empty:
        _titled(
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
    pairs = [(p, x) for p in PROPOSED for x in BASELINES if p in strategies and x in strategies]
    if pairs:
        _titled(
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
                f"| {p} | {x} | {_fmt(c, 2)} | [{_fmt(clo, 2)}, {_fmt(chi, 2)}] | {_fmt(m, 2)}"
                f" | [{_fmt(mlo, 2)}, {_fmt(mhi, 2)}] |"
            )
        out.append("")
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
    causes = not_found_causes(campaign_dir)
    if not causes.empty:
        _titled(
            out,
            "**Mapped lifts not found, from the truth**: at the glider's arrival, its thermal"
            " had died, or was still alive there (median life left), or none was near",
        )
        kinds = [c for c in ("died first", "alive there", "none near") if c in causes.columns]
        out.append("| strategy | " + " | ".join(kinds) + " | median life left (s) |")
        out.append("|---|" + "---:|" * (len(kinds) + 1))
        for name, r in causes.iterrows():
            out.append(
                f"| {name} | "
                + " | ".join(str(int(r[c])) for c in kinds)
                + f" | {_fmt(r.median_life_left_s, 0)} |"
            )
    enc = encounters(campaign_dir)
    if not enc.empty:
        _titled(
            out,
            "**Lift met at all** (from the truth: airborne and not already circling, the glider"
            " enters lift above 0.5 m/s; detected = a lift state within 30 s)",
        )
        out.append(
            "| strategy | glider-hours | encounters | per glider-hour | detected % | on motor % |"
        )
        out.append("|---|---:|---:|---:|---:|---:|")
        for name, r in enc.iterrows():
            out.append(
                f"| {name} | {r.hours:.1f} | {int(r.encounters)} | {_fmt(r.per_glider_hour, 2)}"
                f" | {_fmt(r.detected_pct, 0)} | {_fmt(r.on_motor_pct, 0)} |"
            )
    _fleet_grid(
        out,
        "**Targets seen twice**: targets summed over a fleet's gliders / its unique targets"
        " (mean over seeds; 1 = no target seen by two gliders)",
        redundancy(runs, gliders),
        2,
    )
    rates = detection_rates(campaign_dir)
    if not rates.empty:
        main_acts = rates[rates.share_pct >= 1.0].index.get_level_values(1).unique()
        acts = sorted(main_acts, key=lambda a: -rates.xs(a, level=1).share_pct.sum())
        cols = [c for c in strategy_order(rates.index.get_level_values(0).unique())]
        _titled(
            out,
            "**New targets per hour by activity** (all runs; a glider's own first detections"
            " per hour in the activity, then its % of the time airborne)",
        )
        out.append("| activity | " + " | ".join(cols) + " |")
        out.append("|---|" + "---:|" * len(cols))
        for a in acts:
            cells = []
            for c in cols:
                r = rates.loc[(c, a)] if (c, a) in rates.index else None
                cells.append("-" if r is None else f"{r.per_hour:.1f} ({r.share_pct:.0f} %)")
            out.append(f"| {a} | " + " | ".join(cells) + " |")
    near = lift_neighbours(campaign_dir)
    _fleet_grid(
        out,
        "**Others within Delta_map when lift is met**, % of the other airborne gliders"
        " within 1.5 km of a glider at its first turn (who a shared lift could serve)",
        near.drop(columns="oracle", errors="ignore"),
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
