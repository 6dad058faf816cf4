"""How a campaign's gliders met and used lift, from its run folders and the truth in them.

The flights to a mapped lift and how each ended (and, for a lift not found, whether its
thermal had died first); how often a glider flies into usable lift at all and detects it;
how many others are near enough to use a lift one of them shares; and how many new targets
an hour each way of flying finds. Every table reads the run folders through
:class:`~skysurf.runfolder.RunFolder`; :mod:`skysurf.experiments.vs_paper` prints them.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pandas as pd

from skysurf.experiments.markdown import fmt, titled
from skysurf.experiments.tables import strategy_order
from skysurf.interfaces.states import SOARING
from skysurf.runfolder import RunFolder, names


def _runs(campaign_dir: str | Path, name: str) -> Iterator[RunFolder]:
    """Each run folder of a campaign that holds the file ``name``, in name order."""
    for path in sorted(Path(campaign_dir).glob(f"runs/*/{name}")):
        yield RunFolder.open(path.parent, finished=False)


LIFT_STATES = tuple(sorted(s.value for s in SOARING))  # first turn, exploit, chase lift


def _frame_time(t_s: float, period_s: float) -> float:
    """The time of the telemetry row at or before ``t_s`` (rows every ``period_s``)."""
    return float(math.floor(t_s / period_s) * period_s)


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


def _legs(ev: pd.DataFrame):
    """Every go_to_mapped_lift leg of one run's events: (glider id, its outcome, the time it
    ended)."""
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
    for run in _runs(campaign_dir, names.EVENTS):
        strategy = _run_key(run.path)[0]
        rows += [(strategy, outcome) for _, outcome, _ in _legs(run.events)]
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
    for run in _runs(campaign_dir, names.EVENTS):
        world = run.world
        tel = run.telemetry[["t_s", "glider_id", "x_m", "y_m"]].set_index(["t_s", "glider_id"])
        strategy = _run_key(run.path)[0]
        for g, outcome, t_end in _legs(run.events):
            key = (_frame_time(t_end, run.telemetry_period_s), g)  # the row of the arrival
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


def fresh_encounters(tel: pd.DataFrame, lift_mps: float, window_s: float = 30.0) -> dict:
    """Thermal encounters from the truth in one run's telemetry: a glider airborne and not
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
    for run in _runs(campaign_dir, names.TELEMETRY):
        tel = run.telemetry[["t_s", "glider_id", "airborne", "lift_true_mps", "state"]]
        strategy = _run_key(run.path)[0]
        hours = float(tel.airborne.sum()) * run.telemetry_period_s / 3600.0
        rows.append({"strategy": strategy, "hours": hours, **fresh_encounters(tel, lift_mps)})
    df = pd.DataFrame(rows)
    if df.empty:
        return df
    g = df.groupby("strategy")[["hours", "encounters", "detected", "on_motor"]].sum()
    g["per_glider_hour"] = g.encounters / g.hours
    g["detected_pct"] = 100.0 * g.detected / g.encounters.where(g.encounters > 0)
    g["on_motor_pct"] = 100.0 * g.on_motor / g.encounters.where(g.encounters > 0)
    return g.loc[[s for s in strategy_order(g.index)]]


def neighbours_at_lift(
    ev: pd.DataFrame, tel: pd.DataFrame, radius_m: float, period_s: float = 1.0
) -> tuple[int, int]:
    """At every first turn (lift met) of one run: how many of the other airborne gliders were
    within ``radius_m`` (could use that lift if it were shared), and how many there were.
    ``period_s`` is the telemetry's row period."""
    turns = ev[(ev.kind == "state") & (ev.to_state == "first_turn")]
    air = tel[tel.airborne]
    frames = {t: d for t, d in air.groupby("t_s")}
    near = total = 0
    for _, e in turns.iterrows():
        d = frames.get(_frame_time(e.t_s, period_s))  # the telemetry frame of that moment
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
    for run in _runs(campaign_dir, names.EVENTS):
        tel = run.telemetry[["t_s", "glider_id", "x_m", "y_m", "airborne"]]
        near, total = neighbours_at_lift(run.events, tel, radius_m, run.telemetry_period_s)
        rows.append((*_run_key(run.path), near, total))
    df = pd.DataFrame(rows, columns=["strategy", "n_gliders", "near", "total"])
    if df.empty:
        return df
    g = df.groupby(["strategy", "n_gliders"])[["near", "total"]].sum()
    return (100.0 * g.near / g.total.where(g.total > 0)).unstack(0)


def _activity(tel: pd.DataFrame) -> pd.Series:
    """The coverage task while following coverage, else the soaring state."""
    cov = tel.state == "follow_coverage"
    return tel.state.where(~cov, "cover:" + tel.task.astype(str))


def detection_rates(campaign_dir: str) -> pd.DataFrame:
    """Per strategy (all runs) and activity: share of the glider-time airborne, and the targets
    a glider detects for the first time per hour spent in it (one glider's new targets, so
    what another glider saw first still counts): how productive each way of flying is."""
    rows = []
    for run in _runs(campaign_dir, names.TELEMETRY):
        tel = run.telemetry[["t_s", "glider_id", "state", "task", "airborne"]]
        tel = tel[tel.airborne].copy()
        tel["activity"] = _activity(tel)
        det = run.detections
        first = det.groupby(["glider_id", "target_id"]).t_s.min().reset_index()
        period_s = run.telemetry_period_s
        first["t_s"] = np.floor(first.t_s / period_s) * period_s  # the row of that moment
        hit = first.merge(tel[["t_s", "glider_id", "activity"]], on=["t_s", "glider_id"])
        seconds = tel.groupby("activity").size() * period_s
        new = hit.groupby("activity").size().reindex(seconds.index, fill_value=0)
        strategy = _run_key(run.path)[0]
        for act in seconds.index:
            rows.append((strategy, act, float(seconds[act]), int(new[act])))
    df = pd.DataFrame(rows, columns=["strategy", "activity", "seconds", "new"])
    if df.empty:
        return df
    g = df.groupby(["strategy", "activity"])[["seconds", "new"]].sum()
    g["share_pct"] = 100.0 * g.seconds / g.groupby(level=0).seconds.transform("sum")
    g["per_hour"] = 3600.0 * g.new / g.seconds
    return g


# ---- the Markdown tables of skysurf.experiments.vs_paper ----------------------------------


def mapped_lift_tables(out: list[str], campaign_dir: str) -> None:
    """How the flights to a mapped lift ended, and why the lifts not found were not."""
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
        titled(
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
                + f" | {fmt(r.median_life_left_s, 0)} |"
            )


def lift_met_table(out: list[str], campaign_dir: str) -> None:
    enc = encounters(campaign_dir)
    if enc.empty:
        return
    titled(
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
            f"| {name} | {r.hours:.1f} | {int(r.encounters)} | {fmt(r.per_glider_hour, 2)}"
            f" | {fmt(r.detected_pct, 0)} | {fmt(r.on_motor_pct, 0)} |"
        )


def new_targets_table(out: list[str], campaign_dir: str) -> None:
    rates = detection_rates(campaign_dir)
    if rates.empty:
        return
    main_acts = rates[rates.share_pct >= 1.0].index.get_level_values(1).unique()
    acts = sorted(main_acts, key=lambda a: -rates.xs(a, level=1).share_pct.sum())
    cols = strategy_order(rates.index.get_level_values(0).unique())
    titled(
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
