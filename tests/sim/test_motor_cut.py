"""The airspeed after a motor cut stays clear of the stall (issue 19, item 7).

The powered climb flies airspeed on pitch at about 23 deg; the glide after the cut needs about
1 deg. The airspeed loop's integrator used to carry the climb's pitch into the glide, and the
glider bled its speed to 6.4 m/s (stall 6.81 m/s) for about 2 s after every cut. The
integrator now restarts when the throttle mode changes (ap_airspeed.xml).
"""

from __future__ import annotations

import pytest

from skysurf.autopilot.polar_cache import cached_polar
from skysurf.config.loader import bundled_scenarios_dir, load_scenario, parse_scenario
from skysurf.fdm.airframe import resolve_airframe
from skysurf.sim.mission import Mission

STRAIGHT_RAD = 0.1
"""|roll| below which the glider counts as in straight flight (a turn's bank raises the stall)."""
AFTER_CUT_S = 30.0
MARGIN = 1.1


@pytest.fixture(scope="module")
def mission():
    data = load_scenario(bundled_scenarios_dir() / "no_thermals.toml").model_dump()
    data["rates"]["telemetry_hz"] = data["rates"]["guidance_hz"]  # 10 Hz: the dip lasts ~2 s
    sc = parse_scenario(data)
    return sc, Mission(sc).run()


def test_airspeed_stays_above_1_1_stall_after_every_motor_cut(mission):
    sc, r = mission
    # the stall of `skysurf polar` (the same flight, from the polar cache)
    stall_mps = cached_polar(resolve_airframe(None), fdm_hz=sc.rates.fdm_hz)[0].stall_mps
    ev, tel = r.frames["events"], r.frames["telemetry"]
    cuts = ev[ev.kind == "motor_off"]
    assert len(cuts) >= 3
    for cut in cuts.itertuples():
        after = tel[
            (tel.glider_id == cut.glider_id)
            & (tel.t_s > cut.t_s)
            & (tel.t_s <= cut.t_s + AFTER_CUT_S)
            & (tel.roll_rad.abs() < STRAIGHT_RAD)
        ]
        assert len(after) > 0.5 * AFTER_CUT_S * sc.rates.telemetry_hz  # mostly straight
        v_min = after.tas_mps.min()
        assert v_min > MARGIN * stall_mps, (cut.t_s, v_min, stall_mps)
