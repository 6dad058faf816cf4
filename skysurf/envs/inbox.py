"""What a glider's brain was handed in a step: its camera frames, the traffic it heard, the
lift features and mission messages it received, read off the calls the simulation makes.

The environment fits an :class:`Inbox` to each glider's pilot of the mission: the pilot's
entry points (``decide``, ``receive_traffic``, ``receive_lift``, ``receive_mission``) are
wrapped on that instance so that each call is noted and then passed on unchanged. So the
observation carries exactly what the brain received, and nothing the simulation kept back.
At the options level the inbox also applies the option chosen, right after the pilot's own
decision (see :mod:`skysurf.envs.options`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

__all__ = ["Inbox"]


@dataclass
class Inbox:
    """One glider's inputs since the last observation."""

    camera: Any = None  # the last camera frame (skysurf.sensors.camera.CameraObservation)
    decided: bool = False  # a decision tick ran
    lift: list[tuple[Any, float, int]] = field(default_factory=list)  # (message, t_s, sender)
    mission: list[tuple[Any, int]] = field(default_factory=list)  # (message, sender)
    option: Callable | None = None  # applied after the next decision, then cleared

    def clear(self) -> None:
        """Empty it for the next step (the camera frame stays: it is what is in view)."""
        self.decided = False
        self.lift.clear()
        self.mission.clear()

    def fit(self, pilot) -> None:
        """Wrap the pilot's entry points on this instance (the class is left alone)."""
        decide, receive_lift, receive_mission = (
            pilot.decide,
            pilot.receive_lift,
            pilot.receive_mission,
        )

        def decide_noted(s, camera=None):
            self.camera, self.decided = camera, True
            transitions = decide(s, camera)
            if self.option is not None:
                option, self.option = self.option, None
                transitions = transitions + option(pilot, s)
            return transitions

        def receive_lift_noted(message, t_s, sender):
            self.lift.append((message, t_s, sender))
            receive_lift(message, t_s, sender)

        def receive_mission_noted(items, sender):
            self.mission.extend((m, sender) for m in items)
            receive_mission(items, sender)

        pilot.decide = decide_noted
        pilot.receive_lift = receive_lift_noted
        pilot.receive_mission = receive_mission_noted
