"""`proposed-recurrence`: the paper's proposed strategy with a memory of where lift recurs
(beyond the paper).

The paper's gliders keep a lift-probability grid, but it only weights exploration's
destinations, so in a world where thermals recur at ground sources their go / no-go decisions
learn nothing (docs/results.md, "Learning on recurring sources": the learning curve is flat by
construction). This strategy is ``proposed-rho1`` (the manager's divided areas, everything
shared) with one rule added, ``LiftRules.recurrence``: each glider logs when and where it and
the others met lift; a place met at two separate releases or more is recurring, with a period
estimated from the gaps; and when its lift map offers nothing, a recurring place that is due
when the glider would get there goes through the paper's go / no-go rule like a mapped lift.
Everything else is the paper's.
"""

from __future__ import annotations

from skysurf.cooperation.strategies import (
    ALL_KINDS,
    Coverage,
    LiftRules,
    LiftSource,
    PaperStrategy,
    register_strategy,
)

__all__ = ["PROPOSED_RECURRENCE", "RECURRENCE_LIFT_RULES"]

RECURRENCE_LIFT_RULES = LiftRules(recurrence=True)
"""The paper's lift rules plus the recurrence candidates."""

PROPOSED_RECURRENCE = register_strategy(
    PaperStrategy(
        "proposed-recurrence",
        "#0b5d8c",  # a darker proposed-rho1
        shares=ALL_KINDS,
        lift_source=LiftSource.SHARED_MAPS,
        coordinated=True,
        coverage=Coverage.DIVIDED_AREA,
        campaign=False,  # beyond the paper: flown by name
        lift_rules=RECURRENCE_LIFT_RULES,
    )
)
