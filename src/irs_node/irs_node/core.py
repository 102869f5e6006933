"""Inertial reference unit (IRS-L/C/R): modes, alignment, ARINC 429 outputs and
failures, on top of the strapdown navigator of :mod:`irs_node.strapdown`.

The unit knows only what reaches its ports: the IMU increments of its own IRU
(``imu`` channel, body axes x fwd / y right / z down, over the frame that ends at
the step's time), the ADCs' pressure altitude (203) and true airspeed (210)
(``air_data``), and the FMCs' position entry (``set_latitude`` / ``set_longitude``,
``position_entry``). It is never handed the aircraft's true state; the sensor errors
are those the plant puts on its IRU's IMU.

Modes (the 270 word's one-hot bits 11-13)
----------------------------------------
``OFF``    selector OFF or no power: nothing is transmitted (``SILENT``).
``ALIGN``  stationary alignment (levelling + gyrocompassing, ``strapdown.Alignment``)
           over ``alignment_time(lat)`` (5 min at the equator, 10 min at 60 deg, 17 min
           at 78.25 deg). Position: the FMC's entry when one is on the port, otherwise the
           IRU's stored last position (at power-up: the departure runway threshold of
           the flight, standing for the position stored at the previous shutdown; later:
           the last NAV position, written every second). Motion (1-s blocks off the
           Earth rate / gravity or off the running mean) restarts the alignment and
           sets ``excessive_motion`` for 10 s. Above 78.25 deg there is no normal
           alignment: ``align_fault`` at once and the unit never reaches NAV. A
           gyro-sensed latitude more than 1 deg off the entered one is also an
           ``align_fault`` (held until a better entry comes). ``align_status`` counts
           down 7 (commenced) to 1 (about to finish) in bits 26-28. After 30 s the unit
           is levelled and pitch and roll are valid; every other label is NCD.
           With the selector at NAV the unit goes to NAV when the alignment completes;
           at ALIGN it holds (aligned, still averaging) until NAV is selected.
``NAV``    full navigation, baro-inertial vertical channel slaved to the ADC's
           pressure altitude (203).
``ATT``    attitude and heading only (position, velocities, track, wind NCD):
           after an in-flight loss of alignment (attitude and heading kept, levelled by
           an erection loop on the accelerometers compensated with an air-mass velocity
           from TAS and heading), after an in-flight power interruption (attitude
           re-erected: NCD for 30 s; heading unknown, ``set_heading`` bit, until
           :meth:`IrsCore.set_heading`), or when ATT is selected. The heading is a free
           gyro heading in ATT: it drifts.

Fast realign (:meth:`IrsCore.fast_realign`, or the selector NAV -> ALIGN on the
ground): stationary after a flight, 30 s of levelling; the velocity is zeroed, the
heading kept, the position kept (or taken from an FMC entry); then back to NAV.

Labels (see ``LABELS``; SI values, the bus layer scales them)
------------------------------------------------------------
310/311 present position lat/lon; 312 ground speed; 313 true track; 314 true heading;
320 magnetic heading (true minus the World Magnetic Model variation, pygeomag WMM
2025 at ``MAG_EPOCH``, trilinear on a 0.5 deg x 0.5 deg x 6 km grid of cached WMM
values); 321 drift angle (track - heading); 322 flight path angle (inertial);
324/325 pitch, roll; 326/327/330 body pitch/roll/yaw rates (gyro rates less the Earth
and transport rates: rates relative to the local level, zero when parked);
331/332/333 body longitudinal/lateral/normal acceleration (specific force; normal =
-f_z, +1 g in level flight); 361 inertial altitude; 365 inertial vertical speed (up
positive); 366/367 N-S/E-W velocity; 315/316 wind speed and direction (from ADC TAS,
heading and the ground velocity; NCD when TAS is invalid or below 100 kt); 270
discretes.

Label 361 is the *baro-inertial* altitude: the inertial vertical channel slaved by
the third-order loop to the ADC's pressure altitude (203, 1013.25 hPa). It is a
pressure altitude with the inertial channel's smoothness and short-term response,
not a geometric height. Without valid ADC altitude (``adc_fault``) the channel runs
free inertial: 361 goes NCD at once (it has no datum); 365 and 322 stay valid for
``FREE_VERTICAL_COAST_S`` (the free channel's error is still small), then go NCD
(the free channel diverges with an e-folding time of ~9.5 min).

Track (313) and drift angle (321) are NCD below 1 kt of ground speed (not computable).

Failures (``FAILURE_KINDS``; the launcher's kill/freeze are process level)
------------------------------------------------------------------------
``total``          every data label failure warning; the 270 word goes NORMAL with
                   ``iru_fault`` so receivers can read why. Cleared (``for=``), the
                   outputs come back (an intermittent fault: the solution ran on).
``drift``          a gyro bias added from that moment (``bias_dph=``, default 0.1 deg/h
                   ~ 6 nm/h, or ``rate_nm_per_h=``; ``axis=x|y|z|xy``, default xy: half
                   the power on each horizontal gyro). Not detectable by the unit: SSM
                   stays normal; cross-comparison catches it.
``gyro_failure``   attitude invalid: failure warning on everything derived from the
                   attitude (all but the body accelerations), ``attitude_invalid`` and
                   ``iru_fault``. Cleared (``for=``), the unit starts again as after a
                   power interruption (its solution is lost).
``frozen``         the last transmitted values repeat with their SSMs (NORMAL): the
                   dangerous one; only comparison catches it.
``adc_loss``       the air-data input is ignored: free-inertial vertical channel (see
                   above), wind NCD, ``adc_fault``.
``power_loss``     the unit transmits nothing. On recovery it powers up: stationary
                   (no valid TAS >= 100 kt) it aligns again at its stored position (the
                   last NAV position written before the loss); in flight (valid TAS >=
                   100 kt) it cannot align and comes up in ATT (attitude after 30 s of
                   erection, heading to be set): the crew's ATT selection is modelled
                   as immediate.
``alignment_loss`` in flight: NAV -> ATT for the rest of the flight (attitude and
                   heading kept); on the ground in ALIGN: the alignment restarts.

``make_core(unit_name, params)`` builds the unit of a flight: stored position from
the departure runway of ``params.route``; ``params.irs_start`` (if the flight params
carry it) ``"align"`` powers up in ALIGN (needs the aircraft held still, see below),
``"aligned"`` (the default while the plant does not hold the aircraft) starts in NAV
as if aligned at the gate before the flight: position the stored one, level, the
runway's true heading with a gyrocompass-sized heading error drawn per unit.

How a flight starts: on the aircraft the IRSs align at the gate before anything
moves. The recommended demo start is that gate alignment: the plant holds the
aircraft still (parking brake, engines at idle, no taxi) until every running IRS
reports ``nav_mode`` in its 270 word (or the ALIGN limit of 17 min has passed), then
the scripted pilot starts the take-off; ``params.irs_start = "align"``. Until the
plant does that, ``DEMO_START`` ("aligned") keeps the demo's IRSs navigating from the
first frame (an ALIGN start on a rolling aircraft restarts for ever on motion).

Modules: this one holds the unit's state, the 20 ms step and status; ``modes`` (the mode
selector, mode changes, alignment), ``outputs`` (the labels of each mode, the 270 word) and
``failures`` are mixins of ``IrsCore``; ``attitude_reference`` is the ATT mode, ``magvar``
the magnetic variation, ``flight_start`` the stored position and gate-aligned start,
``constants`` the unit's figures and label groups, ``strapdown`` the navigator.
"""
from __future__ import annotations

from avionics_bus.runner import SILENT
from avionics_bus.units import DEG

from .attitude_reference import AttitudeReference
from .constants import (
    AIR_DATA_EVERY_STEPS,
    ALIGN,
    ATT,
    ATTITUDE_DERIVED,
    BARO_HOLD_S,
    DATA_LABELS,
    DEMO_START,
    FREE_VERTICAL_COAST_S,
    IMU_COAST_S,
    LABELS,
    MAG_EPOCH,
    NAV,
    OFF,
    SELECTOR_POSITIONS,
    STORE_POSITION_EVERY_S,
)
from .failures import FAILURE_KINDS, FAILURE_PARAMS, FailuresMixin
from .flight_start import gate_aligned_state, stored_position_of
from .magvar import MagneticVariation
from .modes import ModesMixin
from .outputs import OutputsMixin
from .strapdown import Alignment, Strapdown, StrapdownState

__all__ = ["IrsCore", "make_core", "FAILURE_KINDS", "FAILURE_PARAMS", "MagneticVariation", "AttitudeReference",
           "stored_position_of", "gate_aligned_state", "OFF", "ALIGN", "NAV", "ATT", "SELECTOR_POSITIONS",
           "LABELS", "DATA_LABELS", "ATTITUDE_DERIVED", "FREE_VERTICAL_COAST_S", "DEMO_START", "MAG_EPOCH"]

# --- the unit -------------------------------------------------------------------------------

class IrsCore(FailuresMixin, ModesMixin, OutputsMixin):
    """One inertial reference unit. ``stored_position`` (lat rad, lon rad, height m) is
    the position in the IRU's memory at power-up. ``aligned_state`` starts the unit in
    NAV with that navigation state (tests, demo); otherwise it powers up in ALIGN (or as
    ``selector`` says)."""

    def __init__(self, unit_name: str, stored_position=(0.0, 0.0, 0.0), *,
                 aligned_state: StrapdownState | None = None, selector: str = NAV,
                 baro_tau: float = 100.0, alignment_duration: float | None = None,
                 mag_epoch: float = MAG_EPOCH):
        if selector not in SELECTOR_POSITIONS:
            raise ValueError(f"selector {selector!r} is not one of {', '.join(SELECTOR_POSITIONS)}")
        self.unit_name = unit_name
        self.stored_position = tuple(float(v) for v in stored_position)
        self.selector = selector
        self.baro_tau = float(baro_tau)
        self.alignment_duration = alignment_duration
        self.magvar = MagneticVariation(mag_epoch)
        self.t = 0.0
        self.failures: dict[str, object] = {}
        self.mode = OFF
        self.sd: Strapdown | None = None
        self.att: AttitudeReference | None = None
        self.align: Alignment | None = None
        self.fast_realigning = False
        self.align_position = self.stored_position
        self.position_entered = False
        self.align_fault = False
        self.align_restarts = 0
        self.nav_since: float | None = None
        self._motion_until = -1.0
        self._align_frames = 0
        self._level: tuple[float, float] | None = None
        self._realign_heading = 0.0
        self._powerup_pending = False
        self._unpowered = False
        self._last_imu = None
        self._imu_missing_s = 0.0
        self._imu_fault = False
        self._baro_missing_s = 0.0
        self._free_vertical_s = 0.0
        self._adc_fault = False
        self._drift = (0.0, 0.0, 0.0)
        self._frozen = None
        self._last_out = None
        self._store_at = 0.0
        self._variation = 0.0
        self._var_countdown = 0
        self._air = (None, None)
        self._discrete_key = None
        self._discrete_nav = None
        self.steps = 0
        if aligned_state is not None:
            self._start_nav(aligned_state)
        elif selector != OFF:
            self._powerup_pending = True


    # ================================================================ the 20 ms step
    def step(self, inputs, dt: float):
        self.t = inputs.time_s + dt   # the end of this step: the flight's clock, also after a restart
        self.steps += 1
        if self._unpowered:
            return SILENT
        if "adc_loss" in self.failures:
            hp = tas = None
        elif self.steps % AIR_DATA_EVERY_STEPS == 1 or self._powerup_pending or self.mode != NAV:
            air = inputs["air_data"]
            hp = air.value("pressure_altitude")
            tas = air.value("true_airspeed")
            self._air = (hp, tas)
        else:
            hp, tas = self._air
        if self._powerup_pending:
            self._power_up(tas, hp)
        if self.mode == OFF:
            self._last_out = None
            return SILENT
        imu = self._imu(inputs["imu"].values, dt)
        if hp is None:
            self._baro_missing_s += dt
        else:
            self._baro_missing_s = 0.0
        self._adc_fault = "adc_loss" in self.failures or self._baro_missing_s > BARO_HOLD_S
        mode = self.mode
        if mode == NAV:
            if imu is not None:
                sd = self.sd
                if self._adc_fault:
                    sd.set_baro_altitude(None)
                sd.step(imu[0], imu[1], dt, hp)
                if sd._aided:
                    self._free_vertical_s = 0.0
                else:
                    self._free_vertical_s += dt
                if self.t >= self._store_at:
                    self._store_position()
                    self._store_at = self.t + STORE_POSITION_EVERY_S
        elif mode == ALIGN:
            self._align_step(inputs, imu, hp, dt)
        elif mode == ATT:
            if imu is not None:
                self.att.step(imu[0], imu[1], dt, tas, None if self._adc_fault else hp)
        out = self._outputs(tas)
        self._last_out = out
        if self._frozen is not None:
            return self._frozen
        return out

    def _imu(self, values, dt: float):
        """This frame's (dvel, dtheta), the drift failure's bias added; missing frames
        are bridged with the last increments for ``IMU_COAST_S``."""
        if values is None or (values[0] == 0.0 and values[1] == 0.0 and values[2] == 0.0):
            self._imu_missing_s += dt
            if self._imu_missing_s > IMU_COAST_S:
                self._imu_fault = self._last_imu is not None or self._imu_fault
                return None
            return self._last_imu
        self._imu_missing_s = 0.0
        self._imu_fault = False
        bx, by, bz = self._drift
        dv = (values[0], values[1], values[2])
        dth = (values[3] + bx * dt, values[4] + by * dt, values[5] + bz * dt)
        self._last_imu = (dv, dth)
        return self._last_imu


    # ================================================================ reports
    def status(self) -> dict:
        out = {"mode": self.mode, "selector": self.selector, "failures": ",".join(sorted(self.failures))}
        if self.mode == ALIGN and self.align is not None:
            out["align_remaining_s"] = round(max(0.0, self.align.duration - self.align.elapsed), 1)
            out["align_restarts"] = self.align_restarts
            out["fast_realign"] = self.fast_realigning
        if self.sd is not None and self.mode == NAV:
            s = self.sd.state
            out["lat"], out["lon"] = round(s.lat / DEG, 5), round(s.lon / DEG, 5)
        return out


# --- building the unit of a flight --------------------------------------------------------------


def make_core(unit_name: str, params) -> IrsCore:
    """The IRS ``unit_name`` of the flight in ``params`` (route: the stored position;
    ``irs_start``: "align" or "aligned", default ``DEMO_START``; seed)."""
    position, heading = stored_position_of(params.route)
    start = str(getattr(params, "irs_start", "") or DEMO_START)
    if start not in ("align", "aligned"):
        raise ValueError(f"irs_start {start!r} is not 'align' or 'aligned'")
    if start == "aligned":
        if heading is None:
            raise ValueError(f"route {params.route!r}: an aligned start needs a departure runway")
        state = gate_aligned_state(unit_name, getattr(params, "seed", 0), position, heading)
        return IrsCore(unit_name, position, aligned_state=state)
    return IrsCore(unit_name, position)

