"""The EICAS core on the test bed: bus words in (scripted sources), bus words out (decoded
as a display unit does), on the proposed wiring and on today's; failures; the nominal
flight raises no WARNING or CAUTION."""
import math
import types

import pytest
from eicas_testing import DEG, FT, KT, World, bed_with, proposed_wiring, table

from avionics_bus.a429 import Status
from avionics_bus.failures import Failure
from avionics_bus.runner import Out
from eicas_node.bench import bench_steps
from eicas_node.core import FAILURE_KINDS, LABELS, EicasCore, make_core
from eicas_node.display import ANSI, EicasDisplay
from eicas_node.scenario import nominal_flight

ALL = frozenset({"eec_1", "eec_2", "eec_3", "eec_4", "irs_l", "irs_c", "irs_r", "adc_1", "adc_2", "adc_3",
                 "fcc_l", "fcc_c", "fcc_r", "fmc_l", "fmc_r"})


def core(monitored=ALL):
    return EicasCore(table=table(), monitored=monitored)


def setup(world=None, c=None, wiring=None):
    world = world or World()
    c = c or core()
    w = wiring or proposed_wiring()
    bed = bed_with(c, w, world)
    return bed, c, world, EicasDisplay(table(), w.labels)


def shown(bed, display):
    display.feed(bed.words("eicas"))
    return display.message_lines()


def test_cruise_on_the_bus_raises_nothing_and_shows_the_engines():
    bed, c, world, disp = setup()
    bed.run(7.0)
    assert not c.alerting.active, list(c.alerting.active)
    assert shown(bed, disp) == []
    value, status, pad = disp.words["eicas_egt_3"]
    assert value == pytest.approx(750.0, abs=0.5) and pad == {"colour": 0, "red_box": 0}
    assert disp.words["eicas_n1_2"][0] == pytest.approx(90.0, abs=0.02)
    assert disp.words["eicas_oil_press_4"][0] == pytest.approx(60.0, abs=0.2)
    assert disp.words["eicas_ff_1"][0] == pytest.approx(3000.0, abs=2.0)
    st = bed.value("eicas", "eicas_status")
    assert st["master_warning"] == 0 and st["aural"] == 0 and st["pages"] == 1


def test_engine_fire_from_the_eec_word_reaches_the_crew():
    bed, c, world, disp = setup()
    bed.run(7.0)
    world.eec[1] = dict(world.eec[1], fire=1)
    bed.run(0.5)
    assert shown(bed, disp) == [("FIRE ENG 2", "WARNING")]
    line1 = bed.value("eicas", "eicas_line_1")
    assert line1 == {"message": table().by_id["FIRE_ENG_2"].number, "level": 1, "line": 1}
    st = bed.value("eicas", "eicas_status")
    assert st["master_warning"] == 1 and st["aural"] == table().aurals["bell"].code
    assert bed.value("eicas", "eicas_warnings")["engine_fire"] == 0b0010
    screen = disp.upper()
    assert f"{ANSI['red']} FIRE ENG 2" in screen and "MASTER WARNING" in screen and "aural: bell" in screen
    ev = [e for e in c.alerting.events if e.id == "FIRE_ENG_2"]
    assert [e.what for e in ev] == ["raised", "shown"] and 7.0 <= ev[0].t <= 7.5
    c.press("master_warning")
    bed.run(0.2)
    st = bed.value("eicas", "eicas_status")
    assert st["master_warning"] == 0 and st["aural"] == 0


def test_oil_quantity_from_the_eec_word_low_level_raises_its_advisory_after_5_s():
    from eicas_testing import QT

    bed, c, world, disp = setup()
    bed.run(7.0)
    world.oil_q[2] = 4.0 * QT                  # on the low line: still inside
    bed.run(10.0)
    assert shown(bed, disp) == []
    value, _, pad = disp.words["eicas_oil_qty_3"]
    assert value == pytest.approx(4.0) and pad["colour"] == 0
    world.oil_q[2] = 3.75 * QT                 # one count (0.25 qt) below it
    bed.run(4.9)
    assert not c.alerting.active
    bed.run(0.6)
    assert shown(bed, disp) == [("ENG 3 OIL QTY", "ADVISORY")]
    assert disp.words["eicas_oil_qty_3"][2]["colour"] == 1
    assert bed.value("eicas", "eicas_status")["master_caution"] == 0


def test_a_failed_n1_word_raises_the_n1_indication_advisory_and_blanks_the_n1():
    bed, c, world, disp = setup()
    bed.run(7.0)
    world.n1_failed.add(0)
    bed.run(1.9)
    assert not c.alerting.active
    bed.run(0.6)
    assert shown(bed, disp) == [(">ENG 1 N1 IND", "ADVISORY")]
    assert c.signals["eng1_n1_fail"] is True and c.signals["eng2_n1_fail"] is False
    assert disp.words["eicas_n1_1"][0] is None and disp.words["eicas_n1_2"][0] == pytest.approx(90.0, abs=0.02)
    world.n1_failed.clear()
    bed.run(0.5)
    assert shown(bed, disp) == []


def test_a_lost_eec_is_its_eec_message_not_an_n1_failure():
    bed, c, world, disp = setup()
    bed.run(7.0)
    world.silent.add("eec_4")
    bed.run(3.0)
    assert c.signals["eng4_n1_fail"] is None
    assert ("ENG_4_N1_IND" not in c.alerting.active) and "ENG_4_EEC_MODE" in c.alerting.active


def test_a_silent_irs_is_reported_after_its_delay_and_kept_for_maintenance():
    bed, c, world, disp = setup()
    bed.run(7.0)
    world.silent.add("irs_c")
    t_fail = bed.time_s
    bed.run(2.0)
    assert not c.alerting.active.get("IRS_C"), "2 s delay after the word goes stale (0.4 s)"
    bed.run(1.0)
    assert ("IRS C", "ADVISORY") in shown(bed, disp)
    rec = [r for r in c.alerting.maintenance if r.unit == "irs_c"][0]
    assert t_fail + 2.0 < rec.t_on < t_fail + 3.0 and rec.ata == 34
    world.silent.discard("irs_c")
    bed.run(1.0)
    assert "IRS_C" not in c.alerting.active and "STATUS_IRS_C" in c.alerting.active   # status latches
    for _ in range(10):
        bed.run(0.1)
        disp.feed(bed.words("eicas"))
    assert "IRS C" in disp.lower(colour=False) and "ATA 34" in disp.lower(colour=False)


def test_lru_faults_from_their_status_words():
    bed, c, world, disp = setup()
    bed.run(7.0)
    world.adc[2]["discrete"] = {"computer_fail": 1}
    world.fcc["l"]["status"] = {"channel_valid": 1, "isolated_r": 1}
    world.fcc["c"]["status"] = {"channel_valid": 1, "isolated_r": 1}
    world.irs["r"] = {"nav_mode": 1, "iru_fault": 1}
    bed.run(2.5)
    active = set(c.alerting.active)
    assert {"ADC_2", "FCC_R_ISOLATED", "IRS_R", "STATUS_ADC_2", "STATUS_FCC_R", "STATUS_IRS_R"} <= active
    caut = bed.value("eicas", "eicas_cautions")
    assert caut["adc_fault"] == 0b010 and caut["fcc_fault"] == 0b100 and caut["irs_fault"] == 0b100


def test_fmc_failure_warning_and_the_master_lost():
    bed, c, world, disp = setup()
    bed.run(7.0)
    world.fmc["l"] = Out(None, Status.FAILURE_WARNING)
    bed.run(3.0)
    assert {"FMC_LEFT", "FMC_MASTER_LOST", "STATUS_FMC_L"} <= set(c.alerting.active)


def test_engine_exceedance_on_the_bus_red_box_until_canc():
    bed, c, world, disp = setup()
    bed.run(7.0)
    world.egt_k[0] = 961 + 273.15
    bed.run(0.3)
    disp.feed(bed.words("eicas"))
    assert disp.words["eicas_egt_1"][2] == {"colour": 2, "red_box": 1}
    assert ("ENG 1 EGT", "CAUTION") in disp.message_lines()
    assert bed.value("eicas", "eicas_status")["red_box"] == 0b0001
    world.egt_k[0] = 750 + 273.15
    bed.run(0.3)
    disp.feed(bed.words("eicas"))
    assert disp.words["eicas_egt_1"][2] == {"colour": 0, "red_box": 1}, "the box stays"
    c.press("canc")
    bed.run(0.2)
    disp.feed(bed.words("eicas"))
    assert disp.words["eicas_egt_1"][2] == {"colour": 0, "red_box": 0}
    assert "[" not in disp.upper(colour=False).splitlines()[2]


def test_takeoff_window_from_the_bus_cas_and_radio_height():
    world = World()
    world.gear.update(nose_down_locked=1, left_down_locked=1, right_down_locked=1, weight_on_wheels=1,
                      lever_down=1)
    world.flaps = {"lever_position": 3, "in_transit": 0, "landing_configuration": 0}
    world.ra = 0.0
    world.pitch = 0.5 * DEG
    for n in (1, 2, 3):
        world.adc[n]["cas"] = 79.9 * KT
    bed, c, world, disp = setup(world)
    bed.run(7.0)
    assert not c.alerting.windows["takeoff_caution"].is_open
    for n in (1, 2, 3):
        world.adc[n]["cas"] = 80.1 * KT
    bed.run(0.3)
    assert c.alerting.windows["takeoff_caution"].is_open
    assert c.signals["v1_passed"] is False and c.signals["flaps_takeoff"] is True
    world.gear["weight_on_wheels"] = 0
    world.ra = 401 * FT
    bed.run(0.3)
    assert not c.alerting.windows["takeoff_caution"].is_open


def test_v1_passed_from_cas_and_v1_else_from_pitch():
    bed, c, world, disp = setup()
    world.v1 = 150 * KT
    for cas, want in ((149.9, False), (150.1, True)):
        for n in (1, 2, 3):
            world.adc[n]["cas"] = cas * KT
        bed.run(0.3)
        assert c.signals["v1_passed"] is want
    world.v1 = None                               # V1 invalid: pitch above 5 deg stands for it
    for pitch, want in ((4.9, False), (5.1, True)):
        world.pitch = pitch * DEG
        bed.run(0.3)
        assert c.signals["v1_passed"] is want


def test_autothrottle_disconnect_in_flight_only():
    bed, c, world, disp = setup()
    bed.run(7.0)
    for u in "lcr":
        world.fcc[u]["fma"] = dict(world.fcc[u]["fma"], autothrottle_mode=0)
    bed.run(0.3)
    assert "AUTOTHROT_DISC" in c.alerting.active
    for u in "lcr":
        world.fcc[u]["fma"] = dict(world.fcc[u]["fma"], autothrottle_mode=2)
    bed.run(0.3)
    assert "AUTOTHROT_DISC" not in c.alerting.active
    world.gear["weight_on_wheels"] = 1            # on the ground (after landing): no message
    bed.run(0.3)
    for u in "lcr":
        world.fcc[u]["fma"] = dict(world.fcc[u]["fma"], autothrottle_mode=0)
    bed.run(0.3)
    assert "AUTOTHROT_DISC" not in c.alerting.active


def test_unmonitored_units_stay_quiet_until_monitored():
    bed, c, world, disp = setup()          # no GPWS on this bed: not monitored -> no GND PROX SYS
    bed.run(9.0)
    assert "GND_PROX_SYS" not in c.alerting.active and c.signals["gpws_fault"] is None
    bed2, c2, _, _ = setup(c=core(ALL | {"gpws"}))
    bed2.run(9.0)
    assert "GND_PROX_SYS" in c2.alerting.active


@pytest.mark.parametrize("kind", sorted(FAILURE_KINDS))
def test_failure_kinds(kind):
    bed, c, world, disp = setup()
    bed.run(7.0)
    world.eec[0] = dict(world.eec[0], fire=1)
    bed.run(0.5)
    before = bed.words("eicas")
    bed.fail(f"eicas:{kind}")
    world.eec[3] = dict(world.eec[3], fire=1)
    world.egt_k[2] = 800 + 273.15
    bed.run(0.5)
    disp.feed(bed.words("eicas"))
    st = bed.read("eicas", "eicas_status")
    if kind == "total":
        assert st.status is Status.FAILURE_WARNING and disp.words["eicas_egt_3"][1] is Status.FAILURE_WARNING
    elif kind == "frozen_display":
        assert bed.words("eicas") == before and disp.message_lines() == [("FIRE ENG 1", "WARNING")]
        assert "FIRE_ENG_4" in c.alerting.active, "the alerting runs on inside"
    elif kind == "alerting_fail":
        assert st.status is Status.FAILURE_WARNING and disp.message_lines() is None
        assert disp.words["eicas_egt_3"][0] == pytest.approx(800.0, abs=0.5)
        assert "EICAS ALERTS INVALID" in disp.upper(colour=False)
    else:
        assert st.value["aural"] == 0 and st.value["master_warning"] == 1
    assert [f.kind for f in bed.runner("eicas").active_failures] == [kind]
    with pytest.raises(KeyError):
        c.apply_failure(Failure("eicas", "melt", 0.0))




def test_every_output_label_is_in_the_proposed_wiring():
    w = proposed_wiring()
    transmits = {t.spec.name for t in w.units["eicas"].equipment.transmits}
    assert set(LABELS) == transmits


def test_make_core_from_flight_params():
    c = make_core("eicas", types.SimpleNamespace(aircraft="b744"))
    assert c.takeoff_flap_detents == {3, 4} and c.limits.model == "CF6-80C2B1F"
    assert {"irs_l", "adc_2", "fcc_c", "fmc_r", "eec_4", "gpws", "xpdr_1"} <= c.monitored
    assert "fcmc_1" in c.monitored       # built: its silence is a failure
    a = make_core("eicas", types.SimpleNamespace(aircraft="a343"))
    assert a.limits.model == "CFM56-5C4" and a.takeoff_flap_detents


@pytest.mark.slow
def test_nominal_takeoff_to_landing_raises_no_warning_or_caution():
    c = core()
    colours_seen = set()
    for t, s in nominal_flight():
        c.step_signals(s, t)
        colours_seen |= {c.signals.get(f"eng1_{p}_colour") for p in ("egt", "oil_press", "n1")}
    raised = [(e.t, e.text, e.level) for e in c.alerting.events if e.what == "raised"]
    assert not [r for r in raised if r[1] and r[2] in ("WARNING", "CAUTION")], raised
    assert not raised, raised                      # nor any advisory
    assert colours_seen <= {0, None}
    assert c.alerting.phases.lift_off_at is not None and c.alerting.phases.touchdown_at is not None
    w = c.alerting.windows
    assert not w["takeoff_caution"].is_open and not w["landing_caution"].is_open


def test_bench_steps_returns_figures():
    figs = bench_steps(30)
    assert [f["name"] for f in figs] == ["eicas_core_steps_signals", "eicas_core_steps_with_bus"]
    assert all(f["unit"] == "steps/s" and f["value"] > 0 and math.isfinite(f["value"]) for f in figs)


def test_the_core_produces_every_catalogue_signal_of_the_units():
    from eicas_node.signals import CATALOGUE

    bed, c, world, disp = setup()
    bed.run(6.0)
    produced = set(c.signals)
    wanted = {n for n, s in CATALOGUE.items() if s.source not in ("alerting",)}
    assert wanted <= produced, sorted(wanted - produced)


def test_with_the_real_air_data_computers():
    """The ADC cores' own status words and values drive ADC n, HEAT P/S and IAS DISAGREE."""
    try:
        from adc_node.core import AdcCore, atm
    except ImportError as exc:                 # the ADC package is being refactored elsewhere
        pytest.skip(f"adc_node not importable: {exc}")
    s = atm.StandardAtmosphere().at_altitude(10000 * FT)
    mach = 0.5
    pt = atm.total_pressure(s.pressure_pa, mach)
    line = (pt, s.pressure_pa, s.temperature_k * (1 + 0.2 * 0.98 * mach ** 2))
    world = World()
    w = proposed_wiring()
    adcs = {f"adc_{n}": AdcCore(f"adc_{n}") for n in (1, 2, 3)}
    c = core()
    bed = bed_with(c, w, world, units=adcs)
    for n in (1, 2, 3):
        bed.with_channel(f"pitot_static_{n}", lambda t: line)
    bed.run(7.0)
    assert not c.alerting.active, list(c.alerting.active)
    cas_kt = atm.mach_to_cas(mach, s.pressure_pa) / KT
    assert c.signals["cas_kt"] == pytest.approx(cas_kt, abs=0.1)
    assert c.signals["adc2_altitude_ft"] == pytest.approx(10000, abs=2)
    bed.fail("adc_2:total")
    bed.fail("adc_1:heater_failure")
    bed.run(2.5)
    assert {"ADC_2", "STATUS_ADC_2", "HEAT_P_S_CAPT"} <= set(c.alerting.active)
    assert "IAS_DISAGREE" not in c.alerting.active          # ADC 2's CAS is invalid: no comparison
    # a pitot blockage with the drain open: ADC 1's CAS falls away from ADC 2's
    c2 = core()
    bed2 = bed_with(c2, w, World(), units={f"adc_{n}": AdcCore(f"adc_{n}") for n in (1, 2, 3)})
    for n in (1, 2, 3):
        bed2.with_channel(f"pitot_static_{n}", lambda t: line)
    bed2.run(7.0)
    bed2.fail("adc_1:pitot_blockage", drain="open")
    while abs(c2.signals["adc1_cas_kt"] - c2.signals["adc2_cas_kt"]) <= 5.0:
        bed2.run(0.1)
    t_split = bed2.time_s
    bed2.run(4.8)
    assert "IAS_DISAGREE" not in c2.alerting.active
    bed2.run(0.4)
    assert "IAS_DISAGREE" in c2.alerting.active and "ALT_DISAGREE" not in c2.alerting.active
    assert bed2.time_s - t_split < 5.3
