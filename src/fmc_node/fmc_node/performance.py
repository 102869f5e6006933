"""FMC performance function: trajectory prediction, ECON speeds, optimum and maximum altitude,
trip fuel and reserves (no ROS; pure Python on floats, SI inside).

API (for the FMC's navigation, guidance and CDU)::

    pred = predict(route, "b744", cruise_altitude_m=350 * 100 * FT, cost_index_kg_min=80.0,
                   takeoff_mass_kg=300000.0)            # or zero_fuel_mass_kg= + fuel_kg=
    pred.points            # PredictedPoint per route point and pseudo-waypoint, in order
    pred.top_of_climb, pred.top_of_descent, pred.trip_fuel_kg, pred.trip_time_s, pred.reserves
    pred.speeds            # SpeedSchedule flown (ECON or selected through ProfileOptions)
    pred.trajectory        # TrajectorySample per integration step (for plots and guidance)
    pred.messages          # FMC messages (UNABLE CRZ ALT, INSUFFICIENT FUEL, DRAG REQUIRED, ...)
    econ_mach(...), econ_speeds(...), maximum_altitude(...), optimum_altitude(...), turn_radius(...)

Modules: this one has ``predict`` and its assembly (route points, masses, the run of the
profile, the fitted level, the predicted points, the reserves); ``perf_types`` the entries,
errors and results; ``perf_model`` the aircraft-and-forecast model; ``profile`` with
``profile_state``, ``profile_climb`` and ``profile_descent`` the vertical profile's
integration; ``econ`` the ECON speeds and the maximum and optimum altitudes.

Trip fuel and time run from brake release (take-off roll at the take-off rating) to the
arrival runway threshold (crossed at 50 ft); taxi fuel is not included. Distances are
along the legs from the departure threshold; times are elapsed since brake release.

Source: the seed thesis, chapter 3 (section numbers and equation numbers below are its own).
Every equation is written in SI (m, s, kg, N, K, Pa); knots, feet and nautical miles appear
only at the edges (defaults, messages).

The performance database
------------------------
In the aircraft the FMC's performance database is a separate model of the same aircraft
(drag, thrust, fuel flow, envelope; section 3.2). Here it is the SAME data file the flight
model flies (``ros2_ws/aircraft/<type>.yaml`` through ``avionics_common.aircraft.
load_aircraft``): drag polar, thrust ratings ``max_thrust(rating, p, T, M)`` for
``takeoff``/``max_climb``/``max_cruise``/``idle``, fuel flow, masses and limits. That is what
makes a 1 % agreement with the flight model's own burn a meaningful check of the
prediction's integration (and not of two different aircraft models). The file carries no
buffet boundary; the one used for the maximum altitude is estimated here (``buffet_cl``).

Trajectory prediction (sections 3.3, 3.4.3, 3.8, 3.9)
------------------------------------------------------
The flight plan (``navdata.Route``: departure runway, en-route points with their altitude
and speed constraints, arrival runway) is flown along its WGS-84 geodesic legs. The
vertical profile is integrated in steps; each step is a "maneuver type" of section 3.8 and
a step ends where a new one must start (speed change, crossover, speed limit, level-off,
constraint, T/C, T/D):

* unrestricted climb and descent (climb at the max-climb rating, descent at idle): FIXED
  ALTITUDE STEPS (pressure altitude, ``altitude_step_m``), eq. 3.50-3.53 in SI::

      V/S = ((T - D) V / (m g)) / (T_act/T_std + (V/g) dV/dh)        (3.50)
      dt  = dh / (V/S)                                              (3.51)
      ds  = dt (V_true + along-track wind)                          (3.52)
      dm  = dt * fuel flow(T)                                       (3.53)

  T_act/T_std is the ISA-deviation term (with a pressure-altitude step the geometric
  climb is T_act/T_std times larger, section 3.5.4); dV/dh is the change of true airspeed
  along the speed schedule: > 0 at constant CAS, < 0 at constant Mach in the troposphere,
  0 at constant Mach in the isothermal stratosphere. The CAS/Mach crossover altitude (where
  the schedule's CAS and Mach give the same TAS, eq. 3.10-3.11) ends a step. Ground speed
  is the wind triangle: sqrt(V^2 - crosswind^2) + along-track wind (eq. 3.52 when there is
  no crosswind). Each step is evaluated at its mid-point (the thesis's "average" T, D, V).
* restricted segments, a fixed flight-path angle or V/S (the 3-deg final approach, the
  geometric paths between descent constraints, level flight), eq. 3.54-3.55::

      V/S = GS tan(FPA)                                             (3.54)
      T   = m g (V/S / V) (T_act/T_std + (V/g) dV/dh) + D           (3.55)

  written with dV/dh (V/S) = dV/dt so that it also holds for level speed changes. Thrust
  below idle means drag is required (speedbrakes): the step burns idle fuel.
* speed changes: constant acceleration ``speed_change_accel_m_s2`` (0.6 m/s2, about 0.06 g)
  while the rest of the excess power climbs (the energy equation behind eq. 3.50 with dV/dt
  fixed); level decelerations at idle.
* cruise: FIXED DISTANCE STEPS (``cruise_step_m``) at constant Mach and level (T = D),
  ending at every waypoint.

Profile: take-off roll at the take-off rating (rolling friction 0.015), lift-off at VR =
1.10 VS1G(take-off flap), V2 + 10 kt (V2 = 1.18 VS1G) to the thrust reduction height
(1,500 ft), max-climb rating from there; at the acceleration height (3,000 ft) accelerate
with the flaps retracted on schedule (detent d - 1 once CAS >= 1.3 VS1G(d - 1)) to 250 kt,
climb at 250 kt to 10,000 ft (or the clean minimum manoeuvre speed + 5 kt if higher: FAR
91.117), accelerate, climb at the climb CAS to the crossover altitude and at the climb Mach
to the cruise level (T/C); cruise at the cruise Mach (step climbs optional); T/D and the
whole descent are computed BACKWARDS from the arrival runway so that the idle descent
meets the constraints: a 3-deg geometric final approach to the threshold (crossing it at
50 ft) in the landing configuration at VAPP = VREF + 5 kt (VREF = 1.23 VS1G(landing flap)),
a decelerating approach (VAPP from 5 nm, 12 kt more per nm further out, flaps as the speed
falls below VFE - 10 kt, gear down from 11 nm) level at the approach height (3,000 ft above
the threshold) back to the deceleration point (DECEL) where the descent speed is reached;
an idle descent at 250 kt below 10,000 ft, a level idle deceleration at 10,000 ft, an idle
descent at the descent CAS to the crossover and at the descent Mach to the cruise level.

Constraints (``RoutePoint.altitude_constraint`` / ``speed_constraint``): a constraint on a
waypoint in the first half of the route (by distance) is a climb constraint, in the second
half a descent constraint. Climb: at-or-below levels the climb off until the waypoint;
a speed constraint holds the climb at or below that CAS until the waypoint; an at-or-above
that the climb cannot make is reported (``UNABLE ...``). Descent (backwards): at-or-below
caps the path (a level segment after the waypoint); a speed constraint holds the descent
at or below that CAS from the waypoint on; an at-or-above that the idle path would miss
becomes a geometric segment (eq. 3.54-3.55) from the waypoint down to the next constraint
(or the DECEL point); "DRAG REQUIRED" when that path is steeper than idle.

Forecast: temperature is ISA + deviation (eq. 3.20-3.23, ``StandardAtmosphere``), winds any
``avionics_common.winds`` model (constant, layered, gridded forecast), looked up at the
position along the legs and the step's altitude.

Options (``ProfileOptions``): selected speeds instead of ECON, the procedure heights and
factors above, step sizes, step climbs (``step_climb_m``: every 200 nm, climb one step when
the maximum altitude allows it, the optimum altitude is at least half a step higher and more
than 300 nm remain), a V/S-limited descent (``descent_vs_limit_m_s``: restricted segments of
eq. 3.54-3.55 wherever the idle path would be steeper), the nominal bank of the turn radius
(eq. 3.65: R = GS^2 / (g tan(bank)), 25 deg by default, reported per waypoint with the
course change; the prediction integrates along the legs and does not cut the corners).
A route too short for the cruise level lowers it to the highest 1,000-ft level at which the
climb and the descent fit (``UNABLE CRZ ALT``).

Cost index (eq. 3.73-3.74)
--------------------------
Direct use cost = fuel price * fuel + time cost * time; dividing by the fuel price, the
FMC minimises ``fuel + CI * time``. CI here is in KILOGRAMS OF FUEL PER MINUTE (the Airbus
unit). Boeing's CI is in hundreds of pounds per hour: Boeing CI 80 = 8,000 lb/h = 60.5 kg/min
(``boeing_ci_to_kg_per_min``). CI 0 is maximum range; large CI is minimum time.

* ECON cruise Mach: the minimiser over Mach of (fuel flow + CI) / ground speed at the level
  (golden section), between 0.60 and the lowest of MMO - 0.02, the Mach of VMO - 10 kt and
  the Mach where the drag reaches the max-cruise thrust; rounded to 0.001.
* ECON climb CAS: the CAS (260 kt .. VMO - 10 kt) that minimises fuel + CI * time of the
  climb from 10,000 ft to the cruise level, including the acceleration at 10,000 ft, with
  the climbs that end earlier completed to a common distance (250 nm) at the ECON cruise
  (cost per metre (fuel flow + CI) / GS). ECON climb Mach = ECON cruise Mach.
* ECON descent CAS: the same rule for the idle descent from the cruise level to 10,000 ft
  (including the deceleration to 250 kt; 250 kt .. VMO - 10 kt, common distance 200 nm).
  ECON descent Mach = ECON cruise Mach.

Altitudes
---------
* maximum altitude: the lower of (a) the thrust limit, the highest level where the max-cruise
  rating still gives a 300 ft/min climb at the cruise Mach (eq. 3.50 at constant Mach), (b)
  the buffet limit, the highest level where 1.3 g (a 40-deg bank) keeps the lift coefficient
  at the buffet onset, and (c) the certified maximum operating altitude.
* optimum altitude: the level of the best specific range (ground distance per kg in still
  air) at the weight, flying the ECON Mach of that level for the cost index; searched up to
  the maximum altitude.

Reserves (``ReservePolicy``, documented policy)
-----------------------------------------------
Contingency 5 % of trip fuel + alternate fuel (a predicted 200-nm flight at FL250 from the
destination at the landing mass: take-off and climb, cruise, idle descent and approach,
ISA deviation as forecast, no wind; its take-off segment stands in for the missed
approach) + final reserve (30 min holding at 1,500 ft above the alternate, clean, at the
maximum-endurance (minimum fuel flow) CAS, not below 1.3 VS1G). This is the EU-OPS /
ICAO Annex 6 shape (contingency 5 %, alternate, final reserve 30 min at 1,500 ft).

Errors
------
Bad entries raise ``PredictionError`` subclasses (``ValueError``s) with a ``scratchpad`` text
for the CDU (``INVALID ENTRY``, ``MAX ALT FL365``, ...); route-string errors are the
``navdata.RouteError`` family.
"""
from __future__ import annotations

import bisect
import math

from avionics_bus.units import FT, KT, NM
from avionics_common.aircraft import AircraftPerformance, load_aircraft
from avionics_common.winds import NoWind, wind_direction_speed

from .econ import (
    _check_ci,
    _cruise_cost_per_m,
    _econ_climb_cas,
    _econ_descent_cas,
    _econ_mach,
    _holding,
    _max_altitude,
    _optimum_altitude,
    econ_mach,
    econ_speeds,
    maximum_altitude,
    optimum_altitude,
)
from .perf_model import _mach_to_cas, _Model, _Path, buffet_cl, turn_radius
from .perf_types import (
    CostIndexError,
    CruiseAltitudeAboveCeilingError,
    CruiseAltitudeAboveMaxAltitudeError,
    CruiseAltitudeTooLowError,
    FuelAboveCapacityError,
    MaxAltitude,
    PredictedPoint,
    Prediction,
    PredictionError,
    ProfileOptions,
    ReservePolicy,
    Reserves,
    SpeedSchedule,
    TowAboveMtowError,
    TrajectorySample,
    WeightEntryError,
    ZfwAboveMzfwError,
    boeing_ci_to_kg_per_min,
    kg_per_min_to_boeing_ci,
)
from .profile import _Profile
from .profile_state import _ClimbCeiling, _Rec, _Wpt

__all__ = [
    "PredictionError", "CruiseAltitudeAboveCeilingError", "CruiseAltitudeAboveMaxAltitudeError",
    "CruiseAltitudeTooLowError", "ZfwAboveMzfwError", "TowAboveMtowError", "FuelAboveCapacityError",
    "WeightEntryError", "CostIndexError",
    "ProfileOptions", "ReservePolicy", "SpeedSchedule", "MaxAltitude", "Reserves", "PredictedPoint",
    "TrajectorySample", "Prediction",
    "predict", "econ_mach", "econ_speeds", "maximum_altitude", "optimum_altitude", "buffet_cl",
    "turn_radius", "boeing_ci_to_kg_per_min", "kg_per_min_to_boeing_ci",
]


# ============================================================================ prediction
def _constraint(w: _Wpt, h, cas):
    ok = True
    if w.max_alt is not None and h > w.max_alt + 30.0:
        ok = False
    if w.min_alt is not None and h < w.min_alt - 30.0:
        ok = False
    if w.max_cas is not None and cas > w.max_cas + 1.0:
        ok = False
    return ok


def _alt_text(ac) -> str | None:
    """'A100', 'B240', 'A080B120', 'F240' (hundreds of feet) from an AltitudeConstraint."""
    if ac is None:
        return None
    lo, hi = ac.min_altitude_m, ac.max_altitude_m

    def h(x):
        return f"{round(x / FT / 100.0):03d}"

    if lo is not None and hi is not None:
        return f"F{h(lo)}" if abs(lo - hi) < 1.0 else f"A{h(lo)}B{h(hi)}"
    return f"A{h(lo)}" if lo is not None else f"B{h(hi)}"


def _route_wpts(route):
    pts = route.points
    legs = route.legs
    wpts = []
    s = 0.0
    for i, p in enumerate(pts):
        kind = "origin" if i == 0 else ("destination" if i == len(pts) - 1 else "waypoint")
        ac, sc = p.altitude_constraint, p.speed_constraint
        w = _Wpt(p.ident, kind, p.lat_deg, p.lon_deg, s,
                 ac.max_altitude_m if ac is not None else None, ac.min_altitude_m if ac is not None else None,
                 sc.max_cas_m_s if sc is not None else None, _alt_text(ac),
                 f"K{round(sc.max_cas_m_s / KT):03d}" if sc is not None else None)
        if i > 0:
            w.course_in = legs[i - 1].final_course_true_deg
        if i < len(legs):
            w.course_out = legs[i].initial_course_true_deg
            s += legs[i].distance_m
        wpts.append(w)
    return wpts, s


def _resolve_masses(perf, takeoff_mass_kg, zero_fuel_mass_kg, fuel_kg):
    m = perf.masses

    def num(name, v):
        if v is None:
            return None
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise WeightEntryError(f"{name} {v!r} is not a number")
        return float(v)

    tow, zfw, fuel = num("take-off mass", takeoff_mass_kg), num("ZFW", zero_fuel_mass_kg), num("fuel", fuel_kg)
    given = sum(x is not None for x in (tow, zfw, fuel))
    if given < 2 and tow is None:
        raise WeightEntryError("give the take-off mass, or the zero-fuel mass and the fuel on board")
    if given == 3 and abs(tow - zfw - fuel) > 1.0:
        raise WeightEntryError(f"take-off mass {tow:.0f} kg is not ZFW {zfw:.0f} kg + fuel {fuel:.0f} kg")
    if fuel is not None and fuel < 0.0:
        raise WeightEntryError(f"fuel {fuel:.0f} kg must not be negative")
    if fuel is not None and fuel > m.max_fuel + 0.5:
        raise FuelAboveCapacityError(f"fuel {fuel:.0f} kg is above the usable capacity {m.max_fuel:.0f} kg "
                                     f"of the {perf.type}", "INVALID ENTRY")
    if tow is None:
        tow = zfw + fuel
    elif zfw is None and fuel is not None:
        zfw = tow - fuel
    elif fuel is None and zfw is not None:
        fuel = tow - zfw
        if fuel < 0.0:
            raise WeightEntryError(f"take-off mass {tow:.0f} kg is below the ZFW {zfw:.0f} kg")
        if fuel > m.max_fuel + 0.5:
            raise FuelAboveCapacityError(f"fuel {fuel:.0f} kg (TOW - ZFW) is above the usable capacity "
                                         f"{m.max_fuel:.0f} kg of the {perf.type}", "INVALID ENTRY")
    if tow > m.mtow + 0.5:
        raise TowAboveMtowError(f"take-off mass {tow:.0f} kg is above the MTOW {m.mtow:.0f} kg of the "
                                f"{perf.type}", "INVALID ENTRY")
    if zfw is not None:
        if zfw > m.mzfw + 0.5:
            raise ZfwAboveMzfwError(f"zero-fuel mass {zfw:.0f} kg is above the MZFW {m.mzfw:.0f} kg of the "
                                    f"{perf.type}", "INVALID ENTRY")
        if zfw < m.oew:
            raise WeightEntryError(f"zero-fuel mass {zfw:.0f} kg is below the OEW {m.oew:.0f} kg of the {perf.type}")
    elif tow <= m.oew:
        raise WeightEntryError(f"take-off mass {tow:.0f} kg is not above the OEW {m.oew:.0f} kg of the {perf.type}")
    return tow, zfw, fuel


def _wind_text(wind):
    if wind is None or isinstance(wind, NoWind):
        return "calm"
    d = getattr(wind, "direction_from_deg", None)
    s = getattr(wind, "speed_m_s", None)
    if d is not None and s is not None:
        return f"{d % 360:03.0f}/{s / KT:.0f} kt"
    return repr(wind)


def predict(route, aircraft: AircraftPerformance | str = "b744", *, cruise_altitude_m: float,
            cost_index_kg_min: float | None = 80.0, takeoff_mass_kg: float | None = None,
            zero_fuel_mass_kg: float | None = None, fuel_kg: float | None = None,
            isa_deviation_k: float = 0.0, wind=None, options: ProfileOptions | None = None,
            reserve_policy: ReservePolicy | None = None, with_reserves: bool = True) -> Prediction:
    """Predict the flight along ``route`` (a ``navdata.Route``, or a route string).

    ``cruise_altitude_m``: pressure altitude (FL350 = 350 * 100 * 0.3048). Masses: the
    take-off mass alone (the fuel is then the required fuel, or TOW - MZFW if that is
    more), or ZFW with fuel, or TOW with fuel. ``cost_index_kg_min``: ECON speeds (kg/min);
    None with every speed given in ``options``. Raises ``PredictionError`` subclasses on bad
    entries, ``navdata.RouteError`` on a bad route string.
    """
    if isinstance(route, str):
        from navdata import parse_route

        route = parse_route(route)
    perf = load_aircraft(aircraft) if isinstance(aircraft, str) else aircraft
    opts = options or ProfileOptions()
    policy = reserve_policy or ReservePolicy()
    ci = _check_ci(cost_index_kg_min) if cost_index_kg_min is not None else None
    if isinstance(isa_deviation_k, bool) or not isinstance(isa_deviation_k, (int, float)) \
            or not -60.0 <= isa_deviation_k <= 60.0:
        raise PredictionError(f"ISA deviation {isa_deviation_k!r} K must be within -60..60 K")
    if isinstance(cruise_altitude_m, bool) or not isinstance(cruise_altitude_m, (int, float)) \
            or not math.isfinite(cruise_altitude_m):
        raise PredictionError(f"cruise altitude {cruise_altitude_m!r} is not a number")
    ceiling = perf.limits.max_operating_altitude
    if cruise_altitude_m > ceiling + 0.5:
        raise CruiseAltitudeAboveCeilingError(
            f"cruise level FL{cruise_altitude_m / FT / 100:03.0f} is above the {perf.type} ceiling "
            f"(maximum operating altitude {ceiling / FT:,.0f} ft)",
            f"MAX ALT FL{math.floor(ceiling / FT / 100):03d}")
    tow, zfw, fuel = _resolve_masses(perf, takeoff_mass_kg, zero_fuel_mass_kg, fuel_kg)
    if ci is None and None in (opts.climb_cas_m_s, opts.cruise_mach, opts.descent_cas_m_s):
        raise PredictionError("without a cost index give the climb CAS, cruise Mach and descent CAS")

    wpts, total = _route_wpts(route)
    path = _Path([(w.lat, w.lon) for w in wpts], [leg.distance_m for leg in route.legs])
    md = _Model(perf, isa_deviation_k, wind, path)
    messages: list[str] = []

    def elev_hp(rp, fallback):
        rec = rp.record
        e = getattr(rec, "elevation_m", None)
        if e is None:
            e = fallback
        return md.atm.pressure_altitude(float(e))

    dep_hp = elev_hp(route.points[0], route.departure.elevation_m)
    arr_hp = elev_hp(route.points[-1], route.arrival.elevation_m)
    if cruise_altitude_m < max(dep_hp + opts.acceleration_height_m, arr_hp + opts.approach_height_m) + 1000.0 * FT:
        raise CruiseAltitudeTooLowError(
            f"cruise level {cruise_altitude_m / FT:,.0f} ft is below the acceleration and approach heights "
            f"+ 1,000 ft", "INVALID ENTRY")

    # ---- speeds (ECON unless selected); a first landing-mass estimate for the descent speeds
    m_tc_guess = tow * 0.975
    mach = opts.cruise_mach if opts.cruise_mach is not None else _econ_mach(
        md, cruise_altitude_m, m_tc_guess, ci, *_mean_wind(md, path, total, cruise_altitude_m))
    _, ff_cr, gs_cr, _ = _cruise_cost_per_m(md, cruise_altitude_m, m_tc_guess, mach, 0.0)
    m_ld_guess = max(m_tc_guess - ff_cr / gs_cr * total, perf.masses.oew)
    speeds = _schedule(md, opts, ci, cruise_altitude_m, m_tc_guess, m_ld_guess, mach, dep_hp, arr_hp)

    prof = _run(md, opts, speeds, total, dep_hp, arr_hp, wpts, messages, cruise_altitude_m, tow, ci)
    if opts.cruise_mach is None:
        # ECON at the actual T/C weight; re-run when it moved
        mach2 = _econ_mach(md, prof["h_cruise"], prof["m_tc"], ci, *_mean_wind(md, path, total, prof["h_cruise"]))
        if abs(mach2 - speeds.cruise_mach) >= 0.001:
            speeds = _schedule(md, opts, ci, prof["h_cruise"], prof["m_tc"], prof["m_ld"], mach2, dep_hp, arr_hp)
            messages.clear()
            prof = _run(md, opts, speeds, total, dep_hp, arr_hp, wpts, messages, prof["h_cruise"], tow, ci)

    m_tc = prof["m_tc"]
    h_cr = prof["h_cruise"]
    if h_cr < cruise_altitude_m - 1.0:
        messages.insert(0, f"UNABLE CRZ ALT FL{cruise_altitude_m / FT / 100:03.0f}: the route is too short, "
                           f"cruise at FL{h_cr / FT / 100:03.0f}")
    maxalt = prof["max_alt"]
    # the optimum of the aircraft's economics, up to the certified ceiling: above the
    # maximum altitude when the weight is the limit (the crew then flies the maximum)
    opt_alt = _optimum_altitude(md, m_tc, ci if ci is not None else 0.0,
                                None if ci is not None and opts.cruise_mach is None else speeds.cruise_mach,
                                perf.limits.max_operating_altitude)
    trip_fuel = prof["trip_fuel"]
    landing = tow - trip_fuel
    if landing > perf.masses.mlw + 0.5:
        messages.append(f"LANDING WEIGHT {landing:.0f} kg ABOVE MLW {perf.masses.mlw:.0f} kg")

    # ---- reserves
    if with_reserves:
        reserves = _reserves(perf, policy, opts, isa_deviation_k, arr_hp, landing, trip_fuel, ci, speeds)
    else:
        reserves = Reserves(policy.contingency_fraction * trip_fuel, 0.0, 0.0, 0.0, policy.description)
    required = trip_fuel + reserves.total_kg
    if fuel is None:
        fuel = max(required, tow - perf.masses.mzfw)
        if fuel > perf.masses.max_fuel:
            raise FuelAboveCapacityError(
                f"required fuel {fuel:.0f} kg is above the usable capacity {perf.masses.max_fuel:.0f} kg of the "
                f"{perf.type}", "INSUFFICIENT FUEL")
        zfw = tow - fuel
    if fuel - trip_fuel < reserves.alternate_kg + reserves.final_reserve_kg - 0.5:
        messages.append(f"INSUFFICIENT FUEL: {fuel - trip_fuel:.0f} kg at destination, reserves need "
                        f"{reserves.alternate_kg + reserves.final_reserve_kg:.0f} kg (alternate + final)")
    elif fuel < required - 0.5:
        messages.append(f"FUEL BELOW REQUIRED: {fuel:.0f} kg on board, trip + reserves {required:.0f} kg "
                        f"(the contingency is not covered)")

    points = _assemble(md, opts, prof, wpts, fuel, messages)
    tc = next(p for p in points if p.ident == "(T/C)")
    td = next(p for p in points if p.ident == "(T/D)")
    traj = tuple(TrajectorySample(s, t, h, v, md.cas(v, md.air(h)) if v > 0 else 0.0,
                                  v / md.air(h).a, gs, m, f, ph)
                 for s, t, h, v, m, f, gs, ph in prof["samples"])
    return Prediction(
        aircraft=perf.type, route=getattr(route, "text", str(route)), cruise_altitude_m=h_cr,
        cost_index_kg_min=ci, isa_deviation_k=float(isa_deviation_k), wind=_wind_text(wind), speeds=speeds,
        points=tuple(points), trajectory=traj, trip_fuel_kg=trip_fuel, trip_time_s=prof["trip_time"],
        trip_distance_m=total, air_distance_m=prof["air_distance"], takeoff_mass_kg=tow,
        zero_fuel_mass_kg=zfw, fuel_on_board_kg=fuel, landing_mass_kg=landing, reserves=reserves,
        optimum_altitude_m=opt_alt, maximum_altitude=maxalt, top_of_climb=tc, top_of_descent=td,
        messages=tuple(dict.fromkeys(messages)), options=opts, manufacturer=perf.manufacturer)


def _mean_wind(md: _Model, path: _Path, total, hp):
    """Mean (along-track, crosswind) at a level over the middle 80 % of the route (for ECON)."""
    if md.calm:
        return 0.0, 0.0
    air = md.air(hp)
    n = 9
    al = cr = 0.0
    for k in range(n):
        a, c = md.wind_components(total * (0.1 + 0.8 * k / (n - 1)), air)
        al += a
        cr += abs(c)
    return al / n, cr / n


def _schedule(md, opts, ci, h_cr, m_tc, m_ld, mach, dep_hp, arr_hp) -> SpeedSchedule:
    clb_m = opts.climb_mach if opts.climb_mach is not None else mach
    des_m = opts.descent_mach if opts.descent_mach is not None else mach
    clb = opts.climb_cas_m_s if opts.climb_cas_m_s is not None else \
        _econ_climb_cas(md, opts, h_cr, m_tc / 0.99, clb_m, ci, dep_hp)
    des = opts.descent_cas_m_s if opts.descent_cas_m_s is not None else \
        _econ_descent_cas(md, opts, h_cr, m_ld, des_m, ci, arr_hp)
    econ = ci if (opts.climb_cas_m_s is None or opts.cruise_mach is None or opts.descent_cas_m_s is None) else None
    return SpeedSchedule(clb, clb_m, mach, des, des_m, econ)


def _run(md: _Model, opts, speeds, total, dep_hp, arr_hp, wpts, messages, h_cruise, tow, ci):
    """Climb, cruise and the backward descent, iterated on the landing mass; short routes."""
    for _attempt in range(12):
        pr = _Profile(md, opts, speeds, total, dep_hp, arr_hp, wpts, messages)
        clb = _Rec()
        try:
            st_tc = pr.climb(h_cruise, tow, clb)
        except _ClimbCeiling as exc:
            m = exc.m if exc.m is not None else tow
            ma = _max_altitude(md, m, speeds.cruise_mach)
            raise CruiseAltitudeAboveMaxAltitudeError(
                f"cruise level FL{h_cruise / FT / 100:03.0f} is above the maximum altitude "
                f"{ma.altitude_m / FT:,.0f} ft ({ma.limit} limit) at {m:.0f} kg: the climb stops near "
                f"FL{exc.h / FT / 100:03.0f}", f"MAX ALT FL{math.floor(ma.altitude_m / FT / 100):03d}") from None
        clb.mark("(T/C)")
        maxalt = _max_altitude(md, st_tc.m, speeds.cruise_mach)
        if h_cruise > maxalt.altitude_m + 0.5:
            raise CruiseAltitudeAboveMaxAltitudeError(
                f"cruise level FL{h_cruise / FT / 100:03.0f} is above the maximum altitude "
                f"{maxalt.altitude_m / FT:,.0f} ft ({maxalt.limit} limit) at the T/C weight {st_tc.m:.0f} kg",
                f"MAX ALT FL{math.floor(maxalt.altitude_m / FT / 100):03d}")
        # cruise to the end of the route (forward), recorded; T/D found against the descent
        crz = _Rec()
        st = st_tc.copy()
        stops = [w.s for w in wpts]
        step_fn = None
        if opts.step_climb_m:
            step_fn = _step_climb_fn(md, opts, speeds, total, ci)
        pr.cruise(st, crz, stops, step_fn)
        # landing mass iteration: descent backward from the threshold
        m_ld = crz.m[-1]
        h_top = h_cruise
        des = None
        x_td = 0.0
        for _ in range(8):
            des = _Rec()
            h_top = _interp_step(crz.s, crz.h, total - x_td) if opts.step_climb_m else h_cruise
            d_st = pr.descent(h_top, m_ld, des, ())
            geo = _geometric_segments(pr, des)
            if geo:
                des = _Rec()
                pr.drag_required = False
                d_st = pr.descent(h_top, m_ld, des, geo)
            x_td = d_st.s
            s_td = total - x_td
            m_at_td = _interp(crz.s, crz.m, s_td) if s_td >= st_tc.s else st_tc.m
            m_new = m_at_td - d_st.f
            if abs(m_new - m_ld) < 0.5:
                m_ld = m_new
                break
            m_ld = m_new
        des.mark("(T/D)")
        s_td = total - x_td
        if s_td < st_tc.s - 1.0:
            # short route: the highest cruise level that fits, in 1000-ft steps
            h_new = _fit_level(clb, des, total, h_cruise)
            if h_new < max(dep_hp + opts.acceleration_height_m, arr_hp + opts.approach_height_m) + 1000.0 * FT:
                raise CruiseAltitudeTooLowError("the route is too short for a climb, cruise and descent",
                                                "UNABLE CRZ ALT")
            h_cruise = h_new
            continue
        if pr.drag_required:
            messages.append("DRAG REQUIRED: a geometric descent segment is steeper than idle")
        break
    else:  # pragma: no cover
        raise RuntimeError("prediction did not converge")
    # ---- merge: climb + cruise (to T/D) + descent (reversed)
    samples = []
    for i in range(len(clb.s)):
        samples.append((clb.s[i], clb.t[i], clb.h[i], clb.v[i], clb.m[i], clb.f[i], clb.gs[i], clb.ph[i]))
    marks = [(name, clb.s[i]) for name, i in clb.marks]
    k_td = bisect.bisect_left(crz.s, s_td)
    # cruise state at T/D (interpolated)
    t_td = _interp(crz.s, crz.t, s_td) if crz.s else st_tc.t
    f_td = _interp(crz.s, crz.f, s_td) if crz.s else st_tc.f
    m_td = _interp(crz.s, crz.m, s_td) if crz.s else st_tc.m
    for i in range(k_td):
        if crz.s[i] > st_tc.s + 0.5:
            samples.append((crz.s[i], crz.t[i], crz.h[i], crz.v[i], crz.m[i], crz.f[i], crz.gs[i], crz.ph[i]))
    for name, i in crz.marks:
        if crz.s[i] < s_td:
            marks.append((name, crz.s[i]))
    f_desc_total = des.f[-1]
    t_desc_total = des.t[-1]
    for i in range(len(des.s) - 1, -1, -1):
        s = total - des.s[i]
        t = t_td + (t_desc_total - des.t[i])
        f = f_td + (f_desc_total - des.f[i])
        samples.append((s, t, des.h[i], des.v[i], m_td - (f_desc_total - des.f[i]), f, des.gs[i], des.ph[i]))
    for name, i in des.marks:
        marks.append((name, total - des.s[i]))
    trip_time = samples[-1][1]
    trip_fuel = samples[-1][5]
    air_dist = 0.0
    for a, b in zip(samples, samples[1:]):
        if b[6] > 0 and a[6] > 0:
            air_dist += (b[1] - a[1]) * 0.5 * (a[3] + b[3])
    return {"samples": samples, "marks": marks, "m_tc": st_tc.m, "s_tc": st_tc.s, "s_td": s_td,
            "h_cruise": h_cruise, "max_alt": maxalt, "trip_fuel": trip_fuel, "trip_time": trip_time,
            "air_distance": air_dist, "m_ld": m_td - f_desc_total}


def _step_climb_fn(md, opts, speeds, total, ci):
    step = opts.step_climb_m

    def fn(st):
        if total - st.s < opts.step_climb_min_remaining_m:
            return None
        h_new = st.h + step
        maxalt = _max_altitude(md, st.m, speeds.cruise_mach).altitude_m
        if h_new > maxalt:
            return None
        opt = _optimum_altitude(md, st.m, ci or 0.0, speeds.cruise_mach, maxalt)
        if opt >= st.h + 0.5 * step:
            return h_new
        return None

    return fn


def _interp(xs, ys, x):
    if not xs:
        raise ValueError("empty record")
    if x <= xs[0]:
        return ys[0]
    if x >= xs[-1]:
        return ys[-1]
    i = bisect.bisect_right(xs, x) - 1
    x0, x1 = xs[i], xs[i + 1]
    if x1 <= x0:
        return ys[i + 1]
    return ys[i] + (ys[i + 1] - ys[i]) * (x - x0) / (x1 - x0)


def _interp_step(xs, ys, x):
    """The level in force at x (no interpolation of a step climb)."""
    i = bisect.bisect_right(xs, x) - 1
    return ys[max(0, min(i, len(ys) - 1))]


def _fit_level(clb: _Rec, des: _Rec, total, h_cruise):
    """Highest level h (1000-ft multiple) with climb distance(h) + descent distance(h) <= total."""
    def dist_at(rec, h):
        best = None
        for i in range(1, len(rec.h)):
            if rec.h[i - 1] <= h <= rec.h[i] and rec.h[i] > rec.h[i - 1]:
                w = (h - rec.h[i - 1]) / (rec.h[i] - rec.h[i - 1])
                best = rec.s[i - 1] + w * (rec.s[i] - rec.s[i - 1])
                break
        return best if best is not None else rec.s[-1]

    h = math.floor(h_cruise / (1000.0 * FT)) * 1000.0 * FT
    while h > 0:
        h -= 1000.0 * FT
        if dist_at(clb, h) + dist_at(des, h) <= total - 1.0 * NM:
            return h
    return 0.0


def _geometric_segments(pr: _Profile, des: _Rec):
    """At-or-above descent constraints the idle path misses -> geometric segments (x_a, h_a, x_b, h_b)."""
    segs = []
    anchor_x, anchor_h = None, None
    # the DECEL point is the first anchor
    for name, i in des.marks:
        if name == "(DECEL)":
            anchor_x, anchor_h = des.s[i], des.h[i]
    if anchor_x is None:
        return ()
    for w in sorted(pr.des_wpts, key=lambda w: pr.total - w.s):
        xj = pr.total - w.s
        if xj <= anchor_x + 1.0:
            continue
        h_path = _interp(des.s, des.h, xj)
        if w.min_alt is not None and h_path < w.min_alt - 30.0:
            segs.append((anchor_x, anchor_h, xj, w.min_alt))
            anchor_x, anchor_h = xj, w.min_alt
        elif w.min_alt is not None or w.max_alt is not None:
            anchor_x, anchor_h = xj, h_path
    return tuple(segs)


def _assemble(md: _Model, opts, prof, wpts, fuel, messages):
    samples = prof["samples"]
    ss = [x[0] for x in samples]
    cols = list(zip(*samples))

    def at(s):
        i = bisect.bisect_left(ss, s)
        vals = []
        for c in range(7):
            vals.append(_interp(ss, cols[c], s))
        # phase of the step that contains s
        j = min(max(i, 1), len(samples) - 1)
        return vals, samples[j][7]

    bank = opts.turn_bank_rad if opts.turn_bank_rad is not None else md.perf.limits.autopilot_max_bank
    lines = []
    for w in wpts:
        vals, ph = at(w.s)
        lines.append((w.s, 1 if w.kind != "destination" else 3, w, vals, ph))
    for name, s in prof["marks"]:
        if name in ("LIFTOFF", "S/C END"):
            continue
        vals, ph = at(s)
        lines.append((s, 2, name, vals, ph))
    lines.sort(key=lambda x: (x[0], x[1]))
    points = []
    prev_s = 0.0
    path = md.path
    for s, _, obj, vals, ph in lines:
        _, t, h, v, m, f, gs = vals
        air = md.air(h)
        cas = md.cas(v, air) if v > 0 else 0.0
        mach = v / air.a
        wn = we = 0.0
        if not md.calm:
            lat, lon, crs = path.position(s)
            wn, we = md.wind.wind_at(math.radians(lat), math.radians(lon), air.h)
        wdir, wspd = wind_direction_speed(wn, we)
        if isinstance(obj, _Wpt):
            w = obj
            ok = None
            if w.alt_text or w.spd_text:
                ok = _constraint(w, h, cas)
                if not ok:
                    what = " ".join(x for x in (w.alt_text, w.spd_text) if x)
                    messages.append(f"UNABLE {what} AT {w.ident} (predicted {h / FT:,.0f} ft, {cas / KT:.0f} kt)")
            turn = r = None
            if w.course_in is not None and w.course_out is not None:
                turn = abs((w.course_out - w.course_in + 180.0) % 360.0 - 180.0)
                r = turn_radius(max(gs, 1.0), bank)
            points.append(PredictedPoint(
                w.ident, w.kind, ph, w.lat, w.lon, s, s - prev_s, w.course_in, t, h, cas, mach, v, gs, wdir, wspd,
                fuel - f, m, w.alt_text, w.spd_text, ok, turn, r))
        else:
            lat, lon, crs = path.position(s)
            points.append(PredictedPoint(obj, "pseudo", ph, lat, lon, s, s - prev_s, crs, t, h, cas, mach, v, gs,
                                         wdir, wspd, fuel - f, m))
        prev_s = s
    return points


def _reserves(perf, policy, opts, isa_dev, arr_hp, landing, trip_fuel, ci, speeds) -> Reserves:
    contingency = policy.contingency_fraction * trip_fuel
    md = _Model(perf, isa_dev)
    total = policy.alternate_distance_m
    wpts = [_Wpt("DEST", "origin", 0.0, 0.0, 0.0), _Wpt("ALTN", "destination", 0.0, 0.0, total)]
    h_alt = policy.alternate_cruise_altitude_m
    mach = _econ_mach(md, h_alt, landing * 0.99, ci if ci is not None else 0.0)
    sp = SpeedSchedule(min(speeds.climb_cas_m_s, _mach_to_cas(mach, md.air(h_alt).p)), mach, mach,
                       min(speeds.descent_cas_m_s, _mach_to_cas(mach, md.air(h_alt).p)), mach)
    msgs: list[str] = []
    try:
        prof = _run(md, opts, sp, total, arr_hp, arr_hp, wpts, msgs, h_alt, landing, ci)
        alternate = prof["trip_fuel"]
        m_hold = landing - alternate
    except PredictionError:
        # the alternate level is out of reach: a Breguet-free estimate at the cruise rate
        _, ff, gs, _ = _cruise_cost_per_m(md, h_alt, landing, mach, 0.0)
        alternate = ff / gs * total * 1.15
        m_hold = landing - alternate
    final, cas = _holding(md, arr_hp + policy.holding_height_m, m_hold, policy.final_reserve_time_s)
    return Reserves(contingency, alternate, final, cas, policy.description)

