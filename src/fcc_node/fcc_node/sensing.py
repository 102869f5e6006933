"""FCC sensing: the ports read into ``Sensed`` (SI), the ``wrong_input`` failure, derived
signals (flight-path angle and rate, acceleration, height above the runway, mass, speeds of
the configuration) and the ILS deviations in metres (complementary filters).
"""
from __future__ import annotations

import math

from avionics_bus.units import FT, KT, NM

from .constants import (
    GLIDE_PATH_RAD,
    GS_ANTENNA_PAST_THRESHOLD_M,
    GS_DDM_PER_RAD,
    LOC_ANTENNA_PAST_THRESHOLD_M,
    LOC_DDM_HALF_WIDTH,
    LOC_HALF_WIDTH_M,
    LOC_K1,
    LOC_K2,
    RHO0,
)
from .laws import DEG, G0, clamp, wrap


class Sensed:
    """One step's inputs, SI (None = not valid)."""

    __slots__ = ("theta", "phi", "psi", "chi", "gs", "drift", "q", "p", "r", "nz", "ivv", "fpa", "att_invalid",
                 "cas", "mach", "h", "hp", "hdot_adc", "tas", "vmax",
                 "roll_cmd", "tgt_alt", "tgt_cas", "tgt_mach", "tgt_vs", "vdev", "xtk", "dtk", "dtg", "n1_lim",
                 "vref", "v2", "vr", "fmc",
                 "ra", "loc", "gsd", "rwy", "n1", "reverser", "flap_lever", "gear", "mcp", "fallback", "fallback_slow",
                 "sources")

    def __init__(self):
        for name in self.__slots__:
            setattr(self, name, None)
        self.att_invalid = False
        self.fallback_slow = False
        self.n1 = []
        self.reverser = False


class SensingMixin:
    """Step 1 of the FCC: inputs, aircraft data, derived signals, ILS."""

    # ================================================================== inputs
    def _read(self, inputs) -> Sensed:
        s = self.s
        fb = False
        if s.sources is None:
            s.sources = {}
        srcs = s.sources

        def rd(view, name, port):
            nonlocal fb
            r = view.reading(name)
            if r.status.name == "NORMAL":
                if r.source and r.source != self.own.get(port, r.source):
                    fb = True
                srcs[port] = r.source
                return r.value
            return None

        slow = self.steps % 5 == 1 or self.steps <= 2   # slowly changing labels every 200 ms
        ine = inputs["inertial"]
        s.theta = rd(ine, "pitch_angle", "inertial")
        s.phi = ine.value("roll_angle")
        s.psi = ine.value("true_heading")
        s.chi = ine.value("track_angle_true")
        s.gs = ine.value("ground_speed")
        nz = ine.value("body_normal_acceleration")
        s.nz = None if nz is None else nz / G0
        s.ivv = ine.value("inertial_vertical_velocity")
        if slow:
            d = ine.value("irs_discrete")
            s.att_invalid = bool(d.get("attitude_invalid")) if d else False
        ad = inputs["air_data"]
        s.cas = rd(ad, "computed_airspeed", "air_data")
        s.h = rd(ad, "baro_corrected_altitude", "air_data")
        s.mach = ad.value("mach")
        s.tas = ad.value("true_airspeed")
        s.hdot_adc = ad.value("altitude_rate") if s.ivv is None else None
        gd = inputs["guidance"]
        s.roll_cmd = gd.value("roll_command")
        s.tgt_vs = gd.value("target_vertical_speed")
        s.vdev = gd.value("vertical_deviation")
        if slow:
            s.vmax = ad.value("max_allowable_airspeed")
            s.fmc = rd(gd, "fmc_status", "guidance")
            s.tgt_alt = gd.value("target_altitude")
            s.tgt_cas = gd.value("target_airspeed")
            s.tgt_mach = gd.value("target_mach")
            s.dtk = gd.value("desired_track")
            s.dtg = gd.value("distance_to_go")
            s.n1_lim = gd.value("n1_limit")
            s.vref = gd.value("vref")
            s.v2 = gd.value("v2")
            s.vr = gd.value("vr")
            s.rwy = inputs["ils"].value("runway_heading")
            s.flap_lever = inputs["flaps"].value("flap_lever")
            s.gear = inputs["gear"].value("gear_status")
            s.fallback_slow = fb
        s.ra = rd(inputs["radio_altitude"], "radio_height", "radio_altitude")
        il = inputs["ils"]
        s.loc = rd(il, "localizer_deviation", "ils")
        s.gsd = il.value("glideslope_deviation")
        s.n1 = [v.value("n1_actual") for v in inputs["engines"]]
        if slow:
            s.reverser = any((v.value("eec_status") or {}).get("reverser_deployed") for v in inputs["engines"])
        s.mcp = inputs["mcp"].value("mcp_discrete") if "mcp" in inputs else None
        fb = fb or s.fallback_slow
        s.fallback = fb
        f = self.failures.get("wrong_input")
        if f is not None:
            which = str(f.params.get("input", "pitch"))
            v = f.param("value", 5.0)
            if which == "pitch" and s.theta is not None:
                s.theta += v * DEG
            elif which == "roll" and s.phi is not None:
                s.phi += v * DEG
            elif which == "heading" and s.psi is not None:
                s.psi = (s.psi + v * DEG) % (2 * math.pi)
            elif which == "cas" and s.cas is not None:
                s.cas += v * KT
                if s.tas is not None:
                    s.tas += v * KT * s.tas / max(s.cas, 30.0)
            elif which == "altitude" and s.h is not None:
                s.h += v * FT
        return s

    # ================================================================== aircraft data
    def _mass_from(self, v: float | None, factor: float, detent: int) -> float | None:
        if v is None or v <= 0:
            return None
        vs = v / factor
        clmax = self.perf.cl_max(self.perf.configuration(int(detent)))
        return 0.5 * RHO0 * vs * vs * self.perf.wing_area * clmax / G0

    def mass(self, phase: int) -> float:
        m = self.mass_ldg if phase >= 4 and self.mass_ldg else (self.mass_to or self.mass_ldg)
        return m if m else self.perf.masses.mtow

    def vs1g(self, detent: int, mass: float) -> float:
        key = (int(detent), int(mass / 200.0))
        v = self._vs_cache.get(key)
        if v is None:
            if len(self._vs_cache) > 256:
                self._vs_cache.clear()
            v = self._vs_cache[key] = self.perf.stall_speed_cas(mass, self.perf.configuration(int(detent)))
        return v

    # ------------------------------------------------------------------ derived signals
    def _derive(self, s: Sensed, dt: float) -> None:
        c = self._last
        gear = s.gear or {}
        self.on_ground = bool(gear.get("weight_on_wheels", 1 if not self.airborne_seen else 0))
        gs = s.gs if s.gs is not None else 0.0
        self.gs_v = gs
        tas = s.tas if s.tas is not None else gs
        self.v = max(tas, 1.0)
        cas = s.cas if s.cas is not None else (tas if s.tas is not None else 0.0)
        self.cas = cas
        hdot = s.ivv if s.ivv is not None else (s.hdot_adc if s.hdot_adc is not None else 0.0)
        self.hdot = hdot
        if self.on_ground or gs < 20.0:
            self.gamma = 0.0
        else:
            self.gamma = math.atan2(hdot, gs)
        nz = s.nz if s.nz is not None else 1.0
        self.gamma_dot = 0.0 if self.on_ground else G0 * (nz * math.cos(s.phi) - math.cos(self.gamma)) / max(self.v, 50.0)
        self.vdot = self.tas_rate(tas, dt)
        self.gs_dot = self.gs_rate(gs, dt)
        # radio height zeroed on the ground (the antenna height above the wheels)
        if s.ra is not None and self.on_ground and not self.airborne_seen and gs < 30.0:
            self.ra_zero(s.ra, dt)
        zero = self.ra_zero.y or 0.0
        self.h_rwy = None if s.ra is None else s.ra - zero
        if self.on_ground and not self.airborne_seen and s.h is not None and self.h_rwy is not None:
            self.field_elevation = s.h - self.h_rwy
        # mass from the V-speeds
        fmc = s.fmc or {}
        phase = int(fmc.get("phase", c.get("phase", 1)))
        c["phase"] = phase
        self.phase = phase
        if s.v2 is not None and (self.mass_to is None or not self.airborne_seen):
            tof = fmc.get("takeoff_flap") or self.flap_lever
            self.mass_to = self._mass_from(s.v2, 1.18, tof)
        if s.vref is not None:
            self.mass_ldg = self._mass_from(s.vref, 1.23, self.landing_flap)
        m = self.mass(phase)
        # configuration and its speeds
        fl = s.flap_lever or {}
        lever_pos = int(fl.get("lever_position", self.flap_lever))
        self.flap_lever = lever_pos
        in_transit = bool(fl.get("in_transit", 0))
        if not in_transit:
            self.flap_settled_detent = lever_pos
        prev = getattr(self, "flap_settled_detent", lever_pos)
        self.flaps_settled = not in_transit
        self.flap_actual = prev
        low, high = min(prev, lever_pos), max(prev, lever_pos)
        self.v_floor = 1.23 * self.vs1g(low, m)
        self.v_mm_now = 1.3 * self.vs1g(low, m)
        vfe = self.vfe_by_detent[high]
        vmo = s.vmax if s.vmax is not None else self.perf.limits.vmo_cas
        if "lever_down" in gear:
            self.gear_lever_down = bool(gear["lever_down"])
        gear_down = bool(gear.get("nose_down_locked", 1)) or bool(gear.get("in_transit", 0)) or self.gear_lever_down
        vle = self.perf.limits.vle_cas if gear_down else math.inf
        self.v_limit = min(vmo, vfe, vle)                     # protection limit (CAS)
        self.v_cap = min(vmo - 10 * KT, vfe - 5 * KT, vle - 10 * KT)   # highest speed target
        self.mass_now = m
        # ILS: distance to the threshold, deviations in metres, complementary filters
        self._ils(s, dt)

    def _ils(self, s: Sensed, dt: float) -> None:
        d = None
        if s.dtg is not None and s.dtk is not None and s.rwy is not None and abs(wrap(s.dtk - s.rwy)) < 10 * DEG:
            d = s.dtg
        elif self.h_rwy is not None and self.h_rwy > 0:
            d = self.h_rwy / math.tan(GLIDE_PATH_RAD) - GS_ANTENNA_PAST_THRESHOLD_M
        if d is None:
            d = 10 * NM
        self.d_thr = d = clamp(d, 0.0, 25 * NM)
        if s.loc is not None and s.rwy is not None and s.chi is not None:
            scale = LOC_HALF_WIDTH_M / LOC_DDM_HALF_WIDTH * (d + LOC_ANTENNA_PAST_THRESHOLD_M) / LOC_ANTENNA_PAST_THRESHOLD_M
            y_meas = -s.loc * scale                  # + right of the course (loc + = fly right)
            ydot_irs = self.gs_v * math.sin(wrap(s.chi - s.rwy))
            if self.loc_y is None:
                self.loc_y = y_meas
                self.loc_bias = 0.0
            else:
                # second-order complementary filter: the IRS lateral rate, its bias (a track error of
                # a few tenths of a degree is a few tenths of m/s) estimated against the beam
                e = y_meas - self.loc_y
                self.loc_y += (ydot_irs - self.loc_bias + LOC_K1 * e) * dt
                self.loc_bias -= LOC_K2 * e * dt
            self.loc_ydot = ydot_irs - self.loc_bias
            # the track relative to the course, corrected with the estimated bias
            self.loc_track = s.rwy + math.asin(clamp(self.loc_ydot / max(self.gs_v, 30.0), -0.9, 0.9))
            self.loc_y_meas = y_meas
        else:
            self.loc_y = None
        if s.gsd is not None:
            dg = max(d + GS_ANTENNA_PAST_THRESHOLD_M, 300.0)
            dev = s.gsd / GS_DDM_PER_RAD * dg      # + above the path (gs + = fly down)
            path_rate = -self.gs_v * math.tan(GLIDE_PATH_RAD)
            if self.gs_dev is None:
                self.gs_dev = dev
            else:
                tau = 3.0
                self.gs_dev += ((self.hdot - path_rate) + (dev - self.gs_dev) / tau) * dt
            self.gs_dev_meas = dev
        else:
            self.gs_dev = None
