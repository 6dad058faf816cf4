"""One tuning session written to a folder: tune, judge on the held-out reference, save.

The folder gets ``gains.toml`` (the best gains, ``[autopilot.gains]``, loadable with
:func:`skysurf.tuning.gains_io.load_gains`), ``history.parquet`` (every flown episode),
``response.png`` (command against response on the held-out reference, start gains against
tuned gains) and, last, ``summary.json``. Every file is written atomically.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from skysurf.fdm.airframe import Airframe
from skysurf.tuning.results import TuningResult

__all__ = ["TuningSession", "tune_to_folder"]


@dataclass(frozen=True)
class TuningSession:
    """What a session wrote and what it found."""

    out_dir: Path
    result: TuningResult
    held_out_start: float  # aggregate tracking error of the start gains, held-out reference
    held_out_tuned: float  # the same for the tuned gains
    summary: dict  # the content of summary.json

    @property
    def gains_path(self) -> Path:
        return self.out_dir / "gains.toml"


def tune_to_folder(
    channel: str,
    method: str,
    budget: int,
    seed: int,
    airframe: Airframe,
    out_dir: Path,
    *,
    fdm_hz: int = 120,
    inner_loop: str = "pid",
    effort_weight: float = 0.0,
) -> TuningSession:
    """Tune `channel` with `method` at `fdm_hz`, under the registered `inner_loop`, with
    `effort_weight` x effort added to the goal, and write the session's folder (created if
    missing)."""
    from skysurf.atomic import write_atomic, write_json
    from skysurf.tuning.episode import EpisodeConfig
    from skysurf.tuning.gains_io import write_gains
    from skysurf.tuning.plots import plot_before_after
    from skysurf.tuning.problem import TuningProblem
    from skysurf.tuning.reference import HELD_OUT
    from skysurf.tuning.runner import tune

    out_dir.mkdir(parents=True, exist_ok=True)
    episode = EpisodeConfig(fdm_hz=fdm_hz, inner_loop=inner_loop)
    result = tune(
        channel,
        method,
        budget,
        seed,
        airframe=airframe,
        episode=episode,
        effort_weight=effort_weight,
    )
    judge = TuningProblem(channel, 1, airframe=airframe, start_gains=None, episode=episode)
    before = judge.fly(result.start_gains, HELD_OUT, record=True)
    after = judge.fly(result.best_gains, HELD_OUT, record=True)
    provenance = {
        "method": method,
        "channel": channel,
        "seed": seed,
        "budget": budget,
        "airframe": airframe.name,
        "inner_loop": inner_loop,
        "effort_weight": effort_weight,
        "train_aggregate": result.train_aggregate,
        "held_out_aggregate": after.aggregate,
        "steps_ok": result.steps_ok,
    }
    write_gains(out_dir / "gains.toml", result.best_gains, provenance)
    write_atomic(out_dir / "history.parquet", result.to_pandas())
    plot_before_after(
        HELD_OUT,
        before,
        after,
        out_dir / "response.png",
        title=f"{method}, channel {channel}, seed {seed}, held-out reference",
    )
    summary = result.summary()
    summary["held_out"] = {
        "start_aggregate": before.aggregate,
        "tuned_aggregate": after.aggregate,
        "start_scores": before.scores,
        "tuned_scores": after.scores,
    }
    write_json(out_dir / "summary.json", summary)
    return TuningSession(out_dir, result, before.aggregate, after.aggregate, summary)
