"""Fly the same runs on two commits and diff every file of their run folders.

A change of structure must not change behaviour. This tool proves it: it checks out each
commit into a git worktree of its own, flies the reference runs there (`python -m skysurf
run`, that commit's code and bundled airframe), and compares the run folders file by file.
Parquet tables are compared as tables (columns, dtypes and every value, bit for bit; NaN
equals NaN); JSON and TOML files key by key (a key added to the resolved scenario shows as
"only in new"); anything else byte for byte. A run whose tables and summary are identical
is reported as flying identically even where its metadata differs. Only fields that are
allowed to differ between two flights of the same run are ignored: versions and commit
hashes, timestamps, wall-clock times and the path of the checkout's airframe folder.

    python tools/compare_runs.py OLD NEW                # all reference runs
    python tools/compare_runs.py OLD NEW --set quick    # the 15-min runs only
    python tools/compare_runs.py HEAD~1 HEAD --strategies oracle --jobs 2

Runs are cached per commit (`--cache`, default ~/.cache/skysurf-compare/<sha>/), so comparing
many commits against one base flies the base once. Exit 0 when every file is identical, 1
when something differs (each difference printed), 2 on bad input.
"""

from __future__ import annotations

import argparse
import fcntl
import json
import math
import os
import shutil
import subprocess
import sys
import tomllib
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

STRATEGIES = (
    "proposed-rho1",
    "proposed-rho0",
    "semi-cooperative",
    "non-cooperative",
    "zero-knowledge",
    "oracle",
)

# JSON keys that legitimately differ between two flights of the same run
IGNORED_KEYS = frozenset(
    {
        "skysurf",
        "git_commit",
        "started_utc",
        "finished_utc",
        "wall_s",
        "aircraft",
        "version",
        "schema_version",
    }
)


@dataclass(frozen=True)
class RunSpec:
    """One reference run: a name for its folder and the `skysurf run` arguments."""

    name: str
    args: tuple[str, ...]


def reference_runs(which: str, strategies: tuple[str, ...]) -> list[RunSpec]:
    """The runs of the behaviour check: quick (3 gliders, seed 4) and paper (4 gliders, 1 h)."""
    runs: list[RunSpec] = []
    for s in strategies:
        if which in ("quick", "all"):
            q = ("scenarios/quick.toml", "--gliders", "3", "--seed", "4", "--strategy", s)
            runs.append(RunSpec(f"quick-{s}", q))
        if which in ("paper", "all"):
            p = ("scenarios/paper.toml", "--gliders", "4", "--duration-h", "1", "--seed", "2")
            runs.append(RunSpec(f"paper-{s}", (*p, "--strategy", s)))
    return runs


def resolve(repo: Path, rev: str) -> str:
    """The full sha of a revision, or exit 2 naming it."""
    out = subprocess.run(
        ["git", "-C", str(repo), "rev-parse", "--verify", f"{rev}^{{commit}}"],
        capture_output=True,
        text=True,
    )
    if out.returncode != 0:
        sys.exit(f"compare_runs: {rev}: not a commit of {repo}")
    return out.stdout.strip()


def checkout(repo: Path, sha: str, cache: Path) -> Path:
    """A worktree of `sha` (made once, kept in the cache)."""
    tree = cache / sha / "tree"
    if not (tree / "skysurf").is_dir():
        if tree.exists():
            shutil.rmtree(tree)
        subprocess.run(["git", "-C", str(repo), "worktree", "prune"], check=True)
        subprocess.run(
            ["git", "-C", str(repo), "worktree", "add", "--detach", "--force", str(tree), sha],
            check=True,
            capture_output=True,
        )
    return tree


def fly(tree: Path, out: Path, spec: RunSpec) -> Path:
    """Fly one run with the commit's own code (cached: a finished folder is reused).

    A lock file per run lets several comparisons share one cache: a second one waits for
    the first to finish the run and then reuses it.
    """
    folder = out / spec.name
    out.mkdir(parents=True, exist_ok=True)
    with open(out / f".{spec.name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        return _fly_locked(tree, folder, spec)


def _fly_locked(tree: Path, folder: Path, spec: RunSpec) -> Path:
    if (folder / "summary.json").is_file():
        return folder
    if folder.exists():
        shutil.rmtree(folder)
    env = {**os.environ, "PYTHONPATH": str(tree)}
    cmd = [sys.executable, "-m", "skysurf", "run", *spec.args, "--out", str(folder), "--quiet"]
    done = subprocess.run(cmd, cwd=tree, env=env, capture_output=True, text=True)
    if done.returncode != 0:
        tail = (done.stderr or done.stdout).strip().splitlines()[-1:] or ["?"]
        print(f"  {spec.name}: exit {done.returncode} at {tree.name}: {tail[0]}")
    return folder


def _json_diff(a: object, b: object, where: str) -> Iterator[str]:
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k in IGNORED_KEYS:
                continue
            if k not in a or k not in b:
                yield f"{where}.{k}: only in {'new' if k in b else 'old'}"
            else:
                yield from _json_diff(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            yield f"{where}: {len(a)} items -> {len(b)}"
        for i, (x, y) in enumerate(zip(a, b, strict=False)):
            yield from _json_diff(x, y, f"{where}[{i}]")
    elif isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return
    elif a != b or type(a) is not type(b):
        yield f"{where}: {a!r} -> {b!r}"


def _parquet_diff(old: Path, new: Path) -> Iterator[str]:
    import numpy as np
    import pandas as pd

    a, b = pd.read_parquet(old), pd.read_parquet(new)
    if list(a.columns) != list(b.columns):
        gone = [c for c in a.columns if c not in b.columns]
        added = [c for c in b.columns if c not in a.columns]
        yield f"columns differ (removed {gone}, added {added}, or reordered)"
        return
    if len(a) != len(b):
        yield f"{len(a)} rows -> {len(b)}"
        return
    for c in a.columns:
        x, y = a[c], b[c]
        if x.dtype != y.dtype:
            yield f"column {c}: dtype {x.dtype} -> {y.dtype}"
            continue
        if x.dtype.kind in "fc":
            xv, yv = x.to_numpy(), y.to_numpy()
            same = (xv == yv) | (np.isnan(xv) & np.isnan(yv))
        else:
            same = (x.isna() & y.isna()) | (x == y).fillna(False)
            same = same.to_numpy()
        if not same.all():
            i = int(np.argmin(same))
            n = int((~same).sum())
            yield f"column {c}: {n} rows differ (first, row {i}: {x.iloc[i]!r} -> {y.iloc[i]!r})"


def diff_folders(old: Path, new: Path) -> list[str]:
    """Every difference between two run folders, as lines."""
    lines: list[str] = []
    names = sorted({p.name for p in old.iterdir()} | {p.name for p in new.iterdir()})
    for name in names:
        a, b = old / name, new / name
        if not a.exists() or not b.exists():
            lines.append(f"{name}: only in {'new' if b.exists() else 'old'}")
        elif a.is_dir() or b.is_dir():
            if a.is_dir() and b.is_dir():
                lines += [f"{name}/{d}" for d in diff_folders(a, b)]
            else:
                lines.append(f"{name}: a folder on one side only")
        elif name.endswith(".parquet"):
            lines += [f"{name}: {d}" for d in _parquet_diff(a, b)]
        elif name.endswith(".json"):
            ja, jb = json.loads(a.read_text()), json.loads(b.read_text())
            lines += [f"{name}: {d}" for d in _json_diff(ja, jb, "")]
        elif name.endswith(".toml"):
            ta, tb = tomllib.loads(a.read_text()), tomllib.loads(b.read_text())
            lines += [f"{name}: {d}" for d in _json_diff(ta, tb, "")]
        elif a.read_bytes() != b.read_bytes():
            lines.append(f"{name}: bytes differ")
    return lines


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("old", help="the commit before the change (any git revision)")
    p.add_argument("new", help="the commit after it")
    p.add_argument("--set", choices=("quick", "paper", "all"), default="all", dest="which")
    p.add_argument(
        "--strategies",
        default=",".join(STRATEGIES),
        help="comma-separated registered names (default: the paper's five and the oracle)",
    )
    p.add_argument("--jobs", type=int, default=2, help="runs flown at once")
    p.add_argument("--repo", type=Path, default=Path(__file__).resolve().parents[1])
    p.add_argument(
        "--cache", type=Path, default=Path.home() / ".cache" / "skysurf-compare", help="run cache"
    )
    a = p.parse_args(argv)
    # any registered name (the flock, a plug-in); one unknown to a commit fails its run there
    strategies = tuple(s for s in a.strategies.split(",") if s)
    specs = reference_runs(a.which, strategies)
    shas = [resolve(a.repo, r) for r in (a.old, a.new)]
    trees = [checkout(a.repo, s, a.cache) for s in shas]
    outs = [a.cache / s / "runs" for s in shas]
    jobs = [(t, o, spec) for spec in specs for t, o in zip(trees, outs, strict=True)]
    print(f"old {shas[0][:10]}  new {shas[1][:10]}  {len(specs)} runs")
    with ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        list(pool.map(lambda j: fly(*j), jobs))
    n_diff = n_flight = 0
    for spec in specs:
        old, new = (o / spec.name for o in outs)
        if not (old / "summary.json").is_file() or not (new / "summary.json").is_file():
            print(f"{spec.name}: FAILED to fly")
            n_diff += 1
            n_flight += 1
            continue
        lines = diff_folders(old, new)
        flight = [x for x in lines if not x.startswith(("manifest.json", "scenario.toml"))]
        if not lines:
            verdict = "identical"
        elif not flight:
            verdict = f"flight identical; {len(lines)} metadata differences"
        else:
            verdict = f"{len(lines)} differences"
        print(f"{spec.name}: {verdict}")
        for line in lines:
            print(f"    {line}")
        n_diff += bool(lines)
        n_flight += bool(flight)
    print(
        f"{len(specs) - n_diff} of {len(specs)} run folders identical; "
        f"{len(specs) - n_flight} of {len(specs)} fly identically (tables and summary)"
    )
    return 0 if n_diff == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
