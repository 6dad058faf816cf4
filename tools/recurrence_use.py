"""Why a learning curve looks as it does, from run folders and the truth in them.

For each run: the thermals entered (and how many at a recurring source: a birth place shared
by two or more thermals of the world table), how each flight to a mapped lift ended (the
glider's next state), and the shares of airborne time spent exploring and soaring, hour by
hour. Used for docs/results.md, "Learning on recurring sources".

    python tools/recurrence_use.py CAMPAIGN_OR_RUN_DIR...
"""

from __future__ import annotations

import sys
from collections import Counter
from pathlib import Path

import pandas as pd

from skysurf.runfolder import RunFolder, run_dirs

SOARING = ("first_turn", "exploit", "chase_lift")


def source_thermals(run: RunFolder) -> set[int]:
    """Ids of the thermals born at a place another thermal was born at too."""
    th = run.thermals
    key = list(zip(th.x_m.round(6), th.y_m.round(6), strict=True))
    count = Counter(key)
    return {int(i) for i, k in zip(th.id, key, strict=True) if count[k] >= 2}


def mapped_lift_outcomes(events: pd.DataFrame) -> Counter:
    """How each flight to a mapped lift ended: the glider's next state."""
    st = events[events.kind == "state"].sort_values(["glider_id", "t_s"], kind="stable")
    out: Counter = Counter()
    for _, g in st.groupby("glider_id"):
        nxt = g.to_state.shift(-1).fillna("end")
        out.update(nxt[g.to_state == "go_to_mapped_lift"].tolist())
    return out


def describe(run_dir: Path) -> dict:
    run = RunFolder.open(run_dir)
    src = source_thermals(run)
    ev = run.events
    ent = ev[ev.kind == "thermal_entered"]
    up = run.telemetry[run.telemetry.airborne]
    hour = (up.t_s // 3600).astype(int) + 1
    explore = up.state.eq("explore").groupby(hour).mean().round(2).tolist()
    soaring = up.state.isin(SOARING).groupby(hour).mean().round(3).tolist()
    outcomes = mapped_lift_outcomes(ev)
    return {
        "run": run_dir.name,
        "entered": len(ent),
        "at_source": int(ent.thermal_id.isin(src).sum()),
        "world_source_share": round(len(src) / max(1, len(run.thermals)), 3),
        "to_mapped_lift": sum(outcomes.values()),
        "then_lift_met": outcomes.get("first_turn", 0),
        "then_searching": outcomes.get("searching_orbit", 0),
        "search_then_lift_met": int(
            ((ev.kind == "state") & (ev.from_state == "searching_orbit"))
            .where(ev.to_state == "first_turn", False)
            .sum()
        ),
        "explore_share_by_hour": explore,
        "soaring_share_by_hour": soaring,
    }


def main(argv: list[str]) -> int:
    rows = [describe(d) for d in run_dirs(argv)]
    with pd.option_context("display.width", 250, "display.max_colwidth", 60):
        print(pd.DataFrame(rows).to_string(index=False))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
