"""Lift and attitude: the angle of attack from the attitude and back, and the lift curve
(moved from dynamics.py; :mod:`flight_model.dynamics` re-exports them; the physics is in
its module docstring)."""
from __future__ import annotations

import math

from avionics_common.aircraft import Configuration


def plant_defaults(perf):
    """The airframe's handling data (lift curve, attitude response, actuators, friction):
    the ``handling:`` section of the type's data file (avionics_common.aircraft.Handling)."""
    return perf.handling


# ============================================================================ lift, attitude
def alpha_from_attitude(theta: float, gamma: float, mu: float) -> float:
    """Angle of attack from pitch attitude, air-path angle and bank, no sideslip.

    Solves sin(theta) = sin(gamma) cos(alpha) + cos(gamma) cos(mu) sin(alpha); wings level
    alpha = theta - gamma exactly.
    """
    a = math.sin(gamma)
    b = math.cos(gamma) * math.cos(mu)
    r = math.sqrt(a * a + b * b)
    s = math.sin(theta) / r
    s = 1.0 if s > 1.0 else (-1.0 if s < -1.0 else s)
    return math.asin(s) - math.atan2(a, b)


def pitch_from_alpha(alpha: float, gamma: float, mu: float) -> float:
    """Pitch attitude that gives ``alpha`` at air-path angle ``gamma`` and bank ``mu``."""
    s = math.sin(gamma) * math.cos(alpha) + math.cos(gamma) * math.cos(mu) * math.sin(alpha)
    return math.asin(1.0 if s > 1.0 else (-1.0 if s < -1.0 else s))


class LiftModel:
    """Lift curve per configuration: CL0 + CL_alpha alpha, rounded off and capped at CL_max.

    Between the knee k CL_max and the cap the curve is the parabola
    CL = x - (x - knee)^2 / (4 w), w = CL_max - knee, x the linear value: slope continuous at
    the knee and zero where it meets CL_max (x = CL_max + w). Above that CL stays at CL_max.
    """

    __slots__ = ("perf", "defaults", "cl_alpha", "cl0", "detent_names", "_cfg_cache")

    def __init__(self, perf, defaults=None):
        self.perf = perf
        self.defaults = defaults or plant_defaults(perf)
        self.cl_alpha = self.defaults.cl_alpha_per_rad
        names = [d.name for d in perf.detents]
        missing = [n for n in names if n not in self.defaults.cl0_by_detent]
        if missing:
            raise ValueError(f"{perf.type}: plant defaults have no CL0 for flap detent(s) {missing}")
        self.detent_names = tuple(names)
        self.cl0 = tuple(float(self.defaults.cl0_by_detent[n]) for n in names)
        self._cfg_cache: dict = {}

    def configuration(self, detent: int, gear_down: bool, speedbrake: float) -> Configuration:
        """The performance model's Configuration (cached; speedbrake quantised to 0.01)."""
        key = (detent, gear_down, speedbrake)
        cfg = self._cfg_cache.get(key)
        if cfg is None:
            cfg = self.perf.configuration(detent, gear_down, round(speedbrake * 100.0) / 100.0)
            self._cfg_cache[key] = cfg
        return cfg

    def cl_max(self, detent: int, speedbrake: float = 0.0) -> float:
        return self.perf.cl_max(self.configuration(detent, False, speedbrake))

    def coefficients(self, flap_position: float, speedbrake: float) -> tuple[float, float, float]:
        """(CL0, CL_alpha, CL_max) at a (possibly fractional) flap position."""
        i = int(flap_position)
        f = flap_position - i
        cl0 = self.cl0[i]
        clmax = self.cl_max(i, speedbrake)
        if f > 1e-9:
            cl0 += f * (self.cl0[i + 1] - cl0)
            clmax += f * (self.cl_max(i + 1, speedbrake) - clmax)
        return cl0 + speedbrake * self.defaults.speedbrake_delta_cl_full, self.cl_alpha, clmax

    def lift_coefficient(self, alpha: float, flap_position: float = 0.0, speedbrake: float = 0.0) -> float:
        cl0, cla, clmax = self.coefficients(flap_position, speedbrake)
        return _cl(cl0 + cla * alpha, clmax, self.defaults.stall_knee, self.defaults.cl_min)

    def alpha_for_cl(self, cl: float, flap_position: float = 0.0, speedbrake: float = 0.0) -> float:
        """Inverse of the lift curve (for the pilot's trim estimates); CL beyond the cap: the stall alpha."""
        cl0, cla, clmax = self.coefficients(flap_position, speedbrake)
        knee = self.defaults.stall_knee * clmax
        if cl <= knee:
            x = max(cl, self.defaults.cl_min)
        else:
            w = clmax - knee
            c = min(cl, clmax)
            x = knee + 2.0 * w * (1.0 - math.sqrt(max(0.0, 1.0 - (c - knee) / w)))
        return (x - cl0) / cla


def _cl(x: float, clmax: float, knee_frac: float, cl_min: float) -> float:
    knee = knee_frac * clmax
    if x <= knee:
        return x if x > cl_min else cl_min
    w = clmax - knee
    if x >= knee + 2.0 * w:
        return clmax
    d = x - knee
    return x - d * d / (4.0 * w)
