"""FCC commands: speed targets and the control laws of each mode (roll, pitch attitude and
thrust-lever commands with their limits and protections).
"""
from __future__ import annotations

import math

from avionics_bus.units import FT, KT
from avionics_bus.units import FT_PER_MIN as FPM

from . import laws
from .constants import (
    ALT_HOLD_TAU_S,
    DEROTATION_RATE,
    FLARE_LEAD_S,
    GLIDE_PATH_RAD,
    GS_TAU_S,
    PATH_TAU_S,
    PITCH_CMD_RATE,
    ROTATION_RATE,
    SPD_LEVER_RATE,
    TOUCHDOWN_SINK_M_S,
)
from .laws import DEG, clamp, mid, wrap
from .modes import Autothrottle, Lateral, Vertical
from .sensing import Sensed


class CommandsMixin:
    """Step 3 of the FCC: the commanded attitudes and levers."""

    # ------------------------------------------------------------------ speeds
    def _speed_target(self, s: Sensed) -> float:
        """The CAS the modes hold (m/s), limited by the configuration."""
        if self.ver == Vertical.TOGA:
            v2 = s.v2 if s.v2 is not None else 1.18 * self.vs1g(self.flap_lever, self.mass_now)
            return min(v2 + 10 * KT, self.v_cap)
        fmc = s.fmc or {}
        if self.vnav or self.ver in (Vertical.GS, Vertical.FLARE) or self.mcp["speed"] is None:
            tgt = s.tgt_cas if s.tgt_cas is not None else self._last.get("tgt_cas", self.cas)
            if fmc.get("mach_target") and s.tgt_mach is not None and s.mach:
                tgt = self.cas * s.tgt_mach / s.mach
            self._last["tgt_cas"] = tgt
        else:
            tgt = self.mcp["speed"]
        if self.flap_lever >= self.landing_flap and s.vref is not None:
            tgt = max(tgt, s.vref + 5 * KT)
        elif self.airborne_seen:
            tgt = max(tgt, self.v_mm_now)
        return min(tgt, self.v_cap)

    def _speed_error(self, s: Sensed, target_cas: float) -> float:
        """TAS error (m/s) of a CAS target."""
        return (target_cas - self.cas) * self.v / max(self.cas, 30.0)

    # ------------------------------------------------------------------ laws
    def _laws(self, s: Sensed, dt: float) -> dict:
        n = self.n_engines
        n1s = [x for x in s.n1 if x is not None]
        n1_avg = sum(n1s) / len(n1s) if n1s else None
        # ------------------------------------------------ ground: take-off roll
        if self.on_ground:
            self.eq_pitch.decay(dt)
        if self.on_ground and not self.airborne_seen:
            # levers at idle until the crew's TO/GA (and the A/T armed), then to the take-off rating
            u = self.lever.toward(1.0 if (self.toga_pressed and self.at_armed) else 0.0, 0.5, dt)
            if self.rotating:
                self.theta_cmd = min(self.theta_cmd + ROTATION_RATE * dt, self.procedures.rotation_pitch)
            else:
                self.theta_cmd = 0.0
            self.roll.reset(0.0)
            self.pitch.reset(None)
            return {"pitch": self.theta_cmd, "roll": 0.0, "levers": (u,) * n}
        # ------------------------------------------------ ground: roll-out
        if self.on_ground:
            self.theta_cmd = max(0.0, min(self.theta_cmd, s.theta) - DEROTATION_RATE * dt)
            self.roll.reset(0.0)
            # the levers to idle (the crew has them in hand for the reverse)
            return {"pitch": self.theta_cmd, "roll": 0.0, "levers": (self.lever.toward(0.0, 1.0, dt),) * n}
        # ------------------------------------------------ airborne
        bank = self._lateral(s)
        roll_cmd = self.roll.command(bank, s.phi, dt)
        theta_cmd = self.eq_pitch.apply(self._vertical(s, dt), self._others("pitch"), dt,
                                        active=self.ver != Vertical.FLARE)
        u = self._autothrottle(s, dt, n1_avg)
        return {"pitch": theta_cmd, "roll": roll_cmd, "levers": (u,) * n}

    def _lateral(self, s: Sensed) -> float:
        v = self.v
        h_rwy = self.h_rwy
        limit = self.perf.limits.autopilot_max_bank
        if h_rwy is not None and self.touchdown_t is None and self.phase <= 2 and h_rwy < 400 * FT:
            limit = 10 * DEG
        lat = self.lat
        chi = s.chi if s.chi is not None else s.psi
        if lat == Lateral.TOGA:
            trk = self.takeoff_track if self.takeoff_track is not None else chi
            return laws.bank_for_track(wrap(trk - chi), v, min(limit, 10 * DEG))
        if lat == Lateral.LNAV:
            return clamp(s.roll_cmd if s.roll_cmd is not None else 0.0, -limit, limit)
        if lat == Lateral.HDG_SEL:
            hdg = self.mcp["heading"] if self.mcp["heading"] is not None else s.psi
            return laws.bank_for_track(wrap(hdg - s.psi), v, limit)
        if lat == Lateral.HDG_HOLD:
            hdg = self.hold_heading if self.hold_heading is not None else s.psi
            return laws.bank_for_track(wrap(hdg - s.psi), v, limit)
        if lat == Lateral.LOC:
            if self.loc_y is None or s.rwy is None:
                return laws.bank_for_track(0.0, v, limit)
            d = max(self.d_thr or 0.0, 0.0)
            l_int = clamp(0.08 * d, 600.0, 2500.0)
            want = s.rwy - math.atan2(self.loc_y, l_int)
            lim = limit if (h_rwy is None or h_rwy > 1000 * FT) else 15 * DEG
            bank = laws.bank_for_track(wrap(want - self.loc_track), v, lim)
            if h_rwy is not None and h_rwy < 100 * FT:
                bank = clamp(bank, -5 * DEG, 5 * DEG)
            return bank
        return 0.0

    def _vertical(self, s: Sensed, dt: float) -> float:
        ver = self.ver
        v_in = math.hypot(self.gs_v, self.hdot) if self.gs_v > 30 else self.v
        gamma, vdot = self.gamma, self.vdot
        h = s.h
        dn = 0.1
        k_g, k_gd = laws.K_GAMMA, laws.K_GAMMA_DOT
        pitch_max = laws.PITCH_MAX
        floor = self.v_floor
        protect_floor = True
        tgt = self._speed_target(s)
        if ver == Vertical.TOGA:
            v2 = s.v2 if s.v2 is not None else 1.18 * self.vs1g(self.flap_lever, self.mass_now)
            floor = v2
            g_t = laws.gamma_for_speed(gamma, vdot, self._speed_error(s, tgt))
            g_t = clamp(g_t, 0.0, 15 * DEG)
            dn = 0.25
            pitch_max = self.procedures.climb_pitch_max
            if self.pitch.gamma_c is None:
                # lift-off: the climb-out law starts at its target, so that the attitude command
                # carries on from the rotation (rate limited below) instead of dipping
                self.pitch.reset(g_t)
        elif ver in (Vertical.VNAV_SPD, Vertical.FLCH):
            ht = s.tgt_alt if self.vnav else self.mcp["altitude"]
            g_t = laws.gamma_for_speed(gamma, vdot, self._speed_error(s, tgt))
            if ht is not None and h is not None and ht < h:
                g_t = clamp(g_t, -7 * DEG, 0.0)
            else:
                g_t = clamp(g_t, 0.0, 12 * DEG)
                pitch_max = self.procedures.climb_pitch_max
        elif ver == Vertical.ALT_CAP:
            ht = self.cap_target if self.cap_target is not None else h
            vs = (ht - h) / self.cap_tau
            g_t = laws.gamma_for_vs(vs, v_in)
        elif ver in (Vertical.ALT_HOLD, Vertical.VNAV_PTH) and (ver == Vertical.ALT_HOLD or self.vnav_state == "level"):
            ht = self.h_hold if self.h_hold is not None else h
            if self.h_hold is None:
                self.h_hold = h
            vs = clamp((ht - h) / ALT_HOLD_TAU_S, -1000 * FPM, 1000 * FPM)
            g_t = laws.gamma_for_vs(vs, v_in)
        elif ver == Vertical.VNAV_PTH:   # path descent
            vs = s.tgt_vs - s.vdev / PATH_TAU_S
            vs = clamp(vs, -4000 * FPM, 500 * FPM)
            g_t = laws.gamma_for_vs(vs, v_in)
        elif ver == Vertical.VS:
            g_t = laws.gamma_for_vs(self.mcp["vs"] or 0.0, v_in)
        elif ver == Vertical.GS:
            path_rate = -self.gs_v * math.tan(GLIDE_PATH_RAD)
            dev = self.gs_dev if self.gs_dev is not None else 0.0
            vs = path_rate - dev / GS_TAU_S
            g_t = laws.gamma_for_vs(clamp(vs, -12.0, 2.0), v_in)
            dn = 0.15
            if self.h_rwy is not None and self.h_rwy < 100 * FT:
                protect_floor = False
        elif ver == Vertical.FLARE:
            hr = max(self.h_rwy if self.h_rwy is not None else 0.0, 0.0)
            tau = self.flare_tau or 3.0
            vs = -(hr / tau) - TOUCHDOWN_SINK_M_S - FLARE_LEAD_S * self.hdot / tau
            g_t = laws.gamma_for_vs(vs, v_in)
            dn = 0.25
            k_g, k_gd = 2.0, 1.2
            protect_floor = False
        else:
            g_t = gamma
        # speed protections (VMO/MMO, VFE, VLE above; the configuration's floor below)
        if self.cas > self.v_limit - 15 * KT:
            g_lo = laws.gamma_for_speed(gamma, vdot, self._speed_error(s, self.v_limit - 3 * KT), k=0.3)
            g_t = max(g_t, g_lo)
        if protect_floor and self.cas < floor + 15 * KT:
            g_hi = laws.gamma_for_speed(gamma, vdot, self._speed_error(s, floor + 3 * KT), k=0.3)
            g_t = min(g_t, g_hi)
        g_t = clamp(g_t, -8 * DEG, 15 * DEG)
        theta_cmd = self.pitch.attitude(g_t, s.theta, gamma, self.gamma_dot, self.v, dt, dn=dn, k_gamma=k_g,
                                        k_gamma_dot=k_gd, pitch_max=pitch_max)
        if ver == Vertical.TOGA:
            # from the rotation attitude, pitch up no faster than the rotation rate
            theta_cmd = min(theta_cmd, self.theta_cmd + ROTATION_RATE * dt)
        # mode transitions become ramps (the plant's attitude loop is limited to 3 deg/s anyway)
        theta_cmd = clamp(theta_cmd, self.theta_cmd - PITCH_CMD_RATE * dt, self.theta_cmd + PITCH_CMD_RATE * dt)
        self.theta_cmd = theta_cmd
        return theta_cmd

    def _autothrottle(self, s: Sensed, dt: float, n1_avg: float | None) -> float:
        at = self.at
        lv = self.lever
        n1_lim = s.n1_lim
        if at == Autothrottle.THR_REF:
            fmc = s.fmc or {}
            if int(fmc.get("rating", 1)) == 1 or n1_lim is None or n1_avg is None:
                u = lv.toward(1.0, 0.5, dt)
            else:
                u = lv.n1(n1_lim - n1_avg, dt, k=0.8)
        elif at == Autothrottle.SPD:
            tgt = self._speed_target(s)
            u_max = 1.0
            u0 = lv.u
            lv.speed(self._speed_error(s, tgt), self.vdot, dt, u_max)
            lv.u = clamp(lv.u, u0 - SPD_LEVER_RATE * dt, u0 + SPD_LEVER_RATE * dt)
            u = lv.u
            if n1_lim is not None and n1_avg is not None and n1_avg > n1_lim:
                lv.u = max(0.0, lv.u - 0.8 * (n1_avg - n1_lim) * dt)
                u = lv.u
        elif at in (Autothrottle.IDLE, Autothrottle.RETARD):
            u = lv.toward(0.0, 0.15 if at == Autothrottle.IDLE else 0.35, dt)
        else:   # HOLD, OFF
            u = lv.u
        if at not in (Autothrottle.RETARD,) and self.lever.u >= 0.0:
            lv.equalise(self._lever_mid(), dt)
        return clamp(lv.u, 0.0, 1.0)

    def _others(self, axis: str) -> list:
        """The good other channels' last commands of an axis (for the equalisers)."""
        return [x[axis] for c, x in self._xch.items() if x is not None and not self.monitor.isolated[c]]

    def _lever_mid(self):
        vals = [self.lever.u]
        for c, x in self._xch.items():
            if x is not None and not self.monitor.isolated[c]:
                vals.append(x.get("lever"))
        return mid(vals) if len(vals) >= 2 else None
