"""The soaring state machine's states (the paper's Fig. states and Alg. 1), the sub-missions
and transitions: what a glider reports to the manager and what the recorder logs."""

from __future__ import annotations

import enum
from dataclasses import dataclass


class SoarState(enum.Enum):
    """What a glider is doing. Navigation states glide; ENGINE is the powered climb."""

    FOLLOW_COVERAGE = "follow_coverage"  # sweep / expand_sweep waypoints (surveillance)
    EXPLORE = "explore"  # roulette-wheel destinations on the priority map
    GO_TO_MAPPED_LIFT = "go_to_mapped_lift"
    SEARCHING_ORBIT = "searching_orbit"  # a mapped lift was not where expected
    FIRST_TURN = "first_turn"  # one evaluation orbit around newly met lift
    EXPLOIT = "exploit"  # centred circling climb
    CHASE_LIFT = "chase_lift"  # tracking weak lift when lift is needed
    ENGINE = "engine"  # powered climb from Z_min to Z
    MAINTAIN_SAFETY = "maintain_safety"  # back inside the RoI
    MISSION_ENDED = "mission_ended"  # battery reserve reached (Alg. 1: FLT_flag false)


NAVIGATION = frozenset({SoarState.FOLLOW_COVERAGE, SoarState.EXPLORE, SoarState.GO_TO_MAPPED_LIFT})
SOARING = frozenset({SoarState.FIRST_TURN, SoarState.EXPLOIT, SoarState.CHASE_LIFT})
CIRCLING = frozenset(
    {SoarState.FIRST_TURN, SoarState.EXPLOIT, SoarState.CHASE_LIFT, SoarState.SEARCHING_ORBIT}
)


class Task(enum.Enum):
    """A glider's sub-mission (Alg. 2)."""

    SWEEP = "sweep"
    EXPAND_SWEEP = "expand_sweep"
    EXPLORE_GLOBAL = "explore_global"
    EXPLORE_LOCAL = "explore_local"


@dataclass(frozen=True)
class Transition:
    """A state change with the reason it happened (every transition is logged)."""

    t_s: float
    glider_id: int
    from_state: SoarState
    to_state: SoarState
    reason: str
