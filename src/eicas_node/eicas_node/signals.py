"""The signal catalogue: every named value the alert table's conditions may use.

EICAS (like the 747-400's EIUs) first turns the ARINC 429 words it receives into named
signals in cockpit units (the unit is in the name: ``eng1_egt_c``, ``cas_kt``,
``radio_height_ft``); the alert table's thresholds are then the FCOM's numbers as
printed. Inside the core everything stays SI; the signals are the edge.

Kinds: ``bool`` (a truth value) or ``number``. A number may declare its range
(``lo``, ``hi``, integer) so that the table loader can reject a condition that asks
for a value the signal cannot take (``autoland_status == 5``).

The rule for invalid data: a signal is ``None`` when its source word is missing,
stale or not NORMAL (the receiver's rule), or when no unit produces it yet. A
comparison with a ``None`` operand is UNKNOWN and a condition that is UNKNOWN does not
raise its message (see :mod:`eicas_node.expr`). A source that fails has its own fault
signal (``irs_l_fault``, ``adc2_fault``, ``gpws_fault``, ...), which is always a
truth value once the unit is monitored: the failure shows as that unit's message,
not as a cascade of false alarms.

``source`` says where a signal comes from: ``port.label[.field]`` of the wiring's
``eicas`` ports, ``derived`` (computed by the core from other signals, see
``core.py``), ``alerting`` (the phase timers of ``alerting.py``), ``engines``
(the indication's colours, ``engines.py``), ``aircraft`` (the type's data) or
``none yet`` (a placeholder for a unit or label being built: stays ``None``).
"""
from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Signal", "CATALOGUE", "ENGINES", "IRS_UNITS", "ADC_UNITS", "FCC_UNITS", "FMC_UNITS",
           "FCMC_UNITS", "XPDR_UNITS", "ENGINE_PARAMS", "types", "ranges"]

BOOL, NUMBER = "bool", "number"

ENGINES = (1, 2, 3, 4)
IRS_UNITS = ("l", "c", "r")
ADC_UNITS = (1, 2, 3)
FCC_UNITS = ("l", "c", "r")
FMC_UNITS = ("l", "r")
FCMC_UNITS = (1, 2)
XPDR_UNITS = ("l", "r")      # xpdr_1 is the left transponder; no right one is wired yet
# engine indication parameters with limits (engines.py): signal suffix -> meaning
ENGINE_PARAMS = {
    "n1_pct": "fan speed N1, % of rated",
    "n2_pct": "core speed N2, % of rated",
    "egt_c": "exhaust gas temperature, deg C",
    "oil_press_psi": "oil pressure, psi",
    "oil_temp_c": "oil temperature, deg C",
    "oil_qty_qt": "oil quantity, US quarts",
    "vib_units": "vibration, indicator units (0-5)",
}


@dataclass(frozen=True)
class Signal:
    name: str
    kind: str                   # "bool" or "number"
    meaning: str
    source: str
    lo: float | None = None     # numbers: possible range (None: unbounded)
    hi: float | None = None
    integer: bool = False


def _build() -> dict[str, Signal]:
    out: dict[str, Signal] = {}

    def add(name, kind, meaning, source, lo=None, hi=None, integer=False):
        if name in out:
            raise ValueError(f"signal {name} defined twice")
        out[name] = Signal(name, kind, meaning, source, lo, hi, integer)

    # ---------------------------------------------------------------- engines (EEC n)
    for n in ENGINES:
        eec = f"engines[eec_{n}]"
        add(f"eng{n}_n1_pct", NUMBER, f"engine {n} N1, % of rated", f"{eec}.n1_actual")
        add(f"eng{n}_n2_pct", NUMBER, f"engine {n} N2, % of rated", f"{eec}.n2_actual")
        add(f"eng{n}_egt_c", NUMBER, f"engine {n} EGT, deg C", f"{eec}.exhaust_gas_temperature")
        add(f"eng{n}_ff_kg_h", NUMBER, f"engine {n} fuel flow, kg/h", f"{eec}.fuel_flow")
        add(f"eng{n}_oil_press_psi", NUMBER, f"engine {n} oil pressure, psi", f"{eec}.oil_pressure")
        add(f"eng{n}_oil_temp_c", NUMBER, f"engine {n} oil temperature, deg C", f"{eec}.oil_temperature")
        add(f"eng{n}_oil_qty_qt", NUMBER, f"engine {n} oil quantity, US quarts", f"{eec}.oil_quantity")
        add(f"eng{n}_n1_fail", BOOL, f"engine {n}: the EEC sends N1 with failure warning or no computed data "
            "(its status word valid: the N1 sensor, not the EEC)", f"{eec}.n1_actual SSM | derived")
        add(f"eng{n}_vib_units", NUMBER, f"engine {n} vibration, units", "none yet (no EEC label)")
        for p in ENGINE_PARAMS:
            add(f"eng{n}_{p.rsplit('_', 1)[0]}_colour", NUMBER,
                f"engine {n} {ENGINE_PARAMS[p].split(',')[0]} colour: 0 normal, 1 amber, 2 red",
                "engines", 0, 2, True)
        add(f"eng{n}_running", BOOL, f"engine {n} running (EEC state)", f"{eec}.eec_status.running")
        add(f"eng{n}_starting", BOOL, f"engine {n} in its start sequence", f"{eec}.eec_status.starting")
        add(f"eng{n}_flameout", BOOL, f"engine {n} flamed out", f"{eec}.eec_status.flameout")
        add(f"eng{n}_fire", BOOL, f"engine {n} fire detected", f"{eec}.eec_status.fire")
        add(f"eng{n}_reverser_deployed", BOOL, f"engine {n} reverser unlocked or deployed",
            f"{eec}.eec_status.reverser_deployed")
        add(f"eng{n}_eec_fault", BOOL, f"engine {n} EEC reports a fault, or its bus is lost (monitored)",
            f"{eec}.eec_status.fault | derived")
        add(f"eng{n}_fuel_cutoff", BOOL,
            f"engine {n} shut down: fuel control CUTOFF or fire switch pulled (the EEC reports no state: "
            "not running, starting, flamed out or on fire)", "derived")
        add(f"eng{n}_lever_pct", NUMBER, f"thrust lever {n}, % (0 idle, 100 take-off)",
            f"autoflight.thrust_lever_{n} (median of the valid FCCs)")
    add("eng_run_count", NUMBER, "engines with the fuel control at RUN (not cut off)", "derived", 0, 4, True)
    add("eng_starting_any", BOOL, "an engine is in its start sequence", "derived")
    add("takeoff_thrust_n1_pct", NUMBER, "N1 above which an engine is in the take-off thrust range (type data)",
        "aircraft")

    # ---------------------------------------------------------------- air data
    for n in ADC_UNITS:
        src = f"air_data[adc_{n}]"
        add(f"adc{n}_cas_kt", NUMBER, f"ADC {n} computed airspeed, kt (None below 30 kt)",
            f"{src}.computed_airspeed")
        add(f"adc{n}_altitude_ft", NUMBER, f"ADC {n} baro-corrected altitude, ft",
            f"{src}.baro_corrected_altitude")
        add(f"adc{n}_fault", BOOL, f"ADC {n} computer failure, or its bus lost (monitored)",
            f"{src}.adc_discrete.computer_fail | derived")
        add(f"adc{n}_probe_heat_fault", BOOL, f"ADC {n} probe heat fault", f"{src}.adc_discrete.heater_fault")
    add("cas_kt", NUMBER, "computed airspeed, kt: the first valid of ADC 1, 3, 2 (captain's side first)",
        "air_data.computed_airspeed")
    add("vmo_kt", NUMBER, "VMO/MMO whichever is lower, as a CAS, kt", "air_data.max_allowable_airspeed")
    add("radio_height_ft", NUMBER, "radio height, ft (None above 2,500 ft)", "radio_altitude.radio_height")

    # ---------------------------------------------------------------- inertial
    for u in IRS_UNITS:
        src = f"inertial[irs_{u}].irs_discrete"
        add(f"irs_{u}_fault", BOOL, f"IRS {u.upper()}: IRU fault, or its bus lost (monitored)",
            f"{src}.iru_fault | derived")
        add(f"irs_{u}_align_fault", BOOL, f"IRS {u.upper()}: alignment fault", f"{src}.align_fault")
        add(f"irs_{u}_att_mode", BOOL, f"IRS {u.upper()} in ATT (attitude only, no navigation)", f"{src}.att_mode")
        add(f"irs_{u}_nav_mode", BOOL, f"IRS {u.upper()} in NAV", f"{src}.nav_mode")
        add(f"irs_{u}_align_mode", BOOL, f"IRS {u.upper()} aligning", f"{src}.align_mode")
        add(f"irs_{u}_motion", BOOL, f"IRS {u.upper()}: excessive motion during alignment",
            f"{src}.excessive_motion")
    add("pitch_deg", NUMBER, "pitch attitude, deg: the first valid of IRS L, C, R", "inertial.pitch_angle")

    # ---------------------------------------------------------------- autoflight
    for u in FCC_UNITS:
        src = f"autoflight[fcc_{u}].fcc_status"
        add(f"fcc_{u}_valid", BOOL, f"FCC {u.upper()} asserts channel_valid", f"{src}.channel_valid")
        add(f"fcc_{u}_isolated", BOOL, f"FCC {u.upper()} isolated by another valid channel's monitor",
            f"autoflight[*].fcc_status.isolated_{u}")
        add(f"fcc_{u}_fault", BOOL, f"FCC {u.upper()}: its bus is lost (monitored)", "derived")
    add("ap_engaged", BOOL, "an autopilot channel is engaged", "autoflight.fma.autopilot_engaged")
    add("ap_disconnect_warning", BOOL, "a valid FCC asserts the autopilot disconnect warning",
        "autoflight.fma.autopilot_disconnect_warning")
    add("ap_lateral_mode", NUMBER, "roll mode of the first valid FCC (fcc_node.modes.Lateral)",
        "autoflight.fma.lateral_mode", 0, 15, True)
    add("ap_vertical_mode", NUMBER, "pitch mode of the first valid FCC (fcc_node.modes.Vertical)",
        "autoflight.fma.vertical_mode", 0, 15, True)
    add("autothrottle_mode", NUMBER, "autothrottle mode of the first valid FCC (0 off)",
        "autoflight.fma.autothrottle_mode", 0, 7, True)
    add("autothrottle_disconnected", BOOL,
        "the autothrottle went from a mode to off in flight and has not been engaged again", "derived")
    add("autoland_status", NUMBER, "0 none, 1 NO AUTOLAND, 2 LAND 2, 3 LAND 3 (first valid FCC)",
        "autoflight.fma.autoland_status", 0, 3, True)
    add("toga_mode", BOOL, "TO/GA roll or pitch mode engaged", "autoflight.fma")

    # ---------------------------------------------------------------- FMC
    for u in FMC_UNITS:
        add(f"fmc_{u}_fault", BOOL, f"FMC {u.upper()}: status word invalid (failure warning) or bus lost "
            "(monitored)", f"guidance[fmc_{u}].fmc_status | derived")
        add(f"fmc_{u}_master", BOOL, f"FMC {u.upper()} says it is the master", f"guidance[fmc_{u}].fmc_status.master")
    add("fmc_master_count", NUMBER, "valid FMCs that say they are the master", "derived", 0, 2, True)
    add("v1_kt", NUMBER, "decision speed from the master FMC, kt", "guidance.v1")
    add("fmc_fuel_kg", NUMBER, "FMC fuel: its gross weight minus its zero fuel weight, kg",
        "guidance.gross_weight - guidance.zero_fuel_weight")

    # ---------------------------------------------------------------- configuration
    add("on_ground", BOOL, "weight on wheels (LGCIU)", "gear.gear_status.weight_on_wheels")
    add("gear_down_locked", BOOL, "nose and main gear down and locked", "gear.gear_status")
    add("gear_lever_down", BOOL, "gear lever DOWN", "gear.gear_status.lever_down")
    add("flap_lever", NUMBER, "flap lever detent index (0 = UP)", "flaps.flap_lever.lever_position", 0, 7, True)
    add("flaps_takeoff", BOOL, "flap lever in a take-off detent of the type and the flaps not in transit",
        "derived (flaps.flap_lever + aircraft take-off detents)")
    add("flaps_landing", BOOL, "flap lever in a landing detent", "flaps.flap_lever.landing_configuration")
    add("v1_passed", BOOL, "CAS at or above V1; if CAS or V1 is invalid: pitch above 5 deg (AMM)", "derived")
    add("park_brake_set", BOOL, "parking brake set", "none yet (the brake handle is not on a bus)")
    add("speedbrake_armed", BOOL, "speedbrake lever ARMED", "none yet (the speedbrake lever is not on a bus)")

    # ---------------------------------------------------------------- fuel (FCMC: being built)
    for n in FCMC_UNITS:
        add(f"fcmc{n}_fault", BOOL, f"FCMC {n} reports a fault, or its bus lost (monitored)",
            f"fuel[fcmc_{n}].fcmc_status.fault | derived")
    add("fuel_on_board_kg", NUMBER, "fuel on board (FCMC totalizer), kg", "fuel.fuel_on_board")
    for n in ENGINES:
        add(f"fuel_main{n}_kg", NUMBER, f"main tank {n} quantity, kg", "none yet (FCMC tank labels)")
        add(f"fuel_press_eng{n}_low", BOOL, f"engine {n} suction feed: both its main pumps low, crossfeed closed",
            "fuel.fuel_alerts.press_eng")
    add("xfeed_config_fault", BOOL, "crossfeed valves against the schedule (FCMC)", "fuel.fuel_alerts.xfeed_config")
    for name, meaning in (("fcmc_qty_low", "FUEL QTY LOW"), ("fcmc_imbal_a", "the schedule's first imbalance (747: 1-4)"),
                          ("fcmc_imbal_b", "the second imbalance (747: 2-3)"), ("fcmc_imbal_c", "the third imbalance"),
                          ("fcmc_xfeed_config", "X FEED CONFIG"), ("fcmc_fuel_leak", "FUEL LEAK (leak monitor)"),
                          ("fcmc_jett_sys", "FUEL JETT SYS"), ("fcmc_low_level", "a low-level float switch dry"),
                          ("fcmc_pump_disagree", "a pump against its command"),
                          ("fcmc_valve_disagree", "a valve against its command")):
        add(name, BOOL, f"FCMC fuel alert: {meaning}", "fuel.fuel_alerts")
    add("fuel_used_kg", NUMBER, "fuel burnt since the first engine start (integrated EEC fuel flows), kg",
        "derived")
    add("fuel_at_start_kg", NUMBER, "fuel on board at the first engine start, kg", "derived")

    # ---------------------------------------------------------------- GPWS (being built)
    add("gpws_fault", BOOL, "GPWS reports a fault, or its bus lost (monitored)", "gpws.gpws_status.fault | derived")
    add("gpws_pull_up", BOOL, "GPWS PULL UP (mode 1/2 or terrain)", "gpws.gpws_discrete.pull_up/terrain_pull_up")
    add("gpws_windshear", BOOL, "GPWS windshear warning", "gpws.gpws_alerts.windshear")

    # ---------------------------------------------------------------- transponder (being built)
    for u in XPDR_UNITS:
        add(f"xpdr_{u}_fault", BOOL, f"transponder {u.upper()} reports a fault, or its bus lost (monitored)",
            f"transponder[xpdr_{'1' if u == 'l' else '2'}].xpdr_status.fault | derived")

    # ---------------------------------------------------------------- alerting's own timers
    add("eicas_time_s", NUMBER, "time since the EICAS powered up, s", "alerting", 0, None)
    add("time_since_rotation_s", NUMBER, "time since rotation (pitch above the rotation pitch on the take-off "
        "roll, or lift-off), s; None before", "alerting", 0, None)
    add("time_since_lift_off_s", NUMBER, "time since the last lift-off, s; None before", "alerting", 0, None)
    add("time_since_touchdown_s", NUMBER, "time since the last touchdown, s; None before", "alerting", 0, None)
    return out


CATALOGUE: dict[str, Signal] = _build()

# a window's own timer: only in inhibit window expressions
WINDOW_SIGNAL = Signal("window_open_s", NUMBER, "time since this inhibit window opened, s", "alerting", 0, None)


def types(extra: tuple[Signal, ...] = ()) -> dict[str, str]:
    out = {s.name: s.kind for s in CATALOGUE.values()}
    out.update({s.name: s.kind for s in extra})
    return out


def ranges(extra: tuple[Signal, ...] = ()) -> dict[str, tuple]:
    sigs = list(CATALOGUE.values()) + list(extra)
    return {s.name: (s.lo, s.hi, s.integer) for s in sigs if s.kind == NUMBER and (s.lo is not None or s.hi is not None)}
