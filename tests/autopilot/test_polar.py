"""The glide polar flown in JSBSim: every figure from closed-loop glides of the real airframe."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

from skysurf.autopilot.polar import (
    AIRSPEED_TOL_MPS,
    STALL_RESOLUTION_MPS,
    GlideSample,
    Polar,
    fly_glide,
    fly_polar,
)
from tests.conftest import AIRCRAFT

MASS_FACTOR = 1.2


@pytest.fixture(scope="module")
def polar() -> Polar:
    """The bundled Phoenix 2400's polar, flown once for the module."""
    return fly_polar(AIRCRAFT)


def test_bundled_polar_is_plausible(polar):
    assert 5.5 <= polar.stall_mps <= 8.0
    assert 0.35 <= polar.min_sink_mps <= 0.65
    assert 12.0 <= polar.best_ld <= 20.0
    assert len({s.commanded_mps for s in polar.steady_samples}) >= 8
    assert polar.circling_bank_rad == pytest.approx(math.radians(30.0))
    assert polar.circling_sink_mps > polar.min_sink_mps
    assert polar.min_sink_speed_mps > polar.stall_mps
    assert polar.best_glide_speed_mps > polar.min_sink_speed_mps
    assert polar.stall_resolution_mps <= min(STALL_RESOLUTION_MPS, 0.05)


def test_stall_is_the_edge_of_steady_flight(polar):
    """Just below the stall's bracket the straight glide is not steady; above it, it is."""
    below = [s for s in polar.samples if s.commanded_mps < polar.stall_mps - 0.05]
    assert below and not any(s.steady for s in below)
    above = [s for s in polar.samples if s.commanded_mps >= polar.stall_mps]
    assert above and all(s.steady for s in above)


def test_refined_optima_agree_with_the_samples(polar):
    """The parabola vertex is no worse than the best flown sample, and close to it."""
    steady = polar.steady_samples
    best_sink = min(s.sink_mps for s in steady)
    assert polar.min_sink_mps <= best_sink + 1e-9
    assert polar.min_sink_mps == pytest.approx(best_sink, abs=0.005)
    best_ld = max(s.ld for s in steady)
    assert polar.best_ld >= best_ld - 1e-9
    assert polar.best_ld == pytest.approx(best_ld, rel=0.01)
    circling = [s.sink_mps for s in polar.circling_samples if s.steady]
    assert len(circling) >= 3
    assert polar.circling_sink_mps == pytest.approx(min(circling), abs=0.005)
    # the circling minimum lies near the straight one scaled by sqrt(load factor)
    scale = math.sqrt(1.0 / math.cos(polar.circling_bank_rad))
    assert polar.circling_speed_mps == pytest.approx(polar.min_sink_speed_mps * scale, rel=0.05)


def test_one_altitude_band(polar):
    """Every glide starts at the same altitude, so steady samples share one density band."""
    rho = [s.rho_kgpm3 for s in (*polar.steady_samples, *polar.circling_samples) if s.steady]
    assert max(rho) / min(rho) < 1.02


def test_polar_to_dict_and_table(polar):
    d = json.loads(json.dumps(polar.to_dict(), allow_nan=False))
    assert d["aircraft"] == "phoenix2400"
    assert d["stall_mps"] == pytest.approx(polar.stall_mps)
    assert d["circling_bank_deg"] == pytest.approx(30.0)
    assert len(d["samples"]) == len(polar.samples)
    assert set(d["samples"][0]) >= {"commanded_mps", "airspeed_mps", "sink_mps", "ld", "steady"}
    table = polar.format_table()
    assert "phoenix2400" in table
    assert re.search(r"minimum sink\s+0\.\d{3} m/s", table)
    assert len(table.splitlines()) > len(polar.samples)


def _heavier(folder):
    xml = folder / f"{folder.name}.xml"
    text = xml.read_text(encoding="utf-8")
    pattern = r'(<emptywt unit="KG">\s*)([0-9.]+)(\s*</emptywt>)'
    assert len(re.findall(pattern, text)) == 1

    def times(m):
        return f"{m.group(1)}{float(m.group(2)) * MASS_FACTOR:.4f}{m.group(3)}"

    xml.write_text(re.sub(pattern, times, text), encoding="utf-8")


def test_heavier_airframe_flies_faster_by_sqrt_of_mass(polar, airframe_copy):
    """Another folder, no code change: 1.2x the mass raises the speeds by sqrt(1.2)."""
    folder = airframe_copy("heavy2400", edit=_heavier)
    heavy = fly_polar(folder)
    assert heavy.aircraft == "heavy2400"
    root = math.sqrt(MASS_FACTOR)
    for name in ("stall_mps", "min_sink_speed_mps"):
        ratio = getattr(heavy, name) / getattr(polar, name)
        assert 0.95 <= ratio / root <= 1.05, f"{name}: ratio {ratio:.4f}"
    # the same airframe scaled in weight keeps its best glide ratio
    assert heavy.best_ld == pytest.approx(polar.best_ld, rel=0.02)


def test_steady_glide_at_9_mps(polar):
    s = fly_glide(AIRCRAFT, 9.0)
    assert isinstance(s, GlideSample)
    assert s.steady, s.reason
    assert abs(s.airspeed_mps - 9.0) <= AIRSPEED_TOL_MPS
    assert s.ld == pytest.approx(polar.ld_at(s.airspeed_mps), rel=0.10)
    # and from the neighbouring glides alone (the 9 m/s sample left out)
    others = sorted(
        (p.airspeed_mps, p.ld) for p in polar.steady_samples if abs(p.commanded_mps - 9.0) > 0.05
    )
    v, ld = np.array(others).T
    assert s.ld == pytest.approx(float(np.interp(s.airspeed_mps, v, ld)), rel=0.10)
    assert s.sink_mps == pytest.approx(s.airspeed_mps / s.ld, rel=0.01)  # straight: nearly level


def test_glides_are_deterministic(polar):
    """Each glide flies a fresh FDM: the same command gives the same sample, bit for bit."""
    again = fly_glide(AIRCRAFT, 9.0)
    in_polar = next(s for s in polar.samples if s.commanded_mps == 9.0)
    assert again == in_polar


def test_deep_stall_is_not_steady():
    """Far below the stall the glide departs (elevator on its stop): never a polar point."""
    s = fly_glide(AIRCRAFT, 5.0)
    assert not s.steady
    assert s.reason
