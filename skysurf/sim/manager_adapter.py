"""The global manager in the loop: what the gliders broadcast in, assignments out.

The manager's decisions are the pure functions of :mod:`skysurf.cooperation.manager`; this
adapter feeds them the gliders' statuses (from their sensed states, as broadcast) within the
leader's radio component, applies the assignments to the pilots and logs them.

A loss is learnt as a real manager would: from the glider, or from its silence. A glider
whose own brain ends its flight (the battery reserve, lost roll control) signs off in its
last broadcast; if the leader hears it, its area is re-divided at once. Otherwise a glider the
leader has not heard (its broadcast delivered to the leader by the radio, relays and radio
faults included) for ``[soaring] manager_silence_s`` is declared lost and its area
re-divided, whatever the reason (retired, out of range, a dead radio). A glider declared lost
and heard again rejoins: the manager divides the area afresh at level 1 among the gliders it
manages.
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
    component: a glider the leader heard sign off, or has not heard for
    ``manager_silence_s``, is lost (its area re-divided; a silent one keeps flying its last
    assignment, and rejoins at a level-1 division when heard again). The decisions themselves
    are the pure functions of skysurf.cooperation.manager.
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
        self.silence_s = mission.scenario.soaring.manager_silence_s
        self.heard_s = {gr.id: 0.0 for gr in mission.runs}  # when the manager last heard each
        self.hears_s = {gr.id: 0.0 for gr in mission.runs}  # when each last heard anyone
        statuses = self._statuses()
        self.areas, self.assignments = mgr.level1_from_roi(statuses, mission.region, self.rho)
        self._apply(self.assignments, 0.0, "level 1: initial assignment")

    def _statuses(self):
        """The managed gliders' statuses (every flying one before the first assignment).

        A managed glider the sim has retired stays managed, at its last state, until the
        manager has not heard it for the timeout: the manager never reads the sim's status.
        """
        out = []
        managed = getattr(self, "assignments", None)
        for gr in self.m.runs:
            wanted = gr.status == "ok" if managed is None else gr.id in managed
            if not wanted:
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
                    managed[gr.id].area_index if managed and managed.get(gr.id) else 0,
                    len(gr.targets_seen),
                    len(gr.updrafts_detected),
                    p.sub_mission_done,
                )
            )
        return out

    def _apply(self, assignments, t_s: float, reason: str, *, old_areas=None) -> None:
        """Hand each glider its assignment where it changed: another assignment or, after a
        re-division (``old_areas``: the areas before it), another polygon under the same area
        index."""
        old = getattr(self, "assignments", {})
        for gid, a in assignments.items():
            same = old.get(gid) == a and t_s > 0.0
            if same and old_areas is not None:
                i = a.area_index
                same = i < len(old_areas) and old_areas[i].equals(self.areas[i])
            if same:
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

    def _hear(self, t_s: float, leader: int | None) -> tuple[list[int], list[int], list[int]]:
        """Who the leader heard this tick: returns the managed gliders that signed off, those
        silent for longer than the timeout (lost) and the unmanaged ones heard again
        (back)."""
        if leader is None:
            return [], [], []
        run = self.m.runs[leader - 1]
        heard = {leader, *run.heard_ids}
        for gid in heard:
            self.heard_s[gid] = t_s
        signed = sorted(g for g in run.sign_offs_heard if g in self.assignments)
        lost = [
            g
            for g in self.assignments
            if g not in signed and t_s - self.heard_s[g] > self.silence_s
        ]
        back = [g for g in sorted(heard) if g not in self.assignments]  # all of them fly
        return signed, lost, back

    def tick(self, t_s: float) -> None:
        mgr = self.mgr
        live = [gr for gr in self.m.runs if gr.status == "ok"]
        if not live:
            return
        pos = [(g.glider.state().x_m, g.glider.state().y_m, g.glider.state().alt_m) for g in live]
        labels = radio.components(pos, self.m.scenario.soaring.radio_range_m)
        ids = [g.index + 1 for g in live]
        for g in live:
            if g.heard_ids:
                self.hears_s[g.id] = t_s
        # a glider that has heard nobody for the timeout cannot lead (a dead radio)
        can_lead = [g for g in ids if t_s - self.hears_s[g] <= self.silence_s] or ids
        by_id = dict(zip(ids, labels, strict=True))
        leaders = mgr.elect_leader(can_lead, {g: by_id[g] for g in can_lead}, self.leader)
        leader = min(leaders.values()) if self.leader not in leaders.values() else self.leader
        if leader != self.leader:
            self.m.recorder.event(
                t_s, leader, "leader", reason=(f"elected leader (previous: {self.leader})")
            )
            self.leader = leader
        signed, lost, back = self._hear(t_s, leader)
        for gid in [*signed, *lost]:
            statuses = [*(s for s in self._statuses() if s.id != gid), self._lost_status(gid)]
            old_areas = self.areas
            self.areas, new = mgr.on_glider_lost_with_areas(
                statuses, self.assignments, gid, self.m.region, self.rho
            )
            self.assignments.pop(gid, None)
            self.soaring.discard(gid)
            why = (
                "signed off" if gid in signed else f"lost (silent {t_s - self.heard_s[gid]:.0f} s)"
            )
            self._apply(new, t_s, f"glider {gid} {why}: areas reassigned", old_areas=old_areas)
        if back:
            self.assignments.update({g: None for g in back})  # managed again from now on
            statuses = self._statuses()
            self.areas, new = mgr.level1_from_roi(statuses, self.m.region, self.rho)
            self.assignments = {}
            self._apply(new, t_s, f"glider {', '.join(map(str, back))} heard again: level 1")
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
