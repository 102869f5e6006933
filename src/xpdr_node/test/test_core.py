"""The draft bus adapter on the test bed: real A429 words in (ADC, IRS), labels 031/300
out, frames after each step; failures."""
import math

import pyModeS
import pytest

from avionics_bus.a429 import Status
from avionics_bus.testbed import TestBed
from xpdr_node.core import DEFAULT_ADDRESS, FAILURE_KINDS, XpdrCore, make_core
from xpdr_node.interrogation import Interrogation
from xpdr_node.transponder import CrewSettings

FT = 0.3048
KT = 1852 / 3600
LAT0, LON0 = math.radians(1.35), math.radians(103.99)


def irs(t):
    return {"present_position_latitude": LAT0 + 240.0 * t / 6.37e6, "present_position_longitude": LON0,
            "ground_speed": 240.0, "track_angle_true": 0.0, "inertial_vertical_velocity": 0.0}


def bed_for(core, adc1=lambda t: 35000 * FT, adc2=lambda t: 35010 * FT):
    return (TestBed().with_unit("xpdr_1", core)
            .with_source("adc_1", lambda t: {"pressure_altitude": adc1(t)})
            .with_source("adc_2", lambda t: {"pressure_altitude": adc2(t)})
            .with_source("irs_l", irs))


def collect(bed, core, seconds):
    frames = []
    for _ in range(round(seconds / 0.2)):
        bed.run_frames(10)  # one transponder step (200 ms)
        frames += core.frames
    return frames


def test_labels_and_frames_from_bus_words():
    core = XpdrCore("xpdr_1", 0x4840D6, CrewSettings(squawk="7421", callsign="SIA106"), seed=1)
    bed = bed_for(core)
    frames = collect(bed, core, 20.0)
    code = bed.value("xpdr_1", "beacon_code")
    assert (code["digit_a"], code["digit_b"], code["digit_c"], code["digit_d"]) == (7, 4, 2, 1)
    assert code["altitude_reporting_off"] == 0 and code["ident"] == 0 and code["hijack"] == 0
    assert code["alt_source_2"] == 0
    assert bed.value("xpdr_1", "xpdr_status") == {"mode": 2, "fault": 0, "altitude_reporting": 1, "adsb_out": 1}
    kinds = {f.kind for f in frames}
    assert {"df17_position", "df17_velocity", "df17_identification", "df11_squitter"} <= kinds
    pos = [pyModeS.decode(f.hex, reference=(1.4, 103.99)) for f in frames if f.kind == "df17_position"]
    assert all(d["altitude"] == 35000 and d["crc_valid"] for d in pos)
    vel = [pyModeS.decode(f.hex) for f in frames if f.kind == "df17_velocity"]
    assert all(abs(d["groundspeed"] - 240 / KT) <= 1 for d in vel)
    ident = [pyModeS.decode(f.hex) for f in frames if f.kind == "df17_identification"]
    assert ident and ident[0]["callsign"] == "SIA106"
    r = core.interrogate(Interrogation.roll_call(bed.time_s, 5, 0x4840D6))
    assert pyModeS.decode(r.hex)["squawk"] == "7421"


def test_altitude_from_the_second_adc_sets_alt_source_2():
    core = XpdrCore("xpdr_1", 0x4840D6, seed=1)
    bed = bed_for(core, adc1=lambda t: None)
    bed.run(5.0)
    assert bed.value("xpdr_1", "beacon_code")["alt_source_2"] == 1
    r = core.interrogate(Interrogation.roll_call(bed.time_s, 4, 0x4840D6))
    assert pyModeS.decode(r.hex)["altitude"] == 35000  # 35,010 ft to the nearest 25 ft


def test_no_altitude_from_either_adc_reports_none():
    core = XpdrCore("xpdr_1", 0x4840D6, seed=1)
    bed = bed_for(core, adc1=lambda t: None, adc2=lambda t: None)
    bed.run(5.0)
    assert bed.value("xpdr_1", "xpdr_status")["altitude_reporting"] == 0
    assert core.interrogate(Interrogation.mode_c(bed.time_s)).data == bytes([0x80, 0x02])


def test_crew_actions_ident_alt_off_hijack_code():
    core = XpdrCore("xpdr_1", 0x4840D6, seed=1)
    bed = bed_for(core)
    bed.run(2.0)
    core.press_ident()
    core.set_crew(mode="ALT OFF", squawk="7500")
    bed.run(1.0)
    code = bed.value("xpdr_1", "beacon_code")
    assert (code["ident"], code["altitude_reporting_off"], code["hijack"]) == (1, 1, 1)
    assert bed.value("xpdr_1", "xpdr_status")["altitude_reporting"] == 0


@pytest.mark.parametrize("kind,status", [
    ("no_altitude", {"mode": 2, "fault": 1, "altitude_reporting": 0, "adsb_out": 1}),
    ("adsb_out", {"mode": 2, "fault": 1, "altitude_reporting": 1, "adsb_out": 0}),
    ("mode_s", {"mode": 1, "fault": 1, "altitude_reporting": 1, "adsb_out": 0}),
])
def test_failures_on_the_bed(kind, status):
    assert kind in FAILURE_KINDS
    core = XpdrCore("xpdr_1", 0x4840D6, seed=1)
    bed = bed_for(core)
    bed.run(2.0)
    bed.fail(f"xpdr_1:{kind}")
    bed.run(1.0)
    assert bed.value("xpdr_1", "xpdr_status") == status


def test_total_failure_sends_failure_warning_and_no_frames():
    core = XpdrCore("xpdr_1", 0x4840D6, seed=1)
    bed = bed_for(core)
    bed.run(2.0)
    bed.fail("xpdr_1:total")
    frames = collect(bed, core, 5.0)
    assert frames == []
    assert bed.read("xpdr_1", "beacon_code").status is Status.FAILURE_WARNING
    assert bed.value("xpdr_1", "xpdr_status")["fault"] == 1
    assert core.interrogate(Interrogation.mode_a(bed.time_s)) is None


def test_standby_status_word():
    core = XpdrCore("xpdr_1", 0x4840D6, CrewSettings(mode="STBY"), seed=1)
    bed = bed_for(core)
    assert collect(bed, core, 3.0) == []
    assert bed.value("xpdr_1", "xpdr_status") == {"mode": 0, "fault": 0, "altitude_reporting": 0, "adsb_out": 0}


def test_make_core_defaults_and_parameters():
    class P:
        seed = 3
    core = make_core("xpdr_1", P())
    assert core.transponder.address == DEFAULT_ADDRESS and core.crew.squawk == "2000"

    class Q:
        seed = 3
        xpdr_address = 0x4840D6
        xpdr_squawk = "1234"
        xpdr_callsign = "SIA106"
    core = make_core("xpdr_1", Q())
    assert (core.transponder.address, core.crew.squawk, core.crew.callsign) == (0x4840D6, "1234", "SIA106")
    a, b = make_core("xpdr_1", P()), make_core("xpdr_1", P())
    bed_a, bed_b = bed_for(a), bed_for(b)
    assert [f.data for f in collect(bed_a, a, 5.0)] == [f.data for f in collect(bed_b, b, 5.0)]


# ------------------------------------------------------------------ the proposed wiring
def proposed_wiring(tmp_path):
    """wiring.yaml with the transponder's optional inputs (now in the wiring itself: applying them again is harmless)."""
    import yaml

    from avionics_bus.config import config_path, load_wiring

    doc = yaml.safe_load(open(config_path("wiring.yaml")))
    inputs = doc["equipment"]["xpdr"]["inputs"]
    inputs["air_data"]["labels"] += ["computed_airspeed", "mach", "true_airspeed", "altitude_rate",
                                     "baro_correction"]
    inputs["inertial"]["labels"] += ["roll_angle", "magnetic_heading"]
    inputs["guidance"] = {"equipment": "fmc", "labels": ["target_altitude"]}
    inputs["gear"] = {"equipment": "lgciu", "labels": ["gear_status"]}
    doc["units"]["xpdr_1"]["inputs"].update(guidance=["fmc_l", "fmc_r"], gear=["lgciu_1"])
    doc["units"]["xpdr_2"] = {"equipment": "xpdr", "sdi": 2,
                              "inputs": {"air_data": ["adc_2", "adc_1"], "inertial": ["irs_r", "irs_l"],
                                         "guidance": ["fmc_r", "fmc_l"], "gear": ["lgciu_1"]}}
    path = tmp_path / "wiring.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return load_wiring(config_path("labels.csv"), path)


def test_proposed_wiring_loads_and_fills_the_comm_b_registers(tmp_path):
    from pyModeS.decoder.bds import bds40, bds50, bds60

    wiring = proposed_wiring(tmp_path)
    core = XpdrCore("xpdr_1", 0x4840D6, seed=1)
    ground = {"on": False}
    bed = (TestBed(wiring).with_unit("xpdr_1", core)
           .with_source("adc_1", lambda t: {"pressure_altitude": 35000 * FT, "computed_airspeed": 280 * KT,
                                            "mach": 0.84, "true_airspeed": 480 * KT,
                                            "altitude_rate": -1000 * FT / 60, "baro_correction": 101320.0})
           .with_source("irs_l", lambda t: irs(t) | {"roll_angle": math.radians(-10.0),
                                                     "magnetic_heading": math.radians(2.0)})
           .with_source("fmc_l", lambda t: {"target_altitude": 37000 * FT})
           .with_source("lgciu_1", lambda t: {"gear_status": {"weight_on_wheels": int(ground["on"])}}))
    bed.run(3.0)
    t = bed.time_s

    def mb(bds):
        return int.from_bytes(core.interrogate(Interrogation.roll_call(t, 4, 0x4840D6, bds=bds)).data[4:11], "big")
    d60 = bds60.decode_bds60(mb((6, 0)))
    assert d60["indicated_airspeed"] == 280 and abs(d60["mach"] - 0.84) <= 0.002
    assert d60["baro_vertical_rate"] == -992 and abs(d60["magnetic_heading"] - 2.0) < 0.1  # 32 ft/min steps
    d50 = bds50.decode_bds50(mb((5, 0)))
    assert abs(d50["roll"] + 10.0) < 0.1 and d50["true_airspeed"] == 480
    d40 = bds40.decode_bds40(mb((4, 0)))
    assert d40["selected_altitude_fms"] == pytest.approx(37000, abs=8)
    assert d40["baro_pressure_setting"] == pytest.approx(1013.2, abs=0.05)
    ground["on"] = True
    frames = collect(bed, core, 3.0)
    assert frames and all(f.kind != "df17_position" for f in frames)
    assert any(f.kind == "df17_surface_position" for f in frames)
    assert core.status()["on_ground"] is True


def test_beast_framing_round_trips_and_escapes():
    from xpdr_node import beast
    frames = [bytes.fromhex("8D4840D6252CC371C32CE00519A1"), bytes.fromhex("1A1A1A1A1A1A1A"), b"\x80\x02"]
    stream = b"".join(beast.encode(f, 10.0 + i / 3, signal=0x1A) for i, f in enumerate(frames))
    got = beast.decode(stream)
    assert [g[1] for g in got] == frames and all(g[2] == 0x1A for g in got)
    assert [round(g[0], 6) for g in got] == [round(10.0 + i / 3, 6) for i in range(3)]
    assert stream[:2] == b"\x1a\x33"
    with pytest.raises(ValueError, match="2, 7 or 14"):
        beast.encode(b"\x00" * 3, 0.0)
    with pytest.raises(ValueError, match="ends inside"):
        beast.decode(stream[:-1])
    with pytest.raises(ValueError, match="no Beast message"):
        beast.decode(b"\x00\x01")
