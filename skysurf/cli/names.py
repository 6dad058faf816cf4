"""The names the command line accepts, from one place per kind: the registries.

Each function returns the registry of its kind (a :class:`skysurf.registry.Registry`), so an
unknown name ends in one line listing the registered names (exit 2). The autopilot's
channels are not an extension point: their fixed list is put in a registry here, so that
they answer the same way. Everything is imported on first use.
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


def strategies() -> Registry:
    from skysurf.cooperation.strategies import STRATEGIES

    return STRATEGIES


def campaign_strategies() -> tuple[str, ...]:
    """What `--strategies all` flies, in campaign order."""
    from skysurf.cooperation.strategies import campaign_strategies

    return campaign_strategies()


def thermal_models() -> Registry:
    from skysurf.world.thermals import THERMAL_MODELS

    return THERMAL_MODELS


def planners() -> Registry:
    from skysurf.bench.planners import PLANNERS

    return PLANNERS


def tuning_methods() -> Registry:
    from skysurf.tuning.methods import TUNING_METHODS

    return TUNING_METHODS


def inner_loops() -> Registry:
    from skysurf.autopilot.inner_loops import INNER_LOOPS

    return INNER_LOOPS


@cache
def channels() -> Registry:
    """Autopilot channels (and "all"), the same for `tune` and `step-response`."""
    from skysurf.autopilot.channels import CHANNELS

    return _of_names("channel", CHANNELS)


def check(registry: Registry, name: str, option: str) -> str:
    """`name` as the registry spells it; UnknownNameError naming the option otherwise."""
    return registry.canonical(name, where=f"{WHERE}: {option}")
