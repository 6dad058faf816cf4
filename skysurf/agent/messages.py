"""What gliders tell one another over the radio: typed records, one per message kind.

A glider's outbox holds these until the sim delivers them at the next decision tick to the
gliders within radio range (relays included). Each record names its `MessageKind`, the
strategy's unit of what it shares.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from skysurf.cooperation.strategies import MessageKind
from skysurf.maps.lift import LiftFeature

__all__ = [
    "FootprintMessage",
    "LiftBroadcast",
    "LiftMessage",
    "LiftStatusMessage",
    "Message",
    "TargetMessage",
]


@dataclass(frozen=True)
class LiftMessage:
    """Where lift was met and kept, with its measured strength (a lift map feature)."""

    kind: ClassVar[MessageKind] = MessageKind.LIFT
    feature: LiftFeature


@dataclass(frozen=True)
class TargetMessage:
    """A target detected for the first time."""

    kind: ClassVar[MessageKind] = MessageKind.TARGET
    target_id: int
    x_m: float
    y_m: float
    t_s: float


@dataclass(frozen=True)
class FootprintMessage:
    """The ground a camera covered at one decision tick (resets the idleness there)."""

    kind: ClassVar[MessageKind] = MessageKind.FOOTPRINT
    x_m: float
    y_m: float
    radius_m: float
    t_s: float


@dataclass(frozen=True)
class LiftStatusMessage:
    """A thermal's state as the glider circling in it finds it (beyond the paper): the climb
    there now and whether it still goes, or is gone (died, or nothing found where mapped)."""

    kind: ClassVar[MessageKind] = MessageKind.LIFT_STATUS
    x_m: float
    y_m: float
    strength_mps: float
    going: bool
    t_s: float


LiftBroadcast = LiftMessage | LiftStatusMessage
Message = LiftMessage | LiftStatusMessage | TargetMessage | FootprintMessage
