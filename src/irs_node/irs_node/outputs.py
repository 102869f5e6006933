"""IRS outputs: the labels of each mode (NAV, ALIGN, ATT), failure warnings, the 270 discrete word.
"""
from __future__ import annotations

import math

from avionics_bus.a429 import Status
from avionics_bus.runner import Out
from avionics_common.earth import OMEGA_IE, WGS84_A, WGS84_E2

from .constants import (
    ALIGN,
    ATT,
    ATTITUDE_DERIVED,
    DATA_LABELS,
    FREE_VERTICAL_COAST_S,
    MAGVAR_EVERY_STEPS,
    NAV,
    TRACK_MIN_GS,
    TWO_PI,
    WIND_MIN_TAS,
    _asin,
    _atan2,
    _cos,
    _euler,
    _hypot,
    _sin,
    _sqrt,
    _wrap_pi,
)

_FW = Out(None, Status.FAILURE_WARNING)
_TOTAL_FAIL = {n: _FW for n in DATA_LABELS}
_GYRO_FAIL = {n: _FW for n in ATTITUDE_DERIVED}


class OutputsMixin:
    """What the unit transmits."""

    # ================================================================ outputs
    def _outputs(self, tas: float | None) -> dict:
        if "total" in self.failures or self._imu_fault:
            return {**_TOTAL_FAIL, "irs_discrete": self._discrete(iru_fault=1)}
        mode = self.mode
        if mode == NAV:
            out = self._nav_outputs(tas)
        elif mode == ALIGN:
            out = self._align_outputs()
        else:
            out = self._att_outputs()
        if "gyro_failure" in self.failures:
            out.update(_GYRO_FAIL)
            out["irs_discrete"] = self._discrete(iru_fault=1, attitude_invalid=1)
        else:
            out["irs_discrete"] = self._discrete()
        return out

    def _nav_outputs(self, tas: float | None) -> dict:
        # The strapdown's state read directly (``Strapdown.outputs()`` builds a dataclass
        # and costs as much as the integration step; test_irs_core checks both agree).
        sd = self.sd
        lat, lon, h = sd._lat, sd._lon, sd._h
        vn, ve, vd = sd._vn, sd._ve, sd._vd
        w, x, y, z = sd._q
        c11 = 1.0 - 2.0 * (y * y + z * z)
        c12 = 2.0 * (x * y - w * z)
        c13 = 2.0 * (x * z + w * y)
        c21 = 2.0 * (x * y + w * z)
        c22 = 1.0 - 2.0 * (x * x + z * z)
        c23 = 2.0 * (y * z - w * x)
        c31 = 2.0 * (x * z - w * y)
        c32 = 2.0 * (y * z + w * x)
        c33 = 1.0 - 2.0 * (x * x + y * y)
        roll = _atan2(c32, c33)
        pitch = -_asin(-1.0 if c31 < -1.0 else 1.0 if c31 > 1.0 else c31)
        hdg = _atan2(c21, c11) % TWO_PI
        gs = _hypot(vn, ve)
        if self._var_countdown <= 0:
            self._variation = self.magvar(lat, lon, h)
            self._var_countdown = MAGVAR_EVERY_STEPS
        self._var_countdown -= 1
        # body rates relative to the local level: omega_ib^b - C_n^b (omega_ie^n + omega_en^n)
        sl, cl = _sin(lat), _cos(lat)
        d = 1.0 - WGS84_E2 * sl * sl
        re = WGS84_A / _sqrt(d)
        reh, rnh = re + h, re * (1.0 - WGS84_E2) / d + h
        wn = OMEGA_IE * cl + ve / reh
        we = -vn / rnh
        wd = -OMEGA_IE * sl - ve * sl / (cl * reh)
        p, q, r = sd._rates
        fx, fy, fz = sd._sf
        out = {
            "present_position_latitude": lat, "present_position_longitude": lon,
            "ground_speed": gs, "north_south_velocity": vn, "east_west_velocity": ve,
            "true_heading": hdg, "magnetic_heading": hdg - self._variation,
            "pitch_angle": pitch, "roll_angle": roll,
            "body_roll_rate": p - (c11 * wn + c21 * we + c31 * wd),
            "body_pitch_rate": q - (c12 * wn + c22 * we + c32 * wd),
            "body_yaw_rate": r - (c13 * wn + c23 * we + c33 * wd),
            "body_longitudinal_acceleration": fx, "body_lateral_acceleration": fy,
            "body_normal_acceleration": -fz,
        }
        if gs >= TRACK_MIN_GS:
            track = _atan2(ve, vn) % TWO_PI
            out["track_angle_true"] = track
            out["drift_angle"] = _wrap_pi(track - hdg)
        aided = sd._aided
        if aided:
            out["inertial_altitude"] = h
        if aided or self._free_vertical_s <= FREE_VERTICAL_COAST_S:
            out["inertial_vertical_velocity"] = -vd
            out["flight_path_angle"] = _atan2(-vd, gs)
        if tas is not None and tas >= WIND_MIN_TAS and not self._adc_fault:
            # air velocity: TAS along the heading, its horizontal part (no vertical wind)
            tas_h = _sqrt(max(tas * tas - vd * vd, 0.0))
            wn_ = vn - tas_h * _cos(hdg)
            we_ = ve - tas_h * _sin(hdg)
            out["wind_speed"] = _hypot(wn_, we_)
            out["wind_direction_true"] = _atan2(-we_, -wn_) % TWO_PI
        return out

    def _align_outputs(self) -> dict:
        if self.fast_realigning and self.sd is not None:
            s = self.sd.state
            roll, pitch, hdg = s.euler()
            if self._level is not None:
                roll, pitch = self._level
            var = self.magvar(s.lat, s.lon, s.height)
            return {"present_position_latitude": self.align_position[0],
                    "present_position_longitude": self.align_position[1],
                    "pitch_angle": pitch, "roll_angle": roll,
                    "true_heading": self._realign_heading, "magnetic_heading": self._realign_heading - var}
        if self._level is not None:
            return {"roll_angle": self._level[0], "pitch_angle": self._level[1]}
        return {}

    def _att_outputs(self) -> dict:
        a = self.att
        out = {}
        if a.q is None:
            return out
        fx, fy, fz = a.sf
        p, q, r = a.rates
        out.update({"body_pitch_rate": q, "body_roll_rate": p, "body_yaw_rate": r,
                    "body_longitudinal_acceleration": fx, "body_lateral_acceleration": fy,
                    "body_normal_acceleration": -fz})
        if a.attitude_valid:
            roll, pitch, hdg = _euler(a.q)
            out["pitch_angle"] = pitch
            out["roll_angle"] = roll
            if a.heading_set:
                out["magnetic_heading"] = hdg - a.variation
        if a.aided:
            out["inertial_altitude"] = a.h
        if a.aided or a.free_s <= FREE_VERTICAL_COAST_S:
            out["inertial_vertical_velocity"] = -a.vd
        return out

    def _discrete(self, iru_fault: int = 0, attitude_invalid: int = 0) -> dict:
        mode = self.mode
        if mode == NAV:      # steady state: the word changes only with these
            key = (self._adc_fault, self._imu_fault, iru_fault, attitude_invalid, self.t < self._motion_until)
            if key != self._discrete_key:
                self._discrete_key = key
                self._discrete_nav = self._discrete_word(iru_fault, attitude_invalid)
            return self._discrete_nav
        return self._discrete_word(iru_fault, attitude_invalid)

    def _discrete_word(self, iru_fault: int, attitude_invalid: int) -> dict:
        mode = self.mode
        status = 0
        if mode == ALIGN and self.align is not None:
            al = self.align
            if al.complete:
                status = 1
            else:
                status = max(1, min(7, math.ceil(7.0 * (al.duration - al.elapsed) / al.duration)))   # 7 equal stages
        att_invalid = attitude_invalid or int(mode == ATT and self.att is not None and not self.att.attitude_valid)
        return {"align_mode": int(mode == ALIGN), "att_mode": int(mode == ATT), "nav_mode": int(mode == NAV),
                "set_heading": int(mode == ATT and self.att is not None and not self.att.heading_set),
                "attitude_invalid": int(att_invalid),
                "adc_fault": int(self._adc_fault), "iru_fault": int(iru_fault or self._imu_fault),
                "align_fault": int(self.align_fault),
                "no_irs_initialization": int(mode == ALIGN and not self.fast_realigning and not self.position_entered),
                "excessive_motion": int(self.t < self._motion_until),
                "align_status": status}
