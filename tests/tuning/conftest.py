"""A short reference for tuning tests (about 20 simulated seconds per episode)."""

from __future__ import annotations

import math

import pytest

from skysurf.tuning.reference import Reference, Segment, SegmentMode, Signal

SHORT = Reference(
    name="short",
    segments=(
        Segment(
            Signal.PHI,
            SegmentMode.GLIDE_BANK,
            6.0,
            ((0.0, math.radians(20.0)), (3.0, math.radians(-10.0))),
        ),
        Segment(Signal.PSI, SegmentMode.GLIDE_HEADING, 8.0, ((0.0, math.radians(30.0)),)),
    ),
    settle_s=4.0,
    gust_seed=5,
)


@pytest.fixture
def short_reference() -> Reference:
    return SHORT
