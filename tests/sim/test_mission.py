"""Missions flown end to end in JSBSim: soaring, the motor, determinism, faults, the run folder."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest

from skysurf.config.loader import (
    bundled_scenarios_dir,
    load_scenario,
    parse_scenario,
    scenario_with,
)
from skysurf.cooperation.patterns import LEVEL1_CYCLE
from skysurf.fdm.glider import Glider
from skysurf.sim.mission import Mission, independent_pattern

SCEN = bundled_scenarios_dir()


def fly(scenario, path=None):
    m = Mission(scenario, path)
    return m, m.run()


def test_one_strong_thermal_is_met_evaluated_exploited_and_climbed_to_z_max():
    sc = load_scenario(SCEN / "one_thermal.toml")
    _, r = fly(sc)
    ev = r.frames["events"]
    states = ev[ev.kind == "state"][["t_s", "from_state", "to_state", "reason"]]
    seq = list(zip(states.from_state, states.to_state, strict=True))
    assert seq[:3] == [
        ("follow_coverage", "first_turn"),
        ("first_turn", "exploit"),
        ("exploit", "follow_coverage"),
    ]
    reasons = list(states.reason)
    assert "lift met" in reasons[0]
    assert "w_c" in reasons[1]
    assert "Z_max" in reasons[2]
    assert all(reasons)  # every transition carries a reason
    t_exit = states.t_s.iloc[2]
    tel = r.frames["telemetry"]
    before_exit = tel[tel.t_s <= t_exit]
    assert before_exit.alt_m.max() >= sc.soaring.z_max_m - 5.0
    assert (before_exit.throttle == 0.0).all()  # no motor on the way up
    assert not (ev.kind == "motor_on").any()
    entered = ev[ev.kind == "thermal_entered"].thermal_id.tolist()
    exited = ev[ev.kind == "thermal_exited"].thermal_id.tolist()
    assert entered[0] >= 0 and exited[: len(entered)] == entered[: len(exited)]
    g = r.summary.gliders[0]
    assert g.updrafts_detected == 1 and g.updrafts_exploited == 1
    assert g.thermal_climb_s > 200.0 and g.engine_s == 0.0


def test_no_thermals_cycles_the_motor_between_z_min_and_z(monkeypatch):
    """The motor runs from Z_min to Z and the battery equals the motor's electrical energy."""
    energy_j: dict[str, float] = {}
    step = Glider.step

    def metered(self, n=1):
        volts = self.get("electrical/battery/volts")
        for _ in range(n):
            step(self, 1)
            s_thr = self.get("fcs/throttle-applied-norm")
            amps = abs(self.get("propulsion/engine[0]/current-amperes"))
            energy_j[self.name] = energy_j.get(self.name, 0.0) + volts * s_thr * amps * self.dt_s

    monkeypatch.setattr(Glider, "step", metered)
    sc = load_scenario(SCEN / "no_thermals.toml")
    _, r = fly(sc)
    ev = r.frames["events"]
    on, off = ev[ev.kind == "motor_on"], ev[ev.kind == "motor_off"]
    assert len(on) >= 2 and len(off) >= 2
    tel = r.frames["telemetry"]
    for t_on in on.t_s:
        alt = tel.loc[tel.t_s == t_on, "alt_m"].iloc[0]
        assert alt <= sc.soaring.z_min_m + 2.0
    for t_off in off.t_s:
        alt = tel.loc[tel.t_s == t_off, "alt_m"].iloc[0]
        assert alt >= sc.soaring.z_m - 2.0
    assert (tel[tel.throttle > 0].netto_mps == 0.0).all()  # the motor's energy is no lift
    # ... nor is the powered climb the vario's filter remembers after the motor stops:
    # still air, so no lift is ever met and no evaluation orbit is flown
    states = ev[ev.kind == "state"]
    assert not states.reason.str.startswith("lift met").any(), states.reason.tolist()
    assert not (tel.state == "first_turn").any()
    flying = tel[tel.t_s > on.t_s.iloc[0]]
    assert flying.alt_m.min() > sc.soaring.z_min_m - 25.0  # the floor holds
    used_wh = r.summary.gliders[0].battery_used_wh
    assert used_wh > 1.0
    assert used_wh == pytest.approx(energy_j["glider-1"] / 3600.0, rel=0.01)


def _quick(**kw):
    return scenario_with(load_scenario(SCEN / "quick.toml"), duration_h=0.1, **kw)


def test_same_seed_same_run_bit_for_bit():
    _, a = fly(_quick(seed=5))
    _, b = fly(_quick(seed=5))
    assert [g.status for g in a.summary.gliders] == ["ok", "ok"], a.summary.gliders
    for name in ("telemetry", "events", "detections", "maps"):
        pd.testing.assert_frame_equal(a.frames[name], b.frames[name])
    sa = {k: v for k, v in a.summary.to_dict().items() if k != "wall_s"}
    sb = {k: v for k, v in b.summary.to_dict().items() if k != "wall_s"}
    assert sa == sb


def test_different_seed_changes_world_and_adding_a_glider_does_not():
    m1, _ = Mission(_quick(seed=5)), None
    m2 = Mission(_quick(seed=6))
    m3 = Mission(_quick(seed=5, gliders=3))
    assert m1.thermals != m2.thermals and m1.targets != m2.targets
    assert m1.thermals == m3.thermals and m1.targets == m3.targets


def test_a_diverging_glider_is_retired_and_the_run_finishes(monkeypatch, tmp_path):
    """Force glider 2's FDM out of the envelope with an absurd air-mass wind after 30 s."""
    sc = _quick(seed=2)
    m = Mission(sc)
    victim = m.runs[1].glider
    set_wind = victim.set_wind_enu

    def absurd(east, north, up):
        set_wind(east, north, up + (1e5 if victim.time_s > 30.0 else 0.0))

    monkeypatch.setattr(victim, "set_wind_enu", absurd)
    r = m.run()
    g = {x.id: x for x in r.summary.gliders}
    assert g[2].status == "diverged" and g[2].ended_at_s > 30.0
    assert g[1].status == "ok"
    assert r.summary.status == "degraded"
    ev = r.frames["events"]
    assert ((ev.kind == "fault") & (ev.glider_id == 2)).any()
    tel = r.frames["telemetry"]
    assert tel[tel.glider_id == 1].t_s.max() == pytest.approx(sc.duration_s)
    from skysurf.config.loader import dump_scenario
    from skysurf.sim.run import write_run

    out = write_run(m, r, tmp_path / "run", dump_scenario(sc), pd.Timestamp.now("UTC"))
    for f in (
        "scenario.toml",
        "manifest.json",
        "telemetry.parquet",
        "events.parquet",
        "world.parquet",
        "maps.parquet",
        "summary.json",
    ):
        assert (out / f).is_file()
    assert json.loads((out / "summary.json").read_text())["status"] == "degraded"


def test_run_folder_contract(tmp_path):
    from skysurf.cli import main

    out = tmp_path / "run"
    assert (
        main(
            ["run", str(SCEN / "quick.toml"), "--duration-h", "0.05", "--out", str(out), "--quiet"]
        )
        == 0
    )
    s = json.loads((out / "summary.json").read_text())
    for key in (
        "status",
        "scenario",
        "strategy",
        "seed",
        "n_gliders",
        "duration_s",
        "fdm_hz",
        "fdm_steps",
        "wall_s",
        "updrafts_spawned",
        "targets_spawned",
        "F1",
        "F2",
        "F3",
        "targets_detected_unique",
        "updrafts_detected",
        "updrafts_exploited",
        "gliders",
    ):
        assert key in s
    assert s["fdm_steps"] == s["n_gliders"] * round(s["duration_s"] * s["fdm_hz"])
    for key in (
        "id",
        "status",
        "airborne_s",
        "thermal_climb_s",
        "engine_s",
        "battery_used_wh",
        "battery_remaining_frac",
        "updrafts_detected",
        "updrafts_exploited",
        "targets_detected_unique",
    ):
        assert key in s["gliders"][0]
    world = pd.read_parquet(out / "world.parquet")
    assert set(world.kind) <= {"thermal", "target"} and len(world) >= s["updrafts_spawned"]
    tel = pd.read_parquet(out / "telemetry.parquet")
    for _, one in tel.groupby("glider_id"):
        assert math.isclose(one.t_s.diff().dropna().min(), 1.0)
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["seed"] == s["seed"] and manifest["aircraft_sha256"]
    resolved = load_scenario(out / "scenario.toml")
    assert resolved.duration_h == pytest.approx(0.05)


def test_zero_knowledge_keeps_no_lift_map():
    """Closed loop on one strong thermal: the zero-knowledge glider meets it and climbs in
    it, yet maps nothing (no snapshot holds a feature); a non-cooperative one maps it."""
    data = load_scenario(SCEN / "one_thermal.toml").model_dump()
    data["duration_h"] = 0.1
    maps = {}
    for strategy in ("zero-knowledge", "non-cooperative"):
        data["strategy"] = strategy
        m, r = fly(parse_scenario(data, "one-thermal"))
        assert r.summary.updrafts_exploited == 1, strategy
        maps[strategy] = r.frames["maps"]
        if strategy == "zero-knowledge":
            assert not [f for gr in m.runs for f in gr.pilot.lift_map.features]
    assert maps["zero-knowledge"].empty
    assert (maps["non-cooperative"].strength_mps > 1.0).any()


def test_a_climb_longer_than_the_map_horizon_does_not_lose_its_thermal():
    """Eq. decay ages a feature from its first sighting: with c_max shorter than the climb,
    the feature decays mid-exploit; leaving the climb must map the thermal afresh."""
    from skysurf.config.loader import parse_scenario

    data = load_scenario(SCEN / "one_thermal.toml").model_dump()
    data["soaring"]["c_max_s"] = 60.0
    sc = parse_scenario(data, "short-horizon")
    m, r = fly(sc)
    assert m.runs[0].pilot.lift_map.c_max_s == 60.0  # the scenario's horizon is used
    ev = r.frames["events"]
    left = ev[(ev.kind == "state") & (ev.from_state == "exploit")]
    assert len(left) >= 1 and r.summary.status == "ok"
    maps = r.frames["maps"]
    after = maps[(maps.t_s > left.t_s.iloc[0]) & (maps.t_s <= left.t_s.iloc[0] + 60.0)]
    assert (after.strength_mps > 1.0).any()  # the thermal was mapped afresh on leaving


def _pair_distance_m(tel: pd.DataFrame) -> pd.Series:
    """3-D distance between gliders 1 and 2 at each telemetry row (1 Hz, the decision tick)."""
    xyz = tel.pivot_table(index="t_s", columns="glider_id", values=["x_m", "y_m", "alt_m"])
    return np.sqrt(sum((xyz[k][1] - xyz[k][2]) ** 2 for k in ("x_m", "y_m", "alt_m")))


def test_semi_cooperative_shares_lift_within_radio_range():
    """Two gliders near one strong thermal, a radio range (1.7 km) they are out of about a
    third of the time: the one that finds the lift tells the other, and the monitors measure
    what the telemetry shows (the share of ticks in range; the closest approach)."""
    from skysurf.config.loader import parse_scenario

    data = load_scenario(SCEN / "one_thermal.toml").model_dump()
    data["gliders"]["count"] = 2
    data["gliders"]["start"] = [
        {"x_m": 1000.0, "y_m": 400.0, "heading_deg": 108.0},
        {"x_m": 400.0, "y_m": 1600.0, "heading_deg": 0.0},
    ]
    data["strategy"] = "semi-cooperative"
    data["duration_h"] = 0.1
    data["soaring"]["radio_range_m"] = 1700.0
    m = Mission(parse_scenario(data, "two-gliders"))
    r = m.run()
    c = r.summary.constraints
    assert c.lift_messages_delivered >= 1
    tel = r.frames["telemetry"]
    d = _pair_distance_m(tel)
    in_range = float((d <= 1700.0).mean())
    assert 0.2 < in_range < 0.9  # the set-up really goes in and out of range
    assert c.network_connected_frac == pytest.approx(in_range, abs=0.01)
    # measured at the guidance rate (10 Hz) from the start, so at most as far as the closest
    # 1-Hz row, and no closer than two gliders can come in the second before a row
    closing_m = tel.tas_mps.max() * 2 * 1.0
    assert d.min() - closing_m <= c.min_separation_m <= d.min() + 1.0
    shared = [f for f in m.runs[1].pilot.lift_map.features if f.source == "1"]
    assert shared, "glider 2 should hold glider 1's lift report"
    # a non-cooperative fleet in the same set-up keeps its maps to itself
    data["strategy"] = "non-cooperative"
    m2 = Mission(parse_scenario(data, "two-gliders"))
    r2 = m2.run()
    assert r2.summary.constraints.lift_messages_delivered == 0
    assert not [f for f in m2.runs[1].pilot.lift_map.features if f.source != "self"]


def test_the_oracle_flies_to_a_thermal_it_was_told_about():
    """A thermal 1 km off the glider's track, the glider below Z: the oracle (handed the
    truth by the sim) goes there and climbs; a non-cooperative glider never learns of it."""
    from skysurf.config.loader import parse_scenario

    data = load_scenario(SCEN / "one_thermal.toml").model_dump()
    data["gliders"]["start"] = [{"x_m": 1000.0, "y_m": 300.0, "alt_m": 380.0, "heading_deg": 90.0}]
    data["thermals"]["fixed"][0].update({"x_m": 1000.0, "y_m": 1300.0})
    data["duration_h"] = 0.15
    results = {}
    for strategy in ("oracle", "non-cooperative"):
        data["strategy"] = strategy
        _, r = fly(parse_scenario(data, "off-track"))
        results[strategy] = r
    oracle, blind = results["oracle"], results["non-cooperative"]
    assert oracle.summary.reads_truth is True and blind.summary.reads_truth is False
    ev = oracle.frames["events"]
    assert ((ev.kind == "state") & (ev.to_state == "go_to_mapped_lift")).any()
    assert oracle.summary.updrafts_exploited == 1
    assert blind.summary.updrafts_exploited == 0
    assert oracle.frames["telemetry"].alt_m.max() > blind.frames["telemetry"].alt_m.max() + 100


def test_only_the_oracle_may_be_handed_the_truth():
    m = Mission(_quick(seed=1))
    with pytest.raises(RuntimeError):
        m.runs[0].pilot.set_truth(())


def test_mission_sharing_delivers_detections_within_radio_range():
    """With mission sharing on (the proposed strategies will set it), a glider's map holds
    the targets its peers detected."""
    from dataclasses import replace

    from skysurf.cooperation.strategies import MISSION_KINDS, STRATEGIES, register_strategy

    sharing = replace(
        STRATEGIES["non-cooperative"], name="test-shares-mission", shares=MISSION_KINDS
    )
    register_strategy(sharing)
    try:
        quick = load_scenario(SCEN / "quick.toml")
        m = Mission(scenario_with(quick, duration_h=0.25, seed=3, strategy=sharing.name))
        r = m.run()
    finally:
        STRATEGIES.unregister(sharing.name)
    det = r.frames["detections"]
    own = {g: set(det[det.glider_id == g].target_id) for g in (1, 2)}
    known = {g: set(m.runs[g - 1].pilot.mission_map.detected_ids) for g in (1, 2)}
    only = {1: own[1] - own[2], 2: own[2] - own[1]}
    assert only[1] or only[2], "the scenario should give one glider targets the other missed"
    assert only[1] <= known[2] and only[2] <= known[1]


def _proposed(strategy: str, gliders: int = 3, hours: float = 0.1, seed: int = 1):
    return scenario_with(
        load_scenario(SCEN / "quick.toml"),
        strategy=strategy,
        gliders=gliders,
        duration_h=hours,
        seed=seed,
    )


def test_proposed_rho1_gives_each_glider_its_own_sub_area_and_pattern():
    m = Mission(_proposed("proposed-rho1"))
    a = m.manager.assignments
    assert sorted(x.area_index for x in a.values()) == [0, 1, 2]
    areas = m.manager.areas
    total = sum(p.area for p in areas)
    assert total == pytest.approx(m.region.area, rel=1e-9)
    assert max(p.area for p in areas) / min(p.area for p in areas) < 1.1
    for gr in m.runs:
        assert gr.pilot.area.equals(areas[a[gr.index + 1].area_index])
    r = m.run()
    ev = r.frames["events"]
    assert (ev.kind == "assignment").sum() >= 3 and (ev.kind == "leader").any()


def test_sub_area_sweeps_run_along_their_strips():
    """Closed loop, proposed-rho1, 2 gliders on quick.toml's 2 km square: each sweeps a
    2 km x 1 km strip. With the default sweep edge (min_width) the lanes run along the strip
    (most of the sweeping heads along its long side); with the paper's literal rule they run
    across it (1 km lanes, the long side only on the hops between them)."""
    from skysurf.config.loader import parse_scenario

    def along_fraction(rule: str) -> float:
        data = _proposed("proposed-rho1", gliders=2, hours=0.1).model_dump()
        data["gliders"]["sweep_edge"] = rule
        m = Mission(parse_scenario(data, "test"))
        tel = m.run().frames["telemetry"]
        fractions = []
        for gr in m.runs:
            area = gr.pilot.area
            minx, miny, maxx, maxy = area.bounds
            long_is_x = (maxx - minx) > (maxy - miny)
            long_m, short_m = max(maxx - minx, maxy - miny), min(maxx - minx, maxy - miny)
            assert long_m == pytest.approx(2.0 * short_m)
            own = tel[(tel.glider_id == gr.index + 1) & (tel.state == "follow_coverage")]
            axis = math.pi / 2 if long_is_x else 0.0  # true heading of the long side
            off = np.abs(np.angle(np.exp(2j * (own.heading_rad.to_numpy() - axis)))) / 2
            fractions.append(float(np.mean(off < math.radians(20.0))))
        return min(fractions) if rule == "min_width" else max(fractions)

    # measured 0.96 and 0.65 (the northern glider first crosses 1 km to its strip); 0.11, 0.10
    assert along_fraction("min_width") > 0.5
    assert along_fraction("paper") < 0.25


def test_proposed_rho0_shares_the_roi_with_distinct_patterns():
    m = Mission(_proposed("proposed-rho0"))
    patterns = [x.pattern for x in m.manager.assignments.values()]
    assert len(set(patterns)) == len(patterns)
    assert all(gr.pilot.area.equals(m.region) for gr in m.runs)


def test_losing_the_leader_reassigns_its_area_and_elects_a_new_one(monkeypatch):
    from skysurf.config.loader import parse_scenario

    data = _proposed("proposed-rho1", hours=0.05, seed=2).model_dump()
    data["soaring"]["manager_silence_s"] = 30.0  # short enough for a 3-min mission
    m = Mission(parse_scenario(data))
    victim = m.runs[0].glider  # glider 1: the lowest id, so the first leader
    set_wind = victim.set_wind_enu

    def absurd(east, north, up):
        set_wind(east, north, up + (1e5 if victim.time_s > 60.0 else 0.0))

    monkeypatch.setattr(victim, "set_wind_enu", absurd)
    r = m.run()
    ev = r.frames["events"]
    leaders = ev[ev.kind == "leader"]
    assert leaders.glider_id.iloc[0] == 1 and leaders.glider_id.iloc[-1] != 1
    assert r.summary.gliders[0].status == "diverged"
    assert 1 not in m.manager.assignments
    left = m.manager.areas
    assert len(left) == 2 and sum(p.area for p in left) == pytest.approx(m.region.area)
    lost = ev[(ev.kind == "assignment") & ev.reason.str.contains("glider 1 lost")]
    assert len(lost) >= 1
    tel = r.frames["telemetry"]
    assert tel[tel.glider_id == 2].t_s.max() == pytest.approx(r.summary.duration_s)


def test_a_scenario_fault_loses_the_leader_and_the_mission_goes_on():
    """`[[faults]]` in the scenario: glider 1 (the first leader) is lost at 90 s."""
    base = _proposed("proposed-rho1", hours=0.05, seed=3)
    data = base.model_dump()
    data["faults"] = [{"glider": 1, "at_s": 90.0, "reason": "radio failure"}]
    data["soaring"]["manager_silence_s"] = 30.0  # short enough for a 3-min mission
    from skysurf.config.loader import parse_scenario

    m = Mission(parse_scenario(data))
    r = m.run()
    g = {x.id: x for x in r.summary.gliders}
    assert g[1].status == "lost" and g[1].ended_at_s == pytest.approx(90.0)
    assert r.summary.status == "degraded"
    ev = r.frames["events"]
    assert ((ev.kind == "fault") & (ev.glider_id == 1) & ev.reason.str.contains("radio")).any()
    end = ev[(ev.kind == "fault_end") & (ev.glider_id == 1)]
    assert end.t_s.tolist() == [pytest.approx(90.0)] and "retired" in end.reason.iloc[0]
    (entry,) = r.summary.faults
    assert (entry.glider, entry.kind, entry.started_s) == (1, "lost", pytest.approx(90.0))
    leaders = ev[ev.kind == "leader"]
    assert leaders.glider_id.iloc[0] == 1 and leaders.glider_id.iloc[-1] != 1
    assert 1 not in m.manager.assignments
    # the manager learns of the loss from silence: glider 1 was last heard at 89 s (as the
    # leader), its area re-divided at the first tick past the 30 s timeout
    asg = ev[(ev.kind == "assignment") & ev.reason.str.contains("glider 1 lost")]
    assert set(asg.t_s) == {120.0} and 2 in set(asg.glider_id)
    assert "silent 31 s" in asg.reason.iloc[0]
    assert sum(p.area for p in m.manager.areas) == pytest.approx(m.region.area)
    assert len(m.manager.areas) == 2
    tel = r.frames["telemetry"]
    assert tel[tel.glider_id == 1].t_s.max() <= 90.0
    assert tel[tel.glider_id == 2].t_s.max() == pytest.approx(r.summary.duration_s)


def test_periodic_tuning_retunes_a_glider_mid_mission():
    """[tuning] on: at the 60 s horizon the tuner flies candidates in its sandbox FDM and
    retunes the live roll loop (started sluggish), logged as a gains_tuned event."""
    from skysurf.config.loader import parse_scenario

    data = _quick(seed=4, gliders=1).model_dump()
    data["duration_h"] = 100.0 / 3600.0
    data["tuning"] = {"enabled": True, "period_s": 60.0, "channel": "roll", "budget": 6}
    m = Mission(parse_scenario(data))
    ap = m.runs[0].autopilot
    ap.set_gains({"ap/roll-kp": 3.0})
    r = m.run()
    ev = r.frames["events"]
    tuned = ev[ev.kind.isin(["gains_tuned", "gains_kept"])]
    assert list(tuned.t_s) == [60.0]
    assert tuned.kind.iloc[0] == "gains_tuned"
    assert ap.gains("roll")["ap/roll-kp"] != pytest.approx(3.0)
    assert r.summary.gliders[0].status == "ok"
    tel = r.frames["telemetry"]
    assert tel.t_s.max() == pytest.approx(100.0)


def _unmanaged(mode: str, seed: int, gliders: int = 3, hours: float = 0.2):
    sc = _proposed("non-cooperative", gliders=gliders, hours=hours, seed=seed)
    data = sc.model_dump()
    data["gliders"]["unmanaged_patterns"] = mode
    return parse_scenario(data, "test")


def test_unmanaged_gliders_draw_their_own_first_patterns():
    """Without the manager each glider draws a level-1 pattern from its own stream: about one
    pair in ten shares a pattern (independent draws), the whole repertoire is used, and a
    glider's draw does not depend on the fleet it flies in."""
    names = [f"glider-{k}" for k in range(1, 7)]
    draws = [[independent_pattern(seed, n) for n in names] for seed in range(1, 201)]
    same = [a == b for d in draws for i, a in enumerate(d) for b in d[i + 1 :]]
    assert 0.05 < sum(same) / len(same) < 0.16
    assert {p for d in draws for p in d} == set(LEVEL1_CYCLE)
    m = Mission(_unmanaged("independent", seed=3))
    assert [gr.pilot.pattern for gr in m.runs] == [independent_pattern(3, n) for n in names[:3]]
    assert [gr.pilot.pattern for gr in Mission(_unmanaged("edge_sweep", seed=3)).runs] == [None] * 3


def test_unmanaged_gliders_do_not_fly_the_same_lanes_in_step():
    """Closed loop, non-cooperative, 3 gliders, 12 min: with their own patterns the gliders are
    spread over the RoI about as far apart as independent random points would be (mean
    distance 0.52 x the side of a square); the edge-sweep stress set-up bunches them."""

    def mean_pair_distance_m(mode: str) -> float:
        tel = Mission(_unmanaged(mode, seed=1)).run().frames["telemetry"]
        xy = tel.pivot_table(index="t_s", columns="glider_id", values=["x_m", "y_m"])
        ids = list(xy["x_m"].columns)
        d = [
            np.hypot(xy["x_m"][a] - xy["x_m"][b], xy["y_m"][a] - xy["y_m"][b]).mean()
            for i, a in enumerate(ids)
            for b in ids[i + 1 :]
        ]
        return float(np.mean(d))

    random_points_m = 0.5214 * 2000.0  # quick.toml: a 2 km square
    own = mean_pair_distance_m("independent")
    same = mean_pair_distance_m("edge_sweep")
    assert own > 0.85 * random_points_m, own
    # measured 0.68 before ba46f4e and 0.80 after: a glider that gives way now keeps clear of
    # the one ahead of it over the whole avoidance horizon, which spreads a bunch flying the
    # same lanes; still bunched, well below independent patterns
    assert same < 0.85 * own, (same, own)


def test_a_powered_climb_flies_on_along_the_route_instead_of_orbiting_a_waypoint():
    """The route advanced only while gliding: a climb begun near a waypoint circled it until Z
    (3-4 turns per climb in no_thermals.toml, and two climbing gliders pinned at one lane end
    on the RoI's edge in the no_fly sweep). Every climb now turns less than once."""
    _, r = fly(load_scenario(SCEN / "no_thermals.toml"))
    tel = r.frames["telemetry"]
    engine = (tel.state == "engine").to_numpy()
    heading = np.unwrap(tel.heading_rad.to_numpy())
    edges = np.flatnonzero(np.diff(engine.astype(int))) + 1
    climbs = [b for b in np.split(np.arange(len(tel)), edges) if engine[b[0]]]
    assert len(climbs) >= 3
    turns = [np.abs(np.diff(heading[b])).sum() / (2 * math.pi) for b in climbs]
    assert max(turns) < 1.0, turns
