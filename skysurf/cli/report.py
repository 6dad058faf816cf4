"""`skysurf report`: figures and a page for a run or a campaign folder."""

from __future__ import annotations

import argparse
from pathlib import Path

from skysurf.cli import options as opt
from skysurf.cli._common import say, say_json


def register(sub) -> None:
    rpt = sub.add_parser("report", help="write figures and a page into a run folder")
    rpt.add_argument("run_dir", help="run folder")
    opt.add_force(rpt)
    opt.add_json(rpt)
    rpt.set_defaults(func=cmd)


def cmd(args: argparse.Namespace) -> int:
    from skysurf.analysis.report import REPORT_DIR, write_report

    opt.claim_output(Path(args.run_dir) / REPORT_DIR, args.force, "FOLDER")
    page = write_report(args.run_dir)  # a run or a campaign folder
    if args.json:
        say_json({"report": str(page)})
    else:
        say(f"report: {page}")
    return 0
