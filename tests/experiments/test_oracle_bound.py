"""The oracle is the bound: on a short campaign no other strategy uses lift better.

What the oracle bounds is lift use, so the test compares what lift use buys: thermal-climb
minutes (more is better) and motor minutes (less is better) per glider, for every strategy
against the oracle flying the same gliders in the same world (scenarios/quick.toml: 2 km x 2 km
at the paper's densities, 15 min, 2 gliders, seed 3: 7 runs). Targets are not bounded by it:
circling covers less ground.

One seed, the one with the most lift to use, keeps the test's cost down (issue "One house": CI
near 5 min). Measured at the commit that cut seed 1: on seed 3 the oracle climbed 7.6 min and
used no motor, every other strategy climbed at most 0.2 min and used at least 0.8 min of motor;
seed 1 gave the same verdict (oracle 5.3 min, the others at most 1.0). Seed 2 tests nothing:
in its 15 min nobody climbs, the oracle included. (Until 2026-12-25 the fixture asked for
``parse_seeds("3")``, which is three seeds, 1 to 3: 21 runs, about 150 CPU-s; ``"3-3"`` is
seed 3 alone.)
"""

from __future__ import annotations

from pathlib import Path

import pytest

from skysurf.experiments import (
    CampaignSpec,
    parse_fleet,
    parse_seeds,
    parse_strategies,
    run_campaign,
)
from skysurf.experiments.tables import load_campaign

QUICK = Path(__file__).resolve().parents[2] / "scenarios" / "quick.toml"


@pytest.fixture(scope="module")
def per_strategy(tmp_path_factory):
    out = tmp_path_factory.mktemp("oracle") / "c"
    spec = CampaignSpec(
        QUICK, parse_fleet("2"), parse_strategies("all,oracle"), parse_seeds("3-3"), 0.25, out
    )
    result = run_campaign(spec, executor="process", workers=2, progress=False)
    assert result.ok
    runs, gliders = load_campaign(out)
    assert set(runs[runs.reads_truth].strategy) == {"oracle"}  # flagged, and only it
    gliders = gliders.assign(
        climb_min=gliders.thermal_climb_s / 60.0, motor_min=gliders.engine_s / 60.0
    )
    return gliders.groupby("strategy")[["climb_min", "motor_min"]].mean()


def test_the_oracle_climbs_in_lift_and_needs_the_motor_least(per_strategy):
    oracle = per_strategy.loc["oracle"]
    others = per_strategy.drop(index="oracle")
    assert len(others) == 6  # the paper's five and the flock
    assert oracle.climb_min > 0.5  # there was lift to use: the comparison is not vacuous
    assert (others.climb_min <= oracle.climb_min).all(), per_strategy
    assert (others.motor_min >= oracle.motor_min).all(), per_strategy
