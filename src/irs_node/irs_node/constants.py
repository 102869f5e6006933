"""IRS constants: the mode selector positions, the parameters of the unit, the label groups
and the small math helpers the unit's parts share.
"""
from __future__ import annotations

import math

from avionics_bus.units import KT
from avionics_common import earth

TWO_PI = 2.0 * math.pi
OFF, ALIGN, NAV, ATT = "OFF", "ALIGN", "NAV", "ATT"
SELECTOR_POSITIONS = (OFF, ALIGN, NAV, ATT)


# --- parameters of the unit -------------------------------------------------------------
LEVEL_TIME_S = 30.0               # levelling stage: pitch/roll valid after this in ALIGN


FAST_REALIGN_S = 30.0
MOTION_FLAG_HOLD_S = 10.0         # excessive_motion stays set this long after a detection
WIND_MIN_TAS = 100.0 * KT         # wind NCD below this TAS
AIRBORNE_TAS = 100.0 * KT         # power-up in flight (ATT) vs on the ground (ALIGN)
TRACK_MIN_GS = 1.0 * KT           # track / drift NCD below this ground speed
REALIGN_MAX_GS = 20.0 * KT        # fast realign refused above this IRS ground speed
BARO_HOLD_S = 0.2                 # a missing ADC altitude is bridged this long (held)
FREE_VERTICAL_COAST_S = 120.0     # free-inertial 365/322 stay valid this long
IMU_COAST_S = 0.2                 # missing IMU frames bridged with the last increments
STORE_POSITION_EVERY_S = 1.0      # "NVM" write of the present position in NAV
ERECT_TAU_S = 30.0                # ATT erection loop time constant
ERECT_FAST_TAU_S = 5.0            # ... during the 30 s re-erection
ERECT_TIME_S = 30.0
MAG_EPOCH = 2025.5                # decimal year of the WMM evaluation (the flight's date)
MAGVAR_EVERY_STEPS = 10           # variation re-evaluated every 0.2 s (50 m at 250 m/s)
AIR_DATA_EVERY_STEPS = 2          # ADC words read every 40 ms (the ADC's period)
DEFAULT_DRIFT_DPH = 0.1
DEMO_START = "aligned"            # make_core's default start while FlightParams has no irs_start
POSITION = ("present_position_latitude", "present_position_longitude")
VELOCITY = ("ground_speed", "track_angle_true", "drift_angle", "north_south_velocity",
            "east_west_velocity")
WIND = ("wind_speed", "wind_direction_true")
HEADING = ("true_heading", "magnetic_heading")
ATTITUDE = ("pitch_angle", "roll_angle")
RATES = ("body_pitch_rate", "body_roll_rate", "body_yaw_rate")
ACCELS = ("body_longitudinal_acceleration", "body_lateral_acceleration", "body_normal_acceleration")
VERTICAL = ("inertial_altitude", "inertial_vertical_velocity", "flight_path_angle")
DATA_LABELS = POSITION + VELOCITY + WIND + HEADING + ATTITUDE + RATES + ACCELS + VERTICAL
LABELS = DATA_LABELS + ("irs_discrete",)
ATTITUDE_DERIVED = tuple(n for n in DATA_LABELS if n not in ACCELS)
_sin, _cos, _sqrt, _atan2, _hypot, _asin = math.sin, math.cos, math.sqrt, math.atan2, math.hypot, math.asin
_qmul, _qrot, _qconj = earth.qmul, earth.qrot, earth.qconj
_rotq = earth.quat_from_rotvec
_euler = earth.euler_from_quat


def _wrap_pi(a: float) -> float:
    return (a + math.pi) % TWO_PI - math.pi


def _level_from_force(fx: float, fy: float, fz: float) -> tuple[float, float]:
    """(roll, pitch) of a body whose specific force is (fx, fy, fz) at rest."""
    return _atan2(-fy, -fz), _atan2(fx, _hypot(fy, fz))
