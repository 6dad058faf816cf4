"""The tuning problem: gains of one channel (or all) -> seven objectives and one constraint.

Objectives (all minimised): the normalised IAE of e_phi, e_theta, e_psi, e_z, e_Va, e_path
and the control effort, from one episode on the training reference (see `episode`). The
aggregate tracking error is the sum of the six tracking errors. The constraint is the
Flight-core-II step-response bounds (`skysurf.autopilot.steps`), flown for the channels the
tuned gains act on: `violation` is 0 when every bound is met, else the summed relative
excess (settling time over its bound, overshoot over its bound, 1 per actuator resting on a
limit, 1 for a response that never settles). The default gains sit close to several bounds
(heading-kp x0.5 or x2 alone fails the heading step; so does pitch-ki x0.5 or x2), so nearly
every random point of the box is infeasible: every method is told the violation.
Gains outside the tuned channel stay at the start gains. The problem owns the evaluation
budget: every method gets exactly `budget` evaluations; a request beyond it is answered with
`OVER_BUDGET` without flying and is not recorded (REMO and pymoo finish their last batch past
the budget; those points never count).
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from skysurf.autopilot.channels import STEP_TESTS
from skysurf.autopilot.steps import SPECS, measure_step
from skysurf.fdm.airframe import Airframe, resolve_airframe
from skysurf.tuning.episode import Episode, EpisodeConfig, fly_episode
from skysurf.tuning.reference import OBJECTIVES, TRACKED, TRAIN, Reference
from skysurf.tuning.space import SearchSpace

OVER_BUDGET = 1e3  # objective and violation of a request past the budget (never flown)


def step_check(
    gains: Mapping[str, float],
    airframe,
    channels=tuple(SPECS),
    *,
    fdm_hz: int = 120,
    inner_loop: str = "pid",
) -> list[dict]:
    """The given channels' step tests flown with `gains` (the full set) at `fdm_hz`, with
    the registered `inner_loop`."""
    return [
        measure_step(
            ch, airframe, gains=dict(gains), fdm_hz=fdm_hz, inner_loop=inner_loop
        ).to_dict()
        for ch in channels
    ]


def violation(steps: list[dict]) -> float:
    """Summed relative excess over the step-response bounds (0: all met)."""
    v = 0.0
    for s in steps:
        settle = s["settling_time_s"]
        v += max(0.0, settle / s["settle_bound_s"] - 1.0) if np.isfinite(settle) else 1.0
        over = s["overshoot_pct"]
        bound = s["overshoot_bound_pct"]
        v += max(0.0, (over - bound) / bound) if np.isfinite(over) else 1.0
        v += float(len(s["actuators_at_limit"]))
    return v


def airframe_gains(airframe: Airframe | str | None = None) -> dict[str, float]:
    """Every autopilot gain as the airframe folder sets it (what a fresh glider flies)."""
    from skysurf.autopilot.autopilot import Autopilot
    from skysurf.fdm.glider import Glider

    return Autopilot(Glider(airframe, name="gains")).gains()


def weighted_goal(aggregate, effort, weight: float):
    """The scalar tuning goal: aggregate tracking error + `weight` x control effort (the
    aggregate itself when the weight is 0). Scalars, arrays or Series alike."""
    return aggregate + weight * effort if weight else aggregate


def check_effort_weight(weight: float) -> None:
    """A weight must be finite and >= 0 (ValueError otherwise)."""
    if not (weight >= 0.0 and np.isfinite(weight)):
        raise ValueError(f"effort_weight must be finite and >= 0, not {weight}")


@dataclass
class TuningProblem:
    """One channel's (or all) gains, flown on a reference, with a hard episode budget."""

    channel: str
    budget: int
    reference: Reference = TRAIN
    airframe: Airframe | str | None = None
    start_gains: Mapping[str, float] | None = None
    episode: EpisodeConfig = field(default_factory=EpisodeConfig)
    constrained: bool = True  # fly the step tests with every evaluation
    # Weight of the control effort in the scalar goal: the best gains are those of the
    # least aggregate tracking error + effort_weight x effort (0: tracking only, the paper's
    # goal). DLnT's scalar reward uses it too; the other methods see all seven objectives.
    effort_weight: float = 0.0

    def __post_init__(self) -> None:
        check_effort_weight(self.effort_weight)
        if not isinstance(self.airframe, Airframe):
            self.airframe = resolve_airframe(self.airframe)
        if self.start_gains is None:
            self.start_gains = airframe_gains(self.airframe)
        self.start_gains = dict(self.start_gains)
        self.space = SearchSpace.for_channel(self.channel, self.start_gains)
        self.rows: list[dict] = []
        self.steps: list[list[dict]] = []  # step results per flown evaluation
        self.episode_wall_s: list[float] = []
        self.check_wall_s: list[float] = []
        self.requests = 0
        self.last_violation: np.ndarray = np.zeros(0)  # of the last evaluate_many batch

    @property
    def n_evals(self) -> int:
        return len(self.rows)

    @property
    def remaining(self) -> int:
        return self.budget - len(self.rows)

    def full_gains(self, u: np.ndarray) -> dict[str, float]:
        """Start gains with the tuned channel's gains replaced by those of `u`."""
        out = dict(self.start_gains)
        out.update(self.space.gains(u))
        return out

    def fly(self, gains: Mapping[str, float], reference: Reference, *, record=False) -> Episode:
        """Fly any gains (merged over the start gains) on any reference; not budgeted."""
        full = dict(self.start_gains)
        full.update(gains)
        return fly_episode(reference, full, self.airframe, config=self.episode, record=record)

    def evaluate(self, u: np.ndarray, phase: str = "") -> tuple[np.ndarray, float]:
        """(objectives, step-bound violation) of one unit-cube point: one evaluation."""
        self.requests += 1
        if self.remaining <= 0:
            return np.full(len(OBJECTIVES), OVER_BUDGET), OVER_BUDGET
        u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0)
        gains = self.full_gains(u)
        t0 = time.perf_counter()
        ep = fly_episode(self.reference, gains, self.airframe, config=self.episode)
        t1 = time.perf_counter()
        steps = []
        if self.constrained:
            steps = step_check(
                gains,
                self.airframe,
                STEP_TESTS[self.channel],
                fdm_hz=self.episode.fdm_hz,
                inner_loop=self.episode.inner_loop,
            )
        self.episode_wall_s.append(t1 - t0)
        self.check_wall_s.append(time.perf_counter() - t1)
        v = violation(steps) if not ep.diverged else max(violation(steps), 1.0)
        row = {"eval": len(self.rows), "phase": phase}
        row.update({f"u{i}": float(x) for i, x in enumerate(u)})
        row.update(self.space.gains(u))
        row.update(ep.scores)
        row["aggregate"] = ep.aggregate
        row["diverged"] = ep.diverged
        row["violation"] = v
        row["steps_ok"] = bool(v == 0.0) if self.constrained else None
        self.rows.append(row)
        self.steps.append(steps)
        return ep.objectives, v

    def evaluate_many(self, us: np.ndarray, phase: str = "") -> np.ndarray:
        """Objectives of a batch (rows); their violations are kept in `last_violation`."""
        out = [self.evaluate(u, phase) for u in np.atleast_2d(us)]
        self.last_violation = np.array([v for _, v in out])
        return np.vstack([f for f, _ in out])

    def history(self):
        """Every flown episode in order: unit point, gains, objectives, aggregate."""
        import pandas as pd

        cols = ["eval", "phase", *(f"u{i}" for i in range(self.space.dim)), *self.space.names]
        cols += [*OBJECTIVES, "aggregate", "diverged", "violation", "steps_ok"]
        return pd.DataFrame(self.rows, columns=cols)


def aggregate(scores: Mapping[str, float]) -> float:
    """Sum of the six normalised tracking errors."""
    return float(sum(scores[k] for k in TRACKED))
