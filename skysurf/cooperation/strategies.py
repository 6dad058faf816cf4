"""Strategies: what a fleet shares and who coordinates it. Only the strategy object differs
between them; the state machine, guidance, thresholds and FDM are the same for all.

Each strategy is a small frozen description checked by `check_strategy` (a conformance
check every registered strategy passes). The cooperative variants of the paper
(proposed-rho1, proposed-rho0) need the global manager and are registered when it exists.
`oracle` is the upper bound: the only strategy handed the truth (every live thermal), by
the sim, so that no brain imports the world.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Strategy:
    """What gliders keep and share."""

    name: str
    uses_maps: bool  # keeps its own lift / mission maps
    shares_lift: bool  # broadcasts where lift was met (within radio range, relayed)
    shares_mission: bool = False  # broadcasts targets detected and areas covered
    divides_area: bool = False  # RoI_rho = 1: one sub-area per glider
    manager: bool = False  # the global manager coordinates levels 1-3
    reads_truth: bool = False  # the oracle upper bound only


STRATEGIES: dict[str, Strategy] = {
    s.name: s
    for s in (
        Strategy("non-cooperative", uses_maps=True, shares_lift=False),
        Strategy("zero-knowledge", uses_maps=False, shares_lift=False),
        Strategy("semi-cooperative", uses_maps=True, shares_lift=True),
        # the bound: the best coordination (proposed-rho1) plus the truth about every live
        # thermal, so that no strategy flying the same gliders should beat it
        Strategy(
            "oracle",
            uses_maps=True,
            shares_lift=True,
            shares_mission=True,
            divides_area=True,
            manager=True,
            reads_truth=True,
        ),
        Strategy(
            "proposed-rho1",
            uses_maps=True,
            shares_lift=True,
            shares_mission=True,
            divides_area=True,
            manager=True,
        ),
        Strategy(
            "proposed-rho0",
            uses_maps=True,
            shares_lift=True,
            shares_mission=True,
            divides_area=False,
            manager=True,
        ),
    )
}


def check_strategy(s: Strategy) -> None:
    """Conformance: a strategy's flags must be consistent."""
    if not s.name:
        raise ValueError("a strategy needs a name")
    if (s.shares_lift or s.shares_mission) and not s.uses_maps:
        raise ValueError(f"{s.name}: sharing maps needs maps")
    if s.manager and not (s.shares_lift and s.shares_mission):
        raise ValueError(f"{s.name}: the global manager works on shared maps")


for _s in STRATEGIES.values():
    check_strategy(_s)
