"""skysurf.maps: what a glider remembers of the region (never imports skysurf.world).

- :mod:`skysurf.maps.lift`: the feature lift map M_lift with the linear decay of Eq. decay.
- :mod:`skysurf.maps.grids`: the grid helper, the lift-probability grid, the mission map
  (targets, target likelihood, idleness), the priority map and the roulette wheel.
"""

from skysurf.maps.grids import (
    Grid,
    LiftProbabilityGrid,
    MissionMap,
    TargetRecord,
    priority_map,
    roulette_select,
)
from skysurf.maps.lift import LiftFeature, LiftMap, decay_weight

__all__ = [
    "Grid",
    "LiftFeature",
    "LiftMap",
    "LiftProbabilityGrid",
    "MissionMap",
    "TargetRecord",
    "decay_weight",
    "priority_map",
    "roulette_select",
]
