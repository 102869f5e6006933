"""The plant's small data types: the controls, a runway, the aircraft's state, the
touchdown and lift-off records (moved from dynamics.py; :mod:`flight_model.dynamics` re-exports them)."""
from __future__ import annotations

import math
from dataclasses import dataclass

from avionics_bus.units import G0 as G
from avionics_common import earth


# ============================================================================ small data types
@dataclass
class Controls:
    """What the plant receives each frame (after the FCC voter). SI, radians."""

    pitch_attitude_cmd_rad: float = 0.0
    bank_cmd_rad: float = 0.0
    thrust_lever: tuple = (0.0, 0.0, 0.0, 0.0)  # 0 idle .. 1 take-off rating; < 0 reverse (to -1)
    flap_lever: int = 0                          # detent index (0 = up)
    gear_down: bool = True
    speedbrake: float = 0.0                      # 0..1
    brakes: float = 0.0                          # 0..1 wheel brake pressure


@dataclass(frozen=True)
class Runway:
    """A runway: threshold position (WGS-84, rad), true heading (rad), elevation (m MSL), length (m)."""

    threshold_lat_rad: float
    threshold_lon_rad: float
    heading_true_rad: float
    elevation_m: float
    length_m: float
    width_m: float = 60.0
    name: str = ""

    def __post_init__(self):
        for key in ("threshold_lat_rad", "threshold_lon_rad", "heading_true_rad", "elevation_m", "length_m", "width_m"):
            v = getattr(self, key)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"Runway.{key}={v!r} must be a finite number")
        if abs(self.threshold_lat_rad) > 1.5:
            raise ValueError(f"Runway.threshold_lat_rad={self.threshold_lat_rad!r} is not a latitude in radians")
        if not self.length_m > 0.0 or not self.width_m > 0.0:
            raise ValueError(f"Runway.length_m={self.length_m!r} and width_m={self.width_m!r} must be positive")
        rn, re = earth.radii(self.threshold_lat_rad)
        object.__setattr__(self, "_k_north", rn + self.elevation_m)
        object.__setattr__(self, "_k_east", re + self.elevation_m)
        object.__setattr__(self, "_cos_h", math.cos(self.heading_true_rad))
        object.__setattr__(self, "_sin_h", math.sin(self.heading_true_rad))

    def along_cross(self, lat_rad: float, lon_rad: float) -> tuple[float, float]:
        """(distance past the threshold along the centreline, lateral offset, + right), m.

        Local tangent plane at the threshold (meridian / transverse radii, cosine of the mean
        latitude): better than 1 m within 20 km of the threshold.
        """
        dn = (lat_rad - self.threshold_lat_rad) * self._k_north
        de = (lon_rad - self.threshold_lon_rad) * self._k_east * math.cos(0.5 * (lat_rad + self.threshold_lat_rad))
        return dn * self._cos_h + de * self._sin_h, -dn * self._sin_h + de * self._cos_h

    def point(self, along_m: float, cross_m: float = 0.0) -> tuple[float, float]:
        """(lat, lon) of a point given along / cross distances from the threshold (inverse of along_cross)."""
        dn = along_m * self._cos_h - cross_m * self._sin_h
        de = along_m * self._sin_h + cross_m * self._cos_h
        lat = self.threshold_lat_rad + dn / self._k_north
        return lat, self.threshold_lon_rad + de / (self._k_east * math.cos(0.5 * (lat + self.threshold_lat_rad)))

    def contains(self, lat_rad: float, lon_rad: float, margin_m: float = 0.0) -> bool:
        along, cross = self.along_cross(lat_rad, lon_rad)
        return -margin_m <= along <= self.length_m + margin_m and abs(cross) <= 0.5 * self.width_m + margin_m


@dataclass(frozen=True)
class TouchdownRecord:
    t_s: float
    lat_rad: float
    lon_rad: float
    distance_past_threshold_m: float   # along the centreline of ``runway`` (nan off a runway)
    lateral_offset_m: float            # + right of the centreline
    sink_rate_m_s: float               # vertical speed at contact, positive down
    ground_speed_m_s: float
    cas_m_s: float
    pitch_rad: float
    bank_rad: float
    mass_kg: float
    on_runway: bool
    runway: Runway | None


@dataclass(frozen=True)
class LiftoffRecord:
    t_s: float
    lat_rad: float
    lon_rad: float
    ground_roll_m: float               # distance rolled since the last reset / stop
    cas_m_s: float
    pitch_rad: float


@dataclass(slots=True)
class AircraftState:
    """The plant's truth at one frame instant (SI, radians).

    A snapshot: ``Dynamics.step`` returns a new one each frame and never touches one it has
    returned (not frozen only because a frozen dataclass costs 5 us more to build).
    """

    t_s: float
    lat_rad: float
    lon_rad: float
    h_m: float                     # geopotential altitude MSL of the gear contact point
    height_agl_m: float
    ground_elevation_m: float
    tas_m_s: float
    cas_m_s: float
    mach: float
    gamma_rad: float               # air-path angle
    heading_rad: float             # air-path azimuth chi (= body yaw, no sideslip), [0, 2 pi)
    bank_rad: float                # bank about the velocity vector
    pitch_rad: float               # body pitch attitude theta
    roll_rad: float                # body roll (Euler, from chi, gamma, bank, alpha)
    yaw_rad: float                 # body yaw (Euler), [0, 2 pi)
    alpha_rad: float
    p_rad_s: float                 # body rates
    q_rad_s: float
    r_rad_s: float
    v_north_m_s: float             # ground velocity NED
    v_east_m_s: float
    v_down_m_s: float
    ground_speed_m_s: float
    track_rad: float
    wind_north_m_s: float
    wind_east_m_s: float
    pressure_pa: float
    temperature_k: float
    density_kg_m3: float
    dynamic_pressure_pa: float
    cl: float
    cd: float
    lift_n: float
    drag_n: float
    thrust_n: float                # total net thrust (negative in reverse)
    load_factor: float             # (L + T sin alpha) / W, normal to the flight path
    mass_kg: float
    fuel_by_tank_kg: tuple
    fuel_kg: float
    fuel_used_kg: float
    fuel_flow_kg_s: float
    on_ground: bool
    weight_on_wheels: bool
    normal_force_n: float          # gear reaction (0 airborne)
    stalled: bool                  # CL at its cap
    tail_strike: bool              # latched since the last reset
    flap_position: float           # detent coordinate (0 = up; fractional in transit)
    flap_detent: int               # detent the flaps are at (or leaving)
    gear_position: float           # 0 up .. 1 down
    speedbrake_position: float
    brakes: float
    ground_distance_m: float       # distance flown over the ground since reset
    air_distance_m: float
    touchdown: TouchdownRecord | None
    liftoff: LiftoffRecord | None

    @property
    def vertical_speed_m_s(self) -> float:
        return -self.v_down_m_s

    @property
    def energy_j(self) -> float:
        """m g h + m V^2 / 2 with the air-relative speed (the glide-test energy)."""
        return self.mass_kg * (G * self.h_m + 0.5 * self.tas_m_s * self.tas_m_s)
