"""The plant: the aircraft and its world, stepped frame by frame by the lock-step runner.

``sense(now_ns)`` gives what every box the plant hosts transmits (radio altimeters, ILS
receivers, DMEs, VORs, the engines' EECs, the flap and gear computers, the mode control
panel, the brake control unit) and the analog lines (IMU increments, pitot-static, fuel
probes) at the start of a frame; ``advance(inputs, dt)`` lets the crew act on what it
sees (``crew.py``), votes the FCC commands, steps the brakes, the engines and the 3-DOF
dynamics one base frame, and updates the IMU truth.

Who flies: the three FCCs' pitch, roll and thrust-lever commands, mid-value voted per
axis, whenever at least one channel is valid; the crew's levers (flaps, gear, speedbrake,
reverse) and the brake control unit (parking brake, pedals, autobrake) always. When no
channel is valid the crew takes over (``crew.py``: after the FCCs had flown, in the air,
or after a wait at the line-up) and flies by hand for the rest of the flight: the
scripted pilot on the true state, from where the aircraft is.

Phases (status line, summary) come from the avionics' words on the plant's ports
(``phases.py``), never from the crew. The summary lists who flew when (``flown_by``)
and the alerts: the messages the EICAS shows on its upper page (its line words on the
plant's ``eicas`` port, as the crew reads them), each with its level, phase, onset and
end; a crew's normal action (the autopilot disconnect after the roll-out) goes to
``normal_alerts``, so that a nominal flight has ``alerts == []``. The status line shows
the messages on the page now.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from avionics_bus.a429 import Status
from avionics_bus.failures import Param
from avionics_bus.plant_runner import PlantOutputs
from avionics_bus.runner import Channels, Out
from avionics_bus.units import KT, UNITS
from avionics_common import atmosphere as atm
from avionics_common.aircraft import load_aircraft
from avionics_common.winds import ConstantWind, NoWind

from .brakes import OFF, BrakeControlUnit, load_autobrake
from .cockpit import read_cockpit
from .crew import Crew
from .dynamics import Controls, Dynamics, Runway, _feed_groups
from .engines import Engines
from .fuel_system import FAILURE_KINDS as FUEL_FAILURE_KINDS
from .fuel_system import FuelCommands, FuelSystem
from .imu import ImuTruth, TruthState, make_iru_errors
from .mcp import Mcp
from .phases import PhaseTracker
from .pilot import ScriptedPilot
from .sensors import (
    FT,
    NM,
    DmeInterrogator,
    IlsInstallation,
    IlsReceiver,
    PitotStaticLine,
    RadioAltimeter,
    RadioStation,
    VorReceiver,
)

FAILURE_KINDS: dict[str, str] = {}
HOSTED_FAILURE_KINDS = {
    "eec": {"flameout": "the engine flames out (thrust to windmilling)",
            "fire": "engine fire: the engine runs on until shut down; the fire flag is set",
            "shutdown": "the engine is shut down",
            "oil_leak": "oil leak: oil quantity, then oil pressure fall over minutes; the engine seizes without oil",
            "egt_overtemp": "the turbine runs hot: EGT above its normal value (over the red line)",
            "n1_sensor": "the N1 sensor fails: the EEC sends N1 with failure warning"},
    "ra": {"total": "the radio altimeter sends no computed data"},
    "ils": {"total": "the ILS receiver sends no computed data"},
    "dme": {"total": "the DME sends no computed data"},
    "vor": {"total": "the VOR receiver sends no computed data"},
    "bcu": {"autobrake_fault": "the autobrake is inoperative (it disarms; the crew brakes with the pedals)"},
    "fsib": dict(FUEL_FAILURE_KINDS),   # the fuel system behind the interface box (also "fuel:" in a spec)
}
# parameters of the hosted boxes' kinds (the names of tanks, pumps and valves are the
# type's: check_fuel_faults checks them against the flight's aircraft)
def _fuel_names() -> dict[str, tuple[str, ...]]:
    """Tank, pump and valve names of every type's fuel system (each flight's own type is
    checked by :func:`check_fuel_faults`)."""
    names: dict[str, set] = {"tank": set(), "pump": set(), "valve": set()}
    try:
        from avionics_common.aircraft import known_aircraft, load_aircraft

        for t in known_aircraft():
            lay = load_aircraft(t).fuel_layout
            if lay is not None:
                names["tank"] |= set(lay.tank_index)
                names["pump"] |= set(lay.pump_index)
                names["valve"] |= set(lay.valve_index)
    except Exception:  # noqa: BLE001 - no workspace: the names are checked per flight only
        pass
    return {k: tuple(sorted(v)) for k, v in names.items()}


_FUEL_NAMES = _fuel_names()
HOSTED_FAILURE_PARAMS = {
    "fsib": {"leak": {"tank": Param("the leaking tank (the type's fuel_system.tanks)", choices=_FUEL_NAMES["tank"]),
                      "rate": Param("leak rate", low=0.1, high=6000.0, unit="kg/min")},
             "pump": {"pump": Param("the failed pump (fuel_system.pumps)", choices=_FUEL_NAMES["pump"])},
             "valve": {"valve": Param("the stuck valve (fuel_system.valves)", choices=_FUEL_NAMES["valve"]),
                       "position": Param("where it sticks (default: where it is)", choices=("open", "closed"))},
             "probe": {"tank": Param("the tank whose probe reads wrong", choices=_FUEL_NAMES["tank"]),
                       "error": Param("reading error, fraction of the reading", low=-1.0, high=1.0)}},
}
for _kind in ("eec", "ra", "ils", "dme", "vor", "bcu"):
    HOSTED_FAILURE_PARAMS[_kind] = {k: {} for k in HOSTED_FAILURE_KINDS[_kind]}
FUEL_UNITS = ("fsib_1",)
FUEL_STEP_FRAMES = 10       # the fuel system steps at 5 Hz (its sensors are read at 200 ms)
FLAMEOUT_FRACTION = 0.5     # an engine given less than this share of its demand flames out
GLIDE_LIMIT_S = 1200.0      # after every engine flamed out the flight ends on the ground or after this
HOSTED_FAILURE_PARAMS["eec"].update({
    "oil_leak": {"rate_qt_per_min": Param("oil lost per minute (default 1.5)", low=0.01, high=100.0, unit="qt/min")},
    "egt_overtemp": {"delta_c": Param("EGT above normal (default 450)", low=1.0, high=1000.0, unit="C")}})
IRU_SIDES = ("l", "c", "r")
US_QUART_M3 = UNITS["qt"][0]


class _Everything:
    def __contains__(self, name) -> bool:
        return True


ALL = _Everything()
STATION_REFRESH_S = 10.0
ALIGN_HOLD_LIMIT_S = 20 * 60.0  # the longest alignment (17 min at 78 deg) and a margin
AT_REST_M_S = 0.1               # the flight ends when the aircraft is at rest after the landing ...
REST_WITHOUT_FMC_S = 60.0       # ... and the FMC says done (or it has stood this long without that)
CREW_SCAN_FRAMES = 5            # the crew scans the displays (and acts) every 100 ms
NORMAL_DISCONNECT_S = 2.0       # a disconnect warning this soon after the crew's disconnect press is the crew's
NORMAL_AFTER_DISCONNECT = ("AUTOPILOT_DISC", "AUTOTHROT_DISC", "AUTOPILOT", "NO_AUTOLAND", "NO_LAND_3")


def check_flight(aircraft: str, route: str, cruise_altitude_ft: float = 0.0, zfw_kg: float = 0.0,
                 fuel_kg: float = 0.0) -> None:
    """Raises ValueError naming what is wrong with the aircraft type, the route, the cruise
    level or the loading (ZFW above MZFW, take-off mass above MTOW, fuel beyond the tanks)."""
    from navdata import parse_route

    perf = load_aircraft(aircraft)
    parse_route(route)
    ceiling_ft = perf.limits.max_operating_altitude / FT
    if cruise_altitude_ft > ceiling_ft:
        raise ValueError(f"cruise level FL{cruise_altitude_ft / 100:.0f} is above the {perf.type} ceiling "
                         f"FL{ceiling_ft / 100:.0f}")
    if zfw_kg and zfw_kg > perf.masses.mzfw:
        raise ValueError(f"zero fuel weight {zfw_kg:.0f} kg is above the {perf.type} MZFW {perf.masses.mzfw:.0f} kg")
    if zfw_kg and fuel_kg and zfw_kg + fuel_kg > perf.masses.mtow:
        raise ValueError(f"take-off mass {zfw_kg + fuel_kg:.0f} kg is above the {perf.type} MTOW "
                         f"{perf.masses.mtow:.0f} kg")
    if fuel_kg:
        load_fuel(perf, fuel_kg)


def _eicas_messages() -> dict[int, tuple[str, str, str]]:
    """The EICAS message table as its display shows it: number -> (id, text, level)."""
    from eicas_node.alert_table import load_table

    return {m.number: (m.id, m.text, m.level) for m in load_table().messages}
def check_fuel_faults(aircraft: str, faults) -> None:
    """Refuses (ValueError) a fuel-system fault naming a tank, pump or valve the type lacks."""
    from avionics_common.aircraft import load_aircraft

    from .fuel_system import check_failure

    layout = None
    for f in faults:
        if f.unit in FUEL_UNITS and f.kind in FUEL_FAILURE_KINDS:
            layout = layout or load_aircraft(aircraft).fuel_layout
            check_failure(layout, f)


def make_plant(params) -> "Plant":
    return Plant(params)


def to_runway(nav_runway) -> Runway:
    length = nav_runway.length_m or nav_runway.length_estimate_m or 3000.0
    return Runway(math.radians(nav_runway.threshold_lat_deg), math.radians(nav_runway.threshold_lon_deg),
                  math.radians(nav_runway.heading_true_deg), nav_runway.elevation_m, float(length), 60.0,
                  f"{nav_runway.airport} {nav_runway.ident}")


def ils_of(nav_runway) -> IlsInstallation | None:
    loc, gs = nav_runway.ils, nav_runway.glideslope
    if loc is None:
        return None
    gs_lat, gs_lon = (gs.lat_deg, gs.lon_deg) if gs else (nav_runway.threshold_lat_deg, nav_runway.threshold_lon_deg)
    return IlsInstallation(math.radians(loc.course_true_deg), math.radians(nav_runway.threshold_lat_deg),
                           math.radians(nav_runway.threshold_lon_deg), nav_runway.elevation_m,
                           math.radians(loc.lat_deg), math.radians(loc.lon_deg), math.radians(gs_lat),
                           math.radians(gs_lon), math.radians(gs.angle_deg if gs else 3.0), loc.frequency_hz)


def load_fuel(perf, fuel_kg: float) -> list[float]:
    """Fuel by tank: the tanks burned last are filled first (wing tanks, then centre)."""
    tanks = [0.0] * len(perf.tanks)
    left = fuel_kg
    for group in reversed(_feed_groups([t.name for t in perf.tanks])):
        room = sum(perf.tanks[i].capacity_kg for i in group)
        take = min(left, room)
        for i in group:
            tanks[i] = take * perf.tanks[i].capacity_kg / room
        left -= take
    if left > 1e-6:
        raise ValueError(f"{fuel_kg:.0f} kg of fuel exceeds the {perf.type} tank capacity "
                         f"{sum(t.capacity_kg for t in perf.tanks):.0f} kg")
    return tanks


def _station(nav) -> RadioStation:
    kind = {"VOR": "vordme" if "DME" in (nav.facility or "") or "TAC" in (nav.facility or "") else "vor",
            "DME": "dme"}.get(nav.kind.name, nav.kind.name.lower())
    return RadioStation(nav.ident, kind, math.radians(nav.lat_deg), math.radians(nav.lon_deg),
                        nav.elevation_m or 0.0, nav.frequency_hz, nav.range_m or 100 * NM)


@dataclass
class PhaseMark:
    phase: str
    t_s: float
    distance_m: float
    fuel_used_kg: float


def _clock(t_s: float) -> str:
    t = int(t_s)
    return f"{t // 3600:d}:{t % 3600 // 60:02d}:{t % 60:02d}"


def _finite(x: float, ndigits: int):
    """A rounded number for the summary, or None when it is not finite (JSON has no NaN)."""
    return round(x, ndigits) if x is not None and math.isfinite(x) else None


def json_safe(x):
    """``x`` with every non-finite float replaced by None (a summary must parse as strict JSON)."""
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, dict):
        return {k: json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_safe(v) for v in x]
    return x


class Plant:
    def __init__(self, params):
        from navdata import get_database, parse_route

        self.params = params
        # the airframe flown: the type's book with this aircraft's own drag and fuel flow
        self.perf = load_aircraft(params.aircraft).with_perf_factors(
            float(getattr(params, "drag_factor", 1.0)), float(getattr(params, "fuel_flow_factor", 1.0)))
        self.route = parse_route(params.route)
        self.db = get_database()
        self.seed = int(params.seed)
        self.atmosphere = atm.StandardAtmosphere(params.isa_deviation_k, params.qnh_hpa * 100.0)
        self.winds = (ConstantWind(params.wind_from_deg, params.wind_speed_kt * KT)
                      if params.wind_speed_kt > 0 else NoWind())
        dep, arr = self.route.departure_runway, self.route.arrival_runway
        if dep is None or arr is None:
            raise ValueError(f"route {params.route!r}: the plant needs a departure and an arrival runway")
        self.departure, self.arrival = to_runway(dep), to_runway(arr)
        airports = [(r.threshold_lat_rad, r.threshold_lon_rad, r.elevation_m) for r in (self.departure, self.arrival)]
        from avionics_common.terrain import flight_terrain, spec_from_parameter

        # the GPWS builds the same terrain from the same runways, seed and scenario features
        self.terrain = flight_terrain(airports, self.seed, spec_from_parameter(getattr(params, "terrain", "")))
        self.dyn = Dynamics(self.perf, self.atmosphere, self.winds, self.terrain.elevation_m,
                            runways=(self.departure, self.arrival))
        self.engines = Engines(self.perf, seed=self.seed)
        zfw, fuel, cruise_ft = (float(getattr(params, k, 0.0) or 0.0) for k in ("zfw_kg", "fuel_kg", "cruise_altitude_ft"))
        if not (zfw > 0 and fuel > 0 and cruise_ft > 0):
            raise ValueError("the plant loads the aircraft as planned: zfw_kg, fuel_kg and cruise_altitude_ft must "
                             "be given (plan them with fmc_node.planning.plan_loading)")
        cruise_mach = self.perf.procedures.cruise_mach
        points = [(math.radians(p.lat_deg), math.radians(p.lon_deg)) for p in self.route.points[1:-1]]
        # the crew's hand flying (used only after a take-over)
        self.pilot = ScriptedPilot(self.perf, self.departure, self.arrival, cruise_ft * FT, cruise_mach, points)
        self.pilot.reversers = self.engines.reverser_fitted
        if zfw > self.perf.masses.mzfw:
            raise ValueError(f"zero fuel weight {zfw:.0f} kg is above the {self.perf.type} MZFW "
                             f"{self.perf.masses.mzfw:.0f} kg")
        if zfw + fuel > self.perf.masses.mtow:
            raise ValueError(f"take-off mass {zfw + fuel:.0f} kg is above the {self.perf.type} MTOW "
                             f"{self.perf.masses.mtow:.0f} kg")
        # the fuel system (``fuel_system:`` of the type file); its loading order fills the tanks
        self.fuel = FuelSystem(self.perf.fuel_layout, seed=self.seed)
        self.fuel.load_total(fuel)
        self.tanks0 = list(self.fuel.tank_kg)
        self.fuel_commands: FuelCommands | None = None    # the master FCMC's last commands
        self._fuel_demand_kg = [0.0] * len(self.perf.fuel_layout.engines)
        self._fuel_provisional_kg = 0.0
        self._fuel_frames = 0
        self.flamed_out: list[dict] = []                  # engines whose feed ran dry
        self.loading = {"cruise_altitude_ft": cruise_ft, "cost_index": float(params.cost_index),
                        "zfw_kg": zfw, "fuel_kg": fuel}
        # the cockpit's panels and the crew
        self.mcp = Mcp()
        self.bcu = BrakeControlUnit(load_autobrake(self.perf.type))
        self.eicas_messages = _eicas_messages()   # message number -> what the EICAS page shows
        self.crew = Crew(self.perf, self.pilot, self.mcp, self.bcu, self.eicas_messages)
        self.state = self.dyn.reset_on_runway(self.departure, zfw + fuel, self.tanks0, flap_lever=self.crew.flap_lever)
        self.engines.reset_running(0.0, self.atmosphere.at_altitude(self.state.h_m), 0.0)
        self.engine_out = self.engines.outputs
        # sensors
        self.ra = {n: RadioAltimeter(self.seed, n) for n in ("ra_1", "ra_2", "ra_3")}
        self.ils = {n: IlsReceiver(self.seed, n) for n in ("ils_1", "ils_2", "ils_3")}
        self.dme = {n: DmeInterrogator(self.seed, n) for n in ("dme_1", "dme_2")}
        self.vor = {n: VorReceiver(self.seed, n) for n in ("vor_1", "vor_2")}
        self.pitot = {n: PitotStaticLine(self.seed, n) for n in ("pitot_static_1", "pitot_static_2", "pitot_static_3")}
        self.arrival_ils = ils_of(arr)
        self.departure_ils = ils_of(dep)
        self.ils_tuned = "departure"
        for r in self.ils.values():
            r.tune(self.departure_ils)
        self.imu_truth = ImuTruth(self._truth_state(self.state))
        self.iru_errors = dict(zip(IRU_SIDES, make_iru_errors(seeds=(self.seed * 3 + 1, self.seed * 3 + 2,
                                                                        self.seed * 3 + 3))))
        self.imu_increments = {s: ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)) for s in IRU_SIDES}
        self._next_station_refresh = 0.0
        self.controls = Controls(thrust_lever=(0.0,) * self.engines.n, flap_lever=self.crew.flap_lever, brakes=1.0)
        self.holding = getattr(params, "irs_start", "aligned") == "align"
        self.phase_tracker = PhaseTracker()
        self.phases: list[PhaseMark] = []
        self.flown_by: str | None = None          # "fcc", "crew" or None (standing at the line-up)
        self.flown: list[dict] = []               # the intervals flown: {"by", "from_s", "to_s"}
        self.failures: dict[tuple[str, str], object] = {}
        self.finished = False
        self._rest_s = 0.0
        self.max_sim_time_s = float(getattr(params, "max_sim_time_s", 0.0) or 0.0)
        self.alerts: list[dict] = []              # EICAS messages: {"text", "level", "phase", "time_s", "at", "end_s"}
        self.normal_alerts: list[dict] = []       # those that follow the crew's own normal actions
        self.fma: dict | None = None
        self._on_page: dict[int, dict] = {}       # message number -> its alert entry, while shown
        self._took_over = False
        self._cut_off: set[int] = set()           # engines the crew has shut down

    # ---------------------------------------------------------------- failures
    def apply_failure(self, f) -> None:
        self.failures[(f.unit, f.kind)] = f
        if f.unit in FUEL_UNITS and f.kind in FUEL_FAILURE_KINDS:
            self.fuel.apply_failure(f)
        if f.unit.startswith("eec_"):
            self.engines.fail(int(f.unit.split("_")[1]) - 1, f.kind, **f.params)
        for group in (self.ra, self.ils, self.dme, self.vor):
            if f.unit in group and f.kind == "total":
                group[f.unit].failed = True
        if f.unit == "bcu_1" and f.kind == "autobrake_fault":
            self.bcu.failed = True

    def clear_failure(self, f) -> None:
        self.failures.pop((f.unit, f.kind), None)
        if f.unit.startswith("eec_") and f.kind in ("oil_leak", "egt_overtemp", "n1_sensor"):
            self.engines.clear(int(f.unit.split("_")[1]) - 1, f.kind)
        if f.unit in FUEL_UNITS and f.kind in FUEL_FAILURE_KINDS:
            self.fuel.clear_failure(f)
        for group in (self.ra, self.ils, self.dme, self.vor):
            if f.unit in group and f.kind == "total":
                group[f.unit].failed = False
        if f.unit == "bcu_1" and f.kind == "autobrake_fault":
            self.bcu.failed = False

    # ---------------------------------------------------------------- sensing
    @staticmethod
    def _truth_state(s) -> TruthState:
        return TruthState.from_euler(s.t_s, s.lat_rad, s.lon_rad, s.h_m, (s.v_north_m_s, s.v_east_m_s, s.v_down_m_s),
                                     s.roll_rad, s.pitch_rad, s.yaw_rad)

    def _refresh_stations(self, s) -> None:
        """The DMEs' and VORs' autotuning: the nearest stations."""
        lat, lon = math.degrees(s.lat_rad), math.degrees(s.lon_rad)
        hits = self.db.nearest(lat, lon, kinds=("VOR", "DME"), max_range_m=200 * NM, limit=12)
        stations = [_station(h.record) for h in hits if h.record.frequency_hz and 108e6 <= h.record.frequency_hz <= 118e6]
        dmes = [st for st in stations if st.kind in ("dme", "vordme")]
        vors = [st for st in stations if st.kind in ("vor", "vordme")]
        self.dme["dme_1"].tune(dmes[0::2] + dmes[1::2])
        self.dme["dme_2"].tune(dmes[1::2] + dmes[0::2])
        self.vor["vor_1"].tune(vors[0] if vors else None)
        self.vor["vor_2"].tune(vors[1] if len(vors) > 1 else (vors[0] if vors else None))

    def _tune_ils(self, which: str) -> None:
        """The crew's ILS selection on the three receivers."""
        if which != self.ils_tuned:
            self.ils_tuned = which
            for r in self.ils.values():
                r.tune(self.arrival_ils if which == "arrival" else self.departure_ils)

    def sense(self, now_ns: int, due: set[str] | None = None) -> PlantOutputs:
        """Measurements at the start of the frame, for the boxes and lines in ``due``."""
        s = self.state
        due = due if due is not None else ALL
        if s.t_s >= self._next_station_refresh:
            self._refresh_stations(s)
            self._next_station_refresh = s.t_s + STATION_REFRESH_S
        units: dict[str, object] = {}
        agl = s.height_agl_m
        for name, ra in self.ra.items():
            if name in due:
                units[name] = ra.measure(agl + 2.0)
        for name, r in self.ils.items():
            if name in due:
                units[name] = r.measure(s.lat_rad, s.lon_rad, s.h_m)
        for name, d in self.dme.items():
            if name in due:
                units[name] = Channels(d.measure(s.lat_rad, s.lon_rad, s.h_m))
        for name, v in self.vor.items():
            if name in due:
                units[name] = v.measure(s.lat_rad, s.lon_rad, s.h_m)
        e = self.engine_out
        for i in range(self.engines.n if e is not None else 0):  # none before the first step
            if f"eec_{i + 1}" not in due:
                continue
            state = e.state[i]
            units[f"eec_{i + 1}"] = {
                "n1_actual": e.n1_pct[i] / 100.0 if e.n1_valid[i] else Out(None, Status.FAILURE_WARNING),
                "n2_actual": e.n2_pct[i] / 100.0,
                "exhaust_gas_temperature": e.egt_c[i] + 273.15, "fuel_flow": e.fuel_flow_kg_s[i],
                "oil_pressure": e.oil_pressure_psi[i] * 6894.757293168, "oil_temperature": e.oil_temperature_c[i] + 273.15,
                "oil_quantity": e.oil_quantity_qt[i] * US_QUART_M3,
                "eec_status": {"running": int(state == "running"), "starting": int(state == "starting"),
                               "flameout": int(state == "flameout"), "fire": int(bool(e.fire[i])),
                               "reverser_deployed": int(bool(e.reverser_deployed[i])), "fault": 0}}
        if "sfcc_1" in due:
            units["sfcc_1"] = {"flap_angle": self._flap_angle(s.flap_position),
                               "flap_lever": {"lever_position": self.controls.flap_lever,
                                              "in_transit": int(abs(s.flap_position - self.controls.flap_lever) > 1e-3),
                                              "landing_configuration": int(self.controls.flap_lever in self.perf_landing)}}
        if "lgciu_1" in due:
            down = int(s.gear_position >= 0.999)
            units["lgciu_1"] = {"gear_status": {"nose_down_locked": down, "left_down_locked": down,
                                                "right_down_locked": down,
                                                "in_transit": int(0.001 < s.gear_position < 0.999),
                                                "weight_on_wheels": int(s.weight_on_wheels),
                                                "lever_down": int(self.controls.gear_down)}}
        if "mcp_1" in due:
            units["mcp_1"] = {"mcp_discrete": self.mcp.word(now_ns / 1e9)}
        if "bcu_1" in due:
            units["bcu_1"] = {"autobrake_status": self.bcu.status_word(), "brake_pressure": self.bcu.pressure}
        channels = {}
        for side in IRU_SIDES:
            dv, dth = self.imu_increments[side]
            channels[f"imu_{side}"] = (*dv, *dth)
        if "pitot_static_1" in due:
            mach = s.mach
            pt = atm.total_pressure(s.pressure_pa, mach)
            for name, line in self.pitot.items():
                channels[name] = line.sample(s.pressure_pa, pt, s.temperature_k, mach)
        if "fuel_probes" in due:
            channels["fuel_probes"] = self.fuel.probe_readings()
        if "fsib_1" in due:
            units["fsib_1"] = self.fuel.discretes()
        return PlantOutputs(units=units, channels=channels)

    @property
    def perf_landing(self) -> set[int]:
        return {self.perf.detent(d).index for d in self.perf.landing_detents}

    def _flap_angle(self, position: float) -> float:
        detents = self.perf.detents
        i = min(int(position), len(detents) - 1)
        a0 = getattr(detents[i], "angle_deg", i * 5.0)
        a1 = getattr(detents[min(i + 1, len(detents) - 1)], "angle_deg", a0)
        return math.radians(a0 + (a1 - a0) * (position - i))

    def _air(self):
        return self.atmosphere.at_altitude(self.state.h_m)

    # ---------------------------------------------------------------- commands
    def _vote(self, inputs) -> tuple | None:
        """Mid-value select per axis over the valid FCC channels: (pitch, roll, levers), or
        None if no channel is valid."""
        if "commands" not in inputs:
            return None
        channels = []
        for name, view in inputs["commands"].items():
            status = view.value("fcc_status")
            pitch = view.value("pitch_attitude_command")
            roll = view.value("roll_attitude_command")
            if pitch is None or roll is None or (status is not None and not status.get("channel_valid", 1)):
                continue
            channels.append(view)
        if not channels:
            return None

        def mid(values):
            values = sorted(v for v in values if v is not None)
            if not values:
                return None
            n = len(values)
            return values[n // 2] if n % 2 else 0.5 * (values[n // 2 - 1] + values[n // 2])

        pitch = mid(v.value("pitch_attitude_command") for v in channels)
        roll = mid(v.value("roll_attitude_command") for v in channels)
        levers = tuple((mid(v.value(f"thrust_lever_{i + 1}") for v in channels) or 0.0) for i in range(self.engines.n))
        return pitch, roll, levers

    def _eicas_alerts(self, cockpit) -> None:
        """The alerts as the crew sees them: each message that comes onto the EICAS page
        (warnings, cautions, advisories; memos are no alerts) opens an entry with its level
        and phase, and ``end_s`` is set when it leaves the page (not while the page has
        more pages than the one shown: a message on another page has not cleared).
        An autoflight message that follows the crew's own disconnect press on the MCP
        within ``NORMAL_DISCONNECT_S`` is the crew's normal action (``normal_alerts``)."""
        if cockpit.eicas_lines is None:
            return                               # no EICAS words: nothing to tell
        t = cockpit.t_s
        shown = {}
        for number, _ in cockpit.eicas_lines:
            m = self.eicas_messages.get(number)
            if m is not None and m[2] != "MEMO":
                shown[number] = m
        if cockpit.eicas_pages <= 1:
            for number in [n for n in self._on_page if n not in shown]:
                self._on_page.pop(number)["end_s"] = round(t, 2)
        for number, (msg_id, text, level) in shown.items():
            if number in self._on_page:
                continue
            pressed = self.mcp.last_press("ap_disconnect")
            normal = (msg_id in NORMAL_AFTER_DISCONNECT and pressed is not None
                      and 0.0 <= t - pressed <= NORMAL_DISCONNECT_S)
            entry = {"text": text, "level": level, "phase": self.phase, "time_s": round(t, 2), "at": _clock(t),
                     "end_s": None}
            if normal:
                entry["normal"] = True
                self.normal_alerts.append(entry)
            else:
                self.alerts.append(entry)
            self._on_page[number] = entry

    def _crew_engine_actions(self) -> None:
        """The crew's fuel control switches: an engine the crew has cut off is shut down
        (for a fire, the fire switch too: the bottle puts the fire out)."""
        for n in sorted(self.crew.fuel_cutoff - self._cut_off):
            self._cut_off.add(n)
            self.engines.fail(n - 1, "shutdown")

    def _irs_aligned(self, inputs) -> bool:
        """Every IRS that transmits says NAV (silent or stale ones do not hold the flight)."""
        if "inertial" not in inputs:
            return True
        words = [view.value("irs_discrete") for _, view in inputs["inertial"].items()]
        words = [w for w in words if w is not None]
        return all(w.get("nav_mode") for w in words)

    def _hold(self, inputs, dt: float) -> None:
        """At the gate, brakes set: the state stands still while time (and the Earth) turns."""
        self.state = dataclasses.replace(self.state, t_s=self.state.t_s + dt)
        self._update_imu(dt)
        if self.state.t_s >= 1.0 and (self._irs_aligned(inputs) or self.state.t_s > ALIGN_HOLD_LIMIT_S):
            self.holding = False
            s = self.state
            self.state = self.dyn.reset_on_runway(self.departure, s.mass_kg, s.fuel_by_tank_kg,
                                                  flap_lever=self.crew.flap_lever, t_s=s.t_s)

    def _update_imu(self, dt: float) -> None:
        ideal = self.imu_truth.update(self._truth_state(self.state))
        if ideal is not None:
            dv, dth = ideal
            for side, errors in self.iru_errors.items():
                self.imu_increments[side] = tuple(map(tuple, errors.apply(dv, dth, dt)))

    @property
    def phase(self) -> str | None:
        return self.phases[-1].phase if self.phases else None

    def _mark_phase(self, cockpit) -> None:
        name = self.phase_tracker.update(cockpit)
        if name is not None and name != self.phase:
            s = self.state
            first = not self.phases     # the first phase known covers the flight from its start
            self.phases.append(PhaseMark(name, 0.0 if first else s.t_s, 0.0 if first else s.ground_distance_m,
                                         0.0 if first else s.fuel_used_kg))

    def _set_flown_by(self, by: str | None) -> None:
        t = round(self.state.t_s, 2)
        if by == self.flown_by:
            if self.flown:
                self.flown[-1]["to_s"] = t
            return
        self.flown_by = by
        if by is not None:
            self.flown.append({"by": by, "from_s": t, "to_s": t})

    def advance(self, inputs, dt: float) -> None:
        """One frame: every ``CREW_SCAN_FRAMES`` the crew reads the cockpit and acts (and the
        phase and the alerts are taken from the same words); every frame the voter, the
        brakes, the engines and the dynamics."""
        scan = inputs.frame % CREW_SCAN_FRAMES == 0
        cockpit = read_cockpit(inputs) if scan else None
        if self.holding:
            self._hold(inputs, dt)
            if scan:
                self._mark_phase(cockpit)
            return
        s = self.state
        air = self._air()
        voted = self._vote(inputs)
        crew = self.crew
        if scan:
            self.fma = cockpit.fma                # the status line's FMA: the first valid channel's
            self._eicas_alerts(cockpit)
            crew.step(cockpit, voted is not None)
            self._crew_engine_actions()
            self._tune_ils(crew.ils)
        n = self.engines.n
        if crew.flying:
            if not self._took_over:
                self._took_over = True
                self.pilot.take_over(s, self.controls)
                if self.bcu.selector != OFF and s.on_ground and s.touchdown is None:
                    self.bcu.select(OFF)          # a manual take-off: the crew brakes with the pedals
                self.bcu.parking_brake = False
            hand = self.pilot.controls(s, air, dt)
            crew.follow_hand_flying(hand.flap_lever, hand.gear_down, hand.speedbrake, hand.brakes)
            pitch, roll, levers = hand.pitch_attitude_cmd_rad, hand.bank_cmd_rad, tuple(hand.thrust_lever)
            self._set_flown_by("crew")
        elif voted is not None:
            pitch, roll, levers = voted
            self._set_flown_by("fcc")
        else:
            # no valid channel: the actuators hold the last command until the crew's next scan
            # (at the line-up before the FCCs come up: nobody flies, levers idle)
            c = self.controls
            pitch, roll, levers = c.pitch_attitude_cmd_rad, c.bank_cmd_rad, tuple(c.thrust_lever)
            self._set_flown_by(self.flown_by)
        lv = crew.levers()
        if lv.thrust_in_hand is not None and not crew.flying:
            fitted = self.engines.reverser_fitted
            levers = tuple(lv.thrust_in_hand if (lv.thrust_in_hand >= 0.0 or fitted[i]) else 0.0 for i in range(n))
        self.bcu.pedals = lv.pedals
        brakes = self.bcu.step(dt, s.weight_on_wheels, s.ground_speed_m_s, levers)
        self.controls = Controls(pitch, roll, levers, lv.flap_lever, lv.gear_down, lv.speedbrake, brakes)
        self.engine_out = self.engines.step(self.controls.thrust_lever, air, s.mach, dt, weight_on_wheels=s.on_ground)
        removed, tanks = self._step_fuel(inputs, self.engine_out.fuel_flow_kg_s, dt)
        self.state = self.dyn.step(self.controls, self.engine_out.thrust_n, self.engine_out.fuel_flow_kg_s, dt,
                                   fuel_removed_kg=removed, fuel_by_tank_kg=tanks)
        self._update_imu(dt)
        if scan:
            self._mark_phase(cockpit)
        s = self.state
        at_rest = s.on_ground and s.touchdown is not None and s.ground_speed_m_s < AT_REST_M_S
        self._rest_s = self._rest_s + dt if at_rest else 0.0
        if at_rest and (self.phase == "stopped" or self._rest_s >= REST_WITHOUT_FMC_S):
            self.finished = True
        if self._all_flamed_out() and (s.on_ground or s.t_s - self.flamed_out[-1]["time_s"] > GLIDE_LIMIT_S):
            self.finished = True          # fuel exhaustion: on the ground (or gliding too long to follow)

    def _fuel_commands(self, inputs) -> FuelCommands:
        """The pump and valve commands of the FCMC whose master bit is set; while none is
        (start-up, a hand-over) the last ones; before the first word every boost pump on and
        every crossfeed open (what the crew sets before engine start)."""
        if "fuel_commands" in inputs:
            lay = self.fuel.layout
            for _, view in inputs["fuel_commands"].items():
                pumps, valves = view.value("fuel_pump_commands"), view.value("fuel_valve_commands")
                if pumps and valves and pumps.get("master") and valves.get("master"):
                    self.fuel_commands = FuelCommands.from_masks(lay, pumps.get("on", 0), valves.get("open", 0))
                    break
        if self.fuel_commands is None:
            lay = self.fuel.layout
            self.fuel_commands = FuelCommands.of((p.name for p in lay.pumps if p.kind == "boost"),
                                                 (e.crossfeed for e in lay.engines if e.crossfeed))
        return self.fuel_commands

    def _step_fuel(self, inputs, demand_kg_s, dt: float):
        """The fuel system every ``FUEL_STEP_FRAMES`` frames with the engines' mean demand;
        between its steps the weight equation takes the demand, and at its step the rest of
        what left (leaks, jettison, a shortfall) so that the mass follows the tanks exactly.
        An engine given less than ``FLAMEOUT_FRACTION`` of its demand flames out."""
        for i, q in enumerate(demand_kg_s):
            self._fuel_demand_kg[i] += q * dt
        self._fuel_frames += 1
        if self._fuel_frames < FUEL_STEP_FRAMES:
            burn = sum(demand_kg_s) * dt
            self._fuel_provisional_kg += burn
            return burn, None
        span = self._fuel_frames * dt
        mean = [q / span for q in self._fuel_demand_kg]
        fs = self.fuel
        delivered = fs.step(span, mean, self._fuel_commands(inputs))
        removed = fs.removed_last_kg - self._fuel_provisional_kg
        self._fuel_demand_kg = [0.0] * len(mean)
        self._fuel_provisional_kg = 0.0
        self._fuel_frames = 0
        for i, (want, got) in enumerate(zip(mean, delivered)):
            if want > 1e-3 and got < FLAMEOUT_FRACTION * want and self.engine_out.state[i] == "running":
                self.engines.fail(i, "flameout")
                self.flamed_out.append({"engine": i + 1, "time_s": round(self.state.t_s, 1), "at": _clock(self.state.t_s),
                                        "tank": fs.layout.engines[i].tank})
        return removed, fs.tank_kg

    def _all_flamed_out(self) -> bool:
        return len({f["engine"] for f in self.flamed_out}) >= self.engines.n

    def ended(self) -> str:
        """How the flight ended (or is ending): landed and stopped, all engines flamed out
        (fuel exhaustion), or still going."""
        if self._all_flamed_out():
            return "fuel exhaustion: all engines flamed out"
        if self.flamed_out:
            return ("landed and stopped" if self.finished else "not finished") + \
                f" (fuel starvation: engine {', '.join(str(f['engine']) for f in self.flamed_out)} flamed out)"
        if self.finished:
            return "landed and stopped"
        return "not finished"

    # ---------------------------------------------------------------- reports
    def status(self) -> dict:
        s = self.state
        return {"time_s": round(s.t_s, 2), "phase": self.phase or "",
                "altitude_ft": atm.pressure_altitude_from_static(s.pressure_pa) / FT,
                "cas_kt": s.cas_m_s / KT, "mach": s.mach, "vertical_speed_fpm": -s.v_down_m_s / FT * 60,
                "fuel_kg": s.fuel_kg, "modes": "MANUAL (crew)" if self.flown_by == "crew" else "", "fma": self.fma,
                "alerts": [f"{a['text']} {a['at']}" for a in self._on_page.values()],
                "lat": math.degrees(s.lat_rad), "lon": math.degrees(s.lon_rad)}

    def summary(self) -> dict:
        s = self.state
        marks = self.phases + [PhaseMark("end", s.t_s, s.ground_distance_m, s.fuel_used_kg)]
        phases = [{"phase": a.phase, "time_s": round(b.t_s - a.t_s, 1),
                   "distance_nm": round((b.distance_m - a.distance_m) / NM, 2),
                   "fuel_kg": round(b.fuel_used_kg - a.fuel_used_kg, 1)} for a, b in zip(marks, marks[1:])]
        td = s.touchdown
        out = {"completed": self.finished and not self._all_flamed_out(), "aircraft": self.perf.type, "route": self.params.route,
               "seed": self.seed, "phases": phases, "total_time_s": round(s.t_s, 1),
               "trip_fuel_kg": round(s.fuel_used_kg, 1), "distance_nm": round(s.ground_distance_m / NM, 2),
               "flown_by": [dict(x) for x in self.flown], "alerts": [dict(a) for a in self.alerts],
               "normal_alerts": [dict(a) for a in self.normal_alerts], "crew": [list(x) for x in self.crew.log],
               "loading": dict(self.loading), "ended": self.ended(),
               "fuel": {"jettisoned_kg": round(self.fuel.jettisoned_kg, 1), "leaked_kg": round(self.fuel.leaked_kg, 1),
                        "remaining_kg": round(self.fuel.fuel_kg, 1),
                        "tanks_kg": {t.name: round(m, 1) for t, m in zip(self.fuel.layout.tanks, self.fuel.tank_kg)},
                        "flameouts": [dict(f) for f in self.flamed_out]}}
        if td is not None:
            takeoff_mass = self.loading["zfw_kg"] + self.loading["fuel_kg"]
            out["touchdown"] = {"runway": td.runway.name if td.runway else None,
                                "fuel_used_kg": _finite(takeoff_mass - td.mass_kg, 1),
                                "distance_past_threshold_m": _finite(td.distance_past_threshold_m, 1),
                                "lateral_offset_m": _finite(td.lateral_offset_m, 2),
                                "sink_rate_ft_s": _finite(td.sink_rate_m_s / FT, 2),
                                "cas_kt": _finite(td.cas_m_s / KT, 1)}
        return json_safe(out)

    def truth(self) -> dict:
        s = self.state
        return {name: getattr(s, name) for name in s.__slots__ if isinstance(getattr(s, name), (int, float, bool))}

    def truth_messages(self, stamp_ns: int) -> dict:
        from .truth_topics import truth_messages

        return truth_messages(self, stamp_ns)
