"""skysurf.config: the scenario schema (pydantic, unknown keys rejected) and its loading."""

from skysurf.config.loader import (
    bundled_scenarios_dir,
    default_scenario,
    dump_scenario,
    load_scenario,
    parse_scenario,
    resolve_aircraft_folder,
    scenario_with,
)
from skysurf.config.scenario import (
    Scenario,
    StartSpec,
    fixed_thermals,
    glider_starts,
    thermal_spawn_config,
)

__all__ = [
    "Scenario",
    "StartSpec",
    "bundled_scenarios_dir",
    "default_scenario",
    "dump_scenario",
    "fixed_thermals",
    "glider_starts",
    "load_scenario",
    "parse_scenario",
    "resolve_aircraft_folder",
    "scenario_with",
    "thermal_spawn_config",
]
