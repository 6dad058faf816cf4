"""skysurf.sensors: world truth -> what a glider may know.

The sensors are the only brain-side code allowed to read the world; their outputs are small
frozen dataclasses. The camera reads a ``TargetField`` handed to it by ``sim/`` (this package
does not import ``skysurf.world`` at run time); the vario reads only the glider's own state.
Every state a brain reads passes through its glider's :class:`StateSensor` (``sensed.py``,
the sensed-state layer), where sensor noise and faults are applied.
"""

from skysurf.sensors.camera import Camera, CameraObservation, footprint_radius_m
from skysurf.sensors.sensed import SensorModel, StateSensor
from skysurf.sensors.vario import (
    LiftDetector,
    LiftReading,
    TotalEnergyVario,
    VarioReading,
    energy_accel_mps2,
    energy_height_m,
    energy_rate_mps,
)

__all__ = [
    "Camera",
    "CameraObservation",
    "LiftDetector",
    "LiftReading",
    "SensorModel",
    "StateSensor",
    "TotalEnergyVario",
    "VarioReading",
    "energy_accel_mps2",
    "energy_height_m",
    "energy_rate_mps",
    "footprint_radius_m",
]
