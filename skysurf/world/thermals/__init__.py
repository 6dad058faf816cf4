"""Thermal updrafts: models behind one protocol, the common lifecycle, a field and a spawner.

The paper's world (skysurf paper Sec. 3 and 5): each thermal is an updraft centred at a point
that drifts with the horizontal wind, scaled by a lifecycle tau(t) that is piecewise linear
over formation, growing, maturity and fade-off. Thermals are born by a pre-warmed Poisson
process over the region of interest, so the field is already stationary at t = 0.

- :mod:`.model`: the :class:`ThermalModel` protocol and the ``THERMAL_MODELS`` registry;
- :mod:`.gedeon`: the Gedeon updraft, the paper's model and the default (one file per model);
- :mod:`.gaussian`: ArduPilot SITL's Gaussian updraft; :mod:`.allen`: Allen's 2006 model;
- :mod:`.lifecycle`: phases and tau(t), common to every model;
- :mod:`.thermal`: one thermal's parameters;
- :mod:`.field`: the field (live set, lifecycle, drift) and its zero-order hold;
- :mod:`.spawner`: the birth process; :mod:`.sources`: births that recur at ground sources.
"""

# isort: off
# Built-in models register themselves on import; this order is the registry's (Gedeon first).
from skysurf.world.thermals.gedeon import GEDEON, GedeonModel, gedeon_updraft_mps
from skysurf.world.thermals.gaussian import GAUSSIAN, GaussianModel
from skysurf.world.thermals.allen import ALLEN, AllenModel

# isort: on
from skysurf.world.thermals.field import HeldField, ThermalField
from skysurf.world.thermals.lifecycle import (
    PHASE_FRACTIONS,
    ThermalPhase,
    lifecycle_tau,
    thermal_phase,
)
from skysurf.world.thermals.model import (
    THERMAL_MODELS,
    ThermalModel,
    ThermalSite,
    check_thermal_model,
    configure_thermal_model,
    model_spawn_overrides,
    register_thermal_model,
    thermal_model,
)
from skysurf.world.thermals.sources import (
    SourceSpawnConfig,
    ThermalSource,
    draw_sources,
    spawn_source_thermals,
)
from skysurf.world.thermals.spawner import ThermalSpawnConfig, spawn_thermals
from skysurf.world.thermals.thermal import Thermal, mature_thermal

__all__ = [
    "ALLEN",
    "GAUSSIAN",
    "GEDEON",
    "PHASE_FRACTIONS",
    "THERMAL_MODELS",
    "AllenModel",
    "GaussianModel",
    "GedeonModel",
    "HeldField",
    "SourceSpawnConfig",
    "Thermal",
    "ThermalField",
    "ThermalModel",
    "ThermalPhase",
    "ThermalSite",
    "ThermalSource",
    "ThermalSpawnConfig",
    "check_thermal_model",
    "configure_thermal_model",
    "draw_sources",
    "gedeon_updraft_mps",
    "lifecycle_tau",
    "mature_thermal",
    "model_spawn_overrides",
    "register_thermal_model",
    "spawn_source_thermals",
    "spawn_thermals",
    "thermal_model",
    "thermal_phase",
]
