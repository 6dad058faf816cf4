"""How often the manager re-divided the region because a glider fell silent, per run.

The manager declares a glider lost after `[soaring] manager_silence_s` of silence and
re-divides the region among the others; when the glider is heard again it re-divides once
more. Each re-division is logged as one `assignment` event per glider, at one time, whose
reason says "lost (silent ...)" or "heard again". For each run this counts the re-divisions of
each kind (distinct times), beside the run's unique targets and the share of the mission its
fleet's radio network was connected; then the means per strategy and fleet size. Used for
docs/results.md, "The paper-scale campaign".

    python tools/redivisions.py CAMPAIGN_OR_RUN_DIR...
"""

from __future__ import annotations

import sys

import pandas as pd

from skysurf.runfolder import RunFolder, run_dirs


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


def main(argv: list[str]) -> int:
    if not argv:
        print(__doc__.strip().splitlines()[-1].strip(), file=sys.stderr)
        return 2
    rows = [redivisions(RunFolder.open(d)) for d in run_dirs(argv)]
    t = pd.DataFrame(rows)
    means = t.groupby(["strategy", "gliders"])[["losses", "rejoins", "targets", "connected_frac"]]
    print(means.mean().round(2).reset_index().to_string(index=False))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
