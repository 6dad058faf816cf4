"""The observation: the brain's view of one glider, in a fixed-size gymnasium Dict space.

Every entry comes from the glider's brain side: its sensed state (through its sensors, never
the FDM's truth), its variometer, its soaring state and task, its own lift map, the traffic
it heard, its camera frame and the radio messages it received in the step. The lists are those of
the last decision tick (the brain's maps, traffic and inbox change only there), padded to
the sizes of :class:`skysurf.envs.config.Padding` (column 0 of each row: 1 if the row
holds something). Infinities (a track's "not circling since") are stored as +-BIG, so that
every value is finite and a decoder gets them back exactly; so is the NaN of a sensed state
without a vario instrument (``vario_mps``), which decodes to NaN.
"""

from __future__ import annotations

import math

import numpy as np
from gymnasium import spaces

from skysurf.agent.messages import TargetMessage
from skysurf.agent.states import SoarState, Task
from skysurf.interfaces.state import SensedState
from skysurf.interfaces.traffic import Track

__all__ = [
    "BIG",
    "LIFT_FIELDS",
    "MAP_FIELDS",
    "SOAR_STATES",
    "TASKS",
    "Observer",
    "finite",
    "observation_space",
    "unfinite",
]

BIG = float(np.finfo(np.float64).max)
SOAR_STATES = tuple(SoarState)
TASKS = tuple(Task)
MAP_FIELDS = ("valid", "x_m", "y_m", "strength_mps", "radius_m", "weight")
LIFT_FIELDS = (  # a lift feature (kind 1); a status report (kind 2) fills the first five
    "id",  # status: x_m
    "x_m",  # status: y_m
    "y_m",  # status: strength_mps
    "strength_mps",  # status: going (1) or gone (0)
    "radius_m",  # status: t_s
    "first_seen_s",
    "last_entered_s",
    "source",  # 0: "self" (the sender's own), else the glider id it came from
    "exploited",
    "n_obs",
    "has_last_status",  # 1: last_status_s holds a time (else None)
    "last_status_s",
    "has_entered_here",  # 1: entered_here_s holds a time (else None)
    "entered_here_s",
    "has_centre_sigma",  # 1: centre_sigma_m holds an estimator's deviation (else None)
    "centre_sigma_m",
)
LIFT_FEATURE, LIFT_STATUS = 1.0, 2.0
MISSION_TARGET, MISSION_FOOTPRINT = 1.0, 2.0


def finite(v: float) -> float:
    """A value with infinities as +-BIG (the observation holds only finite numbers)."""
    return v if math.isfinite(v) else math.copysign(BIG, v)


def unfinite(v: float) -> float:
    """The inverse of :func:`finite`."""
    return math.copysign(math.inf, v) if abs(v) == BIG else v


def _box(*shape: int) -> spaces.Box:
    return spaces.Box(-BIG, BIG, shape=shape, dtype=np.float64)


def observation_space(padding) -> spaces.Dict:
    """The observation space of one glider."""
    p = padding
    return spaces.Dict(
        {
            "own": _box(len(SensedState._fields)),
            "energy": _box(2),
            "state": spaces.Discrete(len(SOAR_STATES)),
            "task": spaces.Discrete(len(TASKS)),
            "lift_map": _box(p.lift_features, len(MAP_FIELDS)),
            "traffic": _box(p.traffic, 1 + len(Track._fields)),
            "camera_radius_m": _box(1),
            "camera_targets": _box(p.targets_in_view, 4),
            "lift_messages": _box(p.lift_messages, 4 + len(LIFT_FIELDS)),
            "mission_messages": _box(p.mission_messages, 7),
            "decided": spaces.Discrete(2),
        }
    )


def _rows(n: int, width: int, items) -> np.ndarray:
    out = np.zeros((n, width))
    for k, row in enumerate(items):
        if k >= n:
            break
        out[k, 0] = 1.0
        out[k, 1:] = [finite(float(v)) for v in row]
    return out


def _optional(v: float | None) -> list[float]:
    return [0.0, 0.0] if v is None else [1.0, v]


def _lift_row(sender: int, m) -> list[float]:
    """sender, kind and the LIFT_FIELDS of a lift message (a feature, or a status report)."""
    f = getattr(m, "feature", None)
    if f is None:  # a status report
        head = [sender, LIFT_STATUS, m.x_m, m.y_m, m.strength_mps, float(m.going), m.t_s]
        return head + [0.0] * (len(LIFT_FIELDS) - 5)
    source = 0.0 if f.source == "self" else float(f.source)
    return [
        sender,
        LIFT_FEATURE,
        f.id,
        f.x_m,
        f.y_m,
        f.strength_mps,
        f.radius_m,
        f.first_seen_s,
        f.last_entered_s,
        source,
        float(f.exploited),
        f.n_obs,
        *_optional(f.last_status_s),
        *_optional(f.entered_here_s),
        *_optional(f.centre_sigma_m),
    ]


def _mission_row(m, sender: int) -> list[float]:
    if isinstance(m, TargetMessage):
        return [sender, MISSION_TARGET, m.target_id, m.x_m, m.y_m, m.t_s]
    return [sender, MISSION_FOOTPRINT, m.x_m, m.y_m, m.radius_m, m.t_s]


class Observer:
    """One glider's observations. What only a decision tick changes (the lift map, the
    traffic, the camera frame, the messages received) is encoded at decision ticks and copied
    into the observations until the next one; the rest is read at every step."""

    def __init__(self, padding):
        self.padding = padding
        self._lists: dict[str, np.ndarray] | None = None

    def _encode_lists(self, pilot, t_s: float, inbox) -> dict[str, np.ndarray]:
        p = self.padding
        live = sorted(pilot.lift_map.live(t_s), key=lambda fw: -fw[0].strength_mps)
        cam = inbox.camera
        targets = list(zip(cam.target_ids, cam.positions, strict=True)) if cam is not None else []
        out = {
            "lift_map": _rows(
                p.lift_features,
                len(MAP_FIELDS),
                ((f.x_m, f.y_m, f.strength_mps, f.radius_m, w) for f, w in live),
            ),
            "traffic": _rows(p.traffic, 1 + len(Track._fields), pilot.traffic),
            "camera_targets": _rows(p.targets_in_view, 4, ((i, x, y) for i, (x, y) in targets)),
            "lift_messages": _rows(
                p.lift_messages,
                4 + len(LIFT_FIELDS),
                ([t_s, *_lift_row(sender, m)] for m, t_s, sender in inbox.lift),
            ),
            "mission_messages": _rows(
                p.mission_messages, 7, (_mission_row(m, sender) for m, sender in inbox.mission)
            ),
        }
        for a in out.values():
            a.flags.writeable = False
        return out

    def observe(self, pilot, sensed: SensedState, inbox, camera_radius_m: float) -> dict:
        """The observation now: the brain's view, and its inbox since the last one."""
        if self._lists is None or inbox.decided or inbox.lift or inbox.mission:
            self._lists = self._encode_lists(pilot, sensed.t_s, inbox)
        own = np.array(sensed, dtype=np.float64)
        bad = ~np.isfinite(own)  # vectorised `finite` (the vario is NaN when not fitted)
        if bad.any():
            own[bad] = np.copysign(BIG, own[bad])
        energy = pilot.energy
        return {
            "own": own,
            "energy": np.array([energy.netto_mps, finite(energy.e_ddot_mps2)]),
            "state": SOAR_STATES.index(pilot.state),
            "task": TASKS.index(pilot.task),
            **{k: a.copy() for k, a in self._lists.items()},  # new data on every call
            "camera_radius_m": np.array([camera_radius_m]),
            "decided": int(inbox.decided),
        }
