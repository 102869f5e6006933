"""Flight control computer (FCC-L / FCC-C / FCC-R): autopilot and flight director modes,
autothrottle, control laws and the cross-channel monitor.

One core, three instances (thesis 2.5.2.5: "3 sets FCC, only 1 needed"). Each channel
reads its own-side sources first (``wiring.yaml``: IRS-L / ADC-1 / FMC-L for the left,
IRS-C / ADC-3 / FMC-L for the centre, IRS-R / ADC-2 / FMC-R for the right; RA and ILS
receivers alike); the receivers fall back to the next valid source on their own, and
the channel reports a fallback in ``fcc_status.source_fallback``.

Outputs (equipment ``fcc``): 140/141 roll and pitch attitude commands (the flight
director, which the autopilot sends to the plant's actuator voter), 300-303 thrust
levers (0 idle .. 1 take-off rating), 306 the FMA (``modes.py`` has the numbers), 271 the
monitor status. The crew's levers (flaps, gear, speedbrake, reverse) and the brakes are
not the FCC's: the crew in the plant works them; the FCC reads the flap and gear
positions from the SFCC and the LGCIU, and the crew's switches from the MCP (``mcp``
port, the 300 word: CMD, disconnect, APP, A/T ARM, TO/GA).

Per step (40 ms):
1. read the ports (SI), apply a ``wrong_input`` failure, derive the flight-path angle and
   rate, the acceleration, the height above the runway (radio altitude zeroed on the
   ground), the mass (from the FMC's V2 and VREF and the aircraft data's CLmax), the
   stall, minimum-manoeuvre and limit speeds of the configuration, the ILS deviations in
   metres (complementary filters with the inertial rates);
2. mode logic (``_modes``): take-off (TO/GA), LNAV at 50 ft, VNAV at 400 ft, altitude
   capture with a V/S-dependent band, VNAV speed / path / level, FLCH, V/S, ALT HOLD,
   HDG SEL / HOLD (MCP selections via :meth:`FccCore.select`, and the reversions when the
   FMC's data go invalid), LOC capture on deviation and rate, G/S capture from below,
   FLARE, ROLL-OUT; autothrottle THR REF / SPD / IDLE / HOLD / RETARD (OFF unless the MCP's
   A/T ARM is on, and once a reverser deploys on the roll-out); the MCP: TO/GA on the
   runway starts the take-off (THR REF), CMD engages the autopilot (airborne, two good
   channels), the disconnect switch disengages it (the aural warning for 2 s), APP arms
   LOC and G/S; the autopilot also disconnects itself, with the warning, when the monitor
   finds fewer than two good channels;
3. the control laws (``laws.py``) with their limits: bank 25 deg (10 deg below 400 ft
   after take-off, 5 deg below 100 ft on the final), pitch -10..+20 deg (25 at rotation;
   the rotation itself aims at the tail-strike attitude less 2.5 deg), normal load
   factor 0.7..1.4 g (0.1 g for the normal manoeuvres), speed protection against VMO/MMO
   / VFE / VLE and the floor 1.23 VS1G of the configuration ("1.3 VS" with the FAR 25
   minimum stall speed VS = 0.94 VS1G; V2 in TO/GA; inhibited below 100 ft);
4. command-lane failures on the outputs; the monitor lane (``monitor.py``) compares what
   the channel transmits with what the other two transmit and sets 271.

Standby: a channel asserts ``channel_valid`` (and starts its monitor) once it has the FMC's
guidance (the 300 word) or an MCP selection. Without either (no FMC on the bus, e.g. the
plant-only test graphs) the FCCs stay in standby and the plant's crew flies by hand.

Failures (``FAILURE_KINDS``) act on the channel's command lane or on its inputs; the
monitor lane (and so the 271 word) keeps working, so a failed channel that finds itself
outvoted drops ``channel_valid``. Loss of output is process level (kill / freeze by the
launcher) and babbling is bus level (bad parity): the other channels see those words
stale or invalid and isolate the channel as lost.

``make_core(unit_name, params)`` builds a channel of a flight; ``bench.bench_fcc()`` gives the
core's steps per second.

Modules: this one holds the channel's state, the step, its outputs and status; the step's
parts are mixins of ``FccCore``: ``sensing`` (1), ``mode_logic`` (2), ``commands`` (3),
``lanes`` and ``monitor_lane`` (4); ``constants`` their figures; ``laws``, ``modes`` and
``monitor`` the control laws, the mode numbers and the cross-channel monitor.
"""
from __future__ import annotations

import math
import random
import zlib

from .commands import CommandsMixin
from .constants import EQUALISE_TAU_S, MCP_BUTTONS
from .lanes import FAILURE_KINDS, CommandLaneMixin
from .laws import DEG, Derivative, Equaliser, LeverIntegrator, LowPass, PitchLaw, RollLaw, clamp
from .mode_logic import ModeLogicMixin
from .modes import Autoland, Autothrottle, Lateral, Vertical, fma_fields
from .monitor import CHANNELS, CrossChannelMonitor
from .monitor_lane import MonitorLaneMixin
from .sensing import Sensed, SensingMixin

__all__ = ["FccCore", "FAILURE_KINDS", "make_core", "Lateral", "Vertical", "Autothrottle", "Autoland",
           "OWN_SOURCES"]


# Own-side sources (the first in each port's wiring list); make_core reads them from the wiring.
# Guidance is the exception: as on the 747-400, the FMC master source selector (at L) makes
# the master FMC guide all three FCCs (and the autothrottle), the other FMC is the fallback.
# Each FCC on its own side's FMC would split the channels at every turn and level-off: the
# two FMCs sequence a waypoint a second apart (their positions differ by their radio
# updating), and the roll commands then differ by the roll-in for that second.
OWN_SOURCES = {
    "fcc_l": {"inertial": "irs_l", "air_data": "adc_1", "guidance": "fmc_l", "radio_altitude": "ra_1", "ils": "ils_1"},
    "fcc_c": {"inertial": "irs_c", "air_data": "adc_3", "guidance": "fmc_l", "radio_altitude": "ra_3", "ils": "ils_3"},
    "fcc_r": {"inertial": "irs_r", "air_data": "adc_2", "guidance": "fmc_l", "radio_altitude": "ra_2", "ils": "ils_2"},
}


class FccCore(CommandLaneMixin, SensingMixin, ModeLogicMixin, CommandsMixin, MonitorLaneMixin):
    """One FCC channel (see the module docstring)."""

    def __init__(self, unit_name: str, perf=None, own_sources: dict | None = None, seed: int = 0):
        if unit_name not in CHANNELS:
            raise ValueError(f"{unit_name!r} is not an FCC ({', '.join(CHANNELS)})")
        if perf is None:
            from avionics_common.aircraft import load_aircraft

            perf = load_aircraft("b744")
        self.unit_name = unit_name
        self.perf = perf
        self.own = dict(own_sources or OWN_SOURCES[unit_name])
        self.procedures = proc = perf.procedures  # rotation attitude, pitch limit, flap sequence
        self.n_detents = len(perf.detents)
        self.landing_flap = perf.detent(proc.landing_flap).index
        self.approach_flaps = tuple(perf.detent(x).index for x in proc.approach_flaps)
        self.detent_angles = [d.flap_deg * DEG for d in perf.detents]
        self.vfe_by_detent = [math.inf if d.vfe_cas is None else d.vfe_cas for d in perf.detents]
        self.n_engines = int(perf.engine.count)
        self.takeoff_flap_default = perf.detent(proc.takeoff_flap).index
        self.flap_lever = self.takeoff_flap_default   # the SFCC's lever position (the crew's flap lever)
        self.gear_lever_down = True                   # the LGCIU's lever position
        self.monitor = CrossChannelMonitor(unit_name)
        self.others = [c for c in CHANNELS if c != unit_name]
        self.rng = random.Random(zlib.crc32(unit_name.encode()) ^ (int(seed) * 0x9E3779B1))
        self.failures: dict[str, object] = {}
        # modes
        self.lat = Lateral.TOGA
        self.ver = Vertical.TOGA
        self.at = Autothrottle.THR_REF
        self.lnav_armed = True
        self.vnav_armed = True
        self.loc_armed = False
        self.gs_armed = False
        self.vnav = False
        self.vnav_state = ""
        self.ap_engaged = False
        self.warning_until = -1.0
        self.at_armed = False             # the MCP's A/T ARM switch (the last position heard)
        self.toga_pressed = False         # TO/GA on the runway: the take-off thrust
        self._mcp_last = {b: 0 for b in MCP_BUTTONS}
        self._mcp_edges: set[str] = set()
        self.mcp = {"heading": None, "altitude": None, "speed": None, "vs": None}
        self._pending_select: dict | None = None
        # take-off / landing state
        self.airborne_seen = False
        self.rotating = False
        self.touchdown_t: float | None = None
        self.stopped = False
        self.takeoff_track: float | None = None
        self.hold_heading: float | None = None
        self.h_hold: float | None = None
        self.cap_tau = 10.0
        self.cap_target: float | None = None
        self.flare_tau: float | None = None
        self.field_elevation: float | None = None
        # laws and filters
        self.pitch = PitchLaw()
        self.roll = RollLaw()
        self.lever = LeverIntegrator(0.0)
        self.eq_pitch = Equaliser(EQUALISE_TAU_S, 1.0 * DEG)
        self.theta_cmd = 0.0
        self.tas_rate = Derivative(0.3, 0.8)
        self.gs_rate = Derivative(0.3, 0.5)
        self.ra_zero = LowPass(2.0)
        self.loc_y: float | None = None
        self.gs_dev: float | None = None
        self.d_thr: float | None = None
        self._vs_cache: dict = {}
        self.mass_to: float | None = None
        self.mass_ldg: float | None = None
        self.t = 0.0
        self.steps = 0
        self.inputs_ok = False
        self.last_tx: dict | None = None
        self.frozen_tx: dict | None = None
        self.tx: dict | None = None              # what the channel transmits (after command-lane failures)
        self.events: list[tuple[float, str]] = []
        self._last: dict = {}
        self._xch: dict = {}
        self.on_ground = True
        self.engaged = False          # standby until the FMC's guidance (or an MCP selection) arrives
        self.s = Sensed()


    def _event(self, text: str) -> None:
        self.events.append((round(self.t, 2), text))


    # ================================================================== the step
    def step(self, inputs, dt: float):
        self.t = inputs.time_s
        self.steps += 1
        s = self._read(inputs)
        self._mcp(s)
        if s.fmc is not None or self._pending_select is not None:
            self.engaged = True       # out of standby: guidance (FMC or MCP) to fly
        self.inputs_ok = s.theta is not None and s.phi is not None and not s.att_invalid and self.engaged
        if self.inputs_ok:
            self._derive(s, dt)
            self._modes(s, dt)
            cmd = self._laws(s, dt)
        else:
            cmd = dict(self.last_tx) if self.last_tx else {"pitch": 0.0, "roll": 0.0,
                                                            "levers": (0.0,) * self.n_engines}
        self.last_tx = dict(cmd)
        tx = self._command_lane_failures(cmd)
        self.tx = tx
        self._monitor(inputs, s, tx, dt)
        return self._outputs(s, tx)


    def _outputs(self, s: Sensed, tx: dict) -> dict:
        valid = self.channel_ok()
        out = {
            "roll_attitude_command": tx["roll"] if self.inputs_ok else None,
            "pitch_attitude_command": tx["pitch"] if self.inputs_ok else None,
            "fma": fma_fields(self.lat if valid else Lateral.NONE, self.ver if valid else Vertical.NONE,
                              self.at if valid else Autothrottle.OFF, self.ap_engaged and valid,
                              self._autoland_status(), self.t < self.warning_until),
            "fcc_status": {"channel_valid": int(valid), **self.monitor.flags(), "source_fallback": int(bool(s.fallback))},
        }
        for i, x in enumerate(tx["levers"]):
            out[f"thrust_lever_{i + 1}"] = clamp(x, -1.0, 1.0)
        return out

    # ------------------------------------------------------------------ status
    def status(self) -> dict:
        return {"unit": self.unit_name, "lateral": self.lat.name, "vertical": self.ver.name,
                "autothrottle": self.at.name, "autopilot": self.ap_engaged, "channel_valid": self.channel_ok(),
                "vnav_state": self.vnav_state, "flap": self.flap_lever, "gear_down": self.gear_lever_down,
                "at_armed": self.at_armed,
                "monitor": self.monitor.report(), "failures": sorted(self.failures)}


# ====================================================================== factory, bench
def make_core(unit_name: str, params) -> FccCore:
    """The FCC ``unit_name`` of the flight in ``params`` (aircraft type; own-side sources from the wiring)."""
    from avionics_common.aircraft import load_aircraft

    perf = load_aircraft(params.aircraft)
    own = None
    try:
        from avionics_bus.config import load_wiring

        unit = load_wiring().units[unit_name]
        own = {port: conn.sources[0] for port, conn in unit.connections.items() if conn.sources}
    except Exception:  # noqa: BLE001 - the built-in table is the fallback
        own = None
    return FccCore(unit_name, perf, own, seed=int(getattr(params, "seed", 0)))
