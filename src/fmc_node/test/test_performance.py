"""FMC performance function (fmc_node.performance): trajectory prediction, ECON speeds, altitudes,
trip fuel and reserves.

Where each comparison figure comes from is said in each test:
* OpenAP 2.6.2 (an independent aircraft performance model: its WRAP flight generator and its
  ICAO-databank fuel-flow model for the B744), for the trip fuel within 10 %;
* the flight model itself (flight_model.pilot.fly_scripted: Engines + Dynamics + the scripted
  pilot at 50 Hz, no ROS) flying the same plan, for the trip fuel within 1 % (the FMC's
  performance database is the same aircraft file, so this checks the integration);
* geographiclib (Geodesic.WGS84.Inverse, computed here independently of navdata) for the
  route distance within 0.1 %;
* hand calculations from the thesis's equations and the aircraft data (stated in the tests);
* physics: trends that must hold whatever the model's numbers.
"""
import math

import pytest
from geographiclib.geodesic import Geodesic

from avionics_common.aircraft import load_aircraft
from avionics_common.atmosphere import StandardAtmosphere, cas_to_mach, isa_pressure
from avionics_common.winds import ConstantWind
from fmc_node import performance as fp
from fmc_node.performance import (
    CostIndexError,
    CruiseAltitudeAboveCeilingError,
    CruiseAltitudeAboveMaxAltitudeError,
    FuelAboveCapacityError,
    PredictionError,
    ProfileOptions,
    TowAboveMtowError,
    WeightEntryError,
    ZfwAboveMzfwError,
    predict,
)
from navdata import NavKind, Route, RoutePoint, RouteSyntaxError, RouteUnknownIdentError, parse_route

FT = 0.3048
KT = 1852.0 / 3600.0
NM = 1852.0
G0 = 9.80665
FL350 = 35000 * FT


@pytest.fixture(scope="module")
def b744():
    return load_aircraft("b744")


@pytest.fixture(scope="module")
def route():
    return parse_route("WSSS DCT VHHH")


@pytest.fixture(scope="module")
def base(b744, route):
    """The brief's flight: B744, 300 t take-off mass, FL350, CI 80 kg/min, ISA, calm."""
    return predict(route, b744, cruise_altitude_m=FL350, cost_index_kg_min=80.0, takeoff_mass_kg=300000.0)


def run(b744, route, **kw):
    args = dict(cruise_altitude_m=FL350, cost_index_kg_min=80.0, takeoff_mass_kg=300000.0)
    args.update(kw)
    return predict(route, b744, **args)


# ---------------------------------------------------------------------------- the flight log
def test_flight_log_has_every_point_in_order(base):
    ids = [p.ident for p in base.points]
    assert ids[0] == "RW02C" and ids[-1] == "RW07R"
    for name in ("(T/C)", "(T/D)", "(SPD LIM)", "(X/O)", "(DECEL)", "(FAP)"):
        assert name in ids
    assert ids.index("(T/C)") < ids.index("(T/D)")
    d = [p.distance_m for p in base.points]
    t = [p.time_s for p in base.points]
    f = [p.fuel_remaining_kg for p in base.points]
    assert d == sorted(d) and t == sorted(t) and f == sorted(f, reverse=True)
    assert base.points[-1].distance_m == pytest.approx(base.trip_distance_m, abs=1.0)
    assert base.points[-1].time_s == pytest.approx(base.trip_time_s, abs=0.5)
    # the totals add up: fuel remaining at the threshold = fuel on board - trip fuel, GW = TOW - trip
    assert base.points[-1].fuel_remaining_kg == pytest.approx(base.fuel_on_board_kg - base.trip_fuel_kg, abs=1.0)
    assert base.landing_mass_kg == pytest.approx(base.takeoff_mass_kg - base.trip_fuel_kg, abs=1e-6)
    for p in base.points:
        assert p.gross_mass_kg == pytest.approx(base.zero_fuel_mass_kg + p.fuel_remaining_kg, abs=1.0)
    tc = base.top_of_climb
    assert tc.pressure_altitude_m == pytest.approx(FL350, abs=0.5)
    assert base.top_of_descent.pressure_altitude_m == pytest.approx(FL350, abs=0.5)
    print(f"\nWSSS-VHHH B744 300 t FL350 CI 80: trip {base.trip_fuel_kg:.0f} kg {base.trip_time_s / 60:.1f} min; "
          f"T/C {tc.distance_m / NM:.0f} nm {tc.time_s / 60:.1f} min; T/D {base.top_of_descent.distance_m / NM:.0f} nm; "
          f"speeds {base.speeds}")


def test_speed_schedule_is_flown(base):
    """250 kt below 10,000 ft, climb CAS to the crossover, then the Mach; descent mirrored."""
    sp = base.speeds
    lim = base.point("(SPD LIM)")
    assert lim.pressure_altitude_m == pytest.approx(10000 * FT, abs=0.5)
    assert lim.cas_m_s == pytest.approx(250 * KT, abs=0.3)
    for s in base.trajectory:
        if s.phase == "CLB" and 3100 * FT < s.pressure_altitude_m < 9999 * FT:
            assert s.cas_m_s <= 250 * KT + 0.2
    xo = base.point("(X/O)")
    assert xo.cas_m_s == pytest.approx(sp.climb_cas_m_s, abs=0.3)
    assert xo.mach == pytest.approx(sp.climb_mach, abs=5e-4)
    # the crossover altitude from an independent CAS -> Mach conversion (avionics_common.atmosphere, eq. 3.10)
    assert cas_to_mach(sp.climb_cas_m_s, isa_pressure(xo.pressure_altitude_m)) == pytest.approx(sp.climb_mach, abs=1e-4)
    tc = base.top_of_climb
    assert tc.mach == pytest.approx(sp.cruise_mach, abs=5e-4)
    # the descent below 10,000 ft at 250 kt, above it the descent CAS/Mach
    for s in base.trajectory:
        if s.phase == "DES" and 3100 * FT < s.pressure_altitude_m < 9999 * FT:
            assert s.cas_m_s == pytest.approx(250 * KT, abs=0.3)


def test_final_approach_is_a_3_degree_path_to_the_threshold(base):
    """Eq. 3.54: from the final approach point to the threshold the path is 3 deg (TCH 50 ft)."""
    fap = base.point("(FAP)")
    thr = base.points[-1]
    gradient = (fap.pressure_altitude_m - thr.pressure_altitude_m) / (thr.distance_m - fap.distance_m)
    assert math.degrees(math.atan(gradient)) == pytest.approx(3.0, abs=0.01)
    elev = parse_route("WSSS DCT VHHH").arrival_runway.elevation_m
    assert thr.pressure_altitude_m == pytest.approx(elev + 50 * FT, abs=0.5)
    # VAPP = 1.23 VS1G(flaps 30) + 5 kt at the landing mass (the stall speed from the aircraft file)
    b744 = load_aircraft("b744")
    vapp = 1.23 * b744.stall_speed_cas(base.landing_mass_kg, b744.configuration("30")) + 5 * KT
    assert thr.cas_m_s == pytest.approx(vapp, abs=0.3)


# ---------------------------------------------------------------------------- oracle: OpenAP
def _approach(b744, mass=230000.0, **opts):
    """The approach configurations of the profile, 0.5-nm steps out to 16 nm, on the
    prediction's speed schedule (VAPP from 5 nm, 12 kt/nm more further out, 250 kt cap)."""
    from fmc_node.perf_model import _Model
    from fmc_node.perf_types import SpeedSchedule
    from fmc_node.profile import _Profile

    o = ProfileOptions(**opts)
    prof = _Profile(_Model(b744), o, SpeedSchedule(154.0, 0.65, 0.65, 131.0, 0.65), 300e3, 0.0, 0.0, [], [])
    vapp = o.vref_factor * prof.md.vs1g(mass, prof.land_flap) + o.vapp_increment_m_s

    def cas_of(x):
        return min(max(vapp, vapp + (x - o.stabilised_distance_m) * o.approach_decel_m_s_per_m), 250 * KT)

    x_gpi = (o.approach_height_m - o.threshold_crossing_height_m) / math.tan(math.radians(o.glide_path_deg))
    steps = [(i * 0.5 * NM, (i + 1) * 0.5 * NM) for i in range(32)]
    configs = prof._approach_configurations(steps, cas_of, x_gpi, mass)
    rows = [(0.5 * (a + b), cas_of(0.5 * (a + b)), b744.detent(c.flaps).index, c.gear_down)
            for (a, b), c in zip(steps, configs)]
    return prof, x_gpi, rows


def test_the_approach_is_configured_as_the_crew_does_it(b744):
    """Clean until the speed is under the clean minimum manoeuvre speed (1.3 VS1G) + 5 kt,
    then the approach flaps one at a time, each once the CAS is 10 kt under its VFE; the
    landing flap only on the glide path; the gear from 0.5 nm before the glide-path intercept."""
    prof, x_gpi, rows = _approach(b744)
    mass = 230000.0
    v_clean = 1.3 * prof.md.vs1g(mass, 0) + 5 * KT
    for xm, cas, detent, gear in rows:
        if cas >= v_clean:
            assert detent == 0, f"flaps out at {cas / KT:.0f} kt, above {v_clean / KT:.0f} kt"
        if detent:
            assert cas <= prof.vfe[detent] - 10 * KT
        assert (detent == prof.land_flap) <= (xm <= x_gpi), "landing flap before the glide path"
        assert gear == (xm <= x_gpi + 0.5 * NM)
    in_flight_order = [d for _, _, d, _ in rows][::-1]
    assert in_flight_order[0] == 0 and in_flight_order[-1] == prof.land_flap
    sequence = [0] + [f for f in prof.approach_flaps if f < prof.land_flap] + [prof.land_flap]
    for a, b in zip(in_flight_order, in_flight_order[1:]):
        assert b == a or b == sequence[sequence.index(a) + 1], "one detent at a time, in the type's order"


def test_the_gear_distance_can_be_set(b744):
    _, _, rows = _approach(b744, gear_down_distance_m=11 * NM)
    assert [gear for xm, _, _, gear in rows] == [xm <= 11 * NM for xm, _, _, _ in rows]


def test_the_level_deceleration_is_flown_clean_at_idle(base, b744):
    """From the deceleration point to the glide-path intercept the prediction decelerates
    level, clean, at idle (the last step with the first flaps out needs some thrust): the
    segment burns under 1.2 times the idle fuel flow's fuel (with the flaps out on their VFE
    it burned 2.2 times)."""
    pts = {p.ident: p for p in base.points}
    decel, fap = pts["(DECEL)"], pts["(FAP)"]
    seg = [s for s in base.trajectory if decel.distance_m - 1 <= s.distance_m <= fap.distance_m + 1]
    assert len(seg) > 5
    idle_fuel = 0.0
    for a, b in zip(seg, seg[1:]):
        hp = 0.5 * (a.pressure_altitude_m + b.pressure_altitude_m)
        air = StandardAtmosphere().at_pressure_altitude(hp)
        mach = 0.5 * (a.mach + b.mach)
        ff = 4 * b744.fuel_flow(b744.idle_thrust(air.pressure_pa, air.temperature_k, mach), air.pressure_pa,
                                air.temperature_k, mach)
        idle_fuel += ff * (b.time_s - a.time_s)
    burned = seg[-1].fuel_used_kg - seg[0].fuel_used_kg
    print(f"level deceleration: {burned:.1f} kg, at idle {idle_fuel:.1f} kg")
    assert idle_fuel * 0.999 <= burned < 1.2 * idle_fuel


def test_trip_fuel_within_10_percent_of_openap(base):
    """OpenAP's WRAP flight generator for the same distance, cruise level and speeds (the
    prediction's ECON climb CAS, Mach and descent CAS), its fuel-flow model integrated along it
    with the mass decreasing from 300 t. On the ground OpenAP's trajectory has no airspeed to
    give a drag: its take-off fuel flow is used for the roll, and the idle point after landing."""
    pytest.importorskip("openap")
    import warnings

    from openap import FlightGenerator, FuelFlow, aero

    sp = base.speeds
    fg = FlightGenerator("b744")
    ff = FuelFlow("b744")
    dist = base.trip_distance_m
    kw = dict(dt=1, alt_cr=35000, cas_const_cl=sp.climb_cas_m_s / KT, cas_const_de=sp.descent_cas_m_s / KT)
    cl = fg.climb(mach_const_cl=sp.cruise_mach, **kw)
    de = fg.descent(mach_const_de=sp.cruise_mach, **kw)
    # FlightGenerator.complete(range_cr=...) takes METRES although its docstring says km (peers.md)
    df = fg.complete(mach_cr=sp.cruise_mach, range_cr=dist - cl.s.iloc[-1] - de.s.iloc[-1], **kw)
    assert df.s.iloc[-1] == pytest.approx(dist, rel=0.002)
    t, v, h, vs = df.t.values, df.v.values, df.h.values, df.vs.values
    m, fuel = 300000.0, 0.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for i in range(len(t) - 1):
            dt = t[i + 1] - t[i]
            if dt <= 0:
                continue
            if h[i] <= 0.0 and vs[i] == 0.0:
                f = ff.takeoff(tas=v[i] / aero.kts, alt=0) if i < len(t) // 2 else ff.at_thrust(0.0)
            else:
                f = ff.enroute(mass=m, tas=v[i] / aero.kts, alt=h[i] / aero.ft, vs=vs[i] / aero.fpm,
                               acc=(v[i + 1] - v[i]) / dt)
            fuel += float(f) * dt
            m -= float(f) * dt
    print(f"\ntrip fuel: prediction {base.trip_fuel_kg:.0f} kg, OpenAP {fuel:.0f} kg "
          f"({(base.trip_fuel_kg / fuel - 1) * 100:+.1f} %); time {base.trip_time_s / 60:.1f} vs "
          f"{t[-1] / 60:.1f} min (OpenAP includes the landing roll)")
    assert abs(base.trip_fuel_kg - fuel) / fuel < 0.10


# ---------------------------------------------------------------------------- oracle: the flight model
@pytest.fixture(scope="module")
def scripted(b744):
    """The flight model flies the plan: fly_scripted (the scripted pilot) WSSS 02C -> VHHH 07R at FL350 and
    M0.85 with 300 t and 60 t of fuel; the pilot's own speeds are 320 kt / M0.85 climb, M0.85 / 300 kt descent."""
    from flight_model.dynamics import Runway
    from flight_model.scripted_flight import fly_scripted

    r = parse_route("WSSS/02C DCT VHHH/07R")

    def rw(x):
        return Runway(math.radians(x.threshold_lat_deg), math.radians(x.threshold_lon_deg),
                      math.radians(x.heading_true_deg), x.elevation_m, x.length_m or x.length_estimate_m, 60.0,
                      f"{x.airport} {x.ident}")

    dep, arr = rw(r.departure_runway), rw(r.arrival_runway)
    fuel = {"main_1": 6000.0, "main_2": 24000.0, "main_3": 24000.0, "main_4": 6000.0}
    log = fly_scripted(b744, dep, arr, mass_kg=300000.0, fuel_by_tank_kg=fuel, cruise_altitude_m=FL350,
                       cruise_mach=0.85, max_time_s=5 * 3600.0, keep_every=50)
    assert log.completed
    # the pilot's lateral path (pilot.py): the climb-out point 8 km past the departure end, then
    # (no route points) the intercept point 12 nm out on the arrival's extended centreline
    co = dep.point(dep.length_m + 8000.0)
    ip = arr.point(-12.0 * NM)
    pts = (r.points[0], RoutePoint("CLBOUT", math.degrees(co[0]), math.degrees(co[1]), NavKind.LATLON),
           RoutePoint("IP12", math.degrees(ip[0]), math.degrees(ip[1]), NavKind.LATLON), r.points[-1])
    path = Route("WSSS/02C CLBOUT IP12 VHHH/07R", r.departure, r.departure_runway, r.arrival,
                 r.arrival_runway, pts)
    return log, path


@pytest.mark.slow
def test_trip_fuel_within_1_percent_of_the_flight_model(b744, scripted):
    """The same plan flown by the flight model (its own engines' burn, brake release to touchdown)
    against the prediction adapted to the scripted pilot's speeds and lateral path: climb 320 kt /
    M0.85, cruise M0.85, descent M0.85 / 300 kt, the pilot's climb-out point and 12-nm intercept
    point. The prediction keeps its own idle descent and approach (the pilot descends at up to
    2,400 ft/min and levels at 3,000 ft farther out): that difference is part of what is measured."""
    log, path = scripted
    t_rel = next(t for t, name in log.phases if name == "brake release")
    states = log.states
    m_rel = next(s.mass_kg for s in states if s.t_s >= t_rel)
    fm_trip = m_rel - log.touchdown.mass_kg
    fm_time = log.touchdown.t_s - t_rel
    opts = ProfileOptions(climb_cas_m_s=320 * KT, climb_mach=0.85, cruise_mach=0.85,
                          descent_cas_m_s=300 * KT, descent_mach=0.85)
    p = predict(path, b744, cruise_altitude_m=FL350, cost_index_kg_min=80.0, takeoff_mass_kg=300000.0,
                fuel_kg=60000.0, options=opts)
    # phase by phase, for the record
    t_crz = next(t for t, name in log.phases if name == "cruise")
    t_des = next(t for t, name in log.phases if name == "descent")
    fm_at = {name: next(s for s in states if s.t_s >= t) for name, t in (("tc", t_crz), ("td", t_des))}
    print(f"\ntrip fuel: prediction {p.trip_fuel_kg:.0f} kg, flight model {fm_trip:.0f} kg "
          f"({(p.trip_fuel_kg / fm_trip - 1) * 100:+.2f} %); time {p.trip_time_s / 60:.1f} vs {fm_time / 60:.1f} min"
          f"\n  to T/C: {p.takeoff_mass_kg - p.top_of_climb.gross_mass_kg:.0f} vs {m_rel - fm_at['tc'].mass_kg:.0f} kg,"
          f" {p.top_of_climb.time_s:.0f} vs {fm_at['tc'].t_s - t_rel:.0f} s;"
          f" to T/D: {p.takeoff_mass_kg - p.top_of_descent.gross_mass_kg:.0f} vs "
          f"{m_rel - fm_at['td'].mass_kg:.0f} kg, T/D {p.trip_distance_m - p.top_of_descent.distance_m:.0f} m "
          f"before the threshold")
    assert abs(p.trip_fuel_kg - fm_trip) / fm_trip < 0.01
    assert abs(p.trip_time_s - fm_time) / fm_time < 0.02
    # the climb alone (the part both fly the same way) agrees much better
    assert abs((p.takeoff_mass_kg - p.top_of_climb.gross_mass_kg) - (m_rel - fm_at["tc"].mass_kg)) < 0.02 * (
        m_rel - fm_at["tc"].mass_kg)


# ---------------------------------------------------------------------------- oracle: geographiclib
def test_route_distance_matches_geographiclib(b744):
    """Sum of the flight plan's legs against Geodesic.WGS84.Inverse computed here from the points."""
    g = Geodesic.WGS84
    for text in ("WSSS DCT VHHH", "WSSS/02C LENDA ATTOL VHHH/07R", "WSSS DCT 10N110E DCT 20N113E DCT VHHH"):
        r = parse_route(text)
        p = predict(r, b744, cruise_altitude_m=FL350, cost_index_kg_min=80.0, takeoff_mass_kg=300000.0,
                    with_reserves=False)
        ref = sum(g.Inverse(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg)["s12"] for a, b in zip(r.points, r.points[1:]))
        assert p.trip_distance_m == pytest.approx(ref, rel=1e-3)
        assert p.points[-1].distance_m == pytest.approx(ref, rel=1e-3)
        # every route point's distance from the origin, point by point
        cum = 0.0
        wpts = [q for q in p.points if q.kind != "pseudo"]
        for (a, b), q in zip(zip(r.points, r.points[1:]), wpts[1:]):
            cum += g.Inverse(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg)["s12"]
            assert q.distance_m == pytest.approx(cum, rel=1e-3)
    # WSSS 02C - VHHH 07R, the thresholds from the navigation database: 1,380 nm
    assert parse_route("WSSS DCT VHHH").total_distance_m / NM == pytest.approx(1380.2, abs=0.5)


# ---------------------------------------------------------------------------- physics
def test_heavier_aircraft_climbs_slower_and_burns_more(b744, route):
    light, heavy = (run(b744, route, cruise_altitude_m=31000 * FT, takeoff_mass_kg=m) for m in (260000.0, 340000.0))
    assert heavy.top_of_climb.time_s > light.top_of_climb.time_s * 1.2
    assert heavy.top_of_climb.distance_m > light.top_of_climb.distance_m

    def rate_at(pred, h):
        tr = [s for s in pred.trajectory if s.phase == "CLB"]
        for a, b in zip(tr, tr[1:]):
            if a.pressure_altitude_m <= h < b.pressure_altitude_m:
                return (b.pressure_altitude_m - a.pressure_altitude_m) / (b.time_s - a.time_s)

    assert rate_at(heavy, 20000 * FT) < rate_at(light, 20000 * FT)
    assert heavy.trip_fuel_kg > light.trip_fuel_kg * 1.05


def test_headwind_lengthens_time_and_fuel(b744, route, base):
    course = route.legs[0].initial_course_true_deg          # about 024 deg true
    head = run(b744, route, wind=ConstantWind(course, 50 * KT))
    tail = run(b744, route, wind=ConstantWind((course + 180.0) % 360.0, 50 * KT))
    assert head.trip_time_s > base.trip_time_s > tail.trip_time_s
    assert head.trip_fuel_kg > base.trip_fuel_kg > tail.trip_fuel_kg
    # 50 kt less ground speed than airspeed in the cruise (wind triangle, eq. 3.52; the course there
    # has turned about 2 deg from the initial course, so the crosswind is small)
    tc = head.top_of_climb
    assert tc.tas_m_s - tc.ground_speed_m_s == pytest.approx(50 * KT, abs=0.5 * KT)
    assert base.top_of_climb.tas_m_s == pytest.approx(base.top_of_climb.ground_speed_m_s, abs=1e-6)
    # ECON flies faster into a headwind (minimum of (fuel flow + CI) / GS)
    assert head.speeds.cruise_mach >= base.speeds.cruise_mach >= tail.speeds.cruise_mach


def test_higher_cost_index_flies_faster_and_burns_more(b744, route):
    preds = [run(b744, route, cost_index_kg_min=ci) for ci in (0.0, 80.0, 250.0)]
    machs = [p.speeds.cruise_mach for p in preds]
    fuels = [p.trip_fuel_kg for p in preds]
    times = [p.trip_time_s for p in preds]
    assert machs[0] < machs[1] < machs[2]
    assert fuels[0] < fuels[1] < fuels[2]
    assert times[0] > times[1] > times[2]
    assert preds[0].speeds.climb_cas_m_s <= preds[1].speeds.climb_cas_m_s <= preds[2].speeds.climb_cas_m_s
    assert preds[0].speeds.descent_cas_m_s <= preds[1].speeds.descent_cas_m_s <= preds[2].speeds.descent_cas_m_s


def test_optimum_altitude_rises_as_weight_falls(b744):
    alts = [fp.optimum_altitude(b744, m, 80.0) for m in (350000.0, 300000.0, 250000.0)]
    assert alts[0] < alts[1] < alts[2]
    # about 1,000 ft per 4 % of weight at constant CL (delta ~ W): FL330-ish to FL400-ish here
    assert 2000 * FT < alts[2] - alts[1] < 8000 * FT


def test_top_of_descent_distance_grows_with_cruise_level(b744, route):
    to_go = [run(b744, route, cruise_altitude_m=fl * 100 * FT, takeoff_mass_kg=280000.0)
             for fl in (290, 330, 370)]
    d = [p.trip_distance_m - p.top_of_descent.distance_m for p in to_go]
    assert d[0] < d[1] < d[2]
    # an idle descent of a jet is about 3 nm per 1,000 ft plus the approach (about 13 nm here)
    for p, fl in zip(to_go, (290, 330, 370)):
        per_1000 = (p.trip_distance_m - p.top_of_descent.distance_m - 13 * NM) / NM / (fl / 10.0)
        assert 2.5 < per_1000 < 4.0


def test_hot_day_climbs_slower(b744, route, base):
    """The ISA-deviation term of eq. 3.50 (T_act/T_std) and the thrust lapse beyond the flat rating."""
    hot = run(b744, route, isa_deviation_k=20.0)
    assert hot.top_of_climb.time_s > base.top_of_climb.time_s
    assert hot.maximum_altitude.altitude_m < base.maximum_altitude.altitude_m


@pytest.mark.parametrize("isa_dev", [0.0, 15.0])
def test_climb_and_descent_steps_obey_eq_3_50(b744, route, base, isa_dev):
    """Steps recomputed by hand from the aircraft file and the atmosphere:
    V/S = ((T - D) V / (m g)) / (Tact/Tstd + (V/g) dV/dh) (eq. 3.50), dt = dh / (V/S) (3.51),
    ds = dt V (3.52, calm), dm = dt * fuel flow (3.53); a constant-CAS and a constant-Mach climb step
    at the max-climb rating and an idle descent step, on a standard and on an ISA+15 day."""
    pred = base if isa_dev == 0.0 else run(b744, route, isa_deviation_k=isa_dev)
    atm = StandardAtmosphere(isa_dev)
    tr = pred.trajectory
    xo = pred.point("(X/O)").pressure_altitude_m

    def steps(phase):
        return [(a, b) for a, b in zip(tr, tr[1:]) if a.phase == phase and b.phase == phase
                and abs(b.pressure_altitude_m - a.pressure_altitude_m) > 100.0]

    cas_step = next((a, b) for a, b in steps("CLB") if 15000 * FT <= a.pressure_altitude_m and b.pressure_altitude_m
                    <= xo + 0.5 and abs(b.cas_m_s - a.cas_m_s) < 0.05)
    mach_step = next((a, b) for a, b in steps("CLB") if a.pressure_altitude_m >= xo - 0.5
                     and abs(b.mach - a.mach) < 1e-6)
    des_step = next((a, b) for a, b in steps("DES") if a.pressure_altitude_m > 25000 * FT)
    for (a, b), rating in ((cas_step, "max_climb"), (mach_step, "max_climb"), (des_step, "idle")):
        hm = 0.5 * (a.pressure_altitude_m + b.pressure_altitude_m)
        air = atm.at_pressure_altitude(hm)
        ratio = air.temperature_k / (air.temperature_k - isa_dev)
        vm = 0.5 * (a.tas_m_s + b.tas_m_s)
        mm = 0.5 * (a.gross_mass_kg + b.gross_mass_kg)
        mach = vm / air.speed_of_sound_m_s
        if rating == "idle":
            thrust = 4 * b744.idle_thrust(air.pressure_pa, air.temperature_k, mach)
        else:
            thrust = 4 * b744.max_thrust(rating, air.pressure_pa, air.temperature_k, mach)
        drag = b744.drag_force(mm, vm, air.density_kg_m3, mach)
        dh = b.pressure_altitude_m - a.pressure_altitude_m
        dvdh = (b.tas_m_s - a.tas_m_s) / dh
        vs = ((thrust - drag) * vm / (mm * G0)) / (ratio + vm / G0 * dvdh)
        dt = dh / vs
        assert dt > 0.0
        assert b.time_s - a.time_s == pytest.approx(dt, rel=2e-3)
        assert b.distance_m - a.distance_m == pytest.approx(dt * vm, rel=2e-3)
        ff = 4 * b744.fuel_flow(thrust / 4, air.pressure_pa, air.temperature_k, mach)
        assert b.fuel_used_kg - a.fuel_used_kg == pytest.approx(ff * dt, rel=2e-3)
    # the acceleration term has the right sign: constant CAS (TAS rising) climbs slower than the
    # same excess power alone would give, constant Mach in the stratosphere (dV/dh = 0) does not
    a, b = cas_step
    assert b.tas_m_s > a.tas_m_s


# ---------------------------------------------------------------------------- ECON and altitudes
def test_econ_mach_minimises_fuel_plus_ci_time(b744):
    """Against a brute-force scan of (fuel flow + CI) / speed computed here from the aircraft file."""
    atm = StandardAtmosphere()
    air = atm.at_pressure_altitude(FL350)
    m = 290000.0
    for ci in (0.0, 80.0, 200.0):
        econ = fp.econ_mach(b744, FL350, m, ci)

        def cost(mach):
            v = mach * air.speed_of_sound_m_s
            d = b744.drag_force(m, v, air.density_kg_m3, mach)
            return (4 * b744.fuel_flow(d / 4, air.pressure_pa, air.temperature_k, mach) + ci / 60.0) / v

        best = min((0.70 + 0.001 * k for k in range(171)), key=cost)
        assert econ == pytest.approx(best, abs=0.002)
    # CI 0 is the maximum-range Mach: the specific range falls either side
    mrc = fp.econ_mach(b744, FL350, m, 0.0)
    assert 0.74 < mrc < 0.84


def test_maximum_altitude_definitions(b744):
    """Thrust limit: 300 ft/min at max cruise (eq. 3.50 at constant Mach) recomputed here; buffet: 1.3 g."""
    m, mach = 290000.0, 0.82
    ma = fp.maximum_altitude(b744, m, mach)
    assert ma.altitude_m == min(ma.thrust_limited_m, ma.buffet_limited_m, ma.certified_m)
    atm = StandardAtmosphere()
    air = atm.at_pressure_altitude(ma.thrust_limited_m)
    v = mach * air.speed_of_sound_m_s
    t = 4 * b744.max_thrust("max_cruise", air.pressure_pa, air.temperature_k, mach)
    d = b744.drag_force(m, v, air.density_kg_m3, mach)
    rate = (t - d) * v / (m * G0)            # above 11 km dV/dh = 0 at constant Mach
    assert rate / FT * 60 == pytest.approx(300.0, abs=5.0)
    air = atm.at_pressure_altitude(ma.buffet_limited_m)
    cl_13g = b744.lift_coefficient(m, mach * air.speed_of_sound_m_s, air.density_kg_m3, 1.3)
    assert cl_13g == pytest.approx(fp.buffet_cl(b744, mach), rel=1e-3)
    # lighter: higher
    assert fp.maximum_altitude(b744, 250000.0, mach).altitude_m > ma.altitude_m
    # the certified ceiling caps a light aircraft: 45,100 ft for the 747-400
    assert fp.maximum_altitude(b744, 190000.0, 0.80).altitude_m <= 45100 * FT + 0.5


def test_econ_speeds_and_ci_units(b744):
    sp = fp.econ_speeds(b744, FL350, 290000.0, 80.0)
    assert 250 * KT <= sp.descent_cas_m_s <= 355 * KT and 260 * KT <= sp.climb_cas_m_s <= 355 * KT
    assert sp.climb_mach == sp.cruise_mach == sp.descent_mach
    # Boeing CI is in 100 lb/h: CI 80 = 8,000 lb/h = 3,628.7 kg/h = 60.48 kg/min (hand calculation)
    assert fp.boeing_ci_to_kg_per_min(80.0) == pytest.approx(60.479, abs=1e-3)
    assert fp.kg_per_min_to_boeing_ci(fp.boeing_ci_to_kg_per_min(123.0)) == pytest.approx(123.0)


def test_turn_radius_eq_3_65():
    # 250 kt, 25 deg bank: R = (128.61 m/s)^2 / (9.80665 tan 25 deg) = 3,617 m (hand calculation)
    assert fp.turn_radius(250 * KT, math.radians(25.0)) == pytest.approx(3617.0, abs=1.0)


def test_turn_data_at_waypoints(b744):
    p = run(b744, parse_route("WSSS/02C LENDA ATTOL VHHH/07R"), with_reserves=False)
    lenda = p.point("LENDA")
    assert lenda.turn_angle_deg is not None and lenda.turn_angle_deg > 1.0
    assert lenda.turn_radius_m == pytest.approx(fp.turn_radius(lenda.ground_speed_m_s, math.radians(25.0)), rel=1e-9)


# ---------------------------------------------------------------------------- constraints
def test_climb_and_descent_constraints(b744):
    plain = run(b744, parse_route("WSSS/02C LENDA ATTOL VHHH/07R"), with_reserves=False)
    below = run(b744, parse_route("WSSS/02C LENDA/B150 ATTOL VHHH/07R"), with_reserves=False)
    assert plain.point("LENDA").pressure_altitude_m > 25000 * FT           # unconstrained: well above FL150
    assert below.point("LENDA").pressure_altitude_m == pytest.approx(15000 * FT, abs=1.0)
    assert below.point("LENDA").constraint_met is True
    assert below.top_of_climb.distance_m > plain.top_of_climb.distance_m
    slow = run(b744, parse_route("WSSS/02C LENDA/K250 ATTOL VHHH/07R"), with_reserves=False)
    assert slow.point("LENDA").cas_m_s <= 250 * KT + 0.5
    unable = run(b744, parse_route("WSSS/02C LENDA/A300 ATTOL VHHH/07R"), with_reserves=False)
    assert unable.point("LENDA").constraint_met is False
    assert any(m.startswith("UNABLE A300 AT LENDA") for m in unable.messages)
    # descent: at or below 10,000 ft at ATTOL (about 60 nm out) -> an earlier T/D
    cap = run(b744, parse_route("WSSS/02C LENDA ATTOL/B100 VHHH/07R"), with_reserves=False)
    assert plain.point("ATTOL").pressure_altitude_m > 12000 * FT
    assert cap.point("ATTOL").pressure_altitude_m <= 10000 * FT + 1.0
    assert cap.top_of_descent.distance_m < plain.top_of_descent.distance_m
    # at or above FL220 at ATTOL: a geometric segment below it (eq. 3.54-3.55), a later T/D
    high = run(b744, parse_route("WSSS/02C LENDA ATTOL/A220 VHHH/07R"), with_reserves=False)
    assert high.point("ATTOL").pressure_altitude_m >= 22000 * FT - 1.0
    assert high.top_of_descent.distance_m > plain.top_of_descent.distance_m
    assert any("DRAG REQUIRED" in m for m in high.messages)
    # a speed constraint in the descent holds from the waypoint to the approach
    k220 = run(b744, parse_route("WSSS/02C LENDA ATTOL/K220 VHHH/07R"), with_reserves=False)
    assert k220.point("ATTOL").cas_m_s <= 220 * KT + 0.5
    assert k220.point("(DECEL)").cas_m_s <= 220 * KT + 0.5


def test_short_route_lowers_the_cruise_level(b744):
    p = run(b744, parse_route("WSSS DCT WMKK"), with_reserves=False)
    assert p.cruise_altitude_m < FL350
    assert any(m.startswith("UNABLE CRZ ALT FL350") for m in p.messages)
    assert p.top_of_climb.distance_m <= p.top_of_descent.distance_m


def test_step_climbs_towards_the_optimum(b744):
    r = parse_route("WSSS DCT EGLL")
    kw = dict(cruise_altitude_m=29000 * FT, takeoff_mass_kg=390000.0, fuel_kg=169000.0, with_reserves=False)
    flat = predict(r, b744, **kw)
    steps = predict(r, b744, options=ProfileOptions(step_climb_m=2000 * FT), **kw)
    assert steps.top_of_descent.pressure_altitude_m >= 35000 * FT
    assert steps.trip_fuel_kg < flat.trip_fuel_kg
    levels = [round(s.pressure_altitude_m / FT) for s in steps.trajectory if s.phase == "CRZ"]
    assert levels == sorted(levels)


# ---------------------------------------------------------------------------- reserves
def test_reserves_policy(base, b744):
    r = base.reserves
    assert r.contingency_kg == pytest.approx(0.05 * base.trip_fuel_kg)
    assert "5 % contingency" in r.policy and "30 min" in r.policy and "200 nm" in r.policy
    # final reserve: 30 min at 1,500 ft at the holding CAS, recomputed here (fuel flow at T = D, 1,500 ft
    # above the destination) within 2 % (the mass falls during the hold)
    atm = StandardAtmosphere()
    air = atm.at_pressure_altitude(parse_route("WSSS DCT VHHH").arrival_runway.elevation_m + 1500 * FT)
    m = base.landing_mass_kg - r.alternate_kg
    v = r.holding_cas_m_s * math.sqrt(1.225 / air.density_kg_m3)   # CAS ~ EAS at 1,500 ft
    mach = v / air.speed_of_sound_m_s
    ff = 4 * b744.fuel_flow(b744.drag_force(m, v, air.density_kg_m3, mach) / 4, air.pressure_pa,
                            air.temperature_k, mach)
    assert r.final_reserve_kg == pytest.approx(ff * 1800.0, rel=0.02)
    assert r.holding_cas_m_s >= 1.3 * b744.stall_speed_cas(m) - 0.01
    # alternate 200 nm: more than a cruise-only estimate, less than 2.5 times it
    assert 3000.0 < r.alternate_kg < 10000.0
    assert base.required_fuel_kg == pytest.approx(base.trip_fuel_kg + r.total_kg)
    # TOW alone: the fuel is TOW - MZFW (more than trip + reserves here), the ZFW the MZFW
    assert base.fuel_on_board_kg == pytest.approx(max(base.required_fuel_kg, 300000.0 - b744.masses.mzfw))
    assert base.zero_fuel_mass_kg == pytest.approx(min(b744.masses.mzfw, 300000.0 - base.required_fuel_kg))


def test_insufficient_fuel_message(b744, route):
    p = run(b744, route, takeoff_mass_kg=None, zero_fuel_mass_kg=240000.0, fuel_kg=40000.0)
    assert any(m.startswith("INSUFFICIENT FUEL") for m in p.messages)
    ok = run(b744, route, takeoff_mass_kg=None, zero_fuel_mass_kg=230000.0, fuel_kg=60000.0)
    assert not any("FUEL" in m for m in ok.messages)


# ---------------------------------------------------------------------------- bad entries (typed errors)
@pytest.mark.parametrize("kw, error, words", [
    (dict(cruise_altitude_m=46000 * FT), CruiseAltitudeAboveCeilingError, "above the b744 ceiling"),
    (dict(cruise_altitude_m=38000 * FT), CruiseAltitudeAboveMaxAltitudeError, "above the maximum altitude"),
    (dict(cruise_altitude_m=41000 * FT), CruiseAltitudeAboveMaxAltitudeError, "above the maximum altitude"),
    (dict(takeoff_mass_kg=None, zero_fuel_mass_kg=250000.0, fuel_kg=40000.0), ZfwAboveMzfwError, "above the MZFW"),
    (dict(takeoff_mass_kg=400000.0), TowAboveMtowError, "above the MTOW"),
    (dict(takeoff_mass_kg=None, zero_fuel_mass_kg=200000.0, fuel_kg=180000.0), FuelAboveCapacityError,
     "above the usable capacity"),
    (dict(takeoff_mass_kg=150000.0), WeightEntryError, "OEW"),
    (dict(takeoff_mass_kg=300000.0, zero_fuel_mass_kg=240000.0, fuel_kg=50000.0), WeightEntryError, "not ZFW"),
    (dict(takeoff_mass_kg=None, fuel_kg=50000.0), WeightEntryError, "give the take-off mass"),
    (dict(cost_index_kg_min=-5.0), CostIndexError, "cost index"),
    (dict(cost_index_kg_min=1500.0), CostIndexError, "cost index"),
])
def test_bad_entries_raise_typed_errors(b744, route, kw, error, words):
    with pytest.raises(error) as exc:
        run(b744, route, **kw)
    assert words in str(exc.value)
    assert isinstance(exc.value, PredictionError) and isinstance(exc.value, ValueError)
    assert exc.value.scratchpad  # a CDU scratchpad text


def test_max_altitude_scratchpad_names_the_level(b744, route):
    with pytest.raises(CruiseAltitudeAboveMaxAltitudeError) as exc:
        run(b744, route, cruise_altitude_m=38000 * FT)
    assert exc.value.scratchpad.startswith("MAX ALT FL3")


def test_bad_route_strings_raise_route_errors(b744):
    with pytest.raises(RouteUnknownIdentError):
        predict("WSSS DCT XYZZY VHHH", b744, cruise_altitude_m=FL350, takeoff_mass_kg=300000.0)
    with pytest.raises(RouteSyntaxError):
        predict("WSSS DCT DCT VHHH", b744, cruise_altitude_m=FL350, takeoff_mass_kg=300000.0)


def test_to_dict_is_json_ready(base):
    import json

    doc = json.loads(json.dumps(base.to_dict()))
    assert doc["trip_fuel_kg"] == pytest.approx(base.trip_fuel_kg)
    assert doc["points"][0]["ident"] == "RW02C"
    assert doc["reserves"]["total_kg"] == pytest.approx(base.reserves.total_kg)


def test_bench_prediction_rows():
    from fmc_node.bench import bench_prediction

    rows = bench_prediction(repeats=1)
    assert rows and all(set(r) == {"name", "value", "unit", "higher_is_better"} for r in rows)
    assert all(r["unit"] == "ms" and r["higher_is_better"] is False and r["value"] > 0 for r in rows)
