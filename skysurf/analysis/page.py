"""The page model of the reports: paragraphs, tables and figures, rendered as Markdown and as a
self-contained HTML page. The run report and the campaign report both build a :class:`Page`
from these parts."""

from __future__ import annotations

import html
from dataclasses import dataclass, field
from pathlib import Path

from skysurf.runfolder import write_atomic

__all__ = [
    "REPORT_DIR",
    "Block",
    "FigureRef",
    "Page",
    "Paragraph",
    "Table",
    "render_html",
    "render_markdown",
    "save_figure",
]

REPORT_DIR = "report"
"""The folder, inside a run or campaign folder, that its report is written to."""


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


def save_figure(fig, path: Path) -> Path:
    """Save a figure as PNG atomically."""
    return write_atomic(path, fig, format="png")
