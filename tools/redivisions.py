"""How often the manager re-divided the region because a glider fell silent, per run.

The manager declares a glider lost after `[soaring] manager_silence_s` of silence and
re-divides the region among the others; when the glider is heard again it re-divides once
more. Each re-division is logged as one `assignment` event per glider, at one time, whose
reason says "lost (silent ...)" or "heard again". For each run this counts the re-divisions of
each kind (distinct times), beside the run's unique targets and the share of the mission its
fleet's radio network was connected; then the means per strategy and fleet size. Used for
docs/results.md, "The paper-scale campaign".

With ``--timeouts`` it replays instead the leader's hearing on each run's own tracks (its
radio component each telemetry second, the leader from the `leader` events) and counts, for
each timeout, the spells in which a flying glider went unheard by the leader for longer than
that: the false losses a manager with that timeout would have declared on those tracks
(docs/reliability.md, "Why the timeout is 600 s").

    python tools/redivisions.py CAMPAIGN_OR_RUN_DIR... [--timeouts 30,120,300,600,900]
"""

from __future__ import annotations

import sys

import numpy as np
import pandas as pd

from skysurf.runfolder import RunFolder, run_dirs
from skysurf.sensors import radio


def redivisions(run: RunFolder) -> dict:
    """One run's counts (see the module docstring)."""
    ev = run.events
    a = ev[ev.kind == "assignment"]
    lost = a[a.reason.str.contains("lost (silent", regex=False)]
    heard = a[a.reason.str.contains("heard again", regex=False)]
    s = run.summary
    return {
        "strategy": s.strategy,
        "gliders": s.n_gliders,
        "seed": s.seed,
        "losses": lost.t_s.nunique(),
        "rejoins": heard.t_s.nunique(),
        "targets": s.targets_detected_unique,
        "connected_frac": s.constraints.network_connected_frac,
    }


def false_losses(run: RunFolder, timeouts_s: list[float]) -> dict:
    """One run's false losses per timeout (see the module docstring)."""
    tel = run.telemetry[run.telemetry.airborne]
    xyz = tel.pivot(index="t_s", columns="glider_id", values=["x_m", "y_m", "alt_m"])
    ids = list(xyz["x_m"].columns)
    leaders = run.events[run.events.kind == "leader"][["t_s", "glider_id"]].to_numpy()
    range_m = run.scenario.soaring.radio_range_m
    heard = np.zeros(len(ids))
    silent = {t: np.zeros(len(ids), bool) for t in timeouts_s}
    counts = dict.fromkeys(timeouts_s, 0)
    k = 0
    cols = (xyz[c].to_numpy() for c in ("x_m", "y_m", "alt_m"))
    for t_s, x, y, z in zip(xyz.index, *cols, strict=True):
        while k + 1 < len(leaders) and leaders[k + 1][0] <= t_s:
            k += 1
        flying = [i for i in range(len(ids)) if not np.isnan(x[i])]
        pos = [(x[i], y[i], z[i]) for i in flying]
        labels = dict(zip(flying, radio.components(pos, range_m), strict=True))
        lead = ids.index(int(leaders[k][1])) if len(leaders) else None
        if lead in labels:
            for i in flying:
                if labels[i] == labels[lead]:
                    heard[i] = t_s
        for t, spell in silent.items():
            for i in flying:
                unheard = t_s - heard[i] > t
                counts[t] += int(unheard and not spell[i])
                spell[i] = unheard
    s = run.summary
    return {"strategy": s.strategy, "gliders": s.n_gliders, "seed": s.seed, **counts}


def main(argv: list[str]) -> int:
    timeouts = None
    if "--timeouts" in argv:
        i = argv.index("--timeouts")
        timeouts = [float(v) for v in argv[i + 1].split(",")]
        argv = argv[:i] + argv[i + 2 :]
    if not argv:
        print(__doc__.strip().splitlines()[-1].strip(), file=sys.stderr)
        return 2
    if timeouts is not None:
        t = pd.DataFrame([false_losses(RunFolder.open(d), timeouts) for d in run_dirs(argv)])
        print(t.groupby(["strategy", "gliders"])[timeouts].mean().round(1).to_string())
        return 0
    rows = [redivisions(RunFolder.open(d)) for d in run_dirs(argv)]
    t = pd.DataFrame(rows)
    means = t.groupby(["strategy", "gliders"])[["losses", "rejoins", "targets", "connected_frac"]]
    print(means.mean().round(2).reset_index().to_string(index=False))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
