"""The fault-kind extension point: what a scenario's ``[[faults]]`` entries may inject.

A fault strikes one glider at ``at_s`` and, with ``until_s``, ends there (else it lasts to the
end of the glider's flight or of the mission); a glider may carry several. A kind says where
it acts (:class:`FaultLayer`), what its ``value`` means (:class:`FaultValue`: unit and
bounds, or no value) and which ``surface`` it takes, and acts through the hook of its layer:

- ``glider``: nothing to hook; a kind that ``retires`` takes the glider out at the onset;
- ``fdm``: ``set_fdm(fdm, strike, on)`` writes the airframe's fault properties (JSBSim does the
  rest, in its own XML systems);
- ``sensed``: ``sensor(strike, rng)`` gives a sensor model of the sensed-state layer
  (:mod:`skysurf.sensors.sensed`), which acts while ``strike.active``;
- ``radio``: ``link(strike, rng)`` gives a :class:`LinkFault` the radio consults per message.

So the brain learns of a fault only through what it senses or hears. ``[[faults]] kind`` takes
its choices from :data:`FAULT_KINDS`; third parties add kinds with
``register_fault_kind(kind)`` or the entry point group ``skysurf.fault_kinds``. A leaf module
(it imports only the registry; the kinds' hooks import their models when called), so the
scenario schema and the sim may both use it.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

from skysurf.registry import Registry

__all__ = [
    "FAULT_KINDS",
    "LOST",
    "FaultKind",
    "FaultLayer",
    "FaultValue",
    "LinkFault",
    "LostFault",
    "Strike",
    "check_fault_kind",
    "register_fault_kind",
    "spec_problem",
]


class FaultLayer(enum.Enum):
    """Where a fault acts: the whole glider, its FDM, its sensed state or its radio."""

    GLIDER = "glider"
    FDM = "fdm"
    SENSED = "sensed"
    RADIO = "radio"


_HOOKS = {FaultLayer.FDM: "set_fdm", FaultLayer.SENSED: "sensor", FaultLayer.RADIO: "link"}
"""The hook a kind of each layer provides (GLIDER: none)."""


@dataclass(frozen=True)
class FaultValue:
    """What a kind's ``value`` key means: its unit and its bounds (``low < value`` when
    ``low_open``, else ``low <= value``; ``value <= high``); ``required`` False: it may be left
    out (``meaning`` says what that means)."""

    unit: str
    low: float
    high: float
    meaning: str
    low_open: bool = False
    required: bool = True

    def problem(self, value: float | None) -> str | None:
        """Why ``value`` is not valid for this kind, or None."""
        if value is None:
            return "required for this kind" if self.required else None
        ok_low = value > self.low if self.low_open else value >= self.low
        if not (math.isfinite(value) and ok_low and value <= self.high):
            op = ">" if self.low_open else ">="
            return f"must be {op} {self.low:g} and <= {self.high:g} ({self.unit}), got {value:g}"
        return None


@runtime_checkable
class FaultKind(Protocol):
    """One kind of injectable fault (and, by layer, its hook: see the module's docstring)."""

    name: str
    """Registry name (``[[faults]] kind``)."""
    layer: FaultLayer
    """Where it acts."""
    retires: bool
    """True when the glider leaves the mission at the onset, with status ``name``."""
    summary: str
    """One line for docs and reports: what the fault does."""
    value: FaultValue | None
    """What ``[[faults]] value`` means for this kind (None: the kind takes no value)."""
    surfaces: tuple[str, ...]
    """The ``[[faults]] surface`` names it takes (empty: it takes none)."""


class Strike:
    """One ``[[faults]]`` entry during a mission: its spec, its kind and whether it acts now.

    The mission sets ``active`` at the onset and clears it at the end (decision ticks); the
    sensor models and radio links of the fault read it."""

    __slots__ = ("active", "ended_s", "index", "kind", "spec", "started_s")

    def __init__(self, index: int, spec: Any, kind: FaultKind):
        self.index = index  # the entry's place in [[faults]]
        self.spec = spec  # skysurf.config.scenario.FaultSpec
        self.kind = kind
        self.active = False
        self.started_s: float | None = None
        self.ended_s: float | None = None

    @property
    def value(self) -> float | None:
        return self.spec.value


@runtime_checkable
class LinkFault(Protocol):
    """A radio fault of one glider: whether a message it sends or should hear is lost."""

    def drops(self) -> bool:
        """True when this message is lost at this glider's end (one call per message)."""
        ...


def check_fault_kind(kind: object) -> None:
    """The structural check run at registration."""
    assert isinstance(kind, FaultKind), "needs name, layer, retires, summary, value, surfaces"
    assert isinstance(kind.name, str) and kind.name, "name must be a non-empty string"
    assert isinstance(kind.layer, FaultLayer), "layer must be a FaultLayer"
    assert isinstance(kind.retires, bool), "retires must be a bool"
    assert isinstance(kind.summary, str) and kind.summary, "summary must say what it does"
    assert kind.value is None or isinstance(kind.value, FaultValue), "value: a FaultValue"
    assert isinstance(kind.surfaces, tuple), "surfaces must be a tuple of names"
    assert all(isinstance(s, str) and s for s in kind.surfaces), "surface names: strings"
    hook = _HOOKS.get(kind.layer)
    assert hook is None or callable(getattr(kind, hook, None)), f"needs its hook {hook}()"


FAULT_KINDS: Registry[FaultKind] = Registry(
    "fault kind", entry_point_group="skysurf.fault_kinds", check=check_fault_kind
)
"""Every fault kind a scenario may inject; ``lost`` first."""


def register_fault_kind(kind: FaultKind, *, replace: bool = False) -> FaultKind:
    """Add a fault kind to the registry (checked first); returns it."""
    return FAULT_KINDS.register(kind, replace=replace)


def spec_problem(kind: FaultKind, value: float | None, surface: str | None) -> tuple[str, str]:
    """The key (``value`` or ``surface``) and message of what is wrong with a ``[[faults]]``
    entry's parameters for ``kind``, or ``("", "")``."""
    if kind.value is None and value is not None:
        return "value", f"fault kind {kind.name!r} takes no value"
    if kind.value is not None and (msg := kind.value.problem(value)):
        return "value", msg
    if not kind.surfaces and surface is not None:
        return "surface", f"fault kind {kind.name!r} takes no surface"
    if kind.surfaces and surface not in kind.surfaces:
        return "surface", f"must be one of {', '.join(kind.surfaces)}, got {surface!r}"
    return "", ""


@dataclass(frozen=True)
class LostFault:
    """The glider is lost at the onset: retired quietly, the rest of the fleet flies on."""

    name: str = "lost"
    layer: FaultLayer = FaultLayer.GLIDER
    retires: bool = True
    summary: str = "the glider is lost (radio or airframe) and retired; the mission goes on"
    value: FaultValue | None = None
    surfaces: tuple[str, ...] = ()


LOST = register_fault_kind(LostFault())


# ---- the sensed-state layer's faults (models: skysurf.sensors.fault_models) ----------------


@dataclass(frozen=True)
class VarioBiasFault:
    """A constant error of the vario's reading (a mis-set compensation, a blocked probe)."""

    name: str = "vario_bias"
    layer: FaultLayer = FaultLayer.SENSED
    retires: bool = False
    summary: str = "adds value m/s to the vario reading the brain reads"
    value: FaultValue | None = FaultValue("m/s", -5.0, 5.0, "the bias")
    surfaces: tuple[str, ...] = ()

    def sensor(self, strike: Strike, rng: Any):
        from skysurf.sensors.fault_models import VarioBias

        return VarioBias(strike)


@dataclass(frozen=True)
class VarioNoiseFault:
    """White noise on the vario's reading (a failing pressure sensor, vibration)."""

    name: str = "vario_noise"
    layer: FaultLayer = FaultLayer.SENSED
    retires: bool = False
    summary: str = "adds white noise of sigma value m/s to the vario reading"
    value: FaultValue | None = FaultValue("m/s", 0.0, 5.0, "the noise's sigma", low_open=True)
    surfaces: tuple[str, ...] = ()

    def sensor(self, strike: Strike, rng: Any):
        from skysurf.sensors.fault_models import VarioNoise

        return VarioNoise(strike, rng)


@dataclass(frozen=True)
class GpsNoiseFault:
    """White noise on the horizontal GPS fix (multipath, a degraded constellation)."""

    name: str = "gps_noise"
    layer: FaultLayer = FaultLayer.SENSED
    retires: bool = False
    summary: str = "adds white noise of sigma value m to each horizontal coordinate of the fix"
    value: FaultValue | None = FaultValue("m", 0.0, 1000.0, "the noise's sigma", low_open=True)
    surfaces: tuple[str, ...] = ()

    def sensor(self, strike: Strike, rng: Any):
        from skysurf.sensors.fault_models import GpsNoise

        return GpsNoise(strike, rng)


@dataclass(frozen=True)
class GpsDropoutFault:
    """No GPS fix: the brain keeps reading the last one (held, not dead-reckoned)."""

    name: str = "gps_dropout"
    layer: FaultLayer = FaultLayer.SENSED
    retires: bool = False
    summary: str = "no new GPS fix: the last horizontal position and ground velocity are held"
    value: FaultValue | None = None
    surfaces: tuple[str, ...] = ()

    def sensor(self, strike: Strike, rng: Any):
        from skysurf.sensors.fault_models import GpsDropout

        return GpsDropout(strike)


# ---- the radio's faults (links: skysurf.sensors.fault_models) ------------------------------


@dataclass(frozen=True)
class RadioSilentFault:
    """A dead radio: the glider neither sends nor hears."""

    name: str = "radio_silent"
    layer: FaultLayer = FaultLayer.RADIO
    retires: bool = False
    summary: str = "the glider's radio neither sends nor hears"
    value: FaultValue | None = None
    surfaces: tuple[str, ...] = ()

    def link(self, strike: Strike, rng: Any):
        from skysurf.sensors.fault_models import SilentLink

        return SilentLink(strike)


@dataclass(frozen=True)
class RadioLossFault:
    """A lossy link: each message the glider sends or should hear is lost with a probability."""

    name: str = "radio_loss"
    layer: FaultLayer = FaultLayer.RADIO
    retires: bool = False
    summary: str = "each message the glider sends or should hear is lost with probability value"
    value: FaultValue | None = FaultValue("1", 0.0, 1.0, "the loss probability", low_open=True)
    surfaces: tuple[str, ...] = ()

    def link(self, strike: Strike, rng: Any):
        from skysurf.sensors.fault_models import LossyLink

        return LossyLink(strike, rng)


# ---- the FDM's faults (properties of the airframe's Systems/faults.xml and battery.xml) ----

_SURFACE_POS = {
    "aileron": "fcs/left-aileron-pos-rad",
    "elevator": "fcs/elevator-pos-rad",
    "rudder": "fcs/rudder-pos-rad",
}
"""Each surface's deflection as its servo holds it now (the held one of a stuck surface)."""


@dataclass(frozen=True)
class MotorFailureFault:
    """The motor dies: the airframe's throttle gate (Systems/faults.xml) closes."""

    name: str = "motor_failure"
    layer: FaultLayer = FaultLayer.FDM
    retires: bool = False
    summary: str = "the motor fails: faults/motor/failed gates the throttle to 0 inside JSBSim"
    value: FaultValue | None = None
    surfaces: tuple[str, ...] = ()

    def set_fdm(self, fdm: Any, strike: Strike, on: bool) -> None:
        fdm.set("faults/motor/failed", 1.0 if on else 0.0)


@dataclass(frozen=True)
class BatteryFadeFault:
    """A fraction of the battery's capacity is gone (a cold or a damaged pack)."""

    name: str = "battery_fade"
    layer: FaultLayer = FaultLayer.FDM
    retires: bool = False
    summary: str = "the fraction value of the battery's capacity is gone (battery.xml)"
    value: FaultValue | None = FaultValue("1", 0.0, 0.99, "the fraction lost", low_open=True)
    surfaces: tuple[str, ...] = ()

    def set_fdm(self, fdm: Any, strike: Strike, on: bool) -> None:
        fdm.set("electrical/battery/capacity-lost-frac", strike.value if on else 0.0)


@dataclass(frozen=True)
class ActuatorStuckFault:
    """A control surface's servo holds one deflection whatever the autopilot commands."""

    name: str = "actuator_stuck"
    layer: FaultLayer = FaultLayer.FDM
    retires: bool = False
    summary: str = (
        "the surface's servo holds value deg (unset: its deflection at the onset) in the FCS"
    )
    value: FaultValue | None = FaultValue(
        "deg", -25.0, 25.0, "the held deflection; unset: where it is at the onset", required=False
    )
    surfaces: tuple[str, ...] = tuple(_SURFACE_POS)

    def set_fdm(self, fdm: Any, strike: Strike, on: bool) -> None:
        surface = strike.spec.surface
        if on:
            held = (
                math.radians(strike.value)
                if strike.value is not None
                else fdm.get(_SURFACE_POS[surface])
            )
            fdm.set(f"faults/{surface}/stuck-rad", held)
        fdm.set(f"faults/{surface}/stuck", 1.0 if on else 0.0)


for _kind in (
    MotorFailureFault(),
    BatteryFadeFault(),
    ActuatorStuckFault(),
    VarioBiasFault(),
    VarioNoiseFault(),
    GpsNoiseFault(),
    GpsDropoutFault(),
    RadioSilentFault(),
    RadioLossFault(),
):
    register_fault_kind(_kind)
