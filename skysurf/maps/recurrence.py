"""Where lift recurs: the sites at which a glider met lift again and again, and when to expect
the next release (beyond the paper).

The paper's lift map forgets a thermal c_max after it was first met, and its lift-probability
grid only weights exploration. Over favourable ground thermals recur at the same places, so a
glider that remembers *when* it met lift at a place can tell when the place is due again. This
log turns that memory into go / no-go candidates (``LiftRules.recurrence``).

- A **sighting** is lift met at (x, y) at t with a strength: the glider's own first turns and
  the lift features the others share (the same reports that feed the lift-probability grid).
- Sightings within ``merge_radius_m`` of a site's centre belong to it. A sighting more than
  ``same_release_gap_s`` after the site's last one, and at least ``min_period_s`` after its last
  release, starts a new **release** (a new thermal there); otherwise it is the same thermal.
- A site with two releases or more is **recurring**. Its period estimate is the shortest gap
  between releases, refined by the mean of every gap divided by its whole number of periods (a
  release nobody met makes a gap of two periods).
- It is **due** at time t when a release is expected within ``[r - lead, r + window_s]``, with
  r the next expected release at or after ``t - window_s`` and ``lead = lead_frac * period``.

Brain-side code: everything in it was sensed by a glider or told by one. Sites are listed in
creation order, so two runs with the same inputs agree exactly.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

__all__ = ["DueSite", "RecurrenceLog", "RecurrenceRules", "Site"]


@dataclass(frozen=True)
class RecurrenceRules:
    """How sightings make sites and releases, and when a recurring site is due."""

    merge_radius_m: float = 150.0  # as the lift map's merge radius
    same_release_gap_s: float = 300.0  # no sighting for this long: the thermal is gone
    min_period_s: float = 480.0  # two releases of one place are at least this far apart
    window_s: float = 240.0  # after an expected release, the place is worth a visit this long
    lead_frac: float = 0.1  # and from this share of a period before it

    def __post_init__(self) -> None:
        for name in ("merge_radius_m", "same_release_gap_s", "min_period_s", "window_s"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"RecurrenceRules.{name} must be positive, got {value!r}")
        if not 0.0 <= self.lead_frac < 1.0:
            raise ValueError(f"RecurrenceRules.lead_frac must lie in [0, 1), got {self.lead_frac}")


@dataclass
class Site:
    """One place where lift was met: its centre (the mean of its sightings), the first
    sighting of each release, the strengths and radii met."""

    id: int
    x_m: float
    y_m: float
    releases_s: list[float] = field(default_factory=list)
    last_seen_s: float = -math.inf
    n_sightings: int = 0
    strength_sum_mps: float = 0.0
    radius_sum_m: float = 0.0

    @property
    def recurring(self) -> bool:
        return len(self.releases_s) >= 2

    @property
    def strength_mps(self) -> float:
        """The mean strength met here."""
        return self.strength_sum_mps / self.n_sightings

    @property
    def radius_m(self) -> float:
        """The mean radius met here."""
        return self.radius_sum_m / self.n_sightings

    def period_s(self, min_period_s: float) -> float | None:
        """The period estimate (None with fewer than two releases)."""
        if not self.recurring:
            return None
        r = self.releases_s
        gaps = [b - a for a, b in itertools.pairwise(r)]
        shortest = max(min(gaps), min_period_s)
        return sum(g / max(round(g / shortest), 1) for g in gaps) / len(gaps)


@dataclass(frozen=True)
class DueSite:
    """A recurring site due when the glider would get there."""

    site_id: int
    x_m: float
    y_m: float
    radius_m: float
    strength_mps: float
    distance_m: float
    window_left_s: float  # how long after the glider's arrival the visit stays worth it


class RecurrenceLog:
    """The sites of one glider's sightings (see the module)."""

    def __init__(self, rules: RecurrenceRules | None = None) -> None:
        self.rules = rules or RecurrenceRules()
        self.sites: list[Site] = []

    def record(
        self, x_m: float, y_m: float, t_s: float, strength_mps: float, radius_m: float
    ) -> Site:
        """A sighting: into the nearest site within the merge radius, or a new site."""
        rules = self.rules
        best, best_d = None, rules.merge_radius_m
        for site in self.sites:
            d = math.hypot(site.x_m - x_m, site.y_m - y_m)
            if d <= best_d:
                best, best_d = site, d
        if best is None:
            best = Site(len(self.sites), float(x_m), float(y_m))
            self.sites.append(best)
        site = best
        new_release = not site.releases_s or (
            t_s - site.last_seen_s > rules.same_release_gap_s
            and t_s - site.releases_s[-1] >= rules.min_period_s
        )
        if new_release:
            site.releases_s.append(float(t_s))
        n = site.n_sightings
        site.x_m = (site.x_m * n + x_m) / (n + 1)
        site.y_m = (site.y_m * n + y_m) / (n + 1)
        site.n_sightings = n + 1
        site.strength_sum_mps += max(float(strength_mps), 0.0)
        site.radius_sum_m += float(radius_m)
        site.last_seen_s = max(site.last_seen_s, float(t_s))
        return site

    def due(self, site: Site, t_s: float) -> float | None:
        """How long a visit at ``t_s`` stays worth it (None: the site is not due then)."""
        rules = self.rules
        period = site.period_s(rules.min_period_s)
        if period is None:
            return None
        last = site.releases_s[-1]
        n = max(math.ceil((t_s - rules.window_s - last) / period), 1)
        expected = last + n * period
        if expected - rules.lead_frac * period <= t_s <= expected + rules.window_s:
            return expected + rules.window_s - t_s
        return None

    def due_sites(
        self, x_m: float, y_m: float, t_s: float, radius_m: float, speed_mps: float
    ) -> list[DueSite]:
        """The recurring sites within ``radius_m`` that are due when the glider, flying at
        ``speed_mps``, would get there; nearest first (then by id)."""
        out = []
        for site in self.sites:
            if not site.recurring:
                continue
            d = math.hypot(site.x_m - x_m, site.y_m - y_m)
            if d > radius_m:
                continue
            left = self.due(site, t_s + d / speed_mps)
            if left is None:
                continue
            out.append(
                DueSite(site.id, site.x_m, site.y_m, site.radius_m, site.strength_mps, d, left)
            )
        out.sort(key=lambda c: (c.distance_m, c.site_id))
        return out
