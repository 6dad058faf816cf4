"""The path benchmark as an experiment: its `[bench_paths]` scenario section loaded and
checked, every instance planned, the outputs written and the verdict drawn.

Outputs in the folder: ``results.csv`` (one row per planner, instance and glider),
``table.csv`` and ``table.md`` (the summary, like the paper's Table tab_path), ``paths.png``
(one instance) and ``summary.json``; every file is written atomically. The scenario is a
regular skysurf scenario with a `[bench_paths]` section
(:class:`skysurf.bench.config.BenchPathsConfig`). Until the main scenario schema
knows that section, it is taken out of the TOML here and validated on its own; the rest must
be a valid scenario. This module sits above planning (it hands the benchmark the world's zone
generator), which never imports the world.
"""

from __future__ import annotations

import json
import math
import sys
import time
import tomllib
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from skysurf.errors import InputError

__all__ = ["SECTION", "load_bench_config", "run_bench_paths"]

SECTION = "bench_paths"


def _pydantic_key_message(exc: ValidationError) -> tuple[str, str]:
    err = exc.errors()[0]
    loc = ".".join(str(p) for p in (SECTION, *err["loc"]))
    kind = err["type"]
    if kind == "extra_forbidden":
        msg = "unknown key"
    elif kind == "missing":
        msg = "missing key"
    elif kind == "value_error":
        cause = (err.get("ctx") or {}).get("error")
        msg = str(cause) if cause is not None else err["msg"]
        loc = SECTION if not err["loc"] else loc
    else:
        msg = f"{err['msg']}, got {err.get('input')!r}"
    more = len(exc.errors()) - 1
    if more:
        msg += f" (and {more} more error{'s' if more > 1 else ''})"
    return loc, " ".join(msg.split())


def load_bench_config(path: str | Path, **overrides: Any):
    """The `[bench_paths]` section of a scenario file, validated (InputError on any problem)."""
    from skysurf.bench.config import BenchPathsConfig
    from skysurf.config.loader import parse_scenario

    p = Path(path)
    if not p.is_file():
        raise InputError(p, "scenario file not found")
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise InputError(p, "not a UTF-8 text file") from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(p, f"malformed TOML: {' '.join(str(exc).split())}") from None
    section = data.pop(SECTION, None)
    if section is None:
        raise InputError(p, f"no [{SECTION}] section", key=SECTION)
    if not isinstance(section, dict):
        raise InputError(p, "should be a table", key=SECTION)
    try:  # the rest must be a valid regular scenario (the schema may already know the section)
        parse_scenario({**data, SECTION: section}, p)
    except InputError as exc:
        if not (exc.key or "").startswith(SECTION):
            raise
        parse_scenario(data, p)
    merged = {**section, **{k: v for k, v in overrides.items() if v is not None}}
    try:
        return BenchPathsConfig.model_validate(merged)
    except ValidationError as exc:
        key, msg = _pydantic_key_message(exc)
        raise InputError(p, msg, key=key) from None


def run_bench_paths(cfg, out: Path, show_progress: bool = True) -> dict[str, Any]:
    """Run the benchmark and write its outputs into ``out``; returns the summary dict
    (with the verdict of HwH against RRT*, :func:`skysurf.bench.verdict.acceptance`)."""
    from skysurf.atomic import write_atomic
    from skysurf.bench.figure import plot_paths
    from skysurf.bench.instances import make_instance
    from skysurf.bench.metrics import summarise
    from skysurf.bench.planners import anytime_planners
    from skysurf.bench.runner import run_instance
    from skysurf.bench.table import markdown_table, write_csv
    from skysurf.bench.verdict import acceptance
    from skysurf.world.nofly import random_irregular_zones

    out.mkdir(parents=True, exist_ok=True)
    bar = _progress_bar(cfg.instances * len(cfg.planners)) if show_progress else None
    results = []
    fig_index = min(cfg.figure_instance, cfg.instances - 1)
    fig_paths = None
    fig_inst = None
    started = time.perf_counter()
    for i in range(cfg.instances):
        try:
            inst = make_instance(cfg, i, random_irregular_zones)
        except ValueError as exc:
            raise InputError("bench_paths", f"instance {i}: {exc}", key="zones") from None
        run = run_instance(cfg, inst, progress=(lambda _n: bar.update(1)) if bar else None)
        results.extend(run.results)
        if i == fig_index:
            fig_paths, fig_inst = run.paths, inst
    if bar is not None:
        bar.close()
    wall_s = time.perf_counter() - started
    summary = summarise(results, cfg.planners, anytime_planners())
    write_csv(out / "results.csv", [r.row() for r in results])
    write_csv(out / "table.csv", [s.row() for s in summary])
    write_atomic(out / "table.md", markdown_table(summary, cfg, cfg.instances, results))
    if fig_paths is not None and fig_inst is not None:
        plot_paths(fig_inst, fig_paths, out / "paths.png", cfg.region_m)
    verdict = acceptance(results, cfg)
    doc = {
        "instances": cfg.instances,
        "gliders": cfg.gliders,
        "seed": cfg.seed,
        "budget_s": cfg.budget_s,
        "wall_s": round(wall_s, 2),
        "planners": [s.row() for s in summary],
        "acceptance": verdict,
        "config": json.loads(cfg.model_dump_json()),
    }
    write_atomic(out / "summary.json", json.dumps(_no_nan(doc), indent=2, allow_nan=False))
    return doc


def _progress_bar(total: int):
    from tqdm import tqdm

    return tqdm(
        total=total, unit="plan", desc="bench-paths", file=sys.stderr, leave=False, mininterval=0.5
    )


def _no_nan(v: Any) -> Any:
    """JSON has no NaN: undefined figures (never reached, not applicable) become null."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _no_nan(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_no_nan(x) for x in v]
    return v
