"""`tune`: one method, one channel, one budget, one seed -> a `TuningResult`.

The methods are the members of :data:`skysurf.tuning.methods.TUNING_METHODS`.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from typing import Any

from skysurf.fdm.airframe import Airframe
from skysurf.tuning.dlnt import DLnTConfig
from skysurf.tuning.episode import EpisodeConfig
from skysurf.tuning.methods import TUNING_METHODS, tuning_method
from skysurf.tuning.problem import TuningProblem
from skysurf.tuning.reference import TRAIN, Reference
from skysurf.tuning.results import TuningResult, select_best
from skysurf.tuning.space import CHANNELS

__all__ = ["tune"]


def _check_args(channel: str, budget: int, seed: int) -> None:
    if channel not in CHANNELS:
        raise ValueError(f"unknown channel {channel!r}; one of {', '.join(CHANNELS)}")
    if budget < 1:
        raise ValueError("the budget is at least one episode")
    if seed is None:
        raise ValueError("a seed is required (None is not a seed)")


def tune(
    channel: str,
    method: str,
    budget: int,
    seed: int,
    *,
    airframe: Airframe | str | None = None,
    start_gains: Mapping[str, float] | None = None,
    reference: Reference = TRAIN,
    episode: EpisodeConfig | None = None,
    dlnt: DLnTConfig | None = None,
    config: Any = None,
    constrained: bool = True,
    check_steps: bool = True,
    shortlist: int = 30,
    effort_weight: float = 0.0,
) -> TuningResult:
    """Tune `channel`'s gains with `method` in `budget` evaluations on `reference`.

    An evaluation is one episode on the reference plus (if `constrained`) the step tests of
    the channels the gains act on; `check_steps` flies all five tests for the selected gains.
    `config` is the method's own settings (`dlnt` is the same, for DLnT). An unknown method
    raises UnknownNameError (one line listing the registered methods). `effort_weight`
    adds that much of the control effort to the scalar goal (`TuningProblem`).
    """
    _check_args(channel, budget, seed)
    tuner = tuning_method(method)
    method = TUNING_METHODS.canonical(method)
    t0 = time.perf_counter()
    problem = TuningProblem(
        channel,
        budget,
        reference=reference,
        airframe=airframe,
        start_gains=start_gains,
        episode=episode or EpisodeConfig(),
        constrained=constrained,
        effort_weight=effort_weight,
    )
    info = tuner.run(problem, seed, config if config is not None else dlnt)
    info["requests"] = problem.requests
    checks = problem.check_wall_s
    sel = select_best(problem, shortlist=shortlist, check_steps=check_steps)
    start = {n: float(problem.start_gains[n]) for n in problem.space.names}
    start_ep = problem.fly(start, reference)
    start_agg = start_ep.aggregate
    walls = problem.episode_wall_s
    return TuningResult(
        method=method,
        channel=channel,
        seed=int(seed),
        budget=int(budget),
        history=problem.history(),
        start_gains=start,
        best_gains=sel.gains,
        best_eval=sel.eval_index,
        train_aggregate=sel.train_aggregate if sel.eval_index >= 0 else start_agg,
        start_train_aggregate=start_agg,
        steps=sel.steps,
        checked=sel.checked,
        wall_s=time.perf_counter() - t0,
        episode_wall_s=sum(walls) / len(walls) if walls else 0.0,
        step_check_wall_s=sum(checks) / len(checks) if checks else 0.0,
        info=info,
        effort_weight=float(effort_weight),
        train_effort=sel.train_effort if sel.eval_index >= 0 else start_ep.scores["effort"],
        start_train_effort=start_ep.scores["effort"],
    )
