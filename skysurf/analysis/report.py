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

import html
import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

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

REPORT_DIR = "report"


# --------------------------------------------------------------------------------------------
# Page model
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Paragraph:
    text: str


@dataclass(frozen=True)
class Table:
    title: str
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]


@dataclass(frozen=True)
class FigureRef:
    """A figure on the page: ``path`` is relative to the page's folder."""

    title: str
    path: str
    caption: str


Block = Paragraph | Table | FigureRef


@dataclass(frozen=True)
class Page:
    title: str
    blocks: tuple[Block, ...] = field(default_factory=tuple)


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
    out = []
    dur = run.duration_s
    for g in run.summary.gliders:
        if g.status != "ok":
            end = g.ended_at_s
            when = f" at {end / 60.0:.1f} of {dur / 60.0:.1f} min" if end is not None else ""
            out.append(f"Glider {g.id} ended{when} ({g.status}).")
    if run.summary.status != "ok":
        out.append(f"Run status: {run.summary.status}.")
    return out


# --------------------------------------------------------------------------------------------
# Rendering
# --------------------------------------------------------------------------------------------


def _md_cell(s: str) -> str:
    return s.replace("|", "\\|").replace("\n", " ")


def render_markdown(page: Page) -> str:
    out = [f"# {page.title}", ""]
    for b in page.blocks:
        if isinstance(b, Paragraph):
            out += [b.text, ""]
        elif isinstance(b, Table):
            out += [f"## {b.title}", ""]
            out.append("| " + " | ".join(_md_cell(h) for h in b.header) + " |")
            out.append("|" + "|".join("---" for _ in b.header) + "|")
            out += ["| " + " | ".join(_md_cell(c) for c in r) + " |" for r in b.rows]
            out.append("")
        elif isinstance(b, FigureRef):
            out += [f"## {b.title}", "", f"![{b.title}]({b.path})", "", b.caption, ""]
    return "\n".join(out).rstrip() + "\n"


_CSS = (
    "body{font-family:sans-serif;max-width:1150px;margin:2em auto;padding:0 1em;color:#222}"
    "table{border-collapse:collapse;margin:0.5em 0 1.5em}"
    "th,td{border:1px solid #bbb;padding:3px 8px;text-align:right}"
    "th{background:#eee}td:first-child,th:first-child{text-align:left}"
    "figure{margin:1em 0 2em}img{max-width:100%;height:auto;border:1px solid #ddd}"
    "figcaption{color:#444;font-size:0.95em;margin-top:0.3em}"
)


def render_html(page: Page) -> str:
    e = html.escape
    out = [
        "<!DOCTYPE html>",
        '<html lang="en">',
        "<head>",
        '<meta charset="utf-8">',
        f"<title>{e(page.title)}</title>",
        f"<style>{_CSS}</style>",
        "</head>",
        "<body>",
        f"<h1>{e(page.title)}</h1>",
    ]
    for b in page.blocks:
        if isinstance(b, Paragraph):
            out.append(f"<p>{e(b.text)}</p>")
        elif isinstance(b, Table):
            out.append(f"<h2>{e(b.title)}</h2>")
            out.append("<table>")
            out.append("<tr>" + "".join(f"<th>{e(h)}</th>" for h in b.header) + "</tr>")
            for r in b.rows:
                out.append("<tr>" + "".join(f"<td>{e(c)}</td>" for c in r) + "</tr>")
            out.append("</table>")
        elif isinstance(b, FigureRef):
            out.append(f"<h2>{e(b.title)}</h2>")
            out.append("<figure>")
            out.append(f'<img src="{e(b.path, quote=True)}" alt="{e(b.title, quote=True)}">')
            out.append(f"<figcaption>{e(b.caption)}</figcaption>")
            out.append("</figure>")
    out += ["</body>", "</html>"]
    return "\n".join(out) + "\n"


# --------------------------------------------------------------------------------------------
# Writing
# --------------------------------------------------------------------------------------------


def save_figure(fig, path: Path) -> Path:
    """Save a figure as PNG atomically."""
    return write_atomic(path, fig, format="png")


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
    page = run_page(run, figures, out)
    write_atomic(out / "report.md", render_markdown(page))
    write_atomic(out / "report.html", render_html(page))
    return out / "report.md"
