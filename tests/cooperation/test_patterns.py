"""Typed coverage patterns: the text form round-trips, and only real patterns exist."""

from __future__ import annotations

import pytest

from skysurf.cooperation.patterns import LEVEL1_REPERTOIRE, Pattern, all_patterns
from skysurf.interfaces.states import Task


def test_every_pattern_reads_back_from_its_text():
    every = [p for task in Task for p in all_patterns(task, limit=8)]
    assert len(every) == 8 + 2 + 8 + 8
    for p in every:
        assert Pattern.parse(str(p)) == p
    assert [str(p) for p in all_patterns(Task.SWEEP)][:3] == ["sweep+1", "sweep-1", "sweep+1@90"]
    assert str(Pattern(Task.EXPLORE_LOCAL, index=3)) == "explore_local#3"


def test_a_pattern_carries_its_parts():
    p = Pattern.parse("sweep-1@135")
    assert (p.task, p.direction, p.angle_offset_deg, p.index) == (Task.SWEEP, -1, 135.0, 1)
    assert Pattern.parse("explore_global#2") == Pattern(Task.EXPLORE_GLOBAL, 0, 0.0, 2)
    assert len(set(LEVEL1_REPERTOIRE)) == 10


@pytest.mark.parametrize("text", ["sweep", "sweep+2", "expand_sweep+1@", "explore_global+1", ""])
def test_text_that_is_no_pattern_is_refused(text):
    with pytest.raises(ValueError, match="not a pattern"):
        Pattern.parse(text)


@pytest.mark.parametrize(
    "kw",
    [
        {"task": Task.SWEEP, "direction": 0},
        {"task": Task.EXPAND_SWEEP, "direction": 1, "angle_offset_deg": 90.0},
        {"task": Task.EXPLORE_GLOBAL, "direction": 1},
        {"task": Task.EXPLORE_GLOBAL, "index": 0},
    ],
)
def test_a_pattern_that_cannot_be_flown_is_refused(kw):
    with pytest.raises(ValueError, match="not a pattern"):
        Pattern(**kw)
