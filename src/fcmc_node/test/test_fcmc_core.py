"""FCMC core on the test bed with the project's wiring: FOB, GW, CG from the probe channel,
the closed loop with the fuel system model through the interface box and the command
words, and a master failure with the standby's outputs continuing without a gap."""
import pytest

from avionics_bus.a429 import Status, label_bits
from avionics_bus.config import load_wiring
from avionics_bus.failures import Failure, parse_fault
from avionics_bus.testbed import TestBed
from avionics_common.fuel_layout import FuelCommands
from fcmc_node.core import FAILURE_KINDS, TAKEOVER_S, FcmcCore, make_core
from fcmc_node.fuel_management import FuelManagement, load_layout, load_schedule
from flight_model.fuel_system import FuelSystem


class Params:
    aircraft = "b744"


ZFW = 230_000.0


def model(seed=3, fuel=150_000.0):
    lay = load_layout("b744")
    fs = FuelSystem(lay, seed=seed)
    fs.load_total(fuel)
    return fs


def add_sources(bed, fs, zfw_cg=None, fmcs=("fmc_l", "fmc_r")):
    for i in range(1, 5):
        bed.with_source(f"eec_{i}", lambda t: {"fuel_flow": 0.8, "n1_actual": 0.9})
    entries = {"zero_fuel_weight": ZFW}
    if zfw_cg is not None:
        entries["zero_fuel_cg"] = zfw_cg
    for u in fmcs:
        bed.with_source(u, lambda t: entries)


def test_fob_gw_cg_from_the_probes():
    fs = model()
    lay = fs.layout
    cmd = FuelCommands.of([p.name for p in lay.pumps if p.kind == "boost"] + ["ctr_l", "ctr_r"],
                          ["xfeed_1", "xfeed_2", "xfeed_3", "xfeed_4"])
    clock = {"t": 0.0}

    def probes(t):
        while clock["t"] < t - 1e-9:
            fs.step(0.2, [0.8] * 4, cmd)
            clock["t"] += 0.2
        return fs.probe_readings()

    core = make_core("fcmc_1", Params)
    assert "master" in core.label_fields["fcmc_status"]
    bed = TestBed().with_unit("fcmc_1", core).with_channel("fuel_probes", probes)
    add_sources(bed, fs)
    bed.with_source("fsib_1", lambda t: fs.discretes())
    bed.run(120)
    fob = bed.value("fcmc_1", "fuel_on_board")
    assert fob == pytest.approx(fs.fuel_kg, rel=0.005)
    assert bed.value("fcmc_1", "gross_weight") == pytest.approx(ZFW + fob, abs=40.0)   # 40 lb resolution
    assert bed.value("fcmc_1", "zero_fuel_weight") == pytest.approx(ZFW, abs=20.0)
    assert bed.value("fcmc_1", "center_of_gravity") == pytest.approx(fs.cg_mac(ZFW, 0.25), abs=0.003)
    st = bed.value("fcmc_1", "fcmc_status")
    assert st["pumps_on"] == 0b1111 and st["imbalance"] == 0 and st["fault"] == 0
    assert bed.value("fcmc_1", "fuel_warnings")["fob_unusable"] == 0


def decode(wiring, unit, msg, label):
    spec = wiring.labels.get(wiring.units[unit].equipment.name, label)
    for w in msg.payload:
        if (w & 0xFF) == label_bits(spec.label):
            return spec.decode(w)
    return None


@pytest.fixture()
def proposed():
    return load_wiring()


def closed_loop_bed(wiring, fs, fmcs=("fmc_l", "fmc_r")):
    """Both FCMCs, the fuel system model stepped from the probe channel's script, obeying
    the command words of the FCMC whose master bit is set (as the plant's interface would)."""
    lay = fs.layout
    cores = {u: make_core(u, Params) for u in ("fcmc_1", "fcmc_2")}
    for c in cores.values():
        c.label_fields = None                                     # every field
    bed = TestBed(wiring=wiring).keep_history()
    clock = {"t": 0.0, "obeyed": []}

    def commands():
        for u in ("fcmc_1", "fcmc_2"):
            st = bed.value(u, "fcmc_status")
            pw, vw = bed.value(u, "fuel_pump_commands"), bed.value(u, "fuel_valve_commands")
            if st and st.get("master") and pw and vw:
                return u, FuelCommands.from_masks(lay, pw["on"], vw["open"])
        return None, None

    def probes(t):
        who, cmd = commands()
        clock["obeyed"].append((t, who))
        while clock["t"] < t - 1e-9:
            fs.step(0.2, [0.8] * 4, cmd)
            clock["t"] += 0.2
        return fs.probe_readings()

    for u, c in cores.items():
        bed.with_unit(u, c)
    bed.with_channel("fuel_probes", probes)
    bed.with_source("fsib_1", lambda t: fs.discretes())
    add_sources(bed, fs, zfw_cg=0.25, fmcs=fmcs)
    return bed, cores, clock


def test_master_failure_the_standby_takes_over_without_a_gap(proposed):
    fs = model(seed=4)
    bed, cores, clock = closed_loop_bed(proposed, fs)
    bed.run(60)
    assert cores["fcmc_1"].master and not cores["fcmc_2"].master
    assert bed.value("fcmc_2", "fcmc_status")["master"] == 0
    assert {who for t, who in clock["obeyed"] if t > 5} == {"fcmc_1"}
    # both compute the same: the standby's commands are the master's
    assert bed.value("fcmc_1", "fuel_pump_commands")["on"] == bed.value("fcmc_2", "fuel_pump_commands")["on"]
    assert fs.valve_open("xfeed_1") and "ctr_l" in {p.name for p in fs.layout.pumps if fs.pump_cmd[p.index]}
    bed.fail("fcmc_1:total")
    t_fail = bed.time_s
    bed.run(30)
    # the master's words now say failure warning ...
    assert bed.read("fcmc_1", "fuel_on_board").status is Status.FAILURE_WARNING
    # ... the standby became master within the staleness of the status word plus TAKEOVER_S ...
    takeover = next(t for t, who in clock["obeyed"] if t > t_fail and who == "fcmc_2")
    assert takeover - t_fail <= 2 * 0.4 + TAKEOVER_S + 0.6
    assert bed.value("fcmc_2", "fcmc_status")["master"] == 1 and cores["fcmc_2"].master
    # ... and its outputs never stopped: one message every 200 ms, FOB normal, no jump
    msgs = bed.history["fcmc_2"]
    frames = [m.frame for m in msgs]
    assert frames == list(range(frames[0], frames[-1] + 1, 10)) and len(frames) >= 440
    fobs = [decode(proposed, "fcmc_2", m, "fuel_on_board") for m in msgs]
    assert all(f is not None and f[1] is Status.NORMAL for f in fobs)
    assert max(abs(a[0] - b[0]) for a, b in zip(fobs, fobs[1:])) < 30.0
    assert fobs[-1][0] == pytest.approx(fs.fuel_kg, rel=0.005)
    # the fuel system kept being commanded: nothing dropped out at the hand-over
    assert fs.valve_open("xfeed_1") and all(not s for s in fs.suction)
    # once master the standby keeps it when the first one comes back
    bed.runner("fcmc_1").core.clear_failure(Failure("fcmc_1", "total", 0.0))
    bed.run(5)
    assert cores["fcmc_2"].master and not cores["fcmc_1"].master


def test_a_silent_master_bus_also_hands_over(proposed):
    fs = model(seed=5)
    bed, cores, clock = closed_loop_bed(proposed, fs)
    bed.run(20)
    bed.fail("fcmc_1:silent")
    bed.run(5)
    assert cores["fcmc_2"].master
    assert bed.value("fcmc_2", "fuel_on_board") == pytest.approx(fs.fuel_kg, rel=0.005)


def test_failure_kinds_and_the_jettison_crew_action():
    assert set(FAILURE_KINDS) == {"total", "jettison"}
    core = make_core("fcmc_1", Params)
    f = parse_fault("fcmc_1:jettison@10m:ftr_kg=120000")
    core.apply_failure(f)
    assert core.fm.jettison.armed and core.fm.jettison.ftr_kg == 120_000.0
    core.clear_failure(f)
    assert not core.fm.jettison.armed
    with pytest.raises(ValueError, match="unknown failure"):
        core.apply_failure(Failure("fcmc_1", "stuck", 0.0))
    lay = load_layout("a343")
    a340 = FcmcCore("fcmc_1", FuelManagement(lay, load_schedule("a343", lay)))
    with pytest.raises(ValueError, match="no jettison"):
        a340.apply_failure(Failure("fcmc_1", "jettison", 0.0, {"ftr_kg": 1000}))


def test_killing_the_master_the_fmc_reads_the_standby_with_no_stale_frame(proposed):
    """fcmc_1 killed (its bus silent): every FMC frame still has an FCMC fuel on board."""
    from avionics_ros.params import FlightParams
    from fmc_node.core import FmcCore

    fs = model(seed=6)
    bed, cores, clock = closed_loop_bed(proposed, fs, fmcs=("fmc_r",))
    fmc = FmcCore("fmc_l", FlightParams(zfw_kg=ZFW, fuel_kg=150_000.0, cruise_altitude_ft=24_000.0))
    bed.with_unit("fmc_l", fmc)
    bed.run(20)
    assert fmc.fuel_source == "fcmc"
    bed.fail("fcmc_1:silent")
    for _ in range(100):                      # 6 s, one FMC period at a time
        bed.run(0.06)
        assert fmc.fuel_source == "fcmc" and fmc.fuel_on_board_kg == pytest.approx(fs.fuel_kg, rel=0.005)
    assert cores["fcmc_2"].master
    assert "FUEL QTY LOST-CALC" not in fmc.messages
