"""`skysurf run`: fly one scenario and write its run folder."""

from __future__ import annotations

import argparse

from skysurf.cli._common import load, say
from skysurf.cooperation.strategies import STRATEGIES


def register(sub) -> None:
    run = sub.add_parser("run", help="fly a scenario (default: the paper area, 4 gliders, 1 h)")
    run.add_argument("scenario", nargs="?", default=None, help="scenario TOML file")
    run.add_argument("--gliders", type=int, default=None, help="number of gliders")
    run.add_argument("--strategy", default=None, help=f"one of: {', '.join(STRATEGIES.names())}")
    run.add_argument("--seed", type=int, default=None, help="scenario seed")
    run.add_argument("--duration-h", type=float, default=None, help="mission length in hours")
    run.add_argument("--aircraft", metavar="DIR", default=None, help="airframe folder")
    run.add_argument("--out", metavar="DIR", default=None, help="run folder")
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    run.add_argument("--report", action="store_true", help="add the report to the run folder")
    run.set_defaults(func=cmd)


def cmd(args: argparse.Namespace) -> int:
    import sys as _sys
    from datetime import UTC, datetime
    from pathlib import Path

    from skysurf.config.loader import dump_scenario
    from skysurf.sim.mission import Mission
    from skysurf.sim.run import free_run_dir, summary_table, write_run

    scenario, path = load(args)
    started = datetime.now(UTC)
    mission = Mission(scenario, path)
    out = (
        Path(args.out)
        if args.out
        else free_run_dir(
            Path("runs") / f"{scenario.name}_{scenario.strategy}_g{scenario.gliders.count}"
            f"_s{scenario.seed}"
        )
    )
    duration = mission.duration_s
    bar = None
    show = scenario.output.progress and not args.quiet and _sys.stderr.isatty()
    if show and duration > 120.0:
        from tqdm import tqdm

        bar = tqdm(
            total=round(duration),
            unit="sim-s",
            desc=scenario.name,
            file=_sys.stderr,
            leave=False,
            mininterval=0.5,
        )
    last = [0.0]

    def progress(t_s: float) -> None:
        if bar is not None and t_s - last[0] >= 10.0:
            bar.update(round(t_s - last[0]))
            last[0] = t_s

    result = mission.run(progress)
    if bar is not None:
        bar.close()
    write_run(mission, result, out, dump_scenario(scenario), started)
    say(summary_table(result.summary))
    if args.report:
        from skysurf.analysis.report import write_report

        say(f"report: {write_report(out)}")
    say(f"run folder: {out}")
    return 0
