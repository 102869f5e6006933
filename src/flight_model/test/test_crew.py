"""The crew's procedures from what it sees (a scripted cockpit), each at its threshold:
TO/GA and the brake release at the line-up, gear up, CMD, flap retraction and extension,
gear down, APP, the ILS, the autobrake, the roll-out (reverse, the autopilot off, the
stop) and the take-over rule; and the phases from the avionics' words."""
import dataclasses
import math

import pytest

from avionics_bus.units import FT, KT
from avionics_common.aircraft import load_aircraft
from flight_model.brakes import OFF, RTO, BrakeControlUnit, load_autobrake
from flight_model.cockpit import Cockpit
from flight_model.crew import (
    AP_ENGAGE_HEIGHT_M,
    AP_OFF_GROUND_SPEED,
    CMD_RETRY_S,
    FLAP_RETRACT_HEIGHT_M,
    GEAR_DOWN_HEIGHT_M,
    GEAR_UP_HEIGHT_M,
    REVERSE_FULL_CAS,
    REVERSE_IDLE_CAS,
    STOPPED_GROUND_SPEED,
    TAKEOVER_WAIT_S,
    Crew,
)
from flight_model.mcp import Mcp
from flight_model.phases import PhaseTracker
from flight_model.pilot import ScriptedPilot
from flight_model.scripted_flight import WMKK_32L, WSSS_02C

PERF = load_aircraft("b744")
MASS = 330_000.0
FMA_TAKEOFF = {"lateral_mode": 1, "vertical_mode": 1, "autothrottle_mode": 1, "autopilot_engaged": 0,
               "autoland_status": 0, "autopilot_disconnect_warning": 0}


def crew(aircraft="b744"):
    perf = load_aircraft(aircraft)
    pilot = ScriptedPilot(perf, WSSS_02C, WMKK_32L, 24000 * FT, perf.procedures.cruise_mach)
    return Crew(perf, pilot, Mcp(), BrakeControlUnit(load_autobrake(aircraft)))


def lined_up(c: Crew, t=1.0, **kw) -> Cockpit:
    """The cockpit at the line-up with everything ready for TO/GA."""
    base = dict(t_s=t, cas=0.0, ground_speed=0.0, vertical_speed=0.0, lat=WSSS_02C.threshold_lat_rad,
                lon=WSSS_02C.threshold_lon_rad, irs_nav=True, radio_height=2.0,
                fmc={"phase": 0, "takeoff_flap": c.takeoff_flap}, v2=80.0, vr=75.0, n1_limit=0.95,
                gross_weight=MASS, n1=[0.25] * 4, flap_lever={"lever_position": c.takeoff_flap, "in_transit": 0},
                gear={"weight_on_wheels": 1}, fmas=[(True, dict(FMA_TAKEOFF))], fcc_valid=3)
    base.update(kw)
    return Cockpit(**base)


def airborne(c: Crew, t=40.0, phase=1, fma=None, **kw) -> Cockpit:
    f = {**FMA_TAKEOFF, "lateral_mode": 2, "vertical_mode": 2, **(fma or {})}
    base = dict(t_s=t, cas=85.0, ground_speed=85.0, vertical_speed=5.0, lat=WSSS_02C.threshold_lat_rad,
                lon=WSSS_02C.threshold_lon_rad, irs_nav=True, radio_height=300.0, fmc={"phase": phase},
                target_cas=90.0, gross_weight=MASS, n1=[0.9] * 4,
                flap_lever={"lever_position": c.flap_lever, "in_transit": 0}, gear={"weight_on_wheels": 0},
                fmas=[(True, f)], fcc_valid=3)
    base.update(kw)
    return Cockpit(**base)


def fly_off(c: Crew) -> None:
    """Through the line-up and the lift-off (the airborne flag set)."""
    c.step(lined_up(c), True)
    c.step(lined_up(c, 2.0, n1=[0.9] * 4), True)
    c.step(airborne(c, 30.0, radio_height=20.0, vertical_speed=0.5), True)


# ---------------------------------------------------------------------------- line-up
def test_at_the_line_up_the_brakes_are_set_rto_armed_and_the_at_armed():
    c = crew()
    assert c.bcu.parking_brake and c.bcu.selector == RTO and c.bcu.armed and c.mcp.at_arm
    assert c.flap_lever == PERF.detent(PERF.procedures.takeoff_flap).index and c.gear_down


@pytest.mark.parametrize("missing", ["irs_nav", "ground_speed", "vspeeds", "flaps", "fcc"])
def test_toga_waits_for_the_irs_the_speeds_the_flaps_and_an_fcc(missing):
    c = crew()
    change = {"irs_nav": {"irs_nav": False}, "ground_speed": {"ground_speed": None},
              "vspeeds": {"v2": None, "vr": None},
              "flaps": {"flap_lever": {"lever_position": c.takeoff_flap, "in_transit": 1}},
              "fcc": {"fcc_valid": 0}}[missing]
    c.step(lined_up(c, **change), True)
    assert not c.toga and not c.mcp.pressed("toga", 1.0)
    c.step(lined_up(c, 1.1), True)
    assert c.toga and c.mcp.pressed("toga", 1.1)


def test_the_fmc_take_off_flap_is_set_before_toga():
    c = crew()
    c.step(lined_up(c, fmc={"phase": 0, "takeoff_flap": 3}), True)
    assert c.flap_lever == 3 and not c.toga                     # the SFCC still shows the old lever
    c.step(lined_up(c, 1.2, fmc={"phase": 0, "takeoff_flap": 3},
                    flap_lever={"lever_position": 3, "in_transit": 0}), True)
    assert c.toga


def test_brakes_released_at_90_percent_of_the_fmc_n1():
    c = crew()
    c.step(lined_up(c), True)
    c.step(lined_up(c, 2.0, n1=[0.899 * 0.95] * 4), True)
    assert c.bcu.parking_brake and not c.brakes_released
    c.step(lined_up(c, 2.1, n1=[0.901 * 0.95] * 4), True)
    assert not c.bcu.parking_brake and c.brakes_released


# ---------------------------------------------------------------------------- after lift-off
def test_gear_up_at_a_positive_rate_above_35_ft_with_the_autobrake_off():
    c = crew()
    fly_off(c)
    c.step(airborne(c, 31.0, radio_height=GEAR_UP_HEIGHT_M - 0.1, vertical_speed=2.0), True)
    c.step(airborne(c, 31.1, radio_height=GEAR_UP_HEIGHT_M + 0.1, vertical_speed=0.9), True)
    assert c.gear_down and c.bcu.selector == RTO
    c.step(airborne(c, 31.2, radio_height=GEAR_UP_HEIGHT_M + 0.1, vertical_speed=1.1), True)
    assert not c.gear_down and c.bcu.selector == OFF


def test_cmd_at_250_ft_with_two_valid_channels_and_again_every_10_s():
    c = crew()
    fly_off(c)
    c.step(airborne(c, 35.0, radio_height=AP_ENGAGE_HEIGHT_M - 0.1), True)
    assert c.cmd_at is None
    c.step(airborne(c, 35.1, radio_height=AP_ENGAGE_HEIGHT_M + 0.1, fcc_valid=1), True)
    assert c.cmd_at is None
    c.step(airborne(c, 35.2, radio_height=AP_ENGAGE_HEIGHT_M + 0.1), True)
    assert c.cmd_at == 35.2 and c.mcp.pressed("cmd_engage", 35.3)
    c.step(airborne(c, 35.2 + CMD_RETRY_S - 0.1), True)
    assert c.cmd_at == 35.2
    c.step(airborne(c, 35.2 + CMD_RETRY_S + 0.1), True)              # not engaged: pressed again
    assert c.cmd_at == pytest.approx(35.2 + CMD_RETRY_S + 0.1)
    c.step(airborne(c, 60.0, fma={"autopilot_engaged": 1}), True)
    assert c.cmd_at == pytest.approx(35.2 + CMD_RETRY_S + 0.1)


def test_flaps_retract_one_detent_at_the_next_detents_manoeuvre_speed_above_1000_ft():
    c = crew()
    fly_off(c)
    d = c.flap_lever
    v_mm = c.v_mm(d - 1, MASS)
    c.step(airborne(c, 50.0, radio_height=FLAP_RETRACT_HEIGHT_M - 1, cas=v_mm + 5), True)
    c.step(airborne(c, 50.1, radio_height=FLAP_RETRACT_HEIGHT_M + 1, cas=v_mm - 0.05), True)
    assert c.flap_lever == d
    c.step(airborne(c, 50.2, radio_height=FLAP_RETRACT_HEIGHT_M + 1, cas=v_mm + 0.05), True)
    assert c.flap_lever == d - 1
    # one at a time: the SFCC still shows the old lever (then in transit)
    c.step(airborne(c, 50.3, radio_height=None, cas=300.0,
                    flap_lever={"lever_position": d, "in_transit": 0}), True)
    c.step(airborne(c, 50.4, radio_height=None, cas=300.0,
                    flap_lever={"lever_position": d - 1, "in_transit": 1}), True)
    assert c.flap_lever == d - 1
    c.step(airborne(c, 50.5, radio_height=None, cas=300.0), True)   # settled; RA high (no data)
    assert c.flap_lever == d - 2


def test_no_retraction_in_the_descent_or_with_the_approach_modes():
    c = crew()
    fly_off(c)
    d = c.flap_lever
    c.step(airborne(c, 50.0, phase=4, radio_height=None, cas=300.0, target_cas=300.0), True)
    c.step(airborne(c, 50.1, phase=2, radio_height=None, cas=300.0, fma={"lateral_mode": 5}), True)
    assert c.flap_lever == d


# ---------------------------------------------------------------------------- descent, approach
def clean_in_descent(c: Crew):
    fly_off(c)
    c.flap_lever, c.gear_down = 0, False
    c.bcu.select(OFF)


def test_descent_sets_the_landing_autobrake_and_the_arrival_ils_by_position():
    c = crew()
    clean_in_descent(c)
    assert c.landing_autobrake == "3" and crew("a343").landing_autobrake == "LO"
    half = 0.5 * (WSSS_02C.threshold_lat_rad + WMKK_32L.threshold_lat_rad)
    halfl = 0.5 * (WSSS_02C.threshold_lon_rad + WMKK_32L.threshold_lon_rad)
    c.step(airborne(c, 100.0, phase=3, lat=half + 0.001, lon=halfl + 0.001, radio_height=None, cas=280.0,
                    target_cas=280.0), True)
    assert c.ils == "departure" and c.bcu.selector == OFF
    c.step(airborne(c, 101.0, phase=4, lat=half - 0.001, lon=halfl - 0.001, radio_height=None, cas=280.0,
                    target_cas=280.0), True)
    assert c.ils == "arrival" and c.bcu.selector == "3" and c.bcu.armed


def test_approach_flaps_when_the_target_speed_asks_and_the_speed_allows():
    c = crew()
    clean_in_descent(c)
    nxt = c.approach_flaps[0]
    v_mm0 = c.v_mm(0, MASS)
    vfe = c.vfe[nxt]
    kw = dict(phase=5, radio_height=None, gear={"weight_on_wheels": 0})
    c.step(airborne(c, 200.0, cas=vfe - 11 * KT, target_cas=v_mm0 + 5 * KT + 0.1, **kw), True)
    assert c.flap_lever == 0                                     # the target does not ask yet
    c.step(airborne(c, 200.1, cas=vfe - 9 * KT, target_cas=v_mm0 + 5 * KT - 0.1, **kw), True)
    assert c.flap_lever == 0                                     # too fast for the next detent
    c.step(airborne(c, 200.2, cas=vfe - 11 * KT, target_cas=v_mm0 + 5 * KT - 0.1, **kw), True)
    assert c.flap_lever == nxt


def test_the_landing_flap_waits_for_the_glideslope_capture():
    c = crew()
    clean_in_descent(c)
    c.flap_lever = c.approach_flaps[-1]
    kw = dict(phase=5, radio_height=1500 * FT, cas=140 * KT, target_cas=140 * KT)
    c.step(airborne(c, 300.0, fma={"lateral_mode": 5, "vertical_mode": 3}, **kw), True)
    assert c.flap_lever == c.approach_flaps[-1]
    c.step(airborne(c, 300.1, fma={"lateral_mode": 5, "vertical_mode": 7}, **kw), True)
    assert c.flap_lever == c.landing_flap


@pytest.mark.parametrize("how", ["glideslope_alive", "low", "gs_mode"])
def test_gear_down(how):
    c = crew()
    clean_in_descent(c)
    kw = dict(phase=5, radio_height=None, cas=180 * KT, target_cas=180 * KT)
    if how == "glideslope_alive":
        c.step(airborne(c, 300.0, glideslope=0.176, fma={"lateral_mode": 5}, **kw), True)
        assert not c.gear_down
        c.step(airborne(c, 300.1, glideslope=0.174, fma={"lateral_mode": 2}, **kw), True)
        assert not c.gear_down                                   # alive but not on the localizer
        c.step(airborne(c, 300.2, glideslope=0.174, fma={"lateral_mode": 5}, **kw), True)
    elif how == "low":
        c.step(airborne(c, 300.0, **dict(kw, radio_height=GEAR_DOWN_HEIGHT_M + 1)), True)
        assert not c.gear_down
        c.step(airborne(c, 300.1, **dict(kw, phase=4, radio_height=GEAR_DOWN_HEIGHT_M - 1)), True)
        assert not c.gear_down                                   # not in the approach phase
        c.step(airborne(c, 300.2, **dict(kw, radio_height=GEAR_DOWN_HEIGHT_M - 1)), True)
    else:
        vlo = PERF.limits.vlo_extend_cas
        c.step(airborne(c, 300.0, fma={"vertical_mode": 7}, **dict(kw, cas=vlo - 9 * KT)), True)
        assert not c.gear_down                                   # too fast
        c.step(airborne(c, 300.1, fma={"vertical_mode": 7}, **dict(kw, cas=vlo - 11 * KT)), True)
    assert c.gear_down


def test_app_in_the_approach_phase_with_the_arrival_ils_alive():
    c = crew()
    clean_in_descent(c)
    c.ils = "arrival"
    kw = dict(radio_height=None, cas=200 * KT, target_cas=200 * KT, runway_heading=math.radians(326.0))
    c.step(airborne(c, 300.0, phase=4, localizer=0.1, **kw), True)
    c.step(airborne(c, 300.1, phase=5, localizer=None, **kw), True)
    assert not c.app
    c.step(airborne(c, 300.2, phase=5, localizer=0.1, **kw), True)
    assert c.app and c.mcp.pressed("app_arm", 300.3)


# ---------------------------------------------------------------------------- roll-out
def on_the_runway(c: Crew, t, cas, gs, **kw):
    base = dict(t_s=t, cas=cas, ground_speed=gs, gear={"weight_on_wheels": 1}, fmc={"phase": 5},
                fmas=[(True, dict(FMA_TAKEOFF, lateral_mode=6, vertical_mode=0, autopilot_engaged=1))],
                fcc_valid=3)
    base.update(kw)
    return Cockpit(**base)


def test_roll_out_reverse_thresholds_autopilot_off_and_the_stop():
    c = crew()
    clean_in_descent(c)
    c.step(on_the_runway(c, 1000.0, REVERSE_FULL_CAS + 0.1, 70.0), True)
    assert c.landed and c.speedbrake == 1.0 and c.thrust_in_hand == -1.0
    c.step(on_the_runway(c, 1001.0, REVERSE_FULL_CAS - 0.1, 35.0), True)
    assert c.thrust_in_hand == pytest.approx(-0.1)
    c.step(on_the_runway(c, 1002.0, REVERSE_IDLE_CAS - 0.1, 15.0), True)
    assert c.thrust_in_hand == 0.0 and not c.ap_off
    c.step(on_the_runway(c, 1003.0, None, AP_OFF_GROUND_SPEED + 0.01), True)
    assert not c.ap_off
    c.step(on_the_runway(c, 1004.0, None, AP_OFF_GROUND_SPEED - 0.01), True)
    assert c.ap_off and c.mcp.pressed("ap_disconnect", 1004.1)
    c.step(on_the_runway(c, 1005.0, None, STOPPED_GROUND_SPEED + 0.01), True)
    assert not c.stopped and not c.bcu.parking_brake
    c.step(on_the_runway(c, 1006.0, None, STOPPED_GROUND_SPEED - 0.01), True)
    assert c.stopped and c.bcu.parking_brake and c.bcu.selector == OFF


# ---------------------------------------------------------------------------- take-over
def test_at_the_line_up_the_crew_waits_for_the_fccs_then_takes_over():
    c = crew()
    c.step(lined_up(c, TAKEOVER_WAIT_S - 0.02, fcc_valid=0), False)
    assert not c.flying and not c.toga
    c.step(lined_up(c, TAKEOVER_WAIT_S, fcc_valid=0), False)
    assert c.flying and c.takeover_at == TAKEOVER_WAIT_S


def test_the_crew_takes_over_at_once_when_the_fccs_are_lost_or_in_the_air():
    c = crew()
    c.step(lined_up(c, 1.0), True)
    c.step(lined_up(c, 1.02, fcc_valid=0), False)
    assert c.flying
    c = crew()
    c.step(airborne(c, 0.5, fcc_valid=0), False)
    assert c.flying
    c = crew()
    fly_off(c)
    c.step(airborne(c, 40.0), True)
    assert not c.flying
    c.step(airborne(c, 40.02, fcc_valid=0), False)
    assert c.flying and c.takeover_at == 40.02
    cmd = c.cmd_at
    c.step(airborne(c, 80.0), True)                              # flying by hand for good: no CMD
    assert c.flying and c.cmd_at == cmd


# ---------------------------------------------------------------------------- phases
def words(fmc_phase=None, fma=None, wow=0, aligning=False):
    f = [(True, {**FMA_TAKEOFF, **fma})] if fma is not None else []
    return Cockpit(0.0, fmc=None if fmc_phase is None else {"phase": fmc_phase}, fmas=f,
                   gear={"weight_on_wheels": wow}, irs_aligning=aligning)


def test_phases_come_from_the_fmc_and_the_fma():
    p = PhaseTracker()
    assert p.update(words()) is None                             # before the FMC's first word
    assert p.update(words(0, aligning=True)) == "align"
    assert p.update(words(0)) == "preflight"
    names = [p.update(words(n)) for n in (1, 2, 3, 4, 5)]
    assert names == ["takeoff", "climb", "cruise", "descent", "approach"]
    assert p.update(words(5, {"lateral_mode": 5, "vertical_mode": 7})) == "approach"
    assert p.update(words(5, {"lateral_mode": 5, "vertical_mode": 8})) == "flare"
    assert p.update(words(5, {"lateral_mode": 6, "vertical_mode": 8}, wow=1)) == "rollout"
    assert p.update(words(None, {"lateral_mode": 6})) == "rollout"   # no FMC word: the phase stays
    assert p.update(words(9)) == "rollout"                       # a phase the FMC does not define
    assert p.update(words(6, {"lateral_mode": 6})) == "stopped"


def test_a_hand_flown_landing_rolls_out_on_the_wheels():
    p = PhaseTracker()
    zero = {"lateral_mode": 0, "vertical_mode": 0, "autothrottle_mode": 0}
    assert p.update(words(5, zero)) == "approach"
    assert p.update(words(5, zero, wow=1)) == "rollout"
    p2 = PhaseTracker()
    assert p2.update(words(5, {"lateral_mode": 5, "vertical_mode": 8})) == "flare"
    assert p2.update(words(5, zero, wow=0)) == "flare"            # the FCCs quit in the flare
    assert p2.update(words(5, zero, wow=1)) == "rollout"


def test_the_cockpit_fma_is_the_first_valid_channels():
    a, b = dict(FMA_TAKEOFF, lateral_mode=2), dict(FMA_TAKEOFF, lateral_mode=3)
    assert Cockpit(0.0, fmas=[(False, a), (True, b)]).fma == b
    assert Cockpit(0.0, fmas=[(False, a)]).fma == a and Cockpit(0.0).fma is None
    assert dataclasses.replace(Cockpit(0.0), gear=None).weight_on_wheels is None


def test_bench_crew_reports_rates():
    from flight_model.bench import bench_crew

    rows = bench_crew(frames=50)
    assert [r["unit"] for r in rows] == ["scans/s", "scans/s"] and all(r["value"] > 0 for r in rows)
