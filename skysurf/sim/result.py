"""What a flown mission hands back: its tables, the world's truth among them, and the summary
(the objectives F1 to F3, the constraints its monitors measured, one entry per glider)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from skysurf.cooperation.strategies import LiftSource
from skysurf.runfolder import names
from skysurf.runfolder.climb import strong_climb_s, thermal_gain_m
from skysurf.runfolder.rows import TelemetryRow, WorldRow, frame
from skysurf.runfolder.summary import GliderSummary, Summary

if TYPE_CHECKING:
    from skysurf.sim.build import GliderRun
    from skysurf.sim.mission import Mission

__all__ = ["MissionResult", "mission_result"]


@dataclass
class MissionResult:
    """What a flown mission hands back: its tables (keyed by table name, the world's truth
    included) and its summary."""

    scenario: object
    frames: dict
    summary: Summary


def world_rows(m: Mission) -> list[WorldRow]:
    """The world's truth: every thermal, then every target."""
    return [
        WorldRow(t.id, "thermal", t.x_m, t.y_m, t.radius_m, t.core_mps, t.birth_s, t.life_s)
        for t in m.thermals
    ] + [WorldRow(t.id, "target", t.x_m, t.y_m, 0.0, 0.0, t.birth_s, t.life_s) for t in m.targets]


def glider_summary(gr: GliderRun, tel, w_c_min_mps: float, dt_s: float) -> GliderSummary:
    sub = tel[tel.glider_id == gr.id]
    last = sub.iloc[-1] if len(sub) else None
    return GliderSummary(
        id=gr.id,
        status=gr.status,
        ended_at_s=gr.ended_at_s,
        airborne_s=float(last.t_s) if last is not None else 0.0,
        thermal_climb_s=gr.thermal_climb_s,
        engine_s=gr.engine_s,
        battery_used_wh=float(last.battery_used_wh) if last is not None else 0.0,
        battery_remaining_frac=float(last.battery_remaining_frac) if last is not None else 1.0,
        updrafts_detected=len(gr.updrafts_detected),
        updrafts_exploited=len(gr.updrafts_exploited),
        targets_detected_unique=len(gr.targets_seen),
        thermal_gain_m=thermal_gain_m(sub),
        strong_climb_s=strong_climb_s(sub, w_c_min_mps, dt_s),
    )


def mission_result(m: Mission, wall_s: float) -> MissionResult:
    """The flown mission's tables (the world's truth added) and its summary."""
    import pandas as pd

    from skysurf.runfolder.metrics import (
        f1_detection,
        f2_flight_time,
        f3_energy,
        unique_targets_detected,
    )

    frames = m.recorder.frames()
    frames[names.table_name(names.WORLD)] = frame(world_rows(m), WorldRow)
    # the summary and F2-F3 read every decision tick, whatever the telemetry rate
    tel = frame(m.recorder.ticks, TelemetryRow)
    targets_df = pd.DataFrame(
        [(t.id, t.birth_s, t.life_s) for t in m.targets], columns=["id", "birth_s", "life_s"]
    )
    so = m.scenario.soaring
    dt_s = 1.0 / m.rates.decision_hz  # F1-F3 sum over the decision ticks
    det = frames[names.table_name(names.DETECTIONS)]
    gliders = tuple(glider_summary(gr, tel, so.w_c_min_mps, dt_s) for gr in m.runs)
    statuses = {g.status for g in gliders}
    summary = Summary(
        status="degraded" if "diverged" in statuses or m.faults.struck else "ok",
        scenario=m.scenario.name,
        strategy=m.scenario.strategy,
        reads_truth=m.strategy.lift_source is LiftSource.TRUTH,
        seed=m.scenario.seed,
        n_gliders=len(m.runs),
        duration_s=m.duration_s,
        fdm_hz=m.rates.fdm_hz,
        fdm_steps=m.loop.fdm_steps,
        wall_s=wall_s,
        updrafts_spawned=sum(1 for t in m.thermals if t.birth_s < m.duration_s and t.death_s > 0),
        targets_spawned=len(m.targets),
        F1=f1_detection(det, targets_df, so.tau_t_s, m.duration_s, dt_s=dt_s),
        F2=f2_flight_time(tel, so.reserve_frac, dt_s=dt_s),
        F3=f3_energy(tel, so.lambda_penalty, dt_s=dt_s),
        targets_detected_unique=int(unique_targets_detected(det)),
        updrafts_detected=len(set().union(*(gr.updrafts_detected for gr in m.runs))),
        updrafts_exploited=len(set().union(*(gr.updrafts_exploited for gr in m.runs))),
        constraints=m.constraints.summary(m.separation, m.zone_monitor),
        gliders=gliders,
        faults=m.faults.summaries(),
    )
    return MissionResult(m.scenario, frames, summary)
