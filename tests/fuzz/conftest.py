"""The fuzz targets share one tally; `SKYSURF_FUZZ_TALLY=FILE pytest tests/fuzz -n 0` writes it
to FILE at the end (target, kind: inputs tried, loaded as valid, refused with a clean error)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from tests.fuzz.mutations import Tally

TALLY = Tally()


@pytest.fixture(scope="session", autouse=True)
def _write_tally():
    yield
    out = os.environ.get("SKYSURF_FUZZ_TALLY")
    if out and TALLY.tried:
        n, valid, clean = (sum(c.values()) for c in (TALLY.tried, TALLY.valid, TALLY.clean))
        damage = {kind.split(":")[-1] for _, kind in TALLY.tried}
        targets = {target for target, _ in TALLY.tried}
        lines = [
            *TALLY.lines(),
            f"all: {n} inputs tried, {len(damage)} kinds of damage on {len(targets)} targets"
            f" ({len(TALLY.tried)} target-kind pairs): {valid} still valid and loaded,"
            f" {clean} refused with one line naming the file (any other outcome fails its test)",
        ]
        Path(out).write_text("\n".join(lines) + "\n", encoding="utf-8")
