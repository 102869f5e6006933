"""The FMC flight plan: departure, en-route points, arrival to the ILS, constraints, geodesic
distances, modifications, and the typed errors of bad entries."""
import pytest
from geographiclib.geodesic import Geodesic

from avionics_ros.params import FlightParams
from fmc_node.flightplan import (
    APPROACH_HEIGHT_M,
    FT,
    INTERCEPT_DISTANCE_M,
    KT,
    NM,
    CruiseLevelAboveCeiling,
    FuelAboveCapacity,
    GrossWeightAboveMtow,
    InvalidEntry,
    NotInDatabase,
    PerfInit,
    ZfwAboveMzfw,
    build_plan,
    check_perf,
    parse_altitude_entry,
    parse_constraint_entry,
    waypoint_from_ident,
)

GEOD = Geodesic.WGS84
PERF = PerfInit(zfw_kg=219000.0, fuel_kg=20000.0, reserves_kg=8000.0, cost_index=80.0, cruise_altitude_m=24000 * FT)


@pytest.fixture(scope="module")
def b744():
    from avionics_common.aircraft import load_aircraft

    return load_aircraft("b744")


def test_demo_plan_departure_and_arrival_to_the_ils():
    from navdata import get_database

    db = get_database()
    plan = build_plan("WSSS/02C WMKK/32L", PERF)
    idents = [w.ident for w in plan.waypoints]
    assert idents == ["RW02C", "(1517)", "CF32L", "RW32L"]
    legs = [w.leg for w in plan.waypoints]
    assert legs == ["IF", "CA", "DF", "TF"]
    dep, arr = db.runway("WSSS", "02C"), db.runway("WMKK", "32L")
    ca = plan.waypoints[1]
    assert ca.course_deg == pytest.approx(dep.heading_true_deg)
    assert ca.ca_altitude_m == pytest.approx(dep.elevation_m + 1500 * FT)
    g = GEOD.Inverse(dep.threshold_lat_deg, dep.threshold_lon_deg, ca.lat_deg, ca.lon_deg)
    assert g["azi1"] % 360 == pytest.approx(dep.heading_true_deg, abs=1e-6)    # on the extended centreline
    ip = plan.waypoints[2]
    g = GEOD.Inverse(arr.threshold_lat_deg, arr.threshold_lon_deg, ip.lat_deg, ip.lon_deg)
    assert g["s12"] == pytest.approx(INTERCEPT_DISTANCE_M, abs=0.5)
    assert (g["azi1"] - arr.heading_true_deg) % 360 == pytest.approx(180.0, abs=1e-6)
    assert 12 * NM - 1.0 <= g["s12"] <= 15 * NM
    assert ip.alt_min_m == ip.alt_max_m == pytest.approx(round((arr.elevation_m + APPROACH_HEIGHT_M) / FT, -2) * FT)
    assert 3000 * FT <= ip.alt_min_m <= 4000 * FT
    # the final approach course to the threshold
    assert plan.legs[-1].course_start_deg == pytest.approx(arr.heading_true_deg, abs=0.01)
    assert plan.waypoints[-1].alt_max_m == pytest.approx(arr.elevation_m + 50 * FT)


def test_route_distance_matches_geographiclib_to_0_1_percent():
    from navdata import parse_route

    text = "WSSS/02C VJR VMK/FL240 VKL WMKK/32L"
    plan = build_plan(text, PERF)
    ref = sum(GEOD.Inverse(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg)["s12"]
              for a, b in zip(plan.waypoints, plan.waypoints[1:]))
    assert plan.total_distance_m == pytest.approx(ref, rel=1e-3)
    # the en-route part is the route string's geodesics (navdata), first to last fix
    route = parse_route(text)
    i0, i1 = plan.index_of("VJR"), plan.index_of("VKL")
    assert plan.cumulative_m[i1] - plan.cumulative_m[i0] == pytest.approx(
        sum(leg.distance_m for leg in route.legs[1:3]), rel=1e-3)
    # and a long route: Singapore - Hong Kong
    plan = build_plan("WSSS/02C VJR 0300N10500E 1000N11000E VHHH/07R", PERF)
    ref = sum(GEOD.Inverse(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg)["s12"]
              for a, b in zip(plan.waypoints, plan.waypoints[1:]))
    assert plan.total_distance_m == pytest.approx(ref, rel=1e-3)
    assert plan.total_distance_m > 1200 * NM


def test_constraints_from_the_route_string():
    plan = build_plan("WSSS/02C VJR/A100/K250 VMK/FL240 VKL/B120 WMKK/32L", PERF)
    vjr, vmk, vkl = (plan.waypoints[plan.index_of(x)] for x in ("VJR", "VMK", "VKL"))
    assert vjr.alt_min_m == pytest.approx(10000 * FT) and vjr.alt_max_m is None
    assert vjr.speed_max_m_s == pytest.approx(250 * KT)
    assert vmk.alt_min_m == vmk.alt_max_m == pytest.approx(24000 * FT)
    assert vkl.alt_max_m == pytest.approx(12000 * FT) and vkl.alt_min_m is None
    assert vjr.constraint_text() == "250/10000A"
    assert vmk.constraint_text() == "/FL240"
    assert vkl.constraint_text() == "/FL120B"


def test_a_base_point_when_the_intercept_turn_exceeds_60_degrees():
    # arriving from the north-west onto 32L (final course 326 deg): a base point is inserted
    plan = build_plan("WSSS/02C 0400N10100E WMKK/32L", PERF)
    assert [w.kind for w in plan.waypoints][-3:] == ["BASE", "IP", "RUNWAY"]
    base, ip = plan.waypoints[-3], plan.waypoints[-2]
    turn = (plan.legs[-2].course_end_deg - plan.legs[-1].course_start_deg + 180) % 360 - 180
    assert abs(turn) < 60
    plan = build_plan("WSSS/02C WMKK/32L", PERF)
    assert "BASE" not in [w.kind for w in plan.waypoints]


@pytest.mark.parametrize("text,error,fragment", [
    ("WSSS/02C XYZZY WMKK/32L", NotInDatabase, "XYZZY"),
    ("WSSS/02C VJR QQQQ/32L", NotInDatabase, "QQQQ"),
    ("WSSS/09 WMKK/32L", NotInDatabase, "09"),
    ("WSSS/02C A464 VKL WMKK/32L", NotInDatabase, "A464"),
    ("WSSS/02C VJR/Z999 WMKK/32L", InvalidEntry, "constraint"),
    ("WSSS", InvalidEntry, "departure and an arrival"),
    ("WSSS/02C V$R WMKK/32L", InvalidEntry, "V$R"),
])
def test_bad_routes_raise_typed_errors_naming_the_fault(text, error, fragment):
    with pytest.raises(error) as exc:
        build_plan(text, PERF)
    assert fragment in str(exc.value)
    assert exc.value.scratchpad == ("NOT IN DATA BASE" if error is NotInDatabase else "INVALID ENTRY")


def test_init_checks_against_the_aircraft_limits(b744):
    from dataclasses import replace

    check_perf(b744, PERF)
    with pytest.raises(ZfwAboveMzfw, match="MZFW") as e:
        check_perf(b744, replace(PERF, zfw_kg=250000.0))
    assert e.value.scratchpad == "ZFW ABOVE MZFW"
    with pytest.raises(CruiseLevelAboveCeiling) as e:
        check_perf(b744, replace(PERF, cruise_altitude_m=47000 * FT))
    assert e.value.scratchpad == "MAX ALT FL451"
    with pytest.raises(GrossWeightAboveMtow):
        check_perf(b744, replace(PERF, fuel_kg=169000.0, zfw_kg=240000.0))
    with pytest.raises(FuelAboveCapacity):
        check_perf(b744, replace(PERF, fuel_kg=175000.0, zfw_kg=200000.0))
    with pytest.raises(InvalidEntry):
        check_perf(b744, replace(PERF, cost_index=1500.0))


def test_altitude_and_constraint_entries(b744):
    ceiling = b744.limits.max_operating_altitude
    assert parse_altitude_entry("FL350", ceiling) == pytest.approx(35000 * FT)
    assert parse_altitude_entry("350", ceiling) == pytest.approx(35000 * FT)
    assert parse_altitude_entry("35000", ceiling) == pytest.approx(35000 * FT)
    with pytest.raises(CruiseLevelAboveCeiling):
        parse_altitude_entry("FL460", ceiling)
    for bad in ("FL", "35X00", "", "-100"):
        with pytest.raises(InvalidEntry):
            parse_altitude_entry(bad, ceiling)
    assert parse_constraint_entry("250/", ceiling, b744.limits.vmo_cas) == {"speed_max_m_s": pytest.approx(250 * KT)}
    c = parse_constraint_entry("/8000A", ceiling, b744.limits.vmo_cas)
    assert c["alt_min_m"] == pytest.approx(8000 * FT) and c["alt_max_m"] is None
    c = parse_constraint_entry("240/FL120", ceiling, b744.limits.vmo_cas)
    assert c["alt_min_m"] == c["alt_max_m"] == pytest.approx(12000 * FT)
    for bad in ("250", "/", "999/", "/FL999", "ABC/100"):
        with pytest.raises((InvalidEntry, CruiseLevelAboveCeiling)):
            parse_constraint_entry(bad, ceiling, b744.limits.vmo_cas)


def test_modifications_make_new_plans_and_leave_the_original():
    plan = build_plan("WSSS/02C VJR VMK VKL WMKK/32L", PERF).with_active(3)
    idents = [w.ident for w in plan.waypoints]
    d = plan.direct_to(plan.index_of("VKL"), (2.0, 102.5))
    assert [w.ident for w in d.waypoints][:5] == ["RW02C", "(1517)", "VJR", "T-P", "VKL"]
    assert "VMK" not in [w.ident for w in d.waypoints]
    assert d.active_index == 4 and d.waypoints[4].leg == "DF"
    assert [w.ident for w in plan.waypoints] == idents            # untouched
    vpk = waypoint_from_ident("SAPAT", (2.5, 102.0))
    ins = plan.insert(plan.index_of("VKL"), vpk)
    assert [w.ident for w in ins.waypoints].index("SAPAT") == plan.index_of("VKL")
    dl = plan.delete(plan.index_of("VKL"))
    assert "VKL" not in [w.ident for w in dl.waypoints]
    with pytest.raises(InvalidEntry):
        plan.delete(plan.intercept_index)                          # the approach is not deletable
    with pytest.raises(InvalidEntry):
        plan.delete(1)                                             # behind the active leg
    c = plan.with_constraint(plan.index_of("VKL"), alt_max_m=11000 * FT)
    assert c.waypoints[c.index_of("VKL")].alt_max_m == pytest.approx(11000 * FT)
    assert plan.waypoints[plan.index_of("VKL")].alt_max_m is None
    with pytest.raises(NotInDatabase):
        waypoint_from_ident("QXQXQ", (2.0, 102.0))


def test_plan_as_a_route_for_the_predictor():
    plan = build_plan("WSSS/02C VJR VKL/B120 WMKK/32L", PERF)
    route = plan.to_route()
    assert [p.ident for p in route.points] == [w.ident for w in plan.waypoints]
    assert route.total_distance_m == pytest.approx(plan.total_distance_m, rel=1e-9)
    vkl = route.points[plan.index_of("VKL")]
    assert vkl.altitude_constraint.max_altitude_m == pytest.approx(12000 * FT)
    assert route.points[plan.intercept_index].altitude_constraint is None   # the predictor's approach model


def test_make_core_refuses_bad_init_entries_with_typed_errors():
    from fmc_node.core import make_core

    with pytest.raises(NotInDatabase, match="XYZZY"):
        make_core("fmc_l", FlightParams(route="WSSS/02C XYZZY WMKK/32L"))
    with pytest.raises(InvalidEntry):
        make_core("fmc_l", FlightParams(route="WSSS/02C VJR/K9 WMKK/32L"))
    with pytest.raises(CruiseLevelAboveCeiling, match="45,100"):
        make_core("fmc_l", FlightParams(cruise_altitude_ft=47000))
    with pytest.raises(ZfwAboveMzfw, match="MZFW"):
        make_core("fmc_l", FlightParams(zfw_kg=260000))
    # all of them are ValueErrors: the node's main prints them and exits 2
    assert issubclass(ZfwAboveMzfw, ValueError)
