"""The fault-kind extension point: what a scenario's ``[[faults]]`` entries may inject.

A fault strikes one glider at ``at_s``. Today there is one kind, ``lost``: the glider is
retired (a radio or airframe loss) and the mission goes on; its status becomes ``lost``.
Each new kind (motor failure, stuck surface, sensor bias or noise, radio silence or loss) is
one more member: where it acts (the FDM's properties, the sensed state between the FDM and the
brain, or the radio), what it does at its onset and, for a fault with an end, at ``until_s``.

``[[faults]] kind`` takes its choices from :data:`FAULT_KINDS`; third parties add kinds with
``register_fault_kind(kind)`` or the entry point group ``skysurf.fault_kinds``. A leaf module
(it imports only the registry), so the scenario schema and the sim may both use it.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from skysurf.registry import Registry

__all__ = [
    "FAULT_KINDS",
    "LOST",
    "FaultKind",
    "FaultLayer",
    "LostFault",
    "check_fault_kind",
    "register_fault_kind",
]


class FaultLayer(enum.Enum):
    """Where a fault acts: the whole glider, its FDM, its sensed state or its radio."""

    GLIDER = "glider"
    FDM = "fdm"
    SENSED = "sensed"
    RADIO = "radio"


@runtime_checkable
class FaultKind(Protocol):
    """One kind of injectable fault."""

    name: str
    """Registry name (``[[faults]] kind``)."""
    layer: FaultLayer
    """Where it acts."""
    retires: bool
    """True when the glider leaves the mission at the onset, with status ``name``."""
    summary: str
    """One line for docs and reports: what the fault does."""


def check_fault_kind(kind: object) -> None:
    """The structural check run at registration."""
    assert isinstance(kind, FaultKind), "needs name, layer, retires and summary"
    assert isinstance(kind.name, str) and kind.name, "name must be a non-empty string"
    assert isinstance(kind.layer, FaultLayer), "layer must be a FaultLayer"
    assert isinstance(kind.retires, bool), "retires must be a bool"
    assert isinstance(kind.summary, str) and kind.summary, "summary must say what it does"


FAULT_KINDS: Registry[FaultKind] = Registry(
    "fault kind", entry_point_group="skysurf.fault_kinds", check=check_fault_kind
)
"""Every fault kind a scenario may inject; ``lost`` first."""


def register_fault_kind(kind: FaultKind, *, replace: bool = False) -> FaultKind:
    """Add a fault kind to the registry (checked first); returns it."""
    return FAULT_KINDS.register(kind, replace=replace)


@dataclass(frozen=True)
class LostFault:
    """The glider is lost at the onset: retired quietly, the rest of the fleet flies on."""

    name: str = "lost"
    layer: FaultLayer = FaultLayer.GLIDER
    retires: bool = True
    summary: str = "the glider is lost (radio or airframe) and retired; the mission goes on"


LOST = register_fault_kind(LostFault())
