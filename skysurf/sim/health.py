"""The on-board control check: is the glider still following its own autopilot's bank?

A flight computer knows the bank its autopilot commands (``ap/bank-cmd-rad``, the roll loop's
selected command) and the bank its AHRS senses (the sensed state's ``roll_rad``). A healthy
airframe tracks the command within a few degrees, and within a second or two of a new one;
a surface that no longer answers (a stuck aileron) leaves the error large for as long as the
command asks for anything else. The rule: control is lost when the bank error exceeds
``error_limit_rad`` (15 deg) at every decision tick for ``hold_s`` (10 s). The glider is then
retired with status ``degraded_control``: it could not keep its place in the fleet (the
separation rules, the circling and the coverage lanes all assume it can turn), and a glider
spiralling down would be a hazard to the others. A surface stuck where the glider can still
track its commands (a rudder, an aileron stuck near neutral while the commands stay near
wings level) trips nothing, and the glider flies on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["BANK_ERROR_LIMIT_RAD", "CONTROL_HOLD_S", "ControlWatch"]

BANK_ERROR_LIMIT_RAD = math.radians(15.0)
"""Bank error (command minus sensed bank) above which the roll channel is not tracking."""
CONTROL_HOLD_S = 10.0
"""How long the error must stay above the limit for control to count as lost."""


@dataclass
class ControlWatch:
    """One glider's roll-tracking check, fed at every decision tick."""

    error_limit_rad: float = BANK_ERROR_LIMIT_RAD
    hold_s: float = CONTROL_HOLD_S
    since_s: float | None = None  # when the error last went above the limit (None: it is not)

    def update(self, t_s: float, bank_cmd_rad: float, roll_rad: float) -> bool:
        """One decision tick's command and sensed bank; True once control is lost."""
        error = math.remainder(bank_cmd_rad - roll_rad, math.tau)
        if not abs(error) > self.error_limit_rad:  # NaN counts as tracking (nothing known)
            self.since_s = None
            return False
        if self.since_s is None:
            self.since_s = t_s
        return t_s - self.since_s >= self.hold_s
