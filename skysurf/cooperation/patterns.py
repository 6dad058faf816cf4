"""Coverage patterns: how a glider flies its sub-mission, as the manager assigns it.

A :class:`Pattern` is a mode (a :class:`~skysurf.interfaces.states.Task`), a turn sense, a
rotation of the sweep lines and an explorer index. Its text form, used in logs, scenarios and
tests, is :meth:`Pattern.parse`'s input and ``str(pattern)``'s output:

- ``"sweep+1"``, ``"sweep-1"``: a lawnmower (Alg. 2 sweep) with xi_D = +1 / -1;
  ``"sweep+1@90"`` etc.: the same with the sweep lines rotated by 90 (then 45, 135) degrees
  from the Alg. 2 sweep edge, so four directions x two turn senses = 8 sweep patterns.
- ``"expand_sweep+1"``, ``"expand_sweep-1"``: concentric expanding polygons, xi_D = +1 / -1.
- ``"explore_global"``, ``"explore_local"``, then ``"explore_global#2"``, ...: the k-th
  explorer of a sub-area (its roulette wheel should avoid the others' destinations).
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass

from skysurf.interfaces.states import Task

__all__ = [
    "LEVEL1_CYCLE",
    "LEVEL1_REPERTOIRE",
    "Pattern",
    "all_patterns",
    "patterns_of",
]

_SWEEP_ANGLES = (0, 90, 45, 135)
_SWEEPS = frozenset({Task.SWEEP, Task.EXPAND_SWEEP})
_PATTERN = re.compile(
    r"^(sweep|expand_sweep)([+-]1)(?:@(\d+))?$|^(explore_global|explore_local)(?:#(\d+))?$"
)


@dataclass(frozen=True)
class Pattern:
    """A coverage pattern: the mode, xi_D (+1 counter-clockwise / -1 clockwise; 0 for
    exploration), the sweep-line rotation from the Alg. 2 sweep edge, the explorer index."""

    task: Task
    direction: int = 0
    angle_offset_deg: float = 0.0
    index: int = 1

    def __post_init__(self) -> None:
        if self.task in _SWEEPS:
            ok = self.direction in (1, -1) and self.index == 1
            ok = ok and (self.angle_offset_deg == 0.0 or self.task is Task.SWEEP)
        else:
            ok = self.direction == 0 and self.angle_offset_deg == 0.0 and self.index >= 1
        if not ok:
            raise ValueError(f"not a pattern: {self!r}")

    @classmethod
    def parse(cls, text: str) -> Pattern:
        """The pattern of a text form (see the module docstring)."""
        m = _PATTERN.match(text)
        if m is None:
            raise ValueError(f"not a pattern: {text!r}")
        if m.group(1):
            return cls(Task(m.group(1)), int(m.group(2)), float(m.group(3) or 0), 1)
        return cls(Task(m.group(4)), 0, 0.0, int(m.group(5) or 1))

    def __str__(self) -> str:
        if self.task in _SWEEPS:
            s = f"{self.task.value}{'+1' if self.direction > 0 else '-1'}"
            return s if self.angle_offset_deg == 0.0 else f"{s}@{self.angle_offset_deg:g}"
        return self.task.value if self.index == 1 else f"{self.task.value}#{self.index}"


def patterns_of(task: Task, k: int) -> Pattern | None:
    """The ``k``-th (0-based) pattern of a mode, or None when the mode has no more (sweep has
    8, expand_sweep 2, the exploration modes any number)."""
    if task is Task.SWEEP:
        if k >= 2 * len(_SWEEP_ANGLES):
            return None
        return Pattern(task, 1 if k % 2 == 0 else -1, float(_SWEEP_ANGLES[k // 2]))
    if task is Task.EXPAND_SWEEP:
        return None if k >= 2 else Pattern(task, 1 if k == 0 else -1)
    return Pattern(task, 0, 0.0, k + 1)


def all_patterns(task: Task, limit: int = 64) -> Iterable[Pattern]:
    """The patterns of a mode in order (at most ``limit``)."""
    for k in range(limit):
        p = patterns_of(task, k)
        if p is None:
            return
        yield p


def _patterns(*texts: str) -> tuple[Pattern, ...]:
    return tuple(Pattern.parse(t) for t in texts)


LEVEL1_REPERTOIRE: tuple[Pattern, ...] = _patterns(
    "sweep+1",
    "expand_sweep+1",
    "sweep-1",
    "expand_sweep-1",
    "sweep+1@90",
    "sweep-1@90",
    "sweep+1@45",
    "sweep-1@45",
    "sweep+1@135",
    "sweep-1@135",
)
"""Every level-1 pattern, in the fixed order that an unmanaged glider's draw indexes (so that a
seed keeps its draws whatever order the manager takes them in)."""

LEVEL1_CYCLE: tuple[Pattern, ...] = _patterns(
    # distinct lanes first: sweep+1 and sweep-1 of one area are the same lanes flown from
    # neighbouring starts (two proposed-rho0 gliders 29 % of the time within 400 m of each
    # other, targets seen 1.63 times each with 6 gliders), so the lane angles vary before the
    # turn does
    "sweep+1",
    "expand_sweep+1",
    "sweep+1@90",
    "expand_sweep-1",
    "sweep+1@45",
    "sweep+1@135",
    "sweep-1",
    "sweep-1@90",
    "sweep-1@45",
    "sweep-1@135",
)
"""The order in which the gliders of one sub-area take the level-1 patterns."""
