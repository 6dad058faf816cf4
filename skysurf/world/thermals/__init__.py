"""Thermal updrafts: models behind one protocol, the common lifecycle, a field and a spawner.

The paper's world (skysurf paper Sec. 3 and 5): each thermal is an updraft centred at a point
that drifts with the horizontal wind, scaled by a lifecycle tau(t) that is piecewise linear
over formation, growing, maturity and fade-off. Thermals are born by a pre-warmed Poisson
process over the region of interest, so the field is already stationary at t = 0.

- :mod:`.model`: the :class:`ThermalModel` protocol and the ``THERMAL_MODELS`` registry;
- :mod:`.gedeon`: the Gedeon updraft, the paper's model and the default (one file per model);
- :mod:`.lifecycle`: phases and tau(t), common to every model;
- :mod:`.thermal`: one thermal's parameters;
- :mod:`.field`: the field (live set, lifecycle, drift) and its zero-order hold;
- :mod:`.spawner`: the birth process.
"""

# isort: off
# Built-in models register themselves on import; this order is the registry's (Gedeon first).
from skysurf.world.thermals.gedeon import GEDEON, GedeonModel, gedeon_updraft_mps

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
    check_thermal_model,
    register_thermal_model,
    thermal_model,
)
from skysurf.world.thermals.spawner import ThermalSpawnConfig, spawn_thermals
from skysurf.world.thermals.thermal import Thermal, mature_thermal

__all__ = [
    "GEDEON",
    "PHASE_FRACTIONS",
    "THERMAL_MODELS",
    "GedeonModel",
    "HeldField",
    "Thermal",
    "ThermalField",
    "ThermalModel",
    "ThermalPhase",
    "ThermalSpawnConfig",
    "check_thermal_model",
    "gedeon_updraft_mps",
    "lifecycle_tau",
    "mature_thermal",
    "register_thermal_model",
    "spawn_thermals",
    "thermal_model",
    "thermal_phase",
]
