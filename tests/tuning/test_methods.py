"""The tuning-method extension point: every registered method spends its budget through the
problem and yields a result; config and CLI take their choices from the registry, and an
unknown name is one line listing the methods, exit 2."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import dataclass

import pytest

from skysurf.config.loader import parse_scenario
from skysurf.errors import InputError
from skysurf.registry import RegistrationError, UnknownNameError
from skysurf.tuning.methods import TUNING_METHODS, check_tuning_method, register_tuning_method
from skysurf.tuning.periodic import PeriodicTuningConfig
from skysurf.tuning.runner import tune


def test_the_paper_methods_come_first():
    assert TUNING_METHODS.names() == ("dlnt", "nsga3", "remo", "nsga3_warm", "default")


@pytest.mark.flight
@pytest.mark.parametrize("name", TUNING_METHODS.names())
def test_every_registered_method_conforms_and_tunes(short_reference, name):
    method = TUNING_METHODS[name]
    check_tuning_method(method)
    if method.missing() is not None:
        pytest.skip(method.missing())
    budget = 3
    r = tune(
        "roll",
        name,
        budget,
        1,
        reference=short_reference,
        constrained=False,
        check_steps=False,
    )
    assert r.method == name and isinstance(r.info, dict)
    assert 1 <= len(r.history) <= budget  # the problem never flies past the budget
    assert set(r.best_gains) == {"ap/roll-kp", "ap/roll-ki", "ap/roll-kd"}


@dataclass(frozen=True)
class _Start:
    """A method defined in a test: it flies the start gains and one nudge of them."""

    name: str = "test-start"
    label: str = "start and a nudge"

    def missing(self):
        return None

    def run(self, problem, seed, config=None):
        u = problem.space.start_unit
        problem.evaluate(u, self.name)
        problem.evaluate([min(1.0, x + 0.05) for x in u], self.name)
        return {"nudged": True}


@pytest.fixture
def start_method():
    m = register_tuning_method(_Start())
    yield m
    TUNING_METHODS.unregister(m.name)


@pytest.mark.flight
def test_a_registered_method_tunes_and_is_accepted_by_config(short_reference, start_method):
    r = tune("roll", "test-start", 5, 1, reference=short_reference, check_steps=False)
    assert len(r.history) == 2 and r.info["nudged"]
    assert parse_scenario({"name": "x", "tuning": {"method": "test-start"}}).tuning.method == (
        "test-start"
    )
    assert PeriodicTuningConfig(method="test-start").method == "test-start"


def test_a_method_with_a_bad_name_is_refused():
    @dataclass(frozen=True)
    class Shouty(_Start):
        name: str = "Test Shouty"

    with pytest.raises(RegistrationError, match="lower case"):
        register_tuning_method(Shouty())


def test_unknown_method_in_library_config_and_periodic_tuner():
    with pytest.raises(UnknownNameError, match="registered: dlnt, nsga3"):
        tune("roll", "pso", 1, 1)
    with pytest.raises(InputError) as e:
        parse_scenario({"name": "x", "tuning": {"method": "pso"}}, "s.toml")
    assert "tuning.method" in str(e.value) and "unknown tuning method 'pso'" in str(e.value)
    with pytest.raises(ValueError, match="unknown tuning method 'pso'"):
        PeriodicTuningConfig(method="pso")
    # every registered method is accepted where three were before
    assert parse_scenario({"name": "x", "tuning": {"method": "nsga3_warm"}}).tuning.method


def test_unknown_method_through_the_cli_is_one_line_exit_2(tmp_path):
    r = subprocess.run(
        [sys.executable, "-m", "skysurf", "tune", "--method", "pso", "--out", str(tmp_path / "t")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    assert "--method" in lines[0] and "unknown tuning method 'pso'" in lines[0]
    assert "registered: " + ", ".join(TUNING_METHODS.names()) in lines[0]
    assert not (tmp_path / "t").exists()  # refused before anything is written
