"""A figure of one instance's paths: zones, take-off zones, destination, planners' paths."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from skysurf.atomic import write_atomic
from skysurf.bench.instances import Instance

__all__ = ["FIGURE_PLANNERS", "plot_paths"]

FIGURE_PLANNERS = ("HwH", "LazyRRT", "ExtendedRRT", "RRTstar")
"""The paper's Fig. fig_path_3UAV: (a) HwH, (b) Lazy-RRT, (c) Extended-RRT, (d) RRT*."""

_COLOURS = ("tab:red", "tab:green", "tab:purple", "tab:brown", "tab:pink", "tab:olive")


def plot_paths(
    inst: Instance,
    paths: dict[str, list[np.ndarray]],
    out: Path,
    region_m: tuple[float, float, float, float],
    planners: Sequence[str] = FIGURE_PLANNERS,
) -> Path:
    """One panel per planner; writes a PNG atomically and returns its path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Rectangle
    from matplotlib.patches import Polygon as MplPolygon

    names = [p for p in planners if p in paths] or list(paths)[:4]
    cols = min(len(names), 4)
    rows = math.ceil(len(names) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 4.4 * rows), squeeze=False)
    for ax, name in zip(axes.flat, names, strict=False):
        for poly in inst.zones.polygons:
            ax.add_patch(
                MplPolygon(np.asarray(poly.exterior.coords), closed=True, fc="tab:blue", alpha=0.6)
            )
        for b in inst.takeoff_boxes:
            ax.add_patch(Rectangle((b[0], b[1]), b[2] - b[0], b[3] - b[1], fc="orange", alpha=0.6))
        d = inst.destination_xyz
        ax.add_patch(Circle((d[0], d[1]), inst.dest_radius_m, fc="none", ec="k"))
        ax.plot(d[0], d[1], marker="*", ms=14, mfc="white", mec="k", ls="none")
        for k, xy in enumerate(paths[name]):
            if len(xy):
                ax.plot(
                    xy[:, 0],
                    xy[:, 1],
                    color=_COLOURS[k % len(_COLOURS)],
                    lw=1.4,
                    label=f"glider {k + 1}",
                )
        ax.set_xlim(region_m[0], region_m[2])
        ax.set_ylim(region_m[1], region_m[3])
        ax.set_aspect("equal")
        ax.set_title(name)
        ax.set_xlabel("x east (m)")
        ax.set_ylabel("y north (m)")
        ax.legend(loc="upper left", fontsize=7)
    for ax in list(axes.flat)[len(names) :]:
        ax.axis("off")
    fig.suptitle(f"Instance {inst.index}: paths of {inst.gliders} gliders")
    fig.tight_layout()
    write_atomic(out, fig, dpi=110)
    plt.close(fig)
    return out
