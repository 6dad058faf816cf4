"""[atmosphere]: the turbulence levels and their overrides."""

from __future__ import annotations

import pytest

from skysurf.config.loader import bundled_scenarios_dir, load_scenario, parse_scenario
from skysurf.errors import InputError
from skysurf.sim.build import glider_turbulence


def test_levels_resolve_to_the_milspec_and_overrides_win():
    sc = parse_scenario({"name": "t"}, "t")
    assert sc.atmosphere.turbulence == "none" and sc.atmosphere.resolved() is None
    assert glider_turbulence(sc, "glider-1") is None
    light = parse_scenario({"name": "t", "atmosphere": {"turbulence": "light"}}, "t")
    assert light.atmosphere.resolved() == (3, pytest.approx(7.7167, abs=1e-3))
    mod = parse_scenario(
        {"name": "t", "atmosphere": {"turbulence": "moderate", "severity": 5}}, "t"
    ).atmosphere
    assert mod.resolved() == (5, pytest.approx(15.433, abs=1e-3))
    assert "moderate" in mod.label() and "milspec 5" in mod.label()
    t1, t2 = glider_turbulence(light, "glider-1"), glider_turbulence(light, "glider-2")
    assert t1.seed != t2.seed and t1 == glider_turbulence(light, "glider-1")


def test_paper_turbulent_is_paper_with_light_turbulence_and_the_documented_vario():
    paper = load_scenario(bundled_scenarios_dir() / "paper.toml").model_dump()
    turb = load_scenario(bundled_scenarios_dir() / "paper_turbulent.toml").model_dump()
    assert turb.pop("atmosphere")["turbulence"] == "light"
    assert turb.pop("vario")["instrument"] is True
    paper.pop("atmosphere"), paper.pop("vario")
    for key in ("name", "description"):
        paper.pop(key), turb.pop(key)
    assert paper == turb


@pytest.mark.parametrize(
    "bad", [{"turbulence": "severe"}, {"severity": 8}, {"wind_at_20ft_mps": -1.0}, {"x": 1}]
)
def test_bad_atmosphere_names_the_key(bad):
    with pytest.raises(InputError, match="atmosphere"):
        parse_scenario({"name": "t", "atmosphere": bad}, "t")


@pytest.mark.parametrize(
    ("section", "bad"),
    [
        ("vario", {"noise_mps": -0.1}),
        ("vario", {"tau_s": 0.0}),
        ("soaring", {"sensing": "kalman"}),
        ("soaring", {"ekf_trigger_tau_s": 0.0}),
    ],
)
def test_bad_vario_or_sensing_names_the_key(section, bad):
    with pytest.raises(InputError, match=section):
        parse_scenario({"name": "t", section: bad}, "t")


def test_the_vario_instrument_is_built_only_when_asked():
    from skysurf.sim.build import glider_sensor

    assert glider_sensor(parse_scenario({"name": "t"}, "t"), "glider-1").models == ()
    sc = parse_scenario({"name": "t", "vario": {"instrument": True}}, "t")
    (model,) = glider_sensor(sc, "glider-1").models
    assert (model.spec.noise_mps, model.spec.tau_s, model.spec.bias_mps) == (0.3, 1.0, 0.1)


def test_paper_ekf_is_paper_with_ekf_sensing():
    paper = load_scenario(bundled_scenarios_dir() / "paper.toml").model_dump()
    ekf = load_scenario(bundled_scenarios_dir() / "paper_ekf.toml").model_dump()
    assert ekf["soaring"].pop("sensing") == "ekf" and paper["soaring"].pop("sensing") == "paper"
    for key in ("name", "description"):
        paper.pop(key), ekf.pop(key)
    assert paper == ekf
