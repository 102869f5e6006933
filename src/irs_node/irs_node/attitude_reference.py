"""IRS ATT mode: the attitude and heading reference (erection loop, free gyro heading).
"""
from __future__ import annotations

from avionics_common import earth
from avionics_common.earth import OMEGA_IE, WGS84_A, WGS84_E2

from .constants import (
    ERECT_FAST_TAU_S,
    ERECT_TAU_S,
    _atan2,
    _cos,
    _euler,
    _level_from_force,
    _qconj,
    _qmul,
    _qrot,
    _rotq,
    _sin,
    _sqrt,
)


class AttitudeReference:
    """ATT mode's attitude/heading: the gyros integrated in a local-level frame whose
    rotation is estimated from the held latitude (Earth rate) and an air-mass velocity
    (TAS along the heading: transport rate); levelled by an erection loop that drives
    the horizontal specific force in the level frame to the horizontal acceleration of
    that air-mass velocity (which holds the centripetal acceleration of a turn; wind
    changes and sideslip are its errors). A third-order baro-inertial vertical channel
    on the ADC pressure altitude gives vertical speed and altitude.

    ``quat`` None: the attitude is re-erected from the first specific-force sample
    (unaccelerated flight assumed) with the fast loop for ``erect_s`` seconds, during
    which the attitude is not valid. The heading is then unknown until set."""

    def __init__(self, lat: float, variation: float, height: float, quat=None, heading_set: bool = True,
                 erect_s: float = 0.0, vertical_speed: float = 0.0, baro_tau: float = 100.0):
        self.lat = float(lat)
        self.variation = float(variation)
        self.q = None if quat is None else tuple(float(v) for v in quat)
        self.heading_set = bool(heading_set)
        self.erect_left = float(erect_s)
        self.h = float(height)
        self.vd = -float(vertical_speed)
        self.dacc = 0.0
        self.aided = False
        self.free_s = 0.0
        g = earth.GAMMA_E
        self._k1, self._k2, self._k3 = 3.0 / baro_tau, 3.0 / baro_tau ** 2 + 2.0 * g / WGS84_A, 1.0 / baro_tau ** 3
        self._vair = None
        self.rates = (0.0, 0.0, 0.0)
        self.sf = (0.0, 0.0, -g)
        sl = _sin(self.lat)
        d = 1.0 - WGS84_E2 * sl * sl
        self._re = WGS84_A / _sqrt(d)
        self._rn = self._re * (1.0 - WGS84_E2) / d
        self._g = earth.gravity_ned(self.lat, 0.0)[1]

    @property
    def attitude_valid(self) -> bool:
        return self.q is not None and self.erect_left <= 0.0

    def set_heading(self, true_heading: float) -> None:
        roll, pitch, _ = _euler(self.q) if self.q is not None else (0.0, 0.0, 0.0)
        self.q = earth.quat_from_euler(roll, pitch, true_heading)
        self.heading_set = True

    def step(self, dv, dth, dt: float, tas: float | None, hp: float | None) -> None:
        idt = 1.0 / dt
        fx, fy, fz = dv[0] * idt, dv[1] * idt, dv[2] * idt
        if self.q is None:
            roll, pitch = _level_from_force(fx, fy, fz)
            self.q = earth.quat_from_euler(roll, pitch, 0.0)
        q = _qmul(self.q, _rotq(dth[0], dth[1], dth[2]))
        w, x, y, z = q
        hdg = _atan2(2.0 * (x * y + w * z), 1.0 - 2.0 * (y * y + z * z))
        # air-mass velocity along the heading, and its acceleration
        if tas is not None:
            vh = _sqrt(max(tas * tas - self.vd * self.vd, 0.0))
            vn, ve = vh * _cos(hdg), vh * _sin(hdg)
        else:
            vn = ve = 0.0
        if self._vair is None or tas is None:
            an = ae = 0.0
        else:
            an, ae = (vn - self._vair[0]) * idt, (ve - self._vair[1]) * idt
        self._vair = (vn, ve)
        # rotation of the level frame: Earth rate at the held latitude + transport rate
        h = self.h
        sl, cl = _sin(self.lat), _cos(self.lat)
        reh, rnh = self._re + h, self._rn + h
        wn = OMEGA_IE * cl + ve / reh
        we = -vn / rnh
        wd = -OMEGA_IE * sl - ve * sl / (cl * reh)
        q = _qmul(_rotq(-wn * dt, -we * dt, -wd * dt), q)
        # erection: the horizontal specific force in the level frame against the one
        # the air-mass motion needs, f = dv/dt + (2 omega_ie + omega_en) x v - g
        vd = self.vd
        cn = -(wd - OMEGA_IE * sl) * ve + (we * vd)          # (2 w_ie + w_en) x v, north
        ce = (wd - OMEGA_IE * sl) * vn - (wn + OMEGA_IE * cl) * vd
        f_n, f_e, f_d = _qrot(q, (fx, fy, fz))
        tau = ERECT_FAST_TAU_S if self.erect_left > 0.0 else ERECT_TAU_S
        k = dt / (tau * self._g)
        q = _qmul(_rotq(-(f_e - ae - ce) * k, (f_n - an - cn) * k, 0.0), q)
        n = 1.0 / _sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
        self.q = (q[0] * n, q[1] * n, q[2] * n, q[3] * n)
        if self.erect_left > 0.0:
            self.erect_left -= dt
        # vertical channel (third-order baro-inertial loop, as the strapdown's)
        g = earth.gravity_ned(self.lat, h)[1]
        a_d = f_d + g - (2.0 * OMEGA_IE * cl * ve + (vn * vn + ve * ve) / reh)
        vd1 = self.vd + a_d * dt
        h1 = h - 0.5 * dt * (self.vd + vd1)
        if hp is not None:
            e = h1 - hp
            vd1 += (self.dacc + self._k2 * e) * dt
            h1 -= self._k1 * e * dt
            self.dacc += self._k3 * e * dt
            self.aided = True
            self.free_s = 0.0
        else:
            vd1 += self.dacc * dt
            self.aided = False
            self.free_s += dt
        self.h, self.vd = h1, vd1
        # rates relative to the level frame, accelerations
        rx, ry, rz = _qrot(_qconj(self.q), (wn, we, wd))
        self.rates = (dth[0] * idt - rx, dth[1] * idt - ry, dth[2] * idt - rz)
        self.sf = (fx, fy, fz)
