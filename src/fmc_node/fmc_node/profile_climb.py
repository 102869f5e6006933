"""The FMC's profile forward: take-off roll, climb in fixed altitude steps (eq. 3.50-3.53),
speed changes, level segments and the cruise in fixed distance steps.
"""
from __future__ import annotations

from avionics_bus.units import FT_PER_MIN as FPM
from avionics_bus.units import G0, NM
from avionics_common.aircraft import CLEAN
from avionics_common.atmosphere import pressure_altitude_from_static

from .perf_model import _crossover_pressure
from .profile_state import _ClimbCeiling, _Rec, _St


class ClimbCruiseMixin:
    """The forward half of the profile: take-off, climb, cruise."""

    # ------------------------------------------------------------------ climb (forward)
    def climb(self, h_top: float, m0: float, rec: _Rec) -> _St:
        """Brake release to T/C at h_top; returns the state at T/C."""
        md, o = self.md, self.o
        st = _St(0.0, 0.0, self.dep, 0.0, m0, 0.0)
        rec.add(st, 0.0, "TO")
        air = md.air(self.dep)
        # take-off roll in speed steps, a = (T - D - mu W) / m: no lift on the ground (the lift would
        # lower the friction and add induced drag about as much), still air (the roll is short)
        vr = md.tas(o.vr_factor * md.vs1g(m0, self.to_flap), air)
        cfg = md.config(self.to_flap, True)
        dv = vr / 8.0
        for _ in range(8):
            vm = st.v + 0.5 * dv
            mach = vm / air.a
            t = md.thrust("takeoff", air, mach)
            d = md.drag(st.m, vm, air, cfg, 1e-6)
            acc = (t - d - o.rolling_friction * st.m * G0) / st.m
            dt = dv / acc
            ff = md.fuel_flow(t, air, mach)
            st.s += vm * dt
            st.t += dt
            st.v += dv
            st.m -= ff * dt
            st.f += ff * dt
        rec.add(st, st.v, "TO")
        rec.mark("LIFTOFF")
        self._forward(st, h_top, rec)
        return st

    def _rating(self, h):
        return "takeoff" if h < self.dep + self.o.thrust_reduction_height_m else "max_climb"

    def _forward(self, st: _St, h_top: float, rec: _Rec, cruise_phase: bool = False):
        """Climb from the state to h_top (constraints, speed changes, level-offs)."""
        eps_h = 0.01
        guard = 0
        while True:
            guard += 1
            if guard > 5000:
                raise RuntimeError("climb integration did not terminate")
            # altitude target: cruise level capped by at-or-below constraints ahead
            h_tgt = h_top
            for w in self.clb_wpts:
                if w.max_alt is not None and w.s > st.s + 1.0 and w.max_alt < h_tgt and not cruise_phase:
                    h_tgt = max(w.max_alt, st.h)
            v_tgt = self._climb_tas(st.h, st.s, st.m) if not cruise_phase else self._cruise_tas(st.h)
            if st.h >= h_top - eps_h:
                v_tgt = self._cruise_tas(h_top) if not cruise_phase else v_tgt
            if abs(st.v - v_tgt) > 0.05:
                self._speed_change(st, v_tgt, h_tgt, rec, climbing=st.h < h_tgt - eps_h)
                continue
            if st.h < h_tgt - eps_h:
                self._climb_step(st, h_tgt, rec, cruise_phase)
                continue
            if h_tgt < h_top - eps_h:
                # level at the constraint until the waypoint that imposes it
                nxt = min((w.s for w in self.clb_wpts if w.max_alt is not None and w.s > st.s + 1.0
                           and w.max_alt <= st.h + eps_h), default=st.s)
                self._level(st, nxt, rec, "CLB")
                continue
            return st

    def _cruise_tas(self, h):
        air = self.md.air(h)
        return min(self.sp.cruise_mach, self.mmo) * air.a

    def _boundaries(self, h0):
        """Altitudes that end a climb step: (altitude, pseudo-waypoint name or None)."""
        o = self.o
        bs = [(self.dep + o.thrust_reduction_height_m, None), (self.dep + o.acceleration_height_m, None),
              (o.speed_limit_altitude_m, "(SPD LIM)")]
        try:
            bs.append((pressure_altitude_from_static(
                _crossover_pressure(self.sp.climb_cas_m_s, self.sp.climb_mach)), "(X/O)"))
        except ValueError:
            pass
        return [b for b in bs if b[0] > h0 + 0.5]

    def _climb_step(self, st, h_tgt, rec, cruise_phase=False):
        """One fixed altitude step, eq. 3.50-3.53."""
        md, o = self.md, self.o
        h0 = st.h
        bounds = self._boundaries(h0) if not cruise_phase else []
        h1 = min(h0 + o.altitude_step_m, h_tgt, *(b[0] for b in bounds))
        dh = h1 - h0
        hm = 0.5 * (h0 + h1)
        if cruise_phase:
            v1 = self._cruise_tas(h1)
        else:
            v1 = self._climb_tas(h1, st.s, st.m, h_region=hm)
        v0 = st.v
        vm = 0.5 * (v0 + v1)
        air = md.air(hm)
        mach = vm / air.a
        mm = st.m
        detent = self._climb_detent(md.cas(vm, air), mm) if hm < o.speed_limit_altitude_m else 0
        cfg = md.config(detent, False) if detent else CLEAN
        rating = "max_climb" if cruise_phase else self._rating(hm)
        t = md.thrust(rating, air, mach)
        dvdh = (v1 - v0) / dh
        for _ in range(2):
            d = md.drag(mm, vm, air, cfg)
            vs = ((t - d) * vm / (mm * G0)) / (air.ratio + vm / G0 * dvdh)     # eq. 3.50
            if vs < 50.0 * FPM:  # below 50 ft/min: the climb ends here
                vs = 0.0
                break
            dt = dh / vs                                                        # eq. 3.51
            ff = md.fuel_flow(t, air, mach)
            mm = st.m - 0.5 * ff * dt
        if vs <= 0.0:
            raise _ClimbCeiling(h0, st.m)
        gs = md.ground_speed(vm, st.s, air)
        st.s += gs * dt                                                         # eq. 3.52
        st.t += dt
        st.m -= ff * dt                                                         # eq. 3.53
        st.f += ff * dt
        st.h = h1
        st.v = v1
        st.ff = ff
        self._add(rec, st, "CLB")
        for b, name in bounds:
            if name and abs(b - h1) < 0.01:
                rec.mark(name)

    def _speed_change(self, st, v_tgt, h_cap, rec, climbing, backward=False):
        """Accelerate (or decelerate) to v_tgt: constant acceleration, the rest of the energy climbs."""
        md, o = self.md, self.o
        guard = 0
        while abs(st.v - v_tgt) > 0.05:
            guard += 1
            if guard > 200:
                raise RuntimeError("speed change did not converge")
            dv = max(-5.0, min(5.0, v_tgt - st.v))
            vm = st.v + 0.5 * dv
            air = md.air(st.h)
            mach = vm / air.a
            cas = md.cas(vm, air)
            detent = self._climb_detent(cas, st.m) if st.h < o.speed_limit_altitude_m and not backward else 0
            cfg = md.config(detent, False) if detent else CLEAN
            d = md.drag(st.m, vm, air, cfg)
            if climbing and dv > 0:
                t = md.thrust(self._rating(st.h), air, mach)
                acc = min(o.speed_change_accel_m_s2, (t - d) / st.m)
                if acc <= 1e-3:
                    raise _ClimbCeiling(st.h, st.m)
                dt = dv / acc
                vs = ((t - d) * vm / (st.m * G0) - vm * acc / G0) / air.ratio
                if st.h + vs * dt > h_cap:
                    vs = max(0.0, (h_cap - st.h) / dt)
                    t = d + st.m * acc + st.m * G0 * air.ratio * vs / vm              # eq. 3.55
            elif dv > 0:
                # level acceleration at the max-cruise (or climb) rating
                t_max = md.thrust("max_cruise" if st.h > o.speed_limit_altitude_m else "max_climb", air, mach)
                acc = min(o.speed_change_accel_m_s2, (t_max - d) / st.m)
                if acc <= 1e-3:
                    raise _ClimbCeiling(st.h, st.m)
                t = d + st.m * acc
                dt = dv / acc
                vs = 0.0
            else:
                # level deceleration at idle
                t = md.thrust("idle", air, mach)
                acc = (t - d) / st.m
                if acc > -1e-3:
                    acc = -1e-3
                dt = dv / acc
                vs = 0.0
            ff = md.fuel_flow(t, air, mach)
            gs = md.ground_speed(vm, self.total - st.s if backward else st.s, air)
            st.s += gs * dt
            st.t += dt
            if backward:
                st.m += ff * dt
            else:
                st.m -= ff * dt
            st.f += ff * dt
            st.h = min(st.h + vs * dt, h_cap) if vs > 0 else st.h
            st.v += dv
            st.ff = ff
            self._add(rec, st, "DES" if backward else ("CLB" if climbing else "CRZ"), backward)
        st.v = v_tgt

    def _level(self, st, s_end, rec, phase, backward=False):
        """Level constant-speed flight to s_end (distance steps; T = D)."""
        md, o = self.md, self.o
        guard = 0
        while st.s < s_end - 0.5:
            guard += 1
            if guard > 100000:
                raise RuntimeError("level segment did not terminate")
            ds_max = s_end - st.s
            air = md.air(st.h)
            v = st.v
            mach = v / air.a
            s_geo = self.total - st.s if backward else st.s
            gs = md.ground_speed(v, s_geo, air)
            ds = min(o.cruise_step_m, ds_max)
            dt = ds / gs
            mm = st.m + (0.5 if backward else -0.5) * st.ff * dt
            d = md.drag(mm, v, air)
            ff = md.fuel_flow(d, air, mach)
            mm = st.m + (0.5 if backward else -0.5) * ff * dt
            d = md.drag(mm, v, air)
            ff = md.fuel_flow(d, air, mach)
            if not md.calm:
                gs = md.ground_speed(v, s_geo + (-0.5 if backward else 0.5) * ds, air)
                dt = ds / gs
            st.s += ds
            st.t += dt
            if backward:
                st.m += ff * dt
            else:
                st.m -= ff * dt
            st.f += ff * dt
            st.ff = ff
            self._add(rec, st, phase, backward)

    # ------------------------------------------------------------------ cruise (forward)
    def cruise(self, st: _St, rec: _Rec, stops, step_climb_fn=None) -> _St:
        """Cruise from T/C to the end of the route (stopping at every distance in ``stops``)."""
        rec.add(st, self.md.ground_speed(st.v, st.s, self.md.air(st.h)), "CRZ")
        targets = sorted(s for s in stops if s > st.s + 1.0)
        targets.append(self.total)
        next_check = st.s + 200.0 * NM
        for s_end in targets:
            while st.s < s_end - 0.5:
                seg_end = s_end
                if step_climb_fn is not None:
                    seg_end = min(s_end, next_check)
                self._level(st, seg_end, rec, "CRZ")
                if step_climb_fn is not None and st.s >= next_check - 0.5:
                    next_check = st.s + 200.0 * NM
                    new_h = step_climb_fn(st)
                    if new_h is not None and new_h > st.h + 1.0:
                        rec.mark("S/C")
                        self._forward(st, new_h, rec, cruise_phase=True)
                        rec.mark("S/C END")
        return st
