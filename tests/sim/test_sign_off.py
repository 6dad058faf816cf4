"""A glider whose own brain ends its flight signs off, and the manager re-divides at once when
its leader hears it; a sign-off nobody hears leaves the manager to the silence rule.

One mission (quick.toml, 3 gliders of proposed-rho1, 3 simulated minutes, a 30 s timeout):
gliders 1 and 3 have their ailerons stuck at 60 s, so the on-board roll check retires both
(``degraded_control``) some 10 to 20 s later; glider 3's radio is silent from 50 s on, so its
sign-off reaches no one.
"""

from __future__ import annotations

import pytest

from skysurf.config.loader import bundled_scenarios_dir, load_scenario, parse_scenario
from skysurf.sim.mission import Mission

TIMEOUT_S = 30.0


@pytest.fixture(scope="module")
def flown():
    data = load_scenario(bundled_scenarios_dir() / "quick.toml").model_dump()
    data.update(duration_h=3.0 / 60.0, seed=1, strategy="proposed-rho1")
    data["gliders"]["count"] = 3
    data["soaring"]["manager_silence_s"] = TIMEOUT_S
    stuck = {"kind": "actuator_stuck", "surface": "aileron", "at_s": 60.0, "value": 6.0}
    data["faults"] = [
        {"glider": 1, **stuck},
        {"glider": 3, **stuck},
        {"glider": 3, "kind": "radio_silent", "at_s": 50.0},
    ]
    m = Mission(parse_scenario(data))
    return m, m.run()


def _assignments(r, words):
    ev = r.frames["events"]
    return ev[(ev.kind == "assignment") & ev.reason.str.contains(words, regex=False)]


def test_a_heard_sign_off_re_divides_at_the_tick_of_the_retirement(flown):
    m, r = flown
    g1 = r.summary.glider(1)
    assert g1.status == "degraded_control"
    signed = _assignments(r, "glider 1 signed off")
    assert set(signed.t_s) == {g1.ended_at_s} and len(signed) > 0
    assert _assignments(r, "glider 1 lost").empty  # the manager never waited for its silence
    assert 1 not in m.manager.assignments


def test_an_unheard_sign_off_leaves_the_loss_to_the_silence_rule(flown):
    m, r = flown
    g3 = r.summary.glider(3)
    assert g3.status == "degraded_control"
    assert _assignments(r, "glider 3 signed off").empty
    lost = _assignments(r, "glider 3 lost")
    # silent from 50 s: last heard at 49 s, lost at the first tick past the timeout
    assert set(lost.t_s) == {49.0 + TIMEOUT_S + 1.0}
    assert set(m.manager.assignments) == {2}
