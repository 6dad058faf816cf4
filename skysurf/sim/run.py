"""One run -> one run folder (the contract of :mod:`skysurf.runfolder`).

Files: scenario.toml (resolved), manifest.json, telemetry.parquet, events.parquet,
detections.parquet, world.parquet, maps.parquet and, last, summary.json, which marks the run
as finished. Each file is written atomically (``runfolder.write_atomic``).
"""

from __future__ import annotations

import hashlib
import platform
import subprocess
from datetime import UTC, datetime
from pathlib import Path

from skysurf import __version__
from skysurf.fdm.glider import INTEGRATORS, JSBSIM_VERSION
from skysurf.runfolder import SCHEMA_VERSION, Summary, names, write_atomic, write_json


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
    import numpy

    sc = mission.scenario
    return {
        "schema_version": SCHEMA_VERSION,
        "skysurf": __version__,
        "jsbsim": JSBSIM_VERSION,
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
    write_atomic(out_dir / names.SCENARIO, scenario_toml)
    man = manifest(mission, started)
    man["finished_utc"] = datetime.now(UTC).isoformat()
    man["status"] = result.summary.status
    man["wall_s"] = result.summary.wall_s
    write_json(out_dir / names.MANIFEST, man)
    for file in names.TABLES:
        write_atomic(out_dir / file, result.frames[names.table_name(file)])
    write_json(out_dir / names.SUMMARY, result.summary.to_dict())
    return out_dir


def _num(value: float | None, scale: float, width: int, digits: int) -> str:
    """A figure for the table, or a dash where a (schema 2) folder did not measure it."""
    return f"{'-':>{width}}" if value is None else f"{value * scale:{width}.{digits}f}"


def summary_table(summary: Summary) -> str:
    """The per-glider table printed at the end of a run (and pasted in the README)."""
    head = (
        f"{'glider':>6} {'status':>15} {'airborne_min':>12} {'climb_min':>9} "
        f"{'gain_m':>7} {'strong_min':>10} {'motor_min':>9} {'batt_used_Wh':>12} "
        f"{'batt_left_%':>11} {'upd_det':>7} "
        f"{'upd_expl':>8} {'targets':>7}"
    )
    lines = [head]
    for g in summary.gliders:
        lines.append(
            f"{g.id:>6} {g.status:>15} {g.airborne_s / 60:12.1f} "
            f"{g.thermal_climb_s / 60:9.1f} {_num(g.thermal_gain_m, 1.0, 7, 0)} "
            f"{_num(g.strong_climb_s, 1 / 60, 10, 1)} {g.engine_s / 60:9.1f} "
            f"{g.battery_used_wh:12.2f} {100 * g.battery_remaining_frac:11.1f} "
            f"{g.updrafts_detected:7d} {g.updrafts_exploited:8d} "
            f"{g.targets_detected_unique:7d}"
        )
    s = summary
    lines.append(
        f"status {s.status}; {s.n_gliders} gliders, "
        f"{s.duration_s / 3600:.2f} h, strategy {s.strategy}, seed "
        f"{s.seed}; updrafts spawned {s.updrafts_spawned}, detected "
        f"{s.updrafts_detected}, exploited {s.updrafts_exploited}; targets "
        f"spawned {s.targets_spawned}, detected {s.targets_detected_unique}; "
        f"F1 {s.F1:.3f} F2 {s.F2:.3f} F3 {s.F3:.1f}; "
        f"wall {s.wall_s:.1f} s"
    )
    return "\n".join(lines)
