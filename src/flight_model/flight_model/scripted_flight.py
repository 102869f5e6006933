"""Test tools: ``fly_scripted`` flies the plant alone with the scripted pilot, gate to gate,
for the performance tests, and returns a ``FlightLog``. Not used in a flight of the avionics.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from flight_model.dynamics import (
    FT,
    Dynamics,
    Runway,
)

from .pilot import ScriptedPilot
from .pilot_legs import _distance

__all__ = ["runway", "FlightLog", "fly_scripted"]   # and WSSS_02C, WMKK_32L (module __getattr__)


def runway(airport: str, ident: str) -> Runway:
    """The plant's ``Runway`` of a navigation-database runway (the one a flight's route gives)."""
    from navdata import get_database

    from .core import to_runway

    return to_runway(get_database().runway(airport, ident))


def __getattr__(name: str):
    # the demo's runways, from the navigation database when first asked for
    if name in _DEMO_RUNWAYS:
        rw = globals()[name] = runway(*_DEMO_RUNWAYS[name])
        return rw
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


_DEMO_RUNWAYS = {"WSSS_02C": ("WSSS", "02C"), "WMKK_32L": ("WMKK", "32L")}


# ---------------------------------------------------------------------------- a whole flight
@dataclass
class FlightLog:
    """Summary of ``fly_scripted``: phase times, extremes, the take-off and touchdown records."""

    aircraft: str
    completed: bool
    time_s: float
    fuel_burned_kg: float
    ground_distance_m: float
    phases: list
    liftoff: object
    touchdown: object
    takeoff_distance_35ft_m: float | None
    max_cas_over_vmo_m_s: float
    max_mach_over_mmo: float
    max_bank_rad: float
    load_factor_range: tuple
    tail_strike: bool
    stalled: bool
    vfe_exceeded_m_s: float
    max_altitude_m: float
    min_cas_margin: float          # min CAS / VS1G(config) airborne
    nan_seen: bool
    states: list = field(default_factory=list)


def fly_scripted(perf, departure: Runway | None = None, arrival: Runway | None = None, *, mass_kg: float,
                 fuel_by_tank_kg, cruise_altitude_m: float, cruise_mach: float, route_points=(),
                 atmosphere=None, winds=None, dt: float = 0.02, max_time_s: float = 3.0 * 3600.0,
                 keep_every: int = 0, seed: int = 0) -> FlightLog:
    """Fly a whole scripted flight in-process (no ROS): Engines + Dynamics + ScriptedPilot at ``dt``
    (default WSSS 02C to WMKK 32L)."""
    departure = departure or runway("WSSS", "02C")
    arrival = arrival or runway("WMKK", "32L")
    from avionics_common.atmosphere import StandardAtmosphere
    from flight_model.engines import Engines

    atm = atmosphere or StandardAtmosphere()
    dyn = Dynamics(perf, atm, winds, runways=(departure, arrival))
    eng = Engines(perf, seed=seed)
    pilot = ScriptedPilot(perf, departure, arrival, cruise_altitude_m, cruise_mach, route_points)
    pilot.reversers = eng.reverser_fitted
    state = dyn.reset_on_runway(departure, mass_kg, fuel_by_tank_kg, flap_lever=pilot.to_flap)
    m0 = state.mass_kg
    lim = perf.limits
    d35 = None
    over_vmo = -math.inf
    over_mmo = -math.inf
    max_bank = 0.0
    n_lo, n_hi = math.inf, -math.inf
    vfe_exc = -math.inf
    hmax = -math.inf
    margin = math.inf
    stalled = False
    nan = False
    kept = []
    vs_cache = {}
    steps = int(max_time_s / dt)
    for k in range(steps):
        air = atm.at_altitude(state.h_m)
        c = pilot.controls(state, air, dt)
        out = eng.step(c.thrust_lever, air, state.mach, dt, weight_on_wheels=state.on_ground)
        state = dyn.step(c, out.thrust_n, out.fuel_flow_kg_s, dt)
        if state.h_m != state.h_m or state.tas_m_s != state.tas_m_s:
            nan = True
            break
        if keep_every and k % keep_every == 0:
            kept.append(state)
        if d35 is None and state.liftoff is not None and state.height_agl_m >= 35 * FT:
            d35 = state.liftoff.ground_roll_m + _distance(state.liftoff.lat_rad, state.liftoff.lon_rad,
                                                          state.lat_rad, state.lon_rad)
        over_vmo = max(over_vmo, state.cas_m_s - lim.vmo_cas)
        over_mmo = max(over_mmo, state.mach - lim.mmo)
        hmax = max(hmax, state.h_m)
        if not state.on_ground:
            max_bank = max(max_bank, abs(state.bank_rad))
            if state.height_agl_m > 50 * FT:
                n_lo, n_hi = min(n_lo, state.load_factor), max(n_hi, state.load_factor)
            fd = state.flap_detent
            if state.flap_position > 0.0:
                vfe = min(pilot.vfe[fd], pilot.vfe[min(fd + 1, len(pilot.vfe) - 1)] if state.flap_position % 1 else math.inf)
                vfe_exc = max(vfe_exc, state.cas_m_s - vfe)
            key = (round(state.mass_kg, -2), state.flap_detent)
            vs = vs_cache.get(key)
            if vs is None:
                vs = vs_cache[key] = perf.stall_speed_cas(state.mass_kg, perf.configuration(state.flap_detent))
            margin = min(margin, state.cas_m_s / vs)
            stalled = stalled or state.stalled
        if pilot.phase == "stopped":
            break
    return FlightLog(perf.type, pilot.phase == "stopped" and not nan, state.t_s, m0 - state.mass_kg,
                     state.ground_distance_m, list(pilot.log), state.liftoff, state.touchdown, d35, over_vmo,
                     over_mmo, max_bank, (n_lo, n_hi), state.tail_strike, stalled, vfe_exc, hmax, margin, nan, kept)
