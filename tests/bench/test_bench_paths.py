"""The path benchmark: metrics on hand-built paths, seeded instances and OMPL plans, the
configuration's errors, and a tiny benchmark through the CLI."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from skysurf.bench.config import BenchPathsConfig
from skysurf.bench.instances import make_instance
from skysurf.bench.metrics import (
    GliderResult,
    cut_at_region,
    summarise,
    violation_lengths,
)
from skysurf.bench.ompl_planners import slice_schedule
from skysurf.bench.runner import run_instance, timed_conflict_obstacles
from skysurf.errors import InputError
from skysurf.planning.hwh import TimedPath
from skysurf.world.nofly import NoFlyZones, random_irregular_zones

SCENARIO = Path(__file__).resolve().parents[2] / "scenarios" / "bench_paths.toml"


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "skysurf", *args], capture_output=True, text=True, timeout=300
    )


def _path(points, speed=10.0) -> TimedPath:
    p = np.asarray(points, dtype=float)
    return TimedPath.from_xyz(np.column_stack([p, np.full(len(p), 300.0)]), speed)


# ----------------------------------------------------------------------------- metrics


def test_cut_at_region():
    xy, ok = cut_at_region([[0, 0], [0, 1000]], (0, 1000), 100.0)
    assert ok
    np.testing.assert_allclose(xy[-1], [0, 900])
    xy, ok = cut_at_region([[0, 0], [0, 500]], (0, 1000), 100.0)
    assert not ok and len(xy) == 2
    # a path that ends on the rim, a rounding error inside (Extended-RRT's steering does that)
    end = np.array([60.0, 80.0]) * (1.0 - 4e-15)  # the old code found no entry here
    xy, ok = cut_at_region([[600.0, 800.0], end], (0.0, 0.0), 100.0)
    assert ok and np.hypot(*xy[-1]) == pytest.approx(100.0)


def test_zone_violation_is_the_length_inside():
    zones = NoFlyZones([[(-50, 400), (50, 400), (50, 500), (-50, 500)]])
    z, s, a = violation_lengths(_path([[0, 0], [0, 1000]]), zones, [], 30.0)
    assert z == pytest.approx(100.0, abs=1.0)
    assert s == 0.0 and a == pytest.approx(z)


def test_separation_violation_of_crossing_paths():
    # same speed, same start time, both 500 m from the crossing: d = sqrt(2) |500 - s|
    a = _path([[-500, 0], [500, 0]])
    b = _path([[0, -500], [0, 500]])
    _, s, _ = violation_lengths(a, None, [b], 30.0)
    assert s == pytest.approx(2 * 30.0 / math.sqrt(2), abs=1.5)
    # b starts later (it is offset in time by 20 s at 10 m/s = 200 m): no conflict
    late = TimedPath(b.t_s + 20.0, b.xyz_m)
    assert violation_lengths(a, None, [late], 30.0)[1] == 0.0
    # a glider that has arrived is gone: b ends before the crossing time
    short = _path([[0, -500], [0, -100]])
    assert violation_lengths(a, None, [short], 30.0)[1] == 0.0


def test_repair_obstacles_cover_the_conflict():
    a = _path([[-500, 0], [500, 0]])
    b = _path([[0, -500], [0, 500]])
    obs = timed_conflict_obstacles(b, [a], 30.0)
    assert len(obs) == 1 and obs[0].contains(__import__("shapely").Point(0, 0))
    assert timed_conflict_obstacles(b, [TimedPath(a.t_s + 30.0, a.xyz_m)], 30.0) == []


def test_summary_of_hand_built_results():
    rs = [
        GliderResult("X", 0, 1, True, 1000.0, 0.0, 0.0, 0.0, 0.5, 0.1, 0.4),
        GliderResult("X", 0, 2, True, 3000.0, 30.0, 0.0, 30.0, 0.7, 0.2, math.nan),
        GliderResult("X", 0, 3, False, math.nan, 0.0, 0.0, 0.0, 1.0),
    ]
    (s,) = summarise(rs, ["X"], anytime=["X"])
    assert s.success_pct == pytest.approx(200 / 3)
    assert s.feasible_pct == pytest.approx(100 / 3)
    assert s.mean_length_m == pytest.approx(2000.0)
    assert s.violation_pct == pytest.approx(100 * 30 / 4000)
    assert s.mean_time_to_hwh_s == pytest.approx(0.4) and s.reached_hwh == "1/3"


def test_slices_sum_to_the_budget():
    sl = slice_schedule(1.0)
    assert sum(sl) == pytest.approx(1.0) and sl[0] == 0.002 and max(sl) == 0.05


# ----------------------------------------------------------------------------- instances, OMPL


def test_instances_are_seeded_and_independent():
    cfg = BenchPathsConfig()
    a = make_instance(cfg, 3, random_irregular_zones)
    b = make_instance(cfg, 3, random_irregular_zones)
    c = make_instance(BenchPathsConfig(seed=2), 3, random_irregular_zones)
    np.testing.assert_array_equal(a.starts_xyz, b.starts_xyz)
    assert all(
        p.equals_exact(q, 0) for p, q in zip(a.zones.polygons, b.zones.polygons, strict=True)
    )
    assert a.seed == b.seed != c.seed
    assert len(a.zones) == 10 and a.gliders == 3
    for s, box in zip(a.starts_xyz, cfg.takeoff_zones_m, strict=True):
        assert box[0] <= s[0] <= box[2] and box[1] <= s[1] <= box[3]


def test_ompl_first_solution_planners_are_reproducible_and_safe():
    cfg = BenchPathsConfig(budget_s=0.5, planners=("HwH", "RRT", "LazyRRT", "ExtendedRRT"))
    inst = make_instance(cfg, 0, random_irregular_zones)
    one = run_instance(cfg, inst, planners=("RRT", "LazyRRT", "ExtendedRRT"))
    two = run_instance(cfg, inst, planners=("RRT", "LazyRRT", "ExtendedRRT"))
    for name, paths in one.paths.items():
        for p, q in zip(paths, two.paths[name], strict=True):
            np.testing.assert_array_equal(p, q)  # seeded from the instance
    for r in one.results:
        assert r.reached and r.zone_violation_m == 0.0, r


# ----------------------------------------------------------------------------- config and CLI


def _scenario(tmp_path: Path, bench: str) -> Path:
    body = SCENARIO.read_text(encoding="utf-8").split("\n[bench_paths]\n")[0] + "\n"
    p = tmp_path / "bench.toml"
    p.write_text(body + bench, encoding="utf-8")
    return p


def test_bad_bench_keys_are_input_errors(tmp_path):
    from skysurf.experiments.bench_paths import load_bench_config

    with pytest.raises(InputError) as e:
        load_bench_config(_scenario(tmp_path, "[bench_paths]\nzonez = 3\n"))
    assert e.value.key == "bench_paths.zonez"
    with pytest.raises(InputError) as e:
        load_bench_config(_scenario(tmp_path, "[bench_paths]\ngliders = 4\n"))
    assert "take" in str(e.value)
    with pytest.raises(InputError):
        load_bench_config(_scenario(tmp_path, '[bench_paths]\nplanners = ["RRT", "A*"]\n'))
    bad = _cli("bench-paths", str(_scenario(tmp_path, "[bench_paths]\nbudget_s = -1\n")))
    err = bad.stderr.strip().splitlines()
    assert bad.returncode == 2 and len(err) == 1 and "bench_paths.budget_s" in err[0]


def test_tiny_benchmark_through_the_cli(tmp_path):
    scen = _scenario(
        tmp_path,
        "[bench_paths]\nbudget_s = 0.05\nrepair_rounds = 1\n"
        'planners = ["HwH", "RRTConnect", "RRTstar", "LazyRRT", "NSGA3"]\n'
        "[bench_paths.heuristics]\npop_size = 8\ngenerations = 3\nwaypoints = 4\n",
    )
    out = tmp_path / "out"
    run = _cli("bench-paths", str(scen), "--instances", "2", "--seed", "4", "--out", str(out))
    assert run.returncode == 0, run.stderr
    for name in ("results.csv", "table.csv", "table.md", "paths.png", "summary.json"):
        assert (out / name).is_file(), name
    doc = json.loads((out / "summary.json").read_text())
    assert doc["instances"] == 2 and doc["seed"] == 4
    rows = {r["planner"]: r for r in doc["planners"]}
    assert set(rows) == {"HwH", "RRTConnect", "RRTstar", "LazyRRT", "NSGA3"}
    assert rows["HwH"]["success_pct"] == 100.0 and rows["HwH"]["violation_pct"] == 0.0
    assert rows["HwH"]["paths"] == 6
    table = (out / "table.md").read_text()
    assert "| HwH |" in table and "Prioritised planning" in table
    assert "acceptance" in run.stdout and "outputs:" in run.stdout
