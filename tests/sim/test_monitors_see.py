"""The mission's monitors are proven to see (issue 19, item 3): each test forces a violation
in a real JSBSim mission (initial conditions, or a command flown through the learning
environments' `Mission.set_command`) and checks the monitor's event against the truth read
from the FDM at every guidance tick: the time, the glider(s) and the measure."""

from __future__ import annotations

import math

import pytest
from shapely.geometry import Point, Polygon

from skysurf.config.loader import bundled_scenarios_dir, load_scenario, parse_scenario
from skysurf.interfaces.control import Command, FlightMode, LateralMode, Setpoints
from skysurf.sim.mission import Mission
from skysurf.sim.monitors import GROUND_CONTACT_M

pytestmark = pytest.mark.flight


def _scenario(seconds: float, **sections) -> dict:
    """quick.toml flown for `seconds`, no thermals, the given sections merged in."""
    data = load_scenario(bundled_scenarios_dir() / "quick.toml").model_dump()
    data["duration_h"] = seconds / 3600.0
    data["thermals"]["rate_per_km2_h"] = 0.0
    for key, value in sections.items():
        if isinstance(value, dict):
            data[key].update(value)
        else:
            data[key] = value
    return data


def _glide(heading_deg: float, airspeed_mps: float = 12.0) -> Command:
    return Command(
        FlightMode.GLIDE,
        LateralMode.HEADING,
        Setpoints(heading_rad=math.radians(heading_deg), airspeed_mps=airspeed_mps),
    )


def _fly_guidance_ticks(m: Mission) -> list[tuple[float, list]]:
    """Step `m` to its end one guidance tick at a time; after each, every live glider's true
    state as its guidance (and so the monitors) saw it, with the tick's mission time (None for
    a glider no longer flown)."""
    out = []
    while not m.done:
        m.step_guidance()
        t = m.guidance_t_s if m._guid_done else m.t_s
        live = m.loop.active
        out.append((t, [gr.glider.state() if live[gr.index] else None for gr in m.runs]))
    m.finish()
    return out


def _events(m: Mission, kind: str):
    ev = m.finish().frames["events"]
    return ev[ev.kind == kind].reset_index(drop=True)


def test_two_gliders_started_10_m_apart_are_one_separation_encounter():
    data = _scenario(
        40.0,
        gliders={
            "count": 2,
            "start": [
                {"x_m": 1000.0, "y_m": 500.0, "heading_deg": 0.0},
                {"x_m": 1010.0, "y_m": 500.0, "heading_deg": 0.0},
            ],
        },
    )
    m = Mission(parse_scenario(data))
    ticks = _fly_guidance_ticks(m)
    r = m.finish()
    r_safe = m.scenario.soaring.r_safe_m
    # the truth: the pair's 3-D distance at every guidance tick, while both fly
    dist = [
        (t, math.dist((a.x_m, a.y_m, a.alt_m), (b.x_m, b.y_m, b.alt_m)))
        for t, (a, b) in ticks
        if a is not None and b is not None
    ]
    t_min, d_min = min(dist, key=lambda td: td[1])
    assert d_min <= 10.5  # they did start 10 m apart
    assert any(d > 2.0 * r_safe for _, d in dist)  # and separated again: the encounter closed
    sep = _events(m, "separation")
    assert len(sep) == 1, sep
    e = sep.iloc[0]
    assert e.glider_id == 1 and "from glider 2" in e.reason
    assert e.t_s == pytest.approx(t_min, abs=1e-9)  # logged at the closest point
    assert f"{d_min:.1f} m" in e.reason
    c = r.summary.constraints
    assert c.separation_violations == 1
    assert c.min_separation_m == pytest.approx(d_min, abs=1e-9)


def test_a_glider_flown_through_a_no_fly_zone_is_seen_entering_it_and_inside():
    zone = [[500.0, 400.0], [600.0, 400.0], [600.0, 600.0], [500.0, 600.0]]
    data = _scenario(
        70.0,
        gliders={"count": 1, "start": [{"x_m": 300.0, "y_m": 500.0, "heading_deg": 90.0}]},
        no_fly=[{"name": "box", "polygon_m": zone}],
    )
    m = Mission(parse_scenario(data))
    m.set_command(0, _glide(90.0))  # due east, straight through the zone
    ticks = _fly_guidance_ticks(m)
    r = m.finish()
    poly = Polygon(zone)
    inside = [t for t, (s,) in ticks if s is not None and poly.contains(Point(s.x_m, s.y_m))]
    assert inside, "the glider never crossed the zone: the test would be vacuous"
    assert ticks[-1][1][0].x_m > 600.0  # it came out on the far side
    nf = _events(m, "no_fly")
    assert list(nf.glider_id) == [1]  # one entry, by glider 1
    assert nf.t_s.iloc[0] == pytest.approx(inside[0], abs=1e-9)
    dt = 1.0 / m.rates.guidance_hz
    assert r.summary.constraints.no_fly_glider_s == pytest.approx(len(inside) * dt)
    assert 100.0 / 20.0 < len(inside) * dt < 100.0 / 8.0  # 100 m at a glider's airspeeds


def test_a_glider_flown_into_the_ground_is_seen_at_the_ground():
    """The region's ground at 200 m (JSBSim's terrain is put there too); glider 1 starts 15 m
    above it and is held in a glide: it comes down on its skids at about 20 s and slides."""
    data = _scenario(
        24.0,
        region={"ground_alt_m": 200.0},
        soaring={"z_min_m": 300.0},
        gliders={
            "count": 2,
            "start": [
                {"x_m": 1000.0, "y_m": 500.0, "alt_m": 215.0, "heading_deg": 0.0},
                {"x_m": 1500.0, "y_m": 500.0, "alt_m": 500.0, "heading_deg": 0.0},
            ],
        },
    )
    m = Mission(parse_scenario(data))
    m.set_command(0, _glide(0.0, 10.0))
    ticks = _fly_guidance_ticks(m)
    low = [t for t, (s, _) in ticks if s is not None and s.alt_m - 200.0 <= GROUND_CONTACT_M]
    assert low, "glider 1 never came down: the test would be vacuous"
    gr = _events(m, "ground")
    assert list(gr.glider_id) == [1]  # glider 2, 300 m up, is never reported
    assert gr.t_s.iloc[0] == pytest.approx(low[0], abs=1e-9)
    assert m.ground_monitor.glider_s == pytest.approx(len(low) / m.rates.guidance_hz)
    assert 15.0 < low[0] < 23.0 and ticks[-1][1][0].alt_m - 200.0 < 0.1  # down, and stays


def test_a_glider_past_the_envelope_is_retired_at_that_time_with_the_reason(monkeypatch):
    """Glider 2 meets a 150 m/s gust at 20 s (its airspeed and then its body rates leave the
    FDM's envelope): the guard retires it at the end of that guidance tick (the reason names
    the quantity out of range), glider 1 flies on."""
    data = _scenario(30.0)
    m = Mission(parse_scenario(data))
    victim = m.runs[1].glider
    set_wind = victim.set_wind_enu
    t_gust = 20.0

    def gust(east, north, up):
        set_wind(east + (150.0 if victim.time_s >= t_gust else 0.0), north, up)

    monkeypatch.setattr(victim, "set_wind_enu", gust)
    r = m.run()
    g = {x.id: x for x in r.summary.gliders}
    dt = 1.0 / m.rates.guidance_hz
    assert g[2].status == "diverged"
    assert t_gust < g[2].ended_at_s <= t_gust + dt + 1e-9
    assert g[1].status == "ok" and r.summary.status == "degraded"
    ev = _events(m, "fault")
    assert list(ev.glider_id) == [2]
    assert ev.t_s.iloc[0] == pytest.approx(g[2].ended_at_s)
    assert "glider-2: FDM diverged" in ev.reason.iloc[0] and "out of range" in ev.reason.iloc[0]
