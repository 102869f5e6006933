"""FCC constants: ILS geometry, flare and rotation, capture and hold time constants, MCP buttons.
"""
from __future__ import annotations

from avionics_bus.units import FT, KT

from .laws import DEG, G0

RHO0 = 1.225
GLIDE_PATH_RAD = 3.0 * DEG          # assumed ILS glide path (not on the bus)
LOC_DDM_HALF_WIDTH = 0.155          # ICAO Annex 10: 0.155 DDM at the course half-width ...
LOC_HALF_WIDTH_M = 105.0            # ... of 105 m at the threshold
LOC_ANTENNA_PAST_THRESHOLD_M = 4300.0   # localizer antenna beyond the stop end of a ~4 km runway (assumed)
GS_DDM_PER_RAD = 0.0875 / (0.12 * GLIDE_PATH_RAD)   # 0.0875 DDM at 0.12 of the path angle
GS_ANTENNA_PAST_THRESHOLD_M = 300.0
FLARE_HEIGHT_M = 30 * FT
RETARD_HEIGHT_M = 20 * FT
TOUCHDOWN_SINK_M_S = 0.65
FLARE_LEAD_S = 0.5
ROTATION_RATE = 2.5 * DEG
PITCH_CMD_RATE = 6.0 * DEG           # attitude-command rate limit airborne
DEROTATION_RATE = 1.5 * DEG
LNAV_ENGAGE_HEIGHT_M = 50 * FT
VNAV_ENGAGE_HEIGHT_M = 400 * FT
AT_HOLD_CAS = 80 * KT
DISCONNECT_WARNING_S = 4.0
CAPTURE_ACCEL = 0.07 * G0            # vertical acceleration at the start of an altitude capture
ALT_HOLD_TAU_S = 10.0
PATH_TAU_S = 20.0
GS_TAU_S = 6.0
LOC_K1 = 2 * 0.7 * 0.12              # localizer complementary filter: 2 zeta omega ...
LOC_K2 = 0.12 * 0.12                 # ... and omega^2 (omega 0.12 rad/s, zeta 0.7)
AUTOLAND_HEIGHT_M = 1500 * FT
AP_MIN_ENGAGE_HEIGHT_M = 200 * FT    # CMD is refused below this after take-off (project choice; the crew engages at 250 ft)
SPD_LEVER_RATE = 0.05                # lever travel in SPD, per second (5 % of the idle..TO range)
MCP_BUTTONS = ("cmd_engage", "ap_disconnect", "app_arm", "toga")   # momentary: acted on at the 0 -> 1 change
CREW_DISCONNECT_WARNING_S = 2.0      # the aural warning after the crew's own disconnect
EQUALISE_TAU_S = 5.0                 # pitch-command equalisation, every airborne mode but FLARE (laws.Equaliser)
