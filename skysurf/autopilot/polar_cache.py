"""The flown polar, cached on disk: one flight per airframe and rate, not one per process.

A polar is a pure function of the airframe folder's files, the FDM rate, the polar's
parameters, JSBSim and the code that flies it. The cache key hashes all of them: every file
of the airframe folder (path and bytes), `fdm_hz`, the parameters, the JSBSim and skysurf
versions and the source of `skysurf.autopilot` and `skysurf.fdm` (skysurf's version string
does not move with every commit; its flight code does). A changed input is a new key, so an
entry is never stale, only unused.

Entries are JSON files written atomically (a temporary name, then a rename). Concurrent
campaign workers that miss the same key take an advisory lock on the key: one flies, the
others wait and read its entry. A damaged entry is flown again and replaced. Floats go
through JSON's shortest repr, so a cached polar equals the flown one bit for bit.

Where: `$SKYSURF_CACHE_DIR`, else `$XDG_CACHE_HOME/skysurf`, else `~/.cache/skysurf`;
`SKYSURF_CACHE_DIR=off` flies every polar afresh.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
from collections.abc import Iterator
from dataclasses import asdict, fields
from pathlib import Path

import skysurf
from skysurf.atomic import write_atomic
from skysurf.autopilot.polar import (
    MEASURE_S,
    SETTLE_S,
    START_ALT_M,
    GlideSample,
    Polar,
    fly_polar,
)
from skysurf.fdm.airframe import Airframe
from skysurf.fdm.glider import JSBSIM_VERSION

__all__ = ["airframe_hash", "cache_dir", "cached_polar", "polar_from_dict", "polar_key"]

ENV = "SKYSURF_CACHE_DIR"
_FLIGHT_CODE = (Path(__file__).parent, Path(__file__).parents[1] / "fdm")
_FORMAT = 1  # the entry's layout


def cache_dir() -> Path | None:
    """The polar cache's folder, or None when caching is off."""
    env = os.environ.get(ENV)
    if env is not None:
        return None if env.strip().lower() in ("", "off", "0", "none") else Path(env) / "polars"
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "skysurf" / "polars"


def _hash_tree(h, folder: Path, pattern: str) -> None:
    for p in sorted(folder.rglob(pattern)):
        rel = p.relative_to(folder)
        hidden = any(part.startswith(".") or part == "__pycache__" for part in rel.parts)
        if p.is_file() and not hidden:
            h.update(rel.as_posix().encode() + b"\0")
            h.update(p.read_bytes() + b"\0")


def airframe_hash(folder: Path) -> str:
    """SHA-256 of every file of an airframe folder (relative path and bytes, sorted)."""
    h = hashlib.sha256()
    _hash_tree(h, Path(folder), "*")
    return h.hexdigest()


def _code_hash() -> str:
    h = hashlib.sha256()
    for folder in _FLIGHT_CODE:
        _hash_tree(h, folder, "*.py")
    return h.hexdigest()


def polar_key(airframe: Airframe, fdm_hz: int, params: dict) -> str:
    """The entry's name: a hash of everything the polar depends on."""
    doc = {
        "format": _FORMAT,
        "airframe": airframe_hash(airframe.folder),
        "fdm_hz": int(fdm_hz),
        "params": params,
        "jsbsim": JSBSIM_VERSION,
        "skysurf": skysurf.__version__,
        "code": _code_hash(),
    }
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()[:32]


def polar_from_dict(d: dict) -> Polar:
    """A `Polar` back from `dataclasses.asdict` of one (the entry's body)."""
    kw = {f.name: d[f.name] for f in fields(Polar)}
    for name in ("samples", "circling_samples"):
        kw[name] = tuple(GlideSample(**s) for s in d[name])
    return Polar(**kw)


def _read(path: Path) -> Polar | None:
    try:
        return polar_from_dict(json.loads(path.read_text()))
    except (OSError, ValueError, KeyError, TypeError):
        return None  # missing or damaged: fly again


@contextlib.contextmanager
def _locked(path: Path) -> Iterator[None]:
    """An exclusive advisory lock on `path` (a no-op where fcntl is missing)."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not POSIX
        yield
        return
    with open(path, "a+b") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def cached_polar(
    airframe: Airframe,
    *,
    fdm_hz: int,
    alt_m: float = START_ALT_M,
    settle_s: float = SETTLE_S,
    measure_s: float = MEASURE_S,
) -> tuple[Polar, bool]:
    """The airframe's polar at `fdm_hz` and whether it came from the cache."""
    params = {"alt_m": alt_m, "settle_s": settle_s, "measure_s": measure_s}

    def fly() -> Polar:
        return fly_polar(airframe, fdm_hz=fdm_hz, **params)

    folder = cache_dir()
    if folder is None:
        return fly(), False
    entry = folder / f"{polar_key(airframe, fdm_hz, params)}.json"
    hit = _read(entry)
    if hit is not None:
        return hit, True
    try:
        folder.mkdir(parents=True, exist_ok=True)
        lock = _locked(entry.with_suffix(".lock"))
        lock.__enter__()
    except OSError:
        return fly(), False  # a read-only or missing cache is no reason to fail
    try:
        hit = _read(entry)  # another worker may have flown it while this one waited
        if hit is not None:
            return hit, True
        polar = fly()
        with contextlib.suppress(OSError):
            write_atomic(entry, json.dumps(asdict(polar)) + "\n")
        return polar, False
    finally:
        lock.__exit__(None, None, None)
