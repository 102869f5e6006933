"""The FCC's parts on their own: mode numbers, the FMA and status words on the bus, the
cross-channel monitor at its thresholds, the command-lane failures, own-side sources and
the fallback flag, the control-law helpers, the factory and the bench. Fast (no plant)."""
import doctest
import math

import pytest

from avionics_bus.a429 import Status
from avionics_bus.failures import Failure
from avionics_bus.runner import SILENT
from avionics_bus.testbed import TestBed
from avionics_ros.params import FlightParams
from fcc_node import laws, modes, monitor
from fcc_node.bench import bench_fcc
from fcc_node.core import FAILURE_KINDS, OWN_SOURCES, FccCore, make_core
from fcc_node.modes import Autoland, Autothrottle, Lateral, Vertical
from fcc_node.monitor import CHANNELS, PERSISTENCE_S, THRESHOLDS, CrossChannelMonitor

DEG = math.pi / 180.0
KT = 1852.0 / 3600.0
FT = 0.3048
G0 = 9.80665
DT = 0.04


def test_doctests_of_modes_and_laws():
    for mod in (modes, laws, monitor):
        assert doctest.testmod(mod).failed == 0


def test_mode_numbers_are_the_documented_bus_values():
    assert [int(m) for m in Lateral] == list(range(7))
    assert (Lateral.TOGA, Lateral.LNAV, Lateral.HDG_SEL, Lateral.HDG_HOLD, Lateral.LOC, Lateral.ROLLOUT) == (1, 2, 3, 4, 5, 6)
    assert (Vertical.TOGA, Vertical.VNAV_SPD, Vertical.VNAV_PTH, Vertical.FLCH, Vertical.ALT_HOLD, Vertical.VS,
            Vertical.GS, Vertical.FLARE, Vertical.ALT_CAP) == (1, 2, 3, 4, 5, 6, 7, 8, 9)
    assert (Autothrottle.THR_REF, Autothrottle.SPD, Autothrottle.IDLE, Autothrottle.HOLD, Autothrottle.RETARD) == (1, 2, 3, 4, 5)
    assert (Autoland.NO_AUTOLAND, Autoland.LAND_2, Autoland.LAND_3) == (1, 2, 3)
    # they fit the 306 word's fields (4, 4, 3 and 2 bits)
    assert max(Lateral) < 16 and max(Vertical) < 16 and max(Autothrottle) < 8 and max(Autoland) < 4
    assert modes.fma_text({"lateral_mode": 5, "vertical_mode": 7, "autothrottle_mode": 2, "autopilot_engaged": 1,
                           "autoland_status": 3}) == "SPD | LOC | G/S | CMD | LAND 3"


# ---------------------------------------------------------------------------- the monitor
def feed(mon, seconds, values, t0=0.0, reports=None):
    """Runs the monitor ``seconds`` with per-channel samples from values(t) -> {ch: {axis: v} | None}."""
    n = round(seconds / DT)
    t = t0
    for _ in range(n):
        mon.update(t, DT, values(t), reports(t) if reports else {})
        t += DT
    return t


def steady(pitch=None, roll=None, thrust=None):
    base = {"pitch": 0.05, "roll": 0.0, "thrust": 0.6}

    def values(t):
        out = {}
        for c in CHANNELS:
            v = dict(base)
            for axis, d in (("pitch", pitch), ("roll", roll), ("thrust", thrust)):
                if d is not None and c in d:
                    v[axis] += d[c]
            out[c] = v
        return out
    return values


@pytest.mark.parametrize("axis", ["pitch", "roll", "thrust"])
def test_a_disagreement_just_under_the_threshold_is_never_isolated(axis):
    mon = CrossChannelMonitor("fcc_l")
    feed(mon, 60.0, steady(**{axis: {"fcc_c": 0.98 * THRESHOLDS[axis]}}))
    assert not any(mon.isolated.values()) and not mon.redundancy_lost


@pytest.mark.parametrize("axis", ["pitch", "roll", "thrust"])
def test_a_disagreement_just_over_the_threshold_is_isolated_after_the_persistence(axis):
    mon = CrossChannelMonitor("fcc_l")
    t = feed(mon, 5.0, steady())
    thr = THRESHOLDS[axis]
    feed(mon, 5.0, steady(**{axis: {"fcc_r": 1.6 * thr}}), t0=t)
    assert mon.isolated == {"fcc_l": False, "fcc_c": False, "fcc_r": True}
    assert mon.reason["fcc_r"] == "outvoted"
    latency = mon.isolated_at["fcc_r"] - t
    # the filter (0.15 s) reaches the threshold, then the persistence (0.4 s) runs
    assert PERSISTENCE_S < latency < PERSISTENCE_S + 0.35
    assert not mon.redundancy_lost


def test_a_transient_spike_shorter_than_the_persistence_is_not_isolated():
    mon = CrossChannelMonitor("fcc_c")
    t = feed(mon, 2.0, steady())
    t = feed(mon, 0.2, steady(pitch={"fcc_l": 5 * DEG}), t0=t)
    feed(mon, 10.0, steady(), t0=t)
    assert not any(mon.isolated.values())


def test_a_noisy_channel_is_isolated_within_a_second_and_good_noise_never():
    import random

    rng = random.Random(7)

    def noisy(sig_bad, sig_good):
        def values(t):
            return {c: {"pitch": rng.gauss(0, sig_bad if c == "fcc_c" else sig_good), "roll": 0.0, "thrust": 0.5}
                    for c in CHANNELS}
        return values

    mon = CrossChannelMonitor("fcc_l")
    feed(mon, 120.0, noisy(0.2 * DEG, 0.2 * DEG))
    assert not any(mon.isolated.values())
    t = 120.0
    feed(mon, 1.0, noisy(3.0 * DEG, 0.05 * DEG), t0=t)
    assert mon.isolated["fcc_c"] and mon.isolated_at["fcc_c"] - t < 1.0


def test_a_silent_channel_is_lost_after_half_a_second_and_a_short_gap_is_tolerated():
    mon = CrossChannelMonitor("fcc_l")
    t = feed(mon, 3.0, steady())
    gap = steady()

    def silent_r(tt):
        v = gap(tt)
        v["fcc_r"] = None
        return v

    t = feed(mon, 0.40, silent_r, t0=t)
    t = feed(mon, 2.0, steady(), t0=t)
    assert not mon.isolated["fcc_r"]
    t1 = t
    feed(mon, 1.0, silent_r, t0=t)
    assert mon.isolated["fcc_r"] and mon.reason["fcc_r"] == "lost"
    assert 0.45 < mon.isolated_at["fcc_r"] - t1 < 0.6
    assert mon.good_channels() == 2 and not mon.redundancy_lost


def test_a_channel_declaring_itself_invalid_is_out_at_once():
    mon = CrossChannelMonitor("fcc_l")
    t = feed(mon, 3.0, steady())

    def vals(tt):
        v = steady()(tt)
        v["fcc_c"] = None
        return v

    feed(mon, 0.04, vals, t0=t, reports=lambda tt: {"fcc_c": {"channel_valid": 0}})
    assert mon.isolated["fcc_c"] and mon.reason["fcc_c"] == "declared itself invalid"


def test_two_channels_that_disagree_lose_the_redundancy():
    mon = CrossChannelMonitor("fcc_l")
    t = feed(mon, 2.0, steady())
    t = feed(mon, 2.0, steady(pitch={"fcc_c": 5 * DEG}), t0=t)
    assert mon.isolated["fcc_c"] and mon.good_channels() == 2 and not mon.redundancy_lost
    feed(mon, 2.0, steady(pitch={"fcc_c": 5 * DEG, "fcc_r": -3 * DEG}), t0=t)
    assert mon.redundancy_lost


def test_a_three_way_disagreement_loses_the_redundancy():
    mon = CrossChannelMonitor("fcc_r")
    t = feed(mon, 2.0, steady())
    feed(mon, 2.0, steady(pitch={"fcc_l": 4 * DEG, "fcc_r": -4 * DEG}), t0=t)
    assert mon.redundancy_lost and not any(mon.isolated.values())


def test_a_channel_that_both_others_isolate_takes_itself_out():
    mon = CrossChannelMonitor("fcc_r")
    feed(mon, 3.0, steady(), reports=lambda t: {"fcc_l": {"channel_valid": 1, "isolated_r": int(t > 2.0)},
                                                  "fcc_c": {"channel_valid": 1, "isolated_r": int(t > 2.0)}})
    assert mon.isolated["fcc_r"] and mon.reason["fcc_r"] == "outvoted by the others"


def test_channels_not_heard_at_start_are_given_the_grace_period():
    mon = CrossChannelMonitor("fcc_l")

    def only_me(t):
        return {"fcc_l": {"pitch": 0.0, "roll": 0.0, "thrust": 0.0}, "fcc_c": None, "fcc_r": None}

    feed(mon, 1.8, only_me)
    assert not any(mon.isolated.values()) and not mon.redundancy_lost
    feed(mon, 1.0, only_me, t0=1.8)
    assert mon.isolated["fcc_c"] and mon.isolated["fcc_r"] and mon.redundancy_lost


# ---------------------------------------------------------------------------- a static test bed
CRUISE_IRS = {"pitch_angle": 2.5 * DEG, "roll_angle": 0.0, "true_heading": 1.0, "track_angle_true": 1.0,
              "ground_speed": 240.0, "drift_angle": 0.0, "body_pitch_rate": 0.0, "body_roll_rate": 0.0,
              "body_yaw_rate": 0.0, "body_normal_acceleration": G0, "inertial_vertical_velocity": 0.0,
              "flight_path_angle": 0.0, "irs_discrete": {"nav_mode": 1}}
CRUISE_ADC = {"computed_airspeed": 170.0, "mach": 0.78, "baro_corrected_altitude": 7315.0, "pressure_altitude": 7315.0,
              "altitude_rate": 0.0, "true_airspeed": 240.0, "max_allowable_airspeed": 185.0}
CRUISE_FMC = {"roll_command": 0.0, "target_altitude": 7315.0, "target_airspeed": 170.0, "target_mach": 0.78,
              "target_vertical_speed": 0.0, "vertical_deviation": 0.0, "cross_track_distance": 0.0,
              "desired_track": 1.0, "distance_to_go": 50 * 1852.0, "n1_limit": 0.9, "vref": 72.0, "v2": 80.0,
              "vr": 75.0, "fmc_status": {"phase": 3, "lnav_valid": 1, "vnav_valid": 1, "master": 1, "rating": 3}}


class Switchable:
    """A scripted transmitter that can be made to go silent or to send no computed data."""

    def __init__(self, outputs):
        self.outputs = outputs
        self.state = "normal"

    def __call__(self, t):
        if self.state == "silent":
            return SILENT
        if self.state == "ncd":
            return {k: None for k in self.outputs}
        return self.outputs


def cruise_bed(on_ground: bool = False):
    """Three FCCs in a steady cruise on scripted sources (no plant: nothing closes the loop);
    ``on_ground``: the LGCIU reports weight on wheels (with the gear lever down)."""
    bed = TestBed()
    cores = {u: FccCore(u) for u in CHANNELS}
    for u, c in cores.items():
        c.airborne_seen = True
        c.flap_lever = 0
        c.gear_lever_down = False
        bed.with_unit(u, c)
    srcs = {}
    for u in ("irs_l", "irs_c", "irs_r"):
        srcs[u] = Switchable(CRUISE_IRS)
        bed.with_source(u, srcs[u])
    for u in ("adc_1", "adc_2", "adc_3"):
        srcs[u] = Switchable(CRUISE_ADC)
        bed.with_source(u, srcs[u])
    for u in ("fmc_l", "fmc_r"):
        srcs[u] = Switchable(CRUISE_FMC)
        bed.with_source(u, srcs[u])
    for u in ("ra_1", "ra_2", "ra_3"):
        bed.with_source(u, lambda t: {"radio_height": None})
    for i in range(4):
        bed.with_source(f"eec_{i + 1}", lambda t: {"n1_actual": 0.85})
    bed.with_source("sfcc_1", lambda t: {"flap_angle": 0.0, "flap_lever": {"lever_position": 0}})
    bed.with_source("lgciu_1", lambda t: {"gear_status": {"weight_on_wheels": int(on_ground), "lever_down": int(on_ground)}})
    return bed, cores, srcs


def test_the_fma_and_status_words_decode_on_the_bus():
    bed, cores, _ = cruise_bed()
    bed.run(5.0)
    for u in CHANNELS:
        fma = bed.value(u, "fma")
        st = bed.value(u, "fcc_status")
        assert fma["lateral_mode"] == int(cores[u].lat) and fma["vertical_mode"] == int(cores[u].ver)
        assert fma["autothrottle_mode"] == int(cores[u].at)
        assert st == {"channel_valid": 1, "isolated_l": 0, "isolated_c": 0, "isolated_r": 0, "source_fallback": 0}
        assert bed.read(u, "pitch_attitude_command").status is Status.NORMAL
        assert cores[u].status()["flap"] == 0


def test_own_side_sources_and_the_fallback_flag():
    assert OWN_SOURCES["fcc_c"]["inertial"] == "irs_c" and OWN_SOURCES["fcc_c"]["guidance"] == "fmc_l"
    core = make_core("fcc_r", FlightParams())
    # own-side IRS and ADC; guidance from the master FMC (the source selector at L)
    assert core.own["inertial"] == "irs_r" and core.own["air_data"] == "adc_2" and core.own["guidance"] == "fmc_l"
    bed, cores, srcs = cruise_bed()
    bed.run(3.0)
    srcs["irs_l"].state = "silent"       # IRS-L off the bus: FCC-L reads IRS-C
    srcs["adc_2"].state = "ncd"          # ADC-2 no computed data: FCC-R reads ADC-3
    srcs["fmc_r"].state = "silent"       # FMC-R off: nobody reads it while FMC-L is good
    bed.run(3.0)
    st = {u: bed.value(u, "fcc_status") for u in CHANNELS}
    assert st["fcc_l"]["source_fallback"] == 1 and st["fcc_r"]["source_fallback"] == 1
    assert st["fcc_c"]["source_fallback"] == 0
    assert cores["fcc_l"].s.sources["inertial"] == "irs_c"
    assert cores["fcc_r"].s.sources["air_data"] == "adc_3" and cores["fcc_r"].s.sources["guidance"] == "fmc_l"
    assert all(s["channel_valid"] == 1 for s in st.values())
    srcs["fmc_r"].state = "normal"
    srcs["fmc_l"].state = "silent"       # the master FMC off: all three take FMC-R
    bed.run(3.0)
    st = {u: bed.value(u, "fcc_status") for u in CHANNELS}
    assert all(cores[u].s.sources["guidance"] == "fmc_r" for u in CHANNELS)
    assert st["fcc_c"]["source_fallback"] == 1
    assert all(s["channel_valid"] == 1 for s in st.values())
    assert not any(c.monitor.isolated[u] for c in cores.values() for u in CHANNELS)


def test_without_fmc_guidance_the_channels_stay_in_standby():
    """No FMC on the bus: no channel asserts channel_valid, nobody is isolated,
    and the plant's crew flies by hand; an MCP selection brings the channels up."""
    bed, cores, srcs = cruise_bed()
    srcs["fmc_l"].state = srcs["fmc_r"].state = "silent"
    bed.run(5.0)
    assert all(bed.value(u, "fcc_status")["channel_valid"] == 0 for u in CHANNELS)
    assert not any(c.monitor.isolated[u] for c in cores.values() for u in CHANNELS)
    assert bed.value("fcc_l", "fma")["lateral_mode"] == 0
    for c in cores.values():
        c.select(lateral="HDG HOLD", vertical="ALT HOLD")
    bed.run(5.0)
    assert all(bed.value(u, "fcc_status")["channel_valid"] == 1 for u in CHANNELS)
    assert bed.value("fcc_l", "fma")["lateral_mode"] == int(Lateral.HDG_HOLD)
    assert bed.value("fcc_l", "fma")["vertical_mode"] == int(Vertical.ALT_HOLD)


def test_the_node_module_is_the_console_script():
    from fcc_node import node

    assert callable(node.main) and callable(node.make_node)


def test_a_channel_without_any_attitude_source_invalidates_itself_and_is_isolated():
    bed, cores, srcs = cruise_bed()
    bed.run(3.0)
    for u in ("irs_l", "irs_c", "irs_r"):
        srcs[u].state = "ncd"
    bed.run(1.0)
    assert all(bed.value(u, "fcc_status")["channel_valid"] == 0 for u in CHANNELS)
    assert bed.read("fcc_l", "pitch_attitude_command").status is Status.NO_COMPUTED_DATA


# ---------------------------------------------------------------------------- failures
def test_failure_kinds_are_data_and_bad_parameters_are_refused():
    assert set(FAILURE_KINDS) == {"bias", "hardover", "frozen", "noisy", "wrong_input"}
    core = FccCore("fcc_l")
    with pytest.raises(ValueError, match="axis"):
        core.apply_failure(Failure("fcc_l", "bias", 0.0, {"axis": "yaw"}))
    with pytest.raises(ValueError, match="input"):
        core.apply_failure(Failure("fcc_l", "wrong_input", 0.0, {"input": "fuel"}))
    with pytest.raises(ValueError):
        core.apply_failure(Failure("fcc_l", "melt", 0.0, {}))


def test_command_lane_failures_act_on_the_transmitted_commands():
    core = FccCore("fcc_c")
    cmd = {"pitch": 2.0 * DEG, "roll": 1.0 * DEG, "levers": (0.5,) * 4}
    core.last_tx = dict(cmd)

    def tx_with(kind, **params):
        f = Failure("fcc_c", kind, 0.0, params)
        core.apply_failure(f)
        out = core._command_lane_failures(cmd)
        core.clear_failure(f)
        return out

    assert tx_with("bias", axis="pitch", value=4)["pitch"] == pytest.approx(6.0 * DEG)
    assert tx_with("bias", axis="thrust", value=10)["levers"] == pytest.approx((0.6,) * 4)
    assert tx_with("hardover", axis="roll")["roll"] == pytest.approx(35 * DEG)
    assert tx_with("hardover", axis="pitch", sign=-1)["pitch"] == pytest.approx(-15 * DEG)
    assert tx_with("hardover", axis="thrust")["levers"] == (1.0,) * 4
    core.apply_failure(Failure("fcc_c", "frozen", 0.0, {}))
    later = {"pitch": 9.0 * DEG, "roll": -5 * DEG, "levers": (0.1,) * 4}
    frozen = core._command_lane_failures(later)
    assert frozen["pitch"] == pytest.approx(2.0 * DEG) and frozen["levers"] == (0.5,) * 4
    core.clear_failure(Failure("fcc_c", "frozen", 0.0, {}))
    noisy = [tx_with("noisy", axis="pitch", sigma=2)["pitch"] for _ in range(400)]
    mean = sum(noisy) / len(noisy)
    sd = math.sqrt(sum((x - mean) ** 2 for x in noisy) / len(noisy))
    assert sd == pytest.approx(2 * DEG, rel=0.15) and mean == pytest.approx(2 * DEG, abs=0.3 * DEG)


def test_a_command_lane_failure_is_isolated_on_the_bus_and_the_failed_channel_drops_out():
    bed, cores, _ = cruise_bed()
    bed.run(3.0)
    t0 = bed.time_s
    bed.fail("fcc_c:hardover", axis="pitch")
    bed.run(1.5)
    for u in ("fcc_l", "fcc_r"):
        assert cores[u].monitor.isolated["fcc_c"]
        assert cores[u].monitor.isolated_at["fcc_c"] - t0 < 1.0
        assert bed.value(u, "fcc_status")["isolated_c"] == 1
    assert bed.value("fcc_c", "fcc_status")["channel_valid"] == 0
    assert not any(cores[u].monitor.redundancy_lost for u in CHANNELS)


def test_wrong_input_biases_the_channels_own_attitude():
    bed, cores, _ = cruise_bed()
    bed.run(2.0)
    bed.fail("fcc_l:wrong_input", input="pitch", value=5)
    bed.run(0.2)
    assert cores["fcc_l"].s.theta == pytest.approx(7.5 * DEG, abs=0.02 * DEG)
    assert cores["fcc_c"].s.theta == pytest.approx(2.5 * DEG, abs=0.02 * DEG)


# ---------------------------------------------------------------------------- laws and helpers
def test_speed_on_pitch_and_the_vertical_speed_helpers():
    # slower than the target: fly a shallower path to accelerate
    assert laws.gamma_for_speed(0.05, 0.0, +5.0) < 0.05
    assert laws.gamma_for_speed(0.05, 0.0, -5.0) > 0.05
    # accelerating at the commanded rate: keep the path
    assert laws.gamma_for_speed(0.05, laws.K_V * 2.0, 2.0) == pytest.approx(0.05, abs=1e-9)
    assert laws.gamma_for_vs(-3.9, 75.0) == pytest.approx(math.asin(-3.9 / 75.0))
    assert laws.mid([3, None, 1, 2]) == 2 and laws.mid([1, 2]) == 1.5 and laws.mid([None]) is None


def test_the_pitch_law_limits_the_load_factor_and_the_attitude():
    law = laws.PitchLaw()
    v = 120.0
    # a huge flight-path demand: the attitude offset stays inside the +0.4 g / -0.3 g limits
    cmd = law.attitude(0.5, 0.0, 0.0, 0.0, v, DT, dn=10.0)
    per = G0 / (laws.ATTITUDE_RATE_GAIN * v)
    assert cmd == pytest.approx(0.4 * per)
    cmd = laws.PitchLaw().attitude(-0.5, 0.0, 0.0, 0.0, v, DT, dn=10.0)
    assert cmd == pytest.approx(-0.3 * per)
    assert laws.PitchLaw().attitude(0.5, 19.9 * DEG, 0.0, 0.0, v, DT, dn=10.0) == pytest.approx(20 * DEG)
    # the flight-path command changes by at most dn g / V per second
    law = laws.PitchLaw()
    law.reset(0.0)
    law.attitude(0.3, 0.0, 0.0, 0.0, v, 1.0, dn=0.1)
    assert law.gamma_c == pytest.approx(0.1 * G0 / v)


def test_the_equaliser_trims_offsets_within_its_authority_and_leaks_its_common_mode():
    eq = laws.Equaliser(5.0, 1.0 * DEG, leak_tau=30.0, delay=0)
    for _ in range(2000):
        eq.apply(0.5 * DEG, [0.0, 0.0], DT)
    assert -0.5 * DEG < eq.trim < -0.35 * DEG        # mostly equalised, the leak leaves a little
    eq = laws.Equaliser(5.0, 1.0 * DEG, delay=0)
    for _ in range(2000):
        eq.apply(5.0 * DEG, [0.0, 0.0], DT)
    assert eq.trim == pytest.approx(-1.0 * DEG)      # a failure-sized offset is not masked
    # three channels with the same trim (the common mode): it leaks away, they stay equal
    trio = [laws.Equaliser(5.0, 1.0 * DEG, leak_tau=30.0, delay=0) for _ in range(3)]
    for e in trio:
        e.trim = 0.8 * DEG
    outs = [0.8 * DEG] * 3
    for _ in range(5000):
        outs = [e.apply(0.0, [o for j, o in enumerate(outs) if j != i], DT) for i, e in enumerate(trio)]
    assert all(abs(e.trim) < 0.01 * DEG for e in trio)


def test_bench_fcc_reports_steps_per_second():
    rows = bench_fcc(steps=200)
    assert rows[0]["name"] == "fcc_core_step" and rows[0]["unit"] == "steps/s" and rows[0]["value"] > 0


# ---------------------------------------------------------------------------- the MCP
def mcp_source(bed):
    """A scripted MCP: ``press(button)`` sets the button's bit for 0.3 s; ``state`` as Switchable."""
    class Panel(Switchable):
        def __init__(self):
            super().__init__({})
            self.at_arm = 1
            self.until = {}

        def press(self, button):
            self.until[button] = bed.time_s + 0.3

        def __call__(self, t):
            self.outputs = {"mcp_discrete": {"cmd_engage": int(t < self.until.get("cmd_engage", -1)),
                                             "ap_disconnect": int(t < self.until.get("ap_disconnect", -1)),
                                             "app_arm": int(t < self.until.get("app_arm", -1)),
                                             "toga": int(t < self.until.get("toga", -1)), "at_arm": self.at_arm}}
            return super().__call__(t)

    panel = Panel()
    bed.with_source("mcp_1", panel)
    return panel


def test_cmd_engages_the_disconnect_switch_disengages_and_a_held_bit_is_one_press():
    bed, cores, _ = cruise_bed()
    panel = mcp_source(bed)
    bed.run(2.0)
    assert not any(c.ap_engaged for c in cores.values())
    panel.press("cmd_engage")
    bed.run(1.0)
    assert all(c.ap_engaged for c in cores.values())
    assert all(bed.value(u, "fma")["autopilot_engaged"] == 1 for u in CHANNELS)
    panel.press("ap_disconnect")
    bed.run(0.5)
    assert not any(c.ap_engaged for c in cores.values())
    fma = bed.value("fcc_l", "fma")
    assert fma["autopilot_disconnect_warning"] == 1 and fma["autopilot_engaged"] == 0
    bed.run(2.0)
    assert bed.value("fcc_l", "fma")["autopilot_disconnect_warning"] == 0      # the crew's: 2 s
    # CMD held down: one press, and the disconnect pressed while CMD is held wins
    panel.until["cmd_engage"] = bed.time_s + 5.0
    bed.run(1.0)
    assert all(c.ap_engaged for c in cores.values())
    panel.press("ap_disconnect")
    bed.run(1.0)
    assert not any(c.ap_engaged for c in cores.values())


def test_cmd_is_refused_without_two_good_channels():
    bed, cores, _ = cruise_bed()
    panel = mcp_source(bed)
    bed.run(3.0)
    bed.fail("fcc_c:hardover", axis="pitch")
    bed.fail("fcc_r:hardover", axis="roll")
    bed.run(2.0)
    panel.press("cmd_engage")
    bed.run(1.0)
    assert not cores["fcc_l"].ap_engaged and any(e == "CMD refused" for _, e in cores["fcc_l"].events)


def test_app_arms_the_approach_and_the_at_arm_switch_gates_the_autothrottle():
    bed, cores, _ = cruise_bed()
    panel = mcp_source(bed)
    bed.run(2.0)
    assert all(c.at != Autothrottle.OFF for c in cores.values())
    panel.press("app_arm")
    bed.run(0.5)
    assert all(c.loc_armed and c.gs_armed for c in cores.values())
    panel.at_arm = 0
    bed.run(0.5)
    assert all(c.at == Autothrottle.OFF for c in cores.values())
    assert bed.value("fcc_l", "fma")["autothrottle_mode"] == int(Autothrottle.OFF)
    panel.at_arm = 1
    bed.run(0.5)
    assert all(c.at != Autothrottle.OFF for c in cores.values())
    panel.state = "silent"                 # the MCP off the bus: the switch's last position holds
    bed.run(1.0)
    assert all(c.at_armed and c.at != Autothrottle.OFF for c in cores.values())


def test_toga_on_the_runway_starts_the_take_off_thrust():
    bed, cores, srcs = cruise_bed(on_ground=True)
    for c in cores.values():
        c.airborne_seen = False
        c.flap_lever = 3
    ground_irs = dict(CRUISE_IRS, pitch_angle=0.0, ground_speed=0.0)
    ground_adc = dict(CRUISE_ADC, computed_airspeed=0.0, true_airspeed=0.0, mach=0.0)
    for u in ("irs_l", "irs_c", "irs_r"):
        srcs[u].outputs = ground_irs
    for u in ("adc_1", "adc_2", "adc_3"):
        srcs[u].outputs = ground_adc
    for u in ("fmc_l", "fmc_r"):
        srcs[u].outputs = dict(CRUISE_FMC, fmc_status={**CRUISE_FMC["fmc_status"], "phase": 0, "rating": 1})
    panel = mcp_source(bed)
    bed.run(3.0)
    assert all(c.at == Autothrottle.OFF and c.lever.u == 0.0 for c in cores.values())
    assert bed.value("fcc_l", "thrust_lever_1") == 0.0
    panel.press("toga")
    bed.run(1.0)
    assert all(c.toga_pressed and c.at == Autothrottle.THR_REF for c in cores.values())
    assert 0.3 < bed.value("fcc_l", "thrust_lever_1") < 0.6            # on its way at 0.5 per second
    bed.run(2.0)
    assert bed.value("fcc_r", "thrust_lever_4") == 1.0
