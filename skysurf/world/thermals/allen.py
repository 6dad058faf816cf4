"""Allen's updraft model (M. J. Allen, NASA/TM-2006-214382, 2006), altitude-dependent.

With h the height above ground, x = h / z_i and w* the convective velocity scale:

- mean outer radius  r_bar = 0.102 x^(1/3) (1 - 0.25 x) z_i, and r2 = max(10 m, r_bar);
- inner radius       r1 = (r1/r2) r2 with r1/r2 = 0.0011 r2 + 0.14 (0.8 from r2 = 600 m on);
- mean updraft       w_bar = w* x^(1/3) (1 - 1.1 x) (skysurf: held at 0 where negative, so
  nothing rises from 0.909 z_i up);
- peak updraft       w_c = 3 w_bar (r2^3 - r2^2 r1) / (r2^3 - r1^3), the core of a "rotated
  trapezoid" (flat to r1, linear to 0 at r2) whose mean over pi r2^2 is w_bar;
- bell shape         w_s = 1 / (1 + (k1 |r/r2 + k3|)^k2) + k4 r/r2, held at >= 0, with
  (k1..k4) from the row of :data:`SHAPE_TABLE` whose r1/r2 is nearest;
- downdraft ring     w_d = s_wd (pi/6) sin(pi r/r2) for r1 < r < 2 r2, held at <= 0, with
  s_wd = 2.5 (x - 0.5) for 0.5 < x <= 0.9 and 0 elsewhere;
- one thermal        w = w_s w_c + w_d w_bar, and nothing at or above z_i.

The environmental sink balances the updrafts' mass flux over the region at every height and
time. skysurf computes it from the live thermals' current flux (the lifecycle included),
exactly: the flux of one thermal per unit w* is 2 pi r2^2 (w_c/w* S_k - s_wd w_bar/w* / 2),
where S_k = int w_s(rho) rho d rho over the bell of table row k (a quadrature at import)
and -1/2 = int_1^2 (pi/6) sin(pi rho) rho d rho is the ring's. The sink is spread evenly over
the region's bounding box; Allen instead blends each updraft into the sink outside r1 and
estimates the flux as w_bar pi r_bar^2 (1 - s_wd). The thermal count follows Allen's
N = 0.6 A / (z_i r2) with r2 taken at h = 0.9 z_i (the top of the downdraft band), unless
the scenario sets a birth rate; N counts simultaneous thermals, so the birth rate is N over
the mean life.

Each thermal's amplitude ``tau(t) * core_mps`` is its own w* (the spawner gives every thermal
the scenario's w*); its ``radius_m`` is the model's ``reach_m`` = 2 max r2, so that
``s = r^2 / reach^2`` and the field's culling at ``far_s = 1`` loses nothing.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numpy.typing import NDArray

from skysurf.world.thermals.model import ThermalSite, register_thermal_model

__all__ = [
    "ALLEN",
    "SHAPE_TABLE",
    "AllenModel",
    "allen_count",
    "allen_inner_ratio",
    "allen_mean_radius_m",
    "allen_mean_updraft_mps",
    "allen_peak_mps",
]

FloatArray = NDArray[np.float64]

SHAPE_TABLE: tuple[tuple[float, float, float, float, float], ...] = (
    # r1/r2,  k1,     k2,      k3,      k4     (Allen 2006, Table 1)
    (0.14, 1.5352, 2.5826, -0.0113, -0.1950),
    (0.25, 1.5265, 3.6054, -0.0176, -0.1265),
    (0.36, 1.4866, 4.8356, -0.0320, -0.0818),
    (0.47, 1.2042, 7.7904, 0.0848, -0.0445),
    (0.58, 0.8816, 13.9720, 0.3404, -0.0216),
    (0.69, 0.7067, 23.9940, 0.5689, -0.0099),
    (0.80, 0.6189, 42.7965, 0.7157, -0.0033),
)
"""The bell shape's coefficients by r1/r2 ratio."""

_TABLE = np.array(SHAPE_TABLE)
_RATIO_EDGES = 0.5 * (_TABLE[1:, 0] + _TABLE[:-1, 0])  # a ratio picks the nearest row
MIN_RADIUS_M = 10.0
COUNT_HEIGHT_FRAC = 0.9
"""N = 0.6 A / (z_i r2) takes r2 at this fraction of z_i."""


def allen_mean_radius_m(x: FloatArray | float, zi_m: float) -> FloatArray:
    """r_bar = 0.102 x^(1/3) (1 - 0.25 x) z_i at x = h / z_i (0 outside (0, 1))."""
    x = np.asarray(x, dtype=float)
    inside = (x > 0.0) & (x < 1.0)
    xc = np.clip(x, 0.0, 1.0)
    return np.where(inside, 0.102 * np.cbrt(xc) * (1.0 - 0.25 * xc) * zi_m, 0.0)


def allen_inner_ratio(r2_m: FloatArray | float) -> FloatArray:
    """r1/r2 = 0.0011 r2 + 0.14, and 0.8 from r2 = 600 m on."""
    r2 = np.asarray(r2_m, dtype=float)
    return np.where(r2 < 600.0, 0.0011 * r2 + 0.14, 0.8)


def allen_mean_updraft_mps(x: FloatArray | float, w_star_mps: float) -> FloatArray:
    """w_bar = w* x^(1/3) (1 - 1.1 x), held at 0 where negative and outside (0, 1)."""
    x = np.asarray(x, dtype=float)
    xc = np.clip(x, 0.0, 1.0)
    w = w_star_mps * np.cbrt(xc) * (1.0 - 1.1 * xc)
    return np.where((x > 0.0) & (x < 1.0), np.maximum(w, 0.0), 0.0)


def allen_peak_mps(w_bar_mps: FloatArray | float, r1_m, r2_m) -> FloatArray:
    """w_c = 3 w_bar (r2^3 - r2^2 r1) / (r2^3 - r1^3)."""
    r1 = np.asarray(r1_m, dtype=float)
    r2 = np.asarray(r2_m, dtype=float)
    return 3.0 * np.asarray(w_bar_mps) * (r2**3 - r2**2 * r1) / (r2**3 - r1**3)


def allen_count(area_m2: float, zi_m: float) -> float:
    """Allen's number of simultaneous thermals N = 0.6 A / (z_i r2), r2 at 0.9 z_i."""
    r2 = max(MIN_RADIUS_M, float(allen_mean_radius_m(COUNT_HEIGHT_FRAC, zi_m)))
    return 0.6 * area_m2 / (zi_m * r2)


def _row_of(ratio: float) -> int:
    """The table row whose r1/r2 is nearest ``ratio`` (scalar)."""
    for k, edge in enumerate(_RATIO_EDGES.tolist()):
        if ratio < edge:
            return k
    return len(SHAPE_TABLE) - 1


def _bell(rho: FloatArray, k1, k2, k3, k4) -> FloatArray:
    """w_s(rho) = 1 / (1 + (k1 |rho + k3|)^k2) + k4 rho, held at >= 0, zero from rho = 2."""
    ws = 1.0 / (1.0 + (k1 * np.abs(rho + k3)) ** k2) + k4 * rho
    return np.where(rho < 2.0, np.maximum(ws, 0.0), 0.0)


def _bell_moments() -> FloatArray:
    """S_k = int_0^2 w_s(rho) rho d rho per table row (trapezoid rule, 200 001 points)."""
    rho = np.linspace(0.0, 2.0, 200_001)
    return np.array([np.trapezoid(_bell(rho, *row[1:]) * rho, rho) for row in SHAPE_TABLE])


_BELL_MOMENT = _bell_moments()
_BELL_MOMENTS = tuple(_BELL_MOMENT.tolist())
_RING_MOMENT = -0.5  # int_1^2 (pi/6) sin(pi rho) rho d rho


_PAPER_SITE = ThermalSite()


@dataclasses.dataclass(frozen=True)
class AllenModel:
    """Allen's updraft over a site: boundary-layer height ``zi_m``, convective velocity scale
    ``w_star_mps`` (what the spawner gives each thermal), ground altitude and the region."""

    zi_m: float = 1500.0
    w_star_mps: float = 2.0
    site: ThermalSite = _PAPER_SITE
    name: str = "allen"
    far_s: float = 1.0  # s = r^2 / reach^2: nothing beyond the reach

    def __post_init__(self) -> None:
        if not (math.isfinite(self.zi_m) and self.zi_m > 0.0):
            raise ValueError(f"AllenModel.zi_m must be > 0, got {self.zi_m!r}")
        if not (math.isfinite(self.w_star_mps) and self.w_star_mps >= 0.0):
            raise ValueError(f"AllenModel.w_star_mps must be >= 0, got {self.w_star_mps!r}")

    # -- the model's geometry ----------------------------------------------------------------
    @property
    def reach_m(self) -> float:
        """2 max r2 over heights: r_bar peaks at h = z_i (0.0765 z_i), so 2 max(10, 0.0765 z_i)."""
        return 2.0 * max(MIN_RADIUS_M, 0.102 * 0.75 * self.zi_m)

    def heights(self, z_m: FloatArray) -> dict[str, FloatArray]:
        """Per altitude: r2, r1/r2, the table row, w_c/w*, w_bar/w* and s_wd."""
        x = (np.asarray(z_m, dtype=float) - self.site.ground_alt_m) / self.zi_m
        r2 = np.maximum(allen_mean_radius_m(x, self.zi_m), MIN_RADIUS_M)
        ratio = allen_inner_ratio(r2)
        wbar = allen_mean_updraft_mps(x, 1.0)
        wc = allen_peak_mps(wbar, ratio * r2, r2)
        s_wd = np.where((x > 0.5) & (x <= 0.9), 2.5 * (x - 0.5), 0.0)
        row = np.searchsorted(_RATIO_EDGES, ratio, side="right")
        return {"r2": r2, "ratio": ratio, "row": row, "wc": wc, "wbar": wbar, "s_wd": s_wd}

    def flux_per_amp_m2(self, z_m: FloatArray | float) -> FloatArray:
        """One thermal's mass flux per unit amplitude (w*) at altitude z: int w dA / w*."""
        h = self.heights(np.asarray(z_m, dtype=float))
        bell = _BELL_MOMENT[h["row"]]
        ring = h["s_wd"] * h["wbar"] * _RING_MOMENT
        return 2.0 * math.pi * h["r2"] ** 2 * (h["wc"] * bell + ring)

    # -- the protocol ------------------------------------------------------------------------
    def profile(self, s: FloatArray, z_m: FloatArray | None) -> FloatArray:
        if z_m is None:
            raise ValueError("the allen thermal model needs the altitude")
        h = self.heights(z_m)
        rho = np.sqrt(s) * (self.reach_m / h["r2"])
        # Both terms are zero from rho = 2 on, where most (position, thermal) pairs of a map
        # lie: evaluate them only nearer (the same arithmetic per element; w_c, w_bar and
        # s_wd are never negative, so the rest is +0.0 as the full evaluation gives).
        out = np.zeros(rho.shape)
        near = np.nonzero(rho < 2.0)
        if near[0].size == 0:
            return out
        r = rho[near]

        def at(a: FloatArray) -> FloatArray:
            return np.broadcast_to(a, rho.shape)[near]

        k = _TABLE[h["row"]]
        ws = _bell(r, at(k[..., 1]), at(k[..., 2]), at(k[..., 3]), at(k[..., 4]))
        ring = (math.pi / 6.0) * np.sin(math.pi * r)
        ring = np.where(r > at(h["ratio"]), np.minimum(ring, 0.0), 0.0)
        out[near] = ws * at(h["wc"]) + ring * at(h["s_wd"]) * at(h["wbar"])
        return out

    def _scalar_height(self, z_m: float) -> tuple[float, float, float, float, float, int]:
        """x, r2, r1/r2, w_bar/w*, w_c/w* and the table row at one altitude (plain Python)."""
        x = (z_m - self.site.ground_alt_m) / self.zi_m
        if not 0.0 < x < 1.0:
            return x, MIN_RADIUS_M, 0.0, 0.0, 0.0, 0
        cx = x ** (1.0 / 3.0)
        r2 = max(MIN_RADIUS_M, 0.102 * cx * (1.0 - 0.25 * x) * self.zi_m)
        wbar = max(cx * (1.0 - 1.1 * x), 0.0)
        ratio = 0.0011 * r2 + 0.14 if r2 < 600.0 else 0.8
        wc = 3.0 * wbar * (1.0 - ratio) / (1.0 - ratio**3)
        return x, r2, ratio, wbar, wc, _row_of(ratio)

    def contribution_mps(self, amp_mps: float, s: float, z_m: float | None) -> float:
        """The same sum as ``profile``, in plain Python (the flight loop's fast path)."""
        if z_m is None:
            raise ValueError("the allen thermal model needs the altitude")
        x, r2, ratio, wbar, wc, row = self._scalar_height(z_m)
        if wbar == 0.0:
            return 0.0
        rho = math.sqrt(s) * self.reach_m / r2
        if rho >= 2.0:
            return 0.0
        _, k1, k2, k3, k4 = SHAPE_TABLE[row]
        w = max(1.0 / (1.0 + (k1 * abs(rho + k3)) ** k2) + k4 * rho, 0.0) * wc
        if 0.5 < x <= 0.9 and rho > ratio:
            w += min((math.pi / 6.0) * math.sin(math.pi * rho), 0.0) * 2.5 * (x - 0.5) * wbar
        return amp_mps * w

    def sink_mps(self, amp_sum_mps: float, x_m, y_m, z_m):
        """The environmental sink: minus the live thermals' flux spread over the region box
        (``amp_sum_mps`` is the sum of their amplitudes tau core); zero outside the box.
        Scalars in, a float out (the flight loop's path); arrays in, an array out."""
        site = self.site
        if np.ndim(x_m) == 0 and np.ndim(y_m) == 0 and np.ndim(z_m) == 0:
            if not (site.x_min_m <= x_m <= site.x_max_m and site.y_min_m <= y_m <= site.y_max_m):
                return 0.0
            x, r2, _, wbar, wc, row = self._scalar_height(z_m)
            s_wd = 2.5 * (x - 0.5) if 0.5 < x <= 0.9 else 0.0
            flux = 2.0 * math.pi * r2 * r2 * (wc * _BELL_MOMENTS[row] + s_wd * wbar * _RING_MOMENT)
            return -amp_sum_mps * flux / site.area_m2
        x = np.asarray(x_m, dtype=float)
        y = np.asarray(y_m, dtype=float)
        inside = (site.x_min_m <= x) & (x <= site.x_max_m) & (site.y_min_m <= y)
        inside &= y <= site.y_max_m
        w = -amp_sum_mps * self.flux_per_amp_m2(z_m) / site.area_m2
        return np.where(inside, w, 0.0)

    # -- hooks the scenario uses -------------------------------------------------------------
    def configured(self, options, site: ThermalSite) -> AllenModel:
        """This model with the scenario's ``[thermals.allen]`` values over its site."""
        if options is None:
            return dataclasses.replace(self, site=site)
        return dataclasses.replace(
            self, zi_m=options.zi_m, w_star_mps=options.w_star_mps, site=site
        )

    def spawn_overrides(self, rate_set: bool, mean_life_s: float) -> dict[str, float]:
        """What the spawner takes from the model: every thermal's radius (the reach) and
        amplitude (w*), and unless the scenario sets a rate, Allen's count over the mean life."""
        out = {
            "radius_min_m": self.reach_m,
            "radius_max_m": self.reach_m,
            "core_min_mps": self.w_star_mps,
            "core_max_mps": self.w_star_mps,
        }
        if not rate_set:
            n = allen_count(self.site.area_m2, self.zi_m)
            out["rate_per_km2_h"] = n / (self.site.area_m2 / 1e6) / (mean_life_s / 3600.0)
        return out


ALLEN = register_thermal_model(AllenModel())
