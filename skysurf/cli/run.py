"""`skysurf run`: fly one scenario and write its run folder."""

from __future__ import annotations

import argparse

from skysurf.cli import options as opt
from skysurf.cli._common import load, say, say_json


def register(sub) -> None:
    run = sub.add_parser("run", help="fly a scenario (default: the paper area, 4 gliders, 1 h)")
    opt.add_scenario(run, optional=True)
    opt.add_gliders(run, several=False)
    opt.add_strategy(run)
    opt.add_seed(run)
    opt.add_duration_h(run)
    opt.add_thermal_model(run)
    opt.add_sensing(run)
    opt.add_aircraft(run)
    opt.add_out(run, "run folder")
    opt.add_force(run)
    opt.add_quiet(run)
    opt.add_json(run)
    run.add_argument("--report", action="store_true", help="add the report to the run folder")
    run.set_defaults(func=cmd)


def cmd(args: argparse.Namespace) -> int:
    import sys as _sys
    from datetime import UTC, datetime
    from pathlib import Path

    from skysurf.config.loader import dump_scenario

    scenario, path = load(args)  # first: a bad scenario is refused before JSBSim and pandas load
    from skysurf.sim.mission import Mission
    from skysurf.sim.run import free_run_dir, summary_table, write_run

    if args.out:
        out = opt.claim_output(Path(args.out), args.force)
    else:
        out = free_run_dir(
            Path("runs") / f"{scenario.name}_{scenario.strategy}_g{scenario.gliders.count}"
            f"_s{scenario.seed}"
        )
    started = datetime.now(UTC)
    mission = Mission(scenario, path)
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
    report = None
    if args.report:
        from skysurf.analysis.report import write_report

        report = write_report(out)
    if args.json:
        doc = {"run_dir": str(out), "summary": result.summary.to_dict()}
        say_json({**doc, "report": str(report)} if report else doc)
        return 0
    say(summary_table(result.summary))
    if report:
        say(f"report: {report}")
    say(f"run folder: {out}")
    return 0
