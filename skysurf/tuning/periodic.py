"""Periodic tuning during a mission: DLnT re-run within time horizons (paper Sec. 4.4).

The mission loop calls `PeriodicTuner.maybe_tune(t_s, autopilot)` as often as it likes
(e.g. at the decision rate). When a horizon has passed, the tuner reads the glider's actual
gains and operating point (altitude, commanded airspeed), tunes a copy of the airframe in a
separate JSBSim sandbox (the live FDM is never stepped or reset by it), and writes the new
gains into the live autopilot only if they beat the actual gains on the sandbox reference
(aggregate tracking error, plus `effort_weight` x control effort if the scenario weighs it)
and still meet the step-response bounds. Everything is seeded from the config's seed and
the horizon index, so a mission with the same seed retunes identically. Tuning blocks the
caller: about budget x 0.2 s of wall time per horizon (plus 0.6 s per step check).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from skysurf.autopilot.autopilot import Autopilot
from skysurf.seeds import stream
from skysurf.tuning.reference import TRAIN, Reference
from skysurf.tuning.space import CHANNELS


@dataclass(frozen=True)
class PeriodicTuningConfig:
    """The scenario switch and its settings."""

    enabled: bool = False
    period_s: float = 600.0  # time horizon between tunings
    first_s: float | None = None  # first tuning (default: one period after the start)
    channel: str = "all"
    method: str = "dlnt"
    budget: int = 40
    effort_weight: float = 0.0  # the goal's weight on control effort (0: tracking only)
    seed: int = 1
    check_steps: bool = True
    min_improvement: float = 0.0  # relative gain on the reference needed to retune
    alt_min_m: float = 400.0  # the sandbox flies the reference at least this high
    airspeed_min_mps: float = 9.0
    airspeed_max_mps: float = 14.0
    reference: Reference = TRAIN

    def __post_init__(self) -> None:
        from skysurf.registry import UnknownNameError
        from skysurf.tuning.methods import TUNING_METHODS
        from skysurf.tuning.problem import check_effort_weight

        if self.period_s <= 0:
            raise ValueError("period_s must be positive")
        if self.budget < 1:
            raise ValueError("budget must be at least 1")
        check_effort_weight(self.effort_weight)
        if self.channel not in CHANNELS:
            raise ValueError(f"unknown channel {self.channel!r}")
        try:
            TUNING_METHODS.canonical(self.method)
        except UnknownNameError as exc:
            raise ValueError(str(exc)) from None
        if self.seed is None:
            raise ValueError("a seed is required (None is not a seed)")


@dataclass(frozen=True)
class TuningEvent:
    """One horizon's outcome (for the run's events)."""

    t_s: float
    horizon: int
    accepted: bool
    before: float  # the goal (aggregate tracking error + effort_weight x effort) of the
    after: float  # actual gains and of the tuned gains on the sandbox reference
    gains: dict = field(default_factory=dict)
    reason: str = ""


class PeriodicTuner:
    """Calls the tuner once per horizon and retunes the live autopilot when it pays."""

    def __init__(self, config: PeriodicTuningConfig, name: str = "glider"):
        self.config = config
        self.name = name
        self.next_s = config.period_s if config.first_s is None else config.first_s
        self.horizon = 0
        self.events: list[TuningEvent] = []

    def due(self, t_s: float) -> bool:
        return self.config.enabled and t_s + 1e-9 >= self.next_s

    def maybe_tune(self, t_s: float, autopilot: Autopilot) -> dict[str, float] | None:
        """Tune if a horizon has passed; the new gains (already applied) or None."""
        if not self.due(t_s):
            return None
        from skysurf.tuning.episode import EpisodeConfig
        from skysurf.tuning.runner import tune

        cfg = self.config
        k = self.horizon
        self.horizon += 1
        self.next_s += cfg.period_s
        glider = autopilot.glider
        state = glider.state()
        airspeed = glider.get("ap/airspeed-setpoint-mps")
        ref = cfg.reference.at(
            alt_m=max(state.alt_m, cfg.alt_min_m),
            airspeed_mps=min(max(airspeed, cfg.airspeed_min_mps), cfg.airspeed_max_mps),
        )
        seed = int(stream(cfg.seed, f"tuning/periodic/{self.name}/{k}").integers(0, 2**31 - 1))
        result = tune(
            cfg.channel,
            cfg.method,
            cfg.budget,
            seed,
            airframe=glider.airframe,
            start_gains=autopilot.gains(),
            reference=ref,
            episode=EpisodeConfig(fdm_hz=glider.fdm_hz, inner_loop=autopilot.inner_loop.name),
            check_steps=cfg.check_steps,
            effort_weight=cfg.effort_weight,
        )
        before, after = result.start_train_goal, result.train_goal
        accept = (
            result.improved and result.steps_ok and after < before * (1.0 - cfg.min_improvement)
        )
        reason = "improved" if accept else ("no better gains" if result.steps_ok else "steps")
        self.events.append(
            TuningEvent(t_s, k, accept, before, after, dict(result.best_gains), reason)
        )
        if not accept:
            return None
        autopilot.set_gains(result.best_gains)
        return dict(result.best_gains)
