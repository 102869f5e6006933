"""The crew: part of the world outside the avionics, hosted by the plant (as the sensor
boxes are). It does only crew things, from what it sees.

What it sees is the cockpit (``cockpit.py``: bus words on the plant's input ports: the
ADC's CAS, the IRS ground speed, vertical speed and position, the radio altitude, the
FMC's status word, target speed and V-speeds, the EECs' N1, the SFCC and LGCIU words,
the FCCs' FMA and status words) and its own levers. What it works is its levers (flap,
gear, speedbrake, reverse), the brakes (parking brake and pedals), the autobrake
selector of the brake control unit (``brakes.py``), the ILS tuning and the mode control
panel (``mcp.py``: CMD, the autopilot disconnect, APP, A/T ARM, TO/GA).

Procedures (the numbers are the demo's technique; the speeds the crew's QRH gives for
the gross weight the FMC shows: VS1G of the type's data, minimum manoeuvre speed 1.3
VS1G, VFE per detent, VLO):

* line-up: parking brake set, autobrake RTO, A/T ARM on, the FMC's take-off flap; once
  the IRSs navigate, the FMC shows the take-off speeds, the flaps are set and an FCC is
  valid: TO/GA; parking brake off when the mean N1 reaches 90 % of the FMC's N1 target;
* after lift-off: gear up at a positive rate of climb (over 1 m/s) above 35 ft RA, with
  the autobrake OFF; CMD at 250 ft RA (again every 10 s while two channels are valid
  and the autopilot is not engaged);
* flap retraction above 1000 ft RA in the take-off, climb and cruise phases: to detent
  d-1 once the CAS reaches the minimum manoeuvre speed of d-1, one detent at a time with
  the flaps settled;
* descent: the landing autobrake setting (the one nearest ``LANDING_DECEL_M_S2``); the
  arrival's ILS once the IRS position is nearer the arrival than the departure;
* approach: the next detent when the FMC's target speed is below the minimum manoeuvre
  speed of the present flaps + 5 kt and the CAS is 10 kt below the next detent's VFE;
  the landing flap once the FMA shows G/S; gear down when the glideslope is alive
  (within 2 dots) on the localizer, below 2000 ft RA in the approach phase, or in
  G/S / FLARE (CAS under VLO - 10 kt); APP in the approach phase with the localizer and
  the runway heading on the bus;
* touchdown (the LGCIU's weight on wheels): speedbrake lever up (ground spoilers), the
  thrust levers in hand: reverse (-1) above 70 kt CAS, reverse idle (-0.1) to 30 kt,
  forward idle below; the autopilot disconnected at taxi speed (20 kt ground speed);
  parking brake set and autobrake OFF at the stop (under ``STOPPED_GROUND_SPEED``).

Engine drills, from the EICAS page (the message lines on the plant's ``eicas`` port):
FIRE ENG n for ``ENGINE_DRILL_S`` (the memory items: thrust lever, fuel control switch
CUTOFF, fire switch pulled and rotated), ENG n OIL PRESS or ENG n EGT for
``ENGINE_DRILL_S`` (the checklist: fuel control switch CUTOFF): the crew cuts the engine
off (``fuel_cutoff``; the plant shuts it down) and flies on with the others.

The crew scans the displays every 100 ms (``core.CREW_SCAN_FRAMES``). Flying by hand it
works no procedure of its own: the hand-flying pilot has the levers (the ILS tuning goes
on, and the pedals are the pilot's when the autobrake is not armed).

Take-over: when no FCC channel is valid (the voter has nothing) once the FCCs had been
valid, or airborne, or after ``TAKEOVER_WAIT_S`` at the line-up without an FCC coming
up, the crew flies by hand for the rest of the flight: the scripted pilot (an idealised
pilot flying on the true state, ``pilot.py``) from where the aircraft is, on the
remaining legs of the flight plan to the destination (:meth:`ScriptedPilot.take_over`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from avionics_bus.units import FT, KT

from .brakes import OFF, RTO, BrakeControlUnit
from .cockpit import Cockpit
from .mcp import Mcp

TAKEOVER_WAIT_S = 10.0
BRAKE_RELEASE_N1 = 0.9
GEAR_UP_HEIGHT_M = 35 * FT
GEAR_UP_VS_M_S = 1.0
AP_ENGAGE_HEIGHT_M = 250 * FT
CMD_RETRY_S = 10.0
FLAP_RETRACT_HEIGHT_M = 1000 * FT
GEAR_DOWN_HEIGHT_M = 2000 * FT
GS_ALIVE_DDM = 0.175                 # 2 dots (0.0875 DDM a dot, ICAO Annex 10)
REVERSE_FULL_CAS = 70 * KT
REVERSE_IDLE_CAS = 30 * KT
REVERSE_IDLE_LEVER = -0.1
AP_OFF_GROUND_SPEED = 20 * KT         # taxi speed: the roll-out guidance is done
STOPPED_GROUND_SPEED = 3 * KT        # the IRS reads a knot or two at rest (its velocity error)
ENGINE_DRILL_S = {"FIRE_ENG_{n}": 10.0, "ENG_{n}_OIL_PRESS": 20.0, "ENG_{n}_EGT": 20.0}   # shown this long
LANDING_DECEL_M_S2 = 1.8             # the crew's choice for a 4 km runway (b744: "3", a343: "LO")
# FMA fields (fcc_node/modes.py; part of the bus contract: the 306 word's description)
LAT_TOGA, LAT_LOC, LAT_ROLLOUT = 1, 5, 6
VER_GS, VER_FLARE = 7, 8


@dataclass
class Levers:
    """The crew's levers and brakes this frame."""

    flap_lever: int
    gear_down: bool
    speedbrake: float                 # 0..1 (1 = up: ground spoilers on the runway)
    thrust_in_hand: float | None      # None: the A/T's levers; else the lever the crew holds (< 0 reverse)
    pedals: float                     # 0..1


class Crew:
    def __init__(self, perf, pilot, mcp: Mcp, bcu: BrakeControlUnit, messages: dict | None = None):
        proc = perf.procedures
        self.messages = messages or {}    # EICAS message number -> (id, text, level)
        self.perf = perf
        self.pilot = pilot
        self.mcp = mcp
        self.bcu = bcu
        self.n_detents = len(perf.detents)
        self.takeoff_flap = perf.detent(proc.takeoff_flap).index
        self.landing_flap = perf.detent(proc.landing_flap).index
        self.approach_flaps = tuple(perf.detent(x).index for x in proc.approach_flaps)
        self.vfe = [math.inf if d.vfe_cas is None else d.vfe_cas for d in perf.detents]
        settings = bcu.settings.landing
        self.landing_autobrake = min(settings, key=lambda s: abs(s.decel_m_s2 - LANDING_DECEL_M_S2)).name
        # levers (as the plant starts: lined up, take-off flap, gear down)
        self.flap_lever = self.takeoff_flap
        self.gear_down = True
        self.speedbrake = 0.0
        self.thrust_in_hand: float | None = None
        self.pedals = 0.0
        self.ils = "departure"
        bcu.parking_brake = True
        bcu.select(RTO)
        mcp.at_arm = True
        # what the crew has done
        self.takeoff_flap_set = False
        self.toga = False
        self.brakes_released = False
        self.airborne = False
        self.landed = False
        self.cmd_at: float | None = None
        self.app = False
        self.ap_off = False
        self.stopped = False
        self.fcc_seen = False
        self.flying = False               # flying by hand (the take-over)
        self.takeover_at: float | None = None
        self.log: list[tuple[float, str]] = []
        self.fuel_cutoff: set[int] = set()     # engines whose fuel control switch the crew set to CUTOFF
        self._drill_seen: dict[str, float] = {}   # drill message id -> first seen

    # ------------------------------------------------------------------ QRH
    def vs1g(self, detent: int, mass: float) -> float:
        return self.perf.stall_speed_cas(mass, self.perf.configuration(int(detent)))

    def v_mm(self, detent: int, mass: float) -> float:
        return 1.3 * self.vs1g(detent, mass)

    def _note(self, t: float, what: str) -> None:
        self.log.append((round(t, 2), what))

    # ------------------------------------------------------------------ the frame
    def step(self, c: Cockpit, voted: bool) -> None:
        """One frame of crew procedures from the cockpit ``c``; ``voted``: the voter has a
        valid FCC channel (else, see the take-over rule)."""
        t = c.t_s
        wow = c.weight_on_wheels
        if wow is False and not self.airborne:
            self.airborne = True
            self._note(t, "airborne")
        if wow and self.airborne and not self.landed:
            self.landed = True
            self._note(t, "touchdown")
        self.fcc_seen = self.fcc_seen or voted
        if not voted and not self.flying and (self.fcc_seen or self.airborne or self.brakes_released
                                               or t >= TAKEOVER_WAIT_S):
            self.flying = True
            self.takeover_at = t
            self._note(t, "take-over: flying by hand")
        self._tune_ils(c)
        self._engine_drills(c)
        if self.flying:
            return                           # the hand-flying pilot has the levers (Plant.advance)
        if not self.airborne:
            self._line_up(c)
        elif not self.landed:
            self._in_flight(c)
        else:
            self._roll_out(c)

    def levers(self) -> Levers:
        return Levers(self.flap_lever, self.gear_down, self.speedbrake, self.thrust_in_hand, self.pedals)

    def follow_hand_flying(self, flap_lever: int, gear_down: bool, speedbrake: float, brakes: float) -> None:
        """The hand-flying pilot moved the levers: they are the crew's levers."""
        self.flap_lever, self.gear_down, self.speedbrake = int(flap_lever), bool(gear_down), float(speedbrake)
        self.pedals = 0.0 if (self.bcu.armed or self.bcu.applying) else float(brakes)

    # ------------------------------------------------------------------ procedures
    def _engine_drills(self, c: Cockpit) -> None:
        if c.eicas_lines is None:
            return
        shown = {self.messages[n][0] for n, _ in c.eicas_lines if n in self.messages}
        for msg_id in [m for m in self._drill_seen if m not in shown]:
            del self._drill_seen[msg_id]
        for n in range(1, self.perf.engine.count + 1):
            if n in self.fuel_cutoff:
                continue
            for pattern, hold_s in ENGINE_DRILL_S.items():
                msg_id = pattern.format(n=n)
                if msg_id not in shown:
                    continue
                since = self._drill_seen.setdefault(msg_id, c.t_s)
                if c.t_s - since >= hold_s:
                    self.fuel_cutoff.add(n)
                    self._note(c.t_s, f"{self.messages_text(msg_id)}: fuel control switch {n} CUTOFF"
                               + (", fire switch pulled" if msg_id.startswith("FIRE") else ""))
                    break

    def messages_text(self, msg_id: str) -> str:
        return next((text for i, text, _ in self.messages.values() if i == msg_id), msg_id)

    def _tune_ils(self, c: Cockpit) -> None:
        if self.ils == "departure" and c.lat is not None and self.pilot is not None:
            arr, dep = self.pilot.arrival, self.pilot.departure
            cos = math.cos(c.lat)
            to_arr = math.hypot(c.lat - arr.threshold_lat_rad, (c.lon - arr.threshold_lon_rad) * cos)
            to_dep = math.hypot(c.lat - dep.threshold_lat_rad, (c.lon - dep.threshold_lon_rad) * cos)
            if to_arr < to_dep:
                self.ils = "arrival"
                self._note(c.t_s, "arrival ILS tuned")

    def _line_up(self, c: Cockpit) -> None:
        t = c.t_s
        fmc = c.fmc or {}
        if not self.takeoff_flap_set and "takeoff_flap" in fmc:
            detent = int(fmc["takeoff_flap"])
            if 0 < detent < self.n_detents:
                self.flap_lever = detent
            self.takeoff_flap_set = True
        if not self.toga:
            flaps_set = c.flap_position == self.flap_lever and not c.flaps_in_transit
            if (c.irs_nav and c.ground_speed is not None and (c.vr is not None or c.v2 is not None)
                    and self.takeoff_flap_set and flaps_set and c.fcc_valid >= 1):
                self.mcp.press("toga", t)
                self.toga = True
                self._note(t, "TO/GA")
        elif not self.brakes_released:
            n1 = [x for x in c.n1 if x is not None]
            if n1 and c.n1_limit is not None and sum(n1) / len(n1) >= BRAKE_RELEASE_N1 * c.n1_limit:
                self.bcu.parking_brake = False
                self.brakes_released = True
                self._note(t, "brake release")

    def _in_flight(self, c: Cockpit) -> None:
        t = c.t_s
        ra = c.radio_height
        fma = c.fma or {}
        phase = c.fmc_phase
        mass = c.gross_weight if c.gross_weight is not None else self.perf.masses.mtow
        # gear up, autobrake off
        if self.gear_down and phase in (None, 0, 1, 2) and ra is not None and ra > GEAR_UP_HEIGHT_M \
                and (c.vertical_speed or 0.0) > GEAR_UP_VS_M_S:
            self.gear_down = False
            self._note(t, "gear up")
            if self.bcu.selector != OFF:
                self.bcu.select(OFF)
        # autopilot
        if not c.ap_engaged and c.fcc_valid >= 2 and (ra is None or ra > AP_ENGAGE_HEIGHT_M) \
                and (self.cmd_at is None or t - self.cmd_at >= CMD_RETRY_S):
            self.mcp.press("cmd_engage", t)
            self.cmd_at = t
            self._note(t, "CMD")
        settled = c.flap_position == self.flap_lever and not c.flaps_in_transit
        approach_modes = fma.get("lateral_mode") == LAT_LOC or fma.get("vertical_mode") in (VER_GS, VER_FLARE)
        # flap retraction
        if phase in (1, 2, 3) and not approach_modes and self.flap_lever > 0 and settled \
                and (ra is None or ra > FLAP_RETRACT_HEIGHT_M) and c.cas is not None \
                and c.cas >= self.v_mm(self.flap_lever - 1, mass):
            self.flap_lever -= 1
            self._note(t, f"flaps {self.flap_lever}")
        if phase is None or phase < 4:
            return
        # descent and approach
        if self.bcu.selector != self.landing_autobrake and not self.bcu.disarmed:
            self.bcu.select(self.landing_autobrake)
            self._note(t, f"autobrake {self.landing_autobrake}")
        if self.flap_lever < self.landing_flap and settled and c.cas is not None and c.target_cas is not None:
            nxt = next((f for f in self.approach_flaps if f > self.flap_lever), self.landing_flap)
            if nxt < self.landing_flap or fma.get("vertical_mode") in (VER_GS, VER_FLARE):
                want = nxt >= self.landing_flap or c.target_cas < self.v_mm(self.flap_lever, mass) + 5 * KT
                if want and c.cas <= self.vfe[min(nxt, self.n_detents - 1)] - 10 * KT:
                    self.flap_lever = nxt
                    self._note(t, f"flaps {self.flap_lever}")
        if not self.gear_down:
            gs_alive = c.glideslope is not None and abs(c.glideslope) < GS_ALIVE_DDM \
                and fma.get("lateral_mode") == LAT_LOC
            low = ra is not None and ra < GEAR_DOWN_HEIGHT_M and phase == 5
            if (gs_alive or low or fma.get("vertical_mode") in (VER_GS, VER_FLARE)) and \
                    (c.cas is None or c.cas < self.perf.limits.vlo_extend_cas - 10 * KT):
                self.gear_down = True
                self._note(t, "gear down")
        if not self.app and phase == 5 and self.ils == "arrival" and c.localizer is not None \
                and c.runway_heading is not None and fma.get("lateral_mode") != LAT_LOC:
            self.mcp.press("app_arm", t)
            self.app = True
            self._note(t, "APP")

    def _roll_out(self, c: Cockpit) -> None:
        t = c.t_s
        self.speedbrake = 1.0
        gs = c.ground_speed
        if self.stopped:
            self.thrust_in_hand = 0.0
            return
        cas = c.cas if c.cas is not None else 0.0
        self.thrust_in_hand = (-1.0 if cas > REVERSE_FULL_CAS else
                               REVERSE_IDLE_LEVER if cas > REVERSE_IDLE_CAS else 0.0)
        if gs is not None and gs < AP_OFF_GROUND_SPEED and c.ap_engaged and not self.ap_off:
            self.mcp.press("ap_disconnect", t)
            self.ap_off = True
            self._note(t, "AP disconnect")
        if gs is not None and gs < STOPPED_GROUND_SPEED:
            self.stopped = True
            self.thrust_in_hand = 0.0
            self.bcu.parking_brake = True
            self.bcu.select(OFF)
            self._note(t, "stopped: parking brake set, autobrake off")
