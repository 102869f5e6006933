"""The hand-flying pilot's loops: speeds of the configuration, speed on pitch (energy law and
flight-path-angle loop), altitude capture, speed on thrust, levers for a thrust or a rating.
"""
from __future__ import annotations

import math

from avionics_bus.units import NM
from avionics_common import atmosphere as atm
from flight_model.dynamics import (
    DEG,
    FT,
    KT,
    AircraftState,
    G,
    pitch_from_alpha,
)

from .pilot_legs import _clamp


class PilotLoopsMixin:
    """The pilot's speeds and control loops (plain Python on floats, deterministic)."""

    # ------------------------------------------------------------------ speeds
    def vs1g(self, mass_kg: float, flap: int) -> float:
        return self.perf.stall_speed_cas(mass_kg, self.perf.configuration(flap))

    def takeoff_speeds(self, mass_kg: float) -> tuple[float, float]:
        """(VR, V2), CAS m/s."""
        vs = self.vs1g(mass_kg, self.to_flap)
        return self.settings.vr_factor * vs, self.settings.v2_factor * vs

    def vref(self, mass_kg: float) -> float:
        return self.settings.vref_factor * self.vs1g(mass_kg, self.land_flap)

    def _min_speed(self, mass, flap):
        return self.settings.min_manoeuvre_factor * self.vs1g(mass, flap)

    def _descent_path(self, x: float, inverse: bool = False) -> float:
        """The planned descent: 3 nm per 1000 ft to lose (times GS / TAS), reaching the runway
        elevation 20 nm beyond the threshold's distance (the deceleration allowance), never below the
        approach height. x = distance to go (m) -> altitude (m); inverse: altitude -> distance."""
        elev = self.arrival.elevation_m
        per_m = 3.0 * NM / (1000.0 * FT) * self._wind_factor
        if inverse:
            return (x - elev) * per_m + 20.0 * NM
        return max(elev + self.settings.approach_height_m, elev + (x - 20.0 * NM) / per_m)

    def _pitch_for_gamma(self, state: AircraftState, gamma_cmd: float, dt: float, bank: float,
                         dn: float = 0.1, kp: float = 0.8) -> float:
        """Flight-path-angle loop: pitch = gamma_cmd + alpha(required lift) + PI(gamma error).

        The commanded path angle changes at most at dn g / V (a load-factor increment of
        ``dn``: 0.1 g in normal flight, the comfort figure airline autopilots keep to)."""
        prev = self._gamma_prev
        if prev is None:
            prev = state.gamma_rad
        step = dn * G / max(state.tas_m_s, 50.0) * dt
        gamma_cmd = _clamp(gamma_cmd, prev - step, prev + step)
        self._gamma_prev = gamma_cmd
        q = max(state.dynamic_pressure_pa, 200.0)
        qs = q * self.perf.wing_area
        need = state.mass_kg * G * math.cos(gamma_cmd) / max(math.cos(bank), 0.5)
        cl = need / qs
        alpha = self.lift.alpha_for_cl(cl, state.flap_position, state.speedbrake_position)
        err = gamma_cmd - state.gamma_rad
        self._gamma_int = _clamp(self._gamma_int + 0.4 * err * dt, -3.0 * DEG, 3.0 * DEG)
        return pitch_from_alpha(alpha, gamma_cmd, bank) + kp * err + self._gamma_int

    def _gamma_for_speed(self, state: AircraftState, v_target_tas: float, lo: float, hi: float) -> float:
        """Speed on pitch: sin(gamma) = (T - D)/W - a_cmd/g with a_cmd = k (V_target - V)."""
        e = v_target_tas - state.tas_m_s
        a_cmd = _clamp(0.12 * e, -0.6, 0.6)
        w = state.mass_kg * G
        s = (state.thrust_n - state.drag_n) / w - a_cmd / G
        return _clamp(math.asin(_clamp(s, -0.5, 0.5)), lo, hi)

    @staticmethod
    def _gamma_for_altitude(state: AircraftState, h_target: float, tau: float = 12.0, vs_max: float = 12.0) -> float:
        vs = _clamp((h_target - state.h_m) / tau, -vs_max, vs_max)
        return math.asin(_clamp(vs / max(state.tas_m_s, 30.0), -0.4, 0.4))

    def _lever_for_speed(self, state: AircraftState, air, v_target_tas: float, dt: float, lever_max: float) -> float:
        """Speed on thrust: T = D + W sin(gamma) + m a_cmd, a_cmd = PI(speed error)."""
        e = v_target_tas - state.tas_m_s
        self._speed_int = _clamp(self._speed_int + 0.02 * e * dt, -0.3, 0.3)
        a_cmd = _clamp(0.25 * e, -0.8, 0.8) + self._speed_int
        need = state.drag_n + state.mass_kg * (G * math.sin(state.gamma_rad) + a_cmd)
        return _clamp(self._lever_from_thrust(need / self.n, air, state.mach), 0.0, lever_max)

    def _lever_from_thrust(self, thrust_per_engine, air, mach):
        return self.perf.lever_for_thrust(thrust_per_engine, air.pressure_pa, air.temperature_k, mach)

    def _rating_lever(self, rating, air, mach):
        return self.perf.lever_for_rating(rating, air.pressure_pa, air.temperature_k, mach)

    @staticmethod
    def _tas(cas, air):
        """TAS of a CAS in the given air (subsonic isentropic, thesis eqs. 3.10-3.11)."""
        return atm.cas_to_mach_unchecked(cas, air.pressure_pa) * air.speed_of_sound_m_s

    def _speed_target_climb_cruise(self, state, air, cruise=False):
        s = self.settings
        lim = self.perf.limits
        if cruise:
            mach = self.cruise_mach
            cas = lim.vmo_cas - 10 * KT
        else:
            mach = s.climb_mach or self.cruise_mach
            if state.h_m < 10000.0 * FT:
                cas = max(250 * KT, self._min_speed(state.mass_kg, 0) + 5 * KT)
            else:
                cas = s.climb_cas_m_s
        cas = min(cas, lim.vmo_cas - 10 * KT, self.vfe[state.flap_detent] - 5 * KT,
                  self.vfe[min(state.flap_detent + 1, len(self.vfe) - 1)] - 5 * KT if state.flap_position % 1 else math.inf)
        tas = self._tas(cas, air)
        tas_m = min(mach, lim.mmo - 0.02) * air.speed_of_sound_m_s
        return min(tas, tas_m)
