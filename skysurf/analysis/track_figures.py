"""Figures of the gliders over time and space: tracks over the RoI, altitude and energy, battery."""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch

from skysurf.analysis.figure_kit import (
    ENERGY_COLOUR,
    alive_in_mission,
    ended_early,
    entered_thermals,
    figure_title,
    glider_colour,
    motor_spans,
    new_figure,
    no_data,
    roi_patch,
    set_roi_view,
    short_status,
    state_colour,
    state_spans,
    thermals_near_tracks,
    time_scale,
)
from skysurf.interfaces.states import SoarState
from skysurf.runfolder import RunFolder
from skysurf.units import G_MPS2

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
    thermals = alive_in_mission(run.thermals, run.duration_s)
    near = thermals_near_tracks(run)
    entered = set(entered_thermals(run)["thermal_id"].astype(int)) if len(run.events) else set()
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

    ax.add_patch(roi_patch(run))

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
        lc = LineCollection(seg, colors=[state_colour(s) for s in st], linewidths=1.1)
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
        end = ended_early(run, gid)
        ax.plot(*xy[-1], marker="X" if end else "o", ms=7, color="white", mec="black", zorder=7)
        if end:
            ax.annotate(
                f"G{gid} {short_status(end[1])}",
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
    set_roi_view(ax, run, extra=extra)

    order = [s.value for s in SoarState]
    states_seen.sort(key=lambda s: order.index(s) if s in order else len(order))
    handles = [Line2D([], [], color=state_colour(s), lw=2.5, label=s) for s in states_seen]
    handles += [
        Line2D([], [], ls="", marker="^", color="white", mec="black", label="start"),
        Line2D([], [], ls="", marker="o", color="white", mec="black", label="end"),
        Patch(facecolor=to_rgba("#ff9900", 0.6), edgecolor="black", label="thermal entered"),
        Patch(facecolor=to_rgba("#ff9900", 0.4), edgecolor="#cc6600", label="thermal passed near"),
        Patch(facecolor=to_rgba("#ff9900", 0.07), label="other thermals"),
        Patch(fill=False, edgecolor="black", label="RoI"),
    ]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    ax.set_title(figure_title(run, "Tracks by state"), fontsize=10)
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
    scale, tlabel = time_scale(run.duration_s)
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
                facecolors=state_colour(s),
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
            ax.plot(t, e, color=ENERGY_COLOUR, lw=2.4, alpha=0.55, gid=f"energy-{gid}")
            ax.plot(t, z, color="black", lw=1.0, label="altitude z", gid=f"alt-{gid}")
        else:
            no_data(ax, "no telemetry")
        end = ended_early(run, gid)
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
        Line2D([], [], color=ENERGY_COLOUR, lw=2.4, alpha=0.55, label="E = V²/2g + z"),
    ] + [
        Patch(facecolor=state_colour(s), alpha=0.35, label=s)
        for s in sorted(states_seen, key=lambda s: order.index(s) if s in order else 99)
    ]
    fig.legend(handles=handles, loc="outside lower center", ncol=min(6, len(handles)), fontsize=8)
    title = figure_title(run, "Altitude and total energy")
    atmosphere = run.scenario.atmosphere
    if atmosphere.turbulence != "none":
        title = f"{title}, {atmosphere.label()}"  # the air the altitudes were flown in
    fig.suptitle(title, fontsize=10)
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
    scale, tlabel = time_scale(run.duration_s)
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
            end = ended_early(run, gid)
            label = f"G{gid}"
            if end:
                label += f" ({end[1]} at {end[0] / scale:.{1 if scale > 60 else 0}f} {unit})"
            ax.plot(t, b, color=col, lw=1.3, label=label, gid=f"battery-{gid}")
            if end:
                ax.plot(t[-1], b[-1], marker="X", color=col, mec="black", ms=8)
        spans = [(a / scale, (b_ - a) / scale) for a, b_ in motor_spans(tr)]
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
    ax.set_title(figure_title(run, "Battery"), fontsize=10)
    ax_m.set_yticks(range(len(gids)), [f"G{g}" for g in gids], fontsize=8)
    ax_m.set_ylim(len(gids) - 0.5, -0.5)
    ax_m.set_ylabel("motor on", fontsize=8)
    ax_m.grid(True, axis="x", alpha=0.3)
    ax_m.set_xlim(0.0, run.duration_s / scale)
    ax_m.set_xlabel(tlabel)
    return fig


# --------------------------------------------------------------------------------------------
# (d) lift map
