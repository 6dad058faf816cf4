"""Measure issue #8's size budget: a 6-hour, 6-glider run must give an ACMI file under 20 MB.

Flies the paper scenario through the CLI, exactly as a user would, then writes the replay:

    skysurf run scenarios/paper.toml --gliders 6 --duration-h 6 --strategy non-cooperative \
        --quiet --out DIR
    skysurf replay DIR

and prints the ACMI file's size, the glider-hours it holds (gliders that reach their battery
reserve end early) and the bytes per glider-hour. Exit code 0 when the file is under the
limit, 1 when it is not (2 when a command fails). About 2 minutes of wall time here.

    python tools/acmi_size.py [--out DIR] [--gliders 6] [--hours 6] [--limit-mb 20]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from skysurf.analysis.replay import ACMI_NAME
from skysurf.config.loader import bundled_scenarios_dir
from skysurf.runfolder import RunFolder

MB = 1e6


def _skysurf(*args: str) -> float:
    """Run one skysurf command; return its wall time (s); exit 2 if it fails."""
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "skysurf", *args], capture_output=True, text=True)
    if r.returncode != 0:
        print(f"skysurf {' '.join(args)} failed ({r.returncode}):\n{r.stderr}", file=sys.stderr)
        raise SystemExit(2)
    return time.perf_counter() - t0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", metavar="DIR", default=None, help="run folder (default: a temp one)")
    ap.add_argument("--gliders", type=int, default=6)
    ap.add_argument("--hours", type=float, default=6.0)
    ap.add_argument("--strategy", default="non-cooperative")
    ap.add_argument("--limit-mb", type=float, default=20.0)
    args = ap.parse_args()
    scenario = bundled_scenarios_dir() / "paper.toml"
    with tempfile.TemporaryDirectory(prefix="acmi_size_") as tmp:
        run_dir = Path(args.out) if args.out else Path(tmp) / "run"
        # fmt: off
        run_s = _skysurf(
            "run", str(scenario), "--gliders", str(args.gliders), "--duration-h", str(args.hours),
            "--strategy", args.strategy, "--quiet", "--out", str(run_dir),
        )
        # fmt: on
        replay_s = _skysurf("replay", str(run_dir))
        size = (run_dir / ACMI_NAME).stat().st_size
        run = RunFolder.open(run_dir)
        summary = run.summary
        spans = run.telemetry.groupby("glider_id").t_s.agg(lambda t: t.max() - t.min() + 1.0)
        glider_h = float(spans.sum()) / 3600.0
        statuses = ", ".join(g.status for g in summary.gliders)
        ok = size < args.limit_mb * MB
        print(f"run folder: {run_dir}{'' if args.out else ' (deleted at exit)'}")
        print(
            f"scenario {summary.scenario}, {summary.n_gliders} gliders,"
            f" {summary.duration_s / 3600:g} h, strategy {summary.strategy},"
            f" status {summary.status} (gliders: {statuses})"
        )
        print(
            f"flown {glider_h:.2f} glider-hours; {summary.updrafts_spawned} thermals,"
            f" {summary.targets_spawned} targets spawned"
        )
        print(f"wall: run {run_s:.0f} s, replay {replay_s:.0f} s")
        print(
            f"{ACMI_NAME}: {size / MB:.2f} MB ({size} bytes), {size / MB / glider_h:.3f} MB per"
            f" glider-hour; limit {args.limit_mb:g} MB: {'ok' if ok else 'OVER'}"
        )
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
