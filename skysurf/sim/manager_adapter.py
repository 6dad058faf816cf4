"""The global manager in the loop: what the gliders broadcast in, assignments out.

The manager's decisions are the pure functions of :mod:`skysurf.cooperation.manager`; this
adapter feeds them the gliders' statuses (from their sensed states, as broadcast) within the
leader's radio component, applies the assignments to the pilots and logs them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from skysurf.agent.states import SOARING, SoarState
from skysurf.cooperation.strategies import Coverage
from skysurf.sensors import radio

if TYPE_CHECKING:
    from skysurf.sim.build import GliderRun
    from skysurf.sim.mission import Mission

__all__ = ["ManagerAdapter"]


class ManagerAdapter:
    """The global manager in the loop (levels 1-3, takeover, loss, leader election).

    It decides on what the gliders broadcast (their status), within the leader's radio
    component: gliders out of range keep their assignment until they are heard again.
    The decisions themselves are the pure functions of skysurf.cooperation.manager.
    """

    def __init__(self, mission: Mission):
        from skysurf.cooperation import manager as mgr

        self.m = mission
        self.mgr = mgr
        self.rho = 1 if mission.strategy.coverage is Coverage.DIVIDED_AREA else 0
        self.leader: int | None = None
        self.soaring: set[int] = set()
        self.started: list[int] = []
        self.ended: list[int] = []
        statuses = self._statuses()
        self.areas, self.assignments = mgr.level1_from_roi(statuses, mission.region, self.rho)
        self._apply(self.assignments, 0.0, "level 1: initial assignment")

    def _statuses(self):
        out = []
        for gr in self.m.runs:
            if gr.status != "ok":
                continue
            s, p = gr.sensed(), gr.pilot
            out.append(
                self.mgr.GliderStatus(
                    gr.index + 1,
                    s.x_m,
                    s.y_m,
                    s.alt_m,
                    s.battery_soc,
                    p.state,
                    p.task,
                    self.assignments[gr.index + 1].area_index
                    if hasattr(self, "assignments")
                    else 0,
                    len(gr.targets_seen),
                    len(gr.updrafts_detected),
                    p.sub_mission_done,
                )
            )
        return out

    def _apply(self, assignments, t_s: float, reason: str) -> None:
        old = getattr(self, "assignments", {})
        for gid, a in assignments.items():
            if old.get(gid) == a and t_s > 0.0:
                continue
            gr = self.m.runs[gid - 1]
            if gr.status != "ok":
                continue
            gr.pilot.assign(self.areas[a.area_index], a.task, a.pattern)
            self.m.recorder.event(
                t_s,
                gid,
                "assignment",
                reason=(
                    f"{reason}: area {a.area_index}, {a.task.value}, {a.pattern}"
                    + (f", covering glider {a.covers_for}" if a.covers_for else "")
                ),
            )
        self.assignments = dict(assignments)

    def note_transition(self, gr: GliderRun, tr) -> None:
        gid = gr.index + 1
        if tr.to_state is SoarState.EXPLOIT:
            self.started.append(gid)
        elif tr.from_state in SOARING and tr.to_state not in SOARING and gid in self.soaring:
            self.ended.append(gid)

    def tick(self, t_s: float) -> None:
        mgr = self.mgr
        live = [gr for gr in self.m.runs if gr.status == "ok"]
        lost = [gid for gid in self.assignments if self.m.runs[gid - 1].status != "ok"]
        if not live:
            return
        pos = [(g.glider.state().x_m, g.glider.state().y_m, g.glider.state().alt_m) for g in live]
        labels = radio.components(pos, self.m.scenario.soaring.radio_range_m)
        ids = [g.index + 1 for g in live]
        leaders = mgr.elect_leader(ids, dict(zip(ids, labels, strict=True)), self.leader)
        leader = min(leaders.values()) if self.leader not in leaders.values() else self.leader
        if leader != self.leader:
            self.m.recorder.event(
                t_s, leader, "leader", reason=(f"elected leader (previous: {self.leader})")
            )
            self.leader = leader
        for gid in lost:
            statuses = [*self._statuses(), self._lost_status(gid)]
            self.areas, new = mgr.on_glider_lost_with_areas(
                statuses, self.assignments, gid, self.m.region, self.rho
            )
            self.assignments.pop(gid, None)
            self.soaring.discard(gid)
            self._apply(new, t_s, f"glider {gid} lost: areas reassigned")
        reach = {
            g.index + 1
            for g, lab in zip(live, labels, strict=True)
            if lab == labels[ids.index(leader)]
        }
        statuses = [s for s in self._statuses() if s.id in reach]
        z, reserve = self.m.scenario.soaring.z_m, self.m.scenario.soaring.reserve_frac
        for gid in self.started:
            if gid in reach and gid not in self.soaring:
                self.soaring.add(gid)
                new = mgr.takeover(
                    statuses, self.assignments, gid, areas=self.areas, z_m=z, reserve_frac=reserve
                )
                self._apply(new, t_s, f"level 2: glider {gid} soaring")
        for gid in self.ended:
            if gid in self.soaring:
                self.soaring.discard(gid)
                self._apply(
                    mgr.restore(self.assignments, gid),
                    t_s,
                    f"level 2: glider {gid} done soaring, restored",
                )
        self.started.clear()
        self.ended.clear()
        if any(s.sub_mission_done for s in statuses):
            new = mgr.reassign_level3(
                statuses, self.assignments, self.areas, z_m=z, reserve_frac=reserve
            )
            self._apply(new, t_s, "level 3: sub-mission done")
            for gr in live:
                gr.pilot.sub_mission_done = False

    def _lost_status(self, gid: int):
        gr = self.m.runs[gid - 1]
        s, p = gr.sensed(), gr.pilot
        return self.mgr.GliderStatus(
            gid,
            s.x_m,
            s.y_m,
            s.alt_m,
            s.battery_soc,
            p.state,
            p.task,
            self.assignments[gid].area_index,
            0,
            0,
            False,
        )
