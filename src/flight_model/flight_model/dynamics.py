"""3-DOF point-mass flight dynamics with a ground model: the heart of the flight-physics plant.

Pure Python on scalar floats, SI throughout (m, s, kg, N, rad), deterministic, no global
state. Physics after chapter 3 of the seed thesis, converted to SI:

* Wind-axes force equations (eqs. 3.1-3.9, 3.24-3.25), generalised to a banked flight
  path with the thrust along the body x axis (thrust angle of attack eps = alpha)::

      dV/dt     = (T cos(alpha) - D) / m - g sin(gamma)                      (3.9, 3.37)
      dgamma/dt = ((L + T sin(alpha)) cos(mu) - m g cos(gamma)) / (m V)      (3.9)
      dchi/dt   = (L + T sin(alpha)) sin(mu) / (m V cos(gamma))             (3.60)

  V is the true airspeed, gamma the air-path angle, chi the air-path azimuth ("heading":
  no sideslip, so it is also the body yaw to within alpha sin(mu)), mu the bank angle
  about the velocity vector. Wings level they reduce to eq. 3.9/3.37; level and steady
  (L cos(mu) = W, eq. 3.59) the heading rate is g tan(mu) / V = g sqrt(n^2 - 1) / V with
  n = 1 / cos(mu) (eqs. 3.61-3.65), turn radius V^2 / (g tan(mu)) (eq. 3.64-3.65).
* Lift and drag (eq. 3.29): L = CL q S, D = CD q S, q = rho V^2 / 2. CL comes from a lift
  curve CL = CL0(config) + CL_alpha alpha (the type file's ``handling:``), rounded off above 90 % of
  CL_max and capped at CL_max(config) (the stall: no post-stall break is modelled, lift
  simply stops growing with alpha). CD is the performance model's drag polar
  (eq. 3.38/3.41 with compressibility, gear and speedbrake: ``performance.py``); near the
  ground its induced part CD - CD(CL=0) is reduced by ground effect (Raymer, "Aircraft
  Design: A Conceptual Approach", eq. 12.61: K_eff / K = 33 (h/b)^1.5 / (1 + 33 (h/b)^1.5),
  h the wing's height above the ground, b the span). Speedbrakes / ground spoilers also
  lower CL at a given alpha (``speedbrake_delta_cl_full``).
* Weight equation (eqs. 3.26-3.28): dm/dt = -(fuel that leaves the aircraft). In the plant
  the fuel system (``fuel_system.FuelSystem``) says what left and what each tank holds
  (``step(..., fuel_removed_kg=, fuel_by_tank_kg=)``); used alone (tests, the pilot's
  predictions) the engines' flows are taken from the tanks in ``FUEL_FEED_ORDER`` and the
  mass falls by exactly sum(flow) * dt.
* Angle of attack from the attitude: with no sideslip the body x axis is the velocity
  rotated up by alpha in the plane of symmetry, so (third row of C_b^n)::

      sin(theta) = sin(gamma) cos(alpha) + cos(gamma) sin(alpha) cos(mu)

  which wings level is alpha = theta - gamma; ``alpha_from_attitude`` solves it.
* Position: ground velocity = air velocity + wind (``winds.WindModel``); latitude and
  longitude rates on WGS-84 with the meridian / transverse radii of ``earth.radii``
  (``earth.geodetic_rates``, the IRS's own Earth shape). Gravity is the constant g0 of
  eq. 3.9 in the force equations (flat non-rotating Earth for the dynamics, as in the
  thesis' 3-DOF model). The altitude h is the atmosphere's geopotential altitude above
  MSL and is used as the height above the ellipsoid in the position rates: the
  difference (h z / R, 0.2 % of h at 11 km) and the geoid undulation are neglected.
  h is the height of the main-gear contact point (the plant has no CG offset).
* Inner loops belong to the plant (the FCCs come later and only send commands): pitch
  attitude follows its command through a second-order response (omega_n 2.5 rad/s,
  zeta 0.8: 10-90 % rise about 1.1 s) with a pitch-rate limit of 3 deg/s; bank follows
  through a first-order lag (1 s) with a roll-rate limit and |bank| <= 35 deg; flaps,
  gear and speedbrakes move at finite rates. Thrust is the engines' (``engines.py``).
* Ground model: on the ground gamma = 0, the runway (or terrain) elevation holds the
  gear, the normal force is N = m g - L - T sin(theta); rolling friction mu_r N, wheel
  brakes up to mu_b N (anti-skid), nosewheel steering that holds the runway centreline,
  a pitch limit at the tail-strike attitude (flagged), lift-off when the normal force
  vanishes, touchdown when the gear reaches the ground (recorded: position, distance
  past the threshold, lateral offset, sink rate; no bounce), roll-out to a stop.

Integration: Heun's method (RK2) at the caller's fixed step (the plant's 20 ms), with the
attitude inner loops advanced first and interpolated linearly across the step.
"""
from __future__ import annotations

import math
from typing import Callable, Mapping, Sequence

from avionics_bus.units import DEG, FT, KT  # noqa: F401 (re-exported: the plant's modules and tests take them from here)
from avionics_bus.units import G0 as G
from avionics_common import atmosphere as atm
from avionics_common import earth

from .lift import LiftModel, alpha_from_attitude, pitch_from_alpha, plant_defaults
from .state import AircraftState, Controls, LiftoffRecord, Runway, TouchdownRecord

__all__ = [
    "G", "Controls", "Runway", "AircraftState", "TouchdownRecord", "LiftoffRecord",
    "plant_defaults", "Dynamics", "LiftModel", "alpha_from_attitude",
    "pitch_from_alpha", "FUEL_FEED_ORDER",
]

_TWO_PI = 2.0 * math.pi

_WGS84_A = earth.WGS84_A
_WGS84_E2 = earth.WGS84_E2


# ============================================================================ fuel feed
# Tanks are emptied group by group; inside a group equally from every tank that still
# holds fuel. Order (a simplification of the 747-400 / A340 fuel-management schedules:
# centre first, then the tail tank's fuel, then the main / inner tanks, outer and reserve
# tanks last). A tank name matches a group if it contains one of the group's words.
FUEL_FEED_ORDER = (("center", "centre", "ctr"), ("stab", "trim", "tail"),
                   ("main", "inner", "wing"), ("outer", "reserve", "tip"))


def _feed_groups(names: Sequence[str]) -> tuple[tuple[int, ...], ...]:
    groups, used = [], set()
    for words in FUEL_FEED_ORDER:
        g = tuple(i for i, n in enumerate(names) if i not in used and any(w in n.lower() for w in words))
        used.update(g)
        if g:
            groups.append(g)
    rest = tuple(i for i in range(len(names)) if i not in used)
    if rest:
        groups.append(rest)
    return tuple(groups)


# ============================================================================ checks
def _finite(name: str, v) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ValueError(f"{name}={v!r} must be a number")
    if v != v:
        raise ValueError(f"{name}={v!r} is not a number (NaN)")
    if v in (math.inf, -math.inf):
        raise ValueError(f"{name}={v!r} must be finite")
    return float(v)


def _in_range(name: str, v, lo: float, hi: float, unit: str = "") -> float:
    v = _finite(name, v)
    if not lo <= v <= hi:
        raise ValueError(f"{name}={v!r}{unit} is outside [{lo:g}, {hi:g}]{unit}")
    return v


# ============================================================================ the dynamics
class Dynamics:
    """3-DOF point-mass aircraft with ground model (see the module docstring).

    ``perf``: ``performance.AircraftPerformance``; ``atmosphere``: anything with
    ``at_altitude(h) -> AirState``; ``winds``: anything with ``wind_at(lat, lon, h)``;
    ``ground_elevation(lat, lon) -> m MSL`` (terrain; registered runways override it over
    their surface); ``runways``: runways the plant knows (for the centreline steering and
    the touchdown record; ``reset_on_runway`` adds its runway).
    """

    def __init__(self, perf, atmosphere, winds=None, ground_elevation: Callable[[float, float], float] = lambda lat, lon: 0.0,
                 runways: Sequence[Runway] = (), defaults=None):
        from avionics_common.winds import NoWind

        self.perf = perf
        self.atmosphere = atmosphere
        self.winds = winds if winds is not None else NoWind()
        self.ground_elevation = ground_elevation
        self.defaults = defaults or plant_defaults(perf)
        self.lift = LiftModel(perf, self.defaults)
        self.n_engines = int(perf.engine.count)
        self.n_detents = len(perf.detents)
        self.wing_area = float(perf.wing_area)
        self.tank_names = tuple(t.name for t in perf.tanks)
        self.tank_capacity = tuple(t.capacity_kg for t in perf.tanks)
        self._feed = _feed_groups(self.tank_names)
        self.runways: list[Runway] = []
        for r in runways:
            self.add_runway(r)
        d = self.defaults
        self._info_cache: dict = {}
        self._span = float(perf.wing_span)
        self._wing_height = d.wing_height_m
        self._hg = 0.0
        self._cl_alpha = self.lift.cl_alpha
        self._cl_min = d.cl_min
        self._wn2 = d.pitch_omega_n_rad_s ** 2
        self._2zwn = 2.0 * d.pitch_zeta * d.pitch_omega_n_rad_s
        self._state: AircraftState | None = None

    # ------------------------------------------------------------------ set-up
    def add_runway(self, runway: Runway) -> None:
        if not isinstance(runway, Runway):
            raise ValueError(f"runway must be a Runway, got {runway!r}")
        if runway not in self.runways:
            self.runways.append(runway)

    @property
    def state(self) -> AircraftState | None:
        return self._state

    def _check_mass_fuel(self, mass_kg, fuel_by_tank_kg) -> tuple[float, list[float]]:
        mass = _finite("mass_kg", mass_kg)
        if mass <= 0.0:
            raise ValueError(f"mass_kg={mass_kg!r} must be positive")
        if isinstance(fuel_by_tank_kg, Mapping):
            unknown = [k for k in fuel_by_tank_kg if k not in self.tank_names]
            if unknown:
                raise ValueError(f"fuel_by_tank_kg: unknown tank {unknown[0]!r}; tanks: {', '.join(self.tank_names)}")
            fuel = [fuel_by_tank_kg.get(n, 0.0) for n in self.tank_names]
        else:
            fuel = list(fuel_by_tank_kg)
            if len(fuel) != len(self.tank_names):
                raise ValueError(f"fuel_by_tank_kg has {len(fuel)} entries; {self.perf.type} has "
                                 f"{len(self.tank_names)} tanks ({', '.join(self.tank_names)})")
        for i, f in enumerate(fuel):
            name = f"fuel_by_tank_kg[{self.tank_names[i]}]"
            f = _finite(name, f)
            if f < 0.0:
                raise ValueError(f"{name}={f!r} kg must not be negative")
            if f > self.tank_capacity[i] * (1.0 + 1e-9):
                raise ValueError(f"{name}={f!r} kg exceeds the tank's capacity {self.tank_capacity[i]:.1f} kg")
            fuel[i] = f
        if sum(fuel) >= mass:
            raise ValueError(f"mass_kg={mass!r} must exceed the fuel on board {sum(fuel):.1f} kg")
        return mass, fuel

    def _reset_common(self, mass, fuel, t_s):
        d = self.defaults
        self._t = float(t_s)
        self._mass = mass
        self._fuel = fuel
        self._fuel_used = 0.0
        self._theta_dot = 0.0
        self._bank_rate = 0.0
        self._tail_strike = False
        self._stalled = False
        self._touchdown = None
        self._liftoff = None
        self._ground_dist = 0.0
        self._air_dist = 0.0
        self._roll_dist = 0.0
        self._speedbrake = 0.0
        self._brakes = 0.0
        self._thrust = 0.0
        self._ff = 0.0
        self._aero = None           # cached aero at the current state: (config key, values)
        self._chi_dot = 0.0
        self._psi_dot = 0.0
        self._normal = 0.0
        self._max_bank = d.max_bank_rad

    def reset_on_runway(self, runway: Runway, mass_kg: float, fuel_by_tank_kg, flap_lever: int | None = None,
                        t_s: float = 0.0) -> AircraftState:
        """Lined up at the threshold of ``runway``, stationary, gear down, engines' thrust 0.

        ``mass_kg`` is the gross mass including the fuel; ``fuel_by_tank_kg`` a sequence in
        ``perf.tanks`` order or a mapping tank name -> kg. ``flap_lever``: the flaps already
        set for take-off (default: the type's first take-off detent).
        """
        if not isinstance(runway, Runway):
            raise ValueError(f"runway must be a Runway, got {runway!r}")
        mass, fuel = self._check_mass_fuel(mass_kg, fuel_by_tank_kg)
        if flap_lever is None:
            flap_lever = self.perf.detent(self.perf.takeoff_detents[0]).index
        flap = self._check_flap(flap_lever, "flap_lever")
        self.add_runway(runway)
        self._reset_common(mass, fuel, t_s)
        self._on_ground = True
        self._ground_runway = runway
        self._lat, self._lon = runway.threshold_lat_rad, runway.threshold_lon_rad
        self._h = runway.elevation_m
        self._hg = runway.elevation_m
        self._vg = 0.0
        self._psi = runway.heading_true_rad % _TWO_PI
        self._V = 0.0
        self._gamma = 0.0
        self._chi = self._psi
        self._theta = 0.0
        self._mu = 0.0
        self._flap = float(flap)
        self._gear = 1.0
        self._state = self._make_state(None, 0.0)
        return self._state

    def reset_in_flight(self, lat_rad: float, lon_rad: float, h_m: float, tas_m_s: float, heading_rad: float,
                        mass_kg: float, fuel_by_tank_kg, gamma_rad: float = 0.0, bank_rad: float = 0.0,
                        flap_lever: int = 0, gear_down: bool = False, pitch_rad: float | None = None,
                        thrust_n: float = 0.0, t_s: float = 0.0) -> AircraftState:
        """Airborne initial condition; ``pitch_rad`` None: the attitude for L + T sin(alpha)
        = W cos(gamma) / cos(bank) (the steady flight path, eq. 3.37 / 3.59) at total thrust ``thrust_n``."""
        mass, fuel = self._check_mass_fuel(mass_kg, fuel_by_tank_kg)
        lat = _in_range("lat_rad", lat_rad, -1.5, 1.5)
        lon = _finite("lon_rad", lon_rad)
        h = _finite("h_m", h_m)
        V = _finite("tas_m_s", tas_m_s)
        if V <= 1.0:
            raise ValueError(f"tas_m_s={tas_m_s!r} must exceed 1 m/s in flight")
        gamma = _in_range("gamma_rad", gamma_rad, -0.5 * math.pi, 0.5 * math.pi)
        bank = _in_range("bank_rad", bank_rad, -self.defaults.max_bank_rad, self.defaults.max_bank_rad)
        flap = self._check_flap(flap_lever, "flap_lever")
        self._reset_common(mass, fuel, t_s)
        self._on_ground = False
        self._ground_runway = None
        self._lat, self._lon, self._h = lat, lon, h
        self._hg = self._ground_height(lat, lon, h)
        if h <= self._hg:
            raise ValueError(f"h_m={h!r} is not above the ground ({self._hg:.1f} m)")
        self._V, self._gamma, self._chi = V, gamma, _finite("heading_rad", heading_rad) % _TWO_PI
        self._psi = self._chi
        self._vg = 0.0
        self._mu = bank
        self._flap = float(flap)
        self._gear = 1.0 if gear_down else 0.0
        if pitch_rad is None:
            pitch_rad = self.trim_pitch(h, V, gamma, bank, mass, thrust_n, flap, gear_down)
        self._theta = _finite("pitch_rad", pitch_rad)
        self._thrust = float(thrust_n)
        self._state = self._make_state(None, 0.0)
        return self._state

    def trim(self, h_m: float, tas_m_s: float, gamma_rad: float = 0.0, bank_rad: float = 0.0,
             mass_kg: float | None = None, flap_lever: float = 0.0, gear_down: bool = False,
             speedbrake: float = 0.0) -> tuple[float, float]:
        """(pitch attitude, total thrust) of the steady flight path (eq. 3.37 with dV/dt = 0 and
        eq. 3.9 with dgamma/dt = 0, banked as in eq. 3.59):
        T cos(alpha) = D + m g sin(gamma), (L + T sin(alpha)) cos(bank) = m g cos(gamma).
        No wind gradient, no fuel flow. Thrust may come out negative (a steep descent)."""
        m = self._mass if mass_kg is None else float(mass_kg)
        air = self.atmosphere.at_altitude(h_m)
        q = 0.5 * air.density_kg_m3 * tas_m_s * tas_m_s
        qs = q * self.wing_area
        mach = tas_m_s / air.speed_of_sound_m_s
        cfg = self.lift.configuration(int(flap_lever), bool(gear_down), speedbrake)
        w = m * G
        need = w * math.cos(gamma_rad) / math.cos(bank_rad)
        thrust, alpha = 0.0, 0.0
        for _ in range(50):
            cl = (need - thrust * math.sin(alpha)) / qs
            alpha_new = self.lift.alpha_for_cl(cl, flap_lever, speedbrake)
            cl = self.lift.lift_coefficient(alpha_new, flap_lever, speedbrake)
            drag = qs * self.perf.drag_coefficient(cl, mach, cfg)
            thrust_new = (drag + w * math.sin(gamma_rad)) / math.cos(alpha_new)
            done = abs(alpha_new - alpha) < 1e-13 and abs(thrust_new - thrust) < 1e-9 * max(1.0, abs(thrust))
            alpha, thrust = alpha_new, thrust_new
            if done:
                break
        return pitch_from_alpha(alpha, gamma_rad, bank_rad), thrust

    def trim_pitch(self, h_m: float, tas_m_s: float, gamma_rad: float, bank_rad: float, mass_kg: float,
                   thrust_n: float = 0.0, flap_lever: float = 0.0, gear_down: bool = False,
                   speedbrake: float = 0.0) -> float:
        """Pitch attitude for a steady flight path at a GIVEN total thrust:
        (L + T sin alpha) cos(bank) = m g cos(gamma)."""
        air = self.atmosphere.at_altitude(h_m)
        qs = 0.5 * air.density_kg_m3 * tas_m_s * tas_m_s * self.wing_area
        need = mass_kg * G * math.cos(gamma_rad) / math.cos(bank_rad)
        alpha = 0.0
        for _ in range(6):   # the thrust's normal component: a fast fixed point
            cl = (need - thrust_n * math.sin(alpha)) / qs
            alpha = self.lift.alpha_for_cl(cl, flap_lever, speedbrake)
        return pitch_from_alpha(alpha, gamma_rad, bank_rad)

    # ------------------------------------------------------------------ helpers
    def _check_flap(self, flap, name):
        if isinstance(flap, bool) or not isinstance(flap, (int, float)) or flap != flap or int(flap) != flap:
            raise ValueError(f"{name}={flap!r} must be a flap detent index (int)")
        flap = int(flap)
        if not 0 <= flap < self.n_detents:
            raise ValueError(f"{name}={flap!r}: {self.perf.type} has no flap detent {flap}; detents 0-"
                             f"{self.n_detents - 1} ({', '.join(d.name for d in self.perf.detents)})")
        return flap

    def _ground_height(self, lat, lon, h):
        """Ground elevation under the aircraft: a registered runway's elevation over its surface, else terrain."""
        for rw in self.runways:
            if h - rw.elevation_m < 3000.0 and rw.contains(lat, lon, 50.0):
                return rw.elevation_m
        return float(self.ground_elevation(lat, lon))

    def _runway_at(self, lat, lon):
        for rw in self.runways:
            if rw.contains(lat, lon, 50.0):
                return rw
        return None

    def _check_controls(self, c: Controls, thrust, ff, dt):
        if isinstance(dt, bool) or not isinstance(dt, (int, float)) or not dt > 0.0 or dt == math.inf:
            raise ValueError(f"dt={dt!r} s must be positive and finite")
        if not isinstance(c, Controls):
            raise ValueError(f"controls must be a Controls, got {type(c).__name__}")
        v = c.pitch_attitude_cmd_rad
        if not -1.6 <= v <= 1.6:
            _in_range("controls.pitch_attitude_cmd_rad", v, -1.6, 1.6, " rad")
        v = c.bank_cmd_rad
        if not -1.6 <= v <= 1.6:
            _in_range("controls.bank_cmd_rad", v, -1.6, 1.6, " rad")
        if not 0.0 <= c.speedbrake <= 1.0:
            _in_range("controls.speedbrake", c.speedbrake, 0.0, 1.0)
        if not 0.0 <= c.brakes <= 1.0:
            _in_range("controls.brakes", c.brakes, 0.0, 1.0)
        f = c.flap_lever
        if f.__class__ is not int or not 0 <= f < self.n_detents:
            self._check_flap(f, "controls.flap_lever")
        if c.gear_down is not True and c.gear_down is not False:
            raise ValueError(f"controls.gear_down={c.gear_down!r} must be a bool")
        n = self.n_engines
        if len(thrust) != n:
            raise ValueError(f"engines_thrust_n has {len(thrust)} entries; the aircraft has {n} engines")
        if len(ff) != n:
            raise ValueError(f"fuel_flow_kg_s has {len(ff)} entries; the aircraft has {n} engines")
        total_t = 0.0
        for i in range(n):
            t = thrust[i]
            if not -1e7 < t < 1e7:
                _in_range(f"engines_thrust_n[{i}]", t, -1e7, 1e7, " N")
            total_t += t
            q = ff[i]
            if not 0.0 <= q < 100.0:
                _in_range(f"fuel_flow_kg_s[{i}]", q, 0.0, 100.0, " kg/s")
        return total_t

    def _config_info(self, flap, gear_down, sb):
        """Per-configuration constants (cached): (cfg, cfg of the next detent or None, f, CL0, CL_max)."""
        lift = self.lift
        i = int(flap)
        f = flap - i
        cfg = lift.configuration(i, gear_down, sb)
        cl0 = lift.cl0[i]
        clmax = self.perf.cl_max(cfg)
        cfg2 = None
        if f > 1e-9:
            cfg2 = lift.configuration(i + 1, gear_down, sb)
            cl0 += f * (lift.cl0[i + 1] - cl0)
            clmax += f * (self.perf.cl_max(cfg2) - clmax)
        # zero-lift drag at low Mach: the induced part CD - CD(0) is what ground effect reduces
        cdz = self.perf.drag_coefficient(0.0, 0.0, cfg)
        if cfg2 is not None:
            cdz += f * (self.perf.drag_coefficient(0.0, 0.0, cfg2) - cdz)
        info = (cfg, cfg2, f, cl0 + sb * self.defaults.speedbrake_delta_cl_full, clmax,
                self.defaults.stall_knee * clmax, cdz)
        cache = self._info_cache
        if len(cache) > 4096:
            cache.clear()
        cache[(flap, gear_down, sb)] = info
        return info

    def _aero_at(self, V, gamma, h, theta, mu, key):
        """Aerodynamics at a state: (alpha, CL, CD, L, D, q, mach, air, stalled)."""
        air = self.atmosphere.at_altitude(h)
        q = 0.5 * air.density_kg_m3 * V * V
        mach = V / air.speed_of_sound_m_s
        if gamma == 0.0 and mu == 0.0:
            alpha = theta
        else:
            alpha = alpha_from_attitude(theta, gamma, mu)
        info = self._info_cache.get(key)
        if info is None:
            info = self._config_info(*key)
        cfg, cfg2, f, cl0, clmax, knee, cdz = info
        x = cl0 + self._cl_alpha * alpha
        if x <= knee:
            cl = x if x > self._cl_min else self._cl_min
            stalled = False
        elif x >= 2.0 * clmax - knee:
            cl, stalled = clmax, True
        else:
            dx = x - knee
            cl = x - dx * dx / (4.0 * (clmax - knee))
            stalled = False
        cd = self.perf.drag_coefficient(cl, mach, cfg)
        if cfg2 is not None:
            cd += f * (self.perf.drag_coefficient(cl, mach, cfg2) - cd)
        hw = h - self._hg + self._wing_height
        if hw < self._span:
            # ground effect on the induced drag, Raymer eq. 12.61:
            # K_eff / K = 33 (h/b)^1.5 / (1 + 33 (h/b)^1.5), h the wing's height above the ground
            x = 33.0 * (hw / self._span) ** 1.5 if hw > 0.0 else 0.0
            cd -= (cd - cdz) / (1.0 + x)
        qs = q * self.wing_area
        return alpha, cl, cd, cl * qs, cd * qs, q, mach, air, stalled

    @staticmethod
    def _rates(lat, h, vn, ve):
        s = math.sin(lat)
        dd = 1.0 - _WGS84_E2 * s * s
        re = _WGS84_A / math.sqrt(dd)
        rn = re * (1.0 - _WGS84_E2) / dd
        return vn / (rn + h), ve / ((re + h) * math.cos(lat))

    # ------------------------------------------------------------------ the step
    def step(self, controls: Controls, engines_thrust_n, fuel_flow_kg_s, dt: float,
             fuel_removed_kg: float | None = None, fuel_by_tank_kg=None) -> AircraftState:
        """Advance one frame of ``dt`` seconds; returns the new truth state. ``fuel_removed_kg``
        and ``fuel_by_tank_kg``: the fuel system's account of this frame (what left the
        aircraft, what the tanks now hold, in ``perf.tanks`` order); without them the engines'
        flows are burned in feed order."""
        if self._state is None:
            raise RuntimeError("Dynamics.step before reset_on_runway / reset_in_flight")
        T = self._check_controls(controls, engines_thrust_n, fuel_flow_kg_s, dt)
        d = self.defaults
        # --- weight equation (eqs. 3.26-3.28): exactly sum(flow) dt leaves the tanks
        ff = 0.0
        for q in fuel_flow_kg_s:
            ff += q
        m0 = self._mass
        if fuel_removed_kg is None:
            burn = self._burn(ff * dt)
        else:
            burn = float(fuel_removed_kg)
            if fuel_by_tank_kg is not None:
                self._fuel = [float(x) for x in fuel_by_tank_kg]
        m1 = m0 - burn
        self._mass = m1
        self._fuel_used += burn
        self._ff = ff
        self._thrust = T
        # --- actuators (rate limited)
        flap_cmd = float(controls.flap_lever)
        step_f = dt / d.flap_transit_s_per_detent
        fl = self._flap
        if fl != flap_cmd:
            fl = min(flap_cmd, fl + step_f) if flap_cmd > fl else max(flap_cmd, fl - step_f)
            if abs(fl - round(fl)) < 1e-9:
                fl = float(round(fl))
            self._flap = fl
        gear_cmd = 1.0 if controls.gear_down else 0.0
        if self._gear != gear_cmd:
            g_step = dt / d.gear_transit_s
            self._gear = min(1.0, self._gear + g_step) if gear_cmd > self._gear else max(0.0, self._gear - g_step)
        sb = self._speedbrake
        if sb != controls.speedbrake:
            s_step = dt * d.speedbrake_rate_per_s
            sb = min(controls.speedbrake, sb + s_step) if controls.speedbrake > sb else max(controls.speedbrake, sb - s_step)
            self._speedbrake = sb
        self._brakes = float(controls.brakes)
        gear_down = self._gear > 0.0
        # --- attitude inner loops (advanced first; interpolated across the step)
        theta0, mu0 = self._theta, self._mu
        if self._on_ground:
            lo, hi = 0.0, d.tail_strike_pitch_rad
        else:
            lo, hi = d.pitch_min_rad, d.pitch_max_rad
        cmd = controls.pitch_attitude_cmd_rad
        cmd = lo if cmd < lo else (hi if cmd > hi else cmd)
        rate = self._theta_dot + (self._wn2 * (cmd - theta0) - self._2zwn * self._theta_dot) * dt
        rmax = d.pitch_rate_max_rad_s
        rate = rmax if rate > rmax else (-rmax if rate < -rmax else rate)
        theta1 = theta0 + rate * dt
        if self._on_ground:
            if theta1 >= d.tail_strike_pitch_rad:
                theta1 = d.tail_strike_pitch_rad
                self._tail_strike = True
                rate = min(rate, 0.0)
            if theta1 < 0.0:
                theta1, rate = 0.0, max(rate, 0.0)
        self._theta_dot = rate
        self._theta = theta1
        if self._on_ground:
            bcmd = 0.0
        else:
            bmax = self._max_bank
            bcmd = controls.bank_cmd_rad
            bcmd = bmax if bcmd > bmax else (-bmax if bcmd < -bmax else bcmd)
        brate = (bcmd - mu0) / d.roll_tau_s
        rr = d.roll_rate_max_rad_s
        brate = rr if brate > rr else (-rr if brate < -rr else brate)
        mu1 = mu0 + brate * dt
        if (bcmd - mu0) * (bcmd - mu1) < 0.0:
            mu1 = bcmd
        self._bank_rate = (mu1 - mu0) / dt
        self._mu = mu1
        key = (self._flap, gear_down, sb)
        if self._on_ground:
            event = self._ground_step(controls, T, m0, m1, theta0, theta1, key, dt)
        else:
            event = self._air_step(T, m0, m1, theta0, theta1, mu0, mu1, key, dt)
        self._t += dt
        self._state = self._make_state(event, dt)
        return self._state

    def _burn(self, amount: float) -> float:
        """Take ``amount`` kg from the tanks in feed order; returns what was available."""
        if amount <= 0.0:
            return 0.0
        fuel = self._fuel
        left = amount
        for group in self._feed:
            while left > 0.0:
                live = [i for i in group if fuel[i] > 0.0]
                if not live:
                    break
                share = left / len(live)
                short = False
                for i in live:
                    if fuel[i] >= share:
                        fuel[i] -= share
                        left -= share
                    else:
                        left -= fuel[i]
                        fuel[i] = 0.0
                        short = True
                if not short:
                    left = 0.0
            if left <= 0.0:
                return amount
        return amount - left

    # ------------------------------------------------------------------ airborne
    def _air_derivs(self, V, gamma, chi, lat, lon, h, theta, mu, m, T, key, aero=None):
        if aero is None:
            aero = self._aero_at(V, gamma, h, theta, mu, key)
        alpha, cl, cd, L, D, q, mach, air, stalled = aero
        sa, ca = math.sin(alpha), math.cos(alpha)
        sg, cg = math.sin(gamma), math.cos(gamma)
        fn = L + T * sa
        Vs = V if V > 1.0 else 1.0
        dV = (T * ca - D) / m - G * sg
        dgamma = (fn * math.cos(mu) - m * G * cg) / (m * Vs)
        cgs = cg if cg > 1e-3 else 1e-3
        dchi = fn * math.sin(mu) / (m * Vs * cgs)
        wn, we = self.winds.wind_at(lat, lon, h)
        vh = V * cg
        vn = vh * math.cos(chi) + wn
        ve = vh * math.sin(chi) + we
        dlat, dlon = self._rates(lat, h, vn, ve)
        return dV, dgamma, dchi, dlat, dlon, V * sg, aero, wn, we, vn, ve, fn

    def _air_step(self, T, m0, m1, theta0, theta1, mu0, mu1, key, dt):
        V0, g0, c0, la0, lo0, h0 = self._V, self._gamma, self._chi, self._lat, self._lon, self._h
        cached = self._aero
        aero0 = cached[1] if cached is not None and cached[0] == key else None
        k1 = self._air_derivs(V0, g0, c0, la0, lo0, h0, theta0, mu0, m0, T, key, aero0)
        Vp = V0 + dt * k1[0]
        k2 = self._air_derivs(Vp, g0 + dt * k1[1], c0 + dt * k1[2], la0 + dt * k1[3], lo0 + dt * k1[4],
                              h0 + dt * k1[5], theta1, mu1, m1, T, key)
        hdt = 0.5 * dt
        V1 = V0 + hdt * (k1[0] + k2[0])
        g1 = g0 + hdt * (k1[1] + k2[1])
        c1 = (c0 + hdt * (k1[2] + k2[2])) % _TWO_PI
        la1 = la0 + hdt * (k1[3] + k2[3])
        lo1 = lo0 + hdt * (k1[4] + k2[4])
        h1 = h0 + hdt * (k1[5] + k2[5])
        if V1 < 1.0:
            V1 = 1.0
        if g1 > 1.5:
            g1 = 1.5
        elif g1 < -1.5:
            g1 = -1.5
        self._chi_dot = 0.5 * (k1[2] + k2[2])
        gs0 = math.hypot(k1[9], k1[10])
        gs1 = math.hypot(k2[9], k2[10])
        self._ground_dist += hdt * (gs0 + gs1)
        self._air_dist += hdt * (V0 * math.cos(g0) + Vp * math.cos(g0 + dt * k1[1]))
        hg1 = self._ground_height(la1, lo1, h1)
        if h1 <= hg1:
            return self._touchdown_event(h0, self._hg, h1, hg1, la0, lo0, la1, lo1, V1, g1, c1, theta1, mu1,
                                         k1, k2, key, m1, dt)
        self._V, self._gamma, self._chi, self._lat, self._lon, self._h = V1, g1, c1, la1, lo1, h1
        self._hg = hg1
        self._aero = (key, self._aero_now(key))
        return None

    def _aero_now(self, key):
        if self._on_ground:
            return None
        return self._aero_at(self._V, self._gamma, self._h, self._theta, self._mu, key)

    def _touchdown_event(self, h0, hg0, h1, hg1, la0, lo0, la1, lo1, V1, g1, c1, theta1, mu1, k1, k2, key, m1, dt):
        a0, a1 = h0 - hg0, h1 - hg1
        s = a0 / (a0 - a1) if a0 > a1 else 1.0
        s = 0.0 if s < 0.0 else (1.0 if s > 1.0 else s)
        lat = la0 + s * (la1 - la0)
        lon = lo0 + s * (lo1 - lo0)
        # vertical speed at contact: the step's mean (h1 - h0)/dt is the Heun slope
        sink = -(h1 - h0) / dt
        vn = k1[9] + s * (k2[9] - k1[9])
        ve = k1[10] + s * (k2[10] - k1[10])
        rw = self._runway_at(lat, lon)
        if rw is not None:
            along, cross = rw.along_cross(lat, lon)
        else:
            along, cross = math.nan, math.nan
        air = self.atmosphere.at_altitude(hg1)
        cas = _cas(V1, air)
        td = TouchdownRecord(self._t + s * dt, lat, lon, along, cross, sink, math.hypot(vn, ve), cas,
                             theta1, mu1, m1, rw is not None, rw)
        if self._touchdown is None:
            self._touchdown = td
        # on the ground: the tyres kill the lateral velocity; the speed along the heading remains
        psi = c1
        self._on_ground = True
        self._ground_runway = rw if rw is not None else Runway(lat, lon, psi, hg1, 1e5, 1e4, "touchdown track")
        self._lat, self._lon, self._h, self._hg = la1, lo1, hg1, hg1
        self._psi = psi
        self._vg = max(0.0, vn * math.cos(psi) + ve * math.sin(psi))
        self._V, self._gamma, self._chi = V1, 0.0, c1
        self._mu = 0.0
        self._bank_rate = 0.0
        self._roll_dist = 0.0
        if self._theta < 0.0:
            self._theta, self._theta_dot = 0.0, 0.0
        if self._theta >= self.defaults.tail_strike_pitch_rad:
            self._tail_strike = True
        self._aero = None
        return "touchdown"

    # ------------------------------------------------------------------ on the ground
    def _ground_derivs(self, vg, psi, lat, lon, theta, m, T, key, brakes):
        h = self._h
        wn, we = self.winds.wind_at(lat, lon, h)
        cp, sp = math.cos(psi), math.sin(psi)
        vn, ve = vg * cp, vg * sp
        un, ue = vn - wn, ve - we
        va = math.hypot(un, ue)
        aero = self._aero_at(va, 0.0, h, theta, 0.0, key)
        alpha, cl, cd, L, D, q, mach, air, stalled = aero
        along = un * cp + ue * sp
        d_along = D * along / va if va > 1e-6 else 0.0
        st, ct = math.sin(theta), math.cos(theta)
        n = m * G - L - T * st
        nn = n if n > 0.0 else 0.0
        d = self.defaults
        resist = (d.rolling_friction + d.braking_friction * brakes) * nn
        push = T * ct - d_along
        if vg <= 1e-9 and push <= resist:
            dvg = 0.0 if push >= -resist else (push + resist) / m
            dvg = max(dvg, 0.0)
        else:
            dvg = (push - resist) / m
        # nosewheel steering onto the centreline of the runway under the wheels
        rw = self._ground_runway
        dpsi = 0.0
        if rw is not None and vg > 0.5:
            _, cross = rw.along_cross(lat, lon)
            want = rw.heading_true_rad - math.atan2(cross, max(60.0, 3.0 * vg))
            err = (want - psi + math.pi) % _TWO_PI - math.pi
            rmax = d.steering_rate_max_rad_s
            dpsi = 1.0 * err
            dpsi = rmax if dpsi > rmax else (-rmax if dpsi < -rmax else dpsi)
        dlat, dlon = self._rates(lat, h, vn, ve)
        return dvg, dpsi, dlat, dlon, n, aero, wn, we, un, ue, va

    def _ground_step(self, controls, T, m0, m1, theta0, theta1, key, dt):
        vg0, p0, la0, lo0 = self._vg, self._psi, self._lat, self._lon
        b = self._brakes
        k1 = self._ground_derivs(vg0, p0, la0, lo0, theta0, m0, T, key, b)
        vgp = vg0 + dt * k1[0]
        if vgp < 0.0:
            vgp = 0.0
        k2 = self._ground_derivs(vgp, p0 + dt * k1[1], la0 + dt * k1[2], lo0 + dt * k1[3], theta1, m1, T, key, b)
        hdt = 0.5 * dt
        vg1 = vg0 + hdt * (k1[0] + k2[0])
        if vg1 < 1e-6:
            vg1 = 0.0
        self._vg = vg1
        self._psi = (p0 + hdt * (k1[1] + k2[1])) % _TWO_PI
        self._psi_dot = 0.5 * (k1[1] + k2[1])
        self._lat = la0 + hdt * (k1[2] + k2[2])
        self._lon = lo0 + hdt * (k1[3] + k2[3])
        dist = hdt * (vg0 + vg1)
        self._ground_dist += dist
        self._roll_dist += dist
        self._air_dist += hdt * (k1[10] + k2[10])
        # the state at the end of the step
        k3 = self._ground_derivs(vg1, self._psi, self._lat, self._lon, theta1, m1, T, key, b)
        self._normal = max(0.0, k3[4])
        self._ground_aero = k3
        if k3[4] < 0.0 and vg1 > 10.0:
            # lift-off: the gear unloads; air-path state from the air-relative velocity
            un, ue, va = k3[8], k3[9], k3[10]
            self._on_ground = False
            self._V = va
            self._gamma = 0.0
            self._chi = math.atan2(ue, un) % _TWO_PI
            self._mu = 0.0
            self._normal = 0.0
            air = k3[5][7]
            if self._liftoff is None:
                self._liftoff = LiftoffRecord(self._t + dt, self._lat, self._lon, self._roll_dist, _cas(va, air), theta1)
            self._ground_runway = None
            self._aero = (key, self._aero_now(key))
            return "liftoff"
        if vg1 == 0.0:
            self._roll_dist = 0.0
        return None

    # ------------------------------------------------------------------ output
    def _make_state(self, event, dt) -> AircraftState:
        key = (self._flap, self._gear > 0.0, self._speedbrake)
        T = self._thrust
        theta = self._theta
        if self._on_ground:
            k = getattr(self, "_ground_aero", None)
            if k is None or event is not None or dt == 0.0:
                k = self._ground_derivs(self._vg, self._psi, self._lat, self._lon, theta, self._mass, T, key, self._brakes)
                self._ground_aero = k
                self._normal = max(0.0, k[4])
            alpha, cl, cd, L, D, q, mach, air, stalled = k[5]
            wn, we = k[6], k[7]
            un, ue, va = k[8], k[9], k[10]
            V = va
            gamma = 0.0
            mu = 0.0
            chi = (math.atan2(ue, un) % _TWO_PI) if va > 0.1 else self._psi
            psi = self._psi
            vn, ve, vd = self._vg * math.cos(psi), self._vg * math.sin(psi), 0.0
            phi_b, theta_b, psi_b = 0.0, theta, psi
            phid, psid = 0.0, self._psi_dot
            normal = self._normal
            fn = L + T * math.sin(alpha)
            wow = normal > 0.0
            heading = psi
        else:
            cached = self._aero
            if cached is None or cached[0] != key:
                cached = (key, self._aero_now(key))
                self._aero = cached
            alpha, cl, cd, L, D, q, mach, air, stalled = cached[1]
            V, gamma, mu, chi = self._V, self._gamma, self._mu, self._chi
            wn, we = self.winds.wind_at(self._lat, self._lon, self._h)
            sg, cg = math.sin(gamma), math.cos(gamma)
            vn = V * cg * math.cos(chi) + wn
            ve = V * cg * math.sin(chi) + we
            vd = -V * sg
            # body Euler angles: x_b = cos(a) x_w - sin(a) z_w, y_b = y_w (no sideslip)
            sa, ca = math.sin(alpha), math.cos(alpha)
            sm, cm = math.sin(mu), math.cos(mu)
            sc, cc = math.sin(chi), math.cos(chi)
            xwn, xwe, xwd = cg * cc, cg * sc, -sg
            zwn, zwe, zwd = sm * sc + cm * sg * cc, -sm * cc + cm * sg * sc, cm * cg
            xbn, xbe, xbd = ca * xwn - sa * zwn, ca * xwe - sa * zwe, ca * xwd - sa * zwd
            theta_b = math.asin(-xbd if -1.0 <= -xbd <= 1.0 else math.copysign(1.0, -xbd))
            psi_b = math.atan2(xbe, xbn) % _TWO_PI
            phi_b = math.atan2(sm * cg, -sa * sg + ca * cm * cg) if (sm != 0.0 or sa != 0.0) else 0.0
            phid, psid = self._bank_rate, self._chi_dot
            normal = 0.0
            fn = L + T * math.sin(alpha)
            wow = False
            heading = chi
        m = self._mass
        # body rates from the Euler-angle rates (phi_dot ~ bank rate, psi_dot ~ heading rate)
        thd = self._theta_dot
        sp, cp = math.sin(phi_b), math.cos(phi_b)
        st, ct = math.sin(theta_b), math.cos(theta_b)
        p = phid - psid * st
        qr = thd * cp + psid * ct * sp
        r = -thd * sp + psid * ct * cp
        gs = math.hypot(vn, ve)
        fuel = tuple(self._fuel)
        fuel_total = 0.0
        for f in fuel:
            fuel_total += f
        return AircraftState(
            self._t, self._lat, self._lon, self._h, self._h - self._hg, self._hg,
            V, _cas(V, air), mach, gamma, heading, mu, theta, phi_b, psi_b, alpha, p, qr, r,
            vn, ve, vd, gs, (math.atan2(ve, vn) % _TWO_PI) if gs > 0.01 else heading, wn, we,
            air.pressure_pa, air.temperature_k, air.density_kg_m3, q, cl, cd, L, D, T,
            fn / (m * G) if not self._on_ground else (fn + normal) / (m * G),
            m, fuel, fuel_total, self._fuel_used, self._ff, self._on_ground, wow, normal, stalled,
            self._tail_strike, self._flap, int(self._flap), self._gear, self._speedbrake, self._brakes,
            self._ground_dist, self._air_dist, self._touchdown, self._liftoff)


def _cas(tas: float, air) -> float:
    """Calibrated airspeed from TAS in the given air."""
    if tas <= 0.0:
        return 0.0
    return atm.mach_to_cas_unchecked(tas / air.speed_of_sound_m_s, air.pressure_pa)
