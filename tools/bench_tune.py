"""Benchmark: DLnT against NSGA-III, REMO and the default gains at equal budgets.

Every method tunes the same gains (default: all channels) in the same unit cube with the same
number of evaluations (one training episode plus the tuned channels' step tests each) over
several seeds; the best gains of each run (selected by the one rule of
skysurf.tuning.results) are flown on the held-out reference, which no tuner sees. Prints a
Markdown table of the held-out aggregate tracking error (mean +- sd over seeds), the training
one, effort, the step-bound check of the tuned gains (all five Flight-core-II tests) and
costs. `nsga3_warm` (NSGA-III with the start gains in its initial population) is a
sensitivity row: DLnT starts from the actual gains by design, pymoo's default sampling does
not. Runs are kept in --out (one JSON each) and skipped when present, so an interrupted
benchmark resumes.

    python tools/bench_tune.py --budget 200 --seeds 5 --out runs/bench_tune
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

from skysurf.runfolder import write_atomic
from skysurf.tuning.methods import TUNING_METHODS  # light: loads no optimiser

METHODS = TUNING_METHODS.names()


def run_one(channel: str, method: str, budget: int, seed: int) -> dict:
    from skysurf.tuning.problem import TuningProblem
    from skysurf.tuning.reference import HELD_OUT, TRACKED
    from skysurf.tuning.runner import tune

    t0 = time.perf_counter()
    r = tune(channel, method, 1 if method == "default" else budget, seed)
    judge = TuningProblem(channel, 1, constrained=False)
    ho = judge.fly(r.best_gains, HELD_OUT)
    hist = r.to_pandas()
    return {
        "method": method,
        "seed": seed,
        "channel": channel,
        "budget": budget,
        "episodes": len(hist),
        "held_out": ho.aggregate,
        "held_out_scores": {k: ho.scores[k] for k in (*TRACKED, "effort")},
        "train": r.train_aggregate,
        "start_train": r.start_train_aggregate,
        "steps_ok": r.steps_ok,
        "steps": [
            {k: s[k] for k in ("channel", "settling_time_s", "overshoot_pct", "ok")}
            for s in r.steps
        ],
        "fallback": r.fallback,
        "feasible_share": float(hist["steps_ok"].astype(float).mean()),
        "best_gains": r.best_gains,
        "episode_wall_s": r.episode_wall_s,
        "step_check_wall_s": r.step_check_wall_s,
        "wall_s": time.perf_counter() - t0,
        "info": r.info,
    }


def _ms(values: list[float], fmt: str = ".3f") -> str:
    if not values:
        return "-"
    if len(values) == 1:
        return format(values[0], fmt)
    return f"{statistics.fmean(values):{fmt}} ± {statistics.stdev(values):{fmt}}"


def table(records: list[dict]) -> str:
    from skysurf.tuning.reference import TRACKED

    rows = [
        "| method | held-out aggregate | training aggregate | held-out effort | "
        "step bounds met | feasible evaluations | wall per run [s] | classifier rejected |",
        "|---|---|---|---|---|---|---|---|",
    ]
    by = {m: [r for r in records if r["method"] == m] for m in METHODS}
    for m, rs in by.items():
        if not rs:
            continue
        rej = [r["info"]["rejected_share"] for r in rs if "rejected_share" in r["info"]]
        rows.append(
            f"| {m} | {_ms([r['held_out'] for r in rs])} | {_ms([r['train'] for r in rs])} | "
            f"{_ms([r['held_out_scores']['effort'] for r in rs], '.2f')} | "
            f"{sum(r['steps_ok'] for r in rs)}/{len(rs)} | "
            f"{_ms([100 * r['feasible_share'] for r in rs], '.0f')} % | "
            f"{_ms([r['wall_s'] for r in rs], '.0f')} | "
            f"{_ms([100 * x for x in rej], '.0f') + ' %' if rej else '-'} |"
        )
    rows.append("")
    rows.append("Held-out scores per tracked signal (mean over seeds):")
    rows.append("")
    rows.append("| method | " + " | ".join(TRACKED) + " | effort |")
    rows.append("|---|" + "---|" * (len(TRACKED) + 1))
    for m, rs in by.items():
        if not rs:
            continue
        cells = [
            f"{statistics.fmean(r['held_out_scores'][k] for r in rs):.3f}"
            for k in (*TRACKED, "effort")
        ]
        rows.append(f"| {m} | " + " | ".join(cells) + " |")
    return "\n".join(rows)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--channel", default="all")
    ap.add_argument("--budget", type=int, default=200)
    ap.add_argument("--seeds", type=int, default=5, help="seeds 1..N")
    ap.add_argument("--methods", default=",".join(METHODS))
    ap.add_argument("--out", default="runs/bench_tune")
    args = ap.parse_args(argv)
    methods = [m for m in args.methods.split(",") if m]
    for m in methods:
        if m not in METHODS:
            print(f"bench_tune: unknown method {m!r}", file=sys.stderr)
            return 2
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    records = []
    for seed in range(1, args.seeds + 1):
        for m in methods:
            if m == "default" and seed > 1:
                continue  # the default gains do not depend on the seed
            f = out / f"{args.channel}_{m}_b{args.budget}_s{seed}.json"
            if f.exists():
                rec = json.loads(f.read_text())
            else:
                rec = run_one(args.channel, m, args.budget, seed)
                write_atomic(f, json.dumps(rec, indent=1, default=float))
            records.append(rec)
            print(
                f"{m:>10} seed {seed}: held-out {rec['held_out']:.4f} train {rec['train']:.4f}"
                f" steps {'ok' if rec['steps_ok'] else 'FAIL'} ({rec['wall_s']:.0f} s)",
                file=sys.stderr,
                flush=True,
            )
    eps = [r["episode_wall_s"] for r in records if r["episodes"] > 1]
    chk = [r["step_check_wall_s"] for r in records if r["episodes"] > 1]
    print(
        f"\nchannel {args.channel}, budget {args.budget} evaluations, seeds 1..{args.seeds}; "
        f"held-out reference never seen while tuning."
    )
    if eps:
        print(
            f"cost per evaluation: episode {statistics.fmean(eps):.3f} s + step tests "
            f"{statistics.fmean(chk):.3f} s (wall, this machine)\n"
        )
    print(table(records))
    return 0


if __name__ == "__main__":
    sys.exit(main())
