"""Airframe copies whose aerodynamics differ from the inner loop's model of them.

The aerodynamic functions and the dynamic inversion read the same derivative properties
(``aero/coefficient/*``). To test the inversion's robustness, a copy of the airframe folder
scales one derivative where the aerodynamic functions read it, and nowhere else: the plant
changes, the controller's model does not.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

from skysurf.fdm.airframe import resolve_airframe


def perturbed_airframe(
    dest_dir: Path, derivative: str, factor: float, source: str | Path | None = None
) -> Path:
    """Copy the airframe folder into `dest_dir` (named after the source) with the aerodynamic
    functions reading `factor` times ``aero/coefficient/<derivative>``; returns the folder."""
    src = resolve_airframe(source).folder
    dest = Path(dest_dir) / src.name
    shutil.copytree(src, dest)
    xml = dest / f"{src.name}.xml"
    text = xml.read_text()
    start, end = text.index("<aerodynamics>"), text.index("</aerodynamics>")
    aero = text[start:end]
    pattern = re.compile(
        r"<property>\s*aero/coefficient/" + re.escape(derivative) + r"\s*</property>"
    )
    aero, n = pattern.subn(
        f"<product> <value> {factor!r} </value> "
        f"<property> aero/coefficient/{derivative} </property> </product>",
        aero,
    )
    if n == 0:
        raise ValueError(f"{xml}: the aerodynamics read no aero/coefficient/{derivative}")
    xml.write_text(text[:start] + aero + text[end:])
    return dest
