"""Lift detection against the truth, per strategy, turbulence level and sensing option.

Definitions: skysurf/analysis/lift_detection.py (usable lift: a true updraft >= 0.5 m/s over
>= 5 s of path with the motor off; detected: fired within 10 s; false alarms per glider-hour
of motor-off flight; centring time; mean climb). Prints one markdown table.

    python tools/lift_detection.py RUN_OR_CAMPAIGN_DIR...
    python tools/lift_detection.py --core X,Y RUN_DIR...   (runs round one fixed thermal)

    python tools/lift_detection.py --air RUN_DIR...        (what the detectors are up against)

With --air, per run: away from thermals (a true thermal updraft below 0.05 m/s, gliding on the
route) the standard deviation and mean of netto minus the thermal truth, how often netto stays
at 0.5 m/s or more for 5 s or longer there (per glider-hour), and the share of motor-off time
spent circling, with the share of that in at least 0.5 m/s of thermal lift.
With --core, each run's first detected encounter is also timed to the moment the glider's
one-circle mean position comes within 20 m of the thermal's core at (X, Y).
"""

from __future__ import annotations

import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

from skysurf.analysis.lift_detection import DetectionCounts, core_centring_s, detection_counts
from skysurf.runfolder import RunFolder, run_dirs


def _row(key, c: DetectionCounts, runs: int) -> str:
    strategy, turbulence, vario, sensing = key
    pct = 100.0 * c.detected / c.encounters if c.encounters else float("nan")
    fa_h = c.false_alarms / c.glide_h if c.glide_h else float("nan")
    cs = np.asarray(c.centring_s)
    n_det = len(cs) + c.uncentred
    med = f"{np.median(cs):.0f}" if len(cs) else "-"
    within = f"{100.0 * (cs <= 45.0).sum() / n_det:.0f}" if n_det else "-"
    climb = f"{np.mean(c.climbs_mps):+.2f}" if c.climbs_mps else "-"
    return (
        f"| {strategy} | {turbulence} | {vario} | {sensing} | {runs} | {c.encounters} | "
        f"{c.detected} ({pct:.1f} %) | {c.false_alarms} | {c.glide_h:.1f} | {fa_h:.2f} | "
        f"{med} | {within} | {climb} |"
    )


def _core_table(core: tuple[float, float], dirs: list[Path]) -> None:
    print("| run | sensing | centred on the core (s after firing) | climb m/s |")
    print("|---|---|---|---|")
    for d in dirs:
        run = RunFolder.open(d)
        for centring, rate in core_centring_s(run, core):
            c = "never" if centring is None else f"{centring:.0f}"
            r = "-" if rate is None else f"{rate:+.2f}"
            print(f"| {d.name} | {run.scenario.soaring.sensing} | {c} | {r} |")


ROUTE = ("follow_coverage", "explore", "go_to_mapped_lift")
CIRCLING = ("first_turn", "exploit", "chase_lift")


def _runs_of(above: np.ndarray, t: np.ndarray, dt_s: float, min_s: float) -> int:
    """Runs of consecutive samples (no gap) that are True for at least ``min_s``."""
    n, k, count = len(above), 0, 0
    while k < n:
        if not above[k]:
            k += 1
            continue
        j = k
        while j + 1 < n and above[j + 1] and t[j + 1] - t[j] <= dt_s * 1.01:
            j += 1
        count += (j - k + 1) * dt_s >= min_s - 1e-9
        k = j + 1
    return count


def _air_table(dirs: list[Path]) -> None:
    print(
        "| run | sd of netto - thermal, away from thermals | mean | netto >= 0.5 m/s for >= 5 s "
        "there, per glider-h | motor-off time circling | of it in >= 0.5 m/s thermal lift |"
    )
    print("|---|---|---|---|---|---|")
    for d in dirs:
        run = RunFolder.open(d)
        tel, dt = run.telemetry, run.telemetry_period_s
        glide = tel[(tel.throttle == 0.0) & (tel.state != "mission_ended") & tel.airborne]
        away = glide[glide.state.isin(ROUTE) & (glide.lift_true_mps.abs() < 0.05)]
        err = (away.netto_mps - away.lift_true_mps).to_numpy()
        gusts = sum(
            _runs_of((g.netto_mps >= 0.5).to_numpy(), g.t_s.to_numpy(), dt, 5.0)
            for _, g in away.groupby("glider_id")
        )
        hours = len(away) * dt / 3600.0
        circ = glide[glide.state.isin(CIRCLING)]
        share = 100.0 * len(circ) / len(glide) if len(glide) else float("nan")
        in_lift = 100.0 * (circ.lift_true_mps >= 0.5).mean() if len(circ) else float("nan")
        print(
            f"| {d.name} | {err.std():.2f} m/s | {err.mean():+.2f} m/s | "
            f"{gusts / hours if hours else float('nan'):.1f} | {share:.0f} % | {in_lift:.0f} % |"
        )


def main(argv: list[str]) -> int:
    if not argv:
        print(__doc__.strip())
        return 2
    if argv[0] == "--air":
        _air_table(run_dirs(argv[1:]))
        return 0
    if argv[0] == "--core":
        x, y = (float(v) for v in argv[1].split(","))
        _core_table((x, y), run_dirs(argv[2:]))
        return 0
    groups: dict[tuple, DetectionCounts] = defaultdict(DetectionCounts)
    runs: dict[tuple, int] = defaultdict(int)
    for d in run_dirs(argv):
        run = RunFolder.open(d)
        sc = run.scenario
        vario = f"{sc.vario.noise_mps:g}/{sc.vario.tau_s:g}/{sc.vario.bias_mps:+g}"
        key = (
            sc.strategy,
            sc.atmosphere.turbulence,
            vario if sc.vario.instrument else "ideal",
            sc.soaring.sensing,
        )
        groups[key] = groups[key] + detection_counts(run)
        runs[key] += 1
    print(
        "| strategy | turbulence | vario (sigma/tau/bias) | sensing | runs | usable encounters "
        "| detected | false alarms | glide h | false alarms / glider-h | median centring s "
        "| centred <= 45 s % | mean climb m/s |"
    )
    print("|" + "---|" * 13)
    for key in sorted(groups):
        print(_row(key, groups[key], runs[key]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
