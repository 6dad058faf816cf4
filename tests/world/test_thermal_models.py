"""The thermal-model extension point: every registered model conforms, the field follows its
model, and the scenario key takes its choices from the registry (bad names: exit 2)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from skysurf.config.loader import parse_scenario
from skysurf.errors import InputError
from skysurf.registry import RegistrationError
from skysurf.world.thermals import (
    GEDEON,
    THERMAL_MODELS,
    Thermal,
    ThermalField,
    check_thermal_model,
    mature_thermal,
    register_thermal_model,
)


@pytest.mark.parametrize("model", list(THERMAL_MODELS), ids=lambda m: m.name)
def test_every_registered_model_conforms(model):
    check_thermal_model(model)
    field = ThermalField([mature_thermal(1, 0.0, 0.0, 80.0, 2.0, 600.0)], model=model)
    x = np.linspace(-400.0, 400.0, 9)
    vec = field.updraft_mps(x, np.zeros_like(x), 300.0, np.full_like(x, 800.0))
    for xi, wi in zip(x, vec, strict=True):
        assert field.updraft_at_mps(float(xi), 0.0, 300.0, 800.0) == pytest.approx(wi, abs=1e-9)


def test_gedeon_is_first_and_the_default():
    assert THERMAL_MODELS.names()[0] == "gedeon"
    assert ThermalField([]).model is GEDEON
    assert parse_scenario({"name": "x"}).thermals.model == "gedeon"


class _Flat:
    """A top-hat updraft inside the radius, nothing outside (a model defined in a test)."""

    name = "test-flat"
    far_s = 1.0

    def profile(self, s, z_m):
        return (s < 1.0).astype(float)

    def contribution_mps(self, amp_mps, s, z_m):
        return amp_mps if s < 1.0 else 0.0


@pytest.fixture
def flat_model():
    model = register_thermal_model(_Flat())
    yield model
    THERMAL_MODELS.unregister(model.name)


def test_a_registered_model_shapes_the_field_and_is_accepted_by_scenarios(flat_model):
    th = Thermal(id=1, x_m=0.0, y_m=0.0, radius_m=100.0, core_mps=3.0, birth_s=0.0, life_s=1e4)
    field = ThermalField([th], (1.0, 0.0), model=flat_model)
    tau = th.tau_at(5000.0)
    # the core drifted 5000 m east with the wind; the lifecycle applies to every model
    assert field.updraft_at_mps(5050.0, 0.0, 5000.0) == pytest.approx(3.0 * tau)
    assert field.updraft_at_mps(50.0, 0.0, 5000.0) == 0.0
    assert parse_scenario({"name": "x", "thermals": {"model": "test-flat"}}).thermals.model == (
        "test-flat"
    )


def test_a_model_that_breaks_the_contract_is_refused_at_registration():
    class Leaky(_Flat):
        name = "test-leaky"

        def profile(self, s, z_m):
            return np.exp(-s * 1e-3)  # not negligible beyond far_s

    with pytest.raises(RegistrationError, match="test-leaky"):
        register_thermal_model(Leaky())
    assert "test-leaky" not in THERMAL_MODELS


def test_unknown_model_in_a_scenario_names_the_key_and_the_models():
    with pytest.raises(InputError) as err:
        parse_scenario({"name": "x", "thermals": {"model": "lenschow"}}, "s.toml")
    text = str(err.value)
    assert "thermals.model" in text and "'lenschow'" in text and "gedeon, gaussian, allen" in text


def test_unknown_model_through_the_cli_is_one_line_exit_2(tmp_path, inproc):
    scenario = tmp_path / "bad.toml"
    scenario.write_text('name = "bad"\n[thermals]\nmodel = "nope"\n')
    for command in ("validate", "run"):
        r = inproc(command, str(scenario), cwd=tmp_path)
        assert r.returncode == 2, r.stderr
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
        assert str(scenario) in lines[0] and "thermals.model" in lines[0]
        assert "unknown thermal model 'nope'" in lines[0]
        assert "registered: " + ", ".join(THERMAL_MODELS.names()) in lines[0]


def test_gedeon_profile_matches_its_formula():
    s = np.array([[0.0, 0.5, 1.0, 2.0]])
    want = [math.exp(-v) * (1.0 - v) for v in s[0]]
    assert GEDEON.profile(s.copy(), None)[0] == pytest.approx(want, abs=1e-15)
