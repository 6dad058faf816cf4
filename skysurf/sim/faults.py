"""The scenario's ``[[faults]]`` during a mission: each one's onset, end, events and summary.

Faults start and end on decision ticks: a fault strikes at the first decision tick at or after
its ``at_s`` while its glider still flies (a ``fault`` event), and ends at the first tick at or
after ``until_s``, when its glider's flight ends, or at the mission's end (a ``fault_end``
event). What a fault does is its kind's (:mod:`skysurf.faults`): this module only switches it
on and off, builds the sensor models and radio links of the sensed and radio kinds once, and
calls the FDM kinds' hooks. A kind that retires its glider is handed back to the mission,
which retires it.
"""

from __future__ import annotations

from collections import defaultdict
from typing import TYPE_CHECKING

from skysurf.faults import FAULT_KINDS, FaultLayer, LinkFault, Strike
from skysurf.runfolder.summary import FaultSummary
from skysurf.seeds import stream
from skysurf.sensors.sensed import StateSensor

if TYPE_CHECKING:
    from skysurf.sim.build import GliderRun
    from skysurf.sim.recorder import Recorder

__all__ = ["FaultSchedule"]


class FaultSchedule:
    """Every ``[[faults]]`` entry of a mission, as :class:`~skysurf.faults.Strike` objects."""

    def __init__(self, scenario, runs: list[GliderRun], recorder: Recorder):
        self.recorder = recorder
        self.runs = runs
        self.strikes = [
            Strike(i, spec, FAULT_KINDS[spec.kind]) for i, spec in enumerate(scenario.faults)
        ]
        self._by_glider: dict[int, list[Strike]] = defaultdict(list)
        for s in sorted(self.strikes, key=lambda s: (s.spec.at_s, s.index)):
            self._by_glider[s.spec.glider].append(s)
        self.links: dict[int, list[LinkFault]] = defaultdict(list)  # glider id -> its links
        counts: dict[tuple[int, str], int] = defaultdict(int)
        for s in self.strikes:  # in the scenario's order: each fault's stream is its own
            gid, name = s.spec.glider, s.kind.name
            key = f"fault/{name}/glider-{gid}/{counts[gid, name]}"
            counts[gid, name] += 1
            if s.kind.layer is FaultLayer.SENSED:
                gr = runs[gid - 1]
                model = s.kind.sensor(s, stream(scenario.seed, key))
                models = list(gr.sensor.models)
                if getattr(model, "needs_vario", False) and not any(
                    getattr(m, "is_vario", False) for m in models
                ):
                    models.insert(0, ideal_vario(scenario, gid))
                gr.sensor = StateSensor([*models, model])
            elif s.kind.layer is FaultLayer.FDM:  # off: checks the airframe has its inputs
                s.kind.set_fdm(runs[gid - 1].glider, s, False)
            elif s.kind.layer is FaultLayer.RADIO:
                self.links[gid].append(s.kind.link(s, stream(scenario.seed, key)))

    @property
    def struck(self) -> bool:
        """Whether any fault struck (the run is then ``degraded``)."""
        return any(s.started_s is not None for s in self.strikes)

    def update(self, gr: GliderRun, t_s: float) -> Strike | None:
        """Start and end glider ``gr``'s faults at decision tick ``t_s``; returns the first
        fault that retires it (the mission retires it), or None."""
        for s in self._by_glider.get(gr.id, ()):
            if gr.status != "ok":
                break
            if s.started_s is None and t_s >= s.spec.at_s:
                self._start(gr, s, t_s)
                if s.kind.retires:
                    self._end(gr, s, t_s, f"{s.kind.name}: the glider is retired")
                    return s
            if s.active and s.spec.until_s is not None and t_s >= s.spec.until_s:
                self._end(gr, s, t_s, f"{s.kind.name}: until_s")
        return None

    def flight_ended(self, gr: GliderRun) -> None:
        """End the faults still acting on a glider whose flight has ended."""
        for s in self._by_glider.get(gr.id, ()):
            if s.active:
                self._end(gr, s, gr.ended_at_s, f"{s.kind.name}: the glider's flight ended")

    def close(self, t_s: float) -> None:
        """End every fault still acting at the mission's end."""
        for s in self.strikes:
            if s.active:
                self._end(self.runs[s.spec.glider - 1], s, t_s, f"{s.kind.name}: mission end")

    def summaries(self) -> tuple[FaultSummary, ...]:
        """One entry per ``[[faults]]`` entry, in the scenario's order."""
        return tuple(
            FaultSummary(
                glider=s.spec.glider,
                kind=s.kind.name,
                at_s=s.spec.at_s,
                until_s=s.spec.until_s,
                value=s.spec.value,
                surface=s.spec.surface,
                reason=s.spec.reason,
                started_s=s.started_s,
                ended_s=s.ended_s,
            )
            for s in self.strikes
        )

    def _start(self, gr: GliderRun, s: Strike, t_s: float) -> None:
        s.active, s.started_s = True, t_s
        if s.kind.layer is FaultLayer.FDM:
            s.kind.set_fdm(gr.glider, s, True)
        self.recorder.event(t_s, gr.id, "fault", reason=f"{s.kind.name}: {s.spec.reason}")

    def _end(self, gr: GliderRun, s: Strike, t_s: float, why: str) -> None:
        s.active, s.ended_s = False, t_s
        if s.kind.layer is FaultLayer.FDM and gr.status == "ok":
            s.kind.set_fdm(gr.glider, s, False)
        self.recorder.event(t_s, gr.id, "fault_end", reason=why)


def ideal_vario(scenario, gid: int):
    """A noise-free, unbiased vario instrument with [vario]'s time constant: what a vario
    fault acts on when the scenario models no instrument (the brain then reads it for the
    glider's whole flight)."""
    from skysurf.sensors.vario_model import VarioInstrument, VarioSpec

    spec = VarioSpec(noise_mps=0.0, tau_s=scenario.vario.tau_s, bias_mps=0.0)
    return VarioInstrument(spec, stream(scenario.seed, f"vario/glider-{gid}"))
