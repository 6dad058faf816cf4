"""`skysurf campaign`: strategies x fleet sizes x seeds as independent runs."""

from __future__ import annotations

from pathlib import Path

from skysurf.cooperation.strategies import STRATEGIES, campaign_strategies
from skysurf.experiments.campaign import (
    EXECUTORS,
    CampaignSpec,
    parse_fleet,
    parse_seeds,
    parse_strategies,
    run_campaign,
)

_SOURCE = "command line"


def register(sub) -> None:
    cam = sub.add_parser("campaign", help="strategies x fleet sizes x seeds as independent runs")
    cam.add_argument("scenario", help="scenario TOML file")
    cam.add_argument("--gliders", default=None, help="fleet sizes, e.g. 2-6 or 2,4")
    cam.add_argument(
        "--strategies",
        default=None,
        help=f"all (the campaign's: {', '.join(campaign_strategies())}), or a comma-separated "
        f"list of: {', '.join(STRATEGIES.names())}",
    )
    cam.add_argument("--seeds", type=int, default=None, help="seeds 1..N per cell")
    cam.add_argument("--duration-h", type=float, default=None, help="mission length in hours")
    cam.add_argument("--out", metavar="DIR", default=None, help="campaign folder")
    cam.add_argument("--executor", choices=["process", "dask"], default="process")
    cam.add_argument("--address", default=None, help="Dask scheduler address")
    cam.add_argument("--workers", type=int, default=None, help="worker processes")
    cam.add_argument("--resume", action="store_true", help="skip finished runs")
    cam.add_argument("--quiet", action="store_true", help="no progress bar")
    cam.set_defaults(func=campaign_cli)


DEFAULT_FLEET = "2-6"
DEFAULT_STRATEGIES = "all"
DEFAULT_SEEDS = 1


def campaign_cli(args) -> int:
    """`skysurf campaign`: the parsed argparse namespace in, an exit code out.

    Reads ``scenario`` (required), ``gliders`` (default "2-6"), ``strategies`` ("all"),
    ``seeds`` (1), ``duration_h``, ``out`` (default campaigns/<scenario name>, or a free
    variant of it unless resuming), ``executor`` ("process"), ``address``, ``resume``, and,
    if present, ``workers`` and ``quiet``. Prints a summary table to the console; returns 0
    when every run finished, 1 when some failed. Bad values raise InputError (exit 2).
    """
    from skysurf.config.loader import load_scenario
    from skysurf.errors import InputError
    from skysurf.experiments.tables import summary_text
    from skysurf.fdm.quiet import console

    if not getattr(args, "scenario", None):
        raise InputError(_SOURCE, "a campaign needs a scenario file", key="SCENARIO")
    scenario_path = Path(args.scenario)
    scenario = load_scenario(scenario_path)
    values = {
        "--gliders": (parse_fleet, getattr(args, "gliders", None) or DEFAULT_FLEET),
        "--strategies": (parse_strategies, getattr(args, "strategies", None) or DEFAULT_STRATEGIES),
        "--seeds": (parse_seeds, getattr(args, "seeds", None) or DEFAULT_SEEDS),
    }
    parsed = {}
    for key, (parse, value) in values.items():
        try:
            parsed[key] = parse(value)
        except ValueError as exc:
            raise InputError(_SOURCE, str(exc).split(": ", 1)[-1], key=key) from None
    # every fleet size must make a valid scenario (e.g. 1..6 gliders) before anything flies
    from skysurf.config.loader import scenario_with

    for n in parsed["--gliders"]:
        try:
            scenario_with(scenario, gliders=n, source=_SOURCE)
        except InputError as exc:
            raise InputError(_SOURCE, f"{n}: {exc.detail}", key="--gliders") from None
    resume = bool(getattr(args, "resume", False))
    out = getattr(args, "out", None)
    if out:
        out_dir = Path(out)
    else:
        from skysurf.sim.run import free_run_dir

        base = Path("campaigns") / scenario.name
        out_dir = base if resume else free_run_dir(base)
    executor = getattr(args, "executor", None) or "process"
    if executor not in EXECUTORS:
        raise InputError(_SOURCE, f"unknown executor {executor!r}", key="--executor")
    duration_h = getattr(args, "duration_h", None)
    try:
        spec = CampaignSpec(
            scenario_path,
            parsed["--gliders"],
            parsed["--strategies"],
            parsed["--seeds"],
            duration_h,
            out_dir,
        )
    except ValueError as exc:
        raise InputError(_SOURCE, str(exc), key="--duration-h") from None
    say = console()
    n_runs = len(spec.tasks())
    print(
        f"campaign: {n_runs} runs ({len(spec.strategies)} strategies x {len(spec.fleet)} fleet"
        f" sizes x {len(spec.seeds)} seeds) on the {executor} executor -> {out_dir}",
        file=say,
    )
    result = run_campaign(
        spec,
        executor=executor,
        address=getattr(args, "address", None),
        workers=getattr(args, "workers", None),
        resume=resume,
        progress=not getattr(args, "quiet", False),
    )
    print(summary_text(result.runs, result.gliders), file=say)
    print(
        f"{len(result.records)} runs: {result.n_flown} flown, {result.n_resumed} already"
        f" finished, {len(result.failed)} failed; wall {result.wall_s:.1f} s",
        file=say,
    )
    for rec in result.failed[:5]:
        print(f"  failed {rec.run_id}: {rec.error}", file=say)
    if len(result.failed) > 5:
        print(f"  ... and {len(result.failed) - 5} more (runs.parquet, column error)", file=say)
    print(f"campaign folder: {out_dir}", file=say)
    if result.tables:
        print(f"tables: {out_dir / 'tables'}", file=say)
    return 0 if result.ok else 1
