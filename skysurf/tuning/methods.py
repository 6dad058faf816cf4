"""The tuning-method extension point: one protocol and one registry of gain tuners.

A tuning method spends a :class:`~skysurf.tuning.problem.TuningProblem`'s evaluation budget
(``problem.evaluate``) and returns a dict of what it wants reported (its ``info``);
:func:`skysurf.tuning.runner.tune` then selects the best gains from the problem's history, the
same way for every method. The scenario key ``[tuning] method``, ``skysurf tune --method`` and
the periodic tuner all take their choices from :data:`TUNING_METHODS`.

This module imports no numpy, torch or JSBSim: the command line lists the methods without
loading them, and each member imports its optimiser when it runs. Third parties add methods
with ``register_tuning_method(m)`` or the Python entry point group ``skysurf.tuning_methods``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

from skysurf.registry import Registry

if TYPE_CHECKING:
    from skysurf.tuning.problem import TuningProblem

__all__ = [
    "TUNING_METHODS",
    "TuningMethod",
    "check_tuning_method",
    "register_tuning_method",
    "tuning_method",
]


@runtime_checkable
class TuningMethod(Protocol):
    """A gain tuner: ``run`` spends the problem's budget through ``problem.evaluate``."""

    name: str
    """Registry name (``--method``, ``[tuning] method``)."""
    label: str
    """How tables and messages name it (e.g. "NSGA-III")."""

    def missing(self) -> str | None:
        """None when the method can run here, else one line saying what to install."""
        ...

    def run(self, problem: TuningProblem, seed: int, config: Any = None) -> dict[str, Any]:
        """Tune within the problem's budget; ``config`` is the method's own settings (or
        None: its defaults). Returns the ``info`` the result reports."""
        ...


def check_tuning_method(method: object) -> None:
    """The structural check run at registration (behaviour is tested by flying each one)."""
    assert isinstance(method, TuningMethod), "needs name, label, missing() and run()"
    assert isinstance(method.name, str) and method.name, "name must be a non-empty string"
    assert method.name == method.name.lower() and " " not in method.name, (
        "name must be lower case without spaces (it is typed on the command line)"
    )
    assert isinstance(method.label, str) and method.label, "label must be a non-empty string"


TUNING_METHODS: Registry[TuningMethod] = Registry(
    "tuning method", entry_point_group="skysurf.tuning_methods", check=check_tuning_method
)
"""Every tuning method; the paper's three first (DLnT, NSGA-III, REMO), then the baselines."""


def register_tuning_method(method: TuningMethod, *, replace: bool = False) -> TuningMethod:
    """Add a tuning method to the registry (checked first); returns it."""
    return TUNING_METHODS.register(method, replace=replace)


def tuning_method(name: str, where: str | None = None) -> TuningMethod:
    """The method called ``name``; unknown: UnknownNameError, or an InputError if it cannot
    run here (say what to install)."""
    from skysurf.errors import InputError

    method = TUNING_METHODS.get(name, where)
    reason = method.missing()
    if reason is not None:
        raise InputError(where or "<command line>", f"{name}: {reason}")
    return method


@dataclass(frozen=True)
class _DLnT:
    name: str = "dlnt"
    label: str = "DLnT"

    def missing(self) -> str | None:
        return None

    def run(self, problem: TuningProblem, seed: int, config: Any = None) -> dict[str, Any]:
        from skysurf.tuning.dlnt import DLnT

        return DLnT(problem, seed, config).run().to_dict()


@dataclass(frozen=True)
class _NSGA3:
    name: str = "nsga3"
    label: str = "NSGA-III"
    warm: bool = False  # a benchmark variant: the start gains in the initial population

    def missing(self) -> str | None:
        return None

    def run(self, problem: TuningProblem, seed: int, config: Any = None) -> dict[str, Any]:
        from skysurf.tuning.baselines import run_nsga3

        return run_nsga3(problem, seed, warm=True) if self.warm else run_nsga3(problem, seed)


@dataclass(frozen=True)
class _REMO:
    name: str = "remo"
    label: str = "REMO"

    def missing(self) -> str | None:
        import importlib.util

        try:
            found = importlib.util.find_spec("ddmtolab") is not None
        except ValueError:
            found = False
        if found:
            return None
        return (
            "REMO needs ddmtolab: pip install '.[remo]' && pip install --no-deps ddmtolab==1.0.10"
        )

    def run(self, problem: TuningProblem, seed: int, config: Any = None) -> dict[str, Any]:
        from skysurf.tuning.baselines import run_remo

        return run_remo(problem, seed)


@dataclass(frozen=True)
class _Default:
    name: str = "default"
    label: str = "default gains"

    def missing(self) -> str | None:
        return None

    def run(self, problem: TuningProblem, seed: int, config: Any = None) -> dict[str, Any]:
        from skysurf.tuning.baselines import run_default

        return run_default(problem, seed)


for _m in (
    _DLnT(),
    _NSGA3(),
    _REMO(),
    _NSGA3("nsga3_warm", "NSGA-III (warm start)", warm=True),
    _Default(),
):
    register_tuning_method(_m)
