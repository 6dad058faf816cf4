"""The names the command line accepts for each extension point, from one place per kind.

Each function returns the registry of its kind (a :class:`skysurf.registry.Registry`), so an
unknown name ends in one line listing the registered names (exit 2). Where an extension
point has no registry yet, the names are read from the module that owns them today and put
in a registry here: the function body is the one place to switch when the registry lands.
Everything is imported on first use.
"""

from __future__ import annotations

from functools import cache

from skysurf.registry import Registry

WHERE = "command line"


def _of_names(kind: str, names, aliases: dict[str, str] | None = None) -> Registry[str]:
    reg: Registry[str] = Registry(kind, name_of=str)
    for name in names:
        if name not in (aliases or {}):
            reg.register(name)
    for alias, name in (aliases or {}).items():
        reg.alias(alias, name)
    return reg


@cache
def strategies() -> Registry:
    """Strategies: the scenario schema's names until the strategy registry lands."""
    from skysurf.config.scenario import _STRATEGY_ALIASES, STRATEGIES

    return _of_names("strategy", STRATEGIES, _STRATEGY_ALIASES)


def campaign_strategies() -> tuple[str, ...]:
    """What `--strategies all` flies, in campaign order."""
    from skysurf.cooperation.strategies import campaign_strategies

    return campaign_strategies()


def thermal_models() -> Registry:
    from skysurf.world.thermals import THERMAL_MODELS

    return THERMAL_MODELS


def planners() -> Registry:
    from skysurf.planning.bench.planners import PLANNERS

    return PLANNERS


def tuning_methods() -> Registry:
    from skysurf.tuning.methods import TUNING_METHODS

    return TUNING_METHODS


@cache
def channels() -> Registry:
    """Autopilot channels (and "all"), the same for `tune` and `step-response`."""
    from skysurf.autopilot.channels import CHANNELS

    return _of_names("channel", CHANNELS)


def check(registry: Registry, name: str, option: str) -> str:
    """`name` as the registry spells it; UnknownNameError naming the option otherwise."""
    return registry.canonical(name, where=f"{WHERE}: {option}")


def check_list(registry: Registry, text: str, option: str, all_: tuple[str, ...] = ()) -> tuple:
    """Names from "A,B" ("all" stands for `all_` when given); repeats dropped, order kept."""
    from skysurf.errors import InputError

    out: list[str] = []
    for item in (p.strip() for p in text.split(",")):
        if not item:
            raise InputError(WHERE, f"empty item in {text!r} (expected 'A,B')", key=option)
        for name in all_ if (item == "all" and all_) else (item,):
            name = check(registry, name, option)
            if name not in out:
                out.append(name)
    return tuple(out)
