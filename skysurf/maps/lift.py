"""The feature lift map M_lift: where this glider (or a glider that told it) met lift, and when.

The paper (skysurf paper Sec. 4.1, Eq. decay): every mapped updraft carries a weight that falls
linearly from 1 when the lift was first detected (Delta^t0_lift) to 0 after c_max, an estimate
of a thermal's life. A feature whose weight reached 0 is dropped. The "go to mapped lift" state
(Alg. 1) is offered features closer than Delta_map that have not been entered for delta_l
(``|nabla^t_lift - t| >= delta_l``); a lift the glider rejected (too weak, crowded, above Z_max)
is held off for a while (default c_max, i.e. in practice for the rest of its mapped life).

This is brain-side code: it never imports ``skysurf.world``; everything in it was sensed by a
glider. Frame and units: local flat-earth frame, x east, y north, metres; simulated seconds.
Listings are ordered by feature id (candidates: by distance, then id), so that two runs with the
same inputs agree exactly.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "DEFAULT_C_MAX_S",
    "DEFAULT_MERGE_RADIUS_M",
    "LiftFeature",
    "LiftMap",
    "decay_weight",
]

DEFAULT_C_MAX_S = 600.0
"""c_max, the lift-map decay horizon (skysurf's default: 10 min)."""

DEFAULT_MERGE_RADIUS_M = 150.0
"""Two lift reports closer than this are taken as one updraft."""

SELF = "self"

DEFAULT_STATUS_RADIUS_M = 75.0
"""The radius given a lift first mapped from a status report (the pilots' guess)."""


def decay_weight(age_s: ArrayLike, c_max_s: float) -> float | NDArray[np.float64]:
    """Eq. decay: ``f = 1 - age / c_max`` clipped to [0, 1], with ``age = t - Delta^t0_lift``.

    A negative age (a report time-stamped after ``t``) counts as fresh (weight 1). Broadcasts;
    returns a float for a scalar age.
    """
    if not (math.isfinite(c_max_s) and c_max_s > 0.0):
        raise ValueError(f"c_max_s must be a positive finite number, got {c_max_s!r}")
    w = np.clip(1.0 - np.asarray(age_s, dtype=float) / c_max_s, 0.0, 1.0)
    return float(w) if w.ndim == 0 else w


@dataclass(frozen=True)
class LiftFeature:
    """One mapped updraft.

    ``strength_mps`` is the estimated climb rate w_c, ``radius_m`` the estimated thermal radius,
    ``first_seen_s`` Delta^t0_lift (the decay clock), ``last_entered_s`` nabla^t_lift, ``source``
    ``"self"`` or the id of the glider that reported it, ``exploited`` whether a glider climbed in
    it. ``n_obs`` is the number of reports merged into it (the weight of its position).
    """

    id: int
    x_m: float
    y_m: float
    strength_mps: float
    radius_m: float
    first_seen_s: float
    last_entered_s: float
    source: str = SELF
    exploited: bool = False
    n_obs: int = 1
    last_status_s: float | None = None  # the last "still going" report (LIFT_STATUS)
    entered_here_s: float | None = None  # when THIS glider last entered it (None: never)
    # the centre's standard deviation from a thermal estimator (ekf sensing; None: unknown)
    centre_sigma_m: float | None = None

    def distance_m(self, x_m: float, y_m: float) -> float:
        """Ground distance from (x_m, y_m) to the feature's centre."""
        return math.hypot(self.x_m - x_m, self.y_m - y_m)


Hit = tuple[LiftFeature, float, float]
"""(feature, distance_m, weight)."""


def _finite(name: str, value: float) -> float:
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return value


class LiftMap:
    """M_lift: lift features with linear decay, merging of repeated reports and rejection hold-off.

    Parameters
    ----------
    c_max_s:
        Decay horizon c_max of Eq. decay.
    merge_radius_m:
        A report within this distance of a live feature updates that feature instead of adding
        a new one (the nearest such feature; ties go to the lower id).
    reject_holdoff_s:
        How long a rejected feature is not offered by :meth:`candidates`; default ``c_max_s``.
    status_life_s:
        With lift status reports (beyond the paper): a feature reported still going at
        ``last_status_s`` lives at least until ``last_status_s + status_life_s``. None: the
        paper's decay from the first sighting only.
    """

    def __init__(
        self,
        *,
        c_max_s: float = DEFAULT_C_MAX_S,
        merge_radius_m: float = DEFAULT_MERGE_RADIUS_M,
        reject_holdoff_s: float | None = None,
        status_life_s: float | None = None,
    ) -> None:
        decay_weight(0.0, c_max_s)  # validates c_max_s
        if not (math.isfinite(merge_radius_m) and merge_radius_m >= 0.0):
            raise ValueError(f"merge_radius_m must be >= 0, got {merge_radius_m!r}")
        if reject_holdoff_s is None:
            reject_holdoff_s = c_max_s
        if not (math.isfinite(reject_holdoff_s) and reject_holdoff_s >= 0.0):
            raise ValueError(f"reject_holdoff_s must be >= 0, got {reject_holdoff_s!r}")
        self.c_max_s = float(c_max_s)
        self.merge_radius_m = float(merge_radius_m)
        self.reject_holdoff_s = float(reject_holdoff_s)
        if status_life_s is not None and not (math.isfinite(status_life_s) and status_life_s > 0):
            raise ValueError(f"status_life_s must be positive, got {status_life_s!r}")
        self.status_life_s = status_life_s
        self._features: dict[int, LiftFeature] = {}
        self._rejected_until: dict[int, float] = {}
        self._next_id = 1

    # ---------------------------------------------------------------------------------------
    # access
    # ---------------------------------------------------------------------------------------

    def __len__(self) -> int:
        return len(self._features)

    def __contains__(self, feature_id: object) -> bool:
        return feature_id in self._features

    @property
    def features(self) -> tuple[LiftFeature, ...]:
        """Every stored feature (live or not yet decayed away), by id."""
        return tuple(self._features[k] for k in sorted(self._features))

    def get(self, feature_id: int | None) -> LiftFeature | None:
        """The feature with this id, or None if unknown or dropped (like ``dict.get``)."""
        return self._features.get(feature_id)  # type: ignore[arg-type]

    def weight(self, feature: LiftFeature, t_s: float) -> float:
        """Eq. decay weight of ``feature`` at ``t_s``: its expected remaining life over c_max
        (with status reports, at least what the last "still going" report promises)."""
        w = float(decay_weight(t_s - feature.first_seen_s, self.c_max_s))
        if self.status_life_s is not None and feature.last_status_s is not None:
            left = feature.last_status_s + self.status_life_s - t_s
            w = max(w, min(1.0, max(0.0, left / self.c_max_s)))
        return w

    def remaining_s(self, feature: LiftFeature, t_s: float) -> float:
        """The feature's expected remaining life at ``t_s`` (s): its weight times c_max."""
        return self.weight(feature, t_s) * self.c_max_s

    def expected_strength_mps(self, feature: LiftFeature, t_s: float) -> float:
        """The climb the glider may expect on arrival: strength times the decay weight."""
        return feature.strength_mps * self.weight(feature, t_s)

    # ---------------------------------------------------------------------------------------
    # updates
    # ---------------------------------------------------------------------------------------

    def add(
        self,
        x_m: float,
        y_m: float,
        strength_mps: float,
        radius_m: float,
        t_s: float,
        *,
        source: str = SELF,
        first_seen_s: float | None = None,
        last_entered_s: float | None = None,
        exploited: bool = False,
        n_obs: int = 1,
        centre_sigma_m: float | None = None,
    ) -> int | None:
        """Insert a lift report made at ``t_s`` (or merge it into a live feature nearby).

        ``first_seen_s`` and ``last_entered_s`` default to ``t_s`` (the glider evaluated the lift
        now); pass them for a report relayed by another glider. On a merge the position and the
        radius become the ``n_obs``-weighted means, the strength is the newer report's (by
        ``last_entered_s``), ``first_seen_s`` is the older one, ``last_entered_s`` the newer one,
        ``exploited`` is sticky and ``source`` becomes ``"self"`` once this glider reported it.
        When both carry a centre standard deviation (``centre_sigma_m``, an estimator's), the
        position is their inverse-variance mean instead, with the fused deviation.
        Returns the id of the stored feature (new or merged into), or None (nothing stored) for
        a report already fully decayed at ``t_s`` (e.g. a stale relayed one).
        """
        t_s = _finite("t_s", t_s)
        x_m, y_m = _finite("x_m", x_m), _finite("y_m", y_m)
        strength_mps = _finite("strength_mps", strength_mps)
        radius_m = _finite("radius_m", radius_m)
        first = t_s if first_seen_s is None else _finite("first_seen_s", first_seen_s)
        entered = t_s if last_entered_s is None else _finite("last_entered_s", last_entered_s)
        if radius_m < 0.0:
            raise ValueError(f"radius_m must be >= 0, got {radius_m!r}")
        if n_obs < 1:
            raise ValueError(f"n_obs must be >= 1, got {n_obs!r}")

        # A report already older than c_max carries no information.
        if decay_weight(t_s - first, self.c_max_s) <= 0.0:
            return None

        target = self._merge_target(x_m, y_m, t_s)
        if target is None:
            feature = LiftFeature(
                id=self._next_id,
                x_m=x_m,
                y_m=y_m,
                strength_mps=strength_mps,
                radius_m=radius_m,
                first_seen_s=first,
                last_entered_s=entered,
                source=str(source),
                exploited=bool(exploited),
                n_obs=int(n_obs),
                centre_sigma_m=centre_sigma_m,
            )
            self._next_id += 1
        else:
            n_old, n_new = target.n_obs, int(n_obs)
            n_sum = n_old + n_new
            newer = entered >= target.last_entered_s
            w_old, w_new, sigma = float(n_old), float(n_new), None
            s_old = target.centre_sigma_m
            if (
                s_old is not None
                and centre_sigma_m is not None
                and s_old > 0
                and centre_sigma_m > 0
            ):
                w_old, w_new = 1.0 / s_old**2, 1.0 / centre_sigma_m**2
                sigma = math.sqrt(1.0 / (w_old + w_new))
            w_sum = w_old + w_new
            feature = dataclasses.replace(
                target,
                x_m=(w_old * target.x_m + w_new * x_m) / w_sum,
                y_m=(w_old * target.y_m + w_new * y_m) / w_sum,
                centre_sigma_m=sigma,
                radius_m=(n_old * target.radius_m + n_new * radius_m) / n_sum,
                strength_mps=strength_mps if newer else target.strength_mps,
                first_seen_s=min(target.first_seen_s, first),
                last_entered_s=max(target.last_entered_s, entered),
                source=SELF if SELF in (target.source, source) else target.source,
                exploited=target.exploited or bool(exploited),
                n_obs=n_sum,
            )
        self._features[feature.id] = feature
        return feature.id

    def add_feature(self, feature: LiftFeature, t_s: float, *, sender: str) -> int | None:
        """Insert a feature glider ``sender`` shared (ids are local, so its id is not kept).

        The stored source is the glider that first reported it: ``sender`` when the feature is
        the sender's own (``source == "self"``), else the feature's source (a relay).
        """
        if str(sender) == SELF:
            raise ValueError('sender must be the id of another glider, not "self"')
        return self.add(
            feature.x_m,
            feature.y_m,
            feature.strength_mps,
            feature.radius_m,
            t_s,
            source=str(sender) if feature.source == SELF else feature.source,
            first_seen_s=feature.first_seen_s,
            last_entered_s=feature.last_entered_s,
            exploited=feature.exploited,
            n_obs=feature.n_obs,
            centre_sigma_m=feature.centre_sigma_m,
        )

    def _merge_target(self, x_m: float, y_m: float, t_s: float) -> LiftFeature | None:
        best: LiftFeature | None = None
        best_d = math.inf
        for fid in sorted(self._features):
            f = self._features[fid]
            if self.weight(f, t_s) <= 0.0:
                continue
            d = f.distance_m(x_m, y_m)
            if d <= self.merge_radius_m and d < best_d:
                best, best_d = f, d
        return best

    def decay(self, t_s: float) -> tuple[int, ...]:
        """DECAY_MAP: drop the features whose weight reached 0 at ``t_s``; returns their ids."""
        t_s = _finite("t_s", t_s)
        dead = tuple(
            fid for fid in sorted(self._features) if self.weight(self._features[fid], t_s) <= 0.0
        )
        for fid in dead:
            del self._features[fid]
            self._rejected_until.pop(fid, None)
        return dead

    def apply_status(
        self,
        x_m: float,
        y_m: float,
        strength_mps: float,
        going: bool,
        t_s: float,
        *,
        sender: str = SELF,
    ) -> int | None:
        """A LIFT_STATUS report made at ``t_s``: the live feature it names (the nearest within
        the merge radius) takes the climb reported and stays alive ("still going"), or is
        dropped ("gone"). A "still going" report of an unmapped lift maps it. Returns the id
        of the feature updated, added or dropped (None: a "gone" of nothing mapped)."""
        target = self._merge_target(_finite("x_m", x_m), _finite("y_m", y_m), t_s)
        if not going:
            if target is not None:
                self.remove(target.id)
                return target.id
            return None
        if target is None:
            fid = self.add(x_m, y_m, strength_mps, DEFAULT_STATUS_RADIUS_M, t_s, source=sender)
            target = self._features[fid]
        self._features[target.id] = dataclasses.replace(
            target, strength_mps=_finite("strength_mps", strength_mps), last_status_s=t_s
        )
        return target.id

    def remove(self, feature_id: int) -> None:
        """Forget a feature (e.g. the glider found nothing where it was mapped)."""
        del self._features[feature_id]
        self._rejected_until.pop(feature_id, None)

    def mark_entered(self, feature_id: int, t_s: float) -> LiftFeature:
        """The glider entered the feature at ``t_s`` (nabla^t_lift)."""
        f = self._features[feature_id]
        t_s = _finite("t_s", t_s)
        f = dataclasses.replace(f, last_entered_s=max(f.last_entered_s, t_s), entered_here_s=t_s)
        self._features[feature_id] = f
        return f

    def update_strength(self, feature_id: int, strength_mps: float, t_s: float) -> LiftFeature:
        """A new climb estimate w_c for a feature, measured at ``t_s`` (e.g. leaving EXPLOIT)."""
        f = self._features[feature_id]
        f = dataclasses.replace(
            f,
            strength_mps=_finite("strength_mps", strength_mps),
            last_entered_s=max(f.last_entered_s, _finite("t_s", t_s)),
        )
        self._features[feature_id] = f
        return f

    def mark_exploited(self, feature_id: int, exploited: bool = True) -> LiftFeature:
        """Set the feature's ``exploited`` flag."""
        f = dataclasses.replace(self._features[feature_id], exploited=bool(exploited))
        self._features[feature_id] = f
        return f

    def mark_rejected(self, feature_id: int, t_s: float, holdoff_s: float | None = None) -> None:
        """LIFT_rejected: do not offer this feature again before ``t_s + holdoff_s``."""
        if feature_id not in self._features:
            raise KeyError(feature_id)
        hold = self.reject_holdoff_s if holdoff_s is None else float(holdoff_s)
        until = _finite("t_s", t_s) + hold
        self._rejected_until[feature_id] = max(
            self._rejected_until.get(feature_id, -math.inf), until
        )

    def is_rejected(self, feature_id: int, t_s: float) -> bool:
        """Whether the feature is in its rejection hold-off at ``t_s``."""
        return t_s < self._rejected_until.get(feature_id, -math.inf)

    def is_rejected_near(
        self, x_m: float, y_m: float, t_s: float, radius_m: float | None = None
    ) -> bool:
        """Whether a live feature in its rejection hold-off lies within ``radius_m`` (default
        the merge radius) of (x, y): lift met there again is the one already turned down."""
        r = self.merge_radius_m if radius_m is None else float(radius_m)
        return any(
            self.is_rejected(f.id, t_s) and f.distance_m(x_m, y_m) <= r for f, _ in self.live(t_s)
        )

    # ---------------------------------------------------------------------------------------
    # queries (none of them mutates the map)
    # ---------------------------------------------------------------------------------------

    def live(self, t_s: float) -> list[tuple[LiftFeature, float]]:
        """(feature, weight) for every feature with a positive weight at ``t_s``, by id."""
        out = []
        for f in self.features:
            w = self.weight(f, t_s)
            if w > 0.0:
                out.append((f, w))
        return out

    def _hits(self, x_m: float, y_m: float, t_s: float, max_dist_m: float | None) -> list[Hit]:
        out = []
        for f, w in self.live(t_s):
            d = f.distance_m(x_m, y_m)
            if max_dist_m is None or d <= max_dist_m:
                out.append((f, d, w))
        return out

    def nearest(
        self, x_m: float, y_m: float, t_s: float, max_dist_m: float | None = None
    ) -> Hit | None:
        """CHECK_MAPPED_LIFT: the nearest live feature (ties: lower id) as (feature, distance,
        weight), or None when there is none (within ``max_dist_m``, inclusive, if given)."""
        hits = self._hits(x_m, y_m, t_s, max_dist_m)
        if not hits:
            return None
        return min(hits, key=lambda h: (h[1], h[0].id))

    def candidates(
        self,
        x_m: float,
        y_m: float,
        t_s: float,
        max_dist_m: float,
        min_age_since_entered_s: float,
        *,
        own_entries_only: bool = False,
    ) -> list[Hit]:
        """Features the "go to mapped lift" state may head for, nearest first (ties: lower id).

        Live at ``t_s``, at most ``max_dist_m`` (Delta_map) away, not entered for at least
        ``min_age_since_entered_s`` (delta_l; by this glider only if ``own_entries_only``)
        and not in a rejection hold-off.
        """

        def entered_s(f: LiftFeature) -> float:
            if not own_entries_only:
                return f.last_entered_s
            return -math.inf if f.entered_here_s is None else f.entered_here_s

        hits = [
            h
            for h in self._hits(x_m, y_m, t_s, max_dist_m)
            if t_s - entered_s(h[0]) >= min_age_since_entered_s
            and not self.is_rejected(h[0].id, t_s)
        ]
        return sorted(hits, key=lambda h: (h[1], h[0].id))
