"""Where a fleet's camera time goes, and why it sees the targets it sees, from run folders.

A target is seen when it lies inside a glider's footprint during its life, so the count of
targets a fleet sees is set by how much *fresh* ground it puts under its cameras: ground not
seen within the last mean target life. For each run this prints

- the glider-hours airborne and the share of them in each state family (coverage, exploring,
  going to a mapped lift, soaring, engine, other);
- the swept rate: footprint diameter times ground speed, km2 per airborne glider-hour (what
  the cameras would gain if no ground were seen twice);
- the fresh rate: the ground that entered a footprint after going unseen for the mean target
  life, km2 per airborne glider-hour, and its share of the swept rate (the rest is ground seen
  again too soon: circling, turns, overlapping lanes); the share of the ground under a
  camera that is under two or more at the same moment (gliders abreast); the median time
  between two looks at a cell (looks more than 60 s apart: a footprint's own passage
  excluded);
- the mean fraction of the region seen within the last mean target life (the chance a target
  alive now has been under a camera), and the unique targets seen.

Computed on a 25 m grid of the region from the telemetry's true positions and footprint radii.

    python tools/coverage_budget.py CAMPAIGN_OR_RUN_DIR... [--cell-m 25]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

from skysurf.runfolder import RunFolder, run_dirs

FAMILIES = {
    "follow_coverage": "coverage",
    "explore": "explore",
    "go_to_mapped_lift": "to_lift",
    "searching_orbit": "to_lift",
    "first_turn": "soaring",
    "exploit": "soaring",
    "chase_lift": "soaring",
    "engine": "engine",
}


def _disk(radius_cells: int) -> tuple[np.ndarray, np.ndarray]:
    r = np.arange(-radius_cells, radius_cells + 1)
    dx, dy = np.meshgrid(r, r, indexing="ij")
    keep = dx**2 + dy**2 <= radius_cells**2
    return dx[keep], dy[keep]


def budget(run_dir: Path, cell_m: float = 25.0) -> dict:
    """The coverage budget of one run (see the module's docstring)."""
    run = RunFolder.open(run_dir)
    tel = run.telemetry[run.telemetry.airborne].sort_values(["t_s", "glider_id"])
    x0, y0, x1, y1 = run.roi_bounds()
    nx, ny = int(np.ceil((x1 - x0) / cell_m)), int(np.ceil((y1 - y0) / cell_m))
    targets = run.targets
    life_s = float(targets.life_s.mean()) if len(targets) else 1080.0
    last = np.full((nx, ny), -np.inf)
    times = np.sort(tel.t_s.unique())
    dt_s = float(np.median(np.diff(times))) if len(times) > 1 else 1.0
    fresh_cells = 0
    gaps: list[np.ndarray] = []  # a cell's time since its last look, when looked at again
    looks = shared = 0  # cell-ticks under a footprint, and those under two or more at once
    fresh_frac = []
    disks: dict[int, tuple[np.ndarray, np.ndarray]] = {}
    for t, rows in tel.groupby("t_s", sort=True):
        now = []
        for x, y, r in zip(rows.x_m, rows.y_m, rows.footprint_radius_m, strict=True):
            rc = round(float(r) / cell_m)
            dx, dy = disks.setdefault(rc, _disk(rc))
            i, j = int((x - x0) / cell_m) + dx, int((y - y0) / cell_m) + dy
            ok = (i >= 0) & (i < nx) & (j >= 0) & (j < ny)
            i, j = i[ok], j[ok]
            stale = last[i, j] < t - life_s
            fresh_cells += int(np.count_nonzero(stale))
            gap = t - last[i, j]
            gaps.append(gap[np.isfinite(gap) & (gap > 60.0)])
            last[i, j] = t
            now.append(i * ny + j)
        if now:
            _, n = np.unique(np.concatenate(now), return_counts=True)
            looks += int(n.sum())
            shared += int(n[n > 1].sum())
        if int(t) % 60 == 0:
            fresh_frac.append(float(np.mean(last >= t - life_s)))
    hours = len(tel) * dt_s / 3600.0
    vx = tel.groupby("glider_id").x_m.diff() / dt_s
    vy = tel.groupby("glider_id").y_m.diff() / dt_s
    ground_mps = np.hypot(vx, vy).clip(upper=40.0).fillna(0.0)
    swept_km2 = float((2.0 * tel.footprint_radius_m * ground_mps).sum() * dt_s) / 1e6
    fresh_km2 = fresh_cells * cell_m**2 / 1e6
    share = tel.state.map(FAMILIES).fillna("other").value_counts(normalize=True)
    out = {
        "run": run_dir.name,
        "strategy": run.summary.strategy,
        "glider_h": round(hours, 2),
        **{
            f"%{k}": round(100.0 * float(share.get(k, 0.0)), 1)
            for k in sorted(set(FAMILIES.values()) | {"other"})
        },
        "swept_km2_per_h": round(swept_km2 / hours, 2),
        "fresh_km2_per_h": round(fresh_km2 / hours, 2),
        "fresh_of_swept": round(fresh_km2 / swept_km2, 3) if swept_km2 else 0.0,
        "abreast_share": round(shared / looks, 3) if looks else 0.0,
        "relook_median_s": round(float(np.median(np.concatenate(gaps))), 0) if gaps else 0.0,
        "seen_recently": round(float(np.mean(fresh_frac)), 3) if fresh_frac else 0.0,
        "footprint_m": round(float(tel.footprint_radius_m.mean()), 1),
        "targets": int(run.detections.target_id.nunique()),
    }
    return out


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--cell-m", type=float, default=25.0)
    a = ap.parse_args(argv)
    df = pd.DataFrame([budget(d, a.cell_m) for d in run_dirs(a.dirs)])
    pd.set_option("display.width", 250)
    print(df.to_string(index=False))
    print()
    print(df.drop(columns="run").groupby("strategy").mean().round(3).to_string())


if __name__ == "__main__":
    main()
