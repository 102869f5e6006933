"""The FMC performance function's entries and results: the errors (with their CDU scratchpad
texts), the cost-index conversions, the profile options and reserve policy, the speed
schedule, the predicted points and trajectory, the prediction (``performance.py`` has the method).
"""
from __future__ import annotations

from dataclasses import dataclass, field

from avionics_bus.units import FT, KT, LB, NM

CI_MAX_KG_MIN = 999.0


# ============================================================================ errors
class PredictionError(ValueError):
    """An entry the performance function cannot accept. ``scratchpad``: the CDU message."""

    scratchpad = "INVALID ENTRY"

    def __init__(self, message: str, scratchpad: str | None = None):
        super().__init__(message)
        if scratchpad is not None:
            self.scratchpad = scratchpad


class CruiseAltitudeAboveCeilingError(PredictionError):
    """Cruise level above the type's certified maximum operating altitude."""


class CruiseAltitudeAboveMaxAltitudeError(PredictionError):
    """Cruise level above the maximum altitude (thrust or buffet) at the predicted T/C weight."""


class CruiseAltitudeTooLowError(PredictionError):
    """Cruise level below the approach and acceleration heights (no climb-cruise-descent)."""


class ZfwAboveMzfwError(PredictionError):
    """Zero-fuel mass above the maximum zero-fuel mass."""


class TowAboveMtowError(PredictionError):
    """Take-off mass above the maximum take-off mass."""


class FuelAboveCapacityError(PredictionError):
    """Fuel on board above the usable tank capacity."""


class WeightEntryError(PredictionError):
    """Inconsistent or impossible mass/fuel entries (ZFW below OEW, negative fuel, ...)."""


class CostIndexError(PredictionError):
    """Cost index outside 0..999 kg/min."""


def boeing_ci_to_kg_per_min(ci_boeing: float) -> float:
    """Boeing cost index (100 lb/h) -> kg/min: CI 80 -> 60.48 kg/min."""
    return ci_boeing * 100.0 * LB / 60.0


def kg_per_min_to_boeing_ci(ci_kg_min: float) -> float:
    return ci_kg_min * 60.0 / (100.0 * LB)


# ============================================================================ options and results
@dataclass(frozen=True)
class ProfileOptions:
    """The speed schedule and procedure figures of the prediction (SI). None = ECON/type default."""

    climb_cas_m_s: float | None = None
    climb_mach: float | None = None
    cruise_mach: float | None = None
    descent_cas_m_s: float | None = None
    descent_mach: float | None = None
    speed_limit_cas_m_s: float = 250.0 * KT
    speed_limit_altitude_m: float = 10000.0 * FT
    takeoff_flap: str | None = None          # None: the type's last take-off detent
    landing_flap: str | None = None          # None: the type's normal landing flap
    vr_factor: float = 1.10                  # VR / VS1G(take-off flap)
    v2_factor: float = 1.18                  # V2 / VS1G (FAR 25.107: >= 1.13)
    v2_increment_m_s: float = 10.0 * KT      # initial climb at V2 + 10 kt
    vref_factor: float = 1.23                # VREF / VS1G(landing flap)
    vapp_increment_m_s: float = 5.0 * KT     # VAPP = VREF + 5 kt
    flap_retraction_factor: float = 1.30     # retract to d-1 once CAS >= 1.3 VS1G(d-1)
    flap_extension_margin_m_s: float = 10.0 * KT  # extend d once CAS <= VFE(d) - 10 kt ...
    flap_extension_speed_margin_m_s: float = 5.0 * KT  # ... and the speed < 1.3 VS1G(d - 1) + 5 kt (the crew's)
    rolling_friction: float = 0.015
    thrust_reduction_height_m: float = 1500.0 * FT
    acceleration_height_m: float = 3000.0 * FT
    approach_height_m: float = 3000.0 * FT   # level / glide-path intercept height above the threshold
    glide_path_deg: float = 3.0
    threshold_crossing_height_m: float = 50.0 * FT
    stabilised_distance_m: float = 5.0 * NM  # VAPP from here to the threshold
    approach_decel_m_s_per_m: float = 12.0 * KT / NM
    gear_down_distance_m: float | None = None  # None: 0.5 nm before the glide-path intercept (G/S alive)
    speed_change_accel_m_s2: float = 0.6
    altitude_step_m: float = 1000.0 * FT
    cruise_step_m: float = 50.0 * NM
    approach_step_m: float = 0.5 * NM
    step_climb_m: float | None = None        # e.g. 4000 ft: step climbs towards the optimum altitude
    step_climb_min_remaining_m: float = 300.0 * NM
    descent_vs_limit_m_s: float | None = None  # None: idle path; else the descent rate is capped (V/S mode)
    turn_bank_rad: float | None = None       # None: the type's autopilot bank limit (eq. 3.65)


@dataclass(frozen=True)
class ReservePolicy:
    """Fuel policy (documented in the module docstring): contingency + alternate + final reserve."""

    contingency_fraction: float = 0.05
    alternate_distance_m: float = 200.0 * NM
    alternate_cruise_altitude_m: float = 25000.0 * FT
    final_reserve_time_s: float = 30.0 * 60.0
    holding_height_m: float = 1500.0 * FT

    @property
    def description(self) -> str:
        return (f"{self.contingency_fraction * 100:g} % contingency + alternate "
                f"{self.alternate_distance_m / NM:g} nm at FL{self.alternate_cruise_altitude_m / FT / 100:03.0f} "
                f"+ final reserve {self.final_reserve_time_s / 60:g} min holding at "
                f"{self.holding_height_m / FT:,.0f} ft")


@dataclass(frozen=True)
class SpeedSchedule:
    """The CAS/Mach pairs flown (m/s CAS)."""

    climb_cas_m_s: float
    climb_mach: float
    cruise_mach: float
    descent_cas_m_s: float
    descent_mach: float
    cost_index_kg_min: float | None = None   # None: not ECON (selected speeds)

    def to_dict(self) -> dict:
        return {"climb_cas_m_s": self.climb_cas_m_s, "climb_cas_kt": self.climb_cas_m_s / KT,
                "climb_mach": self.climb_mach, "cruise_mach": self.cruise_mach,
                "descent_cas_m_s": self.descent_cas_m_s, "descent_cas_kt": self.descent_cas_m_s / KT,
                "descent_mach": self.descent_mach, "cost_index_kg_min": self.cost_index_kg_min}


@dataclass(frozen=True)
class MaxAltitude:
    altitude_m: float            # the lowest of the three
    thrust_limited_m: float
    buffet_limited_m: float
    certified_m: float
    limit: str                   # "thrust", "buffet" or "certified"

    def to_dict(self) -> dict:
        return {"altitude_m": self.altitude_m, "thrust_limited_m": self.thrust_limited_m,
                "buffet_limited_m": self.buffet_limited_m, "certified_m": self.certified_m, "limit": self.limit}


@dataclass(frozen=True)
class Reserves:
    contingency_kg: float
    alternate_kg: float
    final_reserve_kg: float
    holding_cas_m_s: float
    policy: str

    @property
    def total_kg(self) -> float:
        return self.contingency_kg + self.alternate_kg + self.final_reserve_kg

    def to_dict(self) -> dict:
        return {"contingency_kg": self.contingency_kg, "alternate_kg": self.alternate_kg,
                "final_reserve_kg": self.final_reserve_kg, "holding_cas_m_s": self.holding_cas_m_s,
                "total_kg": self.total_kg, "policy": self.policy}


@dataclass(frozen=True)
class TrajectorySample:
    """One integration-step boundary of the predicted profile."""

    distance_m: float
    time_s: float
    pressure_altitude_m: float
    tas_m_s: float
    cas_m_s: float
    mach: float
    ground_speed_m_s: float
    gross_mass_kg: float
    fuel_used_kg: float
    phase: str                   # TO, CLB, CRZ, DES, APP


@dataclass(frozen=True)
class PredictedPoint:
    """A flight-plan line: a route point or a pseudo-waypoint (T/C, T/D, ...)."""

    ident: str
    kind: str                    # origin, waypoint, destination, pseudo
    phase: str
    lat_deg: float
    lon_deg: float
    distance_m: float            # from the origin, along the legs
    leg_distance_m: float        # from the previous line
    course_true_deg: float | None  # course of the leg flown into this point (at this point)
    time_s: float                # elapsed since brake release
    pressure_altitude_m: float
    cas_m_s: float
    mach: float
    tas_m_s: float
    ground_speed_m_s: float
    wind_from_deg: float
    wind_speed_m_s: float
    fuel_remaining_kg: float
    gross_mass_kg: float
    altitude_constraint: str | None = None
    speed_constraint: str | None = None
    constraint_met: bool | None = None
    turn_angle_deg: float | None = None
    turn_radius_m: float | None = None   # eq. 3.65 at the predicted GS and the nominal bank

    def to_dict(self) -> dict:
        d = {k: getattr(self, k) for k in self.__dataclass_fields__}
        d["altitude_ft"] = self.pressure_altitude_m / FT
        d["distance_nm"] = self.distance_m / NM
        d["cas_kt"] = self.cas_m_s / KT
        d["ground_speed_kt"] = self.ground_speed_m_s / KT
        return d


@dataclass(frozen=True)
class Prediction:
    aircraft: str
    route: str
    cruise_altitude_m: float
    cost_index_kg_min: float | None
    isa_deviation_k: float
    wind: str
    speeds: SpeedSchedule
    points: tuple
    trajectory: tuple
    trip_fuel_kg: float
    trip_time_s: float
    trip_distance_m: float       # along the legs (route distance)
    air_distance_m: float
    takeoff_mass_kg: float
    zero_fuel_mass_kg: float
    fuel_on_board_kg: float
    landing_mass_kg: float
    reserves: Reserves
    optimum_altitude_m: float
    maximum_altitude: MaxAltitude
    top_of_climb: PredictedPoint
    top_of_descent: PredictedPoint
    messages: tuple = ()
    options: ProfileOptions = field(default_factory=ProfileOptions)
    manufacturer: str = ""

    @property
    def fuel_short_kg(self) -> float:
        """How much fuel is missing for trip + reserves (0 when there is enough)."""
        return max(0.0, self.required_fuel_kg - self.fuel_on_board_kg)

    @property
    def fuel_at_destination_kg(self) -> float:
        return self.fuel_on_board_kg - self.trip_fuel_kg

    @property
    def required_fuel_kg(self) -> float:
        """Trip + reserves (taxi not included)."""
        return self.trip_fuel_kg + self.reserves.total_kg

    @property
    def extra_fuel_kg(self) -> float:
        return self.fuel_on_board_kg - self.required_fuel_kg

    def point(self, ident: str) -> PredictedPoint:
        for p in self.points:
            if p.ident == ident:
                return p
        raise KeyError(ident)

    def to_dict(self) -> dict:
        return {
            "aircraft": self.aircraft, "route": self.route, "cruise_altitude_m": self.cruise_altitude_m,
            "cruise_flight_level": round(self.cruise_altitude_m / FT / 100.0),
            "cost_index_kg_min": self.cost_index_kg_min, "isa_deviation_k": self.isa_deviation_k,
            "wind": self.wind, "speeds": self.speeds.to_dict(),
            "trip_fuel_kg": self.trip_fuel_kg, "trip_time_s": self.trip_time_s,
            "trip_distance_m": self.trip_distance_m, "trip_distance_nm": self.trip_distance_m / NM,
            "air_distance_m": self.air_distance_m,
            "takeoff_mass_kg": self.takeoff_mass_kg, "zero_fuel_mass_kg": self.zero_fuel_mass_kg,
            "fuel_on_board_kg": self.fuel_on_board_kg, "landing_mass_kg": self.landing_mass_kg,
            "fuel_at_destination_kg": self.fuel_at_destination_kg, "required_fuel_kg": self.required_fuel_kg,
            "extra_fuel_kg": self.extra_fuel_kg, "reserves": self.reserves.to_dict(),
            "optimum_altitude_m": self.optimum_altitude_m, "maximum_altitude": self.maximum_altitude.to_dict(),
            "top_of_climb": self.top_of_climb.to_dict(), "top_of_descent": self.top_of_descent.to_dict(),
            "points": [p.to_dict() for p in self.points], "messages": list(self.messages),
        }
