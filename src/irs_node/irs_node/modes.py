"""IRS modes: the mode selector, fast realign, heading entry, the mode changes (power-up,
alignment, NAV, ATT, shut-down) and the alignment step with the FMC's position entry.
"""
from __future__ import annotations

from avionics_bus.units import DEG
from avionics_common import earth

from .attitude_reference import AttitudeReference
from .constants import (
    AIRBORNE_TAS,
    ALIGN,
    ATT,
    ERECT_TIME_S,
    FAST_REALIGN_S,
    LEVEL_TIME_S,
    MOTION_FLAG_HOLD_S,
    NAV,
    OFF,
    REALIGN_MAX_GS,
    SELECTOR_POSITIONS,
    _hypot,
)
from .strapdown import (
    ALIGN_MAX_LAT,
    Alignment,
    Strapdown,
    StrapdownState,
    alignment_time,
)


class ModesMixin:
    """The unit's mode changes and its alignment."""

    # ================================================================ crew / maintenance
    def set_mode_selector(self, position: str) -> None:
        """The mode selector unit: OFF, ALIGN, NAV, ATT.

        OFF: the position is stored and the unit shuts down (silent). OFF -> ALIGN/NAV:
        power-up and a full alignment (at ALIGN the unit holds aligned until NAV).
        NAV -> ALIGN on the ground: fast realign. NAV/ALIGN -> ATT: ATT mode (attitude
        and heading kept from NAV). ATT -> NAV has no effect: the unit needs an
        alignment (OFF, then NAV, on the ground)."""
        if position not in SELECTOR_POSITIONS:
            raise ValueError(f"selector {position!r} is not one of {', '.join(SELECTOR_POSITIONS)}")
        old, self.selector = self.selector, position
        if position == OFF:
            self._store_position()
            self._shut_down()
            return
        if self.mode == OFF:
            if old == OFF and not self._unpowered:
                self._powerup_pending = True
            return
        if position == ATT and self.mode != ATT:
            self._enter_att(retain=self.mode == NAV)
        elif position == ALIGN and self.mode == NAV:
            self.fast_realign()

    def fast_realign(self) -> bool:
        """Fast realignment on the ground after a flight: accepted only in NAV with the
        IRS ground speed below 20 kt; 30 s of levelling (restarted by motion); velocity
        zeroed, heading kept, position kept or taken from an FMC entry; back to NAV
        (or held in ALIGN when the selector is at ALIGN). Returns whether it started."""
        if self.mode != NAV or self.sd is None or "power_loss" in self.failures:
            return False
        vn, ve, _ = self.sd.state.vel_ned
        if _hypot(vn, ve) > REALIGN_MAX_GS:
            return False
        st = self.sd.state
        self._realign_heading = st.euler()[2]
        self.align_position = (st.lat, st.lon, st.height)
        self.position_entered = False
        self._begin_alignment(fast=True)
        return True

    def set_heading(self, magnetic_heading: float) -> None:
        """The crew's heading entry in ATT mode (magnetic, rad)."""
        if self.att is not None:
            self.att.set_heading(magnetic_heading + self.att.variation)

    # ================================================================ mode changes
    def _shut_down(self) -> None:
        self.mode = OFF
        self.sd = self.att = self.align = None
        self.fast_realigning = False
        self.nav_since = None
        self._powerup_pending = False
        self._last_imu = None
        self._level = None

    def _store_position(self) -> None:
        if self.mode == NAV and self.sd is not None:
            s = self.sd.state
            self.stored_position = (s.lat, s.lon, s.height)

    def _power_up(self, tas: float | None, hp: float | None) -> None:
        self._powerup_pending = False
        self.align_fault = False
        if self.selector == OFF:
            self.mode = OFF
            return
        if self.selector == ATT or (tas is not None and tas >= AIRBORNE_TAS):
            lat, lon, h = self.stored_position
            self.att = AttitudeReference(lat, self.magvar(lat, lon, h), h if hp is None else hp,
                                         heading_set=False, erect_s=ERECT_TIME_S, baro_tau=self.baro_tau)
            self.mode = ATT
            self.sd = self.align = None
            return
        self.align_position = self.stored_position
        self.position_entered = False
        self._begin_alignment(fast=False)

    def _begin_alignment(self, fast: bool) -> None:
        lat, _, h = self.align_position
        self.mode = ALIGN
        self.fast_realigning = fast
        self._align_frames = 0
        self._level = None
        if fast:
            self.align = Alignment(lat, h, duration=FAST_REALIGN_S, coarse_time=FAST_REALIGN_S)
        else:
            self.align = Alignment(lat, h, duration=self.alignment_duration, coarse_time=LEVEL_TIME_S)
            self.sd = None
            self.align_fault = abs(lat) > ALIGN_MAX_LAT
        self.nav_since = None

    def _start_nav(self, state: StrapdownState) -> None:
        if self.sd is None:
            self.sd = Strapdown(state, baro_tau=self.baro_tau)
        else:
            self.sd.reset(state)
        self.mode = NAV
        self.align = None
        self.att = None
        self.fast_realigning = False
        self.align_fault = False
        self.nav_since = self.t
        self._free_vertical_s = 0.0
        self._store_at = self.t

    def _enter_att(self, retain: bool) -> None:
        lat, lon, h = self.stored_position
        if retain and self.sd is not None:
            s = self.sd.state
            lat, lon = s.lat, s.lon
            var = self.magvar(s.lat, s.lon, s.height)
            self.att = AttitudeReference(lat, var, s.height, quat=s.quat_bn, heading_set=True,
                                         vertical_speed=-s.vel_ned[2], baro_tau=self.baro_tau)
            self.att.dacc = self.sd.vertical_accel_correction
            self.stored_position = (s.lat, s.lon, s.height)
        else:
            self.att = AttitudeReference(lat, self.magvar(lat, lon, h), h, heading_set=False,
                                         erect_s=ERECT_TIME_S, baro_tau=self.baro_tau)
        self.mode = ATT
        self.sd = None
        self.align = None
        self.fast_realigning = False
        self.nav_since = None

    def _align_step(self, inputs, imu, hp, dt: float) -> None:
        entry = self._position_entry(inputs)
        al = self.align
        if entry is not None and (entry[0], entry[1]) != self.align_position[:2]:
            self.position_entered = True
            h = self.align_position[2]
            old_lat = self.align_position[0]
            self.align_position = (entry[0], entry[1], h)
            if not self.fast_realigning:
                if abs(entry[0] - old_lat) > 1.0 * DEG:
                    self._begin_alignment(fast=False)       # a new latitude: start again
                    al = self.align
                else:
                    al.latitude = entry[0]
                    if self.alignment_duration is None:
                        al.duration = alignment_time(entry[0])
                self.align_fault = abs(entry[0]) > ALIGN_MAX_LAT
        if imu is None:
            return
        al.add(imu[0], imu[1], dt)
        self._align_frames += 1
        block = self._align_frames % max(1, round(al.block_s / dt)) == 0
        if not block:
            return
        if al.motion_detected:
            self._motion_until = self.t + MOTION_FLAG_HOLD_S
            self.align_restarts += 1
            al.restart()
            self._align_frames = 0
            self._level = None
            return
        if not self.fast_realigning and al.elapsed >= LEVEL_TIME_S - 1e-9:
            r = al.result()
            self._level = (r.roll, r.pitch)
        if not al.complete:
            return
        r = al.result()
        if self.fast_realigning:
            if r.fault in ("MOTION", "NO_DATA"):
                al.restart()
                self._align_frames = 0
                return
            if self.selector == ALIGN:
                return                                    # held, aligned, until NAV is selected
            lat, lon, h = self.align_position
            q = earth.quat_from_euler(r.roll, r.pitch, self._realign_heading)
            self._start_nav(StrapdownState(self.t, lat, lon, h if hp is None else hp, (0.0, 0.0, 0.0), q))
            return
        if not r.ok:
            self.align_fault = True
            if r.fault in ("MOTION", "NO_DATA"):
                al.restart()
                self._align_frames = 0
            return
        self.align_fault = False
        if self.selector != NAV:
            return                                        # aligned; ALIGN held until NAV
        lat, lon, h = self.align_position
        self._start_nav(r.state(self.t, lat, lon, h if hp is None else hp))

    @staticmethod
    def _position_entry(inputs):
        if "position_entry" not in inputs:
            return None
        port = inputs["position_entry"]
        lat = port.value("set_latitude")
        lon = port.value("set_longitude")
        if lat is None or lon is None:
            return None
        return lat, lon
