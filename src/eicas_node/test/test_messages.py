"""Every message of the table driven on and off through its signals: level, master
light, aural, the confirmation delay (not one step before, then at), and clearing or
latching as the table says."""
import re

import pytest
from eicas_testing import DT, Driver, base, table


def _sub(d: dict, values: dict) -> dict:
    return {k.format(**values): v for k, v in d.items()}


# id pattern -> (base, on, off); {n} / {u} come from the id. Values just outside the
# thresholds on one side and just inside on the other where the condition has one.
DRIVERS = [
    (r"FIRE_ENG_(?P<n>\d)", "cruise", {"eng{n}_fire": True}, {"eng{n}_fire": False}),
    (r"AUTOPILOT_DISC", "cruise", {"ap_disconnect_warning": True}, {"ap_disconnect_warning": False}),
    (r"CONFIG_FLAPS", "takeoff_config", {"eng2_n1_pct": 75.1, "flaps_takeoff": False},
     {"flaps_takeoff": True}),
    (r"CONFIG_GEAR_FLAPS", "cruise", {"flaps_landing": True}, {"gear_down_locked": True}),
    (r"CONFIG_GEAR_LEVER", "cruise", {"radio_height_ft": 799.0, "eng1_lever_pct": 0.9},
     {"radio_height_ft": 801.0}),
    (r"OVERSPEED", "cruise", {"cas_kt": 330.1}, {"cas_kt": 329.9}),
    (r"PULL_UP", "cruise", {"gpws_pull_up": True}, {"gpws_pull_up": False}),
    (r"WINDSHEAR", "cruise", {"gpws_windshear": True}, {"gpws_windshear": False}),
    (r"ENG_(?P<n>\d)_FAIL", "cruise", {"eng{n}_n2_pct": 49.9}, {"eng{n}_n2_pct": 50.1}),
    (r"ENG_(?P<n>\d)_SHUTDOWN", "cruise", {"eng{n}_running": False, "eng{n}_fuel_cutoff": True, "eng_run_count": 3},
     {"eng{n}_running": True, "eng{n}_fuel_cutoff": False, "eng_run_count": 4}),
    (r"ENG_(?P<n>\d)_OIL_PRESS", "cruise", {"eng{n}_oil_press_colour": 2}, {"eng{n}_oil_press_colour": 1}),
    (r"ENG_(?P<n>\d)_OIL_TEMP", "cruise", {"eng{n}_oil_temp_colour": 1}, {"eng{n}_oil_temp_colour": 0}),
    (r"ENG_(?P<n>\d)_EGT", "cruise", {"eng{n}_egt_colour": 2}, {"eng{n}_egt_colour": 1}),
    (r"ENG_(?P<n>\d)_REVERSER", "cruise", {"eng{n}_reverser_deployed": True}, {"eng{n}_reverser_deployed": False}),
    (r"ENG_(?P<n>\d)_EEC_MODE", "cruise", {"eng{n}_eec_fault": True}, {"eng{n}_eec_fault": False}),
    (r"ENG_(?P<n>\d)_OIL_QTY", "cruise", {"eng{n}_oil_qty_colour": 1}, {"eng{n}_oil_qty_colour": 0}),
    (r"ENG_(?P<n>\d)_N1_IND", "cruise", {"eng{n}_n1_fail": True}, {"eng{n}_n1_fail": False}),
    (r"AUTOTHROT_DISC", "cruise", {"autothrottle_disconnected": True}, {"autothrottle_disconnected": False}),
    (r"AUTOPILOT", "cruise", {"ap_vertical_mode": 0}, {"ap_vertical_mode": 3}),
    (r"NO_AUTOLAND", "cruise", {"autoland_status": 1}, {"autoland_status": 3}),
    (r"NO_LAND_3", "cruise", {"autoland_status": 2}, {"autoland_status": 3}),
    (r"FCC_(?P<u>[LCR])_ISOLATED", "cruise", {"fcc_{u}_isolated": True}, {"fcc_{u}_isolated": False}),
    (r"FCC_(?P<u>[LCR])_FAIL", "cruise", {"fcc_{u}_fault": True}, {"fcc_{u}_fault": False}),
    (r"IRS_(?P<u>[LCR])", "cruise", {"irs_{u}_fault": True}, {"irs_{u}_fault": False}),
    (r"IRS_(?P<u>[LCR])_ALIGN_FAULT", "cruise", {"irs_{u}_align_fault": True}, {"irs_{u}_align_fault": False}),
    (r"IRS_(?P<u>[LCR])_ATT_MODE", "cruise", {"irs_{u}_att_mode": True}, {"irs_{u}_att_mode": False}),
    (r"IRS_MOTION", "cruise", {"irs_c_motion": True}, {"irs_c_motion": False}),
    (r"ADC_(?P<n>\d)", "cruise", {"adc{n}_fault": True}, {"adc{n}_fault": False}),
    (r"HEAT_P_S_CAPT", "cruise", {"adc1_probe_heat_fault": True}, {"adc1_probe_heat_fault": False}),
    (r"HEAT_P_S_F_O", "cruise", {"adc2_probe_heat_fault": True}, {"adc2_probe_heat_fault": False}),
    (r"HEAT_P_S_AUX", "cruise", {"adc3_probe_heat_fault": True}, {"adc3_probe_heat_fault": False}),
    (r"ALT_DISAGREE", "cruise", {"adc2_altitude_ft": 35200.1}, {"adc2_altitude_ft": 35199.9}),
    (r"IAS_DISAGREE", "cruise", {"adc1_cas_kt": 274.9}, {"adc1_cas_kt": 275.1}),
    (r"FMC_LEFT", "cruise", {"fmc_l_fault": True}, {"fmc_l_fault": False}),
    (r"FMC_RIGHT", "cruise", {"fmc_r_fault": True}, {"fmc_r_fault": False}),
    (r"FMC_MASTER_LOST", "cruise", {"fmc_master_count": 0}, {"fmc_master_count": 1}),
    (r"FUEL_QTY_LOW", "cruise", {"fuel_main3_kg": 900.0}, {"fuel_main3_kg": 900.1}),
    (r"FUEL_IMBAL_1_4", "cruise", {"fuel_main4_kg": 18639.9}, {"fuel_main4_kg": 19550.1}),
    (r"FUEL_IMBAL_2_3", "cruise", {"fuel_main3_kg": 22720.1}, {"fuel_main3_kg": 20449.9}),
    (r"FUEL_PRESS_ENG_(?P<n>\d)", "cruise", {"fuel_press_eng{n}_low": True}, {"fuel_press_eng{n}_low": False}),
    (r"X_FEED_CONFIG", "cruise", {"xfeed_config_fault": True}, {"xfeed_config_fault": False}),
    (r"FUEL_LEAK", "cruise", {"fuel_on_board_kg": 96499.9}, {"fuel_on_board_kg": 96500.1}),
    (r"FMC_FUEL_DISAGREE", "cruise", {"fmc_fuel_kg": 104080.1}, {"fmc_fuel_kg": 104079.9}),
    (r"FUEL_JETT_SYS", "cruise", {"fcmc_jett_sys": True}, {"fcmc_jett_sys": False}),
    (r"FUEL_PUMP_VALVE", "cruise", {"fcmc_pump_disagree": True}, {"fcmc_pump_disagree": False}),
    (r"FCMC_(?P<n>\d)_FAULT", "cruise", {"fcmc{n}_fault": True}, {"fcmc{n}_fault": False}),
    (r"GND_PROX_SYS", "cruise", {"gpws_fault": True}, {"gpws_fault": False}),
    (r"TRANSPONDER_(?P<u>[LR])", "cruise", {"xpdr_{u}_fault": True}, {"xpdr_{u}_fault": False}),
    (r"PARK_BRAKE_SET", "cruise", {"park_brake_set": True}, {"park_brake_set": False}),
    (r"SPEEDBRAKE_ARMED", "cruise", {"speedbrake_armed": True}, {"speedbrake_armed": False}),
    (r"STATUS_IRS_(?P<u>[LCR])", "cruise", {"irs_{u}_fault": True}, {"irs_{u}_fault": False}),
    (r"STATUS_ADC_(?P<n>\d)", "cruise", {"adc{n}_fault": True}, {"adc{n}_fault": False}),
    (r"STATUS_FCC_(?P<u>[LCR])", "cruise", {"fcc_{u}_isolated": True}, {"fcc_{u}_isolated": False}),
    (r"STATUS_FMC_(?P<u>[LR])", "cruise", {"fmc_{u}_fault": True}, {"fmc_{u}_fault": False}),
    (r"STATUS_EEC_(?P<n>\d)", "cruise", {"eng{n}_eec_fault": True}, {"eng{n}_eec_fault": False}),
    (r"STATUS_GPWS", "cruise", {"gpws_fault": True}, {"gpws_fault": False}),
    (r"STATUS_FCMC_(?P<n>\d)", "cruise", {"fcmc{n}_fault": True}, {"fcmc{n}_fault": False}),
    (r"STATUS_XPDR_(?P<u>[LR])", "cruise", {"xpdr_{u}_fault": True}, {"xpdr_{u}_fault": False}),
]




def driver_for(msg_id: str):
    for pattern, b, on, off in DRIVERS:
        m = re.fullmatch(pattern, msg_id)
        if m:
            values = {k: (v.lower() if k == "u" else v) for k, v in m.groupdict().items()}
            return b, _sub(on, values), _sub(off, values)
    return None


MESSAGES = table().messages


def test_every_message_has_a_driver():
    missing = [m.id for m in MESSAGES if driver_for(m.id) is None]
    assert not missing


def test_the_bases_raise_nothing():
    for name in ("cruise", "takeoff_config"):
        d = Driver(base(name)).run(10.0)
        assert not d.al.active, (name, list(d.al.active))


@pytest.mark.parametrize("msg", MESSAGES, ids=[m.id for m in MESSAGES])
def test_message_on_off(msg):
    b, on, off = driver_for(msg.id)
    d = Driver(base(b))
    assert not d.active(msg.id)
    steps = round(msg.delay_s / DT)
    d.sig.update(on)
    for _ in range(steps):        # the condition holds, but not yet for delay_s
        d.step()
        assert not d.active(msg.id), f"{msg.id} raised before its {msg.delay_s} s delay"
    d.step()                      # the step at t_on + delay_s
    assert d.active(msg.id), f"{msg.id} not raised at its delay"
    a = d.al.active[msg.id]
    assert a.msg.level == msg.level
    if msg.level in ("WARNING", "CAUTION", "ADVISORY", "MEMO"):
        assert d.shown(msg.id) is msg.listed
    else:
        assert msg.id in [x.msg.id for x in d.al.status_messages()]
        assert any(r.id == msg.id and r.unit == msg.unit and r.t_off is None for r in d.al.maintenance)
    lit = d.al.master_warning_by if msg.level == "WARNING" else d.al.master_caution_by
    assert (msg.id in lit) is msg.master
    if msg.master:
        assert (d.al.master_warning if msg.level == "WARNING" else d.al.master_caution)
    assert d.al.aural == (None if msg.aural == "none" else msg.aural)
    # off
    d.sig.update(off)
    d.step()
    if msg.latching:
        assert d.active(msg.id), f"{msg.id} should latch"
        d.run(5.0)
        assert d.active(msg.id)
        d.al.press("rcl")
        if msg.level == "STATUS":
            assert d.active(msg.id), "the crew cannot clear a STATUS entry"
            d.al.maintenance_reset()
        assert not d.active(msg.id)
    else:
        assert not d.active(msg.id), f"{msg.id} did not clear at the first step its condition was false"
    assert not (d.al.master_warning_by | d.al.master_caution_by) & {msg.id}


def test_hysteresis_fuel_imbalance_stays_between_the_set_and_clear_levels():
    d = Driver(base("cruise"))
    d.run(30.1, fuel_main1_kg=21360.1)
    assert d.active("FUEL_IMBAL_1_4")
    d.run(5.0, fuel_main1_kg=20450.1)      # 450.1 kg apart: above the clear level
    assert d.active("FUEL_IMBAL_1_4")
    d.step(fuel_main1_kg=20449.9)
    assert not d.active("FUEL_IMBAL_1_4")
    d.run(29.9, fuel_main1_kg=21360.0)     # exactly at the set level: not above it
    assert not d.active("FUEL_IMBAL_1_4")


def test_invalid_data_never_raise_and_clear_a_hysteresis_message():
    d = Driver(base("cruise"))
    d.run(31.0, fuel_main1_kg=21400.0)
    assert d.active("FUEL_IMBAL_1_4")
    d.step(fuel_main1_kg=None)             # the FCMC's tank word goes invalid
    assert not d.active("FUEL_IMBAL_1_4")
    d2 = Driver(base("cruise"))
    d2.run(10.0, adc1_altitude_ft=None, eng1_n2_pct=None, cas_kt=None)
    assert not d2.al.active                # no ALT DISAGREE, ENG FAIL or OVERSPEED from invalid data


def test_reverse_thrust_on_the_landing_roll_is_not_a_take_off_configuration():
    """N1 above the take-off range with the flaps at 30 and below V1: reverse thrust after
    a landing raises no CONFIG FLAPS and opens no take-off inhibit; forward thrust does."""
    s = base("takeoff_config")
    s.update(flaps_takeoff=False, flap_lever=6, flaps_landing=True, cas_kt=120.0)
    rev = {f"eng{n}_reverser_deployed": True for n in (1, 2, 3, 4)}
    d = Driver(s).run(1.0, eng2_n1_pct=80.0, eng3_n1_pct=80.0, **rev)
    opened = {name for name, w in d.al.windows.items() if w.is_open}
    assert not d.active("CONFIG_FLAPS") and not opened & {"takeoff_caution", "takeoff_warning"}
    d.run(0.5, eng2_reverser_deployed=False)        # engine 2 stowed at take-off thrust
    assert d.active("CONFIG_FLAPS") and d.al.windows["takeoff_caution"].is_open
