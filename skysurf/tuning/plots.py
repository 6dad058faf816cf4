"""Command against response before and after tuning, one panel per tracked signal (PNG)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from skysurf.atomic import write_atomic
from skysurf.tuning.episode import Episode
from skysurf.tuning.reference import Reference, Signal

_PANELS = (
    (Signal.PHI, "roll", "bank_cmd", "bank [deg]", math.degrees(1.0)),
    (Signal.THETA, "pitch", "pitch_cmd", "pitch [deg]", math.degrees(1.0)),
    (Signal.PSI, "heading", "heading_cmd", "heading [deg]", math.degrees(1.0)),
    (Signal.Z, "alt", "alt_cmd", "altitude [m]", 1.0),
    (Signal.VA, "tas", "va_cmd", "airspeed [m/s]", 1.0),
)


def _segments_of(ref: Reference, signal: Signal) -> list[int]:
    return [i for i, s in enumerate(ref.segments) if s.signal is signal]


def plot_before_after(
    reference: Reference, before: Episode, after: Episode, path: str | Path, title: str = ""
) -> Path:
    """A PNG: each signal's command and the responses with the start and the tuned gains."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 2, figsize=(11, 9))
    for ax, (signal, meas, cmd, label, scale) in zip(axes.flat, _PANELS, strict=False):
        segs = _segments_of(reference, signal)
        for ep, style, name in ((before, "C7", "before"), (after, "C0", "after")):
            s = ep.series
            mask = np.isin(s["seg"], segs)
            t = np.where(mask, s["t_s"], np.nan)
            y = s[meas]
            c = s[cmd]
            if signal is Signal.PSI:  # unwrap the response onto the command's branch
                y = c + (np.mod(y - c + math.pi, 2 * math.pi) - math.pi)
            if name == "before":
                ax.plot(t, c * scale, "k--", lw=1.0, label="command")
            ax.plot(t, y * scale, style, lw=1.2, label=f"{name} ({ep.scores[signal.value]:.3f})")
        ax.set_ylabel(label)
        ax.set_xlabel("time [s]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    ax = axes.flat[5]
    for ep, style, name in ((before, "C7", "before"), (after, "C0", "after")):
        s = ep.series
        segs = _segments_of(reference, Signal.PATH)
        mask = np.isin(s["seg"], segs)
        lab = f"{name} ({ep.scores['e_path']:.3f})"
        ax.plot(s["x"][mask], s["y"][mask], style, lw=1.2, label=lab)
        if name == "before":
            for i in segs:
                poly = s["ref_polylines"].get(i)
                if poly is not None:
                    ax.plot(poly[:, 0], poly[:, 1], "k--", lw=1.0, label="reference path")
    ax.set_xlabel("x east [m]")
    ax.set_ylabel("y north [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    head = title or f"reference {reference.name}"
    fig.suptitle(
        f"{head}: aggregate tracking error {before.aggregate:.3f} -> {after.aggregate:.3f}; "
        f"effort {before.scores['effort']:.2f} -> {after.scores['effort']:.2f}"
    )
    fig.tight_layout()
    out = write_atomic(Path(path), fig, dpi=100)
    plt.close(fig)
    return out
