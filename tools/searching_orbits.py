"""Searching orbits that end "no lift", from the truth: did the glider cross live lift above
1 m/s in the orbit, and was a glider passing within 120 m in the stacking band (50 m) then
(the first-turn passing rule)? Per strategy, over a campaign folder's run folders.

    python tools/searching_orbits.py CAMPAIGN_DIR
"""

import glob
import os
import sys

import numpy as np
import pandas as pd

rows = []
for d in sorted(glob.glob(os.path.join(sys.argv[1], "runs", "*"))):
    ev = pd.read_parquet(d + "/events.parquet")
    tel = pd.read_parquet(d + "/telemetry.parquet")
    th = pd.read_parquet(d + "/world.parquet")
    th = th[th.kind == "thermal"]
    st = ev[ev.kind == "state"].sort_values(["glider_id", "t_s"], kind="stable")
    by_t = tel.set_index(["t_s", "glider_id"])
    for g, gs in st.groupby("glider_id"):
        to, ts, why = gs.to_state.tolist(), gs.t_s.tolist(), gs.reason.tolist()
        for i, s in enumerate(to[:-1]):
            if s != "searching_orbit":
                continue
            t0, t1 = ts[i], ts[i + 1]
            seg = tel[(tel.glider_id == g) & (tel.t_s >= t0) & (tel.t_s <= t1)]
            lifty = seg[seg.lift_true_mps > 1.0]
            blocked = False
            for _, r in lifty.iterrows():
                o = tel[(tel.t_s == r.t_s) & (tel.glider_id != g) & (tel.airborne)]
                near = (np.hypot(o.x_m - r.x_m, o.y_m - r.y_m) < 120) & (
                    (o.alt_m - r.alt_m).abs() < 50
                )
                blocked |= bool(near.any())
            rows.append(
                dict(
                    run=os.path.basename(d),
                    g=g,
                    t0=t0,
                    next=to[i + 1],
                    why=why[i + 1],
                    crossed_lift=len(lifty) > 0,
                    max_lift=seg.lift_true_mps.max(),
                    blocked=blocked,
                )
            )
df = pd.DataFrame(rows)
df["strategy"] = df.run.str[2:].str.rsplit("_g", n=1).str[0]
nolift = df[df.why.str.startswith("searching orbit done")]
print("searching orbits:", len(df), " ended 'no lift':", len(nolift))
print(nolift.groupby(["strategy", "crossed_lift", "blocked"]).size().to_string())
print(df.groupby("strategy").size().to_string())
