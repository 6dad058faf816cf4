"""The inner-loop and fault-kind extension points: today's members (pid, lost) conform, the
scenario keys take their choices from the registries, and unknown names are one line, exit 2."""

from __future__ import annotations

import subprocess
import sys
import tomllib
from dataclasses import dataclass

import pytest

from skysurf.autopilot.inner_loops import INNER_LOOPS, PID, check_inner_loop
from skysurf.config.loader import parse_scenario
from skysurf.errors import InputError
from skysurf.faults import FAULT_KINDS, FaultLayer, check_fault_kind, register_fault_kind
from skysurf.fdm.airframe import resolve_airframe


@pytest.mark.parametrize("loop", list(INNER_LOOPS), ids=lambda m: m.name)
def test_every_inner_loop_conforms_and_flies_the_bundled_airframe(loop):
    check_inner_loop(loop)
    assert loop.missing(resolve_airframe(None).folder) is None


def test_pid_is_the_default_and_names_a_missing_system(tmp_path):
    assert INNER_LOOPS.names()[0] == "pid"
    assert parse_scenario({"name": "x"}).autopilot.inner_loop == "pid"
    (tmp_path / "Systems").mkdir()
    assert str(tmp_path / "Systems" / "ap_roll.xml") in PID.missing(tmp_path)


@pytest.mark.parametrize("kind", list(FAULT_KINDS), ids=lambda k: k.name)
def test_every_fault_kind_conforms(kind):
    check_fault_kind(kind)


def test_lost_is_today_s_kind_and_a_registered_kind_is_accepted():
    assert FAULT_KINDS.names()[0] == "lost" and FAULT_KINDS["lost"].retires

    @dataclass(frozen=True)
    class Bias:
        name: str = "test-vario-bias"
        layer: FaultLayer = FaultLayer.SENSED
        retires: bool = False
        summary: str = "adds a bias to the vario"
        value: object = None
        surfaces: tuple = ()

        def sensor(self, strike, rng):
            return None

    register_fault_kind(Bias())
    try:
        sc = parse_scenario(
            {"name": "x", "faults": [{"glider": 1, "at_s": 5.0, "kind": "test-vario-bias"}]}
        )
        assert sc.faults[0].kind == "test-vario-bias"
    finally:
        FAULT_KINDS.unregister("test-vario-bias")


@pytest.mark.parametrize(
    ("body", "key", "words"),
    [
        ('[autopilot]\ninner_loop = "ndi"\n', "autopilot.inner_loop", "unknown inner loop 'ndi'"),
        (
            '[[faults]]\nglider = 1\nat_s = 5.0\nkind = "fire"\n',
            "faults.0.kind",
            "unknown fault kind 'fire'",
        ),
    ],
)
def test_unknown_names_in_a_scenario(tmp_path, body, key, words):
    with pytest.raises(InputError) as e:
        parse_scenario({"name": "x", **tomllib.loads(body)}, tmp_path / "s.toml")
    assert e.value.key == key and words in str(e.value)
    scenario = tmp_path / "bad.toml"
    scenario.write_text('name = "bad"\n' + body)
    r = subprocess.run(
        [sys.executable, "-m", "skysurf", "validate", str(scenario)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    registry = INNER_LOOPS if "inner" in key else FAULT_KINDS
    assert key in lines[0] and words in lines[0]
    assert "registered: " + ", ".join(registry.names()) in lines[0]
