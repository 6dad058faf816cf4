"""Campaigns: many independent runs (strategy x fleet size x seed) on one executor.

One code path serves every executor: the runs are submitted to a
``concurrent.futures.Executor`` and collected with ``as_completed``. The executor is a
``ProcessPoolExecutor`` (the default) or, for a cluster, the executor a
``distributed.Client`` hands out (``client.get_executor()``), either connected to a
scheduler address or to a ``LocalCluster`` on loopback.

Layout of a campaign folder::

    campaign.json            the spec (and the scenario's fingerprint, checked on resume)
    runs/<run_id>/           one run folder each (skysurf.runfolder); summary.json marks it finished
    runs.parquet             one row per finished run (also failed ones, status "error")
    gliders.parquet          one row per glider per finished run
    tables/                  the paper's tables as CSV and Markdown (skysurf.experiments.tables)

runs.parquet and gliders.parquet are rewritten atomically after every completed run, and
every run folder ends with its summary.json, so a killed campaign loses at most the runs in
flight and ``resume=True`` picks up where it stopped. With a remote Dask cluster the
campaign folder must be on a file system the workers share, and skysurf must be installed
on every worker.

This module imports neither numpy nor pandas at import time: a spawned worker process
imports it before the BLAS/OpenMP thread limits are set, and numpy reads them when it loads.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import json
import math
import multiprocessing
import os
import re
import shutil
import sys
import time
import traceback
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING

from skysurf.runfolder import names, write_atomic, write_json

if TYPE_CHECKING:
    from skysurf.runfolder import Summary

__all__ = [
    "EXECUTORS",
    "THREAD_ENV",
    "CampaignResult",
    "CampaignSpec",
    "RunRecord",
    "RunTask",
    "parse_fleet",
    "parse_seeds",
    "parse_strategies",
    "run_campaign",
    "run_id",
    "run_one",
]

EXECUTORS = ("process", "dask")
THREAD_ENV = (
    "OMP_NUM_THREADS",
    "OPENBLAS_NUM_THREADS",
    "MKL_NUM_THREADS",
    "BLIS_NUM_THREADS",
    "VECLIB_MAXIMUM_THREADS",
    "NUMEXPR_NUM_THREADS",
)
"""Environment variables pinned to 1 in every worker (one run per core, no oversubscription)."""

_NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")
_ERROR = "error.json"
_SOURCE = "command line"


# --------------------------------------------------------------------------------------------
# Parsing the command line's values
# --------------------------------------------------------------------------------------------


def parse_fleet(text: str | int | Sequence[int]) -> tuple[int, ...]:
    """Fleet sizes from "2-6", "2,4", "3" or "2-3,6" (ascending, without repeats)."""
    from skysurf.ranges import parse_int_list

    try:
        return parse_int_list(text, minimum=1)
    except ValueError as exc:
        raise ValueError(f"fleet sizes: {exc} (a fleet has at least 1 glider)") from None


def parse_strategies(text: str | Sequence[str]) -> tuple[str, ...]:
    """Strategy names from "all" (the registered strategies flown in campaigns, in
    registration order: the paper's five) or "A,B" ("all" may be mixed in: "all,oracle");
    an alias such as ``proposed`` becomes its name (``proposed-rho1``); repeats are dropped,
    the order is kept. Unknown names raise ValueError listing the registered ones."""
    from skysurf.cooperation.strategies import STRATEGIES, campaign_strategies

    items = [p.strip() for p in text.split(",")] if isinstance(text, str) else list(text)
    out: list[str] = []
    for item in items:
        if not item:
            raise ValueError(f"strategies: empty item in {text!r} (expected 'all' or 'A,B')")
        names = campaign_strategies() if item == "all" else (item,)
        for name in names:
            if name not in STRATEGIES:
                known = ", ".join(["all", *STRATEGIES.names()])
                raise ValueError(f"strategies: unknown strategy {name!r}; registered: {known}")
            name = STRATEGIES.canonical(name)
            if name not in out:
                out.append(name)
    return tuple(out)


def parse_seeds(n: int | str) -> tuple[int, ...]:
    """Seeds from "1-5", "3,7" or "1-3,9"; a bare number N (the older spelling) means the
    seeds 1..N."""
    from skysurf.ranges import is_bare_number, parse_int_list

    if is_bare_number(n):
        k = int(n)
        if k < 1:
            raise ValueError(f"seeds: expected a whole number of seeds >= 1, got {n!r}")
        return tuple(range(1, k + 1))
    try:
        return parse_int_list(n, minimum=0)
    except ValueError as exc:
        raise ValueError(f"seeds: {exc}") from None


def run_id(strategy: str, n_gliders: int, seed: int) -> str:
    """The stable id (and folder name) of one run, e.g. ``s-non-cooperative_g4_seed2``."""
    return f"s-{strategy}_g{n_gliders}_seed{seed}"


# --------------------------------------------------------------------------------------------
# The spec, a task, a record
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RunTask:
    """One run to fly: everything a worker needs, small and picklable."""

    run_id: str
    scenario_path: Path
    strategy: str
    n_gliders: int
    seed: int
    duration_h: float | None
    run_dir: Path
    aircraft: str | None = None  # an airframe folder replacing the scenario's (None: keep)


@dataclass(frozen=True)
class CampaignSpec:
    """What a campaign flies: every (strategy, fleet size, seed) of the scenario, once."""

    scenario: Path
    fleet: tuple[int, ...]
    strategies: tuple[str, ...]
    seeds: tuple[int, ...]
    duration_h: float | None = None
    out_dir: Path = Path("campaign")
    aircraft: str | None = None  # an airframe folder for every run (None: the scenario's)

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "scenario", Path(self.scenario))
        set_(self, "out_dir", Path(self.out_dir))
        set_(self, "fleet", tuple(self.fleet))
        set_(self, "strategies", tuple(self.strategies))
        set_(self, "seeds", tuple(self.seeds))
        if not self.fleet or any(
            isinstance(n, bool) or not isinstance(n, int) or n < 1 for n in self.fleet
        ):
            raise ValueError(f"fleet sizes must be integers >= 1, got {self.fleet!r}")
        if not self.seeds or any(
            isinstance(s, bool) or not isinstance(s, int) or s < 0 for s in self.seeds
        ):
            raise ValueError(f"seeds must be integers >= 0, got {self.seeds!r}")
        if not self.strategies or any(
            not isinstance(s, str) or not _NAME_RE.match(s) for s in self.strategies
        ):
            raise ValueError(
                f"strategies must be names like 'zero-knowledge', got {self.strategies!r}"
            )
        for what, values in (
            ("fleet size", self.fleet),
            ("strategy", self.strategies),
            ("seed", self.seeds),
        ):
            if len(set(values)) != len(values):
                raise ValueError(f"repeated {what} in {values!r}")
        if self.duration_h is not None and not (
            isinstance(self.duration_h, int | float)
            and math.isfinite(self.duration_h)
            and self.duration_h > 0
        ):
            raise ValueError(f"duration_h must be a number > 0, got {self.duration_h!r}")

    @property
    def runs_dir(self) -> Path:
        return self.out_dir / "runs"

    def tasks(self) -> list[RunTask]:
        """Every run, in the canonical order (strategy as given, fleet size, seed)."""
        scenario = self.scenario.resolve()
        return [
            RunTask(
                run_id(s, n, k),
                scenario,
                s,
                n,
                k,
                self.duration_h,
                (self.runs_dir / run_id(s, n, k)).resolve(),
                self.aircraft,
            )
            for s in self.strategies
            for n in self.fleet
            for k in self.seeds
        ]

    def to_dict(self) -> dict:
        return {
            "scenario": str(self.scenario.resolve()),
            "fleet": list(self.fleet),
            "strategies": list(self.strategies),
            "seeds": list(self.seeds),
            "duration_h": self.duration_h,
            "out_dir": str(self.out_dir.resolve()),
            **({"aircraft": self.aircraft} if self.aircraft is not None else {}),
        }


@dataclass
class RunRecord:
    """What one run gave: its summary's figures and its gliders (or the error)."""

    run_id: str
    strategy: str
    n_gliders: int
    seed: int
    status: str  # the run's own status ("ok", "degraded") or "error"
    wall_s: float
    summary: dict = field(default_factory=dict)  # scalar figures of summary.json (+ extras)
    gliders: list[dict] = field(default_factory=list)
    error: str | None = None
    resumed: bool = False

    @classmethod
    def from_summary(
        cls, task: RunTask, summary: Summary, *, targets_seen_by_several: int | None
    ) -> RunRecord:
        """A run's record from its summary and its count of targets seen by several gliders
        (``runfolder.targets_seen_by_several``)."""
        scalars = summary.scalars()
        scalars["constraints"] = summary.to_dict()["constraints"]
        scalars["targets_seen_by_several"] = targets_seen_by_several
        gliders = summary.to_dict()["gliders"]
        return cls(
            task.run_id,
            task.strategy,
            task.n_gliders,
            task.seed,
            str(summary.status),
            float(summary.wall_s),
            scalars,
            gliders,
        )

    @classmethod
    def from_folder(cls, task: RunTask) -> RunRecord:
        """A finished run read back from its folder."""
        from skysurf.runfolder import RunFolder

        run = RunFolder.open(task.run_dir)
        rec = cls.from_summary(
            task, run.summary, targets_seen_by_several=run.targets_seen_by_several
        )
        rec.resumed = True
        return rec

    @classmethod
    def failed(cls, task: RunTask, message: str, wall_s: float) -> RunRecord:
        return cls(
            task.run_id, task.strategy, task.n_gliders, task.seed, "error", wall_s, error=message
        )

    def run_row(self) -> dict:
        row = {
            "run_id": self.run_id,
            "strategy": self.strategy,
            "n_gliders": self.n_gliders,
            "seed": self.seed,
            "status": self.status,
            "error": self.error,
            "wall_s": self.wall_s,
        }
        for k, v in self.summary.items():
            if k not in row and (v is None or isinstance(v, str | int | float | bool)):
                row[k] = v
        for k, v in (self.summary.get("constraints") or {}).items():  # flattened: min sep, ...
            if k not in row and (v is None or isinstance(v, int | float | bool)):
                row[k] = v
        return row

    def glider_rows(self) -> list[dict]:
        base = {
            "run_id": self.run_id,
            "strategy": self.strategy,
            "n_gliders": self.n_gliders,
            "seed": self.seed,
            "duration_s": self.summary.get("duration_s"),
        }
        rows = []
        for g in self.gliders:
            row = dict(base, glider_id=g.get("id"))
            row.update({k: v for k, v in g.items() if k != "id" and not isinstance(v, dict | list)})
            rows.append(row)
        return rows


# --------------------------------------------------------------------------------------------
# The worker
# --------------------------------------------------------------------------------------------


def limit_threads() -> None:
    """Pin BLAS/OpenMP pools to one thread (effective if numpy is not loaded yet)."""
    for name in THREAD_ENV:
        os.environ[name] = "1"


def _init_worker() -> None:
    limit_threads()
    _exit_with_parent(os.getppid())


def _exit_with_parent(parent_pid: int, poll_s: float = 1.0) -> None:
    """A pool worker ends itself within ``poll_s`` of its campaign's death (SIGKILL, a lost
    session): otherwise it flies its current run to the end for nobody."""
    import threading

    def watch() -> None:
        while os.getppid() == parent_pid:
            time.sleep(poll_s)
        os._exit(1)

    threading.Thread(target=watch, name="exit-with-parent", daemon=True).start()


def run_one(task: RunTask) -> RunRecord:
    """Fly one run and write its folder; never raises: a failure is a record with status
    "error" (and an error.json in the run folder). A leftover folder is replaced."""
    limit_threads()
    t0 = time.perf_counter()
    try:
        from skysurf.config.loader import dump_scenario, load_scenario, scenario_with
        from skysurf.runfolder import targets_seen_by_several
        from skysurf.sim.mission import Mission
        from skysurf.sim.run import write_run

        if task.run_dir.exists():
            shutil.rmtree(task.run_dir)
        base = load_scenario(task.scenario_path)
        scenario = scenario_with(
            base,
            gliders=task.n_gliders,
            strategy=task.strategy,
            seed=task.seed,
            duration_h=task.duration_h,
            aircraft=task.aircraft,
            source=task.scenario_path,
        )
        started = datetime.now(UTC)
        mission = Mission(scenario, task.scenario_path)
        result = mission.run()
        several = targets_seen_by_several(result.frames[names.table_name(names.DETECTIONS)])
        write_run(mission, result, task.run_dir, dump_scenario(scenario), started)
        return RunRecord.from_summary(task, result.summary, targets_seen_by_several=several)
    except Exception as exc:
        message = f"{type(exc).__name__}: {exc}"
        wall_s = time.perf_counter() - t0
        with contextlib.suppress(OSError):
            task.run_dir.mkdir(parents=True, exist_ok=True)
            write_json(
                task.run_dir / _ERROR,
                {"run_id": task.run_id, "error": message, "traceback": traceback.format_exc()},
            )
        return RunRecord.failed(task, message, wall_s)


# --------------------------------------------------------------------------------------------
# Files
# --------------------------------------------------------------------------------------------


RUN_KEY_COLUMNS = ("run_id", "strategy", "n_gliders", "seed", "status", "error", "wall_s")
GLIDER_KEY_COLUMNS = ("run_id", "strategy", "n_gliders", "seed", "duration_s", "glider_id")


def _frames(records: list[RunRecord]):
    import pandas as pd

    runs = pd.DataFrame([r.run_row() for r in records], columns=None)
    if runs.empty:
        runs = pd.DataFrame(columns=list(RUN_KEY_COLUMNS))
    rows = [row for r in records for row in r.glider_rows()]
    gliders = pd.DataFrame(rows) if rows else pd.DataFrame(columns=list(GLIDER_KEY_COLUMNS))
    return runs, gliders


def _write_results(out_dir: Path, records: list[RunRecord]):
    runs, gliders = _frames(records)
    write_atomic(out_dir / "runs.parquet", runs)
    write_atomic(out_dir / "gliders.parquet", gliders)
    return runs, gliders


def _scenario_fingerprint(path: Path) -> tuple[str, str]:
    """The scenario's name and the sha256 of its resolved text (comments do not count)."""
    import hashlib

    from skysurf.config.loader import dump_scenario, load_scenario

    sc = load_scenario(path)
    return sc.name, hashlib.sha256(dump_scenario(sc).encode("utf-8")).hexdigest()


def _prepare_folder(spec: CampaignSpec, resume: bool, executor: str) -> dict:
    """Check the folder against the spec (InputError if it holds another campaign) and write
    campaign.json; return its content."""
    from skysurf import __version__
    from skysurf.errors import InputError

    name, sha = _scenario_fingerprint(spec.scenario)
    meta_path = spec.out_dir / "campaign.json"
    old: dict = {}
    if meta_path.is_file():
        try:
            old = json.loads(meta_path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            old = {}
    has_runs = spec.runs_dir.is_dir() and any(spec.runs_dir.iterdir())
    if not resume and (has_runs or meta_path.exists()):
        raise InputError(
            spec.out_dir,
            "already holds a campaign; resume it (--resume) or choose another --out",
        )
    if resume and old:
        if old.get("scenario_sha256") != sha:
            raise InputError(
                meta_path,
                f"the campaign was flown with another scenario (now {spec.scenario}, changed"
                " or different); choose another --out",
                key="scenario_sha256",
            )
        if old.get("duration_h") != spec.duration_h:
            raise InputError(
                meta_path,
                f"the campaign was flown with duration_h {old.get('duration_h')}, not"
                f" {spec.duration_h}; choose another --out",
                key="duration_h",
            )
        if old.get("aircraft") != spec.aircraft:
            raise InputError(
                meta_path,
                f"the campaign was flown with aircraft {old.get('aircraft')}, not"
                f" {spec.aircraft}; choose another --out",
                key="aircraft",
            )
    spec.runs_dir.mkdir(parents=True, exist_ok=True)
    now = datetime.now(UTC).isoformat()
    meta = {
        **spec.to_dict(),
        "scenario_name": name,
        "scenario_sha256": sha,
        "n_runs": len(spec.strategies) * len(spec.fleet) * len(spec.seeds),
        "executor": executor,
        "skysurf": __version__,
        "created_utc": old.get("created_utc", now),
        "started_utc": now,
        "status": "running",
    }
    write_json(meta_path, meta)
    return meta


# --------------------------------------------------------------------------------------------
# Executors
# --------------------------------------------------------------------------------------------


@contextlib.contextmanager
def _thread_env() -> Iterator[None]:
    """Pin the thread variables in this process's environment while workers are spawned
    (they inherit it before anything is imported), then restore it."""
    saved = {k: os.environ.get(k) for k in THREAD_ENV}
    limit_threads()
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


class _Executor:
    """A concurrent.futures.Executor of the requested kind and what to close after it."""

    def __init__(self, kind: str, address: str | None, workers: int | None, n_tasks: int):
        self.kind = kind
        self._client = self._cluster = None
        if kind == "process":
            n = workers or os.cpu_count() or 1
            self.executor: cf.Executor = cf.ProcessPoolExecutor(
                max_workers=max(1, min(n, n_tasks)),
                mp_context=multiprocessing.get_context("spawn"),
                initializer=_init_worker,
            )
        elif kind == "dask":
            self.executor = self._dask(address, workers)
        else:
            raise ValueError(f"executor must be one of {', '.join(EXECUTORS)}, got {kind!r}")

    def _dask(self, address: str | None, workers: int | None) -> cf.Executor:
        from skysurf.errors import InputError

        try:
            import dask
            import distributed
        except ImportError:
            raise InputError(
                _SOURCE,
                "the dask executor needs dask[distributed] (pip install 'skysurf[dask]')",
                key="--executor",
            ) from None
        address = address or dask.config.get("scheduler-address", None)
        try:
            if address:
                self._client = distributed.Client(address, timeout="30s")
            else:
                import logging

                self._cluster = distributed.LocalCluster(
                    n_workers=workers or 2,
                    threads_per_worker=1,
                    processes=True,
                    host="127.0.0.1",
                    dashboard_address=None,
                    silence_logs=logging.ERROR,
                )
                self._client = distributed.Client(self._cluster)
        except (OSError, TimeoutError) as exc:
            self.close()
            where = address or "a local cluster"
            raise InputError(
                _SOURCE, f"cannot reach the Dask scheduler at {where}: {exc}", key="--address"
            ) from None
        return self._client.get_executor(pure=False)

    def close(self, wait: bool = True) -> None:
        ex = getattr(self, "executor", None)
        if isinstance(ex, cf.ProcessPoolExecutor):
            procs = list((getattr(ex, "_processes", None) or {}).values())
            ex.shutdown(wait=wait, cancel_futures=True)
            if not wait:  # interrupted: do not let the workers finish the runs queued to them
                for proc in procs:
                    with contextlib.suppress(Exception):
                        proc.terminate()
        elif ex is not None:  # distributed's ClientExecutor cancels what is left itself
            ex.shutdown(wait=wait)
        if self._client is not None:
            self._client.close()
        if self._cluster is not None:
            self._cluster.close()


# --------------------------------------------------------------------------------------------
# The campaign
# --------------------------------------------------------------------------------------------


@dataclass
class CampaignResult:
    spec: CampaignSpec
    records: list[RunRecord]  # canonical order (strategy, fleet size, seed)
    runs: object  # pandas.DataFrame of runs.parquet
    gliders: object  # pandas.DataFrame of gliders.parquet
    tables: dict[str, Path]  # table name -> its CSV
    n_flown: int
    n_resumed: int
    wall_s: float

    @property
    def out_dir(self) -> Path:
        return self.spec.out_dir

    @property
    def failed(self) -> list[RunRecord]:
        return [r for r in self.records if r.status == "error"]

    @property
    def ok(self) -> bool:
        return not self.failed


def run_campaign(
    spec: CampaignSpec,
    *,
    executor: str = "process",
    address: str | None = None,
    workers: int | None = None,
    resume: bool = False,
    progress: bool = True,
) -> CampaignResult:
    """Fly every run of ``spec`` that is not finished yet and write the campaign folder.

    ``executor`` "process" uses a ProcessPoolExecutor of ``workers`` processes (default: one
    per CPU, at most one per run); "dask" uses ``distributed.Client(address)`` (or the
    DASK_SCHEDULER_ADDRESS of Dask's config) or, without an address, a LocalCluster of
    ``workers`` (default 2) single-threaded processes on loopback. With ``resume`` a run
    whose folder has summary.json is read back, not flown; a folder without it (a run killed
    or failed) is deleted and flown again. A run that fails is recorded with status "error"
    and does not stop the others. Raises InputError if the folder holds another campaign.

    The process executor spawns its workers (a fresh interpreter each, so the thread limits
    hold): a script that calls this needs the usual ``if __name__ == "__main__":`` guard.
    """
    from skysurf.experiments.tables import write_tables

    if executor not in EXECUTORS:
        raise ValueError(f"executor must be one of {', '.join(EXECUTORS)}, got {executor!r}")
    t0 = time.perf_counter()
    meta = _prepare_folder(spec, resume, executor)
    tasks = spec.tasks()
    order = {t.run_id: i for i, t in enumerate(tasks)}
    done: dict[str, RunRecord] = {}
    pending: list[RunTask] = []
    for task in tasks:
        if resume and (task.run_dir / names.SUMMARY).is_file():
            try:
                done[task.run_id] = RunRecord.from_folder(task)
                continue
            except (OSError, ValueError, KeyError):
                pass  # unreadable: fly it again
        if task.run_dir.exists():
            shutil.rmtree(task.run_dir)
        pending.append(task)
    n_resumed = len(done)

    def records() -> list[RunRecord]:
        return sorted(done.values(), key=lambda r: order[r.run_id])

    _write_results(spec.out_dir, records())
    bar = _progress_bar(len(tasks), n_resumed, progress)
    status = "interrupted"
    pool = None
    try:
        if pending:
            # Largest fleets first: the longest runs start early and the tail is short.
            pending.sort(key=lambda t: (-t.n_gliders, order[t.run_id]))
            with _thread_env():
                pool = _Executor(executor, address, workers, len(pending))
                futures = {pool.executor.submit(run_one, t): t for t in pending}
            for fut in cf.as_completed(futures):
                task = futures[fut]
                try:
                    rec = fut.result()
                except Exception as exc:  # the worker died, or the cluster lost it
                    rec = RunRecord.failed(task, f"{type(exc).__name__}: {exc}", math.nan)
                done[task.run_id] = rec
                _write_results(spec.out_dir, records())
                if bar is not None:
                    bar.update(1)
                    n_err = sum(r.status == "error" for r in done.values())
                    if n_err:
                        bar.set_postfix(failed=n_err)
        status = "finished"
    finally:
        if pool is not None:
            pool.close(wait=status == "finished")
        if bar is not None:
            bar.close()
        final = records()
        runs, gliders = _write_results(spec.out_dir, final)
        meta.update(
            status=status,
            finished_utc=datetime.now(UTC).isoformat(),
            n_finished=len(final),
            n_failed=sum(r.status == "error" for r in final),
        )
        write_json(spec.out_dir / "campaign.json", meta)
    tables = write_tables(spec.out_dir)
    return CampaignResult(
        spec,
        final,
        runs,
        gliders,
        tables,
        n_flown=len(pending),
        n_resumed=n_resumed,
        wall_s=time.perf_counter() - t0,
    )


def _progress_bar(total: int, initial: int, progress: bool):
    if not progress or not sys.stderr.isatty() or total == initial:
        return None
    from tqdm import tqdm

    return tqdm(
        total=total,
        initial=initial,
        unit="run",
        desc="campaign",
        file=sys.stderr,
        leave=False,
        mininterval=0.5,
    )
