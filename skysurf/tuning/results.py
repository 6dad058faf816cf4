"""A tuning run's result, and the one selection rule every method's history goes through.

Selection: the flown candidates ordered by aggregate tracking error on the training
reference (plus the problem's effort weight times the control effort, if one is set); the
first whose gains meet every Flight-core-II step-response bound
(`skysurf.autopilot.steps`, all five channels) is the method's best. In a constrained
problem the bounds of the tuned channel's tests were flown with each evaluation, so only
feasible candidates are considered and the five tests are flown once more for the winner;
otherwise up to `shortlist` candidates are flown in order. If none passes, the start gains
stay (flagged `fallback`). The same rule for DLnT, NSGA-III, REMO and the defaults.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from skysurf.tuning.problem import TuningProblem, step_check, weighted_goal


@dataclass
class Selection:
    eval_index: int  # -1: the start gains (fallback)
    gains: dict[str, float]
    train_aggregate: float
    steps: list[dict]
    checked: int  # candidates whose step responses were flown
    train_effort: float = math.nan

    @property
    def steps_ok(self) -> bool:
        return all(s["ok"] for s in self.steps) if self.steps else True


def select_best(
    problem: TuningProblem, *, shortlist: int = 30, check_steps: bool = True
) -> Selection:
    """The best flown candidate that meets the step bounds (see the module docstring)."""
    hist = problem.history()
    ok = hist[~hist["diverged"].astype(bool)]
    if problem.constrained:
        ok = ok[ok["steps_ok"].astype(bool)]
        shortlist = len(ok)
    w = getattr(problem, "effort_weight", 0.0)
    if w:
        ok = ok.assign(_goal=weighted_goal(ok["aggregate"], ok["effort"], w))
        ok = ok.sort_values(["_goal", "eval"], kind="stable")
    else:
        ok = ok.sort_values(["aggregate", "eval"], kind="stable")
    names = problem.space.names
    checked = 0
    for _, row in ok.head(shortlist).iterrows():
        gains = {n: float(row[n]) for n in names}
        steps: list[dict] = []
        if check_steps:
            full = dict(problem.start_gains)
            full.update(gains)
            steps = step_check(
                full,
                problem.airframe,
                fdm_hz=problem.episode.fdm_hz,
                inner_loop=problem.episode.inner_loop,
            )
            checked += 1
            if not all(s["ok"] for s in steps):
                continue
        return Selection(
            int(row["eval"]), gains, float(row["aggregate"]), steps, checked, float(row["effort"])
        )
    start = {n: float(problem.start_gains[n]) for n in names}
    hz, loop = problem.episode.fdm_hz, problem.episode.inner_loop
    steps = (
        step_check(problem.start_gains, problem.airframe, fdm_hz=hz, inner_loop=loop)
        if check_steps
        else []
    )
    return Selection(-1, start, math.nan, steps, checked)


@dataclass
class TuningResult:
    """What one `tune` call produced; `to_pandas()` is the history of flown episodes."""

    method: str
    channel: str
    seed: int
    budget: int
    history: object  # pandas.DataFrame
    start_gains: dict[str, float]
    best_gains: dict[str, float]
    best_eval: int
    train_aggregate: float
    start_train_aggregate: float
    steps: list[dict]
    checked: int
    wall_s: float
    episode_wall_s: float  # mean wall time of one episode
    step_check_wall_s: float = 0.0  # mean wall time of one evaluation's step tests
    info: dict = field(default_factory=dict)  # method-specific, deterministic
    effort_weight: float = 0.0  # the goal's weight on control effort (0: tracking only)
    train_effort: float = math.nan  # control effort of the best gains, training reference
    start_train_effort: float = math.nan  # of the start gains

    @property
    def steps_ok(self) -> bool:
        return all(s["ok"] for s in self.steps) if self.steps else True

    @property
    def fallback(self) -> bool:
        return self.best_eval < 0

    @property
    def train_goal(self) -> float:
        """What the selection minimised, for the best gains: aggregate tracking error plus
        `effort_weight` x effort on the training reference (the aggregate when the weight is 0)."""
        return weighted_goal(self.train_aggregate, self.train_effort, self.effort_weight)

    @property
    def start_train_goal(self) -> float:
        """The same goal for the start gains."""
        w = self.effort_weight
        return weighted_goal(self.start_train_aggregate, self.start_train_effort, w)

    @property
    def improved(self) -> bool:
        """The best gains beat the start gains on the goal, training reference."""
        return not self.fallback and self.train_goal < self.start_train_goal

    def to_pandas(self):
        return self.history.copy()

    def summary(self) -> dict:
        return {
            "method": self.method,
            "channel": self.channel,
            "seed": self.seed,
            "budget": self.budget,
            "episodes": len(self.history),
            "best_eval": self.best_eval,
            "fallback": self.fallback,
            "train_aggregate": self.train_aggregate,
            "start_train_aggregate": self.start_train_aggregate,
            "effort_weight": self.effort_weight,
            "train_effort": self.train_effort,
            "start_train_effort": self.start_train_effort,
            "steps_ok": self.steps_ok,
            "step_candidates_checked": self.checked,
            "steps": self.steps,
            "start_gains": self.start_gains,
            "best_gains": self.best_gains,
            "wall_s": self.wall_s,
            "episode_wall_s": self.episode_wall_s,
            "step_check_wall_s": self.step_check_wall_s,
            "info": _plain(self.info),
        }


def _plain(obj):
    """JSON-safe copy (numpy scalars -> Python)."""
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.generic):
        return obj.item()
    return obj
