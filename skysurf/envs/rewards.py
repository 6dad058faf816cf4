"""A glider's reward over one env step, from the paper's objective terms (F1 to F3) and the
altitude gained, weighted by :class:`skysurf.envs.config.RewardWeights`.

The reward reads the simulation's truth (true altitude, battery, the targets detected), which
a reward may; the observation never does. The terms are taken at the step's ends, so a step
of several decision ticks counts F3's climb test once over the whole step.
"""

from __future__ import annotations

from dataclasses import dataclass

from skysurf.units import G_MPS2, J_PER_WH

__all__ = ["RewardTracker"]


@dataclass
class RewardTracker:
    """One glider's reward terms since the last step."""

    weights: object
    reserve_frac: float
    lambda_penalty: float
    mass_kg: float
    alt_m: float = 0.0
    battery_used_wh: float = 0.0
    targets: int = 0
    t_s: float = 0.0

    def start(self, run, t_s: float, truth=None) -> None:
        s = truth if truth is not None else run.glider.state()
        self.alt_m, self.battery_used_wh = s.alt_m, s.battery_used_wh
        self.targets, self.t_s = len(run.targets_seen), t_s

    def terms(self, run, t_s: float, truth=None) -> dict[str, float]:
        """The unweighted terms over the step that ended at ``t_s`` (``truth``: the glider's
        FDM state then, if already read), and start the next."""
        s = truth if truth is not None else run.glider.state()
        dt_s = t_s - self.t_s
        d_alt = s.alt_m - self.alt_m
        b_wh = s.battery_used_wh - self.battery_used_wh
        flying = run.status == "ok" and s.battery_soc >= self.reserve_frac
        f3 = 0.0
        if d_alt > 0.0:
            pe_wh = self.mass_kg * G_MPS2 * s.alt_m / J_PER_WH * dt_s
            f3 = -self.lambda_penalty * b_wh if b_wh > 0.0 else pe_wh
        out = {
            "climb_m": d_alt,
            "f1_targets": float(len(run.targets_seen) - self.targets),
            "f2_h": dt_s / 3600.0 if flying else 0.0,
            "f3_wh": f3,
        }
        self.start(run, t_s, s)
        return out

    def reward(self, terms: dict[str, float]) -> float:
        w = self.weights
        return (
            w.climb_per_m * terms["climb_m"]
            + w.f1_per_target * terms["f1_targets"]
            + w.f2_per_h * terms["f2_h"]
            + w.f3_per_wh * terms["f3_wh"]
        )
