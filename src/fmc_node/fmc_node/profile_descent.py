"""The FMC's profile backward from the threshold: the approach (restricted segments,
eq. 3.54-3.55), the idle descent in altitude steps (eq. 3.50-3.53), geometric segments
between constraints, altitude caps and the decelerations.
"""
from __future__ import annotations

import math

from avionics_bus.units import G0, NM
from avionics_common.atmosphere import pressure_altitude_from_static

from .perf_model import _crossover_pressure
from .profile_state import _Rec, _St


class DescentMixin:
    """The backward half of the profile: approach and descent to T/D."""

    # ------------------------------------------------------------------ descent (backward)
    def descent(self, h_top: float, m_land: float, rec: _Rec, geometric=()):
        """Backward from the threshold to T/D at h_top. rec.s = distance to the threshold."""
        md, o = self.md, self.o
        st = _St(0.0, 0.0, self.arr + o.threshold_crossing_height_m, 0.0, m_land, 0.0)
        vapp = o.vref_factor * md.vs1g(m_land, self.land_flap) + o.vapp_increment_m_s
        h_app = self.arr + o.approach_height_m
        tan_g = math.tan(math.radians(o.glide_path_deg))
        v_top_cas = self._descent_cas(h_app, o.stabilised_distance_m, m_land)
        x_decel = o.stabilised_distance_m + max(0.0, (v_top_cas - vapp) / o.approach_decel_m_s_per_m)
        x_gpi = (o.approach_height_m - o.threshold_crossing_height_m) / tan_g
        x_end = max(x_decel, x_gpi)

        def h_of(x):
            return min(self.arr + o.threshold_crossing_height_m + x * tan_g, h_app)

        def cas_of(x):
            return min(max(vapp, vapp + (x - o.stabilised_distance_m) * o.approach_decel_m_s_per_m), v_top_cas)

        st.v = md.tas(vapp, md.air(st.h))
        rec.add(st, st.v, "APP")
        # ---- the approach: distance steps backward, restricted segments (eq. 3.54-3.55)
        steps = []
        x = 0.0
        while x < x_end - 0.5:
            x1 = min(x + o.approach_step_m, x_end)
            if x < x_gpi < x1:
                x1 = x_gpi
            steps.append((x, x1))
            x = x1
        configs = self._approach_configurations(steps, cas_of, x_gpi, m_land)
        marked_fap = False
        for (x, x1), cfg in zip(steps, configs):
            xm = 0.5 * (x + x1)
            h0, h1 = h_of(x), h_of(x1)
            hm = 0.5 * (h0 + h1)
            air = md.air(hm)
            v0, v1 = md.tas(cas_of(x), md.air(h0)), md.tas(cas_of(x1), md.air(h1))
            vm = 0.5 * (v0 + v1)
            mach = vm / air.a
            gs = md.ground_speed(vm, self.total - xm, air)
            dt = (x1 - x) / gs
            vs = -(h1 - h0) / dt                   # forward: descending from h1 to h0
            d = md.drag(st.m, vm, air, cfg)
            t = d + st.m * G0 * (vs / vm) * air.ratio + st.m * (v0 - v1) / dt    # eq. 3.55 (dV/dh V/S = dV/dt)
            t = max(t, md.thrust("idle", air, mach))
            ff = md.fuel_flow(t, air, mach)
            st.s, st.t, st.h, st.v = x1, st.t + dt, h1, v1
            st.m += ff * dt
            st.f += ff * dt
            st.ff = ff
            x = x1
            self._add(rec, st, "APP", True)
            if not marked_fap and abs(x - x_gpi) < 1.0:
                rec.mark("(FAP)")
                marked_fap = True
        rec.mark("(DECEL)")
        # ---- descent: backward altitude steps (idle, eq. 3.50), geometric where required
        self._backward(st, h_top, rec, geometric)
        return st

    def _approach_configurations(self, steps, cas_of, x_gpi, mass):
        """Flaps and gear of each approach step (``steps`` from the threshold out), as the crew
        sets them, forward in time from the deceleration point (crew.py): clean until the
        target speed falls below the minimum manoeuvre speed of the flaps out + 5 kt, then the
        next of the type's approach flaps once the CAS is 10 kt under its VFE, one detent a
        step; the landing flap on the glide path; the gear from ``gear_down_distance_m`` (by
        default where the glideslope comes alive, 0.5 nm before the glide-path intercept)."""
        md, o = self.md, self.o
        flaps = [i for i in self.approach_flaps if i < self.land_flap] + [self.land_flap]
        x_gear = o.gear_down_distance_m if o.gear_down_distance_m is not None else x_gpi + 0.5 * NM
        detent, out = 0, []
        for x, x1 in reversed(steps):
            xm = 0.5 * (x + x1)
            cas = cas_of(xm)
            nxt = next((f for f in flaps if f > detent), None)
            if nxt is not None:
                landing = nxt == self.land_flap
                want = (landing and xm <= x_gpi) or (not landing and cas < o.flap_retraction_factor
                                                      * md.vs1g(mass, detent) + o.flap_extension_speed_margin_m_s)
                if want and cas <= self.vfe[nxt] - o.flap_extension_margin_m_s:
                    detent = nxt
            out.append(md.config(detent, xm <= x_gear))
        out.reverse()
        return out

    def _backward(self, st, h_top, rec, geometric):
        """Backward from the state up to h_top: idle steps, geometric segments, caps, speed changes."""
        guard = 0
        while True:
            guard += 1
            if guard > 5000:
                raise RuntimeError("descent integration did not terminate")
            x = st.s
            # altitude cap: at-or-below constraints downstream of the waypoint (x < x_j)
            h_cap = h_top
            for w in self.des_wpts:
                xj = self.total - w.s
                if w.max_alt is not None and x < xj - 1.0 and w.max_alt < h_cap:
                    h_cap = max(w.max_alt, st.h)
            v_tgt = self._descent_tas(st.h, x, st.m)
            if st.h >= h_top - 0.01:
                v_tgt = self._cruise_tas(h_top)
            if abs(st.v - v_tgt) > 0.05:
                self._backward_speed_change(st, v_tgt, rec)
                continue
            if st.h < h_cap - 0.01:
                seg = next((g for g in geometric if g[0] - 1.0 <= x < g[2] - 1.0), None)
                if seg is not None:
                    self._geometric_step(st, seg, h_cap, rec)
                else:
                    x_stop = min((g[0] for g in geometric if g[0] > x + 1.0), default=math.inf)
                    self._descent_step(st, h_cap, rec, x_stop)
                continue
            if h_cap < h_top - 0.01:
                nxt = min((self.total - w.s for w in self.des_wpts if w.max_alt is not None
                           and self.total - w.s > x + 1.0 and w.max_alt <= st.h + 0.01), default=x)
                self._level(st, nxt, rec, "DES", backward=True)
                continue
            return st

    def _des_boundaries(self, h0):
        o = self.o
        bs = [(o.speed_limit_altitude_m, "(SPD LIM)")]
        try:
            bs.append((pressure_altitude_from_static(
                _crossover_pressure(self.sp.descent_cas_m_s, self.sp.descent_mach)), "(X/O)"))
        except ValueError:
            pass
        return [b for b in bs if b[0] > h0 + 0.5]

    def _mark_boundary(self, h1, bounds, rec):
        for b, name in bounds:
            if name and abs(b - h1) < 0.01:
                rec.mark(name)

    def _descent_step(self, st, h_cap, rec, x_stop=math.inf):
        """Backward fixed altitude step of the idle descent (eq. 3.50-3.53)."""
        o = self.o
        h0 = st.h
        bounds = self._des_boundaries(h0)
        h1 = min(h0 + o.altitude_step_m, h_cap, *(b[0] for b in bounds))
        for _ in range(3):
            ds, dt, ff, v1 = self._descent_try(st, h0, h1)
            if st.s + ds <= x_stop + 10.0:
                break
            # shorten the step so that it ends where a geometric segment starts
            h1 = h0 + (h1 - h0) * max(0.05, (x_stop - st.s) / ds)
        st.s += ds                                                             # eq. 3.52
        st.t += dt
        st.m += ff * dt                                                        # eq. 3.53
        st.f += ff * dt
        st.h, st.v, st.ff = h1, v1, ff
        self._add(rec, st, "DES", True)
        self._mark_boundary(h1, bounds, rec)

    def _descent_try(self, st, h0, h1):
        md, o = self.md, self.o
        dh = h1 - h0
        hm = 0.5 * (h0 + h1)
        v0 = st.v
        v1 = self._descent_tas(h1, st.s, st.m, h_region=hm)
        vm = 0.5 * (v0 + v1)
        air = md.air(hm)
        mach = vm / air.a
        t = md.thrust("idle", air, mach)
        dvdh = (v1 - v0) / dh
        mm = st.m + 0.5 * st.ff * 60.0
        for _ in range(2):
            d = md.drag(mm, vm, air)
            vs = ((t - d) * vm / (mm * G0)) / (air.ratio + vm / G0 * dvdh)     # eq. 3.50 (< 0)
            if vs > -0.5:
                vs = -0.5
            thrust = t
            if o.descent_vs_limit_m_s is not None and -vs > o.descent_vs_limit_m_s:
                # V/S mode: the rate is capped; thrust for it from eq. 3.55 (at or above idle)
                vs = -o.descent_vs_limit_m_s
                thrust = max(t, d + mm * G0 * (vs / vm) * (air.ratio + vm / G0 * dvdh))
            dt = dh / -vs                                                      # eq. 3.51
            ff = md.fuel_flow(thrust, air, mach)
            mm = st.m + 0.5 * ff * dt
        return md.ground_speed(vm, self.total - st.s, air) * dt, dt, ff, v1

    def _geometric_step(self, st, seg, h_cap, rec):
        """Backward step on a geometric path (eq. 3.54-3.55): fixed gradient dh/dx."""
        md, o = self.md, self.o
        _, _, x_b, h_b = seg
        h0 = st.h
        bounds = self._des_boundaries(h0)
        if h_b <= h0 + 0.01 or x_b <= st.s + 1.0:
            # already at (or above) the constraint altitude: level to the waypoint
            self._level(st, x_b, rec, "DES", backward=True)
            return
        grad = (h_b - h0) / (x_b - st.s)
        h1 = min(h0 + o.altitude_step_m, h_cap, h_b, *(b[0] for b in bounds))
        dx = (h1 - h0) / grad
        hm = 0.5 * (h0 + h1)
        v0 = st.v
        v1 = self._descent_tas(h1, st.s + dx, st.m, h_region=hm)
        vm = 0.5 * (v0 + v1)
        air = md.air(hm)
        mach = vm / air.a
        gs = md.ground_speed(vm, self.total - st.s - 0.5 * dx, air)
        dt = dx / gs
        vs = -(h1 - h0) / dt                                                   # eq. 3.54 (V/S = -GS tan FPA)
        d = md.drag(st.m, vm, air)
        t = d + st.m * G0 * (vs / vm) * air.ratio + st.m * (v0 - v1) / dt      # eq. 3.55
        idle = md.thrust("idle", air, mach)
        if t < idle - 1e-3 * st.m * G0:   # more than 0.1 % of the weight short: speedbrakes
            self.drag_required = True
        t = max(t, idle)
        ff = md.fuel_flow(t, air, mach)
        st.s += dx
        st.t += dt
        st.m += ff * dt
        st.f += ff * dt
        st.h, st.v, st.ff = h1, v1, ff
        self._add(rec, st, "DES", True)
        self._mark_boundary(h1, bounds, rec)

    def _backward_speed_change(self, st, v_tgt, rec):
        """Backward: the forward deceleration (level, idle) from v_tgt down to st.v, or acceleration."""
        md = self.md
        guard = 0
        while abs(st.v - v_tgt) > 0.05:
            guard += 1
            if guard > 200:
                raise RuntimeError("descent speed change did not converge")
            dv = max(-5.0, min(5.0, v_tgt - st.v))
            vm = st.v + 0.5 * dv
            air = md.air(st.h)
            mach = vm / air.a
            d = md.drag(st.m, vm, air)
            if dv > 0:
                # forward: decelerating from st.v + dv to st.v at idle, level
                t = md.thrust("idle", air, mach)
                acc = (d - t) / st.m
                if acc < 1e-3:
                    acc = 1e-3
            else:
                # forward: accelerating (e.g. descent Mach above cruise Mach) at max cruise
                t_max = md.thrust("max_cruise", air, mach)
                acc = min(self.o.speed_change_accel_m_s2, (t_max - d) / st.m)
                acc = max(acc, 1e-3)
                t = d + st.m * acc
            dt = abs(dv) / acc
            ff = md.fuel_flow(t, air, mach)
            gs = md.ground_speed(vm, self.total - st.s, air)
            st.s += gs * dt
            st.t += dt
            st.m += ff * dt
            st.f += ff * dt
            st.v += dv
            st.ff = ff
            self._add(rec, st, "DES", True)
        st.v = v_tgt
