"""Unit and determinism tests of skysurf.world.targets (simulated time only)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from numpy.testing import assert_array_equal

from skysurf.world.targets import Target, TargetField, TargetSpawnConfig, spawn_targets

SIX_HOURS_S = 6 * 3600.0
SEEDS = [0, 1, 2, 3, 7, 42]


@pytest.fixture(scope="module")
def paper_fields() -> dict[int, list[Target]]:
    cfg = TargetSpawnConfig()
    return {s: spawn_targets(cfg, SIX_HOURS_S, np.random.default_rng(s)) for s in SEEDS}


# --------------------------------------------------------------------------------------------
# Target and config
# --------------------------------------------------------------------------------------------


def test_target_life_interval() -> None:
    tg = Target(id=1, x_m=10.0, y_m=20.0, birth_s=100.0, life_s=50.0)
    assert tg.death_s == 150.0
    assert not tg.is_alive(99.999)
    assert tg.is_alive(100.0)
    assert tg.is_alive(149.999)
    assert not tg.is_alive(150.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        tg.x_m = 0.0  # type: ignore[misc]


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"life_s": 0.0}, "life_s"),
        ({"life_s": -1.0}, "life_s"),
        ({"x_m": math.nan}, "x_m"),
        ({"birth_s": math.inf}, "birth_s"),
    ],
)
def test_target_validation(kwargs: dict, field: str) -> None:
    base = {"id": 1, "x_m": 0.0, "y_m": 0.0, "birth_s": 0.0, "life_s": 10.0}
    with pytest.raises(ValueError, match=field):
        Target(**(base | kwargs))


def test_paper_rate_gives_1790_and_85_alive() -> None:
    cfg = TargetSpawnConfig()
    assert cfg.rate_per_km2_h == pytest.approx(7.89, abs=0.01)
    assert cfg.area_km2 == pytest.approx(36.0)
    assert cfg.expected_count(SIX_HOURS_S) == pytest.approx(1790.0)
    assert cfg.mean_alive == pytest.approx(85.2, abs=0.1)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"x_min_m": 10.0, "x_max_m": 10.0}, "x_min_m"),
        ({"y_min_m": 5.0, "y_max_m": 0.0}, "y_min_m"),
        ({"life_min_s": 0.0}, "life_min_s"),
        ({"life_min_s": 2000.0}, "life_min_s"),
        ({"rate_per_km2_h": -1.0}, "rate_per_km2_h"),
        ({"life_max_s": math.nan}, "life_max_s"),
        ({"x_max_m": "wide"}, "x_max_m"),
    ],
)
def test_config_validation_names_the_field(kwargs: dict, field: str) -> None:
    with pytest.raises(ValueError, match=field):
        TargetSpawnConfig(**kwargs)


# --------------------------------------------------------------------------------------------
# Spawner
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("seed", SEEDS)
def test_spawn_count_lives_and_region(paper_fields: dict, seed: int) -> None:
    cfg = TargetSpawnConfig()
    targets = paper_fields[seed]
    assert abs(len(targets) - 1790) <= 0.15 * 1790
    assert [tg.id for tg in targets] == list(range(1, len(targets) + 1))
    births = np.array([tg.birth_s for tg in targets])
    lives = np.array([tg.life_s for tg in targets])
    assert np.all(np.diff(births) >= 0.0)  # ids in birth order
    assert np.all((lives >= cfg.life_min_s) & (lives <= cfg.life_max_s))
    assert np.all(births >= -cfg.life_max_s) and np.all(births <= SIX_HOURS_S)
    assert np.all(births + lives > 0.0)  # every kept target overlaps [0, T]
    xs = np.array([tg.x_m for tg in targets])
    ys = np.array([tg.y_m for tg in targets])
    assert np.all((xs >= cfg.x_min_m) & (xs <= cfg.x_max_m))
    assert np.all((ys >= cfg.y_min_m) & (ys <= cfg.y_max_m))


def test_spawn_alive_on_average(paper_fields: dict) -> None:
    means = []
    for targets in paper_fields.values():
        field = TargetField(targets)
        means.append(np.mean([field.n_alive(t) for t in np.arange(0.0, SIX_HOURS_S, 10.0)]))
        assert 75.0 <= means[-1] <= 95.0
    assert 80.0 <= np.mean(means) <= 92.0
    # stationary from t = 0: the pre-warm fills the field before the mission starts
    field = TargetField(paper_fields[SEEDS[0]])
    assert field.n_alive(0.0) > 60


def test_spawn_is_deterministic_per_seed() -> None:
    cfg = TargetSpawnConfig()
    a = spawn_targets(cfg, 3600.0, np.random.default_rng(5))
    b = spawn_targets(cfg, 3600.0, np.random.default_rng(5))
    c = spawn_targets(cfg, 3600.0, np.random.default_rng(6))
    assert a == b
    assert a != c


def test_spawn_arguments() -> None:
    cfg = TargetSpawnConfig()
    with pytest.raises(TypeError):
        spawn_targets(cfg, 3600.0, 5)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="duration_s"):
        spawn_targets(cfg, 0.0, np.random.default_rng(0))
    assert (
        spawn_targets(
            dataclasses.replace(cfg, rate_per_km2_h=0.0), 3600.0, np.random.default_rng(0)
        )
        == []
    )


# --------------------------------------------------------------------------------------------
# Field
# --------------------------------------------------------------------------------------------


def test_field_sorts_by_birth_and_rejects_duplicate_ids() -> None:
    a = Target(1, 0.0, 0.0, 50.0, 10.0)
    b = Target(2, 5.0, 5.0, 10.0, 10.0)
    field = TargetField([a, b])
    assert field.targets == (b, a)
    assert_array_equal(field.ids, [2, 1])
    assert len(field) == 2
    with pytest.raises(ValueError, match="unique"):
        TargetField([a, dataclasses.replace(b, id=1)])


def test_alive_mask_and_live() -> None:
    targets = [Target(1, 0.0, 0.0, 0.0, 10.0), Target(2, 0.0, 0.0, 5.0, 10.0)]
    field = TargetField(targets)
    assert_array_equal(field.alive_mask(-1.0), [False, False])
    assert_array_equal(field.alive_mask(0.0), [True, False])
    assert_array_equal(field.alive_mask(7.0), [True, True])
    assert_array_equal(field.alive_mask(10.0), [False, True])
    assert_array_equal(field.alive_mask(15.0), [False, False])
    assert field.live(7.0) == targets
    assert field.n_alive(12.0) == 1


def test_within_is_inclusive_and_ignores_the_dead() -> None:
    field = TargetField([Target(1, 3.0, 4.0, 0.0, 10.0), Target(2, 1.0, 0.0, 20.0, 10.0)])
    assert_array_equal(field.within(0.0, 0.0, 5.0, 1.0), [1])  # distance exactly 5
    assert_array_equal(field.within(0.0, 0.0, 4.999, 1.0), [])
    assert_array_equal(field.within(0.0, 0.0, 100.0, 25.0), [2])
    assert_array_equal(field.within(0.0, 0.0, -1.0, 1.0), [])
    assert field.within(0.0, 0.0, 5.0, 1.0).dtype == np.int64
    assert_array_equal(TargetField([]).within(0.0, 0.0, 5.0, 1.0), [])


def test_within_equals_brute_force(paper_fields: dict) -> None:
    field = TargetField(paper_fields[SEEDS[1]])
    rng = np.random.default_rng(123)
    # times out of order on purpose, to exercise the cache going back and forth
    times = np.concatenate([np.arange(0.0, 1200.0, 1.0), rng.uniform(0.0, SIX_HOURS_S, 300)])
    for t_s in times:
        x, y = rng.uniform(-200.0, 6200.0, 2)
        r = rng.uniform(0.0, 900.0)
        got = field.within(float(x), float(y), float(r), float(t_s)).tolist()
        brute = [
            tg.id
            for tg in field.targets
            if tg.birth_s <= t_s < tg.death_s and math.hypot(tg.x_m - x, tg.y_m - y) <= r
        ]
        assert got == brute
        assert got == field.within_scalar(float(x), float(y), float(r), float(t_s))


def test_field_arrays_are_read_only() -> None:
    field = TargetField([Target(1, 0.0, 0.0, 0.0, 10.0)])
    with pytest.raises(ValueError):
        field.x_m[0] = 1.0
