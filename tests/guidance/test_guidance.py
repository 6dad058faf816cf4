"""Guidance pieces on hand-checked cases (pure, no FDM)."""

from __future__ import annotations

import math

import pytest

from skysurf.guidance.centring import CentringLaw, circling_radius_m, turn_radius_m
from skysurf.guidance.polar_model import PolarModel
from skysurf.guidance.waypoints import Route, bearing_rad

POLAR = PolarModel(
    airspeed_mps=(7.0, 8.0, 9.0, 10.0, 12.0, 14.0),
    sink_mps=(0.48, 0.50, 0.56, 0.68, 1.05, 1.60),
    stall_mps=6.8,
)


def test_speed_to_fly_rises_with_macready():
    v0, v1, v2 = (POLAR.speed_to_fly_mps(mc) for mc in (0.0, 1.0, 2.0))
    assert 7.5 < v0 < 9.5
    assert v0 < v1 < v2
    # flying through sinking air also calls for more speed
    assert POLAR.speed_to_fly_mps(0.0, netto_mps=-1.0) > v0


def test_banked_sink_follows_load_factor():
    straight = POLAR.sink_mps_at(8.0)
    n = 1.0 / math.cos(math.radians(30.0))
    banked = POLAR.sink_mps_at(8.0 * math.sqrt(n), math.radians(30.0))
    assert banked == pytest.approx(n**1.5 * straight, rel=1e-9)


def test_circling_speed_stays_above_the_banked_stall():
    v = POLAR.circling_speed_mps(math.radians(30.0))
    assert v >= 1.08 * 6.8 * math.sqrt(1.0 / math.cos(math.radians(30.0))) - 1e-9


@pytest.mark.parametrize(
    ("e_ddot", "wider"),
    [(0.5, True), (-0.5, False)],
)
def test_centring_widens_when_energy_rate_rises(e_ddot, wider):
    law = CentringLaw(k_psi=0.2)
    base = law.bank_rad(8.5, 20.0, 0.0)
    bank = law.bank_rad(8.5, 20.0, e_ddot)
    assert (bank < base) == wider
    assert law.bank_rad(8.5, 20.0, 0.0, direction=-1) == -base


def test_radii():
    assert turn_radius_m(8.5, math.radians(30.0)) == pytest.approx(12.76, abs=0.01)
    assert circling_radius_m(80.0, 8.5, math.radians(45.0)) == pytest.approx(24.0)
    assert circling_radius_m(20.0, 8.5, math.radians(45.0)) == pytest.approx(
        turn_radius_m(8.5, math.radians(45.0))
    )


def test_route_and_bearing():
    assert bearing_rad((0, 0), (0, 100)) == pytest.approx(0.0)
    assert bearing_rad((0, 0), (100, 0)) == pytest.approx(math.pi / 2)
    r = Route.of([(0, 10), (0, 30), (0, 500)], accept_m=40)
    assert r.advance((0, 0)) and r.index == 2 and r.target == (0, 500)
    r.advance((0, 480))
    assert r.done and r.target is None
