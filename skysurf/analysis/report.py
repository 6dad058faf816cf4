"""The report of one finished run: PNG figures and a page (Markdown and HTML) tying them to the
run's summary. Pure function of the run folder; never touches a live simulation.

``write_report(run_dir)`` writes into ``run_dir/report/``:

- one PNG per figure of :data:`skysurf.analysis.plots.FIGURES` (``tracks.png``, ...);
- ``report.md``: the run-level table, the per-glider table, notes (gliders that ended early),
  then each figure with a one-line caption;
- ``report.html``: the same content as a simple self-contained page (relative image links).

Every file is written to a temporary name in the same folder and renamed into place. The
page is built as a small :class:`Page` of blocks (paragraphs, tables, figures) rendered by
:func:`render_markdown` and :func:`render_html`, so that a campaign report can assemble its
own page from the same parts and the same per-figure functions.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from pathlib import Path

from skysurf.analysis.figure_kit import figure_title
from skysurf.analysis.page import (
    REPORT_DIR,
    Block,
    FigureRef,
    Page,
    Paragraph,
    Table,
    render_html,
    render_markdown,
    save_figure,
)
from skysurf.analysis.plots import FIGURES, FigureSpec
from skysurf.runfolder import RunFolder, Summary, names, write_atomic

__all__ = [
    "REPORT_DIR",
    "FigureRef",
    "Page",
    "Paragraph",
    "Table",
    "glider_table",
    "render_html",
    "render_markdown",
    "run_page",
    "run_table",
    "save_figure",
    "write_figures",
    "write_report",
]

# --------------------------------------------------------------------------------------------
# Tables from the summary
# --------------------------------------------------------------------------------------------


def _fmt(v, spec: str = "", unit: str = "") -> str:
    if v is None:
        return "–"
    try:
        s = format(v, spec)
    except (TypeError, ValueError):
        s = str(v)
    return f"{s} {unit}".strip()


def run_table(summary: Summary) -> Table:
    """The run-level figures of ``summary.json``."""
    s = summary
    rows = (
        ("status", _fmt(s.status)),
        ("scenario", _fmt(s.scenario)),
        ("strategy", _fmt(s.strategy)),
        ("seed", _fmt(s.seed)),
        ("gliders", _fmt(s.n_gliders)),
        ("duration", _fmt(s.duration_s / 3600.0, ".2f", "h")),
        ("F1 (detection)", _fmt(s.F1, ".3f")),
        ("F2 (flight time above reserve)", _fmt(s.F2, ".3f", "h")),
        ("F3 (energy)", _fmt(s.F3, ".1f", "Wh")),
        ("updrafts spawned", _fmt(s.updrafts_spawned)),
        ("updrafts detected", _fmt(s.updrafts_detected)),
        ("updrafts exploited", _fmt(s.updrafts_exploited)),
        ("targets spawned", _fmt(s.targets_spawned)),
        ("targets detected (unique)", _fmt(s.targets_detected_unique)),
        ("wall time", _fmt(s.wall_s, ".1f", "s")),
    )
    return Table("Run", ("quantity", "value"), rows)


def _minutes(v: float | None) -> str:
    return _fmt(v / 60.0 if v is not None else None, ".1f")


def glider_table(summary: Summary) -> Table:
    """One row per glider of ``summary.json``."""
    header = (
        "glider",
        "status",
        "ended at (min)",
        "airborne (min)",
        "thermal climb (min)",
        "height gained in thermals (m)",
        "strong climb (min)",
        "motor (min)",
        "battery used (Wh)",
        "battery left (%)",
        "updrafts detected",
        "updrafts exploited",
        "unique targets",
    )
    rows = tuple(
        (
            _fmt(g.id),
            _fmt(g.status),
            _minutes(g.ended_at_s),
            _minutes(g.airborne_s),
            _minutes(g.thermal_climb_s),
            _fmt(g.thermal_gain_m, ".0f"),
            _minutes(g.strong_climb_s),
            _minutes(g.engine_s),
            _fmt(g.battery_used_wh, ".2f"),
            _fmt(100.0 * g.battery_remaining_frac, ".1f"),
            _fmt(g.updrafts_detected),
            _fmt(g.updrafts_exploited),
            _fmt(g.targets_detected_unique),
        )
        for g in summary.gliders
    )
    return Table("Gliders", header, rows)


def _notes(run: RunFolder) -> list[str]:
    """The page's notes: each glider that ended early, each fault as flown, the run's status
    when it is not ok (a reader sees what went wrong before reading the tables)."""
    out = []
    dur = run.duration_s
    for g in run.summary.gliders:
        if g.status != "ok":
            end = g.ended_at_s
            when = f" at {end / 60.0:.1f} of {dur / 60.0:.1f} min" if end is not None else ""
            out.append(f"Glider {g.id} ended{when} ({g.status}).")
    for f in run.summary.faults or ():
        what = f.kind + (f" {f.value:g}" if f.value is not None else "")
        what += f" ({f.surface})" if f.surface else ""
        if f.started_s is None:
            out.append(f"Fault {what} on glider {f.glider} never struck (its flight had ended).")
            continue
        span = f"from {f.started_s / 60.0:.1f} to {f.ended_s / 60.0:.1f} min"
        out.append(f"Fault {what} on glider {f.glider} {span}: {f.reason}.")
    if run.summary.status != "ok":
        out.append(f"Run status: {run.summary.status}.")
    return out


# --------------------------------------------------------------------------------------------
# Writing
# --------------------------------------------------------------------------------------------


def write_figures(
    run: RunFolder, out_dir: Path, specs: Sequence[FigureSpec] = FIGURES, prefix: str = ""
) -> list[tuple[FigureSpec, Path]]:
    """Draw and save each figure of ``specs`` for one run as ``out_dir/<prefix><stem>.png``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for spec in specs:
        fig = spec.draw(run)
        written.append((spec, save_figure(fig, out_dir / f"{prefix}{spec.stem}.png")))
        fig.clear()
    return written


def write_field_figures(run: RunFolder, out_dir: Path) -> list[tuple[FigureSpec, Path]]:
    """The updraft field and its section (:mod:`skysurf.analysis.field_figures`), for a run
    whose thermal model is not the default."""
    from skysurf.analysis.field_figures import run_field_figures

    written = []
    for spec, fig in run_field_figures(run):
        written.append((spec, save_figure(fig, out_dir / f"{spec.stem}.png")))
        fig.clear()
    return written


def write_learning_figure(run: RunFolder, out_dir: Path):
    """The run's learning curve (:mod:`skysurf.analysis.learning`) and its figure."""
    from skysurf.analysis.learning import hourly_climb, learning_figure

    curve = hourly_climb(run.telemetry, run.telemetry_period_s, run.duration_s)
    fig = learning_figure({run.summary.strategy: curve}, figure_title(run, "Learning curve"))
    spec = FigureSpec("learning", "Learning curve", lambda _run: None, LEARNING_CAPTION)
    path = save_figure(fig, out_dir / f"{spec.stem}.png")
    fig.clear()
    return curve, (spec, path)


LEARNING_CAPTION = (
    "Altitude gained in thermals (net, soaring states, motor off) per glider-hour airborne,"
    " hour by hour, and the gliders aloft in each hour."
)


def learning_table(curve) -> Table:
    """The learning curve as a table."""
    from skysurf.analysis.learning import learning_table_rows

    header = ("hour", "gliders aloft", "glider-h", "thermal gain (m)", "m per glider-h")
    return Table("Learning curve, hour by hour", header, learning_table_rows(curve))


def run_page(run: RunFolder, figures: Iterable[tuple[FigureSpec, Path]], base: Path) -> Page:
    """The page of one run; figure paths are made relative to ``base`` (the page's folder)."""
    s = run.summary
    sc = run.scenario
    desc = str(getattr(sc, "description", "") or "").strip()
    intro = f"Scenario {s.scenario!s}" + (f": {desc}" if desc else ".")
    intro += f" Run folder {run.path.name}."
    blocks: list[Block] = [Paragraph(intro), run_table(s), glider_table(s)]
    notes = _notes(run)
    if notes:
        blocks.append(Paragraph("Notes: " + " ".join(notes)))
    for spec, path in figures:
        rel = os.path.relpath(path, base).replace(os.sep, "/")
        blocks.append(FigureRef(spec.title, rel, spec.caption))
    return Page(f"skysurf run report: {run.path.name}", tuple(blocks))


def write_report(run_dir: str | Path) -> Path:
    """Write the figures, report.md and report.html of a finished run folder into
    ``run_dir/report/``; return the path of report.md. A campaign folder gets the campaign
    report (:mod:`skysurf.analysis.campaign_report`); a folder that is neither raises
    InputError."""
    from skysurf.analysis.campaign_report import is_campaign_dir, write_campaign_report
    from skysurf.errors import InputError

    if is_campaign_dir(run_dir):
        return write_campaign_report(run_dir)
    if not (Path(run_dir) / names.SUMMARY).is_file():
        raise InputError(
            run_dir,
            f"neither a finished run folder (no {names.SUMMARY}) nor a campaign folder"
            " (no campaign.json and runs.parquet)",
        )
    run = RunFolder.open(run_dir)
    out = Path(run_dir) / REPORT_DIR
    figures = write_figures(run, out)
    figures += write_field_figures(run, out)
    curve, learning = write_learning_figure(run, out)
    figures.append(learning)
    page = run_page(run, figures, out)
    page = Page(page.title, (*page.blocks, learning_table(curve)))
    write_atomic(out / "report.md", render_markdown(page))
    write_atomic(out / "report.html", render_html(page))
    return out / "report.md"
