"""The inner-loop extension point: what turns the attitude loops' demands into surface commands.

The autopilot's loops run inside JSBSim, as XML systems in the airframe's ``Systems/``
folder (``ap_*.xml``); Python only writes their ``ap/`` properties. An inner loop is
therefore a set of systems an airframe must carry plus the properties that engage it. Today
there is one, ``pid``: the PID attitude channels of ``ap_roll``, ``ap_pitch`` and ``ap_yaw``.
A dynamic-inversion loop ("SDRE" in the paper) is one more member: its systems, the
derivative properties it needs, and how it engages.

The scenario key ``[autopilot] inner_loop`` takes its choices from :data:`INNER_LOOPS`. Third
parties add loops with ``register_inner_loop(loop)`` or the entry point group
``skysurf.inner_loops``. This module imports no JSBSim.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

from skysurf.registry import Registry

__all__ = [
    "INNER_LOOPS",
    "PID",
    "InnerLoop",
    "PidInnerLoop",
    "check_inner_loop",
    "register_inner_loop",
]


@runtime_checkable
class InnerLoop(Protocol):
    """An inner loop: the systems it flies in and how a glider engages it."""

    name: str
    """Registry name (``[autopilot] inner_loop``)."""
    systems: tuple[str, ...]
    """The airframe's ``Systems/<name>.xml`` files the loop runs in."""

    def missing(self, airframe_dir: Path) -> str | None:
        """None when the airframe can fly this loop, else one line naming the missing file or
        property."""
        ...

    def engage(self, glider: Any) -> None:
        """Select this loop on a loaded glider (write its ``ap/`` properties)."""
        ...


def check_inner_loop(loop: object) -> None:
    """The structural check run at registration."""
    assert isinstance(loop, InnerLoop), "needs name, systems, missing() and engage()"
    assert isinstance(loop.name, str) and loop.name, "name must be a non-empty string"
    assert isinstance(loop.systems, tuple) and loop.systems, "systems must name its XML files"
    assert all(isinstance(s, str) and s for s in loop.systems), "systems are file stems"


INNER_LOOPS: Registry[InnerLoop] = Registry(
    "inner loop", entry_point_group="skysurf.inner_loops", check=check_inner_loop
)
"""Every inner loop; ``pid`` (today's, the default) first."""


def register_inner_loop(loop: InnerLoop, *, replace: bool = False) -> InnerLoop:
    """Add an inner loop to the registry (checked first); returns it."""
    return INNER_LOOPS.register(loop, replace=replace)


@dataclass(frozen=True)
class PidInnerLoop:
    """The PID attitude channels every bundled airframe flies: engaged by default."""

    name: str = "pid"
    systems: tuple[str, ...] = ("ap_roll", "ap_pitch", "ap_yaw")

    def missing(self, airframe_dir: Path) -> str | None:
        for stem in self.systems:
            path = Path(airframe_dir) / "Systems" / f"{stem}.xml"
            if not path.is_file():
                return f"{path}: missing (the {self.name} inner loop runs in it)"
        return None

    def engage(self, glider: Any) -> None:
        """Nothing to write: the airframe's XML flies the PID channels unless told otherwise."""


PID = register_inner_loop(PidInnerLoop())
