"""`skysurf replay`: a Tacview ACMI or KML file of a run folder."""

from __future__ import annotations

import argparse

from skysurf.cli import options as opt
from skysurf.cli._common import run_dir, say, say_json


def register(sub) -> None:
    rep = sub.add_parser("replay", help="write a Tacview ACMI or KML file into a run folder")
    rep.add_argument("run_dir", help="run folder")
    rep.add_argument("--format", choices=["acmi", "kml"], default="acmi")
    opt.add_force(rep)
    opt.add_json(rep)
    rep.set_defaults(func=cmd)


def cmd(args: argparse.Namespace) -> int:
    from skysurf.analysis.replay import ACMI_NAME, KML_NAME, write_acmi, write_kml

    d = run_dir(args.run_dir)
    opt.claim_output(d / (ACMI_NAME if args.format == "acmi" else KML_NAME), args.force, "FILE")
    out = write_acmi(d) if args.format == "acmi" else write_kml(d)
    if args.json:
        say_json({"format": args.format, "path": str(out)})
    else:
        say(f"{args.format}: {out}")
    return 0
