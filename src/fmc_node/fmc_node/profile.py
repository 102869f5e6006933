"""The FMC's vertical profile integration (thesis sections 3.8-3.9): the take-off and climb
forward in altitude steps, the cruise in distance steps, the descent and approach backward
from the threshold, with speed changes, level segments, constraints and geometric paths.
"""
from __future__ import annotations

import math

from avionics_bus.units import KT

from .perf_model import _Model
from .perf_types import ProfileOptions, SpeedSchedule
from .profile_climb import ClimbCruiseMixin
from .profile_descent import DescentMixin


class _Profile(ClimbCruiseMixin, DescentMixin):
    """One vertical profile computation (climb forward, cruise forward, descent backward)."""

    def __init__(self, model: _Model, opts: ProfileOptions, speeds: SpeedSchedule, total_m: float,
                 dep_elev_hp: float, arr_elev_hp: float, wpts: list, messages: list):
        self.md = model
        self.perf = model.perf
        self.o = opts
        self.sp = speeds
        self.total = total_m
        self.dep = dep_elev_hp
        self.arr = arr_elev_hp
        self.messages = messages
        perf = self.perf
        self.to_flap = perf.detent(opts.takeoff_flap or perf.takeoff_detents[-1]).index
        self.land_flap = perf.detent(opts.landing_flap or perf.landing_detents[-1]).index
        self.vmo = perf.limits.vmo_cas - 10.0 * KT
        self.mmo = perf.limits.mmo - 0.02
        self.wpts = wpts
        half = 0.5 * total_m
        self.clb_wpts = [w for w in wpts if w.kind == "waypoint" and w.s <= half]
        self.des_wpts = [w for w in wpts if w.kind == "waypoint" and w.s > half]
        self.vfe = [math.inf] + [d.vfe_cas for d in perf.detents[1:]]
        self.approach_flaps = tuple(perf.detent(x).index for x in perf.procedures.approach_flaps)
        self.drag_required = False

    def _add(self, rec, st, phase, backward=False):
        """Record the state with its own ground speed (at its TAS, altitude and position)."""
        s_geo = self.total - st.s if backward else st.s
        rec.add(st, self.md.ground_speed(st.v, s_geo, self.md.air(st.h)) if st.v > 0.0 else 0.0, phase)

    # ------------------------------------------------------------------ speed schedules
    def _climb_cas(self, h, s, m):
        """Scheduled climb CAS at pressure altitude h (region decided by h), position s."""
        o = self.o
        if h < self.dep + o.acceleration_height_m:
            return self._v2(m) + o.v2_increment_m_s
        cas = self.sp.climb_cas_m_s
        if h < o.speed_limit_altitude_m:
            cas = min(cas, max(o.speed_limit_cas_m_s, o.flap_retraction_factor * self.md.vs1g(m, 0) + 5.0 * KT))
        for w in self.clb_wpts:
            if w.max_cas is not None and w.s > s + 1.0:
                cas = min(cas, w.max_cas)
        return min(cas, self.vmo)

    def _climb_tas(self, h, s, m, h_region=None):
        air = self.md.air(h)
        cas = self._climb_cas(h if h_region is None else h_region, s, m)
        return min(self.md.tas(cas, air), min(self.sp.climb_mach, self.mmo) * air.a)

    def _descent_cas(self, h, x, m):
        """Scheduled descent CAS at h; x = distance to the threshold (backward coordinate)."""
        o = self.o
        cas = self.sp.descent_cas_m_s
        if h < o.speed_limit_altitude_m:
            cas = min(cas, max(o.speed_limit_cas_m_s, o.flap_retraction_factor * self.md.vs1g(m, 0) + 5.0 * KT))
        s = self.total - x
        for w in self.des_wpts:
            if w.max_cas is not None and w.s <= s + 1.0:
                cas = min(cas, w.max_cas)
        return min(cas, self.vmo)

    def _descent_tas(self, h, x, m, h_region=None):
        air = self.md.air(h)
        cas = self._descent_cas(h if h_region is None else h_region, x, m)
        return min(self.md.tas(cas, air), min(self.sp.descent_mach, self.mmo) * air.a)

    def _v2(self, m):
        return self.o.v2_factor * self.md.vs1g(m, self.to_flap)

    def _climb_detent(self, cas, m):
        d = self.to_flap
        k = self.o.flap_retraction_factor
        while d > 0 and cas >= k * self.md.vs1g(m, d - 1):
            d -= 1
        return d


