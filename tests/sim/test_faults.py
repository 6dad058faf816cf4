"""Faults injected into closed-loop missions: each kind's measured effect on what the brain
reads or hears, several faults per glider, their events and summary entries, the run's
``degraded`` status and a run folder whose every file is written and readable.

Two short missions (quick.toml, 2 gliders, 5 simulated minutes) are flown once each (module
fixtures) and shared by the assertions; every glider's broadcasts (what its brain reads, as
the others hear it) are captured on the way.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest

from skysurf.analysis import report
from skysurf.config.loader import (
    bundled_scenarios_dir,
    dump_scenario,
    load_scenario,
    parse_scenario,
)
from skysurf.runfolder import RunFolder, names
from skysurf.sim.mission import Mission
from skysurf.sim.run import write_run

pytestmark = pytest.mark.xdist_group("faults")

QUICK = bundled_scenarios_dir() / "quick.toml"
T_ON, T_OFF = 60.0, 240.0  # the window of the windowed faults


def _scenario(faults, seed=2, minutes=5.0, strategy="proposed-rho1"):
    """quick.toml with ``faults``, and a manager timeout short enough for a 5-min mission."""
    data = load_scenario(QUICK).model_dump()
    data.update(seed=seed, duration_h=minutes / 60.0, strategy=strategy, faults=faults)
    data["soaring"]["manager_silence_s"] = 30.0
    return parse_scenario(data)


def _fly(sc, tmp_path, snap_at_s=None):
    """Fly ``sc``, capturing every broadcast (and each glider's radio counts at
    ``snap_at_s`` into ``m.snap``); write and re-open its run folder."""
    m = Mission(sc)
    m.snap = {}

    def progress(t_s):
        if snap_at_s is not None and abs(t_s - snap_at_s) < 1e-9:
            m.snap = {gr.id: dataclasses.replace(gr.radio) for gr in m.runs}

    sent: list[tuple[int, float, float, float]] = []
    for gr in m.runs:
        inner = gr.pilot.broadcast

        def capture(s, _inner=inner, _gid=gr.id):
            sent.append((_gid, round(s.t_s, 6), s.x_m, s.y_m))
            return _inner(s)

        gr.pilot.broadcast = capture
    r = m.run(progress)
    out = write_run(m, r, tmp_path / "run", dump_scenario(sc), pd.Timestamp.now("UTC"))
    folder = RunFolder.open(out)
    bc = pd.DataFrame(sent, columns=["glider_id", "t_s", "x_m", "y_m"]).drop_duplicates()
    return m, r, folder, bc


def _errors(r, bc, gid):
    """Broadcast minus true position of glider ``gid`` at each decision tick."""
    tel = r.frames["telemetry"]
    tel = tel[tel.glider_id == gid].assign(t_s=lambda d: d.t_s.round(6))
    j = bc[bc.glider_id == gid].merge(tel, on="t_s", suffixes=("_b", ""))
    return j.assign(ex=j.x_m_b - j.x_m, ey=j.y_m_b - j.y_m)


def _folder_complete(folder, r):
    """Every file of the run folder is there and reads back as what was flown."""
    for f in (names.SCENARIO, names.MANIFEST, names.SUMMARY, *names.TABLES):
        assert (folder.path / f).is_file(), f
    assert folder.summary == r.summary
    for t in names.TABLES:
        assert len(folder.table(t).columns) > 0
    assert folder.summary.status == "degraded"


# ---- mission A: vario bias and GPS noise on glider 1, a lossy radio on glider 2 ------------

BIAS_MPS, GPS_SIGMA_M, LOSS_P = -1.0, 20.0, 0.3


@pytest.fixture(scope="module")
def mission_a(tmp_path_factory):
    faults = [
        {"glider": 1, "kind": "vario_bias", "at_s": T_ON, "until_s": T_OFF, "value": BIAS_MPS},
        {"glider": 1, "kind": "gps_noise", "at_s": T_ON, "until_s": T_OFF, "value": GPS_SIGMA_M},
        {"glider": 2, "kind": "radio_loss", "at_s": 0.0, "value": LOSS_P},
    ]
    return _fly(_scenario(faults), tmp_path_factory.mktemp("a"))


def test_a_vario_bias_shifts_the_brain_s_netto_by_the_bias(mission_a):
    _, r, _, _ = mission_a
    tel = r.frames["telemetry"]
    g = tel[(tel.glider_id == 1) & (tel.throttle == 0.0) & (tel.netto_mps != 0.0)]
    err = g.netto_mps - g.lift_true_mps
    inside = err[(g.t_s >= T_ON + 2.0) & (g.t_s < T_OFF)]  # the vario's tau after the onset
    outside = err[(g.t_s < T_ON) | (g.t_s >= T_OFF + 2.0)]
    assert len(inside) > 100 and len(outside) > 60
    assert inside.mean() - outside.mean() == pytest.approx(BIAS_MPS, abs=0.15)


def test_gps_noise_shows_its_sigma_in_the_broadcast_positions(mission_a):
    _, r, _, bc = mission_a
    e = _errors(r, bc, 1)
    inside = e[(e.t_s >= T_ON + 1.0) & (e.t_s < T_OFF)]
    outside = e[(e.t_s < T_ON) | (e.t_s >= T_OFF + 1.0)]
    assert len(inside) > 150
    assert (outside.ex == 0.0).all() and (outside.ey == 0.0).all()  # the truth, bit for bit
    for col in ("ex", "ey"):
        sd = float(inside[col].std())
        n = len(inside)
        # the sample sigma's 99.9 % interval (chi-square, normal approximation)
        half = 3.3 * GPS_SIGMA_M / math.sqrt(2 * (n - 1))
        assert abs(sd - GPS_SIGMA_M) < half, (col, sd)
    # the other glider hears the noisy positions: what it holds of glider 1 is not the truth
    assert r.summary.glider(1).status == "ok"


def test_a_lossy_radio_delivers_a_fraction_inside_its_binomial_interval(mission_a):
    m, _, _, _ = mission_a
    lossy, clean = m.runs[1].radio, m.runs[0].radio
    # every message of the lossy glider and every message to it passes its link once
    n = lossy.sent + clean.sent
    k = lossy.delivered + clean.delivered
    assert n > 500
    p_hat, sd = k / n, math.sqrt(LOSS_P * (1.0 - LOSS_P) / n)
    assert abs(p_hat - (1.0 - LOSS_P)) < 3.3 * sd, (k, n)
    assert lossy.heard == clean.delivered and clean.heard == lossy.delivered


def test_mission_a_is_degraded_and_its_folder_complete(mission_a):
    _, r, folder, _ = mission_a
    _folder_complete(folder, r)
    f = folder.summary.faults
    assert [x.kind for x in f] == ["vario_bias", "gps_noise", "radio_loss"]
    assert f[0].started_s == T_ON and f[0].ended_s == T_OFF and f[0].value == BIAS_MPS
    assert f[2].started_s == pytest.approx(1.0)  # the first decision tick
    assert f[2].ended_s == pytest.approx(r.summary.duration_s)  # it lasted to the end
    ev = folder.table(names.EVENTS)
    starts = ev[ev.kind == "fault"]
    ends = ev[ev.kind == "fault_end"]
    assert len(starts) == 3 and len(ends) == 3
    assert set(starts[starts.glider_id == 1].t_s) == {T_ON}
    assert ends.reason.str.contains("until_s").sum() == 2
    assert ends.reason.str.contains("mission end").sum() == 1
    assert all(g.status == "ok" for g in r.summary.gliders)  # nothing retired
    notes = report._notes(folder)  # the report's page lists each fault and the run's status
    assert "Fault vario_bias -1 on glider 1 from 1.0 to 4.0 min: injected fault." in notes
    assert notes[-1] == "Run status: degraded."


# ---- mission B: vario noise and a GPS dropout on glider 1, a silent radio on glider 2 ------

NOISE_MPS = 1.0
SILENT_UNTIL_S = 200.0
LOST_AT_S = 250.0


@pytest.fixture(scope="module")
def mission_b(tmp_path_factory):
    faults = [
        {"glider": 1, "kind": "vario_noise", "at_s": T_ON, "until_s": T_OFF, "value": NOISE_MPS},
        {"glider": 1, "kind": "gps_dropout", "at_s": 120.0, "until_s": 180.0},
        {"glider": 2, "kind": "radio_silent", "at_s": 0.0, "until_s": SILENT_UNTIL_S},
        {"glider": 2, "kind": "lost", "at_s": LOST_AT_S},
    ]
    return _fly(
        _scenario(faults), tmp_path_factory.mktemp("b"), snap_at_s=SILENT_UNTIL_S - 1.0
    )  # its last silent tick


def test_vario_noise_shows_its_sigma_in_the_brain_s_netto(mission_b):
    _, r, _, _ = mission_b
    tel = r.frames["telemetry"]
    g = tel[(tel.glider_id == 1) & (tel.throttle == 0.0) & (tel.netto_mps != 0.0)]
    err = g.netto_mps - g.lift_true_mps
    inside = err[(g.t_s >= T_ON) & (g.t_s < T_OFF)]
    outside = err[(g.t_s < T_ON) | (g.t_s >= T_OFF + 2.0)]
    extra = math.sqrt(max(inside.var() - outside.var(), 0.0))
    assert extra == pytest.approx(NOISE_MPS, rel=0.25), (inside.std(), outside.std())


def test_a_gps_dropout_holds_the_last_fix_and_the_fix_returns(mission_b):
    _, r, _, bc = mission_b
    e = _errors(r, bc, 1)
    held = e[(e.t_s >= 121.0) & (e.t_s < 180.0)]
    assert held.x_m_b.nunique() == 1 and held.y_m_b.nunique() == 1  # frozen
    # the glider flies on at ~10 m/s: the held fix falls behind by about that much per second
    drift = np.hypot(held.ex, held.ey)
    assert drift.iloc[-1] > 300.0
    after = e[e.t_s >= 181.0]
    assert (after.ex == 0.0).all() and (after.ey == 0.0).all()  # the fix is back


def test_a_silent_radio_delivers_nothing_and_the_manager_re_divides_after_its_timeout(
    mission_b,
):
    m, r, _, _ = mission_b
    silent, other = m.snap[2], m.snap[1]  # while it was silent
    assert silent.sent > 100 and silent.delivered == 0 and silent.heard == 0
    assert other.sent > 100 and other.delivered == 0  # its only peer hears nothing
    assert m.runs[1].radio.delivered > 0  # and after until_s it talks again
    ev = r.frames["events"]
    asg = ev[ev.kind == "assignment"]
    timeout = m.scenario.soaring.manager_silence_s
    lost = asg[asg.reason.str.contains("glider 2 lost") & (asg.t_s < SILENT_UNTIL_S)]
    # the leader (glider 1) last heard glider 2 at t = 0: lost at the first tick past the timeout
    assert lost.t_s.tolist() == [timeout + 1.0] and set(lost.glider_id) == {1}
    assert "silent 31 s" in lost.reason.iloc[0]
    back = asg[asg.reason.str.contains("heard again")]
    assert set(back.t_s) == {SILENT_UNTIL_S} and set(back.glider_id) == {1, 2}
    assert (back.t_s < LOST_AT_S).all()  # it flew on, silent, until it was heard again


def test_a_lost_glider_is_retired_and_the_manager_re_divides_after_the_silence(mission_b):
    m, r, folder, _ = mission_b
    g2 = r.summary.glider(2)
    assert g2.status == "lost" and g2.ended_at_s == LOST_AT_S
    tel = r.frames["telemetry"]
    rows = tel[tel.glider_id == 2].t_s
    assert rows.max() == LOST_AT_S - 1.0 and len(rows) == LOST_AT_S - 1.0  # kept, to its loss
    ev = r.frames["events"]
    again = ev[(ev.kind == "assignment") & ev.reason.str.contains("glider 2 lost")]
    timeout = m.scenario.soaring.manager_silence_s
    assert again.t_s.tolist()[-1] == LOST_AT_S + timeout  # last heard at 249 s
    assert set(m.manager.assignments) == {1}
    assert folder.summary.faults[3].started_s == folder.summary.faults[3].ended_s == LOST_AT_S


def test_mission_b_is_degraded_and_its_folder_complete(mission_b):
    _, r, folder, _ = mission_b
    _folder_complete(folder, r)
    assert [(f.kind, f.started_s) for f in folder.summary.faults] == [
        ("vario_noise", T_ON),
        ("gps_dropout", 120.0),
        ("radio_silent", 1.0),
        ("lost", LOST_AT_S),
    ]
    assert folder.summary.faults[2].ended_s == SILENT_UNTIL_S


def test_two_gliders_lost_at_once_are_both_re_divided_at_the_timeout(tmp_path):
    """Gliders 2 and 3 of 3 lost at the same tick: last heard at 59 s, both are declared lost
    at the same tick past the timeout (one re-division after the other) and glider 1, the
    leader, is left with the whole area."""
    data = _scenario([]).model_dump()
    data["gliders"]["count"] = 3
    data["duration_h"] = 100.0 / 3600.0
    data["faults"] = [{"glider": g, "kind": "lost", "at_s": 60.0} for g in (2, 3)]
    data["faults"].append({"glider": 3, "kind": "vario_bias", "at_s": 10.0, "value": 0.5})
    m, r, folder, _ = _fly(parse_scenario(data), tmp_path)
    _folder_complete(folder, r)
    assert [g.status for g in r.summary.gliders] == ["ok", "lost", "lost"]
    ev = r.frames["events"]
    asg = ev[ev.kind == "assignment"]
    timeout = m.scenario.soaring.manager_silence_s
    for g in (2, 3):
        lost = asg[asg.reason.str.contains(f"glider {g} lost")]
        assert lost.t_s.tolist() == [59.0 + timeout + 1.0], g
    assert set(m.manager.assignments) == {1}
    (area,) = m.manager.areas
    assert area.area == pytest.approx(m.region.area)
    # glider 3's other fault ends with its flight, not at the mission's end
    bias = folder.summary.faults[2]
    assert (bias.kind, bias.started_s, bias.ended_s) == ("vario_bias", 10.0, 60.0)
    ends = ev[(ev.kind == "fault_end") & (ev.glider_id == 3)]
    assert ends.t_s.tolist() == [60.0, 60.0]
    assert ends.reason.tolist() == [
        "lost: the glider is retired",
        "vario_bias: the glider's flight ended",
    ]


# ---- validation ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("fault", "key", "words"),
    [
        ({"kind": "vario_bias", "at_s": 10.0, "until_s": 5.0, "value": 1.0}, "until_s", "after"),
        ({"kind": "vario_bias", "at_s": 10.0}, "value", "required"),
        ({"kind": "radio_loss", "at_s": 10.0, "value": 1.5}, "value", "<= 1"),
        ({"kind": "radio_loss", "at_s": 10.0, "value": 0.0}, "value", "> 0"),
        ({"kind": "radio_silent", "at_s": 10.0, "value": 1.0}, "value", "takes no value"),
        ({"kind": "gps_noise", "at_s": 1.0, "value": 5.0, "surface": "aileron"}, "surface", "no"),
    ],
)
def test_bad_fault_parameters_name_their_key(fault, key, words):
    from skysurf.errors import InputError

    with pytest.raises(InputError) as e:
        parse_scenario({"name": "x", "faults": [{"glider": 1, **fault}]})
    assert e.value.key == f"faults.0.{key}" and words in str(e.value)
