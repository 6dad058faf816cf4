"""One syntax for lists of whole numbers on the command line and in the library: "2-6",
"3,7", "2-3,6". This module imports nothing, so every layer may use it."""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["is_bare_number", "parse_int_list"]


def is_bare_number(text: str | int) -> bool:
    """True for "5" (one number written alone), false for "1-5", "3,7" or "abc"."""
    return (isinstance(text, int) and not isinstance(text, bool)) or str(text).strip().isdigit()


def parse_int_list(text: str | int | Sequence[int], *, minimum: int = 0) -> tuple[int, ...]:
    """The numbers of "2-6", "2,4", "3" or "2-3,6", ascending and without repeats.

    Raises ValueError saying what is wrong with which item (empty items, a range that goes
    down, a number below `minimum`)."""
    if isinstance(text, bool):
        raise ValueError(f"expected e.g. '2-6' or '2,4', got {text!r}")
    if isinstance(text, int):
        parts: list[str] = [str(text)]
    elif isinstance(text, str):
        parts = [p.strip() for p in text.split(",")]
    else:
        parts = [str(v) for v in text]
    values: set[int] = set()
    for part in parts:
        if not part:
            raise ValueError(f"empty item in {text!r} (expected e.g. '2-6' or '2,4')")
        lo_s, sep, hi_s = part.partition("-")
        try:
            lo = int(lo_s)
            hi = int(hi_s) if sep else lo
        except ValueError:
            raise ValueError(f"{part!r} is not a number or a range like '2-6'") from None
        if lo < minimum:
            raise ValueError(f"{part!r}: each number must be at least {minimum}")
        if hi < lo:
            raise ValueError(f"{part!r}: the range goes down ({lo} > {hi})")
        values.update(range(lo, hi + 1))
    return tuple(sorted(values))
