"""What a sensor model or a radio link needs of the fault it plays: whether it acts now, and
its value.

The fault registry (:mod:`skysurf.faults`) builds the models of the sensed-state layer
(:mod:`skysurf.sensors.fault_models`); the models read their fault through this protocol, so
that the sensors (an on-board layer) never import the registry that imports them.
"""

from __future__ import annotations

from typing import Protocol

__all__ = ["FaultState"]


class FaultState(Protocol):
    """One fault during a mission, as its model sees it (:class:`skysurf.faults.Strike`)."""

    @property
    def active(self) -> bool:
        """True while the fault acts (the mission sets it at the onset, clears it at the end)."""
        ...

    @property
    def value(self) -> float | None:
        """The fault's ``value`` from the scenario (m/s, m or a probability, by kind)."""
        ...
