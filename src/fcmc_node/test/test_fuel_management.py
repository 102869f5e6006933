"""FCMC logic: whole-flight fuel sequences (747-400, A340-300) in a closed loop with the
fuel system model, FQIS accuracy over several seeds, leak detection, the alert thresholds
just inside and just outside, jettison, and the schedule's validation."""
import math

import pytest
import yaml
from fuel_loop import fcmc_inputs, run_flight

from avionics_common.fuel_layout import FuelLayoutError
from fcmc_node.fuel_management import (
    SCHEDULE_DIR,
    FcmcInputs,
    FlightState,
    FuelManagement,
    ScheduleError,
    _lerp_table,
    build_schedule,
    load_layout,
    load_schedule,
)
from flight_model.fuel_system import FuelSystem

DEG = math.pi / 180


@pytest.fixture(scope="module")
def b744():
    lay = load_layout("b744")
    return lay, load_schedule("b744", lay)


@pytest.fixture(scope="module")
def a343():
    lay = load_layout("a343")
    return lay, load_schedule("a343", lay)


def series(tr, name, layout):
    i = layout.tank_index[name]
    return [row[i] for row in tr.true_tanks]


def first(ts, cond):
    return next((t for t, c in zip(ts, cond) if c), None)


# ============================================================================ whole flights
@pytest.fixture(scope="module")
def flight_744():
    return run_flight("b744", 168_000, seed=1, dt=1.0, record_s=60)


@pytest.fixture(scope="module")
def flight_343():
    return run_flight("a343", 75_000, seed=5, dt=1.0, record_s=60)


def test_747_tanks_empty_in_the_published_order(flight_744, b744):
    lay, _ = b744
    tr = flight_744
    cap = dict(zip(lay.tank_names, FuelSystem(lay).capacity))
    t = tr.t
    ctr, m1, m2, m3, m4 = (series(tr, n, lay) for n in ("center", "main_1", "main_2", "main_3", "main_4"))
    res2, stab = series(tr, "reserve_2", lay), series(tr, "stabilizer", lay)
    ctr_off = first(t, ["ctr_l" not in c.pumps_on for c in tr.commands])          # FUEL LOW CTR -> CTR OFF
    hst_empty = first(t, [s <= 50.0 for s in stab])
    res_open = first(t, ["res_2a" in c.valves_open for c in tr.commands])
    t2e = first(t, ["xfeed_1" not in c.valves_open for c in tr.commands[30:]] and
                [tt > 3600 and "xfeed_1" not in c.valves_open for tt, c in zip(t, tr.commands)])
    assert None not in (ctr_off, hst_empty, res_open, t2e)
    # 1. centre tank first: mains 2/3 only feed engines 2/3 until the flaps are up
    k_off = t.index(ctr_off)
    assert ctr[k_off] <= 1400.0
    assert min(m2[:k_off]) > 0.97 * cap["main_2"] and min(m3[:k_off]) > 0.97 * cap["main_3"]
    # 2. the stabiliser tank empties into the centre tank while the centre tank still feeds
    assert hst_empty < ctr_off and max(stab) > 8000.0
    # 3. then mains 2/3 feed all engines down to the reserve-transfer level
    k_res = t.index(res_open)
    assert m2[k_res] <= 18_200.0 + 200.0 and res_open > ctr_off
    assert min(res2[:k_res]) > 0.99 * cap["reserve_2"]
    # 4. reserves empty into mains 2/3 before tank-to-engine
    k_t2e = t.index(t2e)
    assert res2[k_t2e] < 1.0 and t2e > res_open
    # 5. tank-to-engine when main 2 is down to main 1; mains 1/4 untouched until then
    assert abs(m2[k_t2e] - m1[k_t2e]) < 300.0
    assert min(m1[:k_t2e]) > 0.995 * cap["main_1"] and min(m4[:k_t2e]) > 0.995 * cap["main_4"]
    assert "ovrd_2_fwd" not in tr.commands[k_t2e + 2].pumps_on
    # after it every main feeds its own engine: all four fall together
    k_end = len(t) - 1
    drops = [m[k_t2e] - m[k_end] for m in (m1, m2, m3, m4)]
    assert min(drops) > 0.8 * max(drops) > 1000.0
    # every engine was fed all the way, and no alert was raised
    assert all(min(d) > 0.0 for d in tr.delivered)
    for r in tr.fcmc:
        a = r.alerts
        assert not (a.leak or a.qty_low or a.any_imbalance or a.xfeed_config or any(a.press_eng)
                    or any(a.pump_disagree) or any(a.valve_disagree)), (r, a)


def test_a340_trim_tank_moves_the_cg_aft_in_cruise_and_empties_before_the_approach(flight_343, a343):
    lay, sch = a343
    tr = flight_343
    ph = tr.phase
    trim = series(tr, "trim", lay)
    ctr, inner_l, outer_l = series(tr, "center", lay), series(tr, "inner_left", lay), series(tr, "outer_left", lay)
    assert "cruise" in ph
    k_desc = ph.index("descent")
    k_app = ph.index("approach")
    assert trim[0] == 0.0 and max(trim[:k_desc]) > 3000.0
    k_max = trim.index(max(trim))
    cg = tr.true_cg
    target = [_lerp_table(sch.cg_target_mac, 170_000.0 + fob) for fob in tr.true_fob]
    # the aft transfer moves the CG aft to the weight-dependent target ...
    assert cg[k_max] - cg[0] > 0.04 and cg[k_max] == pytest.approx(target[k_max], abs=0.01)
    # ... and the forward transfers hold it there (never more than 0.3 %MAC aft of it)
    assert all(c <= tg + 0.003 for c, tg in zip(cg[k_max:k_desc], target[k_max:k_desc]))
    # ... only above FL255 (the CG-control window)
    k_first = first(range(len(trim)), [m > 10.0 for m in trim])
    assert ph[k_first] in ("climb", "cruise") and tr.fcmc[k_first].cg_control_active
    assert tr.fcmc[k_first].cg_control_active and not tr.fcmc[k_first - 5].cg_control_active
    # the trim tank's fuel goes forward and it is empty before the top of descent
    assert trim[k_desc] <= sch.sequence["trim_empty_kg"] + 1.0 and trim[k_app] <= trim[k_desc]
    assert not tr.fcmc[k_desc].cg_control_active
    # centre tank first (it tops up the inners), outer tanks last
    k_ctr_empty = first(range(len(ctr)), [c < 100.0 for c in ctr])
    assert k_ctr_empty is not None and min(inner_l[:k_ctr_empty]) > 0.85 * FuelSystem(lay).capacity[1]
    k_outer = first(range(len(outer_l)), [o < outer_l[0] - 10.0 for o in outer_l])
    assert k_outer is not None and k_outer > k_ctr_empty and inner_l[k_outer] <= 4000.0 + 300.0
    assert all(min(d) > 0.0 for d in tr.delivered)


def accuracy(tr, layout):
    caps = FuelSystem(layout).capacity
    worst = {"fob": 0.0, "cg": 0.0, "tank": 0.0}
    for fob, cg, tanks, r in zip(tr.true_fob, tr.true_cg, tr.true_tanks, tr.fcmc):
        worst["fob"] = max(worst["fob"], abs(r.fob_kg - fob) / fob)
        worst["cg"] = max(worst["cg"], abs(r.cg_mac - cg))
        worst["tank"] = max(worst["tank"], max(abs(a - b) / c for a, b, c in zip(r.tank_kg, tanks, caps)))
    return worst


@pytest.mark.parametrize("aircraft,fuel,seed", [("b744", 100_000, 2), ("b744", 100_000, 3), ("b744", 60_000, 4),
                                                ("a343", 60_000, 2), ("a343", 40_000, 3)])
def test_fqis_accuracy_and_no_false_leak_alarm_with_probe_errors(aircraft, fuel, seed):
    tr = run_flight(aircraft, fuel, seed=seed, dt=1.0, record_s=30)
    w = accuracy(tr, load_layout(aircraft))
    assert w["fob"] < 0.005 and w["cg"] < 0.003 and w["tank"] < 0.01, w
    assert tr.leak_first_s is None
    assert not any(r.alerts.any_imbalance or r.alerts.qty_low for r in tr.fcmc)


def test_whole_flight_accuracy_on_the_long_747_flight(flight_744, b744):
    w = accuracy(flight_744, b744[0])
    assert w["fob"] < 0.005 and w["cg"] < 0.003 and w["tank"] < 0.01, w


@pytest.mark.parametrize("start_s,seed", [(1500.0, 6), (4 * 3600.0, 7)])
def test_a_60_kg_per_min_leak_in_main_2_raises_fuel_leak_within_15_min(start_s, seed):
    tr = run_flight("b744", 120_000, seed=seed, dt=1.0, record_s=30, leak=("main_2", 1.0, start_s),
                    max_s=start_s + 16 * 60)
    assert tr.leak_first_s is not None and start_s < tr.leak_first_s <= start_s + 15 * 60
    assert not any(r.alerts.leak for tt, r in zip(tr.t, tr.fcmc) if tt < start_s)


# ============================================================================ the leak monitor's two tests
def constant_inputs(layout, tanks, ff=0.001, **kw):
    return FcmcInputs(probe_mass_kg=list(tanks), fuel_flow_kg_s=[ff] * len(layout.engines), zfw_kg=200_000.0,
                      flight=FlightState(False, 0.0, 10_000.0, 0.0, None), **kw)


def run_leak(layout, schedule, rate_kg_s, seconds):
    fm = FuelManagement(layout, schedule)
    tanks = FuelSystem(layout).distribution(0.5 * sum(FuelSystem(layout).capacity))
    k = layout.tank_index[layout.engines[1].tank]
    first_t = None
    for s in range(int(seconds)):
        if s >= 200:                                       # after the monitor has latched
            tanks[k] -= rate_kg_s
        r = fm.step(1.0, constant_inputs(layout, tanks))
        if r.alerts.leak and first_t is None:
            first_t = s - 200
    return first_t, fm.leak


def test_window_test_catches_a_fast_leak_and_cumulative_test_a_slow_one(b744):
    lay, sch = b744
    spec = sch.leak
    lag = sch.fob_filter_s           # FOB + fuel used is smoothed: a ramp shows this much later
    # 1 kg/s: window growth reaches floor + 5 sigma x moved after ~155 s, then persistence
    t_fast, _ = run_leak(lay, sch, 1.0, 900)
    assert 150 + lag + spec.persistence_s < t_fast < 170 + lag + spec.persistence_s
    # 0.2 kg/s: at most 120 kg per 10-min window (under the 150 kg floor): only the cumulative
    # test (300 kg + 5 sigma x moved) sees it, after about 1,500 s
    t_slow, mon = run_leak(lay, sch, 0.2, 2400)
    assert t_slow is not None and 1500 + lag + spec.persistence_s < t_slow < 1600 + lag + spec.persistence_s
    # just under the window floor and never above the cumulative one: no alarm
    t_none, _ = run_leak(lay, sch, 0.2, 1450 + 200)
    assert t_none is None


# ============================================================================ thresholds
def settle(fm, layout, masses, seconds=200.0, **kw):
    tanks = FuelSystem(layout).distribution(0)
    for n, m in masses.items():
        tanks[layout.tank_index[n]] = m
    r = None
    for _ in range(int(seconds)):
        r = fm.step(1.0, constant_inputs(layout, tanks, **kw))
    return r


MAINS = {"main_1": 10_000.0, "main_2": 10_000.0, "main_3": 10_000.0, "main_4": 10_000.0}


@pytest.mark.parametrize("a,b,set_kg,name", [("main_1", "main_4", 1360.0, "imbal_1_4"),
                                             ("main_2", "main_3", 2720.0, "imbal_2_3")])
def test_imbalance_just_inside_and_outside_with_its_hysteresis(b744, a, b, set_kg, name):
    lay, sch = b744
    fm = FuelManagement(lay, sch)
    r = settle(fm, lay, {**MAINS, b: 10_000.0 - set_kg + 1.0})
    assert not r.alerts.imbalance[name]
    r = settle(fm, lay, {**MAINS, b: 10_000.0 - set_kg - 1.0})
    assert r.alerts.imbalance[name]
    r = settle(fm, lay, {**MAINS, b: 10_000.0 - 451.0})      # clears below 450 kg only
    assert r.alerts.imbalance[name]
    r = settle(fm, lay, {**MAINS, b: 10_000.0 - 449.0})
    assert not r.alerts.imbalance[name]


def test_inboard_outboard_imbalance_only_after_tank_to_engine(b744):
    lay, sch = b744
    fm = FuelManagement(lay, sch)
    uneven = {"main_1": 9000.0, "main_4": 9000.0, "main_2": 10_400.0, "main_3": 10_400.0}   # 2,800 kg
    assert not settle(fm, lay, uneven).alerts.imbalance["imbalance"]
    fm.sequencer.tank_to_engine = True
    assert settle(fm, lay, uneven).alerts.imbalance["imbalance"]


def test_fuel_qty_low_at_900_kg(b744):
    lay, sch = b744
    fm = FuelManagement(lay, sch)
    assert not settle(fm, lay, {**MAINS, "main_3": 900.5}).alerts.qty_low
    assert settle(fm, lay, {**MAINS, "main_3": 899.5}).alerts.qty_low
    assert settle(fm, lay, {**MAINS, "main_3": 999.0}).alerts.qty_low      # clears above 1,000 kg
    assert not settle(fm, lay, {**MAINS, "main_3": 1001.0}).alerts.qty_low


def test_float_switches_raise_qty_low_independently_of_the_probes(b744):
    lay, sch = b744
    dry = [i == lay.tank_index["main_1"] for i in range(len(lay.tanks))]
    fm = FuelManagement(lay, sch)
    assert not settle(fm, lay, MAINS, seconds=29, low_level_dry=dry).alerts.qty_low
    fm = FuelManagement(lay, sch)
    assert settle(fm, lay, MAINS, seconds=31, low_level_dry=dry).alerts.qty_low


def closed_loop(layout, schedule, fuel, seconds, flight, demand=0.8, failures=(), dt=0.2):
    fs = FuelSystem(layout, seed=1)
    fs.load_total(fuel)
    for f in failures:
        fs.apply_failure(f)
    fm = FuelManagement(layout, schedule)
    delivered = [0.0] * len(layout.engines)
    out = []
    t = 0.0
    while t < seconds - 1e-9:
        r = fm.step(dt, fcmc_inputs(fs, delivered, 230_000.0, 0.25, flight))
        delivered = fs.step(dt, [demand] * len(layout.engines), r.commands)
        t += dt
        out.append((t, r))
    return fs, fm, out


class Fail:
    def __init__(self, kind, **params):
        self.unit, self.kind, self.params = "fsib_1", kind, params


CRUISE = FlightState(False, 0.0, 10_000.0, 2.5 * DEG, None)


def first_alert(out, pick):
    return next((t for t, r in out if pick(r.alerts)), None)


def test_valve_disagreement_after_travel_plus_margin(b744):
    lay, sch = b744
    _, _, out = closed_loop(lay, sch, 100_000, 30.0, CRUISE,
                            failures=[Fail("valve_stuck", valve="xfeed_2", position="closed")])
    t = first_alert(out, lambda a: a.valve_disagree[lay.valve_index["xfeed_2"]])
    travel = lay.valves[lay.valve_index["xfeed_2"]].travel_s
    assert t is not None and travel + sch.alerts.valve_disagree_margin_s <= t <= travel + sch.alerts.valve_disagree_margin_s + 0.5
    assert not any(a for i, a in enumerate(out[-1][1].alerts.valve_disagree) if i != lay.valve_index["xfeed_2"])
    # X FEED CONFIG: xfeed 2 closed with the flaps up, after its persistence
    tx = first_alert(out, lambda a: a.xfeed_config)
    assert tx is not None and sch.alerts.xfeed_config.persistence_s <= tx <= sch.alerts.xfeed_config.persistence_s + 0.5


def test_pump_disagreement_and_fuel_press_eng(b744):
    lay, sch = b744
    fails = [Fail("pump_failure", pump="main_1_fwd"), Fail("pump_failure", pump="main_1_aft"),
             Fail("valve_stuck", valve="xfeed_1", position="closed")]
    _, _, out = closed_loop(lay, sch, 100_000, 20.0, CRUISE, failures=fails)
    tp = first_alert(out, lambda a: a.pump_disagree[lay.pump_index["main_1_fwd"]])
    assert tp is not None and sch.alerts.pump_disagree_s <= tp <= sch.alerts.pump_disagree_s + 0.5
    te = first_alert(out, lambda a: a.press_eng[0])
    assert te is not None and te <= sch.alerts.press_eng_persistence_s + 0.5
    assert not any(out[-1][1].alerts.press_eng[1:])
    # with the crossfeed open (after its travel) the manifold's pumps reach engine 1: no FUEL PRESS ENG 1
    _, _, out = closed_loop(lay, sch, 100_000, 20.0, CRUISE, failures=fails[:2])
    assert not any(r.alerts.press_eng[0] for t, r in out if t > 6.0) and out[-1][1].alerts.pump_disagree[0]


def test_jettison_to_the_fuel_to_remain_with_time_to_go(b744):
    lay, sch = b744
    fs = FuelSystem(lay, seed=2)
    fs.load_total(165_000)
    fm = FuelManagement(lay, sch)
    ftr = 120_000.0
    delivered = [0.0] * 4
    dt, t = 0.2, 0.0
    ttg_start = ttg_refined = None
    t_start = t_end = None
    while t < 3600:
        if t_start is None and t >= 60.0:
            fm.select_jettison(ftr)
            t_start = t
        r = fm.step(dt, fcmc_inputs(fs, delivered, 230_000.0, 0.25, CRUISE))
        delivered = fs.step(dt, [0.8] * 4, r.commands)
        t += dt
        if t_start is not None and ttg_start is None and r.jettison_time_to_go_s:
            ttg_start = (t, r.jettison_time_to_go_s)
        if t_start is not None and ttg_refined is None and t - t_start > sch.jettison.time_refine_s + 30:
            ttg_refined = (t, r.jettison_time_to_go_s)
        if t_start is not None and not r.jettison_active and t_end is None:
            t_end = t
        m2, m3 = (fs.tank_kg[lay.tank_index[n]] for n in ("main_2", "main_3"))
        assert abs(m2 - m3) < sch.jettison.main_balance_kg + 200.0
        assert not r.alerts.leak
        if t_end is not None and t > t_end + 30:
            break
    assert t_end is not None
    assert ftr - 500.0 < fs.fuel_kg < ftr + 50.0               # stops at the fuel to remain
    assert fs.jettisoned_kg > 40_000.0
    actual = t_end - ttg_start[0]
    assert ttg_start[1] == pytest.approx(actual, rel=0.15)    # the predetermined rate
    assert ttg_refined[1] == pytest.approx(t_end - ttg_refined[0], rel=0.05)   # the measured rate
    assert fs.jettison_rate == 0.0 and not fs.valve_open("nozzle_l")
    assert not r.alerts.jettison_system


# ============================================================================ schedule data
def sched_doc(t="b744"):
    return yaml.safe_load((SCHEDULE_DIR / f"{t}.yaml").read_text())


def test_schedule_errors_name_the_key(b744):
    lay, _ = b744
    d = sched_doc()
    d["sequence"]["ctr_low_climb_kgs"] = 1
    with pytest.raises(FuelLayoutError, match="schedule.sequence.ctr_low_climb_kgs: unknown key"):
        build_schedule(d, lay, "b744.yaml")
    d = sched_doc()
    d["alerts"]["qty_low"]["tanks"] = ["main_9"]
    with pytest.raises(ScheduleError, match="no tank 'main_9'"):
        build_schedule(d, lay, "b744.yaml")
    d = sched_doc()
    d["alerts"]["imbalance"][0]["clear_kg"] = 2000
    with pytest.raises(FuelLayoutError, match="clear_kg = 2000: must be below set_kg"):
        build_schedule(d, lay, "b744.yaml")
    with pytest.raises(ScheduleError, match="drives tank"):
        build_schedule(sched_doc(), load_layout("a343"), "b744.yaml")


def test_the_schedule_must_fit_the_layout(b744, a343):
    with pytest.raises(ScheduleError):
        FuelManagement(a343[0], b744[1])


@pytest.mark.parametrize("aircraft,load,ff,pair", [
    ("b744", {"main_1": 9000.0, "main_2": 8000.0, "main_3": 8000.0, "main_4": 7500.0}, 0.7, ("main_1", "main_4")),
    ("a343", {"inner_left": 15000.0, "inner_right": 11500.0, "outer_left": 2865.0, "outer_right": 2865.0}, 0.45,
     ("inner_left", "inner_right"))])
def test_crossfeed_management_balances_an_imbalance(aircraft, load, ff, pair):
    lay = load_layout(aircraft)
    sch = load_schedule(aircraft, lay)
    fs = FuelSystem(lay, seed=1)
    fs.load(load)
    fm = FuelManagement(lay, sch)
    if aircraft == "b744":
        fm.sequencer.tank_to_engine, fm.sequencer.ctr_on = True, False      # each main feeds its own engine
    name = sch.alerts.imbalances[0].name
    clear = sch.alerts.imbalances[0].clear_kg
    delivered, seen, t_clear = [0.0] * 4, False, None
    for k in range(int(3600 / 0.5)):
        r = fm.step(0.5, fcmc_inputs(fs, delivered, 200_000.0, 0.25, CRUISE))
        if r.alerts.imbalance[name]:
            seen = True
            light = min(pair, key=lambda n: fs.tank_kg[lay.tank_index[n]])
            assert not any(p in r.commands.pumps_on for p in (q.name for q in lay.pumps if q.tank == light and q.feeds))
        elif seen and t_clear is None:
            t_clear = k * 0.5
        delivered = fs.step(0.5, [ff] * 4, r.commands)
        assert min(delivered) == pytest.approx(ff)
    a, b = (fs.tank_kg[lay.tank_index[n]] for n in pair)
    assert seen and t_clear is not None and abs(a - b) < clear + 50.0
    assert not fm.balancing
