"""JSBSim's own turbulence in a mission: it moves the air, and one seed gives one run."""

from __future__ import annotations

import numpy as np
import pytest

from skysurf.config.loader import bundled_scenarios_dir, load_scenario, parse_scenario
from skysurf.fdm.glider import Glider, InitialState
from skysurf.fdm.turbulence import Turbulence
from skysurf.sim.mission import Mission

SCEN = bundled_scenarios_dir()


def _mission(seed: int, turbulence: str) -> Mission:
    data = load_scenario(SCEN / "quick.toml").model_dump()
    data.update(seed=seed, duration_h=0.04)
    data["gliders"]["count"] = 2
    data["atmosphere"] = {"turbulence": turbulence}
    return Mission(parse_scenario(data, "turbulence"))


def test_turbulence_is_deterministic_and_moves_the_flight():
    """Same seed, same run bit for bit; another seed, or no turbulence, flies otherwise."""
    a, b = (_mission(3, "light").run() for _ in range(2))
    for name in ("telemetry", "events", "detections", "maps"):
        assert a.frames[name].equals(b.frames[name]), name
    assert a.summary.scalars() | {"wall_s": 0} == b.summary.scalars() | {"wall_s": 0}
    calm = _mission(3, "none").run().frames["telemetry"]
    other = _mission(4, "light").run().frames["telemetry"]
    gusty = a.frames["telemetry"]
    # the gusts show in the attitude: rolls differ from calm air by more than round-off
    assert np.abs(gusty.roll_rad.to_numpy() - calm.roll_rad.to_numpy()).max() > 0.01
    assert not gusty.alt_m.equals(other.alt_m)


def _gusts(turbulence: Turbulence | None, alt_m: float, seconds: float = 60.0) -> np.ndarray:
    g = Glider(None, fdm_hz=120, seed=7, turbulence=turbulence)
    g.reset(InitialState(alt_m=alt_m, tas_mps=12.0))
    out = []
    for _ in range(int(seconds * 10)):
        g.step(12)
        out.append(g.turbulence_enu_mps()[2])
    return np.asarray(out)


def test_the_glider_reads_jsbsims_gusts_at_the_milspec_intensity():
    """No turbulence: no gusts. Light (curve 3, 15 kt): sigma_w of order 1 m/s at 500 m; the
    seed picks the gust history."""
    assert not _gusts(None, 500.0, 5.0).any()
    light = Turbulence("milspec", 3, 7.716, seed=5)
    w = _gusts(light, 500.0)
    assert 0.4 < w.std() < 2.5
    assert np.array_equal(w, _gusts(light, 500.0))
    assert not np.array_equal(w, _gusts(Turbulence("milspec", 3, 7.716, seed=6), 500.0))


@pytest.mark.unit
def test_turbulence_properties_and_checks():
    t = Turbulence("tustin", 4, 15.0, seed=2**31 + 3)
    p = t.properties()
    assert next(iter(p)) == "atmosphere/randomseed" and p["atmosphere/randomseed"] == 3.0
    assert p["atmosphere/turb-type"] == 4.0
    assert p["atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps"] == pytest.approx(49.2126)
    for bad in ({"model": "dryden"}, {"severity": 0}, {"wind_at_20ft_mps": -1.0}):
        with pytest.raises(ValueError):
            Turbulence(
                **({"model": "milspec", "severity": 3, "wind_at_20ft_mps": 1.0, "seed": 1} | bad)
            )
