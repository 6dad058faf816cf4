"""The thermal-model extension point: what one updraft looks like, and the registry of models.

A thermal model gives the shape of one thermal's vertical wind around its core. Everything
else is common to every model and lives outside it: the lifecycle factor tau(t)
(:mod:`.lifecycle`), the drift of the core with the horizontal wind and the live-set
bookkeeping (:class:`~skysurf.world.thermals.field.ThermalField`), and where thermals are born
(:mod:`.spawner`). A thermal's vertical wind at horizontal distance r from its drifted core and
altitude z is ``tau(t) * core_mps * profile(r^2 / radius_m^2, z)``, so a new model is one file
with one class and one ``register_thermal_model`` call.

Third parties add models without editing skysurf: ``register_thermal_model(MyModel())`` or a
Python entry point in the group ``skysurf.thermal_models``. :func:`check_thermal_model` is the
conformance check every member passes when it is registered.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from skysurf.registry import Registry

__all__ = [
    "THERMAL_MODELS",
    "ThermalModel",
    "ThermalSite",
    "check_thermal_model",
    "configure_thermal_model",
    "model_sink",
    "model_spawn_overrides",
    "register_thermal_model",
    "thermal_model",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ThermalSite:
    """Where a model's field lives: the region's bounding box and the ground's altitude (for
    models that need heights above ground or a region-wide balance)."""

    x_min_m: float = 0.0
    y_min_m: float = 0.0
    x_max_m: float = 6000.0
    y_max_m: float = 6000.0
    ground_alt_m: float = 0.0

    @property
    def area_m2(self) -> float:
        return (self.x_max_m - self.x_min_m) * (self.y_max_m - self.y_min_m)


@runtime_checkable
class ThermalModel(Protocol):
    """The radial (and, for altitude-dependent models, vertical) shape of one updraft.

    ``s`` is the squared horizontal distance to the core in units of the thermal's radius,
    ``r^2 / radius_m^2``; ``z_m`` is the altitude (m above sea level), or None where the caller
    has none (a model that needs it raises). The vertical wind is the profile times the
    thermal's amplitude ``tau(t) * core_mps``, which the field supplies.
    """

    name: str
    """Registry name, the value of the scenario key ``[thermals] model``."""
    far_s: float
    """``s`` beyond which the profile is taken as zero: the field skips such thermals."""

    def profile(self, s: FloatArray, z_m: FloatArray | None) -> FloatArray:
        """Profile per (position, thermal): ``s`` has shape (positions, thermals) and may be
        overwritten; ``z_m`` has shape (positions, 1) or is None. Vectorised."""
        ...

    def contribution_mps(self, amp_mps: float, s: float, z_m: float | None) -> float:
        """One thermal's vertical wind at one point, ``amp_mps * profile(s, z_m)``: the
        flight loop's scalar fast path, in plain Python."""
        ...


# Optional hooks. A model may also define (the field and the scenario use them when present):
#   configured(options, site) -> ThermalModel: the model with the scenario's own section
#       ``[thermals.<name>]`` (None if the scenario has none) over the site;
#   spawn_overrides(rate_set, mean_life_s) -> dict: spawner fields the model fixes (names of
#       ThermalSpawnConfig), e.g. a rate from the model's own count law unless the scenario
#       sets one (rate_set);
#   sink_mps(amp_sum_mps, x_m, y_m, z_m) -> array: a term over the whole field that depends
#       on the live thermals' current summed amplitude (Allen's environmental sink).
# Models without them (Gedeon, Gaussian) take no parameters, fix nothing and have no sink.


def configure_thermal_model(model: ThermalModel, options: Any, site: ThermalSite) -> ThermalModel:
    """The model as the scenario configures it (itself if it has no ``configured`` hook)."""
    hook = getattr(model, "configured", None)
    return model if hook is None else hook(options, site)


def model_spawn_overrides(model: ThermalModel, rate_set: bool, mean_life_s: float) -> dict:
    """The spawner fields the model fixes (none without a ``spawn_overrides`` hook)."""
    hook = getattr(model, "spawn_overrides", None)
    return {} if hook is None else dict(hook(rate_set, mean_life_s))


def model_sink(model: ThermalModel):
    """The model's field-wide sink term, or None."""
    return getattr(model, "sink_mps", None)


def check_thermal_model(model: object) -> None:
    """Conformance check (raises AssertionError): the contract a field relies on.

    The vectorised and scalar paths agree, the profile is finite, and it is negligible beyond
    ``far_s`` (so the field's culling changes nothing).
    """
    assert isinstance(model, ThermalModel), "needs name, far_s, profile and contribution_mps"
    assert isinstance(model.name, str) and model.name, "name must be a non-empty string"
    far_s = float(model.far_s)
    assert math.isfinite(far_s) and far_s > 0.0, f"far_s must be finite and > 0, got {far_s}"
    s = np.linspace(0.0, far_s, 41).reshape(1, -1).repeat(3, axis=0)
    z_m = np.array([[300.0], [800.0], [1500.0]])
    prof = np.asarray(model.profile(s.copy(), z_m), dtype=float)
    assert prof.shape == s.shape, f"profile has shape {prof.shape}, expected {s.shape}"
    assert np.all(np.isfinite(prof)), "profile is not finite"
    for i, j in ((0, 0), (1, 5), (2, 17), (0, 40)):
        amp = 2.5
        one = model.contribution_mps(amp, float(s[i, j]), float(z_m[i, 0]))
        assert isinstance(one, float), "contribution_mps must return a float"
        assert math.isclose(one, amp * prof[i, j], rel_tol=1e-9, abs_tol=1e-12), (
            f"contribution_mps {one} differs from amp * profile {amp * prof[i, j]} at s={s[i, j]}"
        )
    beyond = np.asarray(model.profile(np.full((3, 4), far_s * 1.5), z_m), dtype=float)
    assert np.all(np.abs(beyond) < 1e-9), "profile is not negligible beyond far_s"


THERMAL_MODELS: Registry[ThermalModel] = Registry(
    "thermal model", entry_point_group="skysurf.thermal_models", check=check_thermal_model
)
"""Every thermal model, in registration order (Gedeon, the paper's, first)."""


def register_thermal_model(model: ThermalModel, *, replace: bool = False) -> ThermalModel:
    """Add a thermal model to the registry (checked first); returns it."""
    return THERMAL_MODELS.register(model, replace=replace)


def thermal_model(name: str, where: str | None = None) -> ThermalModel:
    """The registered model called ``name``; an unknown name raises UnknownNameError."""
    return THERMAL_MODELS.get(name, where)
