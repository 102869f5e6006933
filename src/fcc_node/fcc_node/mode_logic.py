"""FCC mode logic: the MCP word and selections, take-off, LNAV/VNAV engagement, altitude
capture, VNAV speed/path/level, FLCH, V/S, ALT HOLD, HDG, LOC/G/S capture, FLARE, ROLL-OUT,
the autothrottle modes and the reversions.
"""
from __future__ import annotations

import math

from avionics_bus.units import FT, KT
from avionics_bus.units import FT_PER_MIN as FPM

from .constants import (
    AP_MIN_ENGAGE_HEIGHT_M,
    AT_HOLD_CAS,
    CAPTURE_ACCEL,
    CREW_DISCONNECT_WARNING_S,
    FLARE_HEIGHT_M,
    GLIDE_PATH_RAD,
    GS_TAU_S,
    LNAV_ENGAGE_HEIGHT_M,
    LOC_DDM_HALF_WIDTH,
    MCP_BUTTONS,
    RETARD_HEIGHT_M,
    TOUCHDOWN_SINK_M_S,
    VNAV_ENGAGE_HEIGHT_M,
)
from .laws import DEG, clamp
from .modes import Autothrottle, Lateral, Vertical
from .sensing import Sensed


class ModeLogicMixin:
    """Step 2 of the FCC: which lateral, vertical and autothrottle modes are active."""

    # ================================================================== MCP stand-in
    def select(self, lateral: str | None = None, vertical: str | None = None, heading_deg: float | None = None,
               altitude_ft: float | None = None, speed_kt: float | None = None, vs_fpm: float | None = None) -> None:
        """MCP selections (there is no MCP bus in the wiring yet; tests and demos use this):
        lateral 'HDG SEL' | 'HDG HOLD' | 'LNAV'; vertical 'FLCH' | 'V/S' | 'ALT HOLD' | 'VNAV'; with the
        MCP heading (true), altitude, speed (CAS) and vertical speed. Applied at the next step."""
        self._pending_select = {"lateral": lateral, "vertical": vertical, "heading": heading_deg,
                                "altitude": altitude_ft, "speed": speed_kt, "vs": vs_fpm}

    def _mcp(self, s: Sensed) -> None:
        """The MCP word: the buttons pressed since the last word (0 -> 1 changes) and the
        A/T ARM switch. A missing word changes nothing (the last position holds, no press)."""
        self._mcp_edges = set()
        w = s.mcp
        if w is None:
            return
        for b in MCP_BUTTONS:
            v = int(w.get(b, 0))
            if v and not self._mcp_last[b]:
                self._mcp_edges.add(b)
            self._mcp_last[b] = v
        self.at_armed = bool(w.get("at_arm", 0))

    def pressed(self, button: str) -> bool:
        """``button`` was pressed on the MCP (seen this step)."""
        return button in self._mcp_edges

    # ------------------------------------------------------------------ modes
    def _peer_mode(self, field: str, value) -> bool:
        """Mode synchronisation: another good channel's FMA already shows ``value`` in ``field``.
        Each channel makes a discrete transition (capture, flare, retard) on its own data, or
        when a good peer has made it and the transition's own arming conditions hold here, so
        the three channels change mode within a frame of each other (their sensors would
        otherwise spread a capture over several frames and the commands apart)."""
        for c, x in self._xch.items():
            if x is not None and not self.monitor.isolated[c]:
                f = x.get("fma")
                if f and f.get(field) == int(value):
                    return True
        return False

    def _capture_band(self) -> float:
        return max(50 * FT, self.hdot * self.hdot / CAPTURE_ACCEL)

    def _start_capture(self, target: float, h: float) -> None:
        dh = target - h
        if abs(self.hdot) > 0.3 and dh * self.hdot > 0:
            self.cap_tau = clamp(abs(dh / self.hdot), 4.0, 30.0)
        else:
            self.cap_tau = 8.0
        self.cap_target = target
        self.cap_started = self.t
        self.ver = Vertical.ALT_CAP
        self._event(f"ALT capture {target / FT:.0f} ft (tau {self.cap_tau:.1f} s)")

    def _capture_due(self, target: float | None, h: float | None) -> bool:
        if target is None or h is None:
            return False
        dh = target - h
        if abs(dh) < 20 * FT:
            return True
        band = self._capture_band()
        if dh * self.hdot > 0 and abs(dh) <= band:
            return True
        return dh * self.hdot > 0 and abs(dh) <= 2.0 * band + 100 * FT and self._peer_mode("vertical_mode", Vertical.ALT_CAP)

    def _capture_done(self, target: float, h: float) -> bool:
        """The capture ends within 20 ft, or after 3 time constants when level (the three ADCs'
        altitudes differ by their static-source errors, tens of feet at cruise Mach)."""
        if abs(self.hdot) >= 200 * FPM:
            return False
        dh = abs(target - h)
        if dh < 20 * FT:
            return True
        if dh < 100 * FT and self._peer_done():
            return True
        return dh < 60 * FT and self.t - getattr(self, "cap_started", self.t) > 4.0 * self.cap_tau

    def _peer_done(self) -> bool:
        return (self._peer_mode("vertical_mode", Vertical.VNAV_PTH) if self.vnav
                else self._peer_mode("vertical_mode", Vertical.ALT_HOLD))

    def _modes(self, s: Sensed, dt: float) -> None:
        fmc = s.fmc or {}
        phase = self.phase
        self._apply_selection(s)
        if self.pressed("ap_disconnect") and self.ap_engaged:
            self._disconnect("crew: MCP disconnect switch", warn_s=CREW_DISCONNECT_WARNING_S)
        self._modes_inner(s, dt, fmc, phase)
        if not self.at_armed:
            self.at = Autothrottle.OFF

    def _modes_inner(self, s: Sensed, dt: float, fmc: dict, phase: int) -> None:
        # --------------------------------------------------- on the ground
        if self.on_ground:
            if not self.airborne_seen:
                self.lat, self.ver = Lateral.TOGA, Vertical.TOGA
                if self.pressed("toga") and not self.toga_pressed:
                    self.toga_pressed = True
                    self._event("TO/GA")
                if not self.toga_pressed:
                    self.at = Autothrottle.OFF
                else:
                    self.at = Autothrottle.THR_REF if self.cas < AT_HOLD_CAS else Autothrottle.HOLD
                if s.chi is not None and self.gs_v > 10.0:
                    self.takeoff_track = s.chi
                elif s.psi is not None and self.takeoff_track is None:
                    self.takeoff_track = s.psi
                vr = s.vr if s.vr is not None else 1.10 * self.vs1g(self.flap_lever, self.mass_now)
                if self.cas >= vr and not self.rotating:
                    self.rotating = True
                    self._event("rotate")
            else:
                if self.touchdown_t is None:
                    self.touchdown_t = self.t
                    self._event("touchdown")
                self.lat = Lateral.ROLLOUT
                if self.ver in (Vertical.FLARE, Vertical.GS) and self.theta_cmd <= 0.5 * DEG:
                    self.ver = Vertical.NONE
                elif self.ver not in (Vertical.FLARE, Vertical.NONE):
                    self.ver = Vertical.FLARE
                # the A/T disconnects when the crew selects reverse (the EECs report the reversers out)
                if s.reverser or self.at == Autothrottle.OFF:
                    self.at = Autothrottle.OFF
                else:
                    self.at = Autothrottle.IDLE
                if self.gs_v < 1.5 and not self.stopped:
                    self.stopped = True
                    self._event("stopped")
            return
        # --------------------------------------------------- airborne
        if not self.airborne_seen:
            self.airborne_seen = True
            self._event("lift-off")
        h_rwy = self.h_rwy
        high = h_rwy is None
        # autopilot engagement: the crew's CMD on the MCP
        if self.pressed("cmd_engage") and not self.ap_engaged:
            if ((high or h_rwy > AP_MIN_ENGAGE_HEIGHT_M) and self.touchdown_t is None
                    and not self.monitor.redundancy_lost and self.monitor.good_channels() >= 2 and self.channel_ok()):
                self.ap_engaged = True
                self._event("autopilot engaged")
            else:
                self._event("CMD refused")
        # lateral
        if self.lat == Lateral.TOGA and self.lnav_armed and (high or h_rwy > LNAV_ENGAGE_HEIGHT_M) and self._lnav_ok(s):
            self.lat = Lateral.LNAV
            self.lnav_armed = False
            self._event("LNAV")
        if self.lat == Lateral.LNAV and not self._lnav_ok(s):
            self._lnav_lost = getattr(self, "_lnav_lost", 0.0) + dt
            if self._lnav_lost > 1.0:
                self.lat = Lateral.HDG_HOLD
                self.hold_heading = s.psi
                self._event("LNAV lost: HDG HOLD")
        else:
            self._lnav_lost = 0.0
        # approach arming: the crew's APP on the MCP
        if self.pressed("app_arm") and not self.loc_armed and self.lat != Lateral.LOC:
            self.loc_armed = self.gs_armed = True
            self._event("APP armed")
        if self.loc_armed and self.loc_y is not None and s.loc is not None and abs(s.loc) <= 1.5 * LOC_DDM_HALF_WIDTH:
            closure = -self.loc_y * self.loc_ydot       # > 0 when closing
            inside = abs(s.loc) <= LOC_DDM_HALF_WIDTH
            if (inside and (abs(self.loc_y) < 150.0 or (closure > 0 and abs(self.loc_y) < 25.0 * abs(self.loc_ydot)))
                    or self._peer_mode("lateral_mode", Lateral.LOC)):
                self.lat = Lateral.LOC
                self.loc_armed = False
                self.lnav_armed = False
                self._event(f"LOC capture (y {self.loc_y:.0f} m)")
        # vertical
        if self.ver == Vertical.TOGA:
            if high or h_rwy > VNAV_ENGAGE_HEIGHT_M or (
                    h_rwy > 0.75 * VNAV_ENGAGE_HEIGHT_M and self._peer_mode("vertical_mode", Vertical.VNAV_SPD)):
                if self.vnav_armed and self._vnav_ok(s):
                    self._enter_vnav(s)
                elif not self.vnav_armed and self.mcp["altitude"] is not None:
                    self.ver = Vertical.FLCH
            if self.at == Autothrottle.HOLD and (high or h_rwy > VNAV_ENGAGE_HEIGHT_M):
                self.at = Autothrottle.THR_REF
        if (self.gs_armed and self.lat == Lateral.LOC and self.gs_dev is not None
                and self.ver not in (Vertical.GS, Vertical.FLARE)):
            path_rate = self.gs_v * math.tan(GLIDE_PATH_RAD)
            lead = max(5.0, (path_rate + self.hdot) * GS_TAU_S)
            if (-lead < self.gs_dev < 30.0) or (-2.0 * lead < self.gs_dev < 30.0
                                                and self._peer_mode("vertical_mode", Vertical.GS)):
                self.ver = Vertical.GS
                self.gs_armed = False
                self.vnav = False
                self._event(f"G/S capture (dev {self.gs_dev:.1f} m)")
        if self.ver == Vertical.GS and h_rwy is not None and (
                h_rwy <= FLARE_HEIGHT_M or (h_rwy <= 1.5 * FLARE_HEIGHT_M and self._peer_mode("vertical_mode", Vertical.FLARE))):
            self.ver = Vertical.FLARE
            sink = max(-self.hdot, 0.5)
            self.flare_tau = clamp(h_rwy / max(sink - TOUCHDOWN_SINK_M_S, 0.3), 1.5, 8.0)
            self._event(f"FLARE (h {h_rwy / FT:.0f} ft, sink {sink:.2f} m/s)")
        if self.ver == Vertical.FLARE:
            if h_rwy is not None and (h_rwy <= RETARD_HEIGHT_M or (
                    h_rwy <= 2.0 * RETARD_HEIGHT_M and self._peer_mode("autothrottle_mode", Autothrottle.RETARD))):
                self.at = Autothrottle.RETARD
        elif self.ver == Vertical.GS:
            self.at = Autothrottle.SPD
        elif self.vnav:
            self._vnav_modes(s, dt)
        elif self.ver in (Vertical.FLCH, Vertical.VS, Vertical.ALT_CAP, Vertical.ALT_HOLD):
            self._mcp_vertical_modes(s)

    def _lnav_ok(self, s: Sensed) -> bool:
        f = s.fmc or {}
        return s.roll_cmd is not None and bool(f.get("lnav_valid", 1))

    def _vnav_ok(self, s: Sensed) -> bool:
        f = s.fmc or {}
        return s.tgt_alt is not None and (s.tgt_cas is not None or s.tgt_mach is not None) and bool(f.get("vnav_valid", 1))

    def _enter_vnav(self, s: Sensed) -> None:
        self.vnav = True
        self.vnav_armed = False
        self.vnav_state = "spd"
        self.ver = Vertical.VNAV_SPD
        self._event("VNAV")

    def _vnav_modes(self, s: Sensed, dt: float) -> None:
        if not self._vnav_ok(s):
            self._vnav_lost = getattr(self, "_vnav_lost", 0.0) + dt
            if self._vnav_lost > 1.0:
                self.vnav = False
                self.mcp["altitude"] = self.mcp["altitude"] or self.cap_target or self.h_hold or s.h
                self.ver = Vertical.ALT_HOLD
                self.h_hold = s.h
                self.at = Autothrottle.SPD
                self.mcp["speed"] = self.mcp["speed"] or self.cas
                self._event("VNAV lost: ALT HOLD")
            return
        self._vnav_lost = 0.0
        fmc = s.fmc or {}
        h = s.h
        ht = s.tgt_alt
        descending_phase = self.phase >= 4
        path = bool(fmc.get("vnav_path")) and descending_phase and s.tgt_vs is not None and s.vdev is not None
        st = self.vnav_state
        if st == "level":
            if abs(ht - self.h_hold) > 100 * FT:
                st = "path" if (path and ht < h) else "spd"
        elif st == "cap":
            if self.cap_target is None or abs(ht - self.cap_target) > 100 * FT:
                st = "path" if (path and ht < h) else "spd"
            elif self._capture_done(ht, h):
                st = "level"
                self.h_hold = ht
        elif st == "spd":
            if path and ht < h and s.vdev < 300 * FT:
                st = "path"
            elif self._capture_due(ht, h):
                self._start_capture(ht, h)
                st = "cap"
        elif st == "path":
            if not path:
                st = "spd"
            elif self._capture_due(ht, h):
                self._start_capture(ht, h)
                st = "cap"
        if st != self.vnav_state:
            self._event(f"VNAV {self.vnav_state} -> {st}")
            if st == "level" and self.h_hold is None:
                self.h_hold = ht
        self.vnav_state = st
        self.ver = {"spd": Vertical.VNAV_SPD, "path": Vertical.VNAV_PTH, "cap": Vertical.ALT_CAP,
                    "level": Vertical.VNAV_PTH}[st]
        # autothrottle
        if st in ("level", "cap"):
            self.at = Autothrottle.SPD
        elif st == "spd":
            if ht > h:
                self.at = Autothrottle.THR_REF
            else:
                self._idle_hold()
        else:   # path descent
            tgt = self._speed_target(s)
            if self.at == Autothrottle.SPD and self.cas < tgt - 2 * KT:
                pass
            elif self.cas < tgt - 10 * KT or s.tgt_vs > -300 * FPM:
                self.at = Autothrottle.SPD
            elif self.at == Autothrottle.SPD and self.cas > tgt + 2 * KT and s.tgt_vs < -500 * FPM:
                self.at = Autothrottle.IDLE
            elif self.at not in (Autothrottle.SPD,):
                self._idle_hold()

    def _idle_hold(self) -> None:
        if self.at not in (Autothrottle.IDLE, Autothrottle.HOLD):
            self.at = Autothrottle.IDLE
        if self.at == Autothrottle.IDLE and self.lever.u <= 0.001:
            self.at = Autothrottle.HOLD

    def _mcp_vertical_modes(self, s: Sensed) -> None:
        ht = self.mcp["altitude"]
        h = s.h
        if self.ver in (Vertical.FLCH, Vertical.VS):
            if self._capture_due(ht, h):
                self._start_capture(ht, h)
        elif self.ver == Vertical.ALT_CAP:
            if self._capture_done(ht, h):
                self.ver = Vertical.ALT_HOLD
                self.h_hold = ht
        if self.ver == Vertical.FLCH:
            if ht is not None and ht > h:
                self.at = Autothrottle.THR_REF
            else:
                self._idle_hold()
        else:
            self.at = Autothrottle.SPD

    def _apply_selection(self, s: Sensed) -> None:
        sel = self._pending_select
        if not sel:
            return
        self._pending_select = None
        for k in ("heading", "altitude", "speed", "vs"):
            v = sel[k]
            if v is not None:
                self.mcp[k] = {"heading": v * DEG, "altitude": v * FT, "speed": v * KT, "vs": v * FPM}[k]
        lat, ver = sel["lateral"], sel["vertical"]
        if lat == "HDG SEL":
            self.lat = Lateral.HDG_SEL
            self.lnav_armed = False
        elif lat == "HDG HOLD":
            self.lat = Lateral.HDG_HOLD
            self.hold_heading = s.psi
        elif lat == "LNAV":
            self.lnav_armed = True
            if self.airborne_seen and self._lnav_ok(s):
                self.lat = Lateral.LNAV
                self.lnav_armed = False
        if ver is not None and self.airborne_seen:
            self.vnav = False
            if ver == "VNAV":
                self._enter_vnav(s)
            elif ver == "FLCH":
                self.ver = Vertical.FLCH
                self.mcp["speed"] = self.mcp["speed"] or self.cas
            elif ver == "V/S":
                self.ver = Vertical.VS
                self.mcp["vs"] = self.mcp["vs"] if self.mcp["vs"] is not None else self.hdot
            elif ver == "ALT HOLD":
                self.ver = Vertical.ALT_HOLD
                self.h_hold = s.h
                self.mcp["altitude"] = s.h
            if self.mcp["speed"] is None:
                self.mcp["speed"] = self.cas
        self._event(f"MCP select {sel}")
