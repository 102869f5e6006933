"""The scripted test pilot flies a whole WSSS 02C -> WMKK 32L flight for both types, in
process (Engines + Dynamics + ScriptedPilot at 50 Hz, no ROS).

Limits checked every frame come from the aircraft data files (VMO/MMO, VFE: FCOM
limitations as carried in ros2_ws/aircraft/<type>.yaml) and from the brief (bank <= 35 deg,
load factor 0.5-1.8 g in normal flight above 50 ft, no tail strike, touchdown 300-600 m past
the threshold within 5 m of the centreline at less than 3 ft/s). The runways come from the
X-Plane nav.dat shipped with OpenAP (see pilot.py); geographiclib is the oracle for the
great-circle distance between them.
"""
import math

import pytest
from geographiclib.geodesic import Geodesic

from avionics_common.aircraft import load_aircraft
from flight_model.dynamics import FT, KT, Runway
from flight_model.pilot import PHASES, ScriptedPilot
from flight_model.scripted_flight import WMKK_32L, WSSS_02C, fly_scripted

RAD = math.radians
ROUTE = [(RAD(1.75), RAD(103.40)), (RAD(2.20), RAD(102.50))]
# (payload-ish zero-fuel margin, fuel kg per tank name, cruise altitude, cruise Mach)
FLIGHTS = {
    "b744": (40000.0, {"main_1": 4000.0, "main_2": 10000.0, "main_3": 10000.0, "main_4": 4000.0},
             24000 * FT, 0.80),
    "a343": (30000.0, {"inner_left": 8000.0, "inner_right": 8000.0}, 24000 * FT, 0.78),
}


@pytest.fixture(scope="module", params=sorted(FLIGHTS))
def flight(request):
    typ = request.param
    perf = load_aircraft(typ)
    payload, fuel, alt, mach = FLIGHTS[typ]
    mass = perf.masses.oew + payload + sum(fuel.values())
    log = fly_scripted(perf, WSSS_02C, WMKK_32L, mass_kg=mass, fuel_by_tank_kg=fuel, cruise_altitude_m=alt,
                       cruise_mach=mach, route_points=ROUTE, keep_every=50)
    td = log.touchdown
    print(f"\n{typ}: {'completed' if log.completed else 'NOT completed'} in {log.time_s / 60:.1f} min, "
          f"fuel {log.fuel_burned_kg:.0f} kg, {log.ground_distance_m / 1000:.1f} km over the ground; "
          f"take-off to 35 ft {log.takeoff_distance_35ft_m:.0f} m; touchdown "
          f"{td.distance_past_threshold_m:.0f} m past the threshold, {td.lateral_offset_m:+.2f} m off the "
          f"centreline, sink {td.sink_rate_m_s / FT:.2f} ft/s at {td.cas_m_s / KT:.0f} kt; n "
          f"{log.load_factor_range[0]:.2f}..{log.load_factor_range[1]:.2f}; max bank "
          f"{math.degrees(log.max_bank_rad):.1f} deg; phases {[(round(t), p) for t, p in log.phases]}")
    return perf, log


def test_flight_completes_through_every_phase(flight):
    perf, log = flight
    assert log.completed and not log.nan_seen
    seen = [p for _, p in log.phases if p in PHASES]
    assert seen == list(PHASES[1:])           # climb, cruise, descent, approach, landing, rollout, stopped
    assert 20 * 60 < log.time_s < 45 * 60
    assert 295e3 < log.ground_distance_m < 340e3
    assert 1000.0 < log.fuel_burned_kg < 12000.0


def test_no_limit_exceeded(flight):
    perf, log = flight
    assert log.max_cas_over_vmo_m_s <= 0.0, f"VMO exceeded by {log.max_cas_over_vmo_m_s / KT:.1f} kt"
    assert log.max_mach_over_mmo <= 0.0
    assert log.vfe_exceeded_m_s <= 0.0, f"VFE exceeded by {log.vfe_exceeded_m_s / KT:.1f} kt"
    assert log.max_bank_rad <= RAD(35.0) + 1e-9
    lo, hi = log.load_factor_range
    assert 0.5 <= lo and hi <= 1.8
    assert not log.tail_strike and not log.stalled
    assert log.min_cas_margin > 1.13           # never slower than 1.13 VS1G airborne (FAR 25.107 V2 margin)


def test_cruise_altitude_reached_and_held(flight):
    perf, log = flight
    alt = FLIGHTS[perf.type][2]
    assert abs(log.max_altitude_m - alt) < 30.0
    cruise = [s for s in log.states if abs(s.h_m - alt) < 15.0 and abs(s.v_down_m_s) < 0.5]
    assert len(cruise) * 50 * 0.02 > 60.0      # more than a minute level at the cruise altitude


def test_touchdown_and_stop_on_the_arrival_runway(flight):
    perf, log = flight
    td = log.touchdown
    assert td is not None and td.on_runway and td.runway == WMKK_32L
    assert 300.0 <= td.distance_past_threshold_m <= 600.0
    assert abs(td.lateral_offset_m) < 5.0
    assert td.sink_rate_m_s < 3.0 * FT
    assert math.degrees(td.pitch_rad) < 9.0    # well clear of the tail (11-11.5 deg)
    last = log.states[-1]
    along, cross = WMKK_32L.along_cross(last.lat_rad, last.lon_rad)
    assert last.on_ground and along < WMKK_32L.length_m and abs(cross) < 5.0


def test_runways_from_nav_data():
    """Headings and positions as in the brief (02C about 023 deg true, 32L about 327 deg),
    and the sector length about 300 km (geographiclib WGS-84 geodesic)."""
    assert math.degrees(WSSS_02C.heading_true_rad) == pytest.approx(23.0, abs=0.5)
    assert math.degrees(WMKK_32L.heading_true_rad) == pytest.approx(327.0, abs=1.5)
    assert math.degrees(WSSS_02C.threshold_lat_rad) == pytest.approx(1.35, abs=0.05)
    assert math.degrees(WMKK_32L.threshold_lon_rad) == pytest.approx(101.71, abs=0.05)
    g = Geodesic.WGS84.Inverse(math.degrees(WSSS_02C.threshold_lat_rad), math.degrees(WSSS_02C.threshold_lon_rad),
                               math.degrees(WMKK_32L.threshold_lat_rad), math.degrees(WMKK_32L.threshold_lon_rad))
    assert 280e3 < g["s12"] < 310e3
    # along/cross round trip
    lat, lon = WMKK_32L.point(-5000.0, 120.0)
    a, c = WMKK_32L.along_cross(lat, lon)
    assert a == pytest.approx(-5000.0, abs=1e-6) and c == pytest.approx(120.0, abs=1e-6)


def test_pilot_bad_input():
    perf = load_aircraft("b744")
    with pytest.raises(ValueError, match="cruise_mach"):
        ScriptedPilot(perf, WSSS_02C, WMKK_32L, 10000.0, 0.95)
    with pytest.raises(ValueError, match="cruise_altitude_m"):
        ScriptedPilot(perf, WSSS_02C, WMKK_32L, 20000.0, 0.8)
    with pytest.raises(ValueError, match="departure"):
        ScriptedPilot(perf, (1.0, 2.0), WMKK_32L, 10000.0, 0.8)
    with pytest.raises(ValueError, match="Runway.length_m"):
        Runway(0.0, 0.0, 0.0, 0.0, -10.0)
    p = ScriptedPilot(perf, WSSS_02C, WMKK_32L, 10000.0, 0.8)
    with pytest.raises(ValueError, match="dt"):
        p.controls(None, None, 0.0)


# ---------------------------------------------------------------------------- the take-over
def _pilot_and_dynamics():
    from avionics_common.atmosphere import StandardAtmosphere
    from flight_model.dynamics import Controls, Dynamics

    perf = load_aircraft("b744")
    pilot = ScriptedPilot(perf, WSSS_02C, WMKK_32L, 24000 * FT, 0.84, ROUTE)
    dyn = Dynamics(perf, StandardAtmosphere(), None, runways=(WSSS_02C, WMKK_32L))
    fuel = {"main_1": 4000.0, "main_2": 10000.0, "main_3": 10000.0, "main_4": 4000.0}
    return perf, pilot, dyn, fuel, Controls


def _along(leg, frac):
    from geographiclib.geodesic import Geodesic

    a, b = leg.a, leg.b
    g = Geodesic.WGS84.InverseLine(math.degrees(a[0]), math.degrees(a[1]), math.degrees(b[0]), math.degrees(b[1]))
    p = g.Position(frac * g.s13)
    return math.radians(p["lat2"]), math.radians(p["lon2"]), math.radians(p["azi2"])


def test_the_leg_comes_from_where_the_aircraft_is():
    _, pilot, _, _, _ = _pilot_and_dynamics()
    for i, leg in enumerate(pilot.legs):
        lat, lon, _ = _along(leg, 0.5)
        assert pilot.leg_for_position(lat, lon) == i
    # abeam a leg's end (a fly-by turn cut the corner): the next leg
    lat, lon, _ = _along(pilot.legs[1], 0.02)
    assert pilot.leg_for_position(lat, lon) == 1
    # far beyond the threshold: the final leg
    assert pilot.leg_for_position(*WMKK_32L.point(5000.0)) == len(pilot.legs) - 1


@pytest.mark.parametrize("where,alt_ft,phase", [
    ("leg1", 24000.0, "cruise"), ("leg1", 23800.0, "cruise"), ("leg1", 23600.0, "climb"),
    ("leg1", 26000.0, "cruise"), ("leg2_end", 24000.0, "descent"), ("final_20nm", 5000.0, "approach"),
    ("final_20nm", 11000.0, "descent"), ("climb_out", 2500.0, "takeoff"), ("climb_out", 3500.0, "climb"),
])
def test_the_phase_of_a_take_over_comes_from_where_the_aircraft_is(where, alt_ft, phase):
    perf, pilot, dyn, fuel, Controls = _pilot_and_dynamics()
    if where == "leg1":
        lat, lon, hdg = _along(pilot.legs[1], 0.3)
    elif where == "leg2_end":
        lat, lon, hdg = _along(pilot.legs[2], 0.9)
    elif where == "final_20nm":
        (lat, lon), hdg = WMKK_32L.point(-20 * 1852.0), WMKK_32L.heading_true_rad
    else:
        lat, lon, hdg = _along(pilot.legs[0], 0.5)
    state = dyn.reset_in_flight(lat, lon, alt_ft * FT, 200.0, hdg, perf.masses.oew + 60000.0, fuel)
    pilot.take_over(state, Controls(flap_lever=0, gear_down=False))
    assert pilot.phase == phase
    assert "take-over" in [what for _, what in pilot.log]


def test_on_the_runway_a_take_over_is_a_take_off_or_a_roll_out():
    perf, pilot, dyn, fuel, Controls = _pilot_and_dynamics()
    state = dyn.reset_on_runway(WSSS_02C, perf.masses.oew + 60000.0, fuel)
    pilot.take_over(state, Controls(flap_lever=3))
    assert pilot.phase == "takeoff" and pilot.leg == 0 and not pilot._brake_release and pilot._flap == 3


def test_a_take_over_mid_route_steers_along_the_route_ahead_not_back():
    """The turn-back: a crew model that did not fly the first part of the route (its leg
    still the first) banks hard to turn back towards the first waypoint; after the take-over
    it flies on along the leg it is on."""
    perf, pilot, dyn, fuel, Controls = _pilot_and_dynamics()
    lat, lon, hdg = _along(pilot.legs[1], 0.6)
    state = dyn.reset_in_flight(lat, lon, 24000 * FT, 230.0, hdg, perf.masses.oew + 60000.0, fuel)
    air = dyn.atmosphere.at_altitude(state.h_m)
    stale = ScriptedPilot(perf, WSSS_02C, WMKK_32L, 24000 * FT, 0.84, ROUTE)
    stale.phase = "cruise"                   # and its leg the first: it sequences on to the leg ahead
    c = stale.controls(state, air, 0.02)
    assert stale.leg == 1 and abs(c.bank_cmd_rad) < RAD(3.0)
    pilot.take_over(state, Controls(flap_lever=0, gear_down=False, thrust_lever=(0.7,) * 4))
    c = pilot.controls(state, air, 0.02)
    assert pilot.leg == 1 and abs(c.bank_cmd_rad) < RAD(3.0)
    assert c.flap_lever == 0 and not c.gear_down


def test_the_pilot_sequences_a_leg_once_past_its_end():
    """A waypoint passed abeam wider than the turn anticipation (the autoflight's path cut
    the corner) is sequenced all the same."""
    perf, pilot, dyn, fuel, Controls = _pilot_and_dynamics()
    leg = pilot.legs[1]
    lat, lon, hdg = _along(leg, 1.0)
    lat += RAD(0.1)                        # 6 nm to the side of the waypoint
    from flight_model.pilot_legs import _along_cross

    assert _along_cross(leg, lat, lon)[0] >= leg.length - 2000.0
    state = dyn.reset_in_flight(lat, lon, 24000 * FT, 230.0, hdg, perf.masses.oew + 60000.0, fuel)
    pilot.phase, pilot.leg = "cruise", 1
    pilot.controls(state, dyn.atmosphere.at_altitude(state.h_m), 0.02)
    assert pilot.leg >= 2
