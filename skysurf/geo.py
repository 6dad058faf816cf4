"""Local flat-earth frame over the region of interest (x east, y north, metres) and geodesy.

One fixed geodetic origin per scenario: the RoI's south-west corner. The mapping is the
local tangent-plane approximation with the WGS-84 radii of curvature at the origin; over
a 6 km area its error against the ellipsoid is below a millimetre-per-metre, and it is
exactly invertible, so initial conditions and read-back agree to rounding.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

WGS84_A_M = 6378137.0
WGS84_E2 = 6.69437999014e-3


@dataclass(frozen=True)
class GeodeticOrigin:
    """Geodetic position of the local frame's origin (degrees, metres above sea level)."""

    lat_deg: float = 43.6
    lon_deg: float = 1.45
    alt_m: float = 0.0

    @property
    def _radii_m(self) -> tuple[float, float]:
        """Meridional and prime-vertical radii of curvature at the origin."""
        s = math.sin(math.radians(self.lat_deg))
        w = 1.0 - WGS84_E2 * s * s
        return WGS84_A_M * (1.0 - WGS84_E2) / w**1.5, WGS84_A_M / math.sqrt(w)

    def to_geodetic_rad(self, x_m: float, y_m: float) -> tuple[float, float]:
        """(latitude, longitude) in radians of a local point."""
        m_m, n_m = self._radii_m
        lat0 = math.radians(self.lat_deg)
        return lat0 + y_m / m_m, math.radians(self.lon_deg) + x_m / (n_m * math.cos(lat0))

    def to_local_m(self, lat_rad: float, lon_rad: float) -> tuple[float, float]:
        """(x east, y north) in metres of a geodetic point."""
        m_m, n_m = self._radii_m
        lat0 = math.radians(self.lat_deg)
        x_m = (lon_rad - math.radians(self.lon_deg)) * n_m * math.cos(lat0)
        return x_m, (lat_rad - lat0) * m_m

    def scale_m_per_rad(self) -> tuple[float, float]:
        """Metres per radian of longitude (east) and of latitude (north), for hot loops."""
        m_m, n_m = self._radii_m
        return n_m * math.cos(math.radians(self.lat_deg)), m_m
