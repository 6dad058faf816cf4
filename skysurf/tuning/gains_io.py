"""Tuned gains as a TOML file an airframe or a scenario can load.

The form is one table of JSBSim gain properties (the names in `autopilot.GAINS`), plus an
optional provenance table that loaders ignore:

    [autopilot.gains]
    "ap/roll-kp" = 6.4
    "ap/roll-ki" = 1.8

    [tuning]
    method = "dlnt"
    ...

`load_gains` checks every name and value and raises InputError naming the file and key.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
from pathlib import Path

import tomli_w

from skysurf.atomic import write_atomic
from skysurf.autopilot.autopilot import GAINS
from skysurf.errors import InputError

KNOWN_GAINS = frozenset(p for ps in GAINS.values() for p in ps)


def gains_toml(gains: Mapping[str, float], provenance: Mapping | None = None) -> str:
    """The TOML text of a gains file."""
    doc: dict = {"autopilot": {"gains": {k: float(v) for k, v in gains.items()}}}
    if provenance:
        doc["tuning"] = dict(provenance)
    head = "# Autopilot gains written by `skysurf tune`; load with skysurf.tuning.gains_io.\n"
    return head + tomli_w.dumps(doc)


def write_gains(path: str | Path, gains: Mapping[str, float], provenance=None) -> Path:
    """Write a gains file atomically (temporary name, then rename)."""
    out = Path(path)
    write_atomic(out, gains_toml(gains, provenance).encode("utf-8"))
    return out


def parse_gains(data: Mapping, path: str | Path) -> dict[str, float]:
    """The checked gains of an already parsed TOML document."""
    unknown = set(data) - {"autopilot", "tuning"}
    if unknown:
        raise InputError(path, "unknown table (expected [autopilot.gains])", key=sorted(unknown)[0])
    table = data.get("autopilot", {})
    if not isinstance(table, Mapping):
        raise InputError(path, "must be a table (expected [autopilot.gains])", key="autopilot")
    if set(table) - {"gains"}:
        key = "autopilot." + sorted(set(table) - {"gains"})[0]
        raise InputError(path, "unknown key (expected [autopilot.gains])", key=key)
    gains = table.get("gains")
    if not isinstance(gains, Mapping) or not gains:
        raise InputError(
            path, "no gains (expected a non-empty [autopilot.gains] table)", key="autopilot.gains"
        )
    out: dict[str, float] = {}
    for name, value in gains.items():
        key = f"autopilot.gains.{name}"
        if name not in KNOWN_GAINS:
            raise InputError(path, "not an autopilot gain property", key=key)
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise InputError(path, "must be a number", key=key)
        if not math.isfinite(value) or value < 0:
            raise InputError(path, "must be a finite number >= 0", key=key)
        out[name] = float(value)
    return out


def load_gains(path: str | Path) -> dict[str, float]:
    """Read and check a gains file."""
    p = Path(path)
    if not p.is_file():
        raise InputError(p, "gains file not found")
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise InputError(p, "not a UTF-8 text file") from None
    except OSError as exc:
        raise InputError(p, f"cannot read the file: {exc.strerror or exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(p, f"malformed TOML: {exc}") from None
    return parse_gains(data, p)
