"""Tests of the aircraft performance database and model (avionics_common.aircraft).

Oracles: OpenAP 2.6.2 (Drag, FuelFlow, Thrust, WRAP; kt/ft/kg units) and published
figures, each named where it is used. The atmosphere comes from `ambiance`, which takes
GEOMETRIC altitude: flight levels (geopotential pressure altitudes) are converted first.
"""
import copy
import math
import warnings

import pytest
import yaml
from ambiance import Atmosphere

from avionics_common.aircraft import (
    CLEAN,
    AircraftDataError,
    AircraftPerformance,
    Configuration,
    known_aircraft,
    load_aircraft,
)

openap = pytest.importorskip("openap")

KT = 1852.0 / 3600.0
FT = 0.3048
G0 = 9.80665
LB_PER_LBF_H = 3600.0 * G0  # kg/(N s) -> lb/(lbf h)

# (type, OpenAP engine, mass kg, flight level, Mach): the cruise points of the brief
CRUISE_POINTS = [("b744", "CF6-80C2B1F", 330e3, 350, 0.85), ("a343", "CFM56-5C4", 220e3, 370, 0.82)]


def isa(pressure_altitude_ft: float, isa_deviation_k: float = 0.0):
    """(pressure Pa, temperature K, density kg/m3, speed of sound m/s) at a pressure altitude."""
    atm = Atmosphere(Atmosphere.geop2geom_height(pressure_altitude_ft * FT))
    p = float(atm.pressure[0])
    t = float(atm.temperature[0]) + isa_deviation_k
    return p, t, p / (287.05287 * t), math.sqrt(1.4 * 287.05287 * t)


@pytest.fixture(scope="module")
def aircraft():
    return {name: load_aircraft(name) for name in ("b744", "a343")}


@pytest.fixture(autouse=True)
def _quiet_openap():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        yield


# ----------------------------------------------------------------------------- cruise vs OpenAP

@pytest.mark.parametrize("name,engine,mass,fl,mach", CRUISE_POINTS)
def test_cruise_drag_within_15_percent_of_openap(aircraft, name, engine, mass, fl, mach):
    # oracle: openap.Drag(ac).clean(mass kg, tas kt, alt ft), polar of Sun et al. 2020
    ac = aircraft[name]
    p, t, rho, a = isa(fl * 100)
    tas = mach * a
    ours = ac.drag_force(mass, tas, rho, mach)
    theirs = float(openap.Drag(name.upper()).clean(mass, tas / KT, fl * 100))
    assert ours == pytest.approx(theirs, rel=0.15)


@pytest.mark.parametrize("name,engine,mass,fl,mach", CRUISE_POINTS)
def test_cruise_fuel_flow_at_same_thrust_within_15_percent_of_openap(aircraft, name, engine, mass, fl, mach):
    # oracle: openap.FuelFlow(ac, eng).at_thrust(total N): ICAO-databank fuel curve
    ac = aircraft[name]
    p, t, rho, a = isa(fl * 100)
    total_thrust = float(openap.Drag(name.upper()).clean(mass, mach * a / KT, fl * 100))
    n = ac.engine.count
    ours = n * ac.fuel_flow(total_thrust / n, p, t, mach)
    theirs = float(openap.FuelFlow(name.upper(), eng=engine).at_thrust(total_thrust))
    assert ours == pytest.approx(theirs, rel=0.15)


@pytest.mark.parametrize("name,engine,mass,fl,mach", CRUISE_POINTS)
def test_cruise_fuel_flow_chain_within_15_percent_of_openap_enroute(aircraft, name, engine, mass, fl, mach):
    # our drag -> our fuel flow, against openap.FuelFlow(ac, eng).enroute(mass kg, tas kt, alt ft)
    ac = aircraft[name]
    p, t, rho, a = isa(fl * 100)
    tas = mach * a
    n = ac.engine.count
    ours = n * ac.fuel_flow(ac.drag_force(mass, tas, rho, mach) / n, p, t, mach)
    theirs = float(openap.FuelFlow(name.upper(), eng=engine).enroute(mass, tas / KT, fl * 100))
    assert ours == pytest.approx(theirs, rel=0.15)


@pytest.mark.parametrize("name,engine,mass,fl,mach", CRUISE_POINTS)
def test_cruise_tsfc_in_published_range(aircraft, name, engine, mass, fl, mach):
    # Svoboda (2000) via OpenAP engines.csv: bare-engine cruise TSFC 0.544 (CFM56-5C4) and
    # 0.565 (CF6-80C2B1F) lb/lbf/h at M0.80/35,000 ft; installed at M0.82-0.85 a few % higher
    ac = aircraft[name]
    p, t, rho, a = isa(fl * 100)
    thrust = ac.drag_force(mass, mach * a, rho, mach) / ac.engine.count
    assert 0.54 < ac.tsfc(thrust, p, t, mach) * LB_PER_LBF_H < 0.65


@pytest.mark.parametrize("name,engine,mass,fl,mach", CRUISE_POINTS)
def test_cruise_point_is_within_max_climb_thrust(aircraft, name, engine, mass, fl, mach):
    # both brief cruise points are flown in service, so max climb thrust must cover the drag
    ac = aircraft[name]
    p, t, rho, a = isa(fl * 100)
    need = ac.drag_force(mass, mach * a, rho, mach) / ac.engine.count
    assert ac.max_thrust("max_climb", p, t, mach) > need


@pytest.mark.parametrize("name,engine,mass,fl,mach", CRUISE_POINTS)
def test_max_climb_thrust_at_cruise_within_10_percent_of_openap(aircraft, name, engine, mass, fl, mach):
    # oracle: openap.Thrust(ac, eng).cruise(tas kt, alt ft) (Bartel & Young 2008 anchored at
    # the Svoboda cruise thrust), per engine
    ac = aircraft[name]
    p, t, rho, a = isa(fl * 100)
    theirs = float(openap.Thrust(name.upper(), eng=engine).cruise(mach * a / KT, fl * 100)) / ac.engine.count
    assert ac.max_thrust("max_climb", p, t, mach) == pytest.approx(theirs, rel=0.10)


# ----------------------------------------------------------------------------- stall speeds

def test_747_vref30_at_mlw_matches_published(aircraft):
    # Boeing 747-400: VREF30 ~154 kt at MLW 630,000 lb (flap manoeuvre schedule UP = VREF30 + 80
    # = 234 kt at 285 t, 747-400 AOM speed table); VREF = 1.3 VS(FAR) = 1.23 VS1G
    ac = aircraft["b744"]
    assert ac.masses.mlw == pytest.approx(285763, abs=1)
    vref = 1.23 * ac.stall_speed_cas(ac.masses.mlw, ac.configuration("30", gear_down=True)) / KT
    assert 150.0 <= vref <= 158.0


def test_a340_vref_full_at_mlw_matches_published(aircraft):
    # Airbus: VREF = VLS CONF FULL = 1.23 VS1G ("New VAPP calculation process", 2007); about
    # 139-140 kt at MLW 190 t (estimate; A330/A340 FCOM example VAPP 140 kt); +-5 %
    ac = aircraft["a343"]
    vref = 1.23 * ac.stall_speed_cas(ac.masses.mlw, ac.configuration("FULL", gear_down=True)) / KT
    assert vref == pytest.approx(139.0, rel=0.05)


@pytest.mark.parametrize("name,detent", [("b744", "30"), ("a343", "FULL")])
def test_final_approach_speed_within_openap_wrap_statistics(aircraft, name, detent):
    # oracle: OpenAP WRAP final-approach CAS from ADS-B statistics (Sun et al. 2019), mean and
    # standard deviation (B744 79.0 +- 4.5 m/s, A343 74.3 +- 3.5 m/s); ours at a typical
    # landing mass of 90 % MLW, VAPP = VREF + 5 kt
    ac = aircraft[name]
    mean, sd = openap.WRAP(name.upper()).finalapp_vcas()["statmodel_params"]
    vapp = 1.23 * ac.stall_speed_cas(0.9 * ac.masses.mlw, ac.configuration(detent, True)) + 5 * KT
    assert abs(vapp - mean) < 1.5 * sd


def test_747_flap_manoeuvre_speeds_keep_a_margin_above_stall(aircraft):
    # Boeing 747-400 flap manoeuvre speed schedule: UP = VREF30 + 80 kt, 1: +60, 5: +40,
    # 10: +20, 20: +10 (FCOM normal procedures). Each must sit between 1.23 and 1.6 VS1G.
    ac = aircraft["b744"]
    m = ac.masses.mlw
    vref30 = 1.23 * ac.stall_speed_cas(m, ac.configuration("30"))
    for detent, add_kt in (("clean", 80), ("1", 60), ("5", 40), ("10", 20), ("20", 10)):
        ratio = (vref30 + add_kt * KT) / ac.stall_speed_cas(m, ac.configuration(detent))
        assert 1.23 <= ratio <= 1.6, detent


def test_stall_speed_physics(aircraft):
    ac = aircraft["a343"]
    m = 200e3
    speeds = [ac.stall_speed_cas(m, Configuration(i)) for i in range(len(ac.detents))]
    assert all(b < a for a, b in zip(speeds, speeds[1:]))  # more flap, lower stall speed
    v1 = ac.stall_speed_cas(m, CLEAN)
    assert ac.stall_speed_cas(m, CLEAN, load_factor=2.0) == pytest.approx(v1 * math.sqrt(2.0))
    assert ac.stall_speed_cas(2 * m, CLEAN) == pytest.approx(v1 * math.sqrt(2.0))
    assert ac.stall_speed_cas(m, Configuration(0, gear_down=True)) == pytest.approx(v1)
    assert ac.stall_speed_cas(m, Configuration(0, speedbrake=1.0)) > v1
    p, *_ = isa(35000)
    assert ac.stall_speed_cas(m, CLEAN, pressure_pa=p) > v1  # CAS > EAS at altitude
    # 1-g stall EAS from first principles
    eas = math.sqrt(2 * m * G0 / (101325.0 / (287.05287 * 288.15) * ac.wing_area * ac.cl_max(CLEAN)))  # rho0 = p0 / (R T0)
    assert v1 == pytest.approx(eas, rel=1e-9)


def test_stall_speeds_below_flap_limit_speeds(aircraft):
    # every detent usable: 1.23 VS1G below its VFE (placards: FCOM limitations), at MLW for
    # the landing detents and at MTOW for the others (747-400 VREF30 at MTOW, 181 kt, is
    # indeed above the 180-kt placard: overweight landings use flaps 25)
    for ac in aircraft.values():
        for d in ac.detents[1:]:
            mass = ac.masses.mlw if d.name in ac.landing_detents else ac.masses.mtow
            assert 1.23 * ac.stall_speed_cas(mass, Configuration(d.index)) < d.vfe_cas


# ----------------------------------------------------------------------------- thrust

@pytest.mark.parametrize("name,engine,rated", [("b744", "CF6-80C2B1F", 254.26e3), ("a343", "CFM56-5C4", 151.25e3)])
def test_takeoff_thrust_sea_level_static_is_rated(aircraft, name, engine, rated):
    # ICAO engine emissions databank rated output: CF6-80C2B1F 254.26 kN (UID 2GE045),
    # CFM56-5C4 151.25 kN (UID 2CM015); OpenAP Thrust.takeoff at 0 kt gives the same
    ac = aircraft[name]
    ours = ac.max_thrust("takeoff", 101325.0, 288.15, 0.0)
    assert ours == pytest.approx(rated, rel=0.01)
    theirs = float(openap.Thrust(name.upper(), eng=engine).takeoff(0.0, 0.0)) / ac.engine.count
    assert ours == pytest.approx(theirs, rel=0.01)


@pytest.mark.parametrize("name,engine", [("b744", "CF6-80C2B1F"), ("a343", "CFM56-5C4")])
@pytest.mark.parametrize("kt", [80, 120, 160, 200])
def test_takeoff_thrust_lapse_with_speed_within_6_percent_of_openap(aircraft, name, engine, kt):
    # oracle: Bartel & Young (2008) take-off thrust, openap.Thrust(ac, eng).takeoff(tas kt, alt ft)
    ac = aircraft[name]
    ours = ac.max_thrust("takeoff", 101325.0, 288.15, kt * KT / 340.294)
    theirs = float(openap.Thrust(name.upper(), eng=engine).takeoff(kt, 0.0)) / ac.engine.count
    assert ours == pytest.approx(theirs, rel=0.06)


def test_takeoff_thrust_flat_rated_to_isa_plus_15(aircraft):
    for ac in aircraft.values():
        isa_thrust = ac.max_thrust("takeoff", 101325.0, 288.15, 0.0)
        assert ac.max_thrust("takeoff", 101325.0, 288.15 + 10.0, 0.0) == pytest.approx(isa_thrust)
        assert ac.max_thrust("takeoff", 101325.0, 288.15 - 20.0, 0.0) == pytest.approx(isa_thrust)
        hot = ac.max_thrust("takeoff", 101325.0, 288.15 + 30.0, 0.0)
        assert 0.80 * isa_thrust < hot < 0.95 * isa_thrust  # about 0.7 %/K past the corner


@pytest.mark.parametrize("rating", ["takeoff", "max_continuous", "max_climb", "max_cruise", "idle"])
@pytest.mark.parametrize("mach", [0.3, 0.5, 0.8])
def test_thrust_lapses_with_altitude(aircraft, rating, mach):
    for ac in aircraft.values():
        thrusts = [ac.max_thrust(rating, *isa(ft)[:2], mach) for ft in range(0, 45001, 2500)]
        assert all(b < a for a, b in zip(thrusts, thrusts[1:]))
        assert thrusts[-1] < 0.35 * thrusts[0]


@pytest.mark.parametrize("ft,mach", [(0, 0.0), (0, 0.3), (10000, 0.5), (25000, 0.7), (35000, 0.82), (41000, 0.85)])
@pytest.mark.parametrize("dt", [-15.0, 0.0, 20.0])
def test_idle_below_cruise_below_climb_below_takeoff(aircraft, ft, mach, dt):
    for ac in aircraft.values():
        p, t, *_ = isa(ft, dt)
        idle = ac.idle_thrust(p, t, mach)
        cruise, climb, mct, takeoff = (ac.max_thrust(r, p, t, mach)
                                       for r in ("max_cruise", "max_climb", "max_continuous", "takeoff"))
        assert 0.0 < idle < cruise < climb < mct < takeoff
        assert ac.max_thrust("idle", p, t, mach) == idle


def test_thrust_falls_with_mach_at_sea_level(aircraft):
    for ac in aircraft.values():
        thrusts = [ac.max_thrust("takeoff", 101325.0, 288.15, m / 10) for m in range(0, 6)]
        assert all(b < a for a, b in zip(thrusts, thrusts[1:]))


def test_unknown_rating_is_an_error(aircraft):
    with pytest.raises(ValueError, match="no thrust rating 'toga'.*max_climb"):
        aircraft["b744"].max_thrust("toga", 101325.0, 288.15, 0.0)


# ----------------------------------------------------------------------------- fuel flow

@pytest.mark.parametrize("name,points", [
    ("b744", [(0.07, 0.199), (0.30, 0.650), (0.85, 1.983), (1.00, 2.422)]),  # ICAO UID 2GE045
    ("a343", [(0.07, 0.124), (0.30, 0.386), (0.85, 1.195), (1.00, 1.456)]),  # ICAO UID 2CM015
])
def test_sea_level_static_fuel_flow_reproduces_icao_databank(aircraft, name, points):
    # ICAO databank LTO fuel flows (test bed, new engine) times the 1.04 installed/in-service factor
    ac = aircraft[name]
    for fraction, flow in points:
        ours = ac.fuel_flow(fraction * ac.engine.rated_thrust, 101325.0, 288.15, 0.0)
        assert ours == pytest.approx(1.04 * flow, rel=0.03)


def test_fuel_flow_rises_with_thrust_and_has_an_idle_floor(aircraft):
    for ac in aircraft.values():
        for ft, mach in ((0, 0.0), (10000, 0.45), (35000, 0.8)):
            p, t, *_ = isa(ft)
            idle = ac.idle_thrust(p, t, mach)
            top = ac.max_thrust("takeoff", p, t, mach)
            flows = [ac.fuel_flow(idle + (top - idle) * i / 10, p, t, mach) for i in range(11)]
            assert all(b > a for a, b in zip(flows, flows[1:]))
            assert ac.fuel_flow(0.0, p, t, mach) == pytest.approx(flows[0])
            assert ac.fuel_flow(-5000.0, p, t, mach) == pytest.approx(flows[0])


def test_tsfc_rises_with_mach_and_falls_with_altitude_at_equal_thrust(aircraft):
    # Mattingly: TSFC ~ (0.4 + 0.45 M) sqrt(theta) for high-bypass turbofans
    ac = aircraft["a343"]
    p, t, *_ = isa(30000)
    assert ac.tsfc(25e3, p, t, 0.8) > ac.tsfc(25e3, p, t, 0.6)
    p2, t2, *_ = isa(20000)
    assert ac.tsfc(25e3, p, t, 0.8) < ac.tsfc(25e3, p2, t2, 0.8) * 1.02


# ----------------------------------------------------------------------------- aerodynamics

def test_drag_rises_steeply_beyond_drag_divergence_mach(aircraft):
    for ac in aircraft.values():
        cl = 0.5
        mdd = ac.drag_divergence_mach(cl)
        assert 0.84 < mdd < 0.90

        def slope(m, h=1e-4):
            return (ac.drag_coefficient(cl, m + h) - ac.drag_coefficient(cl, m - h)) / (2 * h)

        assert slope(mdd) == pytest.approx(0.1, rel=0.02)  # the definition of Mdd (Lock's law)
        assert slope(mdd + 0.05) > 3.0 * slope(mdd)  # 80 (M - Mcr)^3
        assert slope(mdd - 0.15) == pytest.approx(0.0, abs=1e-9)  # no wave drag below Mcr
        cds = [ac.drag_coefficient(cl, 0.6 + 0.01 * i) for i in range(36)]
        assert all(b >= a for a, b in zip(cds, cds[1:]))
        assert ac.drag_coefficient(cl, mdd + 0.05) > 1.3 * ac.drag_coefficient(cl, 0.7)  # +30 % in 0.05 Mach
    # higher lift, lower Mdd
    ac = aircraft["b744"]
    assert ac.drag_divergence_mach(0.7) < ac.drag_divergence_mach(0.3)


def test_parabolic_polar_at_low_mach(aircraft):
    # eq. 3.38: CD = CD0 + K CL^2 with K = 1/(pi AR e)
    for ac in aircraft.values():
        k = 1.0 / (math.pi * ac.aspect_ratio * ac.detents[0].oswald_efficiency)
        for cl in (0.0, 0.4, 0.8, -0.3):
            assert ac.drag_coefficient(cl, 0.3) == pytest.approx(ac.cd0 + k * cl * cl)


def test_configuration_drag_increments(aircraft):
    for ac in aircraft.values():
        cl, mach = 1.0, 0.25
        cds = [ac.drag_coefficient(cl, mach, Configuration(i)) for i in range(len(ac.detents))]
        assert all(b > a for a, b in zip(cds, cds[1:]))
        base = ac.drag_coefficient(cl, mach)
        assert ac.drag_coefficient(cl, mach, Configuration(0, gear_down=True)) == pytest.approx(base + ac.gear_delta_cd0)
        half = ac.drag_coefficient(cl, mach, Configuration(0, speedbrake=0.5))
        assert half == pytest.approx(base + 0.5 * ac.speedbrake_delta_cd0)
        # landing configuration L/D at VREF: 6-9 for these types (Roskam Table 3.6 estimates)
        land = ac.configuration(ac.landing_detents[-1], gear_down=True)
        cl_ref = ac.cl_max(land) / 1.23 ** 2
        assert 6.0 < cl_ref / ac.drag_coefficient(cl_ref, 0.2, land) < 9.0


def test_cl_max_rises_with_detent_and_falls_with_speedbrake(aircraft):
    for ac in aircraft.values():
        values = [ac.cl_max(Configuration(i)) for i in range(len(ac.detents))]
        assert all(b > a for a, b in zip(values, values[1:]))
        assert ac.cl_max(Configuration(0, speedbrake=1.0)) < values[0]


def test_detent_lookup_by_name_alias_and_index(aircraft):
    a343 = aircraft["a343"]
    assert a343.detent("CONF 1+F") is a343.detent("1+f") is a343.detent(2)
    assert a343.detent("full").name == "FULL" and a343.detent("clean").index == 0
    b744 = aircraft["b744"]
    assert b744.detent("UP") is b744.detent(0) and b744.detent("30") is b744.detent(6)
    with pytest.raises(ValueError, match=r"no flap detent '35'; detents: clean, 1, 5, 10, 20, 25, 30"):
        b744.drag_coefficient(0.5, 0.3, Configuration("35"))
    with pytest.raises(ValueError, match="no flap detent 7"):
        b744.configuration(7)


def test_configuration_is_a_small_frozen_value():
    c = Configuration("30", gear_down=True, speedbrake=0.5)
    with pytest.raises(Exception):
        c.flaps = "25"
    assert hash(c) == hash(Configuration("30", True, 0.5))
    with pytest.raises(ValueError, match="speedbrake"):
        Configuration(0, speedbrake=1.5)
    with pytest.raises(TypeError):
        Configuration(True)
    with pytest.raises(TypeError):
        Configuration(0, gear_down="yes")


# ----------------------------------------------------------------------------- data contents

def test_masses_tanks_and_limits_are_converted(aircraft):
    b744, a343 = aircraft["b744"], aircraft["a343"]
    # the tanks: ATA 28-00 capacity table 215,541 L (0.6 % below D6-58326-1's 216,840 L usable)
    # at 0.785 kg/L; A340-300 FCOM table: 141,500 L
    assert b744.masses.max_fuel == pytest.approx(215541 * 0.785, rel=0.001)
    assert a343.masses.max_fuel == pytest.approx(141500 * 0.785, rel=0.001)
    assert {t.name for t in a343.tanks} == {"outer_left", "inner_left", "center", "inner_right",
                                             "outer_right", "trim"}
    assert len(b744.tanks) == 8 and b744.tanks[-1].name == "stabilizer"
    assert b744.limits.vmo_cas == pytest.approx(365 * KT) and b744.limits.mmo == 0.92
    assert a343.limits.vfe_cas["FULL"] == pytest.approx(180 * KT)
    assert a343.limits.max_operating_altitude == pytest.approx(41100 * FT)
    assert math.degrees(a343.limits.max_bank) == pytest.approx(67)
    for ac in (b744, a343):
        m = ac.masses
        assert m.oew < m.mzfw <= m.mlw < m.mtow
        assert m.oew + m.max_fuel > m.mlw  # can be fuel-heavy at landing weight
    assert b744.takeoff_detents == ("10", "20") and a343.landing_detents == ("3", "FULL")


# ----------------------------------------------------------------------------- loading

def test_load_by_name_path_and_workspace(tmp_path, monkeypatch, aircraft):
    src = aircraft["b744"].path
    assert load_aircraft("B744").name == "Boeing 747-400"
    assert isinstance(load_aircraft(src), AircraftPerformance)
    assert load_aircraft(str(src)).type == "b744"
    assert set(known_aircraft()) >= {"a343", "b744"}
    # $AVIONICS_WORKSPACE points at another workspace
    (tmp_path / "config").mkdir()
    (tmp_path / "config" / "wiring.yaml").write_text("{}\n")
    (tmp_path / "aircraft").mkdir()
    (tmp_path / "aircraft" / "b744.yaml").write_text(src.read_text())
    monkeypatch.setenv("AVIONICS_WORKSPACE", str(tmp_path))
    assert load_aircraft("b744").path == tmp_path / "aircraft" / "b744.yaml"
    with pytest.raises(AircraftDataError, match=r"unknown aircraft type 'a343'; known types: b744"):
        load_aircraft("a343")


def test_unknown_aircraft_type_lists_the_known_ones():
    with pytest.raises(AircraftDataError, match=r"unknown aircraft type 'b787'; known types: .*a343.*b744"):
        load_aircraft("b787")
    with pytest.raises(ValueError):  # check_flight callers catch ValueError
        load_aircraft("b787")


def test_missing_explicit_file(tmp_path):
    with pytest.raises(AircraftDataError, match="no such aircraft data file"):
        load_aircraft(tmp_path / "x.yaml")


@pytest.fixture(scope="module")
def b744_doc(aircraft):
    return yaml.safe_load(aircraft["b744"].path.read_text())


def _configs(doc):
    return doc["aerodynamics"]["configurations"]


def _del(path):
    def mutate(doc):
        node = doc
        for key in path[:-1]:
            node = node[key]
        del node[path[-1]]
    return mutate


def _set(path, value):
    def mutate(doc):
        node = doc
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value
    return mutate


BAD_VARIANTS = [
    ("negative mass", _set(["masses", "oew_kg"], -1000), r"masses\.oew_kg = -1000: must be > 0"),
    ("mzfw above mtow", _set(["masses", "mzfw_kg"], 400000),
     r"masses\.mzfw_kg = 400000: must not exceed masses\.mtow_kg = 396893"),
    ("oew above mzfw", _set(["masses", "oew_kg"], 250000), r"masses\.oew_kg = 250000: must be less than"),
    ("mass as text", _set(["masses", "mlw_kg"], "285763 kg"), r"masses\.mlw_kg = '285763 kg': must be a number"),
    ("missing mass", _del(["masses", "mtow_kg"]), r"masses\.mtow_kg: missing"),
    ("unknown key", _set(["masses", "mtow_lb"], 875000), r"masses\.mtow_lb = 875000: unknown key; expected one of mlw_kg, mrw_kg"),
    ("landing detent not defined",
     _set(["aerodynamics", "landing_detents"], ["25", "35"]),
     r"aerodynamics\.landing_detents = \['25', '35'\]: flap detent '35' is not among the configurations"),
    ("flap detent removed",
     lambda d: _configs(d).pop(),  # drop flaps 30, still named as a landing detent
     r"flap detent '30' is not among the configurations \(clean, 1, 5, 10, 20, 25\)"),
    ("detent without cl_max", lambda d: _configs(d)[3].pop("cl_max"),
     r"aerodynamics\.configurations\[3\]\.cl_max: missing"),
    ("detent without vfe", lambda d: _configs(d)[2].pop("vfe_kt"),
     r"aerodynamics\.configurations\[2\]\.vfe_kt: missing"),
    ("cl_max not increasing", lambda d: _configs(d)[4].update(cl_max=1.5),
     r"configurations\[4\]\.cl_max = 1\.5: must exceed the previous detent's \(10\) 1\.75"),
    ("duplicate detent name", lambda d: _configs(d)[2].update(name="1"),
     r"configurations\[2\]\.name = '1': name or alias '1' already used"),
    ("first not clean", lambda d: _configs(d)[0].update(name="0deg"), r"first configuration must be 'clean'"),
    ("no source note", lambda d: d["geometry"].pop("source"), r"geometry\.source: every block needs"),
    ("type differs from file name", _set(["type"], "b748"), r"type = 'b748': must match the file name 'b744'"),
    ("missing rating", lambda d: d["engines"]["ratings"].pop("max_climb"),
     r"engines\.ratings\.max_climb: missing \(required ratings"),
    ("cruise factor above climb", lambda d: d["engines"]["ratings"]["max_cruise"].update(thrust_factor=0.95),
     r"max_cruise\.thrust_factor = 0\.95: must not exceed .*max_climb\.thrust_factor = 0\.92"),
    ("tank total off", lambda d: d["fuel"]["tanks"].pop(), r"fuel\.usable_capacity_l = 216840: differs from the sum"),
    ("vfe above vmo", lambda d: _configs(d)[1].update(vfe_kt=400), r"configurations\[1\]\.vfe_kt = 400: must not exceed limits\.vmo_kt = 365"),
    ("bad schema version", _set(["schema_version"], 2), r"schema_version = 2: this loader reads schema version 1"),
]


@pytest.mark.parametrize("label,mutate,message", BAD_VARIANTS, ids=[v[0] for v in BAD_VARIANTS])
def test_malformed_files_are_rejected_with_file_key_and_value(tmp_path, b744_doc, label, mutate, message):
    doc = copy.deepcopy(b744_doc)
    mutate(doc)
    path = tmp_path / "b744.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    with pytest.raises(AircraftDataError, match=message) as info:
        load_aircraft(path)
    assert str(info.value).startswith(str(path))


def test_invalid_yaml_syntax(tmp_path):
    path = tmp_path / "b744.yaml"
    path.write_text("masses: {oew_kg: 1\n  mtow_kg: [\n")
    with pytest.raises(AircraftDataError, match=r"b744\.yaml: not valid YAML"):
        load_aircraft(path)


def test_top_level_not_a_mapping(tmp_path):
    path = tmp_path / "b744.yaml"
    path.write_text("- just\n- a list\n")
    with pytest.raises(AircraftDataError, match="top level: must be a mapping"):
        load_aircraft(path)


def test_third_type_needs_only_a_data_file(tmp_path, b744_doc):
    # a new type is a data file: a copy renamed loads without code changes
    doc = copy.deepcopy(b744_doc)
    doc["type"] = "b74x"
    doc["masses"]["mtow_kg"] = 390000
    path = tmp_path / "b74x.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    ac = load_aircraft(path)
    assert ac.type == "b74x" and ac.masses.mtow == 390000


# ----------------------------------------------------------------------------- benchmark

def test_bench_performance_reports_rates():
    from avionics_common.bench import bench_performance

    rows = bench_performance("a343", calls=200)
    assert {r["name"] for r in rows} >= {"performance.drag_coefficient", "performance.max_thrust",
                                          "performance.fuel_flow"}
    for r in rows:
        assert set(r) == {"name", "value", "unit", "higher_is_better"}
        assert r["value"] > 0 and r["unit"] == "calls/s" and r["higher_is_better"] is True
