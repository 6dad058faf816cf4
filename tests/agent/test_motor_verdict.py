"""The brain's motor verdict: a motor is judged failed only from a window in which it was
commanded on. A separation pause holds the motor off inside the engine state; the glide it
flies then is no evidence against the motor (allen.toml, flock-slowest, seed 1 judged a healthy
motor failed that way)."""

from __future__ import annotations

import numpy as np
from shapely.geometry import box

from skysurf.agent.pilot import Pilot, PilotConfig
from skysurf.guidance.polar_model import PolarModel
from skysurf.interfaces.state import SensedState
from skysurf.interfaces.states import SoarState

POLAR = PolarModel((7.0, 8.0, 10.0, 12.0), (0.48, 0.50, 0.68, 1.05), 6.8)


def state(t_s: float, alt_m: float) -> SensedState:
    return SensedState(t_s, 500.0, 500.0, alt_m, 9.0, 0.0, 9.0, -0.5, *([0.0] * 11), 0.0, 0.9)


def _pilot(paused_until_s: float) -> Pilot:
    """A pilot whose separation guard pauses the motor until `paused_until_s`."""
    p = Pilot(1, PilotConfig(), POLAR, box(0, 0, 2000, 2000), np.random.default_rng(0))
    guard = p.guard

    def plan(s, on_heading, traffic, destination_xy):
        guard.hop, guard.evasion = None, None
        guard.motor_paused = s.t_s < paused_until_s

    guard.plan = plan
    return p


def _fly(p: Pilot, t0_s: int, t1_s: int, alt_m, sink_mps: float = 0.5) -> float:
    for t in range(t0_s, t1_s):
        p.decide(state(float(t), alt_m))
        alt_m -= sink_mps
    return alt_m


def test_a_glide_while_the_motor_is_paused_is_no_evidence_against_it():
    p = _pilot(paused_until_s=61.0)
    alt = _fly(p, 1, 61, 190.0)  # below Z_min: the engine state, held off for 60 s, sinking
    assert p.state is SoarState.ENGINE and p.motor_paused
    assert not p.motor_failed  # 60 s without climb, but the motor was never asked
    alt = _fly(p, 61, 80, alt, sink_mps=-2.0)  # the pause ends and the motor climbs
    assert not p.motor_failed and p.state is SoarState.ENGINE


def test_a_motor_commanded_on_that_gives_no_climb_is_judged_failed_one_window_after():
    p = _pilot(paused_until_s=21.0)
    _fly(p, 1, 120, 190.0)  # paused for 20 s, then commanded on, and still no climb
    failed = [tr for tr in p.transitions if tr.reason.startswith("motor failed")]
    assert p.motor_failed and len(failed) == 1
    # one weak-lift window (30 s) after the motor was first commanded (t = 21 s)
    assert failed[0].t_s == 51.0
