"""The FDM's faults, inside JSBSim: the airframe's fault inputs (Systems/faults.xml, battery.xml)
gate the throttle, fade the battery and hold a control surface, in the FDM alone and in a
closed-loop mission (measured against the same mission without the fault)."""

from __future__ import annotations

import math

import pandas as pd
import pytest

from skysurf.config.loader import (
    bundled_scenarios_dir,
    dump_scenario,
    load_scenario,
    parse_scenario,
)
from skysurf.fdm.glider import Glider, InitialState
from skysurf.runfolder import RunFolder, names
from skysurf.sim.mission import Mission
from skysurf.sim.run import write_run

pytestmark = pytest.mark.xdist_group("fdm_faults")

SCEN = bundled_scenarios_dir()
FADE = 0.5


def _no_thermals(faults, minutes=4.0):
    """no_thermals.toml started at 230 m over ground at 140 m: the motor starts at Z_min
    (200 m) within a minute, and a glider without it is down within a few."""
    data = load_scenario(SCEN / "no_thermals.toml").model_dump()
    data.update(duration_h=minutes / 60.0, faults=faults)
    data["gliders"]["start_alt_m"] = 230.0
    data["region"]["ground_alt_m"] = 140.0
    return parse_scenario(data)


def _fly(sc, tmp_path):
    m = Mission(sc)
    r = m.run()
    out = write_run(m, r, tmp_path / "run", dump_scenario(sc), pd.Timestamp.now("UTC"))
    folder = RunFolder.open(out)
    for f in (names.SCENARIO, names.MANIFEST, names.SUMMARY, *names.TABLES):
        assert (out / f).is_file(), f
    for t in names.TABLES:
        folder.table(t)
    assert folder.summary == r.summary
    return m, r, folder


@pytest.fixture(scope="module")
def motor_failed(tmp_path_factory):
    faults = [{"glider": 1, "kind": "motor_failure", "at_s": 0.0}]
    return _fly(_no_thermals(faults), tmp_path_factory.mktemp("motor"))


@pytest.fixture(scope="module")
def faded(tmp_path_factory):
    """The same mission with a healthy motor and half the battery gone at 80 s (in the climb)."""
    faults = [{"glider": 1, "kind": "battery_fade", "at_s": 80.0, "value": FADE}]
    return _fly(_no_thermals(faults), tmp_path_factory.mktemp("fade"))


def _engine(r):
    tel = r.frames["telemetry"]
    return tel[tel.state == "engine"]


def test_a_failed_motor_gives_no_climb_where_a_healthy_one_climbs(motor_failed, faded):
    _, r, folder = motor_failed
    dead, healthy = _engine(r), _engine(faded[1])
    assert len(dead) >= 25 and len(healthy) > 30  # both brains asked for the motor
    assert healthy.vu_mps.iloc[10:].mean() > 2.0 and (healthy.throttle.iloc[1:] > 0.0).all()
    assert (dead.throttle == 0.0).all()  # the gate, in JSBSim: the motor gets nothing
    assert dead.alt_m.diff(10).max() < 0.0 and dead.vu_mps.mean() < -0.5  # no climb
    assert r.summary.gliders[0].battery_used_wh == 0.0
    assert folder.summary.status == "degraded"
    assert [(f.kind, f.started_s) for f in folder.summary.faults] == [("motor_failure", 1.0)]


def test_a_glider_whose_motor_gives_no_climb_judges_it_failed_and_ends_on_the_ground(
    motor_failed,
):
    m, r, folder = motor_failed
    ev = r.frames["events"]
    states = ev[ev.kind == "state"]
    failed = states[states.reason.str.startswith("motor failed")]
    assert len(failed) == 1 and failed.from_state.iloc[0] == "engine"
    on = states[states.to_state == "engine"].t_s.iloc[0]
    # judged on its climb alone, one weak-lift window (30 s) after it asked for the motor
    assert failed.t_s.iloc[0] - on == pytest.approx(30.0, abs=1.0)
    assert (states.to_state == "engine").sum() == 1  # never asked again, though below Z_min
    g = r.summary.gliders[0]
    assert g.status == "motor_failed" and m.runs[0].pilot.motor_failed
    tel = r.frames["telemetry"]
    assert tel.alt_m.iloc[-1] - 140.0 < 2.0  # its last row is at the ground
    assert g.ended_at_s < r.summary.duration_s
    (entry,) = folder.summary.faults
    assert entry.ended_s == g.ended_at_s  # the fault ends with the flight


def test_a_battery_fade_takes_its_fraction_of_the_capacity(faded):
    m, r, folder = faded
    tel = r.frames["telemetry"]
    cap = m.runs[0].glider.get("electrical/battery/capacity-wh")
    used = tel[tel.battery_used_wh > 0.05]
    ratio = (1.0 - used.battery_remaining_frac) * cap / used.battery_used_wh
    before, after = ratio[used.t_s < 80.0], ratio[used.t_s > 81.0]
    assert len(before) > 5 and len(after) > 5
    assert before.to_numpy() == pytest.approx(1.0, rel=1e-6)  # the whole pack
    assert after.to_numpy() == pytest.approx(1.0 / (1.0 - FADE), rel=1e-6)  # half of it
    assert folder.summary.status == "degraded"


def test_a_stuck_surface_holds_its_deflection_whatever_the_command():
    g = Glider(fdm_hz=120)
    g.reset(InitialState(x_m=0.0, y_m=0.0, alt_m=500.0, tas_mps=9.0, heading_rad=0.0))
    g.set("fcs/aileron-cmd-norm", 0.5)
    g.step(60)
    moving = g.get("fcs/left-aileron-pos-rad")
    assert moving > 0.1
    held = math.radians(-3.0)
    g.set("faults/aileron/stuck-rad", held)
    g.set("faults/aileron/stuck", 1.0)
    for cmd in (1.0, -1.0, 0.0):
        g.set("fcs/aileron-cmd-norm", cmd)
        g.step(60)
        assert g.get("fcs/left-aileron-pos-rad") == pytest.approx(held, abs=1e-5)
    g.set("faults/aileron/stuck", 0.0)  # released: the servo follows the command again
    g.set("fcs/aileron-cmd-norm", 0.5)
    g.step(60)
    assert g.get("fcs/left-aileron-pos-rad") == pytest.approx(moving, abs=1e-3)


def test_an_airframe_without_the_fault_inputs_is_refused_at_build(tmp_path):
    from skysurf.errors import AirframeError
    from skysurf.faults import FAULT_KINDS, Strike

    class Bare:  # an FDM that has none of the fault inputs
        def set(self, path, value):
            raise AirframeError(tmp_path / "x.xml", f"property '{path}' does not exist")

    spec = parse_scenario(
        {"name": "x", "faults": [{"glider": 1, "kind": "motor_failure", "at_s": 1.0}]}
    ).faults[0]
    with pytest.raises(AirframeError, match="faults/motor/failed"):
        FAULT_KINDS["motor_failure"].set_fdm(Bare(), Strike(0, spec, FAULT_KINDS[spec.kind]), False)


@pytest.fixture(scope="module")
def stuck(tmp_path_factory):
    """quick.toml, 2 gliders, 3 min: glider 1's ailerons stuck at +6 deg at 60 s, glider 2's
    rudder at +10 deg."""
    data = load_scenario(SCEN / "quick.toml").model_dump()
    data.update(duration_h=3.0 / 60.0, seed=1)
    data["faults"] = [
        {"glider": 1, "kind": "actuator_stuck", "surface": "aileron", "at_s": 60.0, "value": 6.0},
        {"glider": 2, "kind": "actuator_stuck", "surface": "rudder", "at_s": 60.0, "value": 10.0},
    ]
    return _fly(parse_scenario(data), tmp_path_factory.mktemp("stuck"))


def test_a_stuck_aileron_loses_roll_control_and_is_retired_degraded_control(stuck):
    m, r, folder = stuck
    g1 = r.summary.glider(1)
    assert g1.status == "degraded_control"
    assert 60.0 + 10.0 <= g1.ended_at_s <= 60.0 + 20.0  # the rule's 10 s, once the error grew
    fdm = m.runs[0].glider
    assert fdm.get("fcs/left-aileron-pos-rad") == pytest.approx(math.radians(6.0), abs=1e-4)
    tel = r.frames["telemetry"]
    t1 = tel[(tel.glider_id == 1) & (tel.t_s > 60.0)]
    assert abs(t1.roll_rad).max() > math.radians(45.0)  # rolled far past the commanded bank
    ev = r.frames["events"]
    lost = ev[ev.kind == "control_lost"]
    assert list(lost.glider_id) == [1] and "bank error" in lost.reason.iloc[0]
    assert folder.summary.status == "degraded"


def test_a_stuck_rudder_is_flown_on(stuck):
    m, r, folder = stuck
    g2 = r.summary.glider(2)
    assert g2.status == "ok" and g2.ended_at_s is None
    assert m.runs[1].glider.get("fcs/rudder-pos-rad") == pytest.approx(math.radians(10.0), abs=1e-4)
    tel = r.frames["telemetry"]
    assert tel[tel.glider_id == 2].t_s.max() == pytest.approx(r.summary.duration_s)
    ended = [f.ended_s for f in folder.summary.faults]
    assert ended == [r.summary.glider(1).ended_at_s, pytest.approx(r.summary.duration_s)]
