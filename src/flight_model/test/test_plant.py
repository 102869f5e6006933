"""The plant assembly: the FCC voter, the crew's levers and the take-over, alerts from
the EICAS page with their levels and phases, the crew's engine drills, who flew when, the gate hold for IRS alignment, sensing on
schedule, bad loading refused, the summary as strict JSON."""
import dataclasses
import json
import math

import pytest

from avionics_bus.testbed import TestBed
from avionics_common.aircraft import load_aircraft
from avionics_ros.params import FlightParams
from flight_model.core import Plant, load_fuel, make_plant

# the demo's loading as the dispatcher plans it (fmc_node.planning): the plant loads what it is given
LOADING = {"zfw_kg": 219_100.0, "fuel_kg": 15_200.0, "cruise_altitude_ft": 24_000.0}


def planned_params(p: FlightParams) -> FlightParams:
    import dataclasses

    return dataclasses.replace(p, **{k: getattr(p, k) or v for k, v in LOADING.items()})

RAD = math.pi / 180


def fcc(pitch_deg, roll_deg, lever=0.5, valid=1):
    def script(t):
        return {"pitch_attitude_command": pitch_deg * RAD, "roll_attitude_command": roll_deg * RAD,
                "thrust_lever_1": lever, "thrust_lever_2": lever, "thrust_lever_3": lever, "thrust_lever_4": lever,
                "fcc_status": {"channel_valid": valid}}
    return script


def bed_with(*sources, params=None):
    plant = make_plant(planned_params(params or FlightParams()))
    bed = TestBed().with_plant(plant)
    for name, script in sources:
        bed.with_source(name, script)
    return bed, plant


def test_mid_value_of_three_channels_per_axis():
    bed, plant = bed_with(("fcc_l", fcc(5, 1)), ("fcc_c", fcc(7, -2)), ("fcc_r", fcc(20, 3)))
    bed.run(0.2)
    assert plant.flown_by == "fcc"
    assert plant.controls.pitch_attitude_cmd_rad == pytest.approx(7 * RAD, abs=0.05 * RAD)
    assert plant.controls.bank_cmd_rad == pytest.approx(1 * RAD, abs=0.05 * RAD)


def test_two_channels_average_and_an_invalid_channel_is_not_voted():
    bed, plant = bed_with(("fcc_l", fcc(4, 0)), ("fcc_c", fcc(6, 0)), ("fcc_r", fcc(30, 0, valid=0)))
    bed.run(0.2)
    assert plant.controls.pitch_attitude_cmd_rad == pytest.approx(5 * RAD, abs=0.05 * RAD)


def test_the_crew_has_the_levers_and_brakes_the_voter_pitch_roll_and_thrust():
    bed, plant = bed_with(("fcc_l", fcc(5, 1, lever=0.4)))
    bed.run(0.2)
    c = plant.controls
    assert c.thrust_lever == pytest.approx((0.4,) * 4, abs=1e-3)
    assert c.flap_lever == plant.crew.flap_lever and c.gear_down and c.brakes == 1.0   # the parking brake
    plant.crew.flap_lever = 2
    bed.run(0.1)
    assert plant.controls.flap_lever == 2


def test_without_a_valid_channel_the_crew_waits_at_the_line_up_then_takes_over():
    from flight_model.crew import TAKEOVER_WAIT_S

    bed, plant = bed_with(("fcc_l", fcc(4, 0, valid=0)))
    bed.run(TAKEOVER_WAIT_S - 0.1)
    assert plant.flown_by is None and plant.flown == [] and plant.alerts == []
    assert plant.state.ground_speed_m_s == 0.0 and plant.controls.brakes == 1.0
    bed.run(0.2)
    assert plant.flown_by == "crew" and plant.crew.flying
    assert plant.alerts == [], "a take-over is no EICAS message: flown_by and the crew's log tell it"
    assert any("take-over" in what for _, what in plant.crew.log)
    bed.run(20.0)
    assert plant.state.ground_speed_m_s > 5.0, "the crew takes off by hand (brakes off at 90 % thrust)"
    assert plant.summary()["flown_by"][0]["by"] == "crew"


def test_who_flew_when_is_a_list_of_intervals():
    def until(t_end):
        base = fcc(3, 0)
        return lambda t: base(t) if t < t_end else {**base(t), "fcc_status": {"channel_valid": 0}}
    bed, plant = bed_with(("fcc_l", until(2.0)), ("fcc_c", until(2.0)))
    bed.run(4.0)
    flown = plant.summary()["flown_by"]
    assert [x["by"] for x in flown] == ["fcc", "crew"]
    assert flown[0]["from_s"] < 0.2 and flown[0]["to_s"] == pytest.approx(flown[1]["from_s"], abs=0.1)
    assert flown[1]["from_s"] == pytest.approx(2.0, abs=0.25) and flown[1]["to_s"] == pytest.approx(4.0, abs=0.05)


def eicas(*shown, pages=1):
    """A scripted EICAS: ``shown`` is (message id, from_s, to_s) per message; the page
    shows those active at t, in the order given."""
    from eicas_node.alert_table import load_table

    table = load_table()
    by_id = {m.id: m for m in table.messages}

    def script(t):
        on = [by_id[i] for i, t0, t1 in shown if t0 <= t < t1]
        out = {"eicas_status": {"master_warning": int(any(m.level == "WARNING" for m in on)), "master_caution": 0,
                                "pages": pages}}
        for k in range(1, 12):
            m = on[k - 1] if k <= len(on) else None
            out[f"eicas_line_{k}"] = {"message": m.number if m else 0,
                                      "level": table.level_codes[m.level] if m else 0, "line": k}
        return out
    return script


def test_the_fma_of_the_first_channel_is_shown_and_the_alerts_are_the_eicas_page():
    """Each message that comes onto the page is an alert with its level, phase and time,
    and its end when it leaves; the status line shows the page now; memos are no alerts."""
    fma = {"lateral_mode": 2, "vertical_mode": 3, "autothrottle_mode": 2, "autopilot_engaged": 1,
           "autoland_status": 0, "autopilot_disconnect_warning": 0}
    base = fcc(3, 0)
    bed, plant = bed_with(("fcc_l", lambda t: {**base(t), "fma": fma}),
                          ("eicas", eicas(("FCC_C_ISOLATED", 1.5, 1e9), ("AUTOPILOT_DISC", 2.0, 3.0),
                                          ("PARK_BRAKE_SET", 0.0, 1e9))))
    bed.run(1.0)
    assert plant.status()["fma"]["lateral_mode"] == 2 and plant.alerts == []
    bed.run(1.5)
    assert [(a["text"], a["level"], a["at"], a["end_s"]) for a in plant.alerts] == [
        ("FCC C ISOLATED", "ADVISORY", "0:00:01", None), (">AUTOPILOT DISC", "WARNING", "0:00:02", None)]
    assert plant.alerts[0]["time_s"] == pytest.approx(1.5, abs=0.15)
    assert plant.status()["alerts"] == ["FCC C ISOLATED 0:00:01", ">AUTOPILOT DISC 0:00:02"]
    bed.run(1.0)
    assert plant.alerts[1]["end_s"] == pytest.approx(3.0, abs=0.15) and plant.alerts[0]["end_s"] is None
    assert plant.status()["alerts"] == ["FCC C ISOLATED 0:00:01"]
    assert plant.summary()["alerts"] == plant.alerts and plant.normal_alerts == []


def test_a_message_on_another_page_has_not_cleared():
    bed, plant = bed_with(("fcc_l", fcc(3, 0)), ("eicas", eicas(("IRS_L", 0.5, 1.0), pages=2)))
    bed.run(2.0)
    assert [(a["text"], a["end_s"]) for a in plant.alerts] == [("IRS L", None)]


def test_no_eicas_words_no_alerts():
    bed, plant = bed_with(("fcc_l", fcc(3, 0)))
    bed.run(1.0)
    assert plant.alerts == [] and plant.status()["alerts"] == []


@pytest.mark.parametrize("pressed_before_s,normal", [(1.9, True), (2.1, False)])
def test_a_disconnect_warning_after_the_crews_own_disconnect_is_normal(pressed_before_s, normal):
    bed, plant = bed_with(("fcc_l", fcc(3, 0)), ("eicas", eicas(("AUTOPILOT_DISC", 3.0, 1e9))))
    bed.run(3.0 - pressed_before_s)
    plant.mcp.press("ap_disconnect", bed.time_s)
    bed.run(pressed_before_s + 0.05)
    alerts = plant.normal_alerts if normal else plant.alerts
    assert [a["text"] for a in alerts] == [">AUTOPILOT DISC"] and alerts[0].get("normal", False) == normal
    assert (plant.alerts if normal else plant.normal_alerts) == []


@pytest.mark.parametrize("msg_id,hold_s", [("FIRE_ENG_3", 10.0), ("ENG_3_OIL_PRESS", 20.0), ("ENG_3_EGT", 20.0)])
def test_the_crew_cuts_off_an_engine_its_message_has_shown_for_the_drill_time(msg_id, hold_s):
    from flight_model.crew import ENGINE_DRILL_S

    assert ENGINE_DRILL_S[msg_id.replace("3", "{n}")] == hold_s
    bed, plant = bed_with(("fcc_l", fcc(3, 0)), ("eicas", eicas((msg_id, 1.0, 1e9))))
    if msg_id.startswith("FIRE"):
        plant.engines.fail(2, "fire")
    bed.run(1.0 + hold_s - 0.1)
    assert plant.crew.fuel_cutoff == set() and plant.engine_out.state[2] in ("running", "fire")
    bed.run(0.4)
    assert plant.crew.fuel_cutoff == {3}
    assert plant.engine_out.state[2] == "off" and not plant.engine_out.fire[2], "shut down, the bottle fired"
    assert [plant.engine_out.state[i] for i in (0, 1, 3)] == ["running"] * 3
    assert any("CUTOFF" in what for _, what in plant.crew.log)


def test_a_message_that_clears_restarts_the_drill_time():
    bed, plant = bed_with(("fcc_l", fcc(3, 0)), ("eicas", eicas(("ENG_2_EGT", 1.0, 15.0), ("ENG_2_EGT", 15.5, 1e9))))
    bed.run(30.0)
    assert plant.crew.fuel_cutoff == set()
    bed.run(6.0)
    assert plant.crew.fuel_cutoff == {2}


def irs(nav_from_s):
    return lambda t: {"irs_discrete": {"nav_mode": int(t >= nav_from_s), "align_mode": int(t < nav_from_s)}}


def fmc(phase):
    return lambda t: {"fmc_status": {"phase": phase, "lnav_valid": 1, "vnav_valid": 1}}


def test_gate_hold_keeps_the_aircraft_still_until_every_irs_is_in_nav():
    bed, plant = bed_with(("irs_l", irs(60)), ("irs_c", irs(90)), ("irs_r", irs(75)), ("fmc_l", fmc(0)),
                          params=FlightParams(irs_start="align"))
    start = plant.state
    bed.run(89)
    assert plant.holding and plant.status()["phase"] == "align"   # the FMC in preflight, an IRS aligning
    s = plant.state
    assert (s.lat_rad, s.lon_rad, s.h_m, s.ground_speed_m_s) == (start.lat_rad, start.lon_rad, start.h_m, 0.0)
    assert s.t_s == pytest.approx(89.0, abs=0.03)
    bed.run(30)
    assert not plant.holding and plant.state.ground_speed_m_s > 5  # the take-off roll began (by hand)
    phases = plant.summary()["phases"]
    assert [p["phase"] for p in phases] == ["align", "preflight"]
    assert phases[0]["time_s"] == pytest.approx(90.0, abs=0.1)


def test_a_silent_irs_does_not_hold_the_flight():
    bed, plant = bed_with(("irs_l", irs(30)), params=FlightParams(irs_start="align"))
    bed.run(31)
    assert not plant.holding


def test_the_imu_sees_earth_rate_and_gravity_while_held():
    bed, plant = bed_with(("irs_l", irs(600)), params=FlightParams(irs_start="align"))
    bed.keep_history().run(10)
    samples = [m.payload for m in bed.history["imu_l"][-250:]]  # the last 5 s, as the IRU receives them
    mean = [sum(p[i] for p in samples) / (0.02 * len(samples)) for i in range(6)]
    assert math.hypot(*mean[:3]) == pytest.approx(9.78, abs=0.01)  # specific force magnitude at 1.3 N
    assert math.hypot(*mean[3:]) == pytest.approx(7.292115e-5, rel=0.02)  # Earth rate (gyro noise averaged)


def test_sensors_are_computed_only_when_their_box_transmits():
    plant = make_plant(planned_params(FlightParams()))
    out = plant.sense(0, {"ra_1", "imu_l"})
    assert set(out.units) == {"ra_1"} and set(out.channels) == {"imu_l", "imu_c", "imu_r"}


def test_loading_beyond_the_limits_is_refused():
    perf = load_aircraft("b744")
    with pytest.raises(ValueError, match="above the b744 MZFW"):
        Plant(FlightParams(zfw_kg=perf.masses.mzfw + 1, fuel_kg=10000, cruise_altitude_ft=24000))
    with pytest.raises(ValueError, match="above the b744 MTOW"):
        Plant(FlightParams(zfw_kg=perf.masses.mzfw, fuel_kg=perf.masses.mtow - perf.masses.mzfw + 100,
                           cruise_altitude_ft=24000))
    with pytest.raises(ValueError, match="plan them"):
        Plant(FlightParams())
    with pytest.raises(ValueError, match="exceeds the b744 tank capacity"):
        load_fuel(perf, 1e9)


def test_fuel_is_loaded_into_the_wing_tanks_first():
    perf = load_aircraft("b744")
    tanks = load_fuel(perf, 20_000)
    names = [t.name for t in perf.tanks]
    centre = names.index(next(n for n in names if "center" in n.lower() or "centre" in n.lower()))
    assert tanks[centre] == 0.0 and sum(tanks) == pytest.approx(20_000)


def test_the_scanning_dme_sends_each_channel_with_its_sdi():
    from avionics_bus.a429 import label_of, sdi_of

    bed, _ = bed_with()
    bed.run(60)
    words = bed.words("dme_1")
    assert {(label_of(w), sdi_of(w)) for w in words} == {(lab, ch) for lab in (0o202, 0o035) for ch in range(4)}


def test_the_summary_is_strict_json_and_an_off_runway_touchdown_is_null():
    from flight_model.dynamics import TouchdownRecord

    bed, plant = bed_with()
    bed.run(0.5)
    s = plant.state
    td = TouchdownRecord(s.t_s, s.lat_rad, s.lon_rad, math.nan, math.nan, 1.0, 70.0, 72.0, 0.05, 0.0,
                         s.mass_kg, False, None)
    plant.state = dataclasses.replace(s, touchdown=td)
    summary = plant.summary()

    def refuse(name):
        raise ValueError(f"{name} in the summary")

    back = json.loads(json.dumps(summary), parse_constant=refuse)
    assert back["touchdown"]["distance_past_threshold_m"] is None and back["touchdown"]["runway"] is None
    assert back["touchdown"]["lateral_offset_m"] is None and back["touchdown"]["sink_rate_ft_s"] == pytest.approx(3.28, abs=0.01)
    assert back["completed"] is False


def test_phases_and_the_end_of_the_flight_come_from_the_fmc():
    phase = {"now": 0}
    bed, plant = bed_with(("fmc_l", lambda t: {"fmc_status": {"phase": phase["now"]}}), ("fcc_l", fcc(0, 0)))
    bed.run(1.0)
    assert plant.phase == "preflight" and plant.summary()["phases"][0]["phase"] == "preflight"
    phase["now"] = 1
    bed.run(1.0)
    assert [p["phase"] for p in plant.summary()["phases"]] == ["preflight", "takeoff"]
    assert plant.crew.pilot.phase == "takeoff"        # the crew's own state is not what is reported
    plant.crew.pilot.phase = "cruise"
    bed.run(0.2)
    assert plant.status()["phase"] == "takeoff"


def test_the_engine_failure_kinds_and_their_parameters_are_checked():
    from avionics_bus.failures import FaultSpecError, check_faults, parse_fault
    from flight_model.core import HOSTED_FAILURE_KINDS, HOSTED_FAILURE_PARAMS

    kinds, params = {"eec_2": HOSTED_FAILURE_KINDS["eec"]}, {"eec_2": HOSTED_FAILURE_PARAMS["eec"]}
    for spec in ("eec_2:oil_leak@10s", "eec_2:oil_leak@10s:rate_qt_per_min=0.01", "eec_2:egt_overtemp@1m:delta_c=1000",
                 "eec_2:n1_sensor@5m:for=2m"):
        check_faults([parse_fault(spec)], kinds, params)
    for spec, why in (("eec_2:oil_leak@10s:rate=3", "takes no parameter 'rate'"),
                      ("eec_2:oil_leak@10s:rate_qt_per_min=0", "outside 0.01..100"),
                      ("eec_2:egt_overtemp@10s:delta_c=1001", "outside 1..1000"),
                      ("eec_2:n1_sensor@10s:value=1", "takes no parameter 'value'"),
                      ("eec_2:oil_spill@10s", "no failure kind 'oil_spill'")):
        with pytest.raises(FaultSpecError, match=why):
            check_faults([parse_fault(spec)], kinds, params)


def test_the_eecs_send_oil_quantity_and_a_failed_n1_with_failure_warning():
    from avionics_bus.a429 import Status

    bed, plant = bed_with(("fcc_l", fcc(3, 0)))
    bed.run(1.0)
    q0 = bed.read("eec_2", "oil_quantity").value
    assert q0 == pytest.approx(18.0 * 0.946352946e-3, rel=0.03)
    bed.fail("eec_2:oil_leak", rate_qt_per_min=60.0)
    bed.fail("eec_3:n1_sensor")
    bed.run(5.0)
    assert bed.read("eec_2", "oil_quantity").value == pytest.approx(q0 - 5.0 * 0.946352946e-3, abs=0.3e-3)
    assert bed.read("eec_3", "n1_actual").status is Status.FAILURE_WARNING
    assert bed.read("eec_2", "n1_actual").status is Status.NORMAL
