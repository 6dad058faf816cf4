"""The two action levels: autopilot setpoints, and the soaring state machine's options.

``setpoints``: a Dict of the flight mode (0 glide, 1 powered climb), the lateral mode
(0 bank, 1 heading) and the bank, heading and airspeed setpoints; the lateral mode picks
which of bank and heading is flown, the XML autopilot holds its own limits. ``options``: one
of :data:`OPTIONS`, applied right after the state machine's own decision at the next decision
tick; an option that does not apply in the state flown changes nothing, and the motor and the
battery reserve stay the state machine's (they are safety).
"""

from __future__ import annotations

import math

import numpy as np
from gymnasium import spaces

from skysurf.agent.states import CIRCLING, NAVIGATION, SOARING, SoarState
from skysurf.interfaces.control import Command, FlightMode, LateralMode, Setpoints

__all__ = ["MODES", "OPTIONS", "command_action", "option_space", "setpoints_space", "to_command"]

MODES = (FlightMode.GLIDE, FlightMode.POWERED_CLIMB)
LATERALS = (LateralMode.BANK, LateralMode.HEADING)
OPTIONS = ("none", "exploit", "leave", "go_to_mapped_lift", "resume_coverage")


def setpoints_space() -> spaces.Dict:
    """The setpoints action space (SI units)."""
    return spaces.Dict(
        {
            "mode": spaces.Discrete(len(MODES)),
            "lateral": spaces.Discrete(len(LATERALS)),
            "bank_rad": spaces.Box(-math.pi / 2, math.pi / 2, (1,), np.float64),
            "heading_rad": spaces.Box(-4 * math.pi, 4 * math.pi, (1,), np.float64),
            "airspeed_mps": spaces.Box(0.0, 60.0, (1,), np.float64),
        }
    )


def option_space() -> spaces.Discrete:
    return spaces.Discrete(len(OPTIONS))


def _scalar(x) -> float:
    return float(np.asarray(x, dtype=np.float64).reshape(-1)[0])


def to_command(action) -> Command:
    """The autopilot command of a setpoints action."""
    lateral = LATERALS[int(action["lateral"])]
    v = float(np.asarray(action["airspeed_mps"]).reshape(-1)[0])
    if lateral is LateralMode.BANK:
        sp = Setpoints(
            bank_rad=float(np.asarray(action["bank_rad"]).reshape(-1)[0]), airspeed_mps=v
        )
    else:
        h = float(np.asarray(action["heading_rad"]).reshape(-1)[0])
        sp = Setpoints(heading_rad=h, airspeed_mps=v)
    return Command(MODES[int(action["mode"])], lateral, sp)


def command_action(cmd: Command) -> dict:
    """The setpoints action that flies a pilot's command exactly (its inverse on the commands
    a pilot gives: glide or powered climb, bank or heading, with an airspeed)."""
    sp = cmd.setpoints
    return {
        "mode": MODES.index(cmd.mode),
        "lateral": LATERALS.index(cmd.lateral),
        "bank_rad": np.array([sp.bank_rad or 0.0]),
        "heading_rad": np.array([sp.heading_rad or 0.0]),
        "airspeed_mps": np.array([sp.airspeed_mps]),
    }


def _target(pilot, option: str) -> SoarState | None:
    st = pilot.state
    if st in (SoarState.ENGINE, SoarState.MISSION_ENDED):
        return None
    nav = pilot.tasking.navigation_state()
    if option == "exploit" and st in (SoarState.FIRST_TURN, SoarState.CHASE_LIFT):
        return SoarState.EXPLOIT
    if option == "leave" and (st in CIRCLING or st is SoarState.GO_TO_MAPPED_LIFT):
        return nav
    if option == "go_to_mapped_lift" and st in NAVIGATION and len(pilot.lift_map) > 0:
        return SoarState.GO_TO_MAPPED_LIFT
    if option == "resume_coverage" and (st in SOARING or st not in NAVIGATION or st is not nav):
        return nav
    return None


def option_callback(index: int):
    """What the inbox applies after the pilot's decision for option ``index`` (None: none)."""
    option = OPTIONS[int(index)]
    if option == "none":
        return None

    def apply(pilot, s):
        to = _target(pilot, option)
        if to is None or to is pilot.state:
            return []
        return pilot.choose(s, to, f"option {option}")

    return apply
