"""The `skysurf` command. User errors end in one line on stderr and exit code 2."""

from __future__ import annotations

import argparse
import json
import signal
import sys
from collections.abc import Sequence
from dataclasses import asdict

from skysurf import __version__
from skysurf.errors import SkysurfError
from skysurf.fdm.quiet import console, divert_native_stdout

EXIT_USER_ERROR = 2


def _say(text: str) -> None:
    print(text, file=console())


def _load(args: argparse.Namespace):
    """The scenario named on the command line (or the bundled default) with overrides."""
    from pathlib import Path

    from skysurf.config.loader import default_scenario, load_scenario, scenario_with

    if args.scenario:
        path = Path(args.scenario)
        scenario = load_scenario(path)
    else:
        path = None
        scenario = default_scenario()
    overrides = {}
    for key, attr in (
        ("gliders", "gliders"),
        ("strategy", "strategy"),
        ("seed", "seed"),
        ("duration_h", "duration_h"),
        ("aircraft", "aircraft"),
    ):
        value = getattr(args, attr, None)
        if value is not None:
            overrides[key] = value
    if overrides:
        scenario = scenario_with(scenario, source=path or "<default>", **overrides)
    return scenario, path


def _cmd_run(args: argparse.Namespace) -> int:
    import sys as _sys
    from datetime import UTC, datetime
    from pathlib import Path

    from skysurf.config.loader import dump_scenario
    from skysurf.sim.mission import Mission
    from skysurf.sim.run import free_run_dir, summary_table, write_run

    scenario, path = _load(args)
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
    _say(summary_table(result.summary))
    if args.report:
        from skysurf.analysis.report import write_report

        _say(f"report: {write_report(out)}")
    _say(f"run folder: {out}")
    return 0


def _run_dir(path: str):
    from pathlib import Path

    from skysurf.errors import InputError

    d = Path(path)
    if not (d / "summary.json").is_file():
        raise InputError(d, "not a finished run folder (no summary.json)")
    return d


def _cmd_replay(args: argparse.Namespace) -> int:
    from skysurf.analysis.replay import write_acmi, write_kml

    d = _run_dir(args.run_dir)
    out = write_acmi(d) if args.format == "acmi" else write_kml(d)
    _say(f"{args.format}: {out}")
    return 0


def _cmd_campaign(args: argparse.Namespace) -> int:
    from skysurf.experiments import campaign_cli

    return campaign_cli(args)


def _cmd_report(args: argparse.Namespace) -> int:
    from skysurf.analysis.report import write_report

    _say(f"report: {write_report(args.run_dir)}")  # a run or a campaign folder
    return 0


def _cmd_validate(args: argparse.Namespace) -> int:
    scenario, _ = _load(args)
    _say(
        f"{args.scenario}: ok ({scenario.name}: {scenario.gliders.count} gliders, "
        f"{scenario.duration_h:g} h, strategy {scenario.strategy}, seed {scenario.seed})"
    )
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    from skysurf.demo import format_rows, thermal_demo

    rows = thermal_demo(args.aircraft, duration_s=args.duration_s)
    if args.json:
        _say(json.dumps([asdict(r) for r in rows]))
        return 0
    _say("One glider on its JSBSim autopilot: glide to a fixed 3 m/s, 80 m Gedeon thermal,")
    _say("circle in it at 30 deg bank, climb.")
    _say(format_rows(rows))
    circling = [r for r in rows if r.phase == "circle"]
    if len(circling) >= 2:
        a, b = circling[0], circling[-1]
        rate = (b.alt_m - a.alt_m) / (b.t_s - a.t_s)
        _say(f"circled {b.t_s - a.t_s:.0f} s: {a.alt_m:.0f} m -> {b.alt_m:.0f} m ({rate:+.2f} m/s)")
    return 0


def _cmd_step_response(args: argparse.Namespace) -> int:
    from skysurf.autopilot.steps import measure_step, plot_step

    result = measure_step(args.channel, args.aircraft)
    if args.plot:
        plot_step(result, args.plot)
    d = result.to_dict()
    if args.json:
        _say(json.dumps(d))
        return 0
    unit = "deg" if result.unit == "rad" else result.unit
    scale = 57.29577951308232 if result.unit == "rad" else 1.0
    _say(f"{args.channel} step of {result.step * scale:+.3g} {unit} (JSBSim closed loop)")
    _say(f"  rise time      {d['rise_time_s']:7.2f} s")
    _say(f"  settling time  {d['settling_time_s']:7.2f} s   (bound {d['settle_bound_s']:.0f} s)")
    _say(f"  overshoot      {d['overshoot_pct']:7.1f} %   (bound {d['overshoot_bound_pct']:.0f} %)")
    _say(f"  steady error   {d['steady_state_error_pct']:7.2f} % of the step")
    _say(f"  at a limit     {', '.join(d['actuators_at_limit']) or 'none'}")
    _say(
        f"  {'ok' if d['ok'] else 'OUT OF BOUNDS'}" + (f"; plot: {args.plot}" if args.plot else "")
    )
    return 0


def _cmd_polar(args: argparse.Namespace) -> int:
    from skysurf.autopilot.polar import fly_polar

    polar = fly_polar(args.aircraft)
    _say(json.dumps(polar.to_dict()) if args.json else polar.format_table())
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="skysurf", description="Cooperative soaring gliders in JSBSim."
    )
    p.add_argument("--version", action="version", version=f"skysurf {__version__}")
    sub = p.add_subparsers(dest="command", required=True)

    run = sub.add_parser("run", help="fly a scenario (default: the paper area, 4 gliders, 1 h)")
    run.add_argument("scenario", nargs="?", default=None, help="scenario TOML file")
    run.add_argument("--gliders", type=int, default=None, help="number of gliders")
    run.add_argument("--strategy", default=None, help="strategy name")
    run.add_argument("--seed", type=int, default=None, help="scenario seed")
    run.add_argument("--duration-h", type=float, default=None, help="mission length in hours")
    run.add_argument("--aircraft", metavar="DIR", default=None, help="airframe folder")
    run.add_argument("--out", metavar="DIR", default=None, help="run folder")
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    run.add_argument("--report", action="store_true", help="add the report to the run folder")
    run.set_defaults(func=_cmd_run)

    cam = sub.add_parser("campaign", help="strategies x fleet sizes x seeds as independent runs")
    cam.add_argument("scenario", help="scenario TOML file")
    cam.add_argument("--gliders", default=None, help="fleet sizes, e.g. 2-6 or 2,4")
    cam.add_argument("--strategies", default=None, help="all, or a comma-separated list")
    cam.add_argument("--seeds", type=int, default=None, help="seeds 1..N per cell")
    cam.add_argument("--duration-h", type=float, default=None, help="mission length in hours")
    cam.add_argument("--out", metavar="DIR", default=None, help="campaign folder")
    cam.add_argument("--executor", choices=["process", "dask"], default="process")
    cam.add_argument("--address", default=None, help="Dask scheduler address")
    cam.add_argument("--workers", type=int, default=None, help="worker processes")
    cam.add_argument("--resume", action="store_true", help="skip finished runs")
    cam.add_argument("--quiet", action="store_true", help="no progress bar")
    cam.set_defaults(func=_cmd_campaign)

    rep = sub.add_parser("replay", help="write a Tacview ACMI or KML file into a run folder")
    rep.add_argument("run_dir", help="run folder")
    rep.add_argument("--format", choices=["acmi", "kml"], default="acmi")
    rep.set_defaults(func=_cmd_replay)

    rpt = sub.add_parser("report", help="write figures and a page into a run folder")
    rpt.add_argument("run_dir", help="run folder")
    rpt.set_defaults(func=_cmd_report)

    val = sub.add_parser("validate", help="check a scenario file without flying it")
    val.add_argument("scenario", help="scenario TOML file")
    val.set_defaults(func=_cmd_validate)

    demo = sub.add_parser("demo", help="one glider on its autopilot: glide, circle, climb")
    demo.add_argument("--aircraft", metavar="DIR", default=None, help="airframe folder")
    demo.add_argument("--duration-s", type=float, default=180.0, help="simulated seconds")
    demo.add_argument("--json", action="store_true", help="print the rows as JSON")
    demo.set_defaults(func=_cmd_demo)

    pol = sub.add_parser("polar", help="fly the glide polar in JSBSim")
    pol.add_argument("--aircraft", metavar="DIR", default=None, help="airframe folder")
    pol.add_argument("--json", action="store_true", help="print JSON")
    pol.set_defaults(func=_cmd_polar)

    st = sub.add_parser("step-response", help="step one autopilot channel in closed loop")
    st.add_argument(
        "--channel", required=True, choices=["roll", "pitch", "heading", "altitude", "airspeed"]
    )
    st.add_argument("--aircraft", metavar="DIR", default=None, help="airframe folder")
    st.add_argument("--json", action="store_true", help="print JSON")
    st.add_argument("--plot", metavar="FILE", default=None, help="write a PNG of the response")
    st.set_defaults(func=_cmd_step_response)
    from skysurf import cli_paths

    cli_paths.register(sub)
    from skysurf import cli_tune

    cli_tune.register(sub)
    return p


def _interrupt_on_sigterm(signum, frame) -> None:
    raise KeyboardInterrupt


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    divert_native_stdout()
    # `kill` and batch schedulers send SIGTERM: take the same path as Ctrl-C, so that a
    # campaign stops its workers and records what finished instead of leaving them orphaned
    signal.signal(signal.SIGTERM, _interrupt_on_sigterm)
    try:
        return int(args.func(args) or 0)
    except SkysurfError as exc:
        print(f"skysurf: error: {exc}", file=sys.stderr)
        return EXIT_USER_ERROR
    except KeyboardInterrupt:
        print("skysurf: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
