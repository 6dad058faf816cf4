"""Benchmark: does DLnT's network earn its place? DLnT with and without it, at equal budgets.

Variants (DLnTConfig): `dlnt` (the paper's reading: the network trained on the 20-action
buffer, a yes/no screen), `dlnt-history-rank` (trained on every action flown, offspring
ranked by predicted dominance), `dlnt-history` (trained on every action, the yes/no screen)
and `dlnt-no-network` (no learning; the screened slots fly the first proposal). `nsga3` and
`remo` may be added for the tracking-effort front. Every run tunes all gains with the same
budget and seed; its best gains (the one selection rule of skysurf.tuning.results) are flown
on the held-out reference. Episodes are pure functions of the gains, so the runs of one seed
share a cache of flown evaluations (the variants fly the same first n_initial + l_t
actions); wall times are therefore not comparable between variants.

Besides the table it reports why the network can or cannot help: the share of offspring
that are elite anyway (the best a screen can do), the share of training pairs labelled
"neither" (mutually non-dominated), and the network's power to tell, for children it did not
choose (the local-search children flown after a network was trained), whether an elite
buffer action dominates them (ROC AUC of its P(dominated); 0.5 is a coin).

    python tools/bench_dlnt_network.py --budget 60 --seeds 5 --out runs/bench_dlnt
    python tools/bench_dlnt_network.py --budget 60 --seeds 5 --out runs/bench_dlnt --report
    python tools/bench_dlnt_network.py ... --front docs/img/tune_front.png

Runs are kept in --out (one JSON each) and skipped when present, so the benchmark resumes;
--seed-list picks seeds (e.g. 2,4 for a second process).
"""

from __future__ import annotations

import argparse
import functools
import json
import statistics
import sys
import time
from pathlib import Path

VARIANTS = ("dlnt", "dlnt-history-rank", "dlnt-history", "dlnt-no-network")
METHODS = ("nsga3", "remo")


def dlnt_config(variant: str):
    from skysurf.tuning.dlnt import DLnTConfig

    return {
        "dlnt": DLnTConfig(network=True),
        "dlnt-history-rank": DLnTConfig(network=True, train_on="history", screen="rank"),
        "dlnt-history": DLnTConfig(network=True, train_on="history"),
        "dlnt-no-network": DLnTConfig(network=False),
    }[variant]


def _install_cache() -> None:
    """Memoise episodes and step checks by their inputs (both are pure functions)."""
    import skysurf.tuning.problem as problem

    def key(*args, **kwargs):
        def freeze(a):
            if isinstance(a, dict):
                return tuple(sorted((k, freeze(v)) for k, v in a.items()))
            if isinstance(a, list | tuple):
                return tuple(freeze(v) for v in a)
            return a if isinstance(a, str | int | float | bool | type(None)) else repr(a)

        return freeze(args), freeze(kwargs)

    def memo(fn):
        cache: dict = {}

        @functools.wraps(fn)
        def wrapped(*args, **kwargs):
            k = key(*args, **kwargs)
            if k not in cache:
                cache[k] = fn(*args, **kwargs)
            return cache[k]

        return wrapped

    problem.fly_episode = memo(problem.fly_episode)
    problem.step_check = memo(problem.step_check)


def run_one(variant: str, budget: int, seed: int) -> dict:
    from skysurf.tuning.problem import TuningProblem
    from skysurf.tuning.reference import HELD_OUT, TRACKED
    from skysurf.tuning.runner import tune

    t0 = time.perf_counter()
    if variant in METHODS:
        r = tune("all", variant, budget, seed)
    else:
        r = tune("all", "dlnt", budget, seed, dlnt=dlnt_config(variant))
    ho = TuningProblem("all", 1, constrained=False).fly(r.best_gains, HELD_OUT)
    hist = r.to_pandas()
    return {
        "variant": variant,
        "seed": seed,
        "budget": budget,
        "held_out": ho.aggregate,
        "held_out_effort": ho.scores["effort"],
        "held_out_scores": {k: ho.scores[k] for k in (*TRACKED, "effort")},
        "train": r.train_aggregate,
        "steps_ok": r.steps_ok,
        "fallback": r.fallback,
        "evals": {c: [float(x) for x in hist[c]] for c in ("aggregate", "effort", "violation")},
        "phase": list(hist["phase"]),
        "wall_s": time.perf_counter() - t0,
        "info": r.info,
    }


def auc(scores: list[float], truth: list[bool]) -> float:
    """ROC AUC of `scores` for `truth` (ties count one half); nan with one class only."""
    pos = [s for s, t in zip(scores, truth, strict=True) if t]
    neg = [s for s, t in zip(scores, truth, strict=True) if not t]
    if not pos or not neg:
        return float("nan")
    wins = sum((p > n) + 0.5 * (p == n) for p in pos for n in neg)
    return wins / (len(pos) * len(neg))


def _ms(values, fmt=".3f") -> str:
    values = [v for v in values if v == v]
    if not values:
        return "-"
    if len(values) == 1:
        return format(values[0], fmt)
    return f"{statistics.fmean(values):{fmt}} ± {statistics.stdev(values):{fmt}}"


def report(records: list[dict]) -> str:
    rows = [
        "| variant | held-out aggregate | training aggregate | held-out effort | "
        "step bounds met | screened slots rejected | elite share, screened / local |",
        "|---|---|---|---|---|---|---|",
    ]
    order = [*VARIANTS, *METHODS]
    for v in order:
        rs = [r for r in records if r["variant"] == v]
        if not rs:
            continue
        info = [r["info"] for r in rs]
        rej = [i["rejected_share"] for i in info if i.get("proposed")]
        se = sum(i.get("screened_elite", 0) for i in info)
        sf = sum(i.get("screened_flown", 0) for i in info)
        le = sum(i.get("local_elite", 0) for i in info)
        lf = sum(i.get("local_flown", 0) for i in info)
        elite = f"{100 * se / sf:.0f} % / " if sf else "- / "
        elite += f"{100 * le / lf:.0f} %" if lf else "-"
        rows.append(
            f"| {v} | {_ms([r['held_out'] for r in rs])} | {_ms([r['train'] for r in rs])} | "
            f"{_ms([r['held_out_effort'] for r in rs], '.2f')} | "
            f"{sum(r['steps_ok'] for r in rs)}/{len(rs)} | "
            f"{_ms([100 * x for x in rej], '.0f') + ' %' if rej else '-'} | "
            f"{elite if v not in METHODS else '-'} |"
        )
    rows += ["", "The network's predictive power (children it did not choose):", ""]
    rows.append(
        "| variant | training pairs 'neither' | local children dominated by an elite "
        "buffer action | AUC of P(dominated) | AUC of predicted dominance (for elite) |"
    )
    rows.append("|---|---|---|---|---|")
    for v in VARIANTS:
        rs = [r for r in records if r["variant"] == v and r["info"].get("pred_phase")]
        if not rs:
            continue
        neither = [x for r in rs for x in r["info"]["train_neither_share"]]
        p, rank, dom, eli = [], [], [], []
        for r in rs:
            i = r["info"]
            for k, ph in enumerate(i["pred_phase"]):
                if ph == "local":
                    p.append(i["pred_p_dominated"][k])
                    rank.append(i["pred_rank"][k])
                    dom.append(i["true_dominated"][k])
                    eli.append(i["true_elite"][k])
        rows.append(
            f"| {v} | {_ms([100 * x for x in neither], '.0f')} % | "
            f"{100 * sum(dom) / max(len(dom), 1):.0f} % of {len(dom)} | "
            f"{auc(p, dom):.2f} | {auc(rank, eli):.2f} |"
        )
    return "\n".join(rows)


FRONT_STYLES = (("dlnt", "o-"), ("nsga3", "s-"), ("remo", "^-"), ("dlnt-no-network", "x:"))
HV_REFERENCE = (1.7, 1.7)  # (aggregate, effort): beyond every feasible evaluation flown


def _feasible(r: dict):
    """(aggregate, effort) of one run's feasible training-reference evaluations."""
    import numpy as np

    cols = (r["evals"][c] for c in ("aggregate", "effort", "violation"))
    pts = [(a, e) for a, e, viol in zip(*cols, strict=True) if viol == 0.0]
    return np.array(pts).reshape(-1, 2)


def front_table(records: list[dict]) -> str:
    """Per method: feasible evaluations per seed, the hypervolume of each seed's front
    (pymoo, reference point ``HV_REFERENCE``; 0 with no feasible point) and the least tracking
    error found at an effort cap, all seeds pooled."""
    import numpy as np
    from pymoo.indicators.hv import HV

    from skysurf.tuning.dominance import non_dominated

    hv = HV(ref_point=np.array(HV_REFERENCE))
    caps = (0.7, 0.9, 1.1)
    rows = [
        "| method | feasible evaluations per seed | hypervolume per seed | mean | "
        + " | ".join(f"least error, effort <= {c}" for c in caps)
        + " |",
        "|---|---|---|---:|" + "---:|" * len(caps),
    ]
    for v, _ in FRONT_STYLES:
        rs = sorted((r for r in records if r["variant"] == v), key=lambda r: r["seed"])
        if not rs:
            continue
        pts = [_feasible(r) for r in rs]
        vols = [float(hv(p[non_dominated(p)])) if len(p) else 0.0 for p in pts]
        pooled = np.vstack(pts)
        best = [pooled[pooled[:, 1] <= c, 0] for c in caps]
        rows.append(
            f"| {v} | {', '.join(str(len(p)) for p in pts)} | "
            f"{', '.join(f'{x:.3f}' for x in vols)} | {np.mean(vols):.3f} | "
            + " | ".join(f"{b.min():.3f}" if len(b) else "-" for b in best)
            + " |"
        )
    return "\n".join(rows)


def front(records: list[dict], path: Path) -> None:
    """Feasible training-reference evaluations of each method, all seeds pooled: their
    non-dominated set in (aggregate tracking error, effort), one figure."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from skysurf.tuning.dominance import non_dominated

    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for v, style in FRONT_STYLES:
        rs = [r for r in records if r["variant"] == v]
        if not rs:
            continue
        pts = np.vstack([_feasible(r) for r in rs])
        if len(pts) == 0:
            continue
        f = pts[non_dominated(pts)]
        f = f[np.argsort(f[:, 0])]
        ax.plot(f[:, 0], f[:, 1], style, label=f"{v} ({len(rs)} seeds)")
    ax.set_xlabel("aggregate tracking error, training reference")
    ax.set_ylabel("control effort [1/s]")
    ax.set_title(f"feasible gains, budget {records[0]['budget']}: the non-dominated ones")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--budget", type=int, default=60)
    ap.add_argument("--seeds", type=int, default=5, help="seeds 1..N")
    ap.add_argument("--seed-list", default="", help="comma-separated seeds (overrides --seeds)")
    ap.add_argument("--variants", default="dlnt,dlnt-history-rank,dlnt-no-network")
    ap.add_argument("--out", default="runs/bench_dlnt")
    ap.add_argument("--report", action="store_true", help="only report what --out holds")
    ap.add_argument("--front", default="", help="also draw the tracking-effort front here")
    args = ap.parse_args(argv)
    variants = [v for v in args.variants.split(",") if v]
    for v in variants:
        if v not in (*VARIANTS, *METHODS):
            print(f"bench_dlnt_network: unknown variant {v!r}", file=sys.stderr)
            return 2
    seeds = (
        [int(s) for s in args.seed_list.split(",")]
        if args.seed_list
        else list(range(1, args.seeds + 1))
    )
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if not args.report:
        _install_cache()
        from skysurf.atomic import write_atomic

        for seed in seeds:
            for v in variants:
                f = out / f"{v}_b{args.budget}_s{seed}.json"
                if f.exists():
                    continue
                rec = run_one(v, args.budget, seed)
                write_atomic(f, json.dumps(rec, indent=1, default=float))
                print(
                    f"{v:>18} seed {seed}: held-out {rec['held_out']:.4f} train "
                    f"{rec['train']:.4f} ({rec['wall_s']:.0f} s)",
                    file=sys.stderr,
                    flush=True,
                )
    records = [json.loads(f.read_text()) for f in sorted(out.glob(f"*_b{args.budget}_s*.json"))]
    records = [r for r in records if r["seed"] in seeds or args.report]
    print(
        f"all gains, budget {args.budget} evaluations, seeds {sorted({r['seed'] for r in records})}"
    )
    print("held-out reference never seen while tuning.\n")
    print(report(records))
    if args.front:
        front(records, Path(args.front))
        print("\nThe tracking-effort fronts (training reference):\n")
        print(front_table(records))
    return 0


if __name__ == "__main__":
    sys.exit(main())
