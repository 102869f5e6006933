"""The hand-flying pilot's lateral path: great-circle legs on the mean sphere (not the FMC's
geodesics), along- and cross-track distances; the leg the aircraft is on, the distance to go
and the bank command of the track-rate law with turn anticipation.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from avionics_bus.units import NM
from avionics_common import geodesy
from flight_model.dynamics import (
    AircraftState,
    G,
)

R_EARTH = geodesy.MEAN_EARTH_RADIUS_M   # the crew's great-circle steering (not the FMC's geodesics)


# ---------------------------------------------------------------------------- great circles
_bearing = geodesy.bearing_rad


_distance = geodesy.distance_m


def _wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@dataclass
class _Leg:
    a: tuple
    b: tuple
    length: float
    course: float        # initial course at a
    final: bool = False  # the final approach leg (centreline of the arrival runway)


def _clamp(x, lo, hi):
    return lo if x < lo else (hi if x > hi else x)


def _along_cross(leg: _Leg, lat: float, lon: float) -> tuple[float, float]:
    """(along-track distance from the leg's start, cross-track distance, + right), m, on the
    leg's great circle (mean sphere)."""
    d13 = _distance(*leg.a, lat, lon) / R_EARTH
    dbrg = _bearing(*leg.a, lat, lon) - leg.course
    xtk = math.asin(_clamp(math.sin(d13) * math.sin(dbrg), -1.0, 1.0))
    along = math.atan2(math.sin(d13) * math.cos(dbrg), math.cos(d13))
    return along * R_EARTH, xtk * R_EARTH


class LateralGuidanceMixin:
    """Which leg, how far to go, what bank (the pilot's lateral technique)."""

    # ------------------------------------------------------------------ the take-over
    def leg_for_position(self, lat: float, lon: float) -> int:
        """The leg the aircraft is on: of the legs whose end is still ahead (along-track
        short of the leg's length, at most 2 nm behind its start), the nearest by cross-track
        distance; the first leg whose end is ahead when none is that near (great circles)."""
        best, best_xtk = None, math.inf
        for i, lg in enumerate(self.legs):
            along, xtk = _along_cross(lg, lat, lon)
            if -2.0 * NM <= along < lg.length and abs(xtk) < best_xtk:
                best, best_xtk = i, abs(xtk)
        if best is not None:
            return best
        for i, lg in enumerate(self.legs):
            if _along_cross(lg, lat, lon)[0] < lg.length:
                return i
        return len(self.legs) - 1

    # ------------------------------------------------------------------ guidance helpers
    def distance_to_go(self, state: AircraftState) -> float:
        """Along the legs to the arrival threshold, m."""
        leg = self.legs[self.leg]
        d = _distance(state.lat_rad, state.lon_rad, *leg.b)
        for lg in self.legs[self.leg + 1:]:
            d += lg.length
        return d

    def _lateral_cached(self, state: AircraftState) -> float:
        """The lateral guidance at 10 Hz (50 Hz on the final approach below 1000 ft)."""
        if (state.t_s >= self._lat_next or (self.legs[self.leg].final and state.h_m - self.arrival.elevation_m < 300.0)):
            self._lat_bank = self._lateral(state)
            self._lat_next = state.t_s + 0.1 - 1e-9
        return self._lat_bank

    def _dtg_cached(self, state: AircraftState) -> float:
        """Distance to go, refreshed at 1 Hz and dead-reckoned in between."""
        if state.t_s >= self._dtg_next:
            self._dtg = self.distance_to_go(state)
            self._dtg_t = state.t_s
            self._dtg_next = state.t_s + 1.0 - 1e-9
            return self._dtg
        return self._dtg - state.ground_speed_m_s * (state.t_s - self._dtg_t)

    def _lateral(self, state: AircraftState) -> float:
        """Bank command from the legs (track-rate law)."""
        s = self.settings
        gs = max(state.ground_speed_m_s, 50.0)
        r_turn = gs * gs / (G * math.tan(s.max_bank_rad))
        leg = self.legs[self.leg]
        lat, lon = state.lat_rad, state.lon_rad
        if leg.final:
            rw = self.arrival
            along, cross = rw.along_cross(lat, lon)
            l_int = _clamp(0.08 * -along, 600.0, 2500.0)
            want = rw.heading_true_rad - math.atan2(cross, l_int)
        else:
            dtg = _distance(lat, lon, *leg.b)
            brg = _bearing(lat, lon, *leg.b)
            d13 = _distance(*leg.a, lat, lon)
            xtk = R_EARTH * math.asin(_clamp(math.sin(d13 / R_EARTH) * math.sin(_bearing(*leg.a, lat, lon) - leg.course), -1.0, 1.0))
            course = brg + math.atan2(xtk, max(dtg, 1.0))
            want = course - math.atan2(xtk, max(2.0 * r_turn, 3000.0)) * 1.0
            nxt = self.legs[self.leg + 1] if self.leg + 1 < len(self.legs) else None
            if nxt is not None:
                turn = abs(_wrap(nxt.course - course))
                anticipate = r_turn * math.tan(0.5 * min(turn, 2.5))
                if (dtg < max(anticipate, 200.0) or (dtg < 3000.0 and abs(_wrap(brg - state.track_rad)) > 1.6)
                        or _along_cross(leg, lat, lon)[0] >= leg.length):
                    self.leg += 1
                    return self._lateral(state)
        err = _wrap(want - state.track_rad)
        rate = 0.06 * err
        bank = math.atan(state.tas_m_s * rate / G)
        return _clamp(bank, -s.max_bank_rad, s.max_bank_rad)
