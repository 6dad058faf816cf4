"""One run -> one run folder (the contract in DESIGN.md).

Files: scenario.toml (resolved), manifest.json, telemetry.parquet, events.parquet,
detections.parquet, world.parquet, maps.parquet and, last, summary.json, which marks the run
as finished. Each file is written to a temporary name and renamed into place.
"""

from __future__ import annotations

import hashlib
import platform
import subprocess
from datetime import UTC, datetime
from pathlib import Path

import pandas as pd

from skysurf import __version__
from skysurf.fdm.glider import INTEGRATORS
from skysurf.sim.recorder import write_atomic_bytes, write_json, write_parquet


def free_run_dir(base: Path) -> Path:
    """`base`, or base-2, base-3 ... if a finished or started run already lives there."""
    if not base.exists():
        return base
    k = 2
    while Path(f"{base}-{k}").exists():
        k += 1
    return Path(f"{base}-{k}")


def folder_hash(folder: Path) -> str:
    h = hashlib.sha256()
    for p in sorted(folder.rglob("*")):
        if p.is_file():
            h.update(str(p.relative_to(folder)).encode())
            h.update(p.read_bytes())
    return h.hexdigest()


def _git_commit() -> str | None:
    try:
        out = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=5,
            cwd=Path(__file__).resolve().parent,
        )
        return out.stdout.strip() or None
    except (OSError, subprocess.SubprocessError):
        return None


def manifest(mission, started: datetime) -> dict:
    import jsbsim
    import numpy

    sc = mission.scenario
    return {
        "skysurf": __version__,
        "jsbsim": jsbsim.__version__,
        "numpy": numpy.__version__,
        "python": platform.python_version(),
        "git_commit": _git_commit(),
        "scenario": sc.name,
        "strategy": sc.strategy,
        "seed": sc.seed,
        "aircraft": str(mission.aircraft_dir),
        "aircraft_sha256": folder_hash(mission.aircraft_dir),
        "rates_hz": {
            "fdm": mission.rates.fdm_hz,
            "wind": mission.rates.wind_hz,
            "guidance": mission.rates.guidance_hz,
            "decision": mission.rates.decision_hz,
        },
        "jsbsim_integrators": INTEGRATORS,
        "started_utc": started.isoformat(),
    }


def write_run(mission, result, out_dir: Path, scenario_toml: str, started: datetime) -> Path:
    """Write every file of the run folder; summary.json comes last."""
    out_dir.mkdir(parents=True, exist_ok=True)
    write_atomic_bytes(out_dir / "scenario.toml", scenario_toml.encode("utf-8"))
    man = manifest(mission, started)
    man["finished_utc"] = datetime.now(UTC).isoformat()
    man["status"] = result.summary["status"]
    man["wall_s"] = result.summary["wall_s"]
    write_json(out_dir / "manifest.json", man)
    for name, df in result.frames.items():
        write_parquet(out_dir / f"{name}.parquet", df)
    write_parquet(out_dir / "world.parquet", pd.DataFrame(result.world))
    write_json(out_dir / "summary.json", result.summary)
    return out_dir


def summary_table(summary: dict) -> str:
    """The per-glider table printed at the end of a run (and pasted in the README)."""
    head = (
        f"{'glider':>6} {'status':>15} {'airborne_min':>12} {'climb_min':>9} "
        f"{'motor_min':>9} {'batt_used_Wh':>12} {'batt_left_%':>11} {'upd_det':>7} "
        f"{'upd_expl':>8} {'targets':>7}"
    )
    lines = [head]
    for g in summary["gliders"]:
        lines.append(
            f"{g['id']:>6} {g['status']:>15} {g['airborne_s'] / 60:12.1f} "
            f"{g['thermal_climb_s'] / 60:9.1f} {g['engine_s'] / 60:9.1f} "
            f"{g['battery_used_wh']:12.2f} {100 * g['battery_remaining_frac']:11.1f} "
            f"{g['updrafts_detected']:7d} {g['updrafts_exploited']:8d} "
            f"{g['targets_detected_unique']:7d}"
        )
    lines.append(
        f"status {summary['status']}; {summary['n_gliders']} gliders, "
        f"{summary['duration_s'] / 3600:.2f} h, strategy {summary['strategy']}, seed "
        f"{summary['seed']}; updrafts spawned {summary['updrafts_spawned']}, detected "
        f"{summary['updrafts_detected']}, exploited {summary['updrafts_exploited']}; targets "
        f"spawned {summary['targets_spawned']}, detected {summary['targets_detected_unique']}; "
        f"F1 {summary['F1']:.3f} F2 {summary['F2']:.3f} F3 {summary['F3']:.1f}; "
        f"wall {summary['wall_s']:.1f} s"
    )
    return "\n".join(lines)
