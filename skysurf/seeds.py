"""One scenario seed -> independent, keyed random streams.

Each stream is a `numpy.random.Generator` on `SeedSequence(seed, spawn_key=(key,))` with
a key derived from the stream's name, so streams are independent and adding a glider (a
new name) changes no other stream: the thermals stay the same.
"""

from __future__ import annotations

import zlib

import numpy as np


def stream_key(name: str) -> int:
    return zlib.crc32(name.encode("utf-8"))


def stream(seed: int, name: str) -> np.random.Generator:
    """The generator of the named stream ('thermals', 'targets', 'glider-3', ...)."""
    if seed is None:
        raise ValueError("a scenario seed is required (None is not a seed)")
    return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(stream_key(name),)))


def jsbsim_seed(seed: int, name: str) -> int:
    """A 31-bit integer for JSBSim's simulation/randomseed, from the same tree."""
    return int(stream(seed, f"jsbsim/{name}").integers(0, 2**31 - 1))
