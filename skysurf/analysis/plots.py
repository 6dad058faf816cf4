"""Figures of one finished run: pure functions of the run folder's data, never a live sim.

Every figure function takes a run folder read by :meth:`skysurf.runfolder.RunFolder.open` and
returns a :class:`matplotlib.figure.Figure` drawn on an Agg canvas
(set explicitly per figure, so importing this module leaves pyplot's global backend alone):

- :func:`tracks_figure`: tracks over the RoI coloured by soaring state, thermal footprints;
- :func:`altitude_energy_figure`: altitude and total energy per glider, shaded by state;
- :func:`battery_figure`: battery remaining with the reserve B_d and the motor-on spans;
- :func:`lift_map_figure`: heat map of the gliders' lift-map snapshots;
- :func:`thermal_lifecycle_figure`: birth-to-death bars of the thermals alive in the mission;
- :func:`coverage_figure`: camera footprint coverage with detected / missed targets.

:data:`FIGURES` lists them with a file stem, so a report (one run now, a campaign later)
can render them by name. Key artists carry a ``gid`` (``track-<id>``, ``alt-<id>``,
``energy-<id>``, ``battery-<id>``, ``liftmap``, ``coverage``, ``thermal-bars``) so that tests
and callers can find the plotted data without depending on drawing order.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass

import matplotlib as mpl
import numpy as np
import pandas as pd
import shapely
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.colors import LogNorm, Normalize, to_rgba
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch
from matplotlib.patches import Polygon as PolygonPatch

from skysurf.analysis.colours import OTHER_STATE
from skysurf.analysis.colours import STATE_COLOURS as STATE_TABLE
from skysurf.interfaces.states import SoarState
from skysurf.runfolder import RunFolder
from skysurf.units import G_MPS2

__all__ = [
    "FIGURES",
    "STATE_COLOURS",
    "FigureSpec",
    "altitude_energy_figure",
    "battery_figure",
    "coverage_figure",
    "coverage_grid",
    "glider_colour",
    "lift_map_figure",
    "lift_map_grid",
    "new_figure",
    "no_data",
    "state_spans",
    "thermal_lifecycle_figure",
    "thermals_near_tracks",
    "tracks_figure",
]

# One fixed colour per soaring state, the same in every figure and every run (by state value).
STATE_COLOURS: dict[str, str] = {s.value: c.figure for s, c in STATE_TABLE.items()}
_UNKNOWN_STATE_COLOUR = OTHER_STATE.figure
_GLIDER_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b")
_ENERGY_COLOUR = "#9b30ff"
_ROI_KW = {"fill": False, "edgecolor": "black", "linewidth": 1.2, "zorder": 4}

# --------------------------------------------------------------------------------------------
# Shared helpers
# --------------------------------------------------------------------------------------------


def new_figure(figsize: tuple[float, float]) -> Figure:
    fig = Figure(figsize=figsize, dpi=110, layout="constrained")
    FigureCanvasAgg(fig)  # the Agg backend, explicitly, for this figure only
    return fig


def glider_colour(glider_id: int) -> str:
    return _GLIDER_COLOURS[(glider_id - 1) % len(_GLIDER_COLOURS)]


def _state_colour(state: str) -> str:
    return STATE_COLOURS.get(state, _UNKNOWN_STATE_COLOUR)


def _time_scale(duration_s: float) -> tuple[float, str]:
    """Seconds per plotted time unit and the axis label."""
    return (60.0, "time (min)") if duration_s <= 3 * 3600.0 else (3600.0, "time (h)")


def _title(run: RunFolder, what: str) -> str:
    s = run.summary
    return f"{what} — {s.scenario}, {s.strategy}, seed {s.seed}, {s.n_gliders} gliders"


def _roi_patch(run: RunFolder) -> PolygonPatch:
    return PolygonPatch(np.asarray(run.scenario.region.polygon_m), closed=True, **_ROI_KW)


def _set_roi_view(ax, run: RunFolder, pad_frac: float = 0.04, extra=None) -> None:
    """Equal-aspect view of the RoI (grown to show ``extra`` = (xmin, ymin, xmax, ymax))."""
    x0, y0, x1, y1 = run.roi_bounds()
    if extra is not None:
        x0, y0 = min(x0, extra[0]), min(y0, extra[1])
        x1, y1 = max(x1, extra[2]), max(y1, extra[3])
    pad = pad_frac * max(x1 - x0, y1 - y0)
    ax.set_xlim(x0 - pad, x1 + pad)
    ax.set_ylim(y0 - pad, y1 + pad)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x east (m)")
    ax.set_ylabel("y north (m)")


def state_spans(track: pd.DataFrame) -> Iterator[tuple[str, float, float]]:
    """(state, t_start_s, t_end_s) runs of one glider's telemetry; a row holds for 1 s."""
    if track.empty:
        return
    t = track["t_s"].to_numpy(dtype=float)
    st = track["state"].astype(str).to_numpy()
    dt = np.diff(t)
    step = float(np.median(dt)) if dt.size else 1.0
    change = np.flatnonzero((st[1:] != st[:-1]) | (dt > 1.5 * step)) + 1
    starts = np.concatenate(([0], change))
    ends = np.concatenate((change, [len(t)]))
    for a, b in zip(starts, ends, strict=True):
        # a row at t stands for the second (t - step, t]
        yield st[a], t[a] - step, t[b - 1]


def _motor_spans(track: pd.DataFrame) -> list[tuple[float, float]]:
    """(t_start_s, t_end_s) spans with the motor running (throttle > 0)."""
    if track.empty:
        return []
    t = track["t_s"].to_numpy(dtype=float)
    on = track["throttle"].to_numpy(dtype=float) > 0.0
    if not on.any():
        return []
    edges = np.diff(np.concatenate(([0], on.astype(np.int8), [0])))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    return [(t[a] - 1.0, t[b]) for a, b in zip(starts, ends, strict=True)]


def _ended_early(run: RunFolder, glider_id: int) -> tuple[float, str] | None:
    """(time, status) if the glider's mission ended before the run did."""
    g = run.glider(glider_id)
    if g is None or g.ended_at_s is None or g.status == "ok":
        return None
    return float(g.ended_at_s), g.status


def _short_status(status: str) -> str:
    return {"battery_reserve": "reserve", "diverged": "diverged"}.get(status, status)


def _alive_in_mission(frame: pd.DataFrame, duration_s: float) -> pd.DataFrame:
    birth = frame["birth_s"].astype(float)
    death = birth + frame["life_s"].astype(float)
    return frame[(birth < duration_s) & (death > 0.0)]


def thermals_near_tracks(run: RunFolder, margin_m: float = 150.0) -> dict[int, float]:
    """Thermal id -> closest distance (m) of any glider to its centre while it was alive,
    for the thermals some glider came within ``radius_m + margin_m`` of."""
    out: dict[int, float] = {}
    tel = run.telemetry
    if tel.empty:
        return out
    t = tel["t_s"].to_numpy(dtype=float)
    order = np.argsort(t, kind="stable")
    ts, xs, ys = t[order], tel["x_m"].to_numpy()[order], tel["y_m"].to_numpy()[order]
    for th in _alive_in_mission(run.thermals, run.duration_s).itertuples(index=False):
        a = np.searchsorted(ts, th.birth_s, side="left")
        b = np.searchsorted(ts, th.birth_s + th.life_s, side="left")
        if b <= a:
            continue
        dmin = float(np.min(np.hypot(xs[a:b] - th.x_m, ys[a:b] - th.y_m)))
        if dmin <= th.radius_m + margin_m:
            out[int(th.id)] = dmin
    return out


def _entered_thermals(run: RunFolder) -> pd.DataFrame:
    ev = run.events
    if ev.empty:
        return ev
    ent = ev[(ev["kind"] == "thermal_entered") & (ev["thermal_id"].astype(int) >= 0)]
    return ent


def no_data(ax, text: str) -> None:
    ax.text(
        0.5,
        0.5,
        text,
        transform=ax.transAxes,
        ha="center",
        va="center",
        fontsize=11,
        color="0.3",
        bbox={"boxstyle": "round", "facecolor": "white", "edgecolor": "0.6"},
        zorder=10,
    )


def _roi_cell_grid(run: RunFolder, cell_m: float):
    """Cell edges and centres over the RoI's box and a mask of cells inside the RoI."""
    x0, y0, x1, y1 = run.roi_bounds()
    nx = max(1, math.ceil((x1 - x0) / cell_m))
    ny = max(1, math.ceil((y1 - y0) / cell_m))
    xe = x0 + cell_m * np.arange(nx + 1)
    ye = y0 + cell_m * np.arange(ny + 1)
    xc, yc = 0.5 * (xe[:-1] + xe[1:]), 0.5 * (ye[:-1] + ye[1:])
    gx, gy = np.meshgrid(xc, yc)
    inside = shapely.contains_xy(run.scenario.region.polygon, gx, gy)
    return xe, ye, xc, yc, inside


# --------------------------------------------------------------------------------------------
# (a) tracks
# --------------------------------------------------------------------------------------------


def tracks_figure(run: RunFolder) -> Figure:
    """Tracks over the RoI, one LineCollection per glider coloured by state; thermal
    footprints at their birth position (radius r_w, darker = stronger): the ones a glider
    came near are drawn, the entered ones outlined and labelled, all others faint."""
    x0, y0, x1, y1 = run.roi_bounds()
    aspect = (y1 - y0) / max(x1 - x0, 1e-9)
    fig = new_figure((10.0, max(4.5, min(9.0, 7.5 * aspect + 0.8))))
    ax = fig.add_subplot()
    tel = run.telemetry

    # thermal footprints
    thermals = _alive_in_mission(run.thermals, run.duration_s)
    near = thermals_near_tracks(run)
    entered = set(_entered_thermals(run)["thermal_id"].astype(int)) if len(run.events) else set()
    smax = max(float(thermals["strength_mps"].max()), 1e-9) if len(thermals) else 1.0
    patches, faces, edges, lws = [], [], [], []
    for th in thermals.itertuples(index=False):
        tid = int(th.id)
        patches.append(Circle((th.x_m, th.y_m), th.radius_m))
        if tid in near or tid in entered:
            alpha = 0.15 + 0.6 * float(th.strength_mps) / smax
            faces.append(to_rgba("#ff9900", alpha))
            edges.append(to_rgba("black", 0.9) if tid in entered else to_rgba("#cc6600", 0.6))
            lws.append(1.2 if tid in entered else 0.5)
        else:
            faces.append(to_rgba("#ff9900", 0.07))
            edges.append(to_rgba("#ff9900", 0.0))
            lws.append(0.0)
    if patches:
        pc = PatchCollection(patches, facecolors=faces, edgecolors=edges, linewidths=lws)
        pc.set_zorder(1)
        pc.set_gid("thermals")
        ax.add_collection(pc)
        for th in thermals[thermals["id"].astype(int).isin(entered)].itertuples(index=False):
            ax.annotate(
                f"#{int(th.id)}",
                (th.x_m + th.radius_m * 0.7, th.y_m + th.radius_m * 0.7),
                fontsize=7,
                color="0.15",
                zorder=6,
            )

    ax.add_patch(_roi_patch(run))

    # tracks
    states_seen: list[str] = []
    for gid in run.glider_ids:
        tr = run.track(gid)
        if len(tr) < 2:
            continue
        xy = tr[["x_m", "y_m"]].to_numpy(dtype=float)
        seg = np.stack([xy[:-1], xy[1:]], axis=1)
        st = tr["state"].astype(str).to_numpy()[1:]
        for s in pd.unique(st):
            if s not in states_seen:
                states_seen.append(s)
        lc = LineCollection(seg, colors=[_state_colour(s) for s in st], linewidths=1.1)
        lc.set_zorder(3)
        lc.set_gid(f"track-{gid}")
        ax.add_collection(lc)
        ax.plot(*xy[0], marker="^", ms=8, color="white", mec="black", zorder=7)
        ax.annotate(
            f"G{gid}",
            xy[0],
            xytext=(5, -12),
            textcoords="offset points",
            fontsize=8,
            fontweight="bold",
            zorder=7,
        )
        end = _ended_early(run, gid)
        ax.plot(*xy[-1], marker="X" if end else "o", ms=7, color="white", mec="black", zorder=7)
        if end:
            ax.annotate(
                f"G{gid} {_short_status(end[1])}",
                xy[-1],
                xytext=(5, 4),
                textcoords="offset points",
                fontsize=7,
                zorder=7,
            )

    extra = None
    if len(tel):
        extra = (tel.x_m.min(), tel.y_m.min(), tel.x_m.max(), tel.y_m.max())
    else:
        no_data(ax, "no telemetry")
    _set_roi_view(ax, run, extra=extra)

    order = [s.value for s in SoarState]
    states_seen.sort(key=lambda s: order.index(s) if s in order else len(order))
    handles = [Line2D([], [], color=_state_colour(s), lw=2.5, label=s) for s in states_seen]
    handles += [
        Line2D([], [], ls="", marker="^", color="white", mec="black", label="start"),
        Line2D([], [], ls="", marker="o", color="white", mec="black", label="end"),
        Patch(facecolor=to_rgba("#ff9900", 0.6), edgecolor="black", label="thermal entered"),
        Patch(facecolor=to_rgba("#ff9900", 0.4), edgecolor="#cc6600", label="thermal passed near"),
        Patch(facecolor=to_rgba("#ff9900", 0.07), label="other thermals"),
        Patch(fill=False, edgecolor="black", label="RoI"),
    ]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    ax.set_title(_title(run, "Tracks by state"), fontsize=10)
    return fig


# --------------------------------------------------------------------------------------------
# (b) altitude and total energy
# --------------------------------------------------------------------------------------------


def altitude_energy_figure(run: RunFolder) -> Figure:
    """Altitude z and total energy height E = V^2 / 2g + z per glider (one panel each),
    background shaded by state, with the Z_min / Z / Z_max lines."""
    gids = run.glider_ids or (1,)
    n = len(gids)
    fig = new_figure((11.0, 1.0 + 2.1 * n))
    axes = fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0]
    scale, tlabel = _time_scale(run.duration_s)
    so = run.scenario.soaring
    lines = (("Z_min", so.z_min_m), ("Z", so.z_m), ("Z_max", so.z_max_m))
    tel = run.telemetry
    top = so.z_max_m
    if len(tel):
        e_all = tel["tas_mps"].to_numpy(float) ** 2 / (2 * G_MPS2) + tel["alt_m"].to_numpy(float)
        top = max(top, float(np.nanmax(e_all)))
    top *= 1.06
    states_seen: set[str] = set()
    for ax, gid in zip(axes, gids, strict=True):
        tr = run.track(gid)
        by_state: dict[str, list[tuple[float, float]]] = {}
        for s, a, b in state_spans(tr):
            by_state.setdefault(s, []).append((a / scale, (b - a) / scale))
            states_seen.add(s)
        for s, spans in by_state.items():
            ax.broken_barh(
                spans,
                (0, 1),
                transform=ax.get_xaxis_transform(),
                facecolors=_state_colour(s),
                alpha=0.22,
                linewidth=0,
                zorder=0,
            )
        for name, z in lines:
            ax.axhline(z, color="0.35", lw=0.8, ls=":", zorder=1)
            ax.annotate(
                f"{name} {z:g} m",
                (1.0, z),
                xycoords=("axes fraction", "data"),
                xytext=(3, 0),
                textcoords="offset points",
                va="center",
                fontsize=7,
                color="0.3",
            )
        if len(tr):
            t = tr["t_s"].to_numpy(float) / scale
            z = tr["alt_m"].to_numpy(float)
            e = tr["tas_mps"].to_numpy(float) ** 2 / (2 * G_MPS2) + z
            ax.plot(t, e, color=_ENERGY_COLOUR, lw=2.4, alpha=0.55, gid=f"energy-{gid}")
            ax.plot(t, z, color="black", lw=1.0, label="altitude z", gid=f"alt-{gid}")
        else:
            no_data(ax, "no telemetry")
        end = _ended_early(run, gid)
        if end:
            ax.axvline(end[0] / scale, color="crimson", lw=1.2)
            ax.annotate(
                end[1],
                (end[0] / scale, 0.97),
                xycoords=("data", "axes fraction"),
                xytext=(3, 0),
                textcoords="offset points",
                va="top",
                fontsize=8,
                color="crimson",
            )
        ax.set_ylim(0.0, top)
        ax.set_ylabel(f"G{gid}  (m)")
        ax.grid(True, axis="y", alpha=0.3)
    axes[-1].set_xlim(0.0, run.duration_s / scale)
    axes[-1].set_xlabel(tlabel)
    order = [s.value for s in SoarState]
    handles = [
        Line2D([], [], color="black", lw=1.0, label="altitude z"),
        Line2D([], [], color=_ENERGY_COLOUR, lw=2.4, alpha=0.55, label="E = V²/2g + z"),
    ] + [
        Patch(facecolor=_state_colour(s), alpha=0.35, label=s)
        for s in sorted(states_seen, key=lambda s: order.index(s) if s in order else 99)
    ]
    fig.legend(handles=handles, loc="outside lower center", ncol=min(6, len(handles)), fontsize=8)
    fig.suptitle(_title(run, "Altitude and total energy"), fontsize=10)
    return fig


# --------------------------------------------------------------------------------------------
# (c) battery
# --------------------------------------------------------------------------------------------


def battery_figure(run: RunFolder) -> Figure:
    """Battery remaining per glider with the reserve B_d, and the motor-on spans below."""
    gids = run.glider_ids or (1,)
    fig = new_figure((11.0, 5.2 + 0.25 * len(gids)))
    ax, ax_m = fig.subplots(
        2, 1, sharex=True, gridspec_kw={"height_ratios": [3.0, 0.5 + 0.25 * len(gids)]}
    )
    scale, tlabel = _time_scale(run.duration_s)
    reserve = 100.0 * run.scenario.soaring.reserve_frac
    ax.axhline(reserve, color="crimson", ls="--", lw=1.0)
    ax.annotate(
        f"reserve B_d {reserve:g} %",
        (0.0, reserve),
        xycoords=("axes fraction", "data"),
        xytext=(4, 3),
        textcoords="offset points",
        fontsize=8,
        color="crimson",
    )
    lo = reserve
    unit = "h" if scale > 60 else "min"
    motor_ran = False
    for k, gid in enumerate(gids):
        tr = run.track(gid)
        col = glider_colour(gid)
        if len(tr):
            t = tr["t_s"].to_numpy(float) / scale
            b = 100.0 * tr["battery_remaining_frac"].to_numpy(float)
            lo = min(lo, float(np.nanmin(b)))
            end = _ended_early(run, gid)
            label = f"G{gid}"
            if end:
                label += f" ({end[1]} at {end[0] / scale:.{1 if scale > 60 else 0}f} {unit})"
            ax.plot(t, b, color=col, lw=1.3, label=label, gid=f"battery-{gid}")
            if end:
                ax.plot(t[-1], b[-1], marker="X", color=col, mec="black", ms=8)
        spans = [(a / scale, (b_ - a) / scale) for a, b_ in _motor_spans(tr)]
        if spans:
            motor_ran = True
            ax_m.broken_barh(spans, (k - 0.4, 0.8), facecolors=col, linewidth=0)
    if not motor_ran:
        ax_m.text(
            0.5,
            0.5,
            "no motor run",
            transform=ax_m.transAxes,
            ha="center",
            va="center",
            fontsize=9,
            color="0.35",
        )
    ax.set_ylim(max(0.0, lo - 8.0), 102.0)
    ax.set_ylabel("battery remaining (%)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8, ncol=min(3, len(gids)))
    ax.set_title(_title(run, "Battery"), fontsize=10)
    ax_m.set_yticks(range(len(gids)), [f"G{g}" for g in gids], fontsize=8)
    ax_m.set_ylim(len(gids) - 0.5, -0.5)
    ax_m.set_ylabel("motor on", fontsize=8)
    ax_m.grid(True, axis="x", alpha=0.3)
    ax_m.set_xlim(0.0, run.duration_s / scale)
    ax_m.set_xlabel(tlabel)
    return fig


# --------------------------------------------------------------------------------------------
# (d) lift map
# --------------------------------------------------------------------------------------------


def lift_map_grid(run: RunFolder, cell_m: float | None = None, sigma_m: float = 75.0):
    """Accumulated lift-map belief over the RoI: every snapshot's feature adds
    weight x strength_mps as a Gaussian blob (sigma ``sigma_m``) to a grid.

    Returns (values[ny, nx], (x0, x1, y0, y1) extent)."""
    x0, y0, x1, y1 = run.roi_bounds()
    if cell_m is None:
        cell_m = max(20.0, max(x1 - x0, y1 - y0) / 200.0)
    xe, ye, xc, yc, _ = _roi_cell_grid(run, cell_m)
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
    ent = _entered_thermals(run)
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
    ax.add_patch(_roi_patch(run))
    _set_roi_view(ax, run)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    ax.set_title(_title(run, "Lift map (accumulated)"), fontsize=10)
    return fig


# --------------------------------------------------------------------------------------------
# (e) thermal lifecycle strip
# --------------------------------------------------------------------------------------------


def thermal_lifecycle_figure(run: RunFolder) -> Figure:
    """One bar per thermal alive during the mission, birth to death, coloured by core
    strength, in birth order; entered thermals outlined (and their labels bold), their
    entries marked per glider. Time outside the mission is shaded grey."""
    th = _alive_in_mission(run.thermals, run.duration_s).sort_values("birth_s", kind="stable")
    n = len(th)
    fig = new_figure((11.0, max(3.2, min(8.5, 1.8 + 0.16 * n))))
    ax = fig.add_subplot()
    scale, tlabel = _time_scale(run.duration_s)
    t_end = run.duration_s / scale
    ax.set_xlabel(tlabel)
    ax.set_title(_title(run, f"Thermal lifecycles ({n} alive during the mission)"), fontsize=10)
    if n == 0:
        ax.set_xlim(0.0, t_end)
        no_data(ax, "no thermal was alive during the mission")
        ax.set_yticks([])
        return fig
    ent = _entered_thermals(run)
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
    xe, ye, xc, yc, inside = _roi_cell_grid(run, cell_m)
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
    targets = _alive_in_mission(run.targets, run.duration_s)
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
    ax.add_patch(_roi_patch(run))
    _set_roi_view(ax, run)
    ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    ax.set_title(
        _title(run, f"Camera coverage {100 * frac:.0f} % of the RoI; targets"), fontsize=10
    )
    if len(targets) == 0:
        ax.text(
            0.02, 0.02, "no targets in this run", transform=ax.transAxes, fontsize=9, color="0.3"
        )
    return fig


# --------------------------------------------------------------------------------------------
# Registry
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FigureSpec:
    """A figure of one run: its file stem, drawing function and one-line caption."""

    stem: str
    title: str
    draw: Callable[[RunFolder], Figure]
    caption: str


FIGURES: tuple[FigureSpec, ...] = (
    FigureSpec(
        "tracks",
        "Tracks",
        tracks_figure,
        "Glider tracks over the RoI coloured by soaring state; orange discs are thermal "
        "footprints at their birth position (darker = stronger, outlined = entered).",
    ),
    FigureSpec(
        "altitude_energy",
        "Altitude and energy",
        altitude_energy_figure,
        "Altitude z and total energy height E = V²/2g + z per glider, background shaded by "
        "state, with the Z_min, Z and Z_max lines.",
    ),
    FigureSpec(
        "battery",
        "Battery",
        battery_figure,
        "Battery remaining per glider with the reserve B_d; the strip below shows when each "
        "motor ran.",
    ),
    FigureSpec(
        "lift_map",
        "Lift map",
        lift_map_figure,
        "The gliders' lift maps summed over the once-a-minute snapshots (weight × strength), "
        "with the mapped features and the true thermals that were entered.",
    ),
    FigureSpec(
        "thermal_lifecycle",
        "Thermal lifecycles",
        thermal_lifecycle_figure,
        "Each thermal alive during the mission from birth to death, coloured by core "
        "strength; outlined bars were entered, triangles mark the entries per glider.",
    ),
    FigureSpec(
        "coverage",
        "Coverage and detections",
        coverage_figure,
        "Time each grid cell (50 m, coarser for large RoIs) spent inside a camera footprint "
        "(grey: never seen), with the "
        "detected targets in red and the undetected ones faint.",
    ),
)
