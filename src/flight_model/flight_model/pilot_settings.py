"""The crew's technique (``PilotSettings``) on top of the type's procedures from its data file.
"""
from __future__ import annotations

from dataclasses import dataclass

from flight_model.dynamics import (
    DEG,
    FT,
)


@dataclass(frozen=True)
class PilotSettings:
    """The crew's technique on top of the type's procedures (``settings_for``)."""

    takeoff_flap: str
    landing_flap: str
    climb_cas_m_s: float
    climb_mach: float | None          # None: the cruise Mach
    descent_cas_m_s: float
    approach_flaps: tuple             # detents selected on the way to landing flap (in order)
    vr_factor: float = 1.10           # VR / VS1G (take-off flaps)
    v2_factor: float = 1.18           # V2 / VS1G
    vref_factor: float = 1.23         # VREF / VS1G (landing flaps)
    min_manoeuvre_factor: float = 1.30  # flap retraction / minimum speed per detent
    rotation_rate_rad_s: float = 2.5 * DEG
    climb_pitch_max_rad: float = 17.5 * DEG
    acceleration_height_m: float = 3000.0 * FT
    thrust_reduction_height_m: float = 1500.0 * FT
    max_bank_rad: float = 25.0 * DEG
    aim_point_m: float = 250.0        # glide-path aiming point past the threshold
    glide_path_rad: float = 3.0 * DEG
    flare_height_m: float = 30.0 * FT
    flare_lead_s: float = 0.5
    flare_gain: float = 2.0
    touchdown_sink_m_s: float = 0.6
    retard_height_m: float = 20.0 * FT
    approach_height_m: float = 3000.0 * FT
    autobrake_decel_m_s2: float = 2.0


def settings_for(perf) -> PilotSettings:
    """The crew's settings: the type's procedures (its data file) with the crew's technique."""
    p = perf.procedures
    return PilotSettings(takeoff_flap=p.takeoff_flap, landing_flap=p.landing_flap, climb_cas_m_s=p.climb_cas,
                         climb_mach=None, descent_cas_m_s=p.descent_cas, approach_flaps=tuple(p.approach_flaps),
                         vr_factor=p.vr_factor, v2_factor=p.v2_factor, vref_factor=p.vref_factor,
                         min_manoeuvre_factor=p.min_manoeuvre_factor, climb_pitch_max_rad=p.climb_pitch_max)
