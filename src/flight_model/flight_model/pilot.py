"""A scripted test pilot that flies the plant through a whole flight using the TRUE state.

Not an avionics unit: it is the crew's hand flying (an idealised pilot) after a take-over
from the autoflight (``crew.py``; :meth:`ScriptedPilot.take_over` picks up the legs and the
phase from where the aircraft is), and ``scripted_flight.fly_scripted`` flies the plant
alone, gate to gate, for the performance tests. It reads the plant's ``AircraftState`` and the air around
it and returns ``Controls`` every frame. Its phase is its own technique's state: the
flight's phases in the record come from the avionics (``phases.py``).

Modules: this one holds the phases and the frame (``controls``, the approach, the roll-out,
the take-over); ``pilot_legs`` the lateral path and guidance, ``pilot_loops`` the speeds and
control loops, ``pilot_settings`` the crew's technique, ``scripted_flight`` the test tools
(``fly_scripted``, the demo's runways from the navigation database).

Profile (phases in ``ScriptedPilot.phase``):

* ``takeoff``: brakes held while the levers go to the take-off rating, release at 90 %
  thrust, roll on the centreline (the plant's nosewheel steering), rotate at VR = 1.10
  VS1G(take-off flaps) at 2.5 deg/s to the tail-strike attitude less 2.5 deg, lift-off when
  the lift carries the weight, V2 + 10 kt (V2 = 1.18 VS1G: FAR 25.107 asks V2 >= 1.13 VS1G)
  held by pitch, gear up at a positive rate of climb above 35 ft, thrust reduction to the
  climb rating at 1500 ft AGL, acceleration at 3000 ft AGL.
* ``climb``: speed on pitch (energy law + flight-path-angle loop), climb thrust; flaps come
  in on the speed schedule (retract to detent d-1 once the CAS exceeds 1.3 VS1G(d-1),
  never faster than VFE - 5 kt of the flaps that are out); 250 kt below 10,000 ft (or the
  clean minimum manoeuvre speed when that is higher: FAR 91.117(c)), then the climb CAS
  and Mach; level-off (altitude capture) at the cruise altitude.
* ``cruise``: altitude held by pitch, the cruise Mach (capped at VMO - 10 kt and MMO - 0.02)
  by thrust, great-circle legs through the route points (bank from a track-rate law,
  <= 25 deg, turn anticipation R tan(delta/2) with R = V^2 / (g tan 25 deg), eq. 3.65; a
  leg is also sequenced once the aircraft is past its end, abeam or beyond).
* ``descent``: top of descent when the distance to go falls below 3 nm per 1000 ft to lose
  (stretched by GS / TAS in a tailwind) plus 20 nm for the decelerations; idle thrust,
  speed on pitch at the descent CAS, 250 kt below 10,000 ft, speedbrakes in proportion to
  the height above that path (slewed, no chatter), thrust when below it; level at 3000 ft
  above the runway.
* ``approach``: below 10,000 ft within 25 nm (along the legs) of the threshold: speed on
  thrust decreasing with the distance to Vapp = VREF + 5 kt (VREF = 1.23 VS1G landing
  flaps), flaps as the speed falls below VFE - 10 kt, gear down inside 11 nm, the extended
  centreline (truth) from an intercept point 12 nm out (a base point 22 nm out, 7 nm to the
  side, is inserted when the inbound course differs from the final course by more than
  60 deg) and a 3-deg glide path to an aiming point ``aim_point_m`` past the threshold,
  captured from below or, when high, from above at up to 2500 ft/min with gear and
  speedbrakes out; the path angle is never steeper than the one that holds the target
  speed + 15 kt (VFE - 5 kt, VMO - 10 kt). No go-around logic.
* ``landing``: flare at ``flare_height_m`` (30 ft): exponential sink-rate law
  dh/dt = -(h / tau) - v_td with tau from the sink rate at flare entry, a 0.5 s lead and a
  stiffer flight-path loop; thrust to idle at ``retard_height_m`` (20 ft); touchdown.
* ``rollout``: nose lowered, ground spoilers, reversers (lever -1 on the engines that have
  them, reverse idle below 70 kt, stowed below 30 kt), an autobrake-like deceleration
  target of 2 m/s2, to a stop; then ``stopped``.

Speed is held by pitch in climb and descent and by thrust in cruise and approach (P/PI
loops on the truth). Every loop is plain Python on floats and deterministic.
"""
from __future__ import annotations

import math

from avionics_bus.units import NM
from flight_model.dynamics import (
    DEG,
    FT,
    KT,
    AircraftState,
    Controls,
    LiftModel,
    Runway,
    plant_defaults,
)

from .pilot_legs import R_EARTH, LateralGuidanceMixin, _bearing, _clamp, _distance, _Leg, _wrap
from .pilot_loops import PilotLoopsMixin
from .pilot_settings import PilotSettings, settings_for

__all__ = ["PilotSettings", "settings_for", "ScriptedPilot", "PHASES", "R_EARTH"]

PHASES = ("takeoff", "climb", "cruise", "descent", "approach", "landing", "rollout", "stopped")

# ---------------------------------------------------------------------------- the pilot
class ScriptedPilot(LateralGuidanceMixin, PilotLoopsMixin):
    """Flies the truth state from ``departure`` to ``arrival`` (see the module docstring)."""

    def __init__(self, perf, departure: Runway, arrival: Runway, cruise_altitude_m: float, cruise_mach: float,
                 route_points=(), settings: PilotSettings | None = None):
        for name, rw in (("departure", departure), ("arrival", arrival)):
            if not isinstance(rw, Runway):
                raise ValueError(f"{name} must be a Runway, got {rw!r}")
        if not (isinstance(cruise_altitude_m, (int, float)) and 300.0 <= cruise_altitude_m <= perf.limits.max_operating_altitude):
            raise ValueError(f"cruise_altitude_m={cruise_altitude_m!r} must be within 300 m and the "
                             f"type's ceiling {perf.limits.max_operating_altitude:.0f} m")
        if not (isinstance(cruise_mach, (int, float)) and 0.3 <= cruise_mach < perf.limits.mmo):
            raise ValueError(f"cruise_mach={cruise_mach!r} must be within 0.3 and MMO {perf.limits.mmo}")
        self.perf = perf
        self.departure, self.arrival = departure, arrival
        self.cruise_altitude_m = float(cruise_altitude_m)
        self.cruise_mach = float(cruise_mach)
        self.settings = settings or settings_for(perf)
        s = self.settings
        self.lift = LiftModel(perf)
        self.plant = plant_defaults(perf)
        self.n = int(perf.engine.count)
        self.to_flap = perf.detent(s.takeoff_flap).index
        self.land_flap = perf.detent(s.landing_flap).index
        self.approach_flaps = tuple(perf.detent(x).index for x in s.approach_flaps)
        self.vfe = [math.inf] + [d.vfe_cas for d in perf.detents[1:]]
        self.reversers = None   # set from the engines' defaults when known (fly_scripted)
        # route: climb-out point 8 km past the departure end, route points, the IP 12 nm out
        # on the arrival's extended centreline, the threshold, the far end
        pts = [departure.point(departure.length_m + 8000.0)]
        for p in route_points:
            lat, lon = p
            pts.append((float(lat), float(lon)))
        ip = arrival.point(-12.0 * NM)
        # a base point when the last inbound course meets the final course at more than 60 deg:
        # 22 nm out, 7 nm to the side the aircraft comes from (a simple intercept procedure)
        last = pts[-1]
        inbound = _bearing(*last, *ip)
        if abs(_wrap(inbound - arrival.heading_true_rad)) > math.radians(60.0):
            _, side = arrival.along_cross(*last)
            pts.append(arrival.point(-22.0 * NM, math.copysign(7.0 * NM, side if side else 1.0)))
        pts.append(ip)
        pts.append((arrival.threshold_lat_rad, arrival.threshold_lon_rad))
        self.legs = []
        start = (departure.threshold_lat_rad, departure.threshold_lon_rad)
        for p in pts:
            self.legs.append(_Leg(start, p, _distance(*start, *p), _bearing(*start, *p)))
            start = p
        self.legs[-1].final = True
        self.leg = 0
        self.phase = "takeoff"
        self.log: list[tuple[float, str]] = []
        # loop memories
        self._brake_release = False
        self._rotating = False
        self._theta_cmd = 0.0
        self._gamma_int = 0.0
        self._gamma_prev = None
        self._speed_int = 0.0
        self._flap = self.to_flap
        self._gear = True
        self._lever = 0.0
        self._gs_captured = False
        self._last_gs = 0.0
        self._brake = 1.0
        self._climb_thrust = False
        self._vapp = None
        self._decel_int = 0.0
        self._t_touchdown = None
        self._sb = 0.0
        self._wind_factor = 1.0
        self._high = False
        self._lat_next = -math.inf
        self._lat_bank = 0.0
        self._dtg_next = -math.inf
        self._dtg = 0.0
        self._dtg_t = 0.0
        self._level_s = 0.0
        self._sinking_s = 0.0


    def take_over(self, state: AircraftState, controls: Controls) -> None:
        """The crew takes over from the autoflight (or flies from the start): the legs from
        where the aircraft is (:meth:`leg_for_position`), the phase from where it is (on the
        runway before lift-off: take-off; after the touchdown: roll-out; in the air: approach
        within 25 nm to go below 10,000 ft above the runway, descent past the planned top of
        descent, cruise within 300 ft of the cruise level (or above it), climb below it,
        take-off below the acceleration height within 15 nm of the departure), and the loops
        from the present attitude, thrust and levers (``controls``)."""
        s = self.settings
        self.leg = self.leg_for_position(state.lat_rad, state.lon_rad)
        self._lat_next = self._dtg_next = -math.inf
        self._flap, self._gear = int(controls.flap_lever), bool(controls.gear_down)
        self._sb = float(controls.speedbrake)
        self._lever = max(controls.thrust_lever) if controls.thrust_lever else 0.0
        self._theta_cmd = state.pitch_rad
        self._gamma_prev = None
        self._gamma_int = self._speed_int = self._decel_int = 0.0
        self._vapp = None
        self._gs_captured = self._high = False
        self._wind_factor = _clamp(state.ground_speed_m_s / max(state.tas_m_s, 50.0), 0.7, 1.4)
        if state.on_ground:
            if state.touchdown is None:
                phase = "takeoff"
                self._brake_release = state.ground_speed_m_s > 1.0
                self._rotating = False
            else:
                phase = "rollout"
                self._t_touchdown = state.touchdown.t_s
                self._last_gs = state.ground_speed_m_s
        else:
            self._brake_release = self._rotating = True
            agl = state.height_agl_m
            dtg = self.distance_to_go(state)
            from_dep = _distance(state.lat_rad, state.lon_rad, self.departure.threshold_lat_rad,
                                 self.departure.threshold_lon_rad)
            if state.h_m < self.arrival.elevation_m + 10000 * FT and dtg < 25.0 * NM:
                phase = "approach"
            elif dtg < self._descent_path(state.h_m, inverse=True):
                phase = "descent"
            elif state.h_m > self.cruise_altitude_m - 300 * FT:
                phase = "cruise"
            elif agl < s.acceleration_height_m and from_dep < 15.0 * NM:
                phase = "takeoff"
            else:
                phase = "climb"
        self.log.append((state.t_s, "take-over"))
        self._set_phase(phase, state)


    def _set_phase(self, phase, state):
        if phase != self.phase:
            self.phase = phase
            self.log.append((state.t_s, phase))


    # ------------------------------------------------------------------ the frame
    def controls(self, state: AircraftState, air, dt: float) -> Controls:
        """Controls for this frame from the truth ``state`` and the ambient ``air``."""
        if not dt > 0.0:
            raise ValueError(f"dt={dt!r} s must be positive")
        s = self.settings
        n = self.n
        bank = 0.0
        speedbrake = 0.0
        brakes = 0.0
        phase = self.phase
        agl = state.height_agl_m
        if phase == "takeoff":
            vr, v2 = self.takeoff_speeds(state.mass_kg)
            if state.on_ground and state.touchdown is None:
                lever = 1.0
                to_thrust = n * self.perf.max_thrust("takeoff", air.pressure_pa, air.temperature_k, state.mach)
                if not self._brake_release:
                    brakes = 1.0
                    if state.thrust_n >= 0.9 * to_thrust:
                        self._brake_release = True
                        self.log.append((state.t_s, "brake release"))
                if self._brake_release:
                    brakes = 0.0
                if state.cas_m_s >= vr:
                    self._rotating = True
                if self._rotating:
                    self._theta_cmd = min(self._theta_cmd + s.rotation_rate_rad_s * dt,
                                          self.plant.tail_strike_pitch_rad - 2.5 * DEG)
                theta = self._theta_cmd
                self._gamma_int = 0.0
                self._gamma_prev = None
            else:
                lever = 1.0 if agl < s.thrust_reduction_height_m else self._rating_lever("max_climb", air, state.mach)
                v_target = self._tas(v2 + 10 * KT, air)
                gamma_cmd = self._gamma_for_speed(state, v_target, 0.0, 15.0 * DEG)
                theta = self._pitch_for_gamma(state, gamma_cmd, dt, 0.0, 0.25)
                # from the rotation attitude, pitch up no faster than the rotation rate
                self._theta_cmd = min(theta, self._theta_cmd + s.rotation_rate_rad_s * dt, s.climb_pitch_max_rad)
                theta = self._theta_cmd
                if self._gear and agl > 35 * FT and -state.v_down_m_s > 1.0:
                    self._gear = False
                if agl > 400 * FT:
                    bank = self._lateral_cached(state)
                if agl > s.acceleration_height_m:
                    self._set_phase("climb", state)
            self._lever = lever
            return Controls(theta, bank, (lever,) * n, self._flap, self._gear, 0.0, brakes)

        if phase in ("climb", "cruise", "descent", "approach"):
            bank = self._lateral_cached(state)
            dtg = self._dtg_cached(state)
            # wind: a tailwind stretches the descent over the ground by GS / TAS
            self._wind_factor = _clamp(state.ground_speed_m_s / max(state.tas_m_s, 50.0), 0.7, 1.4)
            if phase in ("climb", "cruise") and dtg < self._descent_path(state.h_m, inverse=True):
                self._set_phase("descent", state)
                phase = "descent"
            if phase == "descent" and state.h_m < self.arrival.elevation_m + 10000 * FT and dtg < 25.0 * NM:
                self._set_phase("approach", state)
                phase = "approach"

        if phase == "climb":
            # flaps in on the speed schedule
            if self._flap > 0 and agl > 1000 * FT and state.flap_position == self._flap:
                if state.cas_m_s >= self._min_speed(state.mass_kg, self._flap - 1):
                    self._flap -= 1
            lever = self._rating_lever("max_climb", air, state.mach)
            v_target = self._speed_target_climb_cruise(state, air)
            g_speed = self._gamma_for_speed(state, v_target, 0.0, 12.0 * DEG)
            g_alt = self._gamma_for_altitude(state, self.cruise_altitude_m, vs_max=40.0)
            gamma_cmd = min(g_speed, g_alt)
            theta = self._pitch_for_gamma(state, gamma_cmd, dt, state.bank_rad)
            if abs(self.cruise_altitude_m - state.h_m) < 30.0 and abs(state.v_down_m_s) < 2.0:
                self._set_phase("cruise", state)
                self._speed_int = 0.0
            self._lever = lever
            return Controls(theta, bank, (lever,) * n, self._flap, self._gear, 0.0, 0.0)

        if phase == "cruise":
            v_target = self._speed_target_climb_cruise(state, air, cruise=True)
            lever = self._lever_for_speed(state, air, v_target, dt, self._rating_lever("max_climb", air, state.mach))
            gamma_cmd = self._gamma_for_altitude(state, self.cruise_altitude_m, tau=15.0)
            theta = self._pitch_for_gamma(state, gamma_cmd, dt, state.bank_rad)
            self._lever = lever
            return Controls(theta, bank, (lever,) * n, self._flap, self._gear, 0.0, 0.0)

        if phase == "descent":
            elev = self.arrival.elevation_m
            h_level = elev + s.approach_height_m
            if state.h_m > 10500 * FT:
                cas = s.descent_cas_m_s
            else:
                cas = max(250 * KT, self._min_speed(state.mass_kg, 0) + 5 * KT)
            cas = min(cas, self.perf.limits.vmo_cas - 10 * KT)
            v_target = min(self._tas(cas, air), (min(self.cruise_mach, self.perf.limits.mmo - 0.02)) * air.speed_of_sound_m_s)
            dtg = self._dtg_cached(state)
            h_path = self._descent_path(dtg)
            above = state.h_m - h_path
            idle = 0.0
            lever = idle
            if above < -300.0:
                lever = _clamp(-above / 3000.0, 0.0, 0.4)
            # speedbrakes in proportion to the excess height above the path (slewed: no chatter)
            want = _clamp((above - 200.0) / 800.0, 0.0, 1.0)
            self._sb = _clamp(want, self._sb - 0.1 * dt, self._sb + 0.1 * dt)
            speedbrake = self._sb
            g_speed = self._gamma_for_speed(state, v_target, -7.0 * DEG, 0.0)
            g_alt = self._gamma_for_altitude(state, h_level)
            gamma_cmd = max(g_speed, g_alt)
            if abs(state.h_m - h_level) < 60.0:
                lever = self._lever_for_speed(state, air, v_target, dt, self._rating_lever("max_climb", air, state.mach))
            theta = self._pitch_for_gamma(state, gamma_cmd, dt, state.bank_rad)
            self._lever = lever
            return Controls(theta, bank, (lever,) * n, self._flap, self._gear, speedbrake, 0.0)

        if phase in ("approach", "landing"):
            return self._approach(state, air, dt, bank)

        # ---- rollout / stopped
        return self._rollout(state, air, dt)

    def _approach(self, state: AircraftState, air, dt: float, bank: float) -> Controls:
        s = self.settings
        n = self.n
        rw = self.arrival
        along, cross = rw.along_cross(state.lat_rad, state.lon_rad)
        d = s.aim_point_m - along          # to the aiming point, m
        # distance to the threshold: along the legs until established on the final leg
        dist_thr = -along if self.legs[self.leg].final else self._dtg_cached(state)
        elev = rw.elevation_m
        agl = state.h_m - elev             # height above the runway (a radio altimeter over flat ground)
        if self._vapp is None or state.flap_detent == self.land_flap:
            self._vapp = self.vref(state.mass_kg) + 5 * KT
        vapp = self._vapp
        # speed schedule: Vapp at 5 nm, 12 kt more per nm further out, at most 250 kt
        cas_t = _clamp(vapp + (dist_thr - 5.0 * NM) / NM * 12.0 * KT, vapp, 250 * KT)
        cas_t = max(cas_t, self._min_speed(state.mass_kg, int(state.flap_position)) if state.flap_detent != self.land_flap else vapp)
        cas_t = min(cas_t, self.vfe[state.flap_detent] - 8 * KT, self.vfe[min(state.flap_detent + 1, len(self.vfe) - 1)] - 8 * KT if state.flap_position % 1 else math.inf)
        # flaps as the speed allows
        if self._flap != self.land_flap:
            nxt = next((f for f in self.approach_flaps if f > self._flap), self.land_flap)
            ready = state.cas_m_s <= self.vfe[nxt] - 10 * KT and state.flap_position == self._flap
            if ready and (nxt != self.land_flap or dist_thr < 8.5 * NM) and dist_thr < 20.0 * NM:
                self._flap = nxt
        if not self._gear and dist_thr < 11.0 * NM and state.cas_m_s < self.perf.limits.vlo_extend_cas - 10 * KT:
            self._gear = True
        v_target = self._tas(cas_t, air)
        # vertical: altitude hold at the approach height, then the glide path from below
        h_gs = elev + d * math.tan(s.glide_path_rad)
        if (not self._gs_captured and self.legs[self.leg].final and abs(state.h_m - h_gs) < 15.0
                and dist_thr < 14.0 * NM and abs(cross) < 1000.0):
            self._gs_captured = True
            self.log.append((state.t_s, "glide path captured"))
        speedbrake = 0.0
        if self.phase == "approach" and agl < s.flare_height_m and self._gs_captured:
            self._set_phase("landing", state)
            # exponential flare dh/dt = -h / tau - v_td, tau from the sink rate at entry
            sink = max(state.v_down_m_s, 0.5)
            self._flare_tau = _clamp(agl / max(sink - s.touchdown_sink_m_s, 0.3), 1.5, 8.0)
        if self.phase == "landing":
            # the command leads by flare_lead_s to make up for the attitude and flight-path lags
            vs = -state.v_down_m_s
            vs_cmd = -(agl / self._flare_tau) - s.touchdown_sink_m_s - s.flare_lead_s * vs / self._flare_tau
            gamma_cmd = math.asin(_clamp(vs_cmd / state.tas_m_s, -0.2, 0.2))
            lever = 0.0 if agl < s.retard_height_m else self._lever_for_speed(state, air, v_target, dt, 1.0)
            if state.on_ground:
                self._set_phase("rollout", state)
                self._t_touchdown = state.t_s
                return self._rollout(state, air, dt)
        else:
            gs_vs = state.ground_speed_m_s * math.tan(s.glide_path_rad)
            if self._gs_captured:
                vs_cmd = -gs_vs + (h_gs - state.h_m) / 6.0
                gamma_cmd = math.asin(_clamp(vs_cmd / state.tas_m_s, -0.2, 0.1))
            elif self.legs[self.leg].final and state.h_m > h_gs + 15.0 and dist_thr < 14.0 * NM:
                # above the glide path: come down onto it from above at up to 2500 ft/min, with
                # the gear and the speedbrakes out for drag
                vs_cmd = -min(12.5, gs_vs + (state.h_m - h_gs) / 20.0)
                gamma_cmd = math.asin(_clamp(vs_cmd / state.tas_m_s, -0.2, 0.1))
                if state.h_m > h_gs + 100.0:
                    self._high = True
                    if state.cas_m_s < self.perf.limits.vlo_extend_cas - 10 * KT:
                        self._gear = True
            else:
                gamma_cmd = self._gamma_for_altitude(state, elev + s.approach_height_m, tau=15.0, vs_max=7.5)
            # overspeed protection: never steeper than the path that holds the target + 15 kt
            # (and VFE - 5 kt, VMO - 10 kt) at the present thrust
            v_max = min(cas_t + 15 * KT, self.vfe[state.flap_detent] - 5 * KT, self.perf.limits.vmo_cas - 10 * KT)
            gamma_cmd = max(gamma_cmd, self._gamma_for_speed(state, self._tas(v_max, air), -0.2, 0.1))
            lever = self._lever_for_speed(state, air, v_target, dt, self._rating_lever("max_climb", air, state.mach))
            want = 0.5 if (state.cas_m_s > cas_t + 10 * KT and lever <= 0.0) else 0.0
            if self._high and not self._gs_captured:
                want = 1.0
            self._sb = _clamp(want, self._sb - 0.1 * dt, self._sb + 0.1 * dt)
            speedbrake = self._sb
        flare = self.phase == "landing"
        theta = self._pitch_for_gamma(state, gamma_cmd, dt, state.bank_rad, 0.25 if flare else 0.1,
                                      self.settings.flare_gain if flare else 0.8)
        self._lever = lever
        if agl < 100 * FT and abs(cross) < 30.0:
            bank = _clamp(bank, -5.0 * DEG, 5.0 * DEG)
        return Controls(theta, bank, (lever,) * n, self._flap, self._gear, speedbrake, 0.0)

    def _rollout(self, state: AircraftState, air, dt: float) -> Controls:
        s = self.settings
        n = self.n
        if self.phase != "stopped" and state.ground_speed_m_s < 0.1 and state.on_ground:
            self._set_phase("stopped", state)
        if self.phase == "stopped":
            return Controls(0.0, 0.0, (0.0,) * n, self._flap, True, 1.0, 1.0)
        # lower the nose
        self._theta_cmd = max(0.0, min(self._theta_cmd, state.pitch_rad) - 1.5 * DEG * dt)
        cas = state.cas_m_s
        rev = self.reversers or (True,) * n
        if cas > 70 * KT:
            lv = -1.0
        elif cas > 30 * KT:
            lv = -0.1
        else:
            lv = 0.0
        levers = tuple(lv if rev[i] else 0.0 for i in range(n))
        # autobrake: deceleration target after 2 s on the ground
        t_td = self._t_touchdown if self._t_touchdown is not None else state.t_s
        brakes = 0.0
        if state.t_s - t_td > 2.0:
            decel = (self._last_gs - state.ground_speed_m_s) / dt if self._last_gs > 0 else 0.0
            self._decel_int = _clamp(self._decel_int + 0.3 * (s.autobrake_decel_m_s2 - decel) * dt, 0.0, 1.0)
            brakes = _clamp(self._decel_int + 0.1 * (s.autobrake_decel_m_s2 - decel), 0.0, 1.0)
        self._last_gs = state.ground_speed_m_s
        return Controls(self._theta_cmd, 0.0, levers, self._flap, True, 1.0, brakes)


