"""Figures of what was mapped and seen: the lift maps, the thermals' lifecycles, the coverage."""

from __future__ import annotations

import math

import matplotlib as mpl
import numpy as np
import pandas as pd
from matplotlib.colors import LogNorm, Normalize, to_rgba
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from skysurf.analysis.figure_kit import (
    alive_in_mission,
    entered_thermals,
    figure_title,
    glider_colour,
    new_figure,
    no_data,
    roi_cell_grid,
    roi_patch,
    set_roi_view,
    time_scale,
)
from skysurf.runfolder import RunFolder

# --------------------------------------------------------------------------------------------


def lift_map_grid(run: RunFolder, cell_m: float | None = None, sigma_m: float = 75.0):
    """Accumulated lift-map belief over the RoI: every snapshot's feature adds
    weight x strength_mps as a Gaussian blob (sigma ``sigma_m``) to a grid.

    Returns (values[ny, nx], (x0, x1, y0, y1) extent)."""
    x0, y0, x1, y1 = run.roi_bounds()
    if cell_m is None:
        cell_m = max(20.0, max(x1 - x0, y1 - y0) / 200.0)
    xe, ye, xc, yc, _ = roi_cell_grid(run, cell_m)
    grid = np.zeros((len(yc), len(xc)))
    m = run.maps
    if len(m):
        v = m["weight"].to_numpy(float) * m["strength_mps"].to_numpy(float)
        fx, fy = m["x_m"].to_numpy(float), m["y_m"].to_numpy(float)
        # accumulate per distinct position first (snapshots repeat the same features)
        agg = pd.DataFrame({"x": fx, "y": fy, "v": v}).groupby(["x", "y"], sort=False).v.sum()
        gx = np.exp(
            -0.5
            * ((xc[None, :] - agg.index.get_level_values(0).to_numpy()[:, None]) / sigma_m) ** 2
        )
        gy = np.exp(
            -0.5
            * ((yc[None, :] - agg.index.get_level_values(1).to_numpy()[:, None]) / sigma_m) ** 2
        )
        grid = np.einsum("k,ky,kx->yx", agg.to_numpy(), gy, gx)
    return grid, (xe[0], xe[-1], ye[0], ye[-1])


def lift_map_figure(run: RunFolder) -> Figure:
    """Heat map of the gliders' lift maps summed over the once-a-minute snapshots, with the
    mapped feature positions, faint tracks and the true thermals that were entered."""
    x0, y0, x1, y1 = run.roi_bounds()
    aspect = (y1 - y0) / max(x1 - x0, 1e-9)
    fig = new_figure((9.5, max(4.5, min(9.0, 7.5 * aspect + 0.8))))
    ax = fig.add_subplot()
    grid, extent = lift_map_grid(run)
    vmax = float(grid.max()) if grid.size else 0.0
    masked = np.ma.masked_less_equal(grid, 0.02 * vmax if vmax > 0 else 0.0)
    cmap = mpl.colormaps["YlOrRd"].with_extremes(bad="#f4f4f4")
    im = ax.imshow(
        masked,
        origin="lower",
        extent=extent,
        cmap=cmap,
        vmin=0.0,
        vmax=vmax if vmax > 0 else 1.0,
        interpolation="nearest",
        zorder=0,
        gid="liftmap",
    )
    fig.colorbar(im, ax=ax, shrink=0.8, label="Σ weight × strength over snapshots (m/s)")
    for gid in run.glider_ids:
        tr = run.track(gid)
        ax.plot(tr["x_m"], tr["y_m"], color="0.45", lw=0.4, alpha=0.5, zorder=1)
    m = run.maps
    if len(m):
        last = m.sort_values("t_s").groupby(["glider_id", "feature_id"], sort=False).tail(1)
        for g, sub in last.groupby("glider_id"):
            ax.scatter(
                sub["x_m"],
                sub["y_m"],
                marker="P",
                s=70,
                color=glider_colour(int(g)),
                edgecolors="white",
                linewidths=0.8,
                zorder=5,
                label=f"G{int(g)} mapped features",
            )
    else:
        no_data(ax, "no lift features were mapped in this run")
    ent = entered_thermals(run)
    th = run.thermals
    if len(ent):
        th = th[th["id"].astype(int).isin(set(ent["thermal_id"].astype(int)))]
        for t in th.itertuples(index=False):
            ax.add_patch(
                Circle(
                    (t.x_m, t.y_m), t.radius_m, fill=False, ec="black", lw=0.9, ls="--", zorder=4
                )
            )
        ax.plot([], [], ls="--", color="black", lw=0.9, label="true thermal entered")
    ax.add_patch(roi_patch(run))
    set_roi_view(ax, run)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    ax.set_title(figure_title(run, "Lift map (accumulated)"), fontsize=10)
    return fig


# --------------------------------------------------------------------------------------------
# (e) thermal lifecycle strip
# --------------------------------------------------------------------------------------------


def thermal_lifecycle_figure(run: RunFolder) -> Figure:
    """One bar per thermal alive during the mission, birth to death, coloured by core
    strength, in birth order; entered thermals outlined (and their labels bold), their
    entries marked per glider. Time outside the mission is shaded grey."""
    th = alive_in_mission(run.thermals, run.duration_s).sort_values("birth_s", kind="stable")
    n = len(th)
    fig = new_figure((11.0, max(3.2, min(8.5, 1.8 + 0.16 * n))))
    ax = fig.add_subplot()
    scale, tlabel = time_scale(run.duration_s)
    t_end = run.duration_s / scale
    ax.set_xlabel(tlabel)
    ax.set_title(
        figure_title(run, f"Thermal lifecycles ({n} alive during the mission)"), fontsize=10
    )
    if n == 0:
        ax.set_xlim(0.0, t_end)
        no_data(ax, "no thermal was alive during the mission")
        ax.set_yticks([])
        return fig
    ent = entered_thermals(run)
    entered = set(ent["thermal_id"].astype(int)) if len(ent) else set()
    smax = float(th["strength_mps"].max())
    norm = Normalize(vmin=0.0, vmax=max(smax, 1e-9))
    cmap = mpl.colormaps["viridis"]
    ids = th["id"].astype(int).to_numpy()
    row = {tid: k for k, tid in enumerate(ids)}
    birth = th["birth_s"].to_numpy(float) / scale
    life = th["life_s"].to_numpy(float) / scale
    colours = cmap(norm(th["strength_mps"].to_numpy(float)))
    is_ent = np.array([tid in entered for tid in ids])
    ax.barh(
        np.arange(n),
        life,
        left=birth,
        height=0.8 if n <= 150 else 1.0,
        color=colours,
        edgecolor=np.where(is_ent, "black", "none"),
        linewidth=np.where(is_ent, 1.2, 0.0),
        gid="thermal-bars",
    )
    for gid in run.glider_ids:
        sub = ent[(ent["glider_id"] == gid) & ent["thermal_id"].astype(int).isin(row)]
        if len(sub) == 0:
            continue
        ax.scatter(
            sub["t_s"].to_numpy(float) / scale,
            [row[int(i)] for i in sub["thermal_id"]],
            marker="v",
            s=40,
            color=glider_colour(gid),
            edgecolor="black",
            linewidths=0.6,
            zorder=5,
            label=f"G{gid} entered",
        )
    lo = min(0.0, float(birth.min()))
    hi = max(t_end, float((birth + life).max()))
    span = hi - lo
    ax.set_xlim(lo - 0.01 * span, hi + 0.01 * span)
    for a, b in ((lo - span, 0.0), (t_end, hi + span)):
        ax.axvspan(a, b, color="0.85", alpha=0.6, lw=0, zorder=0)
    ax.axvline(0.0, color="0.3", lw=0.8)
    ax.axvline(t_end, color="0.3", lw=0.8)
    ax.set_ylim(n - 0.5, -0.5)
    if n <= 40:
        ax.set_yticks(np.arange(n), [f"#{i}" for i in ids], fontsize=7)
        for lab, e in zip(ax.get_yticklabels(), is_ent, strict=True):
            if e:
                lab.set_fontweight("bold")
    else:
        ax.set_yticks([])
        prev, dy = -n, 0
        for k in np.flatnonzero(is_ent):
            dy = (0 if dy else 8) if k - prev < n / 40 else 0  # stagger close neighbours
            prev = k
            ax.annotate(
                f"#{ids[k]}",
                (birth[k] + life[k], k),
                xytext=(3, dy),
                textcoords="offset points",
                va="center",
                fontsize=7,
            )
    ax.set_ylabel("thermal (in birth order)")
    ax.grid(True, axis="x", alpha=0.3)
    fig.colorbar(
        mpl.cm.ScalarMappable(norm=norm, cmap=cmap), ax=ax, label="core strength (m/s)", shrink=0.9
    )
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="lower left", fontsize=8, framealpha=0.9)
    return fig


# --------------------------------------------------------------------------------------------
# (f) coverage and detections
# --------------------------------------------------------------------------------------------


def coverage_grid(run: RunFolder, cell_m: float = 50.0):
    """Seconds each RoI cell spent inside some camera footprint (1 Hz telemetry: one row is
    one second; overlapping gliders count twice). NaN outside the RoI.

    Returns (seconds[ny, nx], (x0, x1, y0, y1) extent, covered fraction of the RoI cells)."""
    xe, ye, xc, yc, inside = roi_cell_grid(run, cell_m)
    counts = np.zeros(inside.shape)
    tel = run.telemetry
    if len(tel):
        if "airborne" in tel.columns:
            tel = tel[tel["airborne"].astype(bool)]
        xs = tel["x_m"].to_numpy(float)
        ys = tel["y_m"].to_numpy(float)
        rs = tel["footprint_radius_m"].to_numpy(float)
        x0, y0 = xe[0], ye[0]
        nx, ny = len(xc), len(yc)
        for x, y, r in zip(xs, ys, rs, strict=True):
            if not (r > 0.0 and math.isfinite(x) and math.isfinite(y)):
                continue
            i0 = max(0, int((x - r - x0) // cell_m))
            i1 = min(nx, int((x + r - x0) // cell_m) + 1)
            j0 = max(0, int((y - r - y0) // cell_m))
            j1 = min(ny, int((y + r - y0) // cell_m) + 1)
            if i0 >= i1 or j0 >= j1:
                continue
            dx = xc[i0:i1] - x
            dy = yc[j0:j1] - y
            counts[j0:j1, i0:i1] += (dy[:, None] ** 2 + dx[None, :] ** 2) <= r * r
    counts[~inside] = np.nan
    frac = float(np.count_nonzero(counts[inside] > 0) / max(1, np.count_nonzero(inside)))
    return counts, (xe[0], xe[-1], ye[0], ye[-1]), frac


def coverage_figure(run: RunFolder) -> Figure:
    """Cells of a 50 m grid seen by some camera footprint (time in view, log scale), with the
    targets alive during the mission: detected ones marked, undetected ones faint."""
    x0, y0, x1, y1 = run.roi_bounds()
    cell = max(50.0, max(x1 - x0, y1 - y0) / 300.0)
    aspect = (y1 - y0) / max(x1 - x0, 1e-9)
    fig = new_figure((9.5, max(4.5, min(9.0, 7.5 * aspect + 0.8))))
    ax = fig.add_subplot()
    counts, extent, frac = coverage_grid(run, cell)
    finite = counts[np.isfinite(counts)]
    vmax = max(2.0, float(finite.max()) if finite.size else 2.0)
    cmap = mpl.colormaps["Blues"].with_extremes(under="#eeeeee", bad=(1, 1, 1, 0))
    im = ax.imshow(
        counts,
        origin="lower",
        extent=extent,
        cmap=cmap,
        norm=LogNorm(vmin=1.0, vmax=vmax),
        interpolation="nearest",
        zorder=0,
        gid="coverage",
    )
    fig.colorbar(im, ax=ax, shrink=0.8, extend="min", label=f"time in view per {cell:g} m cell (s)")
    targets = alive_in_mission(run.targets, run.duration_s)
    seen = set(run.detections["target_id"].astype(int)) if len(run.detections) else set()
    det = targets[targets["id"].astype(int).isin(seen)]
    miss = targets[~targets["id"].astype(int).isin(seen)]
    ax.scatter(
        miss["x_m"],
        miss["y_m"],
        s=14,
        marker="o",
        facecolors="none",
        edgecolors=to_rgba("0.35", 0.45),
        linewidths=0.7,
        zorder=3,
        label=f"target not detected ({len(miss)})",
    )
    ax.scatter(
        det["x_m"],
        det["y_m"],
        s=26,
        marker="o",
        color="crimson",
        edgecolors="black",
        linewidths=0.5,
        zorder=4,
        label=f"target detected ({len(det)})",
    )
    ax.add_patch(roi_patch(run))
    set_roi_view(ax, run)
    ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    ax.set_title(
        figure_title(run, f"Camera coverage {100 * frac:.0f} % of the RoI; targets"), fontsize=10
    )
    if len(targets) == 0:
        ax.text(
            0.02, 0.02, "no targets in this run", transform=ax.transAxes, fontsize=9, color="0.3"
        )
    return fig


# --------------------------------------------------------------------------------------------
# Registry
