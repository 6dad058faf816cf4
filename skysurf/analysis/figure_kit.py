"""What the run figures share: the Agg figure, glider and state colours, the RoI view, the time
axis, state and motor spans, and the thermals a run entered."""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np
import pandas as pd
import shapely
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Polygon as PolygonPatch

from skysurf.analysis.colours import OTHER_STATE
from skysurf.analysis.colours import STATE_COLOURS as STATE_TABLE
from skysurf.runfolder import RunFolder

# One fixed colour per soaring state, the same in every figure and every run (by state value).
STATE_COLOURS: dict[str, str] = {s.value: c.figure for s, c in STATE_TABLE.items()}
_UNKNOWN_STATE_COLOUR = OTHER_STATE.figure
_GLIDER_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b")
ENERGY_COLOUR = "#9b30ff"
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


def state_colour(state: str) -> str:
    return STATE_COLOURS.get(state, _UNKNOWN_STATE_COLOUR)


def time_scale(duration_s: float) -> tuple[float, str]:
    """Seconds per plotted time unit and the axis label."""
    return (60.0, "time (min)") if duration_s <= 3 * 3600.0 else (3600.0, "time (h)")


def figure_title(run: RunFolder, what: str) -> str:
    s = run.summary
    return f"{what} — {s.scenario}, {s.strategy}, seed {s.seed}, {s.n_gliders} gliders"


def roi_patch(run: RunFolder) -> PolygonPatch:
    return PolygonPatch(np.asarray(run.scenario.region.polygon_m), closed=True, **_ROI_KW)


def set_roi_view(ax, run: RunFolder, pad_frac: float = 0.04, extra=None) -> None:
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


def motor_spans(track: pd.DataFrame) -> list[tuple[float, float]]:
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


def ended_early(run: RunFolder, glider_id: int) -> tuple[float, str] | None:
    """(time, status) if the glider's mission ended before the run did."""
    g = run.glider(glider_id)
    if g is None or g.ended_at_s is None or g.status == "ok":
        return None
    return float(g.ended_at_s), g.status


def short_status(status: str) -> str:
    return {"battery_reserve": "reserve", "diverged": "diverged"}.get(status, status)


def alive_in_mission(frame: pd.DataFrame, duration_s: float) -> pd.DataFrame:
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
    for th in alive_in_mission(run.thermals, run.duration_s).itertuples(index=False):
        a = np.searchsorted(ts, th.birth_s, side="left")
        b = np.searchsorted(ts, th.birth_s + th.life_s, side="left")
        if b <= a:
            continue
        dmin = float(np.min(np.hypot(xs[a:b] - th.x_m, ys[a:b] - th.y_m)))
        if dmin <= th.radius_m + margin_m:
            out[int(th.id)] = dmin
    return out


def entered_thermals(run: RunFolder) -> pd.DataFrame:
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


def roi_cell_grid(run: RunFolder, cell_m: float):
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
