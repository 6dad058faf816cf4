"""`skysurf replay`: a Tacview ACMI or KML file of a run folder."""

from __future__ import annotations

import argparse

from skysurf.cli._common import run_dir, say


def register(sub) -> None:
    rep = sub.add_parser("replay", help="write a Tacview ACMI or KML file into a run folder")
    rep.add_argument("run_dir", help="run folder")
    rep.add_argument("--format", choices=["acmi", "kml"], default="acmi")
    rep.set_defaults(func=cmd)


def cmd(args: argparse.Namespace) -> int:
    from skysurf.analysis.replay import write_acmi, write_kml

    d = run_dir(args.run_dir)
    out = write_acmi(d) if args.format == "acmi" else write_kml(d)
    say(f"{args.format}: {out}")
    return 0
