"""`skysurf report`: figures and a page for a run or a campaign folder."""

from __future__ import annotations

import argparse

from skysurf.cli._common import say


def register(sub) -> None:
    rpt = sub.add_parser("report", help="write figures and a page into a run folder")
    rpt.add_argument("run_dir", help="run folder")
    rpt.set_defaults(func=cmd)


def cmd(args: argparse.Namespace) -> int:
    from skysurf.analysis.report import write_report

    say(f"report: {write_report(args.run_dir)}")  # a run or a campaign folder
    return 0
