"""One table of flight-state colours, used by every figure and by the replay files.

Each state has a figure colour (hex, distinct per state) and a Tacview colour name (ACMI
``Color=``, also the KML style), which groups the states by what the glider does: covering
(blue), climbing (green), going to lift (yellow), on the motor (red), keeping safe (orange),
done (grey).
"""

from __future__ import annotations

from dataclasses import dataclass

from skysurf.interfaces.states import SoarState

__all__ = ["OTHER_STATE", "STATE_COLOURS", "StateColour"]


@dataclass(frozen=True)
class StateColour:
    figure: str  # matplotlib colour, "#rrggbb"
    tacview: str  # Tacview colour name


STATE_COLOURS: dict[SoarState, StateColour] = {
    SoarState.FOLLOW_COVERAGE: StateColour("#1f77b4", "Blue"),
    SoarState.EXPLORE: StateColour("#17becf", "Blue"),
    SoarState.FIRST_TURN: StateColour("#ff7f0e", "Green"),
    SoarState.EXPLOIT: StateColour("#d62728", "Green"),
    SoarState.CHASE_LIFT: StateColour("#bcbd22", "Green"),
    SoarState.ENGINE: StateColour("#2ca02c", "Red"),
    SoarState.GO_TO_MAPPED_LIFT: StateColour("#9467bd", "Yellow"),
    SoarState.SEARCHING_ORBIT: StateColour("#e377c2", "Yellow"),
    SoarState.MAINTAIN_SAFETY: StateColour("#8c564b", "Orange"),
    SoarState.MISSION_ENDED: StateColour("#7f7f7f", "Grey"),
}
"""Every SoarState's colours (a test checks that none is missing)."""

OTHER_STATE = StateColour("#000000", "White")
"""The colours of a state this table does not know (a run from another version)."""
