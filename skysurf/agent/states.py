"""The soaring state machine's states and transitions: interface types, re-exported.

They live in :mod:`skysurf.interfaces.states` because the manager, the simulation and the
analysis read them too, and none of those may import the pilot.
"""

from skysurf.interfaces.states import CIRCLING, NAVIGATION, SOARING, SoarState, Task, Transition

__all__ = ["CIRCLING", "NAVIGATION", "SOARING", "SoarState", "Task", "Transition"]
