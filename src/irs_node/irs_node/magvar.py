"""IRS magnetic variation: the World Magnetic Model (pygeomag) on a cached grid.
"""
from __future__ import annotations

import math

from avionics_bus.units import DEG

from .constants import MAG_EPOCH


class MagneticVariation:
    """World Magnetic Model declination (rad, east positive), trilinear between cached
    WMM values on a ``step_deg`` x ``step_deg`` x ``alt_step_km`` grid.

    A WMM evaluation costs ~100-200 us; the grid needs 8 of them per new cell (every
    ~30 nm of flight) and the cache is shared by every instance in the process, so
    the per-step cost is a few multiplications. Interpolation error: a few thousandths
    of a degree away from the magnetic poles (checked against direct WMM in the tests).
    """

    _cache: dict = {}
    _geomag = None

    def __init__(self, epoch: float = MAG_EPOCH, step_deg: float = 0.5, alt_step_km: float = 6.0):
        self.epoch = float(epoch)
        self.step = float(step_deg)
        self.alt_step = float(alt_step_km)
        self._cell = None
        self._coef = None
        self.evaluations = 0

    @classmethod
    def _model(cls):
        if cls._geomag is None:
            from pygeomag import GeoMag

            cls._geomag = GeoMag()
        return cls._geomag

    def exact(self, lat_deg: float, lon_deg: float, alt_km: float) -> float:
        """The WMM declination at a point, deg (no cache)."""
        lon = (lon_deg + 180.0) % 360.0 - 180.0
        lat = max(-89.99, min(89.99, lat_deg))
        return self._model().calculate(glat=lat, glon=lon, alt=alt_km, time=self.epoch,
                                       allow_date_outside_lifespan=True).d

    def _corner(self, i: int, j: int, k: int) -> float:
        key = (self.epoch, self.step, self.alt_step, i, j, k)
        v = self._cache.get(key)
        if v is None:
            v = self.exact(i * self.step, j * self.step, k * self.alt_step)
            self._cache[key] = v
            self.evaluations += 1
        return v

    def __call__(self, lat: float, lon: float, height_m: float) -> float:
        x = lat / DEG / self.step
        y = ((lon / DEG + 180.0) % 360.0 - 180.0) / self.step
        z = max(0.0, height_m) / 1000.0 / self.alt_step
        i, j, k = math.floor(x), math.floor(y), math.floor(z)
        if (i, j, k) != self._cell:
            c = self._corner
            self._coef = [c(i + a, j + b, k + d) for a in (0, 1) for b in (0, 1) for d in (0, 1)]
            self._cell = (i, j, k)
        u, v, w = x - i, y - j, z - k
        c000, c001, c010, c011, c100, c101, c110, c111 = self._coef
        c00 = c000 + (c001 - c000) * w
        c01 = c010 + (c011 - c010) * w
        c10 = c100 + (c101 - c100) * w
        c11 = c110 + (c111 - c110) * w
        c0 = c00 + (c01 - c00) * v
        c1 = c10 + (c11 - c10) * v
        return (c0 + (c1 - c0) * u) * DEG
