"""The loop's fast field paths equal the vectorised field (culling is exact in practice)."""

from __future__ import annotations

import numpy as np
import pytest

from skysurf.world.thermals import ThermalField, ThermalSpawnConfig, spawn_thermals


@pytest.mark.parametrize("wind", [(0.0, 0.0), (1.5, -0.7)])
def test_scalar_and_culled_paths_match_vectorised(wind):
    thermals = spawn_thermals(ThermalSpawnConfig(), 6 * 3600.0, np.random.default_rng(3))
    field = ThermalField(thermals, wind)
    rng = np.random.default_rng(0)
    for _ in range(2000):
        x, y, t = rng.uniform(0, 6000), rng.uniform(0, 6000), rng.uniform(0, 21600)
        ref = field.updraft_mps([x], [y], t)[0]
        assert field.updraft_at_mps(x, y, t) == pytest.approx(ref, abs=1e-10)
        rows = field.near_rows(x, y, t, margin_m=10.0)
        assert field.updraft_rows_mps(rows, x, y, t) == pytest.approx(ref, abs=1e-10)
    # near a core the culled set is not empty and carries the lift
    th = field.live(1000.0)[0]
    cx, cy = th.centre_at(1000.0, wind)
    assert field.near_rows(cx, cy, 1000.0, 0.0)
    assert field.updraft_rows_mps(field.near_rows(cx, cy, 1000.0, 0.0), cx, cy, 1000.0) > 0.0
