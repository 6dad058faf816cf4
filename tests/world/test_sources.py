"""Thermals recurring at ground sources: clustering in the documented proportion, each
source's gaps from its own distribution, and one seed, one field."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from skysurf.config.loader import bundled_scenarios_dir, load_scenario, parse_scenario
from skysurf.config.scenario import source_spawn_config, thermal_spawn_config
from skysurf.seeds import stream
from skysurf.world.thermals import spawn_source_thermals

SIX_H_S = 6 * 3600.0


def _field(seed: int, uniform_frac: float = 0.25):
    sc = parse_scenario(
        {
            "name": "s",
            "thermals": {
                "births": "sources",
                "sources": {
                    "per_km2": 0.5,
                    "period_min_s": 700.0,
                    "period_max_s": 1400.0,
                    "jitter_frac": 0.2,
                    "uniform_frac": uniform_frac,
                },
            },
        }
    )
    return spawn_source_thermals(
        thermal_spawn_config(sc),
        source_spawn_config(sc),
        SIX_H_S,
        stream(seed, "thermal-sources"),
        stream(seed, "thermals"),
    )


def _at_source(thermals, sources):
    where = {(s.x_m, s.y_m): s for s in sources}
    return [(th, where.get((th.x_m, th.y_m))) for th in thermals]


@pytest.mark.parametrize("uniform_frac", [0.25, 0.6])
def test_births_cluster_at_the_sources_in_the_documented_proportion(uniform_frac):
    thermals, sources = _field(2, uniform_frac)
    assert len(sources) == 18  # round(0.5 per km2 * 36 km2)
    born = [th for th in thermals if 0.0 <= th.birth_s < SIX_H_S]
    at = [src for _, src in _at_source(born, sources) if src is not None]
    # expected births: each source 1/P, the uniform share f / (1 - f) of that
    rate_src = sum(1.0 / s.period_s for s in sources) * SIX_H_S
    expected_total = rate_src / (1.0 - uniform_frac)
    assert len(born) == pytest.approx(expected_total, rel=0.1)
    share = len(at) / len(born)
    n = len(born)
    sigma = np.sqrt((1 - uniform_frac) * uniform_frac / n)
    assert abs(share - (1.0 - uniform_frac)) < 4 * sigma + 0.01


def test_each_sources_gaps_follow_its_distribution():
    thermals, sources = _field(3)
    for src in sources:
        births = sorted(th.birth_s for th in thermals if (th.x_m, th.y_m) == (src.x_m, src.y_m))
        gaps = np.diff(births)
        assert len(gaps) >= 12
        lo, hi = 0.8 * src.period_s, 1.2 * src.period_s  # P * U(1 - 0.2, 1 + 0.2)
        assert gaps.min() >= lo and gaps.max() <= hi
        # a uniform gap on [lo, hi]: mean P, standard deviation 0.4 P / sqrt(12)
        sd = 0.4 * src.period_s / np.sqrt(12.0)
        assert abs(gaps.mean() - src.period_s) < 4 * sd / np.sqrt(len(gaps))
        assert gaps.std() == pytest.approx(sd, rel=0.45)
    periods = [s.period_s for s in sources]
    assert min(periods) >= 700.0 and max(periods) <= 1400.0


def test_the_field_is_seeded_and_deterministic():
    a, sa = _field(4)
    b, sb = _field(4)
    c, sc = _field(5)
    assert a == b and sa == sb
    assert a != c and sa != sc
    assert [th.id for th in a] == list(range(1, len(a) + 1))
    assert all(x.birth_s <= y.birth_s for x, y in itertools.pairwise(a))


def test_the_bundled_sources_scenario_matches_its_comment():
    sc = load_scenario(bundled_scenarios_dir() / "sources.toml")
    _, sources = spawn_source_thermals(
        thermal_spawn_config(sc),
        source_spawn_config(sc),
        sc.duration_s,
        stream(sc.seed, "thermal-sources"),
        stream(sc.seed, "thermals"),
    )
    assert len(sources) == 20
    per_h = sum(3600.0 / s.period_s for s in sources) / 0.75
    assert 80.0 < per_h < 110.0  # about the paper's 97.5 births per hour
