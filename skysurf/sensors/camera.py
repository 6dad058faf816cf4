"""The downward camera: which targets a glider sees (Alg. 1 ID_target, Eq. F1 d_tij).

A target is seen when its ground distance to the glider is at most the footprint radius
z tan(theta/2), with z the glider's height above ground and theta the full cone angle of
the camera (the paper never gives theta; default 60 deg, the
airframe's ``[camera] fov_deg``). The camera is one of the sensors, the only brain-side code
that reads the world; what it returns is a small frozen ``CameraObservation``.

Units: metres (x east, y north, height above ground), seconds, degrees for the field of view.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from skysurf.units import RAD_PER_DEG

if TYPE_CHECKING:  # the field is only read through its methods: no runtime world import
    from skysurf.world.targets import TargetField

__all__ = ["Camera", "CameraObservation", "footprint_radius_m"]


def _check_fov(owner: str, fov_deg: float) -> None:
    try:
        ok = math.isfinite(float(fov_deg)) and 0.0 < float(fov_deg) < 180.0
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise ValueError(f"{owner}: fov_deg must be in (0, 180) degrees, got {fov_deg!r}")


def footprint_radius_m(alt_agl_m: ArrayLike, fov_deg: float) -> float | np.ndarray:
    """Ground radius (m) seen by a downward camera of full cone angle ``fov_deg`` (deg) at
    height ``alt_agl_m`` (m above ground): max(0, z) tan(theta/2). A float for a scalar
    height, an array for an array of heights."""
    _check_fov("footprint_radius_m", fov_deg)
    k = math.tan(0.5 * float(fov_deg) * RAD_PER_DEG)
    if np.ndim(alt_agl_m) == 0:
        return max(0.0, float(alt_agl_m)) * k  # type: ignore[arg-type]
    return np.maximum(np.asarray(alt_agl_m, dtype=float), 0.0) * k


@dataclass(frozen=True, slots=True)
class CameraObservation:
    """What one camera frame shows: the targets inside the footprint at ``t_s``.

    ``radius_m`` is the footprint radius on the ground; ``target_ids`` and ``positions``
    (x_m, y_m) are parallel tuples, in the field's (birth) order.
    """

    t_s: float
    radius_m: float
    target_ids: tuple[int, ...]
    positions: tuple[tuple[float, float], ...]

    @property
    def empty(self) -> bool:
        """True when no target is in view."""
        return not self.target_ids


@dataclass(frozen=True)
class Camera:
    """A downward-looking camera of full cone angle ``fov_deg`` (degrees, 0 < fov < 180)."""

    fov_deg: float = 60.0

    def __post_init__(self) -> None:
        _check_fov("Camera", self.fov_deg)
        object.__setattr__(self, "_tan_half", math.tan(0.5 * self.fov_deg * RAD_PER_DEG))

    def radius_m(self, alt_agl_m: float) -> float:
        """Footprint radius (m) at height ``alt_agl_m`` (m above ground)."""
        return max(0.0, alt_agl_m) * self._tan_half  # type: ignore[attr-defined]

    def observe(
        self, field: TargetField, x_m: float, y_m: float, alt_agl_m: float, t_s: float
    ) -> CameraObservation:
        """The targets of ``field`` alive at ``t_s`` whose ground distance to the glider at
        (``x_m``, ``y_m``), ``alt_agl_m`` above ground, is at most the footprint radius."""
        radius = self.radius_m(alt_agl_m)
        idx = field.within_index(x_m, y_m, radius, t_s)
        if idx.size == 0:
            return CameraObservation(t_s, radius, (), ())
        ids = tuple(field.ids[idx].tolist())
        positions = tuple(zip(field.x_m[idx].tolist(), field.y_m[idx].tolist(), strict=True))
        return CameraObservation(t_s, radius, ids, positions)
