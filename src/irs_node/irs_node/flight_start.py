"""How an IRS starts a flight: the stored position (the departure threshold) and a NAV start
as if aligned at the gate.
"""
from __future__ import annotations

import random
import zlib

from avionics_bus.units import DEG
from avionics_common import earth

from .constants import TWO_PI
from .strapdown import (
    ALIGN_MAX_LAT,
    SPEC_ACCEL_BIAS,
    StrapdownState,
    alignment_time,
    heading_sigma,
)


def stored_position_of(route_text: str) -> tuple[tuple[float, float, float], float | None]:
    """The IRU's stored position for a flight: the departure runway threshold (lat, lon
    rad, elevation m) and the runway's true heading (rad) or None (airport only)."""
    from navdata import parse_route

    route = parse_route(route_text)
    rw = route.departure_runway
    if rw is not None:
        return ((rw.threshold_lat_deg * DEG, rw.threshold_lon_deg * DEG, float(rw.elevation_m)),
                rw.heading_true_deg * DEG)
    ap = route.departure
    return (ap.lat_deg * DEG, ap.lon_deg * DEG, float(ap.elevation_m)), None


def gate_aligned_state(unit_name: str, seed: int, position, heading: float) -> StrapdownState:
    """A NAV start as if the unit had aligned at ``position`` before the flight: level
    within the accelerometer-bias tilt and on ``heading`` within the gyrocompass error
    of a full alignment there (one draw per unit and seed, deterministic)."""
    lat, lon, h = position
    rng = random.Random(zlib.crc32(unit_name.encode()) ^ (int(seed) * 0x9E3779B1))
    T = alignment_time(lat)
    tilt = SPEC_ACCEL_BIAS / earth.GAMMA_E
    sig = heading_sigma(min(abs(lat), ALIGN_MAX_LAT), T)
    return StrapdownState.from_euler(0.0, lat, lon, h, (0.0, 0.0, 0.0), rng.gauss(0.0, tilt),
                                     rng.gauss(0.0, tilt), (heading + rng.gauss(0.0, sig)) % TWO_PI)
