"""The strategy registry and its conformance check: every registered strategy passes it,
and each rule of the contract refuses a strategy that breaks it."""

from __future__ import annotations

from dataclasses import dataclass, replace

import pytest

from skysurf.cooperation.strategies import (
    ALL_KINDS,
    STRATEGIES,
    Coverage,
    LiftCandidate,
    LiftContext,
    LiftSource,
    MessageKind,
    PaperStrategy,
    Strategy,
    campaign_strategies,
    check_strategy,
    register_strategy,
)
from skysurf.registry import RegistrationError, UnknownNameError

PAPER = ("proposed-rho1", "proposed-rho0", "semi-cooperative", "non-cooperative", "zero-knowledge")


@pytest.mark.parametrize("name", STRATEGIES.names())
def test_every_registered_strategy_passes_the_conformance_check(name):
    s = STRATEGIES[name]
    check_strategy(s)
    assert isinstance(s, Strategy)


def test_the_registry_orders_campaigns_tables_and_colours():
    assert STRATEGIES.names()[:6] == (*PAPER, "oracle")
    assert campaign_strategies()[:5] == PAPER and "oracle" not in campaign_strategies()
    assert STRATEGIES["proposed"] is STRATEGIES["proposed-rho1"]  # the paper's alias
    colours = [STRATEGIES[n].colour for n in STRATEGIES.names()]
    assert len(set(colours)) == len(colours)


def test_the_paper_strategies_keep_and_share_what_the_paper_says():
    s = STRATEGIES
    assert s["zero-knowledge"].lift_source is LiftSource.NONE and not s["zero-knowledge"].keeps_maps
    assert (
        s["non-cooperative"].lift_source is LiftSource.OWN_MAP and not s["non-cooperative"].shares
    )
    assert s["semi-cooperative"].shares == {MessageKind.LIFT}
    assert s["proposed-rho1"].coverage is Coverage.DIVIDED_AREA and s["proposed-rho1"].coordinated
    assert s["proposed-rho0"].coverage is Coverage.SHARED_AREA
    assert s["oracle"].lift_source is LiftSource.TRUTH
    assert [n for n in s.names() if s[n].lift_source is LiftSource.TRUTH] == ["oracle"]


def test_the_go_no_go_rules():
    from skysurf.agent.rules import Thresholds

    th = Thresholds()
    high, low = LiftContext(0.0, 600.0, 10.0, th), LiftContext(0.0, 350.0, 10.0, th)
    weak = LiftCandidate(0.0, 0.0, 75.0, 500.0, 0.3)
    paper = STRATEGIES["non-cooperative"]
    assert not paper.accepts_lift(weak, high)  # lift not needed: not worth a detour
    assert paper.accepts_lift(weak, low)  # below Z any mapped lift goes
    oracle = STRATEGIES["oracle"]
    assert oracle.accepts_lift(LiftCandidate(0.0, 0.0, 75.0, 500.0, 2.0, 400.0), high)
    # dies before the glider gets there (50 s at 10 m/s, plus 120 s)
    assert not oracle.accepts_lift(LiftCandidate(0.0, 0.0, 75.0, 500.0, 2.0, 160.0), high)
    assert not oracle.accepts_lift(LiftCandidate(0.0, 0.0, 75.0, 1600.0, 2.0, 900.0), high)


BASE = PaperStrategy("test-strategy", "#123456")


@dataclass(frozen=True)
class _SaysMaybe(PaperStrategy):
    def accepts_lift(self, lift, ctx):
        return "maybe"


@dataclass(frozen=True)
class _Stalls(PaperStrategy):
    def search_airspeed_mps(self, polar, ctx):
        return 0.5 * polar.stall_mps


@dataclass(frozen=True)
class _BadRoute(PaperStrategy):
    def plan_route(self, request):
        return [(1.0, 2.0, 3.0)]


class _Mutable(PaperStrategy):
    __hash__ = None  # what a plain (not frozen) dataclass with eq gets


@pytest.mark.parametrize(
    "strategy, match",
    [
        (replace(BASE, name=""), "needs a name"),
        (replace(BASE, name="two words"), "needs a name"),
        (replace(BASE, colour="blue"), "colour"),
        (replace(BASE, keeps_maps=1), "keeps_maps must be a bool"),
        (replace(BASE, shares={MessageKind.LIFT}), "frozenset of MessageKind"),
        (replace(BASE, shares=frozenset({"lift"})), "frozenset of MessageKind"),
        (replace(BASE, lift_source="own_map"), "LiftSource"),
        (replace(BASE, keeps_maps=False), "lift from a map needs keeps_maps"),
        (
            replace(BASE, keeps_maps=False, lift_source=LiftSource.NONE, shares=ALL_KINDS),
            "sharing needs maps",
        ),
        (replace(BASE, lift_source=LiftSource.SHARED_MAPS), "share LIFT"),
        (replace(BASE, shares=frozenset({MessageKind.LIFT})), "SHARED_MAPS"),
        (replace(BASE, lift_source=LiftSource.TRUTH, campaign=False), "only the oracle"),
        (replace(BASE, coordinated=True), "the manager coordinates"),
        (replace(BASE, coverage=Coverage.SHARED_AREA), "the manager coordinates"),
        (
            replace(BASE, coordinated=True, coverage=Coverage.SHARED_AREA),
            "shared lift and mission maps",
        ),
        (_SaysMaybe("t", "#000000"), "accepts_lift must return a bool"),
        (_Stalls("t", "#000000"), "not flyable"),
        (_BadRoute("t", "#000000"), "plan_route"),
        (_Mutable("t", "#000000"), "immutable"),
        (object(), "needs a name"),
    ],
)
def test_the_check_refuses_a_strategy_that_breaks_the_contract(strategy, match):
    with pytest.raises((ValueError, TypeError), match=match):
        check_strategy(strategy)


def test_register_strategy_checks_orders_and_refuses_taken_names():
    mine = replace(BASE, name="test-registered")
    try:
        assert register_strategy(mine) is mine
        assert STRATEGIES.names()[-1] == "test-registered"
        assert "test-registered" in campaign_strategies()
        # the report's colour and the tables' order come from the registry
        from skysurf.analysis.campaign_report import strategy_colour
        from skysurf.experiments.tables import strategy_order

        assert strategy_colour("test-registered") == "#123456"
        assert strategy_colour("proposed-rho0") == STRATEGIES["proposed-rho0"].colour
        assert strategy_order(["x", "test-registered", "oracle", "proposed-rho1"]) == [
            "proposed-rho1",
            "oracle",
            "test-registered",
            "x",
        ]
        with pytest.raises(RegistrationError, match="registered already"):
            register_strategy(mine)
        with pytest.raises(RegistrationError, match="fails its check"):
            register_strategy(replace(mine, name="test-bad", colour="red"))
        assert "test-bad" not in STRATEGIES
    finally:
        STRATEGIES.unregister("test-registered")
    with pytest.raises(UnknownNameError, match="registered: proposed-rho1, proposed-rho0"):
        STRATEGIES.get("test-registered")
