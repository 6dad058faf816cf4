"""Markdown table pieces the campaign comparisons share."""

from __future__ import annotations

import pandas as pd

from skysurf.experiments.tables import strategy_order


def ratio(a: float, b: float, d: int) -> str:
    """a / b, or "-" when b is zero (nothing to compare with)."""
    return "-" if b == 0 or pd.isna(b) else f"{a / b:.{d}f}"


def fmt(x: float, d: int = 1) -> str:
    return "-" if pd.isna(x) else f"{x:.{d}f}"


def titled(out: list[str], title: str) -> None:
    """Append a section title between blank lines."""
    out += ["", title, ""]


def fleet_grid(out: list[str], title: str, frame: pd.DataFrame, digits: int) -> None:
    """Append a fleet-size x strategy table (rows: fleet sizes, columns: strategies)."""
    if frame.empty:
        return
    cols = [c for c in strategy_order(frame.columns)]
    out += ["", title, "", "| gliders | " + " | ".join(cols) + " |", "|---:|" + "---:|" * len(cols)]
    for n, r in frame.iterrows():
        out.append(f"| {n} | " + " | ".join(fmt(r[c], digits) for c in cols) + " |")
