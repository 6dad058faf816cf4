"""scenarios/faults.toml flown to its end (issue 19): 6 gliders of proposed-rho1 for 2 h in the
paper's area with every fault kind at once, several gliders carrying more than one. Each
fault strikes when asked and shows its effect in this one flight, measured as the short
missions of test_faults.py and test_fdm_faults.py measure it; the run ends at 2 h, is
degraded, and every file of its run folder is written and reads back.

It costs about 10 CPU-minutes, so it is marked ``long``: CI skips it, and it runs with

    python -m pytest -q --long tests/sim/test_faults_scenario.py
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest

from skysurf.config.loader import bundled_scenarios_dir, dump_scenario, load_scenario
from skysurf.runfolder import RunFolder, names
from skysurf.sim.mission import Mission
from skysurf.sim.run import write_run

pytestmark = [pytest.mark.flight, pytest.mark.long]

SCENARIO = bundled_scenarios_dir() / "faults.toml"
SURFACES = {5: "fcs/rudder-pos-rad", 6: "fcs/left-aileron-pos-rad"}  # the stuck ones


@dataclasses.dataclass
class Flown:
    m: Mission
    r: object  # MissionResult
    folder: RunFolder
    broadcasts: pd.DataFrame  # glider_id, t_s, x_m, y_m: what each glider broadcast
    radio: dict  # t_s -> {glider id: RadioCounts} at the ticks of RADIO_AT_S
    managed: dict  # t_s -> the gliders the manager assigns, at every tick
    surface: pd.DataFrame  # glider_id, t_s, pos_rad, held_rad of the stuck surfaces

    def fault(self, glider, kind):
        (f,) = [f for f in self.folder.summary.faults if f.glider == glider and f.kind == kind]
        return f

    def telemetry(self, glider):
        tel = self.r.frames["telemetry"]
        return tel[tel.glider_id == glider]

    def assignments(self, words):
        ev = self.r.frames["events"]
        return ev[(ev.kind == "assignment") & ev.reason.str.contains(words, regex=False)]


RADIO_AT_S = (1200.0, 2399.0, 3000.0)  # glider 3 silent 1200-2400 s, lossy from 3000 s
LOST_AT_S = 6000.0  # glider 5


@pytest.fixture(scope="module")
def flown(tmp_path_factory) -> Flown:
    sc = load_scenario(SCENARIO)
    m = Mission(sc)
    radio, managed, surface = {}, {}, []

    def progress(t_s):
        if t_s in RADIO_AT_S:
            radio[t_s] = {gr.id: dataclasses.replace(gr.radio) for gr in m.runs}
        managed[t_s] = frozenset(m.manager.assignments)
        for gid, prop in SURFACES.items():
            gr = m.runs[gid - 1]
            if gr.status == "ok":
                kind = "rudder" if "rudder" in prop else "aileron"
                held = gr.glider.get(f"faults/{kind}/stuck-rad")
                surface.append((gid, t_s, gr.glider.get(prop), held))

    sent = []
    for gr in m.runs:
        inner = gr.pilot.broadcast

        def capture(s, _inner=inner, _gid=gr.id):
            sent.append((_gid, round(s.t_s, 6), s.x_m, s.y_m))
            return _inner(s)

        gr.pilot.broadcast = capture
    r = m.run(progress)
    out = write_run(
        m, r, tmp_path_factory.mktemp("faults") / "run", dump_scenario(sc), pd.Timestamp.now("UTC")
    )
    bc = pd.DataFrame(sent, columns=["glider_id", "t_s", "x_m", "y_m"]).drop_duplicates()
    sf = pd.DataFrame(surface, columns=["glider_id", "t_s", "pos_rad", "held_rad"])
    return Flown(m, r, RunFolder.open(out), bc, radio, managed, sf)


def _errors(f: Flown, gid):
    """Broadcast minus true position of glider ``gid`` at each decision tick."""
    tel = f.telemetry(gid).assign(t_s=lambda d: d.t_s.round(6))
    j = f.broadcasts[f.broadcasts.glider_id == gid].merge(tel, on="t_s", suffixes=("_b", ""))
    return j.assign(ex=j.x_m_b - j.x_m, ey=j.y_m_b - j.y_m)


def _netto_error(f: Flown, gid):
    """The brain's netto minus the true lift, gliding (motor off) and once the vario reads."""
    g = f.telemetry(gid)
    g = g[(g.throttle == 0.0) & (g.netto_mps != 0.0)]
    return g.t_s, g.netto_mps - g.lift_true_mps


# ---- the whole run --------------------------------------------------------------------------


def test_the_fleet_flies_to_the_end_degraded_with_every_file_readable(flown):
    f = flown
    s = f.folder.summary
    assert s.duration_s == pytest.approx(7200.0) and len(s.gliders) == 6
    assert s.status == "degraded"
    for name in (names.SCENARIO, names.MANIFEST, names.SUMMARY, *names.TABLES):
        assert (f.folder.path / name).is_file(), name
    for t in names.TABLES:
        assert len(f.folder.table(t).columns) > 0
    assert s == f.r.summary
    for g in s.gliders:  # each glider's rows stay, to its end or the mission's
        end = g.ended_at_s if g.ended_at_s is not None else s.duration_s
        assert f.telemetry(g.id).t_s.max() >= end - 1.0
    assert f.telemetry(1).t_s.max() == pytest.approx(7200.0)  # untouched by a retiring fault


def test_every_fault_struck_when_asked_with_its_events_and_summary_entry(flown):
    f = flown
    asked = load_scenario(SCENARIO).faults
    entries = f.folder.summary.faults
    assert len(entries) == len(asked) == 11
    assert {e.kind for e in entries} == {
        "vario_bias",
        "vario_noise",
        "gps_noise",
        "gps_dropout",
        "radio_silent",
        "radio_loss",
        "motor_failure",
        "battery_fade",
        "actuator_stuck",
        "lost",
    }
    ev = f.r.frames["events"]
    for a, e in zip(asked, entries, strict=True):
        assert (e.glider, e.kind, e.at_s) == (a.glider, a.kind, a.at_s)
        assert e.started_s == a.at_s  # every one struck, at its own tick (1 Hz, whole seconds)
        glider = f.folder.summary.glider(a.glider)
        end = min(
            a.until_s if a.until_s is not None else math.inf,
            glider.ended_at_s if glider.ended_at_s is not None else 7200.0,
        )
        assert e.ended_s == pytest.approx(end)
        mine = ev[ev.glider_id == a.glider]
        assert ((mine.kind == "fault") & (mine.t_s == e.started_s)).any()
        assert ((mine.kind == "fault_end") & (mine.t_s == e.ended_s)).any()


# ---- glider 1: a vario bias, GPS noise ------------------------------------------------------


def test_glider_1_s_vario_bias_shifts_its_netto_by_the_bias(flown):
    t, err = _netto_error(flown, 1)
    inside, outside = err[(t >= 602.0) & (t < 3600.0)], err[(t < 600.0) | (t >= 3602.0)]
    assert len(inside) > 500 and len(outside) > 500
    assert inside.mean() - outside.mean() == pytest.approx(0.3, abs=0.1)


def test_glider_1_s_gps_noise_shows_its_sigma_in_its_broadcasts(flown):
    e = _errors(flown, 1)
    inside = e[(e.t_s >= 1801.0) & (e.t_s < 3000.0)]
    outside = e[(e.t_s < 1800.0) | (e.t_s >= 3001.0)]
    assert len(inside) > 1000
    assert (outside.ex == 0.0).all() and (outside.ey == 0.0).all()
    half = 3.3 * 10.0 / math.sqrt(2 * (len(inside) - 1))  # 99.9 % interval of the sample sigma
    for col in ("ex", "ey"):
        assert abs(inside[col].std() - 10.0) < half, col


# ---- glider 2: vario noise, a GPS dropout ---------------------------------------------------


def test_glider_2_s_vario_noise_shows_its_sigma_in_its_netto(flown):
    t, err = _netto_error(flown, 2)
    inside, outside = err[t >= 300.0], err[t < 300.0]
    assert len(inside) > 1000 and len(outside) > 100
    extra = math.sqrt(max(inside.var() - outside.var(), 0.0))
    assert extra == pytest.approx(0.5, rel=0.25), (inside.std(), outside.std())


def test_glider_2_s_gps_dropout_holds_its_last_fix_then_the_fix_returns(flown):
    e = _errors(flown, 2)
    held = e[(e.t_s >= 2401.0) & (e.t_s < 2520.0)]
    assert held.x_m_b.nunique() == 1 and held.y_m_b.nunique() == 1
    assert np.hypot(held.ex, held.ey).iloc[-1] > 100.0  # left behind as the glider flies
    clean = e[(e.t_s < 2400.0) | (e.t_s >= 2521.0)]
    assert (clean.ex == 0.0).all() and (clean.ey == 0.0).all()


# ---- glider 3: a silent radio, then a lossy one ---------------------------------------------


def test_glider_3_s_silent_radio_delivers_nothing_and_the_manager_re_divides(flown):
    f = flown
    a, b = f.radio[1200.0][3], f.radio[2399.0][3]
    assert b.sent - a.sent > 500  # it kept broadcasting to the gliders in range, to no one
    assert b.delivered == a.delivered and b.heard == a.heard
    timeout = f.m.scenario.soaring.manager_silence_s
    # not managed from the timeout on, while it was silent; managed again at the end
    assert all(3 not in f.managed[t] for t in np.arange(1200.0 + timeout + 1.0, 2400.0))
    lost = f.assignments("glider 3 lost")
    lost = lost[(lost.t_s > 1200.0) & (lost.t_s <= 1200.0 + timeout + 1.0)]
    assert len(lost) > 0  # the others' areas re-divided at the timeout
    assert 3 in f.managed[2400.0]  # heard again as soon as it talks: a level-1 division
    back = f.assignments("heard again")
    assert back[back.t_s == 2400.0].reason.str.contains(r"glider [\d, ]*\b3\b").all()


def test_glider_3_s_lossy_radio_delivers_a_fraction_inside_its_binomial_interval(flown):
    f = flown
    a, b = f.radio[3000.0][3], f.m.runs[2].radio
    n, k = b.sent - a.sent, b.delivered - a.delivered
    assert n > 2000
    sd = math.sqrt(0.2 * 0.8 / n)
    assert abs(k / n - 0.8) < 3.3 * sd, (k, n)


# ---- glider 4: its motor fails ---------------------------------------------------------------


def test_glider_4_s_failed_motor_gives_no_climb_and_the_brain_judges_it(flown):
    f = flown
    g = f.telemetry(4)
    after = g[g.t_s > 1800.0]
    assert (after.throttle == 0.0).all()  # the gate, in JSBSim
    assert after.battery_used_wh.nunique() == 1  # no energy from then on
    ev = f.r.frames["events"]
    states = ev[(ev.glider_id == 4) & (ev.kind == "state") & (ev.t_s > 1800.0)]
    asked = states[states.to_state == "engine"]
    assert len(asked) == 1  # it asked for the motor once, and never again
    failed = states[states.reason.str.startswith("motor failed")]
    assert failed.t_s.tolist() == [pytest.approx(asked.t_s.iloc[0] + 30.0, abs=1.0)]
    engine = after[after.state == "engine"]
    assert engine.alt_m.diff(10).max() < 0.0  # no climb on the motor
    assert f.m.runs[3].pilot.motor_failed
    g4 = f.folder.summary.glider(4)  # it glided down (no lift in reach) and ended at the ground
    assert g4.status == "motor_failed" and g4.ended_at_s > failed.t_s.iloc[0]
    assert ((ev.kind == "ground") & (ev.glider_id == 4)).sum() == 1


# ---- glider 5: battery fade, a stuck rudder, lost -------------------------------------------


def test_glider_5_s_battery_fade_takes_its_fraction_of_the_capacity(flown):
    f = flown
    for gid in range(1, 7):
        cap = f.m.runs[gid - 1].glider.get("electrical/battery/capacity-wh")
        g = f.telemetry(gid)
        used = g[g.battery_used_wh > 0.05]
        ratio = (1.0 - used.battery_remaining_frac) * cap / used.battery_used_wh
        if gid == 5:
            after = ratio[used.t_s > 901.0]
            assert len(after) > 100
            assert after.to_numpy() == pytest.approx(1.0 / 0.6, rel=1e-6)
            assert ratio[used.t_s < 900.0].to_numpy() == pytest.approx(1.0, rel=1e-6)
        else:
            assert ratio.to_numpy() == pytest.approx(1.0, rel=1e-6)


def test_glider_5_s_stuck_rudder_is_held_and_flown_on_until_it_is_lost(flown):
    f = flown
    s = f.surface[(f.surface.glider_id == 5) & (f.surface.t_s >= 3910.0)]
    assert len(s) > 1500
    assert s.pos_rad.to_numpy() == pytest.approx(math.radians(8.0), abs=1e-4)
    g5 = f.folder.summary.glider(5)
    assert g5.status == "lost" and g5.ended_at_s == LOST_AT_S  # it flew on until then


def test_glider_5_lost_is_retired_and_the_manager_re_divides_after_the_silence(flown):
    f = flown
    assert f.telemetry(5).t_s.max() == LOST_AT_S - 1.0  # its rows kept, to its loss
    timeout = f.m.scenario.soaring.manager_silence_s
    # silent from then on (it may have been out of the leader's range already): unmanaged
    # from the timeout on, and never heard again
    assert all(5 not in f.managed[t] for t in np.arange(LOST_AT_S + timeout + 1.0, 7201.0))
    again = f.assignments("heard again")
    assert not again[again.t_s > LOST_AT_S].reason.str.contains(r"glider [\d, ]*\b5\b").any()


# ---- glider 6: its ailerons stick ------------------------------------------------------------


def test_glider_6_s_stuck_aileron_is_held_and_the_glider_retired_or_flown_on(flown):
    f = flown
    s = f.surface[(f.surface.glider_id == 6) & (f.surface.t_s >= 5400.0)]
    assert len(s) > 0
    assert s.held_rad.nunique() == 1  # where it was at the onset
    assert s.pos_rad.to_numpy() == pytest.approx(s.held_rad.iloc[0], abs=1e-4)
    g6 = f.folder.summary.glider(6)  # it cannot follow its bank commands: retired
    assert g6.status == "degraded_control"
    assert 5400.0 + 10.0 <= g6.ended_at_s <= 5400.0 + 60.0  # the check's 10 s, once it drifted
    ev = f.r.frames["events"]
    lost = ev[(ev.kind == "control_lost") & (ev.glider_id == 6)]
    assert lost.t_s.tolist() == [g6.ended_at_s]
