"""The FMC's performance model: the air at a pressure altitude (ISA + the forecast deviation),
the aircraft's drag, thrust ratings and fuel flow (with the PERF FACTORs), the forecast wind
along the path, the estimated buffet boundary and the turn radius.
"""
from __future__ import annotations

import bisect
import math

from avionics_bus.units import G0, NM
from avionics_common import atmosphere as atm
from avionics_common.aircraft import CLEAN, AircraftPerformance
from avionics_common.atmosphere import StandardAtmosphere
from avionics_common.winds import NoWind

# Buffet onset (estimated; the aircraft file has none): the high-speed boundary lies
# BUFFET_MACH_MARGIN above the Korn drag-divergence Mach of the same CL (performance.py), the
# low-speed boundary falls from 0.95 CLmax(clean) at M0.2 by BUFFET_LOW_SLOPE per unit Mach.
# With them the B744 at M0.85 has CL_bo = 0.74, i.e. a 1.3 g buffet-limited level near
# FL395 at 293 t: Boeing 747-400 max-altitude charts (recalled) put the 1.3 g limit at about
# FL390-400 for that weight.
BUFFET_MACH_MARGIN = 0.025


BUFFET_LOW_SLOPE = 0.55


def turn_radius(ground_speed_m_s: float, bank_rad: float) -> float:
    """Turn radius R = GS^2 / (g tan(bank)) (eq. 3.65, SI); the arc is R * course change."""
    return ground_speed_m_s * ground_speed_m_s / (G0 * math.tan(bank_rad))


# ============================================================================ the model
class _Air:
    __slots__ = ("hp", "t", "p", "rho", "a", "ratio", "h")

    def __init__(self, hp, t, p, rho, a, ratio, h):
        self.hp, self.t, self.p, self.rho, self.a, self.ratio, self.h = hp, t, p, rho, a, ratio, h


_cas_to_mach = atm.cas_to_mach_unchecked
_mach_to_cas = atm.mach_to_cas_unchecked
_crossover_pressure = atm.crossover_pressure_unchecked


def buffet_cl(perf: AircraftPerformance, mach: float) -> float:
    """Buffet-onset lift coefficient (1 g basis) at a Mach number (estimated, see BUFFET_* above)."""
    high = (perf.mdd_at_zero_cl + BUFFET_MACH_MARGIN - mach) / perf.mdd_per_cl
    low = perf.cl_max(CLEAN) * (0.95 - BUFFET_LOW_SLOPE * max(0.0, mach - 0.2))
    return max(0.0, min(high, low))


class _Model:
    """Aircraft + forecast: the per-step physics (drag, thrust, fuel flow, wind, speeds)."""

    def __init__(self, perf: AircraftPerformance, isa_deviation_k: float = 0.0, wind=None, path=None):
        self.perf = perf
        self.n = perf.engine.count
        self.dev = float(isa_deviation_k)
        self.atm = StandardAtmosphere(self.dev)
        self.wind = wind if wind is not None else NoWind()
        self.calm = isinstance(self.wind, NoWind)
        self.path = path
        self._air = {}
        # VS1G = k sqrt(m) (EAS = CAS at sea level), per detent
        self.vs_k = [perf.stall_speed_cas(1.0e5, perf.configuration(d.index)) / math.sqrt(1.0e5)
                     for d in perf.detents]
        self.configs = {}

    def air(self, hp: float) -> _Air:
        a = self._air.get(hp)
        if a is None:
            s = self.atm.at_pressure_altitude(hp)
            t_std = s.temperature_k - self.dev
            h = self.atm.altitude_from_pressure(s.pressure_pa) if self.dev else hp
            a = _Air(hp, s.temperature_k, s.pressure_pa, s.density_kg_m3, s.speed_of_sound_m_s,
                     s.temperature_k / t_std, h)
            if len(self._air) > 20000:
                self._air.clear()
            self._air[hp] = a
        return a

    def config(self, detent: int, gear: bool):
        key = (detent, gear)
        c = self.configs.get(key)
        if c is None:
            c = self.configs[key] = self.perf.configuration(detent, gear)
        return c

    def vs1g(self, mass, detent):
        return self.vs_k[detent] * math.sqrt(mass)

    def tas(self, cas, air):
        return _cas_to_mach(cas, air.p) * air.a

    def cas(self, tas, air):
        return _mach_to_cas(tas / air.a, air.p)

    def drag(self, mass, tas, air, config=CLEAN, load_factor=1.0):
        return self.perf.drag_force(mass, tas, air.rho, tas / air.a, config, load_factor)

    def thrust(self, rating, air, mach):
        if rating == "idle":
            return self.n * self.perf.idle_thrust(air.p, air.t, mach)
        return self.n * self.perf.max_thrust(rating, air.p, air.t, mach)

    def fuel_flow(self, thrust_total, air, mach):
        return self.n * self.perf.fuel_flow(thrust_total / self.n, air.p, air.t, mach)

    def wind_components(self, s, air):
        """(along-track, crosswind) at distance s along the path, m/s."""
        if self.calm or self.path is None:
            return 0.0, 0.0
        lat, lon, crs = self.path.position(s)
        wn, we = self.wind.wind_at(math.radians(lat), math.radians(lon), air.h)
        c, sn = math.cos(math.radians(crs)), math.sin(math.radians(crs))
        return wn * c + we * sn, -wn * sn + we * c

    def ground_speed(self, tas, s, air):
        """Wind triangle: sqrt(V^2 - Xw^2) + along-track wind (eq. 3.52)."""
        if self.calm or self.path is None:
            return tas
        along, cross = self.wind_components(s, air)
        gs = math.sqrt(max(tas * tas - cross * cross, 1.0)) + along
        return gs if gs > 0.1 * tas else 0.1 * tas   # a wind near the airspeed: keep the step finite


# ============================================================================ the path (lateral)
class _Path:
    """Cumulative distance along the route's geodesic legs -> position and course (for winds)."""

    def __init__(self, points_latlon, leg_lengths, sample_m=100.0 * NM):
        from geographiclib.geodesic import Geodesic

        geod = Geodesic.WGS84
        self.s, self.lat, self.lon, self.crs = [], [], [], []
        s0 = 0.0
        for (la1, lo1), (la2, lo2), length in zip(points_latlon, points_latlon[1:], leg_lengths):
            line = geod.InverseLine(la1, lo1, la2, lo2)
            n = max(1, int(math.ceil(length / sample_m)))
            for k in range(n + 1):
                if k == 0 and self.s and abs(self.s[-1] - s0) < 1e-6:
                    # leg start: keep the previous leg's end point but take the new course
                    pos = line.Position(0.0)
                    self.crs[-1] = pos["azi2"] % 360.0
                    continue
                pos = line.Position(length * k / n)
                self.s.append(s0 + length * k / n)
                self.lat.append(pos["lat2"])
                self.lon.append(pos["lon2"])
                self.crs.append(pos["azi2"] % 360.0)
            s0 += length
        if not self.s:
            self.s, self.lat, self.lon, self.crs = [0.0], [points_latlon[0][0]], [points_latlon[0][1]], [0.0]

    def position(self, s):
        i = bisect.bisect_right(self.s, s) - 1
        if i < 0:
            i = 0
        if i >= len(self.s) - 1:
            return self.lat[-1], self.lon[-1], self.crs[-1]
        s0, s1 = self.s[i], self.s[i + 1]
        w = (s - s0) / (s1 - s0) if s1 > s0 else 0.0
        c0, c1 = self.crs[i], self.crs[i + 1]
        dc = (c1 - c0 + 180.0) % 360.0 - 180.0
        dlon = (self.lon[i + 1] - self.lon[i] + 180.0) % 360.0 - 180.0   # across the antimeridian too
        lon = (self.lon[i] + w * dlon + 180.0) % 360.0 - 180.0
        return self.lat[i] + w * (self.lat[i + 1] - self.lat[i]), lon, (c0 + w * dc) % 360.0
