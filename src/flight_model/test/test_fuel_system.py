"""Fuel system model: layout validation, pressure ranking, suction feed, valves, transfers,
jettison, leaks, failures, mass conservation, CG and the seeded sensors."""
import copy
import math
import random
from pathlib import Path

import pytest
import yaml

from flight_model.fuel_system import (
    FuelCommands,
    FuelLayoutError,
    FuelSystem,
    build_layout,
    load_layout_file,
    probe_channel_fields,
)

LAYOUTS = Path(__file__).resolve().parents[3] / "ros2_ws" / "aircraft"   # the type files


class F:  # a failure as the schedule delivers it
    def __init__(self, kind, **params):
        self.unit, self.kind, self.params = "fsib_1", kind, params


def raw(t):
    return yaml.safe_load((LAYOUTS / f"{t}.yaml").read_text())["fuel_system"]


@pytest.fixture(scope="module")
def b744():
    return load_layout_file(LAYOUTS / "b744.yaml", type_total_l=216840)


@pytest.fixture(scope="module")
def a343():
    return load_layout_file(LAYOUTS / "a343.yaml", type_total_l=141500)


def system(layout, fuel, seed=0, errors=False):
    fs = FuelSystem(layout, seed=seed, sensor_errors=errors)
    fs.load(fuel) if isinstance(fuel, dict) else fs.load_total(fuel)
    return fs


def boost(layout):
    return [p.name for p in layout.pumps if p.kind == "boost"]


XF = ["xfeed_1", "xfeed_2", "xfeed_3", "xfeed_4"]


def settle(fs, cmd, seconds=6.0, demand=(0.0,) * 4, dt=0.2):
    out = None
    for _ in range(int(round(seconds / dt))):
        out = fs.step(dt, list(demand), cmd)
    return out


def drawn(fs, before):
    return [round(b - a, 6) for a, b in zip(fs.tank_kg, before)]


# ============================================================================ layouts
def test_both_layouts_load_and_close(b744, a343):
    assert len(b744.tanks) == 8 and len(b744.engines) == 4 and len(b744.pumps) == 18
    assert len(a343.tanks) == 6 and len(a343.pumps) == 14
    # capacities at the type's density add up to the published total within 1 %
    assert sum(b744.capacity_kg()) == pytest.approx(216840 * 0.785, rel=0.01)
    assert sum(a343.capacity_kg()) == pytest.approx(141500 * 0.785, rel=0.01)
    assert b744.mac_fraction(b744.lemac_m + 0.25 * b744.mac_m) == pytest.approx(0.25)


def bad(mutate, t="b744", **kw):
    data = copy.deepcopy(raw(t))
    mutate(data)
    with pytest.raises(FuelLayoutError) as e:
        build_layout(data, file=f"{t}.yaml", **kw)
    return str(e.value)


def test_an_engine_with_no_feed_path_is_refused():
    def cut(d):
        d["pumps"] = [p for p in d["pumps"] if p.get("feeds") != "eng_2"]
        d["engines"][1]["crossfeed"] = None
    msg = bad(cut)
    assert "fuel_system.engines[1].name" in msg and "eng_2" in msg and "no feed path" in msg


def test_a_pump_in_an_unknown_tank_is_refused():
    msg = bad(lambda d: d["pumps"][3].update(tank="main_9"))
    assert "fuel_system.pumps[3].tank = 'main_9'" in msg and "no such tank" in msg


def test_an_arm_outside_the_aircraft_is_refused():
    msg = bad(lambda d: d["tanks"][7].update(arm_m=80.0))
    assert "fuel_system.tanks[7].arm_m = 80.0" in msg and "outside the aircraft" in msg
    assert "b744.yaml" in msg


def test_capacities_must_add_up_to_the_total():
    # the tanks add up to 215,541 L against 216,840; the 1 % bound is 219,008 L
    msg = bad(lambda d: d["tanks"][3].update(capacity_l=64965.2 + 3500))      # 219,041 L: just outside
    assert "usable_capacity_l" in msg and "more than 1 %" in msg
    ok = copy.deepcopy(raw("b744"))
    ok["tanks"][3]["capacity_l"] = 64965.2 + 3400     # 218,941 L: just inside
    build_layout(ok)
    msg = bad(lambda d: None, type_total_l=230000)
    assert "type's usable capacity" in msg


def test_other_layout_errors_name_the_key():
    assert "unknown key" in bad(lambda d: d["tanks"][0].update(capacity_gal=1))
    assert "duplicate tank name" in bad(lambda d: d["tanks"][1].update(name="main_1"))
    assert "no such valve" in bad(lambda d: d["engines"][0].update(crossfeed="xfeed_9"))
    assert "pickup_kg" in bad(lambda d: d["pumps"][8].update(pickup_kg=1e6))
    assert "loading" in bad(lambda d: d["loading"].pop())
    assert "is a transfer valve; needs crossfeed" in bad(lambda d: d["valves"][0].update(kind="transfer"))


def test_a_load_above_capacity_is_refused(b744):
    fs = FuelSystem(b744)
    cap = fs.capacity[b744.tank_index["center"]]
    fs.load({"center": cap})                               # exactly full is fine
    with pytest.raises(FuelLayoutError, match="center = .* above the tank's capacity"):
        fs.load({"center": cap + 1.0})
    with pytest.raises(FuelLayoutError, match="unknown tank 'aux'"):
        fs.load({"aux": 10.0})
    with pytest.raises(FuelLayoutError, match="above the b744 capacity"):
        fs.load_total(sum(fs.capacity) + 1.0)
    with pytest.raises(FuelLayoutError, match=">= 0"):
        fs.load({"center": -1.0})


def test_loading_order_fills_mains_first_then_reserves_centre_stabiliser(b744):
    fs = FuelSystem(b744)
    cap = dict(zip(b744.tank_names, fs.capacity))
    mains = sum(cap[f"main_{i}"] for i in range(1, 5))
    d = dict(zip(b744.tank_names, fs.distribution(mains * 0.5)))
    assert d["main_1"] == pytest.approx(cap["main_1"] / 2) and d["main_2"] == pytest.approx(cap["main_2"] / 2)
    assert d["reserve_2"] == d["center"] == d["stabilizer"] == 0.0
    d = dict(zip(b744.tank_names, fs.distribution(mains + cap["reserve_2"] * 2 + 1000.0)))
    assert d["center"] == pytest.approx(1000.0) and d["stabilizer"] == 0.0


# ============================================================================ feed
def test_pressure_order_centre_pair_beats_override_beats_boost(b744):
    fs = system(b744, 150000)
    before = fs.tank_kg
    cmd = FuelCommands.of(boost(b744) + ["ctr_l", "ctr_r", "ovrd_2_fwd", "ovrd_2_aft", "ovrd_3_fwd", "ovrd_3_aft"], XF)
    settle(fs, cmd)                                    # valves open first
    before = fs.tank_kg
    out = fs.step(1.0, [1.0] * 4, cmd)
    assert out == pytest.approx([1.0] * 4)
    d = dict(zip(b744.tank_names, drawn(fs, before)))
    assert d["center"] == pytest.approx(4.0) and d["main_2"] == 0.0 and d["main_1"] == 0.0
    # centre pumps off: override/jettison pumps of mains 2/3 feed all four, mains 1/4 untouched
    cmd = FuelCommands.of(boost(b744) + ["ovrd_2_fwd", "ovrd_2_aft", "ovrd_3_fwd", "ovrd_3_aft"], XF)
    before = fs.tank_kg
    fs.step(1.0, [1.0] * 4, cmd)
    d = dict(zip(b744.tank_names, drawn(fs, before)))
    assert d["main_2"] == pytest.approx(2.0) and d["main_3"] == pytest.approx(2.0) and d["main_1"] == 0.0


def test_a_single_centre_pump_overrides_neither_override_pumps_nor_a_boost_pair(b744):
    fs = system(b744, 150000)
    cmd = FuelCommands.of(boost(b744) + ["ctr_l", "ovrd_2_fwd", "ovrd_2_aft", "ovrd_3_fwd", "ovrd_3_aft"], XF)
    settle(fs, cmd)
    before = fs.tank_kg
    fs.step(1.0, [1.0] * 4, cmd)
    d = dict(zip(b744.tank_names, drawn(fs, before)))
    assert d["center"] == 0.0 and d["main_2"] == pytest.approx(2.0)
    # single CWT pump against boost pairs only (xfeed 1 open): main 1's pair feeds engine 1
    cmd = FuelCommands.of(boost(b744) + ["ctr_l"], ["xfeed_1"])
    settle(fs, cmd)
    before = fs.tank_kg
    fs.step(1.0, [1.0, 0.0, 0.0, 0.0], cmd)
    d = dict(zip(b744.tank_names, drawn(fs, before)))
    assert d["main_1"] == pytest.approx(1.0) and d["center"] == 0.0
    # ... but with main 1's aft pump off the single CWT pump beats the single boost pump
    cmd = FuelCommands.of([p for p in boost(b744) if p != "main_1_aft"] + ["ctr_l"], ["xfeed_1"])
    before = fs.tank_kg
    fs.step(1.0, [1.0, 0.0, 0.0, 0.0], cmd)
    d = dict(zip(b744.tank_names, drawn(fs, before)))
    assert d["center"] == pytest.approx(1.0) and d["main_1"] == 0.0


def test_takeoff_configuration_centre_feeds_1_and_4_mains_feed_2_and_3(b744):
    fs = system(b744, 150000)
    cmd = FuelCommands.of(boost(b744) + ["ctr_l", "ctr_r"], ["xfeed_1", "xfeed_4"])
    settle(fs, cmd)
    before = fs.tank_kg
    fs.step(1.0, [3.0] * 4, cmd)
    d = dict(zip(b744.tank_names, drawn(fs, before)))
    assert d["center"] == pytest.approx(6.0) and d["main_2"] == pytest.approx(3.0) and d["main_1"] == 0.0


def test_suction_feed_from_the_own_tank_and_a_dry_tank_gives_zero(b744):
    fs = system(b744, {"main_1": 50.0, "main_2": 20000.0, "main_3": 20000.0, "main_4": 10000.0})
    out = fs.step(1.0, [1.0] * 4, FuelCommands())           # no pump, xfeeds closed
    assert out == pytest.approx([1.0] * 4) and fs.suction == [True] * 4
    for _ in range(60):
        out = fs.step(1.0, [1.0] * 4, FuelCommands())
    assert out[0] == 0.0 and out[1:] == pytest.approx([1.0] * 3)   # engine 1's tank ran dry
    assert fs.tank_kg[b744.tank_index["main_1"]] == 0.0
    # a pump that uncovers stops: override pumps of main 2 leave the 3,200 kg standpipe
    fs = system(b744, {"main_2": 3300.0, "main_1": 5000.0})
    cmd = FuelCommands.of(["ovrd_2_fwd", "ovrd_2_aft"], XF)
    settle(fs, cmd)
    for _ in range(200):
        fs.step(1.0, [1.0, 0, 0, 0], cmd)
    assert fs.tank_kg[b744.tank_index["main_2"]] == pytest.approx(3200.0)
    assert fs.pump_low_pressure()[b744.pump_index["ovrd_2_fwd"]]
    assert fs.suction[0]                                     # engine 1 now on its own tank


def test_a_failed_pump_makes_no_pressure(b744):
    fs = system(b744, 100000)
    cmd = FuelCommands.of(["main_1_fwd", "main_1_aft"], [])
    fs.step(0.2, [1, 0, 0, 0], cmd)
    assert not fs.suction[0]
    fs.apply_failure(F("pump_failure", pump="main_1_fwd"))
    fs.apply_failure(F("pump_failure", pump="main_1_aft"))
    fs.step(0.2, [1, 0, 0, 0], cmd)
    assert fs.suction[0] and fs.pump_low_pressure()[0]
    fs.clear_failure(F("pump_failure", pump="main_1_aft"))
    fs.step(0.2, [1, 0, 0, 0], cmd)
    assert not fs.suction[0]
    with pytest.raises(ValueError, match="no such pump"):
        fs.apply_failure(F("pump_failure", pump="main_9"))


# ============================================================================ valves
def test_valve_travel_passes_fuel_from_half_open_and_switches_at_the_ends(b744):
    fs = system(b744, {"main_1": 10000.0, "center": 20000.0})
    cmd = FuelCommands.of(["ctr_l", "ctr_r"], ["xfeed_1"])
    travel = b744.valves[b744.valve_index["xfeed_1"]].travel_s      # 4 s: passes from 2 s
    t, dt = 0.0, 0.1
    while t < travel / 2 - 0.15:
        fs.step(dt, [1, 0, 0, 0], cmd)
        t += dt
    assert fs.suction[0]                                  # just under half open: not yet
    for _ in range(3):
        fs.step(dt, [1, 0, 0, 0], cmd)
    assert not fs.suction[0]                              # just over: centre fuel flows
    op, cl = fs.valve_switches()
    assert not op[0] and not cl[0]                        # in transit
    settle(fs, cmd, 2.5, (1, 0, 0, 0), 0.1)
    assert fs.valve_switches()[0][0]


def test_a_stuck_valve_stays(b744):
    fs = system(b744, 100000)
    fs.apply_failure(F("valve_stuck", valve="xfeed_2", position="closed"))
    settle(fs, FuelCommands.of([], XF))
    assert not fs.valve_open("xfeed_2") and fs.valve_open("xfeed_1")
    fs.clear_failure(F("valve_stuck", valve="xfeed_2"))
    settle(fs, FuelCommands.of([], XF))
    assert fs.valve_open("xfeed_2")


# ============================================================================ transfers, jettison, leaks
def test_reserve_gravity_transfer_and_the_main_1_4_standpipe(b744):
    fs = system(b744, {"reserve_2": 3000.0, "main_2": 10000.0, "main_1": 5000.0})
    cmd = FuelCommands.of([], ["res_2a", "res_2b", "main_xfr_1"])
    settle(fs, cmd)
    before = fs.tank_kg
    fs.step(10.0, [0] * 4, cmd)
    d = dict(zip(b744.tank_names, drawn(fs, before)))
    assert d["reserve_2"] == pytest.approx(30.0) and d["main_1"] == pytest.approx(20.0)
    assert d["main_2"] == pytest.approx(-50.0)
    for _ in range(200):
        fs.step(10.0, [0] * 4, cmd)
    assert fs.tank_kg[b744.tank_index["main_1"]] == pytest.approx(3200.0)   # stops at the standpipe
    assert fs.tank_kg[b744.tank_index["reserve_2"]] == 0.0


def test_stabiliser_transfer_needs_its_valve_and_room(b744):
    fs = system(b744, {"stabilizer": 5000.0, "center": 1000.0})
    fs.step(10.0, [0] * 4, FuelCommands.of(["stab_l", "stab_r"], []))
    assert fs.tank_kg[b744.tank_index["stabilizer"]] == 5000.0          # valve closed
    cmd = FuelCommands.of(["stab_l", "stab_r"], ["stab_xfr"])
    settle(fs, cmd)
    before = fs.tank_kg
    fs.step(10.0, [0] * 4, cmd)
    assert dict(zip(b744.tank_names, drawn(fs, before)))["stabilizer"] == pytest.approx(50.0)
    full = system(b744, {"stabilizer": 5000.0, "center": fs.capacity[b744.tank_index["center"]]})
    settle(full, cmd)
    assert full.tank_kg[b744.tank_index["stabilizer"]] == 5000.0


def test_jettison_rate_is_limited_by_the_open_nozzles(b744):
    fs = system(b744, 150000)
    pumps = ["ctr_l", "ctr_r", "ovrd_2_fwd", "ovrd_2_aft", "ovrd_3_fwd", "ovrd_3_aft"]
    valves = ["jett_ctr", "jett_main_2", "jett_main_3", "nozzle_l", "nozzle_r"]
    settle(fs, FuelCommands.of(pumps, valves))
    assert fs.jettison_rate == pytest.approx(40.0)          # two nozzles at 20 kg/s
    settle(fs, FuelCommands.of(pumps, valves[:-1]))
    assert fs.jettison_rate == pytest.approx(20.0)
    before = fs.fuel_kg
    fs.step(1.0, [0] * 4, FuelCommands.of(pumps, valves[:-1]))
    assert before - fs.fuel_kg == pytest.approx(20.0) and fs.removed_last_kg == pytest.approx(20.0)
    settle(fs, FuelCommands.of([], valves))                 # no pump: nothing goes
    assert fs.jettison_rate == 0.0


def test_a_leak_drains_its_tank(b744):
    fs = system(b744, 100000)
    fs.apply_failure(F("leak", tank="main_2", rate_kg_min=60))
    m2 = fs.tank_kg[b744.tank_index["main_2"]]
    for _ in range(600):
        fs.step(1.0, [0] * 4, FuelCommands())
    assert m2 - fs.tank_kg[b744.tank_index["main_2"]] == pytest.approx(600.0)
    assert fs.leaked_kg == pytest.approx(600.0)
    fs.clear_failure(F("leak", tank="main_2"))
    fs.step(1.0, [0] * 4, FuelCommands())
    assert fs.leaked_kg == pytest.approx(600.0)


def test_mass_is_conserved_under_random_commands(b744, a343):
    for layout in (b744, a343):
        rng = random.Random(7)
        fs = system(layout, 0.6 * sum(FuelSystem(layout).capacity))
        fs.apply_failure(F("leak", tank=layout.tank_names[1], rate_kg_s=0.3))
        start = fs.fuel_kg
        for k in range(3000):
            if k % 50 == 0:
                cmd = FuelCommands.of([p.name for p in layout.pumps if rng.random() < 0.5],
                                      [v.name for v in layout.valves if rng.random() < 0.5])
            fs.step(0.5, [rng.uniform(0, 2) for _ in layout.engines], cmd)
            assert all(0.0 <= m <= c + 1e-6 for m, c in zip(fs.tank_kg, fs.capacity))
        gone = sum(fs.burned_kg) + fs.jettisoned_kg + fs.leaked_kg
        assert start - fs.fuel_kg == pytest.approx(gone, abs=1e-6)


def test_demand_and_dt_are_checked(b744):
    fs = system(b744, 1000)
    with pytest.raises(ValueError, match="4 engines"):
        fs.step(1.0, [1.0] * 3)
    with pytest.raises(ValueError, match="dt"):
        fs.step(0.0, [1.0] * 4)
    with pytest.raises(ValueError, match=">= 0"):
        fs.step(1.0, [1.0, -1.0, 0, 0])
    with pytest.raises(KeyError, match="no pump"):
        fs.command(FuelCommands.of(["fan"]))


# ============================================================================ CG and sensors
def test_cg_against_a_hand_computed_moment(b744):
    fs = system(b744, {"center": 20000.0, "stabilizer": 5000.0})
    zfw, zcg = 230000.0, 0.25
    x = (zfw * (b744.lemac_m + 0.25 * b744.mac_m) + 20000.0 * 31.53 + 5000.0 * 62.53) / 255000.0
    assert fs.cg_arm_m(zfw, zcg) == pytest.approx(x)
    assert fs.cg_mac(zfw, zcg) == pytest.approx((x - 34.0335) / 8.326)


def test_probes_without_errors_read_the_truth_and_with_errors_are_seeded(b744):
    exact = system(b744, 120000)
    ch = exact.probe_readings()
    assert len(ch) == len(probe_channel_fields()) == 16
    n = len(b744.tanks)
    for i, t in enumerate(b744.tanks):
        assert ch[i] * exact.density == pytest.approx(exact.tank_kg[i])
        assert ch[8 + i] == (pytest.approx(exact.density) if t.densitometer and exact.tank_kg[i] > 0 else 0.0)
    assert exact.legacy_probe_readings()[:n] == pytest.approx(exact.tank_kg)
    a, b, c = (system(b744, 120000, seed=s, errors=True) for s in (3, 3, 4))
    assert a.probe_readings() == b.probe_readings() != c.probe_readings()


def test_probe_error_statistics_match_the_specification(b744):
    s = b744.sensors
    scales, dens = [], []
    for seed in range(300):
        fs = FuelSystem(b744, seed=seed)
        scales += fs._probe_scale
        dens += fs._dens_bias
    sd = lambda v: math.sqrt(sum(x * x for x in v) / len(v))          # noqa: E731
    assert sd(scales) == pytest.approx(s.probe_scale_sigma, rel=0.1)
    assert sd(dens) == pytest.approx(s.densitometer_bias_sigma, rel=0.1)


def test_densitometer_uncovered_below_its_fill(b744):
    cap = FuelSystem(b744).capacity[b744.tank_index["center"]]
    lo = system(b744, {"center": 0.029 * cap})
    hi = system(b744, {"center": 0.031 * cap})
    i = 8 + b744.tank_index["center"]
    assert lo.probe_readings()[i] == 0.0 and hi.probe_readings()[i] > 0.0


def test_float_switch_trips_at_its_level_with_hysteresis(b744):
    fs = system(b744, {"main_1": 705.0})             # level 700 kg, no errors
    i = b744.tank_index["main_1"]
    assert not fs.low_level_dry()[i]
    fs.load({"main_1": 699.0})
    assert fs.low_level_dry()[i]
    fs.load({"main_1": 715.0})                       # inside the 20 kg hysteresis: still dry
    assert fs.low_level_dry()[i]
    fs.load({"main_1": 721.0})
    assert not fs.low_level_dry()[i]


def test_discrete_words_carry_the_switches(b744):
    fs = system(b744, 100000)
    settle(fs, FuelCommands.of(["main_1_fwd"], ["xfeed_1"]))
    d = fs.discretes()
    assert not d["fuel_pump_pressure"]["low_pressure"] & 1 and d["fuel_pump_pressure"]["low_pressure"] & 2
    assert d["fuel_valves_open"]["open"] == 1 and not d["fuel_valves_closed"]["closed"] & 1
    assert d["fuel_valves_closed"]["closed"] & 2
