"""Whole-flight harness of the FCC tests: the real plant, the three FCC cores, the real
ADC cores, and IRS / FMC that are either scripted "perfect" units driven from the
plant's truth (this module) or the real cores when they exist (``irs="real"``).

A perfect IRS sends the truth attitude, rates, velocities and position, with small
per-unit biases and white noise (so that the three channels do not see identical
inputs: the nominal flights check that the monitor has no nuisance trips). A perfect
FMC flies the scripted pilot's route (the same legs: the climb-out point, the route
points, the intercept point 12 nm out on the extended centreline, the threshold) with
the pilot's track-rate roll steering law on the truth, its speed schedule, its descent
path (3 nm per 1000 ft, level at 3000 ft above the runway 20 nm beyond), the take-off and
landing speeds of the aircraft data (VR 1.10, V2 1.18, VREF 1.23 VS1G), and its own phase
from the truth (``TruthFmc.phase_of``: take-off to the acceleration height, climb, cruise at
the level, descent at the pilot's top of descent, approach within 25 nm below 10,000 ft,
done on the runway under 5 kt). Both FMCs send the same words (FMC-L master).

``Flight`` snapshots (``copy.deepcopy``) let the failure matrix start many short runs
from the same points of one nominal flight.
"""
from __future__ import annotations

import copy
import math
import random
import zlib
from dataclasses import dataclass, field

from avionics_bus.failures import Failure, parse_fault
from avionics_bus.testbed import TestBed
from avionics_ros.params import FlightParams
from fcc_node.core import make_core
from fcc_node.monitor import CHANNELS
from flight_model.core import make_plant
from flight_model.dynamics import G
from flight_model.engines import engine_defaults
from flight_model.pilot import ScriptedPilot
from flight_model.pilot_legs import R_EARTH, _bearing, _distance
from fmc_node.planning import planned_params

DEG = math.pi / 180.0
FT = 0.3048
KT = 1852.0 / 3600.0
NM = 1852.0
FPM = FT / 60.0
PHASE_CODE = {"takeoff": 1, "climb": 2, "cruise": 3, "descent": 4, "approach": 5, "done": 6}


def wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


class TruthIrs:
    """A perfect IRS: the plant's truth with small seeded biases and noise."""

    def __init__(self, plant, side: str, seed: int, noise: bool = True):
        self.plant = plant
        rng = random.Random(zlib.crc32(f"{side}:{seed}".encode()))
        self.rng = rng
        k = 1.0 if noise else 0.0
        self.att_bias = (rng.gauss(0, 0.01 * DEG) * k, rng.gauss(0, 0.01 * DEG) * k)
        self.hdg_bias = rng.gauss(0, 0.05 * DEG) * k
        self.att_noise = 0.003 * DEG * k
        self.acc_noise = 0.001 * G * k
        self.vs_noise = 0.03 * k
        self.gs_noise = 0.02 * k
        self.failed_attitude = 0.0

    def __call__(self, t: float):
        s = self.plant.state
        g = self.rng.gauss
        gs = s.ground_speed_m_s + g(0, self.gs_noise) if self.gs_noise else s.ground_speed_m_s
        hdg = wrap(s.yaw_rad + self.hdg_bias)
        trk = wrap(s.track_rad + self.hdg_bias)
        vs = -s.v_down_m_s + (g(0, self.vs_noise) if self.vs_noise else 0.0)
        nz = s.load_factor * G + (g(0, self.acc_noise) if self.acc_noise else 0.0)
        an = self.att_noise
        out = {
            "present_position_latitude": s.lat_rad, "present_position_longitude": s.lon_rad,
            "ground_speed": max(gs, 0.0), "track_angle_true": trk, "true_heading": hdg, "magnetic_heading": hdg,
            "drift_angle": wrap(trk - hdg), "flight_path_angle": math.atan2(-s.v_down_m_s, max(s.ground_speed_m_s, 1.0)),
            "pitch_angle": s.pitch_rad + self.att_bias[0] + (g(0, an) if an else 0.0) + self.failed_attitude,
            "roll_angle": s.roll_rad + self.att_bias[1] + (g(0, an) if an else 0.0),
            "body_pitch_rate": s.q_rad_s, "body_roll_rate": s.p_rad_s, "body_yaw_rate": s.r_rad_s,
            "body_longitudinal_acceleration": 0.0, "body_lateral_acceleration": 0.0,
            "body_normal_acceleration": nz, "inertial_altitude": s.h_m, "inertial_vertical_velocity": vs,
            "north_south_velocity": s.v_north_m_s, "east_west_velocity": s.v_east_m_s,
            "wind_speed": math.hypot(s.wind_north_m_s, s.wind_east_m_s),
            "wind_direction_true": wrap(math.atan2(-s.wind_east_m_s, -s.wind_north_m_s)),
            "irs_discrete": {"nav_mode": 1},
        }
        return out


class LateralGuide:
    """LNAV of the perfect FMC: great-circle legs joined by fly-by arcs (radius for 20 deg of
    bank at the ground speed when the turn starts, anticipation R tan(turn/2)); roll
    steering = the arc's bank + a track-rate law on the cross-track error,
    track_cmd = DTK - atan(XTK / (GS T)), bank = atan(GS k (track_cmd - track) / g)
    (k 0.1/s, T 25 s: damping ratio 0.8)."""

    K = 0.1
    T = 25.0
    NOMINAL_BANK = 20.0 * DEG
    MAX_BANK = 25.0 * DEG

    def __init__(self, legs):
        self.legs = legs
        self.i = 0
        self.turn = None

    @staticmethod
    def _local(lat0, lon0, lat, lon):
        return (lat - lat0) * R_EARTH, (lon - lon0) * R_EARTH * math.cos(lat0)

    def step(self, lat, lon, gs, track):
        legs = self.legs
        leg = legs[self.i]
        gs = max(gs, 50.0)
        ff = 0.0
        if self.turn is None and self.i + 1 < len(legs):
            nxt = legs[self.i + 1]
            c_in = wrap(_bearing(*leg.b, *leg.a) + math.pi)
            c_out = nxt.course
            delta = wrap(c_out - c_in)
            r = gs * gs / (G * math.tan(self.NOMINAL_BANK))
            d_a = r * math.tan(0.5 * min(abs(delta), 2.6))
            if _distance(lat, lon, *leg.b) <= d_a and abs(delta) > 1.0 * DEG:
                sgn = 1.0 if delta > 0 else -1.0
                ui = (math.cos(c_in), math.sin(c_in))
                uo = (math.cos(c_out), math.sin(c_out))
                t1 = (-d_a * ui[0], -d_a * ui[1])
                n = (-sgn * ui[1], sgn * ui[0])   # towards the centre (right of the track for a right turn)
                centre = (t1[0] + r * n[0], t1[1] + r * n[1])
                t2 = (d_a * uo[0], d_a * uo[1])
                self.turn = {"r": r, "sgn": sgn, "centre": centre, "t2": t2, "uo": uo, "wp": leg.b}
        if self.turn is not None:
            tn = self.turn
            pn, pe = self._local(*tn["wp"], lat, lon)
            if (pn - tn["t2"][0]) * tn["uo"][0] + (pe - tn["t2"][1]) * tn["uo"][1] >= 0.0:
                self.i += 1
                self.turn = None
                return self.step(lat, lon, gs, track)
            dn, de = pn - tn["centre"][0], pe - tn["centre"][1]
            rr = math.hypot(dn, de)
            sgn = tn["sgn"]
            xtk = -sgn * (rr - tn["r"])
            dtk = math.atan2(de, dn) + sgn * 0.5 * math.pi
            ff = sgn * math.atan(gs * gs / (tn["r"] * G))
            dtg = _distance(lat, lon, *leg.b)
        else:
            dtg = _distance(lat, lon, *leg.b)
            d13 = _distance(*leg.a, lat, lon)
            xtk = R_EARTH * math.asin(max(-1.0, min(1.0, math.sin(d13 / R_EARTH)
                                                  * math.sin(_bearing(*leg.a, lat, lon) - leg.course))))
            dtk = _bearing(lat, lon, *leg.b) + math.atan2(xtk, max(dtg, 1.0))
        want = dtk - math.atan2(xtk, max(gs * self.T, 1500.0))
        bank = ff + math.atan(gs * self.K * wrap(want - track) / G)
        bank = max(-self.MAX_BANK, min(self.MAX_BANK, bank))
        return bank, xtk, wrap(dtk), dtg


class TruthFmc:
    """A perfect FMC on the scripted pilot's route and profile (see the module docstring)."""

    def __init__(self, plant, master: bool):
        self.plant = plant
        self.master = master
        p = plant.pilot
        self.guide = ScriptedPilot(plant.perf, plant.departure, plant.arrival, p.cruise_altitude_m, p.cruise_mach,
                                   _route_points(plant))
        self.lateral = LateralGuide(self.guide.legs)
        self.perf = plant.perf
        self.ed = engine_defaults(plant.perf)
        m0 = plant.state.mass_kg
        self.vr, self.v2 = self.guide.takeoff_speeds(m0)
        self.shared = None
        self.phase_name = "takeoff"

    def phase_of(self, s) -> str:
        """The phase from the truth (the module docstring); it only moves forward."""
        g, ph = self.guide, self.phase_name
        agl = s.height_agl_m
        if ph == "takeoff" and not s.on_ground and agl > g.settings.acceleration_height_m:
            ph = "climb"
        if ph == "climb" and abs(s.h_m - g.cruise_altitude_m) < 30.0 and abs(s.v_down_m_s) < 2.0:
            ph = "cruise"
        if ph in ("climb", "cruise") and g.distance_to_go(s) < g._descent_path(s.h_m, inverse=True):
            ph = "descent"
        if ph == "descent" and s.h_m < self.plant.arrival.elevation_m + 10000 * FT and g.distance_to_go(s) < 25 * NM:
            ph = "approach"
        if ph == "approach" and s.on_ground and s.touchdown is not None and s.ground_speed_m_s < 5 * KT:
            ph = "done"
        return ph

    def n1_of(self, rating: str, air, mach: float) -> float:
        lever = self.plant.engines.lever_for_rating(rating, air, mach)
        x = math.sqrt(max(lever, 0.0))
        return (self.ed.n1_idle_pct + (self.ed.n1_takeoff_pct - self.ed.n1_idle_pct) * x) / 100.0

    def __call__(self, t: float):
        if self.shared is not None:       # the slave FMC sends what the master computed this frame
            return self.shared.last
        plant = self.plant
        s = plant.state
        g = self.guide
        air = plant.atmosphere.at_altitude(s.h_m)
        phase_name = self.phase_name = self.phase_of(s)
        phase = PHASE_CODE[phase_name]
        perf = self.perf
        lim = perf.limits
        agl = s.height_agl_m
        elev = plant.arrival.elevation_m
        # lateral: roll steering, leg geometry
        lat, lon = s.lat_rad, s.lon_rad
        bank, xtk, dtk, dtg = self.lateral.step(lat, lon, s.ground_speed_m_s, s.track_rad)
        g.leg = self.lateral.i
        leg = g.legs[g.leg]
        dist_thr = g.distance_to_go(s)
        # vertical
        g._wind_factor = max(0.7, min(1.4, s.ground_speed_m_s / max(s.tas_m_s, 50.0)))
        per_m = 3.0 * NM / (1000.0 * FT) * g._wind_factor
        h_app = elev + g.settings.approach_height_m
        vnav_path = 0
        tgt_vs = 0.0
        vdev = 0.0
        if phase <= 3:
            tgt_alt = g.cruise_altitude_m
        else:
            tgt_alt = h_app
            h_path = elev + (dist_thr - 20.0 * NM) / per_m
            if h_path > h_app:
                tgt_vs = -s.ground_speed_m_s / per_m
            h_path = max(h_app, h_path)
            vdev = s.h_m - h_path
            vnav_path = 1
        cruise_mach = min(g.cruise_mach, lim.mmo - 0.02)
        mach_t = cruise_mach
        if phase == 1:
            cas_t = self.v2 + 10 * KT
            rating = 1 if agl < g.settings.thrust_reduction_height_m else 2
        elif phase == 2:
            cas_t = max(250 * KT, g._min_speed(s.mass_kg, 0) + 5 * KT) if s.h_m < 10000 * FT else g.settings.climb_cas_m_s
            rating = 2
        elif phase == 3:
            cas_t = lim.vmo_cas - 10 * KT
            rating = 3
        elif phase == 4:
            cas_t = g.settings.descent_cas_m_s if s.h_m > 10500 * FT else max(250 * KT, g._min_speed(s.mass_kg, 0) + 5 * KT)
            rating = 4
        else:
            vapp = g.vref(s.mass_kg) + 5 * KT
            along, _ = plant.arrival.along_cross(lat, lon)
            d = -along if leg.final else dist_thr
            cas_t = max(vapp, min(vapp + (d - 5.0 * NM) / NM * 12.0 * KT, 250 * KT))
            rating = 5
        cas_t = min(cas_t, lim.vmo_cas - 10 * KT)
        mach_of_cas = _mach_of_cas(cas_t, air.pressure_pa)
        mach_target = int(mach_of_cas > mach_t)
        rating_name = {1: "takeoff", 2: "max_climb", 3: "max_cruise", 4: "idle", 5: "takeoff"}[rating]
        n1 = self.n1_of(rating_name, air, s.mach) if rating_name != "idle" else self.ed.n1_idle_pct / 100.0
        out = {
            "fmc_latitude": lat, "fmc_longitude": lon, "distance_to_go": min(dtg, 3999 * NM),
            "time_to_go": 0.0, "desired_track": dtk, "cross_track_distance": xtk, "vertical_deviation": vdev,
            "roll_command": bank, "target_altitude": tgt_alt, "target_airspeed": cas_t, "target_mach": mach_t,
            "target_vertical_speed": tgt_vs, "gross_weight": s.mass_kg, "n1_limit": n1,
            "vref": g.vref(s.mass_kg), "v2": self.v2, "vr": self.vr, "v1": self.vr,
            "fmc_status": {"phase": phase, "lnav_valid": 1, "vnav_valid": 1, "master": int(self.master),
                           "nav_source": 0, "rating": rating, "mach_target": mach_target, "vnav_path": vnav_path,
                           "takeoff_flap": g.to_flap},
        }
        self.last = out
        return out


def _route_points(plant):
    return [(math.radians(p.lat_deg), math.radians(p.lon_deg)) for p in plant.route.points[1:-1]]


def _mach_of_cas(cas: float, p: float) -> float:
    qc = 101325.0 * ((1.0 + 0.2 * (cas / 340.29398) ** 2) ** 3.5 - 1.0)
    return math.sqrt(5.0 * ((qc / p + 1.0) ** (2.0 / 7.0) - 1.0))


# ------------------------------------------------------------------------------ the flight
@dataclass
class Sample:
    t: float
    h: float
    agl: float
    pitch: float
    roll: float
    cas: float
    mach: float
    load_factor: float
    on_ground: bool
    flown_by: str
    phase: str
    lat: float
    lon: float
    xtk: float | None
    flap: float
    mon: tuple = ()          # fcc_l's filtered pair differences (pitch, roll, thrust), largest pair
    modes: tuple = ()        # fcc_l's (lateral, vertical, autothrottle, ap)
    h_adc: tuple = ()        # the three ADCs' baro-corrected altitudes (as the FCCs read them)
    autoland: int = 0        # fcc_l's autoland status


@dataclass
class Flight:
    bed: TestBed
    plant: object
    cores: dict
    params: FlightParams
    log: list = field(default_factory=list)
    every: int = 10
    words: dict = field(default_factory=dict)
    fmc: object = None           # the master TruthFmc (its guide has the route and the descent path)

    @property
    def t(self) -> float:
        return self.bed.time_s

    def _hook(self):
        eng = self.bed.engine
        if eng.frame % self.every == 0:
            s = self.plant.state
            c = self.cores["fcc_l"]
            pairs = c.monitor.pairs.values()
            mon = tuple(max(p.filt[a] for p in pairs) for a in ("pitch", "roll", "thrust"))
            self.log.append(Sample(s.t_s, s.h_m, s.height_agl_m, s.pitch_rad, s.roll_rad, s.cas_m_s, s.mach,
                                   s.load_factor, s.on_ground, self.plant.flown_by, self.plant.phase,
                                   s.lat_rad, s.lon_rad, None, s.flap_position, mon,
                                   (c.lat.name, c.ver.name, c.at.name, c.ap_engaged),
                                   tuple(self.bed.value(a, "baro_corrected_altitude") for a in ("adc_1", "adc_2", "adc_3")),
                                   int(c._autoland_status())))
        return self._stop is not None and self._stop()

    def run(self, seconds: float, until=None):
        self._stop = until
        self.bed.run(seconds, self._hook)
        return self

    def run_until(self, cond, max_s: float = 4 * 3600.0):
        return self.run(max_s, cond)

    def snapshot(self) -> "Flight":
        """A deep copy to fly on from here (the log and the run's hook are not copied)."""
        memo = {id(self.plant.db): self.plant.db}
        log, stop = self.log, getattr(self, "_stop", None)
        self.log, self._stop = [], None
        try:
            return copy.deepcopy(self, memo)
        finally:
            self.log, self._stop = log, stop

    def fail(self, spec: str) -> None:
        f = parse_fault(spec)
        if f.start_s <= 0:
            f = Failure(f.unit, f.kind, self.t, f.params, f.duration_s)
        self.bed.fail(f)

    def fma(self, unit: str):
        return self.bed.value(unit, "fma")

    def status(self, unit: str):
        return self.bed.value(unit, "fcc_status")


def build_flight(seed: int = 1, irs: str = "scripted", aircraft: str = "b744", every: int = 10,
                 noise: bool = True, **params) -> Flight:
    p = planned_params(FlightParams(seed=seed, aircraft=aircraft, **params))
    plant = make_plant(p)
    bed = TestBed(seed=seed)
    bed.with_plant(plant)
    cores = {}
    for u in CHANNELS:
        cores[u] = make_core(u, p)
        bed.with_unit(u, cores[u])
    from adc_node.core import make_core as make_adc

    for u in ("adc_1", "adc_2", "adc_3"):
        bed.with_unit(u, make_adc(u, p))
    if irs == "real":
        from irs_node.core import make_core as make_irs

        for u in ("irs_l", "irs_c", "irs_r"):
            bed.with_unit(u, make_irs(u, p))
    else:
        for i, u in enumerate(("irs_l", "irs_c", "irs_r")):
            bed.with_source(u, TruthIrs(plant, u, seed, noise))
    fl = TruthFmc(plant, True)
    fr = TruthFmc(plant, False)
    fr.shared = fl
    bed.with_source("fmc_l", fl)
    bed.with_source("fmc_r", fr)
    return Flight(bed, plant, cores, p, every=every, fmc=fl)


# ------------------------------------------------------------------------------ measures
def true_xtk(plant, guide_legs, lat, lon):
    """Cross-track (m) from the nearest straight leg and the distance from its ends."""
    best = None
    for lg in guide_legs:
        d13 = _distance(*lg.a, lat, lon)
        brg = _bearing(*lg.a, lat, lon)
        xtk = R_EARTH * math.asin(max(-1.0, min(1.0, math.sin(d13 / R_EARTH) * math.sin(brg - lg.course))))
        along = R_EARTH * math.acos(max(-1.0, min(1.0, math.cos(d13 / R_EARTH) / max(math.cos(xtk / R_EARTH), 1e-12))))
        if math.cos(brg - lg.course) < 0:
            along = -along
        if -1000 <= along <= lg.length + 1000 and (best is None or abs(xtk) < abs(best[0])):
            best = (xtk, along, lg)
    return best


def flight_metrics(fl: Flight) -> dict:
    """Figures of a whole flight from the log and the plant's records."""
    plant = fl.plant
    perf = plant.perf
    lim = perf.limits
    log = fl.log
    legs = [lg for lg in plant.pilot.legs if not lg.final]
    air = [x for x in log if not x.on_ground]
    out: dict = {}
    td = plant.state.touchdown
    if td is not None:
        out["touchdown"] = {"distance_m": td.distance_past_threshold_m, "lateral_m": td.lateral_offset_m,
                            "sink_ft_s": td.sink_rate_m_s / FT, "on_runway": td.on_runway,
                            "runway": td.runway.name if td.runway else None}
    # cruise: held from 30 s after the level-off (VNAV PTH level) to the top of descent
    level = [x for x in log if x.phase == "cruise" and x.modes and x.modes[1] == "VNAV_PTH"]
    target = plant.pilot.cruise_altitude_m
    cruise = [x for x in level if x.t >= level[0].t + 30.0] if level else []
    if cruise:
        # the autopilot holds the indicated altitude: the mid-value of the three ADCs is what the
        # voted (mid) channel flies; the truth differs by the altimetry system error on top
        ind = [sorted(v for v in x.h_adc if v is not None) for x in cruise]
        out["cruise_alt_error_ft"] = max(abs(v[len(v) // 2] - target) for v in ind if v) / FT
        out["cruise_alt_error_truth_ft"] = max(abs(x.h - target) for x in cruise) / FT
        out["cruise_s"] = cruise[-1].t - cruise[0].t
    # cross-track on straight legs (away from the turns, wings level for 20 s)
    worst = 0.0
    n = 0
    level_since = None
    for x in air:
        if abs(x.roll) > 2 * DEG:
            level_since = None
            continue
        level_since = x.t if level_since is None else level_since
        if x.t - level_since < 20.0 or x.agl < 1000 * FT or not x.modes or x.modes[0] != "LNAV":
            continue
        b = true_xtk(plant, legs, x.lat, x.lon)
        if b is None:
            continue
        xtk, along, lg = b
        if along < 8000 or along > lg.length - 8000:
            continue
        worst = max(worst, abs(xtk))
        n += 1
    out["xtk_max_nm"] = worst / NM
    out["xtk_samples"] = n
    # limits
    above = [x for x in air if x.agl > 50 * FT]
    out["pitch_range_deg"] = (min(x.pitch for x in air) / DEG, max(x.pitch for x in air) / DEG) if air else (0, 0)
    out["bank_max_deg"] = max((abs(x.roll) for x in air), default=0.0) / DEG
    out["load_factor_range"] = (min(x.load_factor for x in above), max(x.load_factor for x in above)) if above else (1, 1)
    out["cas_over_vmo_kt"] = max(x.cas - lim.vmo_cas for x in log) / KT
    out["mach_over_mmo"] = max(x.mach - lim.mmo for x in log)
    vfe = [math.inf] + [d.vfe_cas for d in perf.detents[1:]]
    exc = -math.inf
    for x in air:
        if x.flap > 0:
            i = int(x.flap)
            v = min(vfe[i], vfe[min(i + 1, len(vfe) - 1)] if x.flap % 1 else math.inf)
            exc = max(exc, x.cas - v)
    out["vfe_excess_kt"] = exc / KT
    out["tail_strike"] = plant.state.tail_strike
    out["completed"] = plant.finished
    out["flown_by_fcc"] = all(x.flown_by == "fcc" for x in log[5:])
    out["monitor_max"] = {a: max(c.monitor.max_filtered[a] for c in fl.cores.values()) for a in ("pitch", "roll", "thrust")}
    out["isolated"] = {u: dict(c.monitor.report()["isolated"]) for u, c in fl.cores.items()}
    out["redundancy_lost"] = any(c.monitor.redundancy_lost for c in fl.cores.values())
    out["stalled"] = any(getattr(x, "stalled", False) for x in log)
    return out
