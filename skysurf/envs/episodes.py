"""The scenario of one episode: the configured scenario with the episode's seed, and for a
thermal episode (skysurf/Thermal-v0) one glider placed near a mature thermal drawn from that
seed's own keyed stream ("envs/thermal"), so that held-out seeds are held-out thermals."""

from __future__ import annotations

import math
from pathlib import Path

from skysurf.config.loader import bundled_scenarios_dir, load_scenario, parse_scenario
from skysurf.seeds import stream

__all__ = ["THERMAL_DURATION_S", "base_scenario", "episode_scenario"]

THERMAL_DURATION_S = 90.0  # a thermal episode: long enough for a few turns


def base_scenario(cfg):
    """The configured scenario and its path (the bundled one_thermal.toml for thermal
    episodes, quick.toml otherwise, unless one is given)."""
    if cfg.scenario is not None:
        path = Path(cfg.scenario)
    else:
        name = "one_thermal.toml" if cfg.thermal_episode else "quick.toml"
        path = bundled_scenarios_dir() / name
    return load_scenario(path), path


def episode_scenario(base, path, cfg, seed: int):
    """The scenario flown in an episode with this seed."""
    data = base.model_dump()
    data["seed"] = int(seed)
    if cfg.gliders is not None:
        data["gliders"]["count"] = cfg.gliders
    if cfg.strategy is not None:
        data["strategy"] = cfg.strategy
    duration_s = cfg.duration_s
    if cfg.thermal_episode:
        duration_s = duration_s or THERMAL_DURATION_S
        _thermal_episode(data, seed)
    if duration_s is not None:
        data["duration_h"] = duration_s / 3600.0
    return parse_scenario(data, path)


def _thermal_episode(data: dict, seed: int) -> None:
    """One glider 30-90 m from the core of a mature thermal (radius 70-110 m, core 2-4 m/s)
    at the region's centre, on a random heading; no other thermals, no targets."""
    rng = stream(seed, "envs/thermal")
    (x0, y0), (x1, y1) = data["region"]["polygon_m"][0], data["region"]["polygon_m"][2]
    cx, cy = (x0 + x1) / 2.0, (y0 + y1) / 2.0
    radius, core = float(rng.uniform(70.0, 110.0)), float(rng.uniform(2.0, 4.0))
    d, bearing = float(rng.uniform(30.0, 90.0)), float(rng.uniform(0.0, 2.0 * math.pi))
    heading_deg = float(rng.uniform(0.0, 360.0))
    data["gliders"]["count"] = 1
    data["gliders"]["start"] = [
        {
            "x_m": cx + d * math.sin(bearing),
            "y_m": cy + d * math.cos(bearing),
            "heading_deg": heading_deg,
        }
    ]
    data["thermals"]["enabled"] = True
    data["thermals"]["rate_per_km2_h"] = 0.0
    data["thermals"]["fixed"] = [
        {"x_m": cx, "y_m": cy, "radius_m": radius, "core_mps": core, "mature": True}
    ]
    data["targets"]["enabled"] = False
