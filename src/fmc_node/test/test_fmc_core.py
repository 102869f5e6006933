"""The FMC unit on the bus: its labels, SSMs and NCD, master and slave, failures within an FMC
period, determinism, the benchmark, and the node's CDU topics."""
import math

import pytest

from avionics_bus.a429 import Status
from avionics_bus.testbed import TestBed
from avionics_ros.params import FlightParams
from fmc_node import guidance as gd
from fmc_node.bench import bench_fmc
from fmc_node.core import FAILURE_KINDS, LABELS, FmcCore, make_core
from fmc_node.flightplan import FT, KT, NM, direct, inverse
from fmc_node.testing import adc_words, irs_words

ROUTE = "WSSS/02C VJR VMK WMKK/32L"
PERIOD = 0.06


def cruise_bed(units=("fmc_l",), route=ROUTE):
    cores = {u: FmcCore(u, FlightParams(route=route, cruise_altitude_ft=24000)) for u in units}
    plan0 = next(iter(cores.values())).plan
    a, b = plan0.waypoints[2], plan0.waypoints[3]
    _, az, _ = inverse(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg)
    lat0, lon0 = direct(a.lat_deg, a.lon_deg, az, 20 * NM)
    v = 240.0

    def irs(t):
        lat, lon = direct(lat0, lon0, az, v * t)
        return irs_words(math.radians(lat), math.radians(lon), v, math.radians(az))
    bed = TestBed()
    for u, core in cores.items():
        plan = core.plan.with_active(3)
        core.plan = plan
        core.lnav.set_plan(plan, None)
        core.vnav.phase = gd.PHASE_CRUISE
        bed.with_unit(u, core)
    for n in ("irs_l", "irs_c", "irs_r"):
        bed.with_source(n, irs)
    for n in ("adc_1", "adc_2"):
        bed.with_source(n, lambda t: adc_words(24000 * FT, 276 * KT))
    bed.run(1.2)
    return bed, cores


def test_failure_kinds_and_make_core():
    assert {"total", "nav_degraded", "frozen_output", "database_corrupt"} <= set(FAILURE_KINDS)
    left = make_core("fmc_l", FlightParams())
    right = make_core("fmc_r", FlightParams())
    assert left.master and not right.master
    assert [w.ident for w in left.plan.waypoints] == ["RW02C", "(1517)", "CF32L", "RW32L"]


def test_every_wiring_label_goes_out_with_si_values_and_ncd_where_not_computed():
    bed, cores = cruise_bed()
    core = cores["fmc_l"]
    bed.run(1.2)
    w = bed.wiring.units["fmc_l"].equipment.transmits
    assert {t.spec.name for t in w} == set(LABELS)
    st = bed.value("fmc_l", "fmc_status")
    assert st["phase"] == gd.PHASE_CRUISE and st["lnav_valid"] == 1 and st["vnav_valid"] == 1
    assert st["master"] == 1 and st["rating"] == gd.RATING_CRZ and st["vnav_path"] == 0
    assert st["takeoff_flap"] == core.perf.detent("20").index
    sol = core.nav.solution
    assert bed.value("fmc_l", "fmc_latitude") == pytest.approx(sol.lat, abs=1e-5)
    assert bed.value("fmc_l", "target_altitude") == pytest.approx(24000 * FT, abs=1.0)
    assert bed.value("fmc_l", "target_mach") == pytest.approx(core.vnav.schedule.cruise_mach, abs=0.001)
    assert bed.value("fmc_l", "gross_weight") == pytest.approx(core.plan.perf.gross_weight_kg, abs=20)
    assert bed.value("fmc_l", "required_navigation_performance") == pytest.approx(2.0 * NM, abs=1)
    n1 = bed.value("fmc_l", "n1_limit")
    assert 0.8 < n1 < 1.05
    # not computed in cruise: the path labels, the POS INIT entry, V1/VR/V2
    for name in ("vertical_deviation", "target_vertical_speed", "set_latitude", "v1", "vr", "v2"):
        assert bed.read("fmc_l", name).status is Status.NO_COMPUTED_DATA, name
    assert bed.value("fmc_l", "vref") > 60.0
    # the DTG of the active leg: BCD nm
    assert bed.value("fmc_l", "distance_to_go") == pytest.approx(core.lnav.out.dtg, abs=0.06 * NM)


def test_no_irs_no_position_no_lnav():
    core = FmcCore("fmc_l", FlightParams())
    bed = TestBed().with_unit("fmc_l", core)
    bed.with_source("adc_1", lambda t: adc_words(17 * FT))
    bed.run(1.2)
    for name in ("fmc_latitude", "fmc_longitude", "roll_command", "desired_track", "distance_to_go"):
        assert bed.read("fmc_l", name).status is Status.NO_COMPUTED_DATA
    st = bed.value("fmc_l", "fmc_status")
    assert st["lnav_valid"] == 0 and st["vnav_valid"] == 0 and st["phase"] == gd.PHASE_PREFLIGHT
    # preflight: the POS INIT entry for the IRSs is the departure threshold
    thr = core.plan.waypoints[0]
    assert bed.value("fmc_l", "set_latitude") == pytest.approx(math.radians(thr.lat_deg), abs=1e-5)


def test_right_fmc_computes_the_same_as_slave():
    bed, cores = cruise_bed(("fmc_l", "fmc_r"))
    bed.run(2.4)
    for name in ("fmc_latitude", "cross_track_distance", "roll_command", "target_mach", "target_altitude",
                 "distance_to_go", "actual_navigation_performance"):
        assert bed.value("fmc_l", name) == pytest.approx(bed.value("fmc_r", name), abs=1e-6), name
    assert bed.value("fmc_l", "fmc_status")["master"] == 1
    assert bed.value("fmc_r", "fmc_status")["master"] == 0


def _words(bed, unit):
    return set(bed.words(unit))


def test_total_failure_is_failure_warning_on_every_label_within_one_period():
    bed, cores = cruise_bed()
    bed.fail("fmc_l:total")
    bed.run(PERIOD)                       # the next step: every 60-ms label
    for name in ("cross_track_distance", "roll_command", "vertical_deviation", "target_mach"):
        assert bed.read("fmc_l", name).status is Status.FAILURE_WARNING, name
    bed.run(PERIOD)                       # and the 120-ms ones (the status word) by the step after
    for name in ("fmc_status", "fmc_latitude", "target_airspeed", "n1_limit"):
        assert bed.read("fmc_l", name).status is Status.FAILURE_WARNING, name
    bed.run(1.2)
    for name in LABELS:
        spec = bed.wiring.labels.get("fmc", name)
        # BCD has no failure-warning code: 001/002 go no computed data
        want = Status.NO_COMPUTED_DATA if spec.encoding == "bcd" else Status.FAILURE_WARNING
        assert bed.read("fmc_l", name).status is want, name
    assert all(len(line) == 24 and not line.strip() for line in cores["fmc_l"].cdu_screen())   # CDU blank


@pytest.mark.slow
def test_nav_degraded_shows_as_irs_only_navigation():
    from fmc_node.navigation import Station
    from fmc_node.testing import add_channel_source, dme_script

    core = FmcCore("fmc_l", FlightParams(route=ROUTE, cruise_altitude_ft=24000))
    a, b = core.plan.waypoints[2], core.plan.waypoints[3]
    _, az, _ = inverse(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg)
    lat0, lon0 = direct(a.lat_deg, a.lon_deg, az, 20 * NM)

    def pos(t):
        lat, lon = direct(lat0, lon0, az, 240.0 * t)
        return math.radians(lat), math.radians(lon), 24000 * FT
    bed = TestBed().with_unit("fmc_l", core)
    for n in ("irs_l", "irs_c", "irs_r"):
        bed.with_source(n, lambda t: irs_words(pos(t)[0], pos(t)[1], 240.0, math.radians(az)))
    bed.with_source("adc_1", lambda t: adc_words(24000 * FT, 276 * KT))
    hits = core.db.nearest(lat0, lon0, kinds=("DME",), max_range_m=120 * NM, limit=20)
    sts = [Station.of(h.record, "DME") for h in hits if (h.record.facility or "") != "DME-ILS"][:8]
    add_channel_source(bed, "dme_1", dme_script(sts[0::2], pos, 1))
    add_channel_source(bed, "dme_2", dme_script(sts[1::2], pos, 2))
    bed.run(10.0)
    assert bed.value("fmc_l", "fmc_status")["nav_source"] == 1
    bed.fail("fmc_l:nav_degraded")
    bed.run(2 * PERIOD)                   # the status word (120 ms) at its next transmission
    assert bed.value("fmc_l", "fmc_status")["nav_source"] == 0
    anp = bed.value("fmc_l", "actual_navigation_performance")
    bed.run(120.0)
    assert bed.value("fmc_l", "actual_navigation_performance") > anp
    assert bed.read("fmc_l", "fmc_latitude").status is Status.NORMAL     # still navigating on the IRS


def test_database_corrupt_stops_radio_updating_and_shows_on_the_status_word():
    bed, cores = cruise_bed()
    core = cores["fmc_l"]
    bed.fail("fmc_l:database_corrupt")
    bed.run(2 * PERIOD)
    assert core.nav.cache.by_freq == {}
    assert bed.value("fmc_l", "fmc_status")["nav_source"] == 0
    assert bed.read("fmc_l", "roll_command").status is Status.NORMAL     # the active plan is kept


def test_frozen_output_repeats_the_words_and_flags_the_status_word():
    bed, cores = cruise_bed()
    bed.run(PERIOD)
    before = bed.read("fmc_l", "roll_command")
    bed.fail("fmc_l:frozen_output")
    bed.run(PERIOD)
    w1 = {x for x in bed.words("fmc_l")}
    bed.run(2.0)                          # the aircraft has moved 480 m: the words have not
    lat1 = bed.read("fmc_l", "fmc_latitude")
    bed.run(2.0)
    assert bed.read("fmc_l", "fmc_latitude").value == lat1.value
    assert bed.read("fmc_l", "fmc_latitude").status is Status.NORMAL
    assert bed.read("fmc_l", "fmc_status").status is Status.FAILURE_WARNING
    assert bed.read("fmc_l", "roll_command").status is Status.NORMAL
    assert w1


def test_failure_ends_with_for():
    bed, cores = cruise_bed()
    t = bed.time_s
    bed.fail(f"fmc_l:total@{t:.2f}s:for=1s")
    bed.run(0.5)
    assert bed.read("fmc_l", "roll_command").status is Status.FAILURE_WARNING
    bed.run(1.0)
    assert bed.read("fmc_l", "roll_command").status is Status.NORMAL


def test_same_inputs_same_words():
    runs = []
    for _ in range(2):
        bed, cores = cruise_bed()
        bed.keep_history()
        bed.run(3.0)
        runs.append([m.payload for m in bed.history["fmc_l"]])
    assert runs[0] == runs[1] and len(runs[0]) == 50


def test_bench_fmc():
    rows = bench_fmc(seconds=2.0)
    assert rows[0]["name"] == "fmc_core_steps" and rows[0]["value"] > 0      # figures, not timing assertions
    assert rows[1]["name"] == "fmc_core_steps_with_bus" and rows[1]["value"] > 0
    assert rows[0]["unit"] == "steps/s"


def test_node_cdu_topics():
    rclpy = pytest.importorskip("rclpy")
    from std_msgs.msg import String

    from avionics_ros.domain import allocate_domain_id
    from fmc_node.node import FmcNode, cdu_topics

    own = not rclpy.ok()
    if own:
        rclpy.init(domain_id=allocate_domain_id())
    try:
        node = FmcNode("fmc_l", FlightParams(unit="fmc_l"))
        assert cdu_topics("fmc_l") == ("/fmc_l/cdu/keys", "/fmc_l/cdu/screen")
        names = {n for n, _ in node.get_topic_names_and_types()}
        assert "/fmc_l/cdu/screen" in names
        node._on_key(String(data="LEGS"))
        node.runner.step(0)               # the next step applies the key
        v = node.core.screen_version
        node._publish_screen()
        assert "LEGS" in node.core.cdu_screen()[0] and node._screen_version == v
        node.destroy_node()
    finally:
        if own:
            rclpy.shutdown()


def test_started_in_flight_the_fmc_finds_its_leg_and_phase():
    # a (re)started FMC: a fresh core, the aircraft 20 nm past VJR at FL240
    bed, cores = cruise_bed()
    core = FmcCore("fmc_l", FlightParams(route=ROUTE, cruise_altitude_ft=24000))
    assert core.plan.active_index == 1 and core.vnav.phase == gd.PHASE_PREFLIGHT
    bed2 = TestBed().with_unit("fmc_l", core)
    plan = core.plan
    a, b = plan.waypoints[2], plan.waypoints[3]
    _, az, _ = inverse(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg)
    lat, lon = direct(a.lat_deg, a.lon_deg, az, 20 * NM)
    for n in ("irs_l", "irs_c", "irs_r"):
        bed2.with_source(n, lambda t: irs_words(math.radians(lat), math.radians(lon), 240.0, math.radians(az)))
    bed2.with_source("adc_1", lambda t: adc_words(24000 * FT, 276 * KT))
    bed2.run(1.2)
    assert core.lnav.active_waypoint.ident == "VMK"
    assert core.vnav.phase == gd.PHASE_CRUISE
    assert abs(bed2.value("fmc_l", "roll_command")) < math.radians(1)
