"""The spatial index finds exactly the pairs that all-pairs finds, and the loop's pairings
(radio components, separation and footprint monitors) are the same through either path."""

from __future__ import annotations

import numpy as np
import pytest

from skysurf import spatial
from skysurf.sensors import radio
from skysurf.sim import monitors
from skysurf.spatial import pairs_within


def _clouds():
    rng = np.random.default_rng(7)
    for n in (2, 5, 8, 13, 48, 120):
        for side in (500.0, 5000.0, 20000.0):
            pts = rng.uniform(0.0, side, size=(n, 3))
            pts[:, 2] = rng.uniform(200.0, 1000.0, size=n)
            yield [tuple(p) for p in pts.tolist()]
    grid = [(100.0 * i, 100.0 * j, 500.0) for i in range(8) for j in range(8)]
    yield grid  # many pairs exactly at the radius (100 m)
    yield [(0.0, 0.0, 500.0)] * 10  # everyone at one point


@pytest.mark.parametrize("radius_m", [0.0, 30.0, 100.0, 1500.0, 4000.0])
def test_index_finds_the_same_pairs_as_all_pairs(radius_m):
    for pts in _clouds():
        direct = pairs_within(pts, radius_m, index=False)
        assert pairs_within(pts, radius_m, index=True) == direct
        n = len(pts)
        brute = [
            (i, j)
            for i in range(n)
            for j in range(i + 1, n)
            if sum((a - b) ** 2 for a, b in zip(pts[i], pts[j], strict=True)) <= radius_m**2
        ]
        assert direct == brute


def test_two_d_points_and_degenerate_radii():
    pts = [(0.0, 0.0), (3.0, 4.0), (10.0, 0.0)] * 4
    assert pairs_within(pts, 5.0, index=True) == pairs_within(pts, 5.0, index=False)
    assert (0, 1) in pairs_within(pts, 5.0)
    assert pairs_within(pts, float("nan")) == [] and pairs_within(pts, -1.0) == []
    assert len(pairs_within(pts, float("inf"), index=True)) == 12 * 11 // 2


class _Recorder:
    def __init__(self):
        self.events = []

    def event(self, t_s, glider, kind, reason=""):
        self.events.append((t_s, glider, kind, reason))


def _fleet_tracks(n: int, ticks: int) -> np.ndarray:
    """Gliders on random walks, tight enough that encounters open and close."""
    rng = np.random.default_rng(n)
    pos = rng.uniform(0.0, 60.0 * np.sqrt(n), size=(n, 3))
    pos[:, 2] = 500.0
    out = [pos.copy()]
    for _ in range(ticks):
        pos = pos + rng.normal(0.0, 25.0, size=pos.shape) * [1.0, 1.0, 0.2]
        out.append(pos.copy())
    return np.asarray(out)


def _monitor_run(tracks: np.ndarray, retire_at: int) -> tuple:
    rec = _Recorder()
    sep = monitors.SeparationMonitor(r_safe_m=30.0, recorder=rec)
    cons = monitors.ConstraintMonitor(bank_max_rad=0.6)
    labels = []
    for k, frame in enumerate(tracks):
        idx = [i for i in range(len(frame)) if not (k >= retire_at and i == 3)]
        pts = [(i, tuple(frame[i])) for i in idx]
        sep.observe(pts, 0.1 * k)
        labels.append(radio.components([p for _, p in pts], 300.0))
        states = [_State(*frame[i]) for i in idx]
        cons.observe(states, labels[-1], [40.0] * len(idx))
    sep.close()
    return rec.events, sep.min_separation_m, sep.encounters, labels, cons.overlap


class _State:
    def __init__(self, x, y, z):
        self.x_m, self.y_m, self.alt_m = x, y, z
        self.tas_mps, self.r_radps = 10.0, 0.0


@pytest.mark.parametrize("n", [12, 48])
def test_monitors_and_radio_are_the_same_through_the_index(monkeypatch, n):
    tracks = _fleet_tracks(n, 300)
    indexed = _monitor_run(tracks, retire_at=150)
    for module in (spatial, monitors):
        monkeypatch.setattr(module, "INDEX_FROM", 10**9)  # all-pairs everywhere
    direct = _monitor_run(tracks, retire_at=150)
    assert indexed[2] > 0  # there were encounters to find
    assert indexed == direct
