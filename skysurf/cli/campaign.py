"""`skysurf campaign`: strategies x fleet sizes x seeds as independent runs."""

from __future__ import annotations

from pathlib import Path

from skysurf.cli import options as opt
from skysurf.cli._common import say, say_json
from skysurf.experiments.campaign import (
    EXECUTORS,
    CampaignSpec,
    parse_strategies,
    run_campaign,
)

_SOURCE = opt.WHERE
DEFAULT_FLEET = "2-6"
DEFAULT_STRATEGIES = "all"
DEFAULT_SEEDS = (1,)


def register(sub) -> None:
    cam = sub.add_parser("campaign", help="strategies x fleet sizes x seeds as independent runs")
    opt.add_scenario(cam)
    opt.add_gliders(cam, several=True)
    opt.add_strategies(cam)
    opt.add_seeds(cam)
    opt.add_seed(cam, help="one seed (the same as --seeds K-K)")
    opt.add_duration_h(cam)
    opt.add_aircraft(cam)
    opt.add_out(cam, "campaign folder")
    opt.add_force(cam)
    cam.add_argument("--executor", choices=list(EXECUTORS), default="process")
    cam.add_argument("--address", default=None, help="Dask scheduler address")
    cam.add_argument("--workers", type=int, default=None, help="worker processes")
    cam.add_argument("--resume", action="store_true", help="skip finished runs")
    opt.add_quiet(cam)
    opt.add_json(cam)
    cam.set_defaults(func=campaign_cli)


def _spec(args) -> CampaignSpec:
    """The campaign the options describe; every bad value is an InputError naming it."""
    from skysurf.config.loader import load_scenario, scenario_with
    from skysurf.errors import InputError

    if not getattr(args, "scenario", None):
        raise InputError(_SOURCE, "a campaign needs a scenario file", key="SCENARIO")
    scenario_path = Path(args.scenario)
    scenario = load_scenario(scenario_path)
    fleet = opt.int_list(getattr(args, "gliders", None) or DEFAULT_FLEET, "--gliders", minimum=1)
    try:
        strategies = parse_strategies(getattr(args, "strategies", None) or DEFAULT_STRATEGIES)
    except ValueError as exc:
        raise InputError(_SOURCE, str(exc).split(": ", 1)[-1], key="--strategies") from None
    seeds = opt.seed_list(args, DEFAULT_SEEDS)
    # every fleet size must make a valid scenario (e.g. 1..6 gliders) before anything flies
    for n in fleet:
        try:
            scenario_with(scenario, gliders=n, source=_SOURCE)
        except InputError as exc:
            raise InputError(_SOURCE, f"{n}: {exc.detail}", key="--gliders") from None
    aircraft = _aircraft(scenario, scenario_path, getattr(args, "aircraft", None))
    resume, force = bool(getattr(args, "resume", False)), bool(getattr(args, "force", False))
    if resume and force:
        raise InputError(_SOURCE, "--resume keeps the runs that --force would remove", "--force")
    out = getattr(args, "out", None)
    if out:
        out_dir = Path(out) if resume else opt.claim_output(Path(out), force, also="or --resume it")
    else:
        from skysurf.sim.run import free_run_dir

        base = Path("campaigns") / scenario.name
        out_dir = base if resume else free_run_dir(base)
    try:
        return CampaignSpec(
            scenario_path,
            fleet,
            strategies,
            seeds,
            getattr(args, "duration_h", None),
            out_dir,
            aircraft,
        )
    except ValueError as exc:
        raise InputError(_SOURCE, str(exc), key="--duration-h") from None


def _aircraft(scenario, scenario_path: Path, aircraft: str | None) -> str | None:
    """``--aircraft`` as every worker will find it (an absolute folder or a bundled name),
    checked before anything flies; None keeps the scenario's airframe."""
    if aircraft is None:
        return None
    from skysurf.config.loader import resolve_aircraft_folder, scenario_with
    from skysurf.errors import InputError
    from skysurf.fdm.airframe import resolve_airframe

    with_it = scenario_with(scenario, aircraft=aircraft, source=_SOURCE)
    try:
        folder = resolve_aircraft_folder(with_it, None)
    except InputError as exc:
        raise InputError(_SOURCE, exc.detail, key="--aircraft") from None
    resolve_airframe(folder)  # AirframeError names the file at fault
    return with_it.aircraft.folder


def campaign_cli(args) -> int:
    """`skysurf campaign`: the parsed argparse namespace in, an exit code out.

    Reads ``scenario`` (required), ``gliders`` (default "2-6"), ``strategies`` ("all"),
    ``seeds`` (a list or range; a bare N, deprecated, means 1..N) or ``seed`` (default
    seed 1), ``duration_h``, ``out`` (default campaigns/<scenario name>, or a free variant
    of it unless resuming), ``force``, ``executor`` ("process"), ``address``, ``resume``,
    and, if present, ``workers``, ``quiet`` and ``json``. Prints a summary to the console;
    returns 0 when every run finished, 1 when some failed. Bad values raise a SkysurfError
    (exit 2).
    """
    from skysurf.errors import InputError
    from skysurf.experiments.tables import summary_text

    spec = _spec(args)
    executor = getattr(args, "executor", None) or "process"
    if executor not in EXECUTORS:
        raise InputError(_SOURCE, f"unknown executor {executor!r}", key="--executor")
    as_json = bool(getattr(args, "json", False))
    n_runs = len(spec.tasks())
    if not as_json:
        say(
            f"campaign: {n_runs} runs ({len(spec.strategies)} strategies x {len(spec.fleet)}"
            f" fleet sizes x {len(spec.seeds)} seeds) on the {executor} executor ->"
            f" {spec.out_dir}"
        )
    result = run_campaign(
        spec,
        executor=executor,
        address=getattr(args, "address", None),
        workers=getattr(args, "workers", None),
        resume=bool(getattr(args, "resume", False)),
        progress=not getattr(args, "quiet", False),
    )
    if as_json:
        say_json(
            {
                "campaign_dir": str(spec.out_dir),
                "runs": len(result.records),
                "flown": result.n_flown,
                "resumed": result.n_resumed,
                "failed": {r.run_id: r.error for r in result.failed},
                "wall_s": result.wall_s,
                "tables": str(spec.out_dir / "tables") if result.tables else None,
            }
        )
        return 0 if result.ok else 1
    say(summary_text(result.runs, result.gliders))
    say(
        f"{len(result.records)} runs: {result.n_flown} flown, {result.n_resumed} already"
        f" finished, {len(result.failed)} failed; wall {result.wall_s:.1f} s"
    )
    for rec in result.failed[:5]:
        say(f"  failed {rec.run_id}: {rec.error}")
    if len(result.failed) > 5:
        say(f"  ... and {len(result.failed) - 5} more (runs.parquet, column error)")
    say(f"campaign folder: {spec.out_dir}")
    if result.tables:
        say(f"tables: {spec.out_dir / 'tables'}")
    return 0 if result.ok else 1
