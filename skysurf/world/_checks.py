"""Validation shared by the world's value objects."""

from __future__ import annotations

import math


def check_finite(owner: str, **values: object) -> None:
    """Raise ValueError naming `owner.field` for any value that is not a finite number."""
    for name, value in values.items():
        try:
            ok = math.isfinite(float(value))  # type: ignore[arg-type]
        except (TypeError, ValueError):
            ok = False
        if not ok:
            raise ValueError(f"{owner}.{name} must be a finite number, got {value!r}")
