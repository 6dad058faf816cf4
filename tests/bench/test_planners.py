"""The benchmark-planner extension point: every registered planner answers
``plan(problem, budget_s, seed)`` and passes the conformance check; a planner registered from
outside runs in the benchmark; unknown names give one line listing the planners, exit 2."""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from skysurf.bench.config import BenchPathsConfig
from skysurf.bench.instances import make_instance
from skysurf.bench.planners import (
    PLANNERS,
    anytime_planners,
    check_planner_plans,
    register_planner,
)
from skysurf.bench.problem import PlanOutcome, PlanProblem
from skysurf.bench.runner import plan_problem, run_instance
from skysurf.errors import InputError
from skysurf.registry import RegistrationError
from skysurf.world.nofly import NoFlyZones, random_irregular_zones

SCENARIO = Path(__file__).resolve().parents[2] / "scenarios" / "bench_paths.toml"
SMALL = BenchPathsConfig(heuristics={"pop_size": 8, "generations": 8, "waypoints": 4})


@pytest.mark.parametrize("name", PLANNERS.names())
def test_every_registered_planner_conforms(name):
    check_planner_plans(PLANNERS[name], NoFlyZones, budget_s=0.2, cfg=SMALL)


def test_the_table_order_and_the_flags():
    names = PLANNERS.names()
    assert names[:2] == ("HwH", "HwH_local")  # HwH first: the others are timed against it
    assert anytime_planners() == {"RRTstar", "InformedRRTstar", "BITstar"}
    assert BenchPathsConfig().planners == names
    ompl = PLANNERS["RRT"]
    assert ompl.fresh_process and not ompl.native_separation  # the runner repairs it
    assert PLANNERS["NSGA3"].native_separation and PLANNERS["HwH"].native_separation


def test_plan_problem_is_frozen_and_carries_the_earlier_gliders():
    inst = make_instance(BenchPathsConfig(), 0, random_irregular_zones)
    p = plan_problem(BenchPathsConfig(), inst, 1, [])
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.alt_m = 1.0  # type: ignore[misc]
    assert p.others == () and p.bank_max_rad == pytest.approx(math.radians(30.0))
    np.testing.assert_array_equal(p.start_xyz_m, inst.starts_xyz[1])


@dataclasses.dataclass(frozen=True)
class _Straight:
    """A planner defined in a test: the straight line to the goal's centre."""

    name: str = "test-straight"
    native_separation: bool = True
    fresh_process: bool = False
    anytime: bool = False

    def configured(self, cfg):
        return self

    def plan(self, problem: PlanProblem, budget_s: float, seed: int) -> PlanOutcome:
        xyz = np.array([problem.start_xyz_m, problem.goal_xyz_m], dtype=float)
        return PlanOutcome(xyz, True, True, 0.0, 0.0)


@pytest.fixture
def straight():
    planner = register_planner(_Straight())
    yield planner
    PLANNERS.unregister(planner.name)


def test_a_registered_planner_runs_in_the_benchmark(straight):
    cfg = BenchPathsConfig(planners=("HwH", "test-straight"))
    inst = make_instance(cfg, 0, random_irregular_zones)
    run = run_instance(cfg, inst)
    rows = [r for r in run.results if r.planner == "test-straight"]
    assert len(rows) == inst.gliders and all(r.reached for r in rows)
    d = np.hypot(*(inst.destination_xyz[:2] - inst.starts_xyz[0, :2]))
    assert rows[0].length_m == pytest.approx(d, abs=1e-6)
    # ten zones in the sub-area across the way: a straight line flies through some of them
    assert sum(r.zone_violation_m for r in rows) > 0.0


def test_a_planner_without_the_flags_is_refused():
    @dataclasses.dataclass(frozen=True)
    class NoFlags:
        name: str = "test-noflags"

        def configured(self, cfg):
            return self

        def plan(self, problem, budget_s, seed):
            raise AssertionError

    with pytest.raises(RegistrationError, match="test-noflags"):
        register_planner(NoFlags())
    assert "test-noflags" not in PLANNERS


def _scenario(tmp_path: Path, bench: str) -> Path:
    body = SCENARIO.read_text(encoding="utf-8").split("\n[bench_paths]\n")[0] + "\n"
    p = tmp_path / "bench.toml"
    p.write_text(body + bench, encoding="utf-8")
    return p


def _one_line(*args: str) -> str:
    r = subprocess.run(
        [sys.executable, "-m", "skysurf", *args], capture_output=True, text=True, timeout=300
    )
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    return lines[0]


def test_unknown_planner_in_the_section_names_the_key_and_the_planners(tmp_path):
    from skysurf.experiments.bench_paths import load_bench_config

    with pytest.raises(InputError) as e:
        load_bench_config(_scenario(tmp_path, '[bench_paths]\nplanners = ["RRT", "A*"]\n'))
    assert e.value.key == "bench_paths.planners"
    assert "unknown planner 'A*'; registered: " + ", ".join(PLANNERS.names()) in str(e.value)


def test_unknown_planner_through_the_cli_is_one_line_exit_2(tmp_path):
    scen = _scenario(tmp_path, "[bench_paths]\ninstances = 1\n")
    line = _one_line("bench-paths", str(scen), "--planners", "HwH,Astar", "--out", str(tmp_path))
    assert "bench_paths.planners" in line and "unknown planner 'Astar'" in line
    assert "registered: " + ", ".join(PLANNERS.names()) in line
