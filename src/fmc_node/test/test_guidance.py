"""LNAV flown on the test bed against a simple kinematic aircraft (it banks to the FMC's roll
command 121 through a roll lag and turns at g tan(bank) / V; its position goes back to the
FMC through scripted IRS words), and the VNAV targets, phases, ratings and the descent path."""
import math

import pytest
from geographiclib.geodesic import Geodesic

from avionics_bus.testbed import TestBed
from avionics_ros.params import FlightParams
from fmc_node import guidance as gd
from fmc_node.core import FmcCore
from fmc_node.flightplan import FT, KT, NM, direct, inverse
from fmc_node.guidance import VnavContext, nominal_bank, turn_anticipation, turn_radius
from fmc_node.testing import adc_words, irs_words

G = 9.80665
GEOD = Geodesic.WGS84
R_MEAN = 6371008.8


def test_turn_radius_is_eq_3_65():
    # 250 kt at 25 deg: R = GS^2 / (g tan 25) = 2.91 nm
    v = 250 * KT
    assert turn_radius(v, math.radians(25)) == pytest.approx(v * v / (G * math.tan(math.radians(25))))
    assert turn_radius(v, math.radians(25)) / NM == pytest.approx(1.96, abs=0.02)
    assert turn_anticipation(v, math.radians(25), math.radians(90)) == pytest.approx(turn_radius(v, math.radians(25)))
    assert nominal_bank(10000 * FT) == pytest.approx(math.radians(20))
    assert nominal_bank(30000 * FT) == pytest.approx(math.radians(15))


class Kinematic:
    """A point-mass aircraft: roll follows the command (1 s lag, 5 deg/s), coordinated turn."""

    def __init__(self, lat, lon, track_deg, v, h):
        self.lat, self.lon, self.trk, self.v, self.h = lat, lon, math.radians(track_deg), v, h
        self.phi = 0.0
        self.t = 0.0

    def advance(self, t, cmd):
        dt = t - self.t
        if dt <= 0:
            return
        self.t = t
        cmd = cmd or 0.0
        want = self.phi + (cmd - self.phi) * min(1.0, dt / 1.0)
        rate = math.radians(5.0) * dt
        self.phi = max(self.phi - rate, min(self.phi + rate, want))
        self.trk = (self.trk + G * math.tan(self.phi) / self.v * dt) % (2 * math.pi)
        la = math.radians(self.lat)
        e2 = 6.69437999014e-3
        w = 1 - e2 * math.sin(la) ** 2
        n = 6378137.0 / math.sqrt(w)
        m = n * (1 - e2) / w
        self.lat += math.degrees(self.v * math.cos(self.trk) * dt / (m + self.h))
        self.lon += math.degrees(self.v * math.sin(self.trk) * dt / ((n + self.h) * math.cos(la)))

    def words(self):
        return irs_words(math.radians(self.lat), math.radians(self.lon), self.v, self.trk)


def lnav_bed(route, first_active, offset_nm, hp, v):
    core = FmcCore("fmc_l", FlightParams(route=route, cruise_altitude_ft=hp / FT))
    plan = core.plan.with_active(first_active)
    core.plan = plan
    core.lnav.set_plan(plan, None)
    core.vnav.phase = gd.PHASE_CRUISE
    a, b = plan.waypoints[first_active - 1], plan.waypoints[first_active]
    _, az, _ = inverse(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg)
    lat0, lon0 = direct(a.lat_deg, a.lon_deg, az, 5 * NM)
    lat0, lon0 = direct(lat0, lon0, az + 90, offset_nm * NM)
    k = Kinematic(lat0, lon0, az, v, hp)
    bed = TestBed().with_unit("fmc_l", core)

    def irs_l(t):
        k.advance(t, bed.value("fmc_l", "roll_command"))
        return k.words()
    bed.with_source("irs_l", irs_l)
    bed.with_source("irs_c", lambda t: k.words())
    bed.with_source("irs_r", lambda t: k.words())
    from avionics_common import atmosphere as atm

    sat = float(atm.isa_temperature(hp))
    mach = v / math.sqrt(1.4 * 287.05287 * sat)
    cas = float(atm.mach_to_cas(mach, atm.isa_pressure(hp)))
    bed.with_source("adc_1", lambda t: adc_words(hp, cas, mach, v, sat))
    return bed, core, k


def true_xtk(k, a, b):
    g13 = GEOD.Inverse(a.lat_deg, a.lon_deg, k.lat, k.lon)
    g12 = GEOD.Inverse(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg)
    return R_MEAN * math.asin(math.sin(g13["s12"] / R_MEAN) * math.sin(math.radians(g13["azi1"] - g12["azi1"])))


@pytest.mark.parametrize("hp_ft,v_kt", [(10000, 250), (30000, 460)])
@pytest.mark.slow
def test_lnav_holds_straight_legs_within_0_1_nm_and_anticipates_turns_by_eq_3_65(hp_ft, v_kt):
    # legs north, west, then the arrival's base and intercept: 90 deg and smaller turns
    route = "WSSS/02C 0200N10330E 0300N10330E 0300N10230E WMKK/32L"
    hp, v = hp_ft * FT, v_kt * KT
    bed, core, k = lnav_bed(route, 3, 1.0, hp, v)
    plan = core.plan
    worst = {}
    seq_truth = {}
    last_transition_end = 0.0
    was_in = False
    t_end = 1400.0 if v_kt < 300 else 900.0       # the 90-deg turn and the leg after it
    while bed.time_s < t_end:
        bed.run_frames(3)
        t = bed.time_s
        out = core.lnav.out
        if out.in_transition:
            was_in = True
        elif was_in:
            was_in = False
            last_transition_end = t
        i = core.lnav.active
        if i >= plan.destination_index:
            break
        for (ts, ident, d_ta) in core.lnav.sequenced:
            if ident not in seq_truth:
                wi = plan.index_of(ident)
                w = plan.waypoints[wi]
                a = plan.waypoints[wi - 1]
                g = GEOD.Inverse(k.lat, k.lon, w.lat_deg, w.lon_deg)
                seq_truth[ident] = (g["s12"], d_ta, wi)
        straight = not out.in_transition and t - last_transition_end > 90.0 and t > 240.0
        if straight:
            a, b = plan.waypoints[i - 1], plan.waypoints[i]
            x = abs(true_xtk(k, a, b))
            worst[b.ident] = max(worst.get(b.ident, 0.0), x)
            assert abs(out.xtk - true_xtk(k, a, b)) < 40.0      # the FMC's XTK (label 116) is the truth's
    assert worst and max(worst.values()) < 0.1 * NM, {w: round(x / NM, 3) for w, x in worst.items()}
    # the 90-deg turn at 0300N10330E: started R tan(45 deg) before the waypoint, R from eq. 3.65
    dist, d_ta, wi = seq_truth["0300N10330E"]
    turn = math.radians(abs((plan.legs[wi + 1].course_start_deg - plan.legs[wi].course_end_deg + 180) % 360 - 180))
    expected = turn_radius(v, nominal_bank(hp)) * math.tan(turn / 2)
    assert d_ta == pytest.approx(expected, rel=0.01)
    assert dist == pytest.approx(expected, abs=0.1 * NM)
    assert 80 < math.degrees(turn) < 100


@pytest.mark.slow
def test_lnav_roll_command_limited_to_the_bank_limit_and_signs():
    route = "WSSS/02C 0200N10330E 0300N10330E 0300N10230E WMKK/32L"
    bed, core, k = lnav_bed(route, 3, 3.0, 10000 * FT, 250 * KT)   # 3 nm right of the leg
    bed.run(1.0)
    assert bed.value("fmc_l", "cross_track_distance") == pytest.approx(3.0 * NM, abs=0.05 * NM)   # right +
    roll = bed.value("fmc_l", "roll_command")
    assert roll < 0                                     # steer left (left wing down)
    assert abs(roll) <= math.radians(25) + 1e-3
    assert bed.value("fmc_l", "desired_track") == pytest.approx(0.0, abs=0.01) or \
        bed.value("fmc_l", "desired_track") == pytest.approx(2 * math.pi, abs=0.01)
    bed.run(200.0)
    assert abs(bed.value("fmc_l", "cross_track_distance")) < 0.3 * NM   # intercepted
    # DTG/TTG to the active waypoint
    w = core.plan.waypoints[core.lnav.active]
    g = GEOD.Inverse(k.lat, k.lon, w.lat_deg, w.lon_deg)
    assert bed.value("fmc_l", "distance_to_go") == pytest.approx(g["s12"], abs=0.1 * NM)
    assert bed.value("fmc_l", "time_to_go") == pytest.approx(g["s12"] / k.v, abs=6.0)


@pytest.mark.slow
def test_direct_to_leg_turns_onto_the_bearing_then_holds_it():
    route = "WSSS/02C 0200N10330E 0300N10330E 0300N10230E WMKK/32L"
    bed, core, k = lnav_bed(route, 3, 0.0, 10000 * FT, 250 * KT)
    bed.run(10.0)
    plan = core.plan.direct_to(core.plan.index_of("0300N10230E"), (k.lat, k.lon))
    core.plan = plan
    core.lnav.set_plan(plan, (k.lat, k.lon))
    bed.run(300.0)
    w = plan.waypoints[plan.active_index]
    _, brg, _ = inverse(k.lat, k.lon, w.lat_deg, w.lon_deg)
    assert abs((math.degrees(k.trk) - brg + 180) % 360 - 180) < 1.0
    assert abs(bed.value("fmc_l", "cross_track_distance")) < 0.05 * NM


# =============================================================================== VNAV
@pytest.fixture(scope="module")
def demo_core():
    return FmcCore("fmc_l", FlightParams(route="WSSS/02C VJR VMK WMKK/32L", cruise_altitude_ft=24000))


def ctx(core, alt_ft, cas_kt=None, x_nm=None, along=None, gs_kt=300, active=3, qnh_offset_ft=0.0):
    from avionics_common import atmosphere as atm

    hp = alt_ft * FT
    cas = None if cas_kt is None else cas_kt * KT
    mach = None if cas is None else float(atm.cas_to_mach(cas, atm.isa_pressure(hp)))
    plan = core.plan
    x = plan.total_distance_m - 50 * NM if x_nm is None else x_nm * NM
    return VnavContext(hp + qnh_offset_ft * FT, hp, cas, mach, float(atm.isa_temperature(hp)), gs_kt * KT, 0.0, x,
                       plan.total_distance_m - x, active, 238000.0, 233000.0)


def test_climb_targets_switch_at_10000_ft_and_at_the_crossover(demo_core):
    core = demo_core
    v = core.vnav
    sch = v.schedule
    assert sch.source == "ECON"
    v.phase = gd.PHASE_CLIMB
    below = v.step(core.plan, ctx(core, 9990, 250))
    above = v.step(core.plan, ctx(core, 10010, 250))
    assert below.target_cas == pytest.approx(250 * KT)
    assert above.target_cas == pytest.approx(min(sch.climb_cas, v.vmo))
    assert below.rating == above.rating == gd.RATING_CLB
    # crossover: CAS below, Mach above; the bit flips where the CAS reaches the Mach
    from avionics_common import atmosphere as atm

    lo, hi = 10000 * FT, 35000 * FT
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if float(atm.cas_to_mach(sch.climb_cas, atm.isa_pressure(mid))) < sch.climb_mach:
            lo = mid
        else:
            hi = mid
    xo_ft = lo / FT
    assert not v.step(core.plan, ctx(core, xo_ft - 200, 300)).mach_target
    assert v.step(core.plan, ctx(core, xo_ft + 200, 300)).mach_target
    # the predictor's (X/O) pseudo-waypoint sits there too
    xo = next(p for p in core.prediction.pred.points if p.ident == "(X/O)" and p.phase == "CLB")
    assert xo.pressure_altitude_m / FT == pytest.approx(xo_ft, abs=300)


def test_takeoff_and_thrust_reduction_and_level_off(demo_core):
    core = demo_core
    v = core.vnav
    v.phase = gd.PHASE_PREFLIGHT
    v.vspeeds_frozen = None
    o = v.step(core.plan, ctx(core, 17, None, gs_kt=0))
    assert o.phase == gd.PHASE_PREFLIGHT and o.rating == gd.RATING_TO
    v1, vr, v2 = v.takeoff_speeds(238000.0)
    assert o.target_cas == pytest.approx(v2 + 10 * KT)
    o = v.step(core.plan, ctx(core, 17, 60, gs_kt=60))
    assert o.phase == gd.PHASE_TAKEOFF and o.rating == gd.RATING_TO
    o = v.step(core.plan, ctx(core, 1600, 170))
    assert o.phase == gd.PHASE_CLIMB and o.rating == gd.RATING_CLB       # thrust reduction at 1,500 ft
    assert o.target_cas == pytest.approx(v2 + 10 * KT)                  # below the acceleration height
    o = v.step(core.plan, ctx(core, 23850, 280))
    assert o.phase == gd.PHASE_CLIMB
    o = v.step(core.plan, ctx(core, 23950, 280))
    assert o.phase == gd.PHASE_CRUISE and o.rating == gd.RATING_CRZ        # level-off
    assert o.target_mach == pytest.approx(v.schedule.cruise_mach)
    assert o.target_altitude == pytest.approx(core.vnav.cruise_hp)
    # a QNH offset: the FL is sent in the 204 (baro-corrected) reference
    o = v.step(core.plan, ctx(core, 24000, 280, qnh_offset_ft=120))
    assert o.target_altitude == pytest.approx(core.vnav.cruise_hp + 120 * FT)


def test_v_speeds_are_the_scripted_crews(demo_core):
    from avionics_common.aircraft import load_aircraft
    from flight_model.pilot import ScriptedPilot
    from flight_model.scripted_flight import WMKK_32L, WSSS_02C

    perf = load_aircraft("b744")
    pilot = ScriptedPilot(perf, WSSS_02C, WMKK_32L, 24000 * FT, 0.84)
    vr, v2 = pilot.takeoff_speeds(240000.0)
    v1, vr_f, v2_f = demo_core.vnav.takeoff_speeds(240000.0)
    assert vr_f == pytest.approx(vr) and v2_f == pytest.approx(v2) and v1 < vr_f
    assert demo_core.vnav.vref(230000.0) == pytest.approx(pilot.vref(230000.0))


def test_n1_limit_is_the_engine_model_of_the_rating(demo_core):
    from avionics_common import atmosphere as atm
    from flight_model.engines import Engines

    core = demo_core
    eng = Engines(core.perf)
    d = eng.defaults
    hp = 20000 * FT

    class Air:
        pressure_pa = float(atm.isa_pressure(hp))
        temperature_k = float(atm.isa_temperature(hp))
    for rating, name in ((gd.RATING_CLB, "max_climb"), (gd.RATING_CRZ, "max_cruise"), (gd.RATING_TO, "takeoff")):
        lever = eng.lever_for_rating(name, Air, 0.7)
        n1 = (d.n1_idle_pct + (d.n1_takeoff_pct - d.n1_idle_pct) * math.sqrt(lever)) / 100
        assert core.vnav.n1_for(rating, hp, Air.temperature_k, 0.7) == pytest.approx(n1)
    assert core.vnav.n1_for(gd.RATING_IDLE, hp, None, 0.7) == pytest.approx(d.n1_idle_pct / 100)
    # the take-off N1 on the ground is the engine model's 100 % lever: N1 at the take-off rating
    assert core.vnav.n1_for(gd.RATING_TO, 0.0, 288.15, 0.0) == pytest.approx(d.n1_takeoff_pct / 100, abs=0.005)


def test_descent_phase_path_speeds_and_approach(demo_core):
    core = demo_core
    v = core.vnav
    path = v.path
    sch = v.schedule
    v.phase = gd.PHASE_CRUISE
    x_td = path.x_td / NM
    o = v.step(core.plan, ctx(core, 24000, 276, x_nm=x_td + 1))
    assert o.phase == gd.PHASE_CRUISE and not o.vnav_path
    o = v.step(core.plan, ctx(core, 24000, 276, x_nm=x_td - 0.1))
    assert o.phase == gd.PHASE_DESCENT and o.rating == gd.RATING_IDLE and o.vnav_path
    assert o.vertical_deviation == pytest.approx(24000 * FT - path.altitude((x_td - 0.1) * NM))
    # (the predicted path decelerates level to the descent speed first, then descends)
    o = v.step(core.plan, ctx(core, 23000, 256, x_nm=x_td - 6, gs_kt=400))
    grad = (path.altitude((x_td - 5.5) * NM) - path.altitude((x_td - 6.5) * NM)) / NM
    assert o.target_vs < 0 and o.target_vs == pytest.approx(-grad * 400 * KT, rel=0.02)   # up positive
    # above the path: positive deviation
    x = x_td - 20
    h_path = path.altitude(x * NM) / FT
    o = v.step(core.plan, ctx(core, h_path + 500, 256, x_nm=x))
    assert o.vertical_deviation == pytest.approx(500 * FT, abs=1.0)
    assert o.target_cas == pytest.approx(sch.descent_cas)
    # 250 kt once the path is below 10,000 ft
    x_sl = next(xx for xx in (i * 0.5 for i in range(400)) if path.altitude(xx * NM) > 10000 * FT)
    o = v.step(core.plan, ctx(core, 9000, 250, x_nm=x_sl - 3))
    assert o.target_cas == pytest.approx(250 * KT)
    # the approach: VAPP = VREF + 5 kt from 5 nm
    o = v.step(core.plan, ctx(core, 3100, 250, x_nm=path.x_decel / NM - 0.5))
    assert o.phase == gd.PHASE_APPROACH and o.rating == gd.RATING_GA
    o = v.step(core.plan, ctx(core, 1500, 150, x_nm=4.5))
    assert o.target_cas == pytest.approx(v.vref(233000.0) + 5 * KT)
    o = v.step(core.plan, ctx(core, 3100, 200, x_nm=10.0))
    assert o.target_cas == pytest.approx(v.vref(233000.0) + 5 * KT + 5 * 12 * KT)


def idle_descent_distance(perf, h_top, h_bottom, mass, cas_des, mach_des, level_decel=True):
    """An independent idle descent (the thesis's eq. 3.50 shape, 100-m steps) at the descent
    Mach/CAS, 250 kt below 10,000 ft with a level deceleration there: metres flown."""
    from avionics_common import atmosphere as atm

    n = perf.engine.count
    x = 0.0
    h = h_top
    dh = 100.0

    def tas_at(hh):
        p, t = float(atm.isa_pressure(hh)), float(atm.isa_temperature(hh))
        a = math.sqrt(1.4 * 287.05287 * t)
        cas = cas_des if hh >= 10000 * FT else min(cas_des, 250 * KT)
        m_cas = float(atm.cas_to_mach(cas, p))
        return min(m_cas, mach_des) * a, p, t, a

    decel_done = False
    while h > h_bottom:
        h1 = max(h - dh, h_bottom)
        if not decel_done and h1 < 10000 * FT <= h and cas_des > 250 * KT and level_decel:
            # level idle deceleration at 10,000 ft
            v0 = tas_at(10000 * FT + 1)[0]
            v1, p, t, a = tas_at(10000 * FT - 1)
            while v0 > v1:
                vm = v0
                d = perf.drag_force(mass, vm, p / (287.05287 * t), vm / a)
                thr = n * perf.idle_thrust(p, t, vm / a)
                acc = (d - thr) / mass
                step = min(1.0, v0 - v1)
                x += vm * step / acc
                v0 -= step
            decel_done = True
        hm = 0.5 * (h + h1)
        v, p, t, a = tas_at(hm)
        v_a, v_b = tas_at(h)[0], tas_at(h1)[0]
        dvdh = (v_a - v_b) / (h - h1)
        rho = p / (287.05287 * t)
        d = perf.drag_force(mass, v, rho, v / a)
        thr = n * perf.idle_thrust(p, t, v / a)
        vs = ((thr - d) * v / (mass * G)) / (1.0 + v / G * dvdh)
        x += (h - h1) / -vs * v
        h = h1
    return x


@pytest.mark.parametrize("route", ["WSSS/02C VJR VMK WMKK/32L", "WSSS/02C VJR VMK/B080 WMKK/32L"])
def test_top_of_descent_so_that_the_idle_descent_meets_the_constraint(route):
    core = FmcCore("fmc_l", FlightParams(route=route, cruise_altitude_ft=24000))
    pred = core.prediction.pred
    path = core.vnav.path
    plan = core.plan
    total = plan.total_distance_m
    # the FMC's T/D is the predictor's
    assert path.x_td == pytest.approx(total - pred.top_of_descent.distance_m, abs=1.0)
    sch = core.vnav.schedule
    mass = pred.landing_mass_kg + 300.0
    if "B080" in route:
        i = plan.index_of("VMK")
        x_c = total - plan.cumulative_m[i]
        h_c = plan.waypoints[i].alt_max_m
        assert path.altitude(x_c) <= h_c + 100 * FT            # the path meets the constraint
        assert path.altitude(x_c) == pytest.approx(h_c, abs=100 * FT)   # ... exactly: T/D placed for it
        # binding: the unconstrained path would pass VMK higher
        free = FmcCore("fmc_l", FlightParams(route=route.replace("/B080", ""), cruise_altitude_ft=24000))
        assert free.vnav.path.altitude(x_c) > h_c + 1000 * FT
        assert path.x_td > free.vnav.path.x_td + 5 * NM             # an earlier T/D
        ref = idle_descent_distance(core.perf, pred.cruise_altitude_m, h_c, mass, sch.descent_cas,
                                    sch.descent_mach)
        assert path.x_td - x_c == pytest.approx(ref, rel=0.10)
    else:
        # the idle descent from T/D reaches the approach altitude at the deceleration point
        h_app = path.altitude(path.x_decel)
        ref = idle_descent_distance(core.perf, pred.cruise_altitude_m, h_app, mass, sch.descent_cas,
                                    sch.descent_mach)
        assert path.x_td - path.x_decel == pytest.approx(ref, rel=0.10)
    # the path descends monotonically towards the runway
    xs = [i * 0.5 * NM for i in range(int(path.x_td / (0.5 * NM)))]
    hs = [path.altitude(x) for x in xs]
    assert all(b >= a - 1.0 for a, b in zip(hs, hs[1:]))


def test_rule_path_when_the_predictor_is_unavailable(demo_core, monkeypatch):
    from fmc_node import performance

    def broken(*a, **k):
        raise performance.PredictionError("no prediction", "UNABLE")
    monkeypatch.setattr(performance, "predict", broken)
    core = FmcCore("fmc_l", FlightParams(route="WSSS/02C VJR VMK WMKK/32L", cruise_altitude_ft=24000))
    assert core.prediction is None and core.vnav.schedule.source == "RULE"
    path = core.vnav.path
    # 3 nm per 1000 ft from the approach altitude + 10 nm beyond the intercept point
    ip = core.plan.intercept_index
    x_ip = core.plan.remaining_after(ip)
    app = core.plan.waypoints[ip].alt_min_m
    assert path.x_td == pytest.approx(x_ip + 10 * NM + (24000 * FT - app) / (1000 * FT) * 3 * NM, rel=1e-6)


def test_done_after_the_landing_roll_on_the_runway_under_5_kt(demo_core):
    """Flight complete (phase 6) once in the approach phase the aircraft is within 100 ft of
    the runway's elevation and slower than 5 kt: LNAV and VNAV then invalid, no rating."""
    core = demo_core
    v = core.vnav
    elev_ft = core.plan.arr_elevation_m / FT
    v.phase = gd.PHASE_APPROACH
    o = v.step(core.plan, ctx(core, elev_ft + 99, None, x_nm=0.0, gs_kt=5.1))
    assert o.phase == gd.PHASE_APPROACH and o.valid                # still rolling: the roll-out is approach
    o = v.step(core.plan, ctx(core, elev_ft + 101, None, x_nm=0.0, gs_kt=4.9))
    assert o.phase == gd.PHASE_APPROACH                            # slow but not on the runway
    o = v.step(core.plan, ctx(core, elev_ft + 99, None, x_nm=0.0, gs_kt=4.9))
    assert o.phase == gd.PHASE_DONE and not o.valid and o.rating == gd.RATING_NONE
    assert gd.PHASE_NAMES[o.phase] == "DONE"
    o = v.step(core.plan, ctx(core, elev_ft + 99, None, x_nm=0.0, gs_kt=30.0))
    assert o.phase == gd.PHASE_DONE                                # for good
    v.phase = gd.PHASE_DESCENT
    o = v.step(core.plan, ctx(core, elev_ft + 50, None, x_nm=30.0, gs_kt=0.0))
    assert o.phase != gd.PHASE_DONE                                # only from the approach phase
