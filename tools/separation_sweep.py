"""Collision and no-fly avoidance over many missions: every strategy x seeds on a scenario
(default scenarios/no_fly.toml), each flown in JSBSim with the separation and zone monitors
running at the guidance rate. Prints one Markdown row per mission and a total.

    python tools/separation_sweep.py [SCENARIO] [--seeds N] [--first-seed K]
                                     [--strategies all,oracle]

Seeds K..K+N-1 (default 1..N): seeds beyond those a fix was found on test it fresh.
"""

from __future__ import annotations

import argparse
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _fly(args: tuple[str, str, int]) -> dict:
    from skysurf.config.loader import load_scenario, scenario_with
    from skysurf.sim.mission import Mission

    path, strategy, seed = args
    sc = scenario_with(load_scenario(path), strategy=strategy, seed=seed)
    r = Mission(sc).run()
    c = r.summary.constraints
    return {
        "strategy": strategy,
        "seed": seed,
        "min_sep_m": c.min_separation_m,
        "encounters_below_r_safe": c.separation_violations,
        "no_fly_s": c.no_fly_glider_s,
        "r_safe_m": sc.soaring.r_safe_m,
    }


def main(argv: list[str] | None = None) -> int:
    from skysurf.experiments.campaign import parse_seeds, parse_strategies

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenario", nargs="?", default=str(ROOT / "scenarios" / "no_fly.toml"))
    p.add_argument("--seeds", type=int, default=3, help="how many seeds")
    p.add_argument("--first-seed", type=int, default=1, help="the first seed")
    p.add_argument("--strategies", default="all,oracle")
    p.add_argument("--workers", type=int, default=2)
    a = p.parse_args(argv)
    jobs = [
        (a.scenario, st, seed)
        for st in parse_strategies(a.strategies)
        for seed in (a.first_seed - 1 + k for k in parse_seeds(a.seeds))
    ]
    print("| strategy | seed | min 3-D separation (m) | encounters < R_safe | s in a zone |")
    print("|---|---|---|---|---|")
    bad = 0
    with ProcessPoolExecutor(a.workers) as ex:
        for row in ex.map(_fly, jobs):
            bad += row["encounters_below_r_safe"] > 0 or row["no_fly_s"] > 0
            print(
                f"| {row['strategy']} | {row['seed']} | {row['min_sep_m']:.1f} | "
                f"{row['encounters_below_r_safe']} | {row['no_fly_s']:.1f} |",
                flush=True,
            )
    print(f"\n{len(jobs) - bad} of {len(jobs)} missions kept R_safe and stayed out of every zone")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
