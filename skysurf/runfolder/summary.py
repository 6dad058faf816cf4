"""The summary of a finished run (``summary.json``), typed and versioned.

:class:`Summary` is what the mission returns and what every reader gets back; its JSON keys
are its field names (``constraints`` and ``gliders`` nested), with ``schema_version`` first.
A file without ``schema_version`` is version 1 (written before the key existed) and is read
through :func:`upgrade`; a newer version or a missing key is a one-line
:class:`~skysurf.errors.InputError` naming the file and the key, never a misread.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from skysurf.errors import InputError
from skysurf.runfolder.names import SCHEMA_VERSION

__all__ = ["ConstraintSummary", "FaultSummary", "GliderSummary", "Summary", "upgrade"]

_KEY = "schema_version"
_LISTS = ("gliders", "faults")  # the parts that are lists of records


@dataclass(frozen=True)
class GliderSummary:
    """One glider's figures at the end of the run."""

    id: int
    status: str  # ok, battery_reserve, diverged, or a fault's: lost, motor_failed, degraded_control
    ended_at_s: float | None
    airborne_s: float
    thermal_climb_s: float
    engine_s: float
    battery_used_wh: float
    battery_remaining_frac: float
    updrafts_detected: int
    updrafts_exploited: int
    targets_detected_unique: int
    # the honest climb figures (skysurf.runfolder.climb); None in folders of schema 2
    thermal_gain_m: float | None = None
    strong_climb_s: float | None = None


@dataclass(frozen=True)
class FaultSummary:
    """One ``[[faults]]`` entry as flown: what was asked and when it really acted (both None
    when it never struck: its glider's flight had ended before ``at_s``)."""

    glider: int
    kind: str
    at_s: float
    until_s: float | None
    value: float | None
    surface: str | None
    reason: str
    started_s: float | None  # when it struck (the first decision tick at or after at_s)
    ended_s: float | None  # when it ended: until_s, its glider's end, or the mission's


@dataclass(frozen=True)
class ConstraintSummary:
    """The mission's constraint measures (fractions of decision ticks, counts, glider-seconds)."""

    network_connected_frac: float
    fov_overlap_frac: float
    min_separation_m: float | None
    separation_violations: int
    no_fly_glider_s: float
    turn_rate_violation_glider_s: int
    lift_messages_delivered: int


@dataclass(frozen=True)
class Summary:
    """Run-level figures: identity, rates, the paper's F1-F3, counts, constraints, gliders."""

    status: str  # ok, or degraded (a fault struck, or a glider diverged)
    scenario: str
    strategy: str
    reads_truth: bool
    seed: int
    n_gliders: int
    duration_s: float
    fdm_hz: float
    fdm_steps: int
    wall_s: float
    updrafts_spawned: int
    targets_spawned: int
    F1: float
    F2: float
    F3: float
    targets_detected_unique: int
    updrafts_detected: int
    updrafts_exploited: int
    constraints: ConstraintSummary
    gliders: tuple[GliderSummary, ...]
    # one entry per [[faults]] entry, in the scenario's order; None in folders of schema 3
    faults: tuple[FaultSummary, ...] | None = ()
    schema_version: int = SCHEMA_VERSION

    def to_dict(self) -> dict[str, Any]:
        """The JSON document: ``schema_version`` first, then the fields in order."""
        out: dict[str, Any] = {_KEY: self.schema_version}
        for f in dataclasses.fields(self):
            if f.name == _KEY:
                continue
            v = getattr(self, f.name)
            if f.name == "constraints":
                v = dataclasses.asdict(v)
            elif f.name in _LISTS and v is not None:
                v = [dataclasses.asdict(g) for g in v]
            out[f.name] = v
        return out

    def scalars(self) -> dict[str, Any]:
        """The run-level figures without the nested parts and the schema version."""
        d = self.to_dict()
        for k in (_KEY, "constraints", *_LISTS):
            d.pop(k)
        return d

    def glider(self, glider_id: int) -> GliderSummary | None:
        return next((g for g in self.gliders if g.id == glider_id), None)

    @classmethod
    def from_dict(cls, doc: Mapping[str, Any], path: str | Path = "summary.json") -> Summary:
        """Read a summary document of any known version (upgraded first); a newer version, a
        missing key or a malformed part is an InputError naming ``path`` and the key."""
        if not isinstance(doc, Mapping):
            raise InputError(path, "not a JSON object")
        doc = upgrade(doc, path)
        kw = _take(cls, doc, path, "")
        kw["constraints"] = ConstraintSummary(
            **_take(ConstraintSummary, _part(doc, "constraints", dict, path), path, "constraints.")
        )
        rows = _part(doc, "gliders", list, path)
        kw["gliders"] = tuple(
            GliderSummary(
                **_take(GliderSummary, _obj(g, f"gliders[{i}]", path), path, f"gliders[{i}].")
            )
            for i, g in enumerate(rows)
        )
        if doc.get("faults", ()) is not None:  # None: a schema 3 folder (upgraded)
            rows = _part(doc, "faults", list, path)
            kw["faults"] = tuple(
                FaultSummary(
                    **_take(FaultSummary, _obj(f, f"faults[{i}]", path), path, f"faults[{i}].")
                )
                for i, f in enumerate(rows)
            )
        else:
            kw["faults"] = None
        return cls(**kw)


def _obj(value: Any, key: str, path: str | Path) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise InputError(path, "not a JSON object", key=key)
    return value


def _part(doc: Mapping[str, Any], key: str, kind: type, path: str | Path) -> Any:
    if key not in doc:
        raise InputError(path, "missing (not a run summary, or a damaged one)", key=key)
    if not isinstance(doc[key], kind):
        raise InputError(path, f"must be a JSON {'object' if kind is dict else 'array'}", key=key)
    return doc[key]


def _take(cls: type, doc: Mapping[str, Any], path: str | Path, prefix: str) -> dict[str, Any]:
    """The scalar fields of ``cls`` from ``doc``; nested parts are left to the caller."""
    out: dict[str, Any] = {}
    for f in dataclasses.fields(cls):
        if f.name in ("constraints", *_LISTS):
            continue
        if f.name not in doc:
            raise InputError(
                path, "missing (not a run summary, or a damaged one)", key=prefix + f.name
            )
        out[f.name] = doc[f.name]
    return out


def _v1_to_v2(doc: dict[str, Any]) -> dict[str, Any]:
    """Version 1 (no schema_version key) has the same keys as version 2."""
    return {_KEY: 2, **doc}


def _v2_to_v3(doc: dict[str, Any]) -> dict[str, Any]:
    """Version 3 adds the honest climb figures per glider; a version 2 folder did not
    measure them, so they read as None (recompute them from its telemetry if needed)."""
    out = {**doc, _KEY: 3}
    gliders = doc.get("gliders")
    if isinstance(gliders, list):
        out["gliders"] = [
            {"thermal_gain_m": None, "strong_climb_s": None, **g} if isinstance(g, dict) else g
            for g in gliders
        ]
    return out


def _v3_to_v4(doc: dict[str, Any]) -> dict[str, Any]:
    """Version 4 adds one entry per injected fault to the summary; a version 3 summary did
    not record them, so ``faults`` reads as None (not an empty list: its events table has the
    ``fault`` events of any fault it flew). A manifest gains nothing."""
    out = {**doc, _KEY: 4}
    if "gliders" in doc:
        out = {**out, "faults": doc.get("faults")}
    return out


_UPGRADES: dict[int, Callable[[dict[str, Any]], dict[str, Any]]] = {
    1: _v1_to_v2,
    2: _v2_to_v3,
    3: _v3_to_v4,
}
"""version -> the function that turns a document of that version into the next one."""


def upgrade(doc: Mapping[str, Any], path: str | Path = "summary.json") -> dict[str, Any]:
    """``doc`` (summary.json or manifest.json: both carry the folder's ``schema_version``)
    brought to :data:`SCHEMA_VERSION` by the explicit upgrades, one version at a time; a
    version this skysurf does not know is an InputError."""
    version = doc.get(_KEY, 1)
    if isinstance(version, bool) or not isinstance(version, int) or version < 1:
        raise InputError(path, f"must be a whole number >= 1, got {version!r}", key=_KEY)
    if version > SCHEMA_VERSION:
        raise InputError(
            path,
            f"{version} is newer than this skysurf reads (up to {SCHEMA_VERSION}): upgrade "
            "skysurf to read this run folder",
            key=_KEY,
        )
    out = dict(doc)
    while out.get(_KEY, 1) < SCHEMA_VERSION:
        out = _UPGRADES[out.get(_KEY, 1)](out)
    return out
