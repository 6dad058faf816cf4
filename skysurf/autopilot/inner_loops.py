"""The inner-loop extension point: what turns the attitude loops' demands into surface commands.

The autopilot's loops run inside JSBSim, as XML systems in the airframe's ``Systems/``
folder (``ap_*.xml``); Python only writes their ``ap/`` properties. An inner loop is
therefore a set of systems an airframe must carry plus the properties that engage it:

- ``pid`` (the default): the PID attitude channels of ``ap_roll``, ``ap_pitch``, ``ap_yaw``;
- ``sdre``: nonlinear dynamic inversion of the p, q, r equations (``ap_sdre.xml``), the loop
  the paper calls SDRE. It reads the airframe's aerodynamic derivatives from named
  properties (:data:`REQUIRED_DERIVATIVES`, :data:`OPTIONAL_DERIVATIVES`) and falls back to
  the PID channels at low dynamic pressure. docs/flight_control.md derives it.

The scenario key ``[autopilot] inner_loop`` takes its choices from :data:`INNER_LOOPS`. Third
parties add loops with ``register_inner_loop(loop)`` or the entry point group
``skysurf.inner_loops``. This module imports no JSBSim.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

from skysurf.errors import AirframeError
from skysurf.registry import Registry

__all__ = [
    "INNER_LOOPS",
    "OPTIONAL_DERIVATIVES",
    "PID",
    "REQUIRED_DERIVATIVES",
    "SDRE",
    "InnerLoop",
    "PidInnerLoop",
    "SdreInnerLoop",
    "check_inner_loop",
    "declared_properties",
    "missing_system",
    "register_inner_loop",
    "require",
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


def require(name: str, airframe_dir: Path) -> InnerLoop:
    """The registered loop `name`, checked against the airframe: AirframeError (one line
    naming the file and what is missing, exit 2) if the airframe cannot fly it."""
    loop = INNER_LOOPS[name]
    gap = loop.missing(Path(airframe_dir))
    if gap is not None:
        path, _, detail = gap.partition(": ")
        raise AirframeError(path, detail)
    return loop


def missing_system(loop: InnerLoop, airframe_dir: Path) -> str | None:
    """One line naming the first of the loop's system files the airframe lacks, or None."""
    for stem in loop.systems:
        path = Path(airframe_dir) / "Systems" / f"{stem}.xml"
        if not path.is_file():
            return f"{path}: missing (the {loop.name} inner loop runs in it)"
    return None


@dataclass(frozen=True)
class PidInnerLoop:
    """The PID attitude channels every bundled airframe flies: engaged by default."""

    name: str = "pid"
    systems: tuple[str, ...] = ("ap_roll", "ap_pitch", "ap_yaw")

    def missing(self, airframe_dir: Path) -> str | None:
        return missing_system(self, airframe_dir)

    def engage(self, glider: Any) -> None:
        """Nothing to write: the airframe's XML flies the PID channels unless told otherwise."""


PID = register_inner_loop(PidInnerLoop())


# The derivatives the dynamic inversion reads, as aero/coefficient/<name>. Required: the
# control powers that make G(X) invertible (Clda, Cmde, Cndr) and each axis's static
# stability and damping, which every airframe has (a missing one is a typo, not an absent
# effect). Optional: cross terms a model may leave out, taken as 0 by ap_sdre.xml.
REQUIRED_DERIVATIVES: tuple[str, ...] = (
    "Clbeta",
    "Clp",
    "Clda",
    "Cmalpha",
    "Cmq",
    "Cmde",
    "Cnbeta",
    "Cnr",
    "Cndr",
)
OPTIONAL_DERIVATIVES: tuple[str, ...] = ("Clr", "Cldr", "Cm0", "Cmalphadot", "Cnp", "Cnda")


def declared_properties(xml_path: Path) -> set[str]:
    """The properties a JSBSim file declares with ``<property value="...">``."""
    root = ET.parse(xml_path).getroot()
    return {(el.text or "").strip() for el in root.iter("property") if el.get("value") is not None}


@dataclass(frozen=True)
class SdreInnerLoop:
    """Nonlinear dynamic inversion of the rotational dynamics (the paper's "SDRE"), in
    ``Systems/ap_sdre.xml``; it keeps the PID channels for their commands and as its
    fallback below a dynamic pressure."""

    name: str = "sdre"
    systems: tuple[str, ...] = ("ap_roll", "ap_pitch", "ap_yaw", "ap_sdre")

    def missing(self, airframe_dir: Path) -> str | None:
        gap = missing_system(self, airframe_dir)
        if gap is not None:
            return gap
        model = Path(airframe_dir) / f"{Path(airframe_dir).name}.xml"
        declared = declared_properties(model)
        for stem in self.systems:
            declared |= declared_properties(Path(airframe_dir) / "Systems" / f"{stem}.xml")
        for name in REQUIRED_DERIVATIVES:
            if f"aero/coefficient/{name}" not in declared:
                return (
                    f"{model}: property aero/coefficient/{name} is not declared "
                    f"(the {self.name} inner loop needs it)"
                )
        return None

    def engage(self, glider: Any) -> None:
        """Switch the inversion on: ap_sdre.xml's channels run and drive the surfaces."""
        glider.set("ap/sdre/engaged", 1.0)


SDRE = register_inner_loop(SdreInnerLoop())
