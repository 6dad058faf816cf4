"""The bundled atmospheres flown: ArduPilot SITL's thermal climbed to Z_max with no motor,
and every strategy flying the Allen, sources and wind scenarios to the end (short runs; the
full-length check is `skysurf run scenarios/<name>.toml --strategy S`)."""

from __future__ import annotations

import pytest

from skysurf.config.loader import bundled_scenarios_dir, load_scenario, scenario_with
from skysurf.cooperation.strategies import campaign_strategies
from skysurf.sim.mission import Mission

SCEN = bundled_scenarios_dir()


def test_ardupilot_sitl_thermal_is_detected_centred_and_climbed_to_z_max_without_motor():
    sc = scenario_with(load_scenario(SCEN / "ardupilot_sitl.toml"), duration_h=0.15)
    r = Mission(sc).run()
    ev = r.frames["events"]
    states = ev[ev.kind == "state"]
    exploit = states[states.to_state == "exploit"]
    assert len(exploit) >= 1
    left = states[(states.from_state == "exploit") & (states.t_s > exploit.t_s.iloc[0])]
    assert "Z_max" in left.reason.iloc[0]
    tel = r.frames["telemetry"]
    climb = tel[(tel.t_s >= exploit.t_s.iloc[0]) & (tel.t_s <= left.t_s.iloc[0])]
    assert climb.alt_m.max() >= sc.soaring.z_max_m - 5.0
    assert (tel[tel.t_s <= left.t_s.iloc[0]].throttle == 0.0).all()
    assert r.summary.gliders[0].engine_s == 0.0


@pytest.mark.parametrize(
    ("name", "strategy"),
    [(n, s) for n in ("allen", "sources") for s in campaign_strategies()]
    + [("wind", "proposed-rho1")],
)
def test_every_strategy_flies_the_atmospheres_to_the_end(name, strategy):
    sc = scenario_with(
        load_scenario(SCEN / f"{name}.toml"), duration_h=0.03, gliders=2, strategy=strategy
    )
    r = Mission(sc).run()
    assert r.summary.status == "ok"
    assert [g.status for g in r.summary.gliders] == ["ok", "ok"]
