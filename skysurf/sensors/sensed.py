"""The sensed-state layer: a glider's true state in, what its brain may read out.

Every state a brain is handed passes through one :class:`StateSensor` per glider, which the
simulation owns. Sensor models (a vario's noise and bias, GPS noise or dropout, ...) are applied
here, in order, and nowhere else, so the brain learns of a fault only through what it senses.
With no models the sensed state carries the truth's values unchanged (the same floats, and no
vario reading), so a mission flies bit for bit as if the brain read its FDM.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol, runtime_checkable

from skysurf.interfaces.state import GliderState, SensedState

__all__ = ["SensorModel", "StateSensor"]


@runtime_checkable
class SensorModel(Protocol):
    """One effect on what a glider senses. A model that draws random numbers owns its keyed
    generator (:func:`skysurf.seeds.stream`), so adding a model changes no other stream."""

    def apply(self, sensed: SensedState, truth: GliderState) -> SensedState:
        """The sensed state after this model, given the state so far and the truth."""
        ...


class StateSensor:
    """One glider's sensors: :meth:`sense` turns its FDM's state into its brain's view."""

    __slots__ = ("models",)

    def __init__(self, models: Sequence[SensorModel] = ()):
        self.models = tuple(models)

    def sense(self, truth: GliderState) -> SensedState:
        """What the brain reads at this instant: the truth, through every model in order."""
        sensed = SensedState(*truth)
        for model in self.models:
            sensed = model.apply(sensed, truth)
        return sensed
