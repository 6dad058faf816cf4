"""Mission memory: a glider's maps (lift, lift probability, mission), the targets it has
seen, and the messages it keeps for and takes from the others.

What is kept and shared is the strategy's choice (`keeps_maps`, `shares`); how a camera
sighting or a message enters the maps is Alg. 1's (lines 11-13) and the same for all.
"""

from __future__ import annotations

import numpy as np

from skysurf.agent.config import PilotConfig
from skysurf.agent.messages import (
    FootprintMessage,
    LiftBroadcast,
    LiftMessage,
    LiftStatusMessage,
    TargetMessage,
)
from skysurf.cooperation.strategies import MessageKind, Strategy
from skysurf.interfaces.state import SensedState
from skysurf.maps.grids import Grid, LiftProbabilityGrid, MissionMap, priority_map
from skysurf.maps.lift import LiftMap
from skysurf.maps.recurrence import RecurrenceLog

MissionMessage = TargetMessage | FootprintMessage


class MissionMemory:
    """The maps and message queues of one glider."""

    def __init__(
        self,
        strategy: Strategy,
        bounds: tuple[float, float, float, float],
        *,
        grid_cell_m: float,
        c_max_s: float,
        tau_t_s: float,
        delta_t_s: float,
    ):
        self.strategy = strategy
        self.tau_t_s = tau_t_s  # a target is monitored for tau_t after its first detection
        self.delta_t_s = delta_t_s  # and its map entry is refreshed at most every delta_t
        self.grid = Grid(bounds, grid_cell_m)
        self.lift_map = LiftMap(c_max_s=c_max_s, status_life_s=strategy.lift_rules.status_life_s)
        self.lift_prob = LiftProbabilityGrid(self.grid)
        # where lift recurs and when (beyond the paper: LiftRules.recurrence)
        recurs = strategy.keeps_maps and strategy.lift_rules.recurrence
        self.recurrence = RecurrenceLog() if recurs else None
        self.mission_map = MissionMap(self.grid)
        self.target_times: dict[int, tuple[float, float]] = {}  # first sighting, last update
        self._lift_out: list[int] = []  # lift feature ids to share at the next decision tick
        self._status_out: list[LiftStatusMessage] = []
        self.gone_by: dict[int, str] = {}  # feature id -> the glider that reported it gone
        self._mission_out: list[MissionMessage] = []

    @classmethod
    def from_config(cls, cfg: PilotConfig, bounds: tuple[float, float, float, float]):
        """The memory a pilot of this configuration keeps over the region's bounds."""
        return cls(
            cfg.strategy,
            bounds,
            grid_cell_m=cfg.grid_cell_m,
            c_max_s=cfg.c_max_s,
            tau_t_s=cfg.tau_t_s,
            delta_t_s=cfg.delta_t_s,
        )

    # ---- lift ----------------------------------------------------------------------
    def record_lift(
        self, x_m: float, y_m: float, t_s: float, strength_mps: float, radius_m: float
    ) -> None:
        """Lift met here (the probability grid of exploration, and the recurrence log), if
        this glider keeps maps."""
        if self.strategy.keeps_maps:
            self.lift_prob.record_lift(x_m, y_m, t_s)
            if self.recurrence is not None:
                self.recurrence.record(x_m, y_m, t_s, strength_mps, radius_m)

    def share_lift(self, feature_id: int) -> None:
        """Queue a lift feature for the others, if the strategy shares lift."""
        if MessageKind.LIFT in self.strategy.shares:
            self._lift_out.append(feature_id)

    def first_turn_done(
        self,
        x_m: float,
        y_m: float,
        w_c_mps: float | None,
        radius_m: float,
        t_s: float,
        kept: bool,
        centre_sigma_m: float | None = None,
    ) -> int | None:
        """An evaluation orbit ended: map the lift met at its core estimate with the climb
        measured (0 if too short to tell). Lift kept (exploited or chased) is marked entered
        and shared; lift left is held off. Returns the feature id (None if not mapped: a
        strategy that keeps no maps maps nothing it meets)."""
        if not self.strategy.keeps_maps:
            return None
        lift_map = self.lift_map
        w_c = w_c_mps if w_c_mps is not None else 0.0
        fid = lift_map.add(x_m, y_m, w_c, radius_m, t_s, centre_sigma_m=centre_sigma_m)
        self.record_lift(x_m, y_m, t_s, w_c, radius_m)
        if fid is not None and kept:
            self.share_lift(fid)  # share where lift was met and kept
            lift_map.mark_entered(fid, t_s)
        elif fid is not None:
            lift_map.mark_rejected(fid, t_s)
        return fid

    def climb_done(
        self,
        feature_id: int | None,
        x_m: float,
        y_m: float,
        climb_mps: float,
        radius_m: float,
        t_s: float,
        centre_sigma_m: float | None = None,
    ) -> int | None:
        """A climb ended: its measured strength updates the lift's feature (mapped afresh
        here if it faded meanwhile) and is shared. Returns the feature id (None without
        maps)."""
        if not self.strategy.keeps_maps:
            return None
        lift_map, fid = self.lift_map, feature_id
        if fid is not None and lift_map.get(fid) is not None:
            lift_map.update_strength(fid, climb_mps, t_s)
            lift_map.mark_entered(fid, t_s)
        else:
            # a climb longer than c_max outlives its map entry (Eq. decay ages features
            # from their first sighting): the thermal is still here, so map it afresh
            fid = lift_map.add(x_m, y_m, climb_mps, radius_m, t_s, centre_sigma_m=centre_sigma_m)
            if fid is not None:
                lift_map.mark_entered(fid, t_s)
        if fid is not None:
            self.share_lift(fid)  # the climb's measured strength
        if self.recurrence is not None:  # the climb's strength is what the place gives
            self.recurrence.record(x_m, y_m, t_s, climb_mps, radius_m)
        return fid

    def report_status(
        self, x_m: float, y_m: float, strength_mps: float, going: bool, t_s: float
    ) -> None:
        """The state of the thermal this glider circles in (or found gone): into its own map
        and, if the strategy shares LIFT_STATUS, queued for the others."""
        if MessageKind.LIFT_STATUS not in self.strategy.shares:
            return
        self.lift_map.apply_status(x_m, y_m, strength_mps, going, t_s)
        self._status_out.append(LiftStatusMessage(x_m, y_m, strength_mps, going, t_s))

    def take_lift_messages(self) -> list[LiftBroadcast]:
        """The queued lift features as they are now, each once, then the status reports
        (the queues are emptied)."""
        out: list[LiftBroadcast] = [
            LiftMessage(f) for fid in dict.fromkeys(self._lift_out) if (f := self.lift_map.get(fid))
        ]
        out.extend(self._status_out)
        self._lift_out.clear()
        self._status_out = []
        return out

    def receive_lift(self, message: LiftBroadcast, t_s: float, sender: int) -> None:
        """A lift feature another glider shared, merged into this glider's own map, or its
        status report of a thermal (which may drop the feature: "gone")."""
        if not self.strategy.keeps_maps:
            return
        if isinstance(message, LiftStatusMessage):
            m = message
            fid = self.lift_map.apply_status(
                m.x_m, m.y_m, m.strength_mps, m.going, m.t_s, sender=str(sender)
            )
            if fid is not None and not m.going:
                self.gone_by[fid] = str(sender)
            return
        f = message.feature
        self.lift_map.add_feature(f, t_s, sender=str(sender))
        self.record_lift(f.x_m, f.y_m, t_s, f.strength_mps, f.radius_m)

    # ---- targets and coverage ------------------------------------------------------
    def sense_targets(self, s: SensedState, camera) -> None:
        """Record what the camera saw in the mission map, with Alg. 1's rules (lines 11-13):
        a target in view updates the map when at least delta_t has passed since its last
        update and at most tau_t since it was first detected (a new target always does)."""
        self.mission_map.record_footprint(s.x_m, s.y_m, camera.radius_m, s.t_s)
        t = s.t_s
        shares = self.strategy.shares
        if MessageKind.FOOTPRINT in shares:
            self._mission_out.append(FootprintMessage(s.x_m, s.y_m, camera.radius_m, t))
        for tid, (x, y) in zip(camera.target_ids, camera.positions, strict=True):
            first, last = self.target_times.get(tid, (None, None))
            if first is None:
                self.target_times[tid] = (t, t)
                self.mission_map.record_detection(tid, x, y, t, 1.0)
                if MessageKind.TARGET in shares:
                    self._mission_out.append(TargetMessage(tid, x, y, t))
            elif t - last >= self.delta_t_s and t - first <= self.tau_t_s:
                self.target_times[tid] = (first, t)
                self.mission_map.record_detection(tid, x, y, t, t - last)

    def take_mission_messages(self) -> list[MissionMessage]:
        """Detections and footprints to broadcast now; the queue is emptied."""
        out, self._mission_out = self._mission_out, []
        return out

    def receive_mission(self, messages: list[MissionMessage]) -> None:
        """Another glider's detections and footprints: its targets count as known here and
        its footprints reset the idleness it covered."""
        for m in messages:
            if isinstance(m, TargetMessage):
                if m.target_id not in self.target_times:
                    self.target_times[m.target_id] = (m.t_s, m.t_s)
                    self.mission_map.record_detection(m.target_id, m.x_m, m.y_m, m.t_s, 0.0)
            else:
                self.mission_map.record_footprint(m.x_m, m.y_m, m.radius_m, m.t_s)

    def priority(self, t_s: float) -> np.ndarray:
        """The exploration priority over the grid (uniform without maps)."""
        if not self.strategy.keeps_maps:
            return np.ones(self.grid.shape)
        return priority_map(
            self.lift_prob.probability(t_s),
            self.mission_map.target_likelihood(t_s),
            self.mission_map.idleness_s(t_s),
        )
