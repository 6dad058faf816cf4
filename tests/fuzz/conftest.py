"""The fuzz targets share one tally; `pytest -s tests/fuzz` prints it at the end."""

from __future__ import annotations

import pytest

from tests.fuzz.mutations import Tally

TALLY = Tally()


@pytest.fixture(scope="session", autouse=True)
def _print_tally():
    yield
    if TALLY.tried:
        print("\nfuzzed bad inputs (target, kind: tried, loaded as valid, clean error):")
        for line in TALLY.lines():
            print("  " + line)
        n = sum(TALLY.tried.values())
        ok = sum(TALLY.valid.values()) + sum(TALLY.clean.values())
        print(f"  all: {n} tried of {len(TALLY.tried)} kinds; {ok} valid or a clean error")
