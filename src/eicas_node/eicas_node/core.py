"""EICAS core: the engine indication and crew alerting system of the 747-400 (thesis
2.5.2.2: main and auxiliary EICAS screens and the master WARNING / CAUTION lights),
as a pure core for the lock-step runner.

Per step (every 100 ms):
1. read the wiring's ``eicas`` ports (engines ``eec_1..4``, inertial, air_data,
   autoflight, guidance, radio_altitude, gpws, fuel, transponder, flaps, gear) through
   the runner's views, SI values or field dicts, None when invalid or missing; a port or
   label the wiring does not (yet) give reads as None;
2. turn them into the catalogue's signals (:mod:`eicas_node.signals`, cockpit units),
   including each monitored unit's fault (its own fault flag, or its status word
   missing, stale or not NORMAL);
3. colour the engine values (:mod:`eicas_node.engines`) and add the colours as signals;
4. run the alerting (:mod:`eicas_node.alerting`) on the alert table
   (``ros2_ws/config/alerts.yaml``);
5. return the outputs: the page being shown as one word per line (message number, level,
   line), the status word (master lights, aural, page, recall, STATUS cue, red boxes),
   the STATUS / maintenance entries round-robin, the engine values with their colour in
   the pad bits, and the two summary words of labels 300/301 (``labels.csv``, equipment
   ``eicas``).

Monitored units: a unit whose bus silence means a failure. ``make_core`` monitors the
sources of the eicas ports that run in this build (their package is built, or the plant
hosts them); a unit not built yet (GPWS, FCMC, XPDR today) is not monitored, so its
messages stay quiet until it exists.

Crew controls (CANC, RCL, the master lights) are :meth:`EicasCore.press` until a
glareshield panel is on a bus.

Failures (``FAILURE_KINDS``): ``total`` (every label failure warning), ``frozen_display``
(the outputs repeat their last words, SSM normal: the dangerous one), ``alerting_fail``
(the page, status and summary words go failure warning; the engine values go on),
``aural_fail`` (no aural reaches the crew).
"""
from __future__ import annotations

from avionics_bus.a429 import Status
from avionics_bus.runner import Out
from avionics_bus.units import DEG, FT, KT, UNITS

from .alert_table import AlertTable
from .alerting import BUTTONS, Alerting
from .engines import EngineIndication, EngineLimits
from .signals import ADC_UNITS, ENGINE_PARAMS, ENGINES, FCC_UNITS, FCMC_UNITS, FMC_UNITS, IRS_UNITS

__all__ = ["EicasCore", "make_core", "FAILURE_KINDS", "LABELS", "ENGINE_LABELS", "LINE_LABELS", "KNOWN_SOURCES",
           "aircraft_data", "monitored_sources"]

FAILURE_KINDS = {
    "total": "computer failure: every label failure warning",
    "frozen_display": "the outputs freeze at their last words (SSM normal); the alerting runs on inside",
    "alerting_fail": "the crew alerting fails: page, status and summary words failure warning; engine values go on",
    "aural_fail": "no aural reaches the crew (the aural field stays 0)",
}
FAILURE_PARAMS: dict = {}   # no kind takes parameters (but for=)

PSI = UNITS["psi"][0]         # Pa per psi
QT = UNITS["qt"][0]           # m3 per US quart
V1_PITCH_DEG = 5.0            # AMM via reference: pitch > 5 deg stands for V1 when CAS or V1 is invalid
LINES_MAX = 11

LINE_LABELS = tuple(f"eicas_line_{i}" for i in range(1, LINES_MAX + 1))
# engine label stem -> (ENGINE_PARAMS key, SI -> display factor, offset) for the bus values
ENGINE_LABELS = {"n1": "n1_pct", "n2": "n2_pct", "egt": "egt_c", "ff": "ff_kg_h", "oil_press": "oil_press_psi",
                 "oil_temp": "oil_temp_c", "oil_qty": "oil_qty_qt"}
LABELS = (("eicas_warnings", "eicas_cautions", "eicas_status", "eicas_status_entry", "eicas_status_time")
          + LINE_LABELS + tuple(f"eicas_{stem}_{n}" for stem in ENGINE_LABELS for n in ENGINES))
STATUS_ENTRIES_MAX = 31
KNOWN_SOURCES = ([f"eec_{n}" for n in ENGINES] + [f"irs_{u}" for u in IRS_UNITS] + [f"adc_{n}" for n in ADC_UNITS]
                 + [f"fcc_{u}" for u in FCC_UNITS] + [f"fmc_{u}" for u in FMC_UNITS]
                 + [f"fcmc_{n}" for n in FCMC_UNITS] + ["gpws", "xpdr_1", "xpdr_2"])
DEFAULT_MONITORED = frozenset(s for s in KNOWN_SOURCES if s.split("_")[0] in ("eec", "irs", "adc", "fcc", "fmc"))

# the summary words (labels 300/301): field -> message ids (per-unit fields: one bit per unit)
SUMMARY_WARNINGS = {"engine_fire": [f"FIRE_ENG_{n}" for n in ENGINES], "autopilot_disconnect": ["AUTOPILOT_DISC"],
                    "config_warning": ["CONFIG_FLAPS", "CONFIG_GEAR_FLAPS", "CONFIG_GEAR_LEVER"],
                    "gpws_warning": ["PULL_UP", "WINDSHEAR"]}
SUMMARY_CAUTIONS = {"engine_fail": [f"ENG_{n}_FAIL" for n in ENGINES], "irs_fault": ["IRS_L", "IRS_C", "IRS_R"],
                    "adc_fault": ["ADC_1", "ADC_2", "ADC_3"],
                    "fcc_fault": [["FCC_L_FAIL", "FCC_L_ISOLATED"], ["FCC_C_FAIL", "FCC_C_ISOLATED"],
                                  ["FCC_R_FAIL", "FCC_R_ISOLATED"]],
                    "fmc_fault": ["FMC_LEFT", "FMC_RIGHT"], "fuel_low": ["FUEL_QTY_LOW"]}


# ---------------------------------------------------------------------- port access
def _port(inputs, name):
    return inputs[name] if name in inputs else None


# signals from the FCMC's fuel_alerts word (signals.py): signal -> field
FCMC_ALERT_SIGNALS = {"fcmc_qty_low": "qty_low", "fcmc_imbal_a": "imbalance_a", "fcmc_imbal_b": "imbalance_b",
                      "fcmc_imbal_c": "imbalance_c", "fcmc_xfeed_config": "xfeed_config", "fcmc_fuel_leak": "leak",
                      "fcmc_jett_sys": "jettison_system", "fcmc_low_level": "low_level",
                      "fcmc_pump_disagree": "pump_disagree", "fcmc_valve_disagree": "valve_disagree"}


def _source(view, source):
    """One source's view of a port (``select: each`` or ``best``), or None."""
    if view is None:
        return None
    try:
        return view[source] if hasattr(view, "items") else view.for_source(source)
    except KeyError:
        return None


def _reading(view, label):
    if view is None:
        return None
    try:
        return view[label]
    except KeyError:
        return None       # the port does not read this label (wiring not extended yet)


def _value(view, label):
    r = _reading(view, label)
    return None if r is None else r.value


def _field(fields, name):
    if fields is None:
        return None
    v = fields.get(name)
    return None if v is None else bool(v)


def _scaled(v, factor, offset=0.0):
    return None if v is None else v * factor + offset


def _median(values):
    vals = sorted(v for v in values if v is not None)
    if not vals:
        return None
    mid = len(vals) // 2
    return vals[mid] if len(vals) % 2 else 0.5 * (vals[mid - 1] + vals[mid])


class EicasCore:
    """The EICAS of one aircraft: ``step(inputs, dt) -> outputs`` for the runner."""

    def __init__(self, unit_name: str = "eicas", table: AlertTable | None = None,
                 limits: EngineLimits | None = None, takeoff_flap_detents=(3, 4),
                 monitored=DEFAULT_MONITORED):
        self.unit_name = unit_name
        self.table = table or AlertTable.load()
        self.limits = limits or aircraft_data("b744")[0]
        self.takeoff_flap_detents = frozenset(int(d) for d in takeoff_flap_detents)
        self.monitored = frozenset(monitored)
        self.alerting = Alerting(self.table)
        self.engines = EngineIndication(self.limits)
        self.failures: dict[str, object] = {}
        self.t = 0.0
        self.steps = 0
        self.signals: dict = {}
        self.si_values: list[dict] = [{} for _ in ENGINES]
        self.colours: list[dict] = [{} for _ in ENGINES]
        self._last_out: dict | None = None
        self._prev_at_mode = None
        self._at_disconnected = False
        self._fuel_used_kg = 0.0
        self._fuel_started = False
        self._fuel_at_start: float | None = None
        self._status_index = 0

    # ------------------------------------------------------------ failures and crew
    def apply_failure(self, f) -> None:
        if f.kind not in FAILURE_KINDS:
            raise KeyError(f"{self.unit_name}: no failure kind {f.kind!r}; kinds: {', '.join(FAILURE_KINDS)}")
        self.failures[f.kind] = f

    def clear_failure(self, f) -> None:
        self.failures.pop(f.kind, None)

    def press(self, button: str) -> None:
        """CANC, RCL or a master light, at the time of the last step."""
        if button not in BUTTONS:
            raise ValueError(f"no button {button!r}; buttons: {', '.join(BUTTONS)}")
        self.alerting.press(button, self.t)
        if button == "canc":
            self.engines.cancel()

    # ------------------------------------------------------------ step
    def step(self, inputs, dt: float):
        self.t = inputs.time_s
        self.steps += 1
        sig = self.read_signals(inputs, dt)
        self.step_signals(sig, self.t)
        if "total" in self.failures:
            return {name: Out(None, Status.FAILURE_WARNING) for name in LABELS}
        out = self.outputs()
        if "frozen_display" in self.failures:
            if self._last_out is None:
                self._last_out = out
            return self._last_out
        self._last_out = out
        return out

    def step_signals(self, sig: dict, t: float) -> None:
        """Colours and alerting from signals already read (what :meth:`step` does after reading)."""
        self.t = t
        values = [{p: sig.get(f"eng{n}_{p}") for p in ENGINE_PARAMS} for n in ENGINES]
        states = [{"running": sig.get(f"eng{n}_running"), "starting": sig.get(f"eng{n}_starting")} for n in ENGINES]
        self.colours = self.engines.update(values, states, sig.get("toga_mode"), t)
        for n, colours in zip(ENGINES, self.colours):
            for p, c in colours.items():
                sig[f"eng{n}_{p.rsplit('_', 1)[0]}_colour"] = c
        sig.setdefault("takeoff_thrust_n1_pct", self.limits.takeoff_thrust_n1_pct)
        self.signals = sig
        self.alerting.step(sig, t)

    # ------------------------------------------------------------ signals
    def _lost(self, unit: str, reading) -> bool | None:
        """A monitored unit whose status word is not NORMAL is lost; an unmonitored one is unknown."""
        if unit not in self.monitored:
            return None
        return reading is None or not reading.ok

    def read_signals(self, inputs, dt: float) -> dict:
        s: dict = {"takeoff_thrust_n1_pct": self.limits.takeoff_thrust_n1_pct}
        self._engines(inputs, s, dt)
        self._air_data(inputs, s)
        self._inertial(inputs, s)
        self._autoflight(inputs, s)
        self._guidance(inputs, s)
        self._configuration(inputs, s)
        self._fuel(inputs, s)
        self._gpws_xpdr(inputs, s)
        return s

    def _engines(self, inputs, s: dict, dt: float) -> None:
        port = _port(inputs, "engines")
        run = []
        starting_any = None
        ff_total = 0.0
        for n in ENGINES:
            unit = f"eec_{n}"
            v = _source(port, unit)
            n1, n2 = _value(v, "n1_actual"), _value(v, "n2_actual")
            egt, ff = _value(v, "exhaust_gas_temperature"), _value(v, "fuel_flow")
            op, ot, oq = _value(v, "oil_pressure"), _value(v, "oil_temperature"), _value(v, "oil_quantity")
            self.si_values[n - 1] = {"n1": n1, "n2": n2, "egt": egt, "ff": ff, "oil_press": op, "oil_temp": ot,
                                     "oil_qty": oq}
            s[f"eng{n}_n1_pct"] = _scaled(n1, 100.0)
            s[f"eng{n}_n2_pct"] = _scaled(n2, 100.0)
            s[f"eng{n}_egt_c"] = _scaled(egt, 1.0, -273.15)
            s[f"eng{n}_ff_kg_h"] = _scaled(ff, 3600.0)
            s[f"eng{n}_oil_press_psi"] = _scaled(op, 1.0 / PSI)
            s[f"eng{n}_oil_temp_c"] = _scaled(ot, 1.0, -273.15)
            s[f"eng{n}_oil_qty_qt"] = _scaled(oq, 1.0 / QT)
            s[f"eng{n}_vib_units"] = None
            r = _reading(v, "eec_status")
            st = r.value if r is not None and r.ok else None
            for key in ("running", "starting", "flameout", "fire", "reverser_deployed"):
                s[f"eng{n}_{key}"] = _field(st, key)
            r1 = _reading(v, "n1_actual")
            s[f"eng{n}_n1_fail"] = None if st is None or r1 is None else r1.status in (
                Status.FAILURE_WARNING, Status.NO_COMPUTED_DATA)
            lost = self._lost(unit, r)
            fault = _field(st, "fault")
            s[f"eng{n}_eec_fault"] = True if (lost or fault) else (None if lost is None and fault is None else False)
            if st is None:
                s[f"eng{n}_fuel_cutoff"] = None
            else:
                cutoff = not any(st.get(k) for k in ("running", "starting", "flameout", "fire"))
                s[f"eng{n}_fuel_cutoff"] = cutoff
                run.append(not cutoff)
                starting_any = bool(starting_any) or bool(st.get("starting"))
            if ff is not None:
                ff_total += ff
            if st is not None and (st.get("running") or st.get("starting")):
                self._fuel_started = True
        s["eng_run_count"] = sum(run) if run else None
        s["eng_starting_any"] = starting_any
        if self._fuel_started:
            self._fuel_used_kg += ff_total * dt
        s["fuel_used_kg"] = self._fuel_used_kg if self._fuel_started else None

    def _air_data(self, inputs, s: dict) -> None:
        port = _port(inputs, "air_data")
        cas = {}
        vmo = {}
        for n in ADC_UNITS:
            unit = f"adc_{n}"
            v = _source(port, unit)
            c = _value(v, "computed_airspeed")
            cas[n] = _scaled(c, 1.0 / KT)
            vmo[n] = _scaled(_value(v, "max_allowable_airspeed"), 1.0 / KT)
            s[f"adc{n}_cas_kt"] = cas[n]
            s[f"adc{n}_altitude_ft"] = _scaled(_value(v, "baro_corrected_altitude"), 1.0 / FT)
            r = _reading(v, "adc_discrete")
            d = r.value if r is not None and r.ok else None
            lost = self._lost(unit, r)
            fail = _field(d, "computer_fail")
            s[f"adc{n}_fault"] = True if (lost or fail) else (None if lost is None and fail is None else False)
            s[f"adc{n}_probe_heat_fault"] = _field(d, "heater_fault")
        order = (1, 3, 2)   # the captain's side first
        s["cas_kt"] = next((cas[n] for n in order if cas[n] is not None), None)
        s["vmo_kt"] = next((vmo[n] for n in order if vmo[n] is not None), None)
        ra = _value(_port(inputs, "radio_altitude"), "radio_height")
        s["radio_height_ft"] = _scaled(ra, 1.0 / FT)

    def _inertial(self, inputs, s: dict) -> None:
        port = _port(inputs, "inertial")
        pitch = None
        for u in IRS_UNITS:
            unit = f"irs_{u}"
            v = _source(port, unit)
            r = _reading(v, "irs_discrete")
            d = r.value if r is not None and r.ok else None
            lost = self._lost(unit, r)
            fault = _field(d, "iru_fault")
            s[f"irs_{u}_fault"] = True if (lost or fault) else (None if lost is None and fault is None else False)
            s[f"irs_{u}_align_fault"] = _field(d, "align_fault")
            s[f"irs_{u}_att_mode"] = _field(d, "att_mode")
            s[f"irs_{u}_nav_mode"] = _field(d, "nav_mode")
            s[f"irs_{u}_align_mode"] = _field(d, "align_mode")
            s[f"irs_{u}_motion"] = _field(d, "excessive_motion")
            if pitch is None:
                pitch = _value(v, "pitch_angle")
        s["pitch_deg"] = _scaled(pitch, 1.0 / DEG)

    def _autoflight(self, inputs, s: dict) -> None:
        port = _port(inputs, "autoflight")
        status, fmas, levers = {}, {}, {n: [] for n in ENGINES}
        for u in FCC_UNITS:
            unit = f"fcc_{u}"
            v = _source(port, unit)
            r = _reading(v, "fcc_status")
            status[u] = r.value if r is not None and r.ok else None
            fmas[u] = _value(v, "fma")
            s[f"fcc_{u}_valid"] = _field(status[u], "channel_valid")
            s[f"fcc_{u}_fault"] = self._lost(unit, r)
            if status[u] is not None and status[u].get("channel_valid"):
                for n in ENGINES:
                    levers[n].append(_value(v, f"thrust_lever_{n}"))
        for u in FCC_UNITS:
            others = [status[o] for o in FCC_UNITS if o != u and status[o] is not None and status[o].get("channel_valid")]
            s[f"fcc_{u}_isolated"] = any(o.get(f"isolated_{u}") for o in others) if others else None
        for n in ENGINES:
            s[f"eng{n}_lever_pct"] = _scaled(_median(levers[n]), 100.0)
        valid = [fmas[u] for u in FCC_UNITS if fmas[u] is not None and status[u] is not None
                 and status[u].get("channel_valid")]
        any_fma = [f for f in fmas.values() if f is not None]
        fma = valid[0] if valid else (any_fma[0] if any_fma else None)
        s["ap_engaged"] = any(bool(f.get("autopilot_engaged")) for f in valid) if valid else (
            False if any_fma else None)
        s["ap_disconnect_warning"] = any(bool(f.get("autopilot_disconnect_warning")) for f in any_fma) if any_fma else None
        for key, name in (("lateral_mode", "ap_lateral_mode"), ("vertical_mode", "ap_vertical_mode"),
                          ("autothrottle_mode", "autothrottle_mode"), ("autoland_status", "autoland_status")):
            s[name] = None if fma is None else fma.get(key)
        s["toga_mode"] = None if fma is None else (fma.get("lateral_mode") == 1 or fma.get("vertical_mode") == 1)
        at = s["autothrottle_mode"] if valid else None
        on_ground = self._on_ground(inputs)
        if at:                                  # engaged in some mode
            self._at_disconnected = False
        elif self._prev_at_mode and on_ground is False:
            self._at_disconnected = True        # from a mode to off (or every FCC lost) in flight
        self._prev_at_mode = at
        s["autothrottle_disconnected"] = self._at_disconnected

    def _on_ground(self, inputs):
        g = _value(_port(inputs, "gear"), "gear_status")
        return None if g is None else bool(g.get("weight_on_wheels"))

    def _guidance(self, inputs, s: dict) -> None:
        port = _port(inputs, "guidance")
        valid = []                        # (view, is master) of each FMC with a valid status word
        for u in FMC_UNITS:
            unit = f"fmc_{u}"
            v = _source(port, unit)
            r = _reading(v, "fmc_status")
            st = r.value if r is not None and r.ok else None
            s[f"fmc_{u}_fault"] = self._lost(unit, r)
            s[f"fmc_{u}_master"] = _field(st, "master")
            if st is not None:
                valid.append((v, bool(st.get("master"))))
        monitored = any(f"fmc_{u}" in self.monitored for u in FMC_UNITS)
        s["fmc_master_count"] = sum(m for _, m in valid) if (valid or monitored) else None
        # V1 and the FMC fuel from the master, else from any valid FMC
        chosen = next((v for v, m in valid if m), valid[0][0] if valid else None)
        s["v1_kt"] = _scaled(_value(chosen, "v1"), 1.0 / KT)
        gw, zfw = _value(chosen, "gross_weight"), _value(chosen, "zero_fuel_weight")
        s["fmc_fuel_kg"] = None if gw is None or zfw is None else gw - zfw

    def _configuration(self, inputs, s: dict) -> None:
        g = _value(_port(inputs, "gear"), "gear_status")
        s["on_ground"] = _field(g, "weight_on_wheels")
        s["gear_down_locked"] = None if g is None else bool(
            g.get("nose_down_locked") and g.get("left_down_locked") and g.get("right_down_locked"))
        s["gear_lever_down"] = _field(g, "lever_down")
        f = _value(_port(inputs, "flaps"), "flap_lever")
        s["flap_lever"] = None if f is None else f.get("lever_position")
        s["flaps_takeoff"] = None if f is None else (
            f.get("lever_position") in self.takeoff_flap_detents and not f.get("in_transit"))
        s["flaps_landing"] = _field(f, "landing_configuration")
        cas, v1, pitch = s.get("cas_kt"), s.get("v1_kt"), s.get("pitch_deg")
        if cas is not None and v1 is not None:
            s["v1_passed"] = cas >= v1
        else:
            s["v1_passed"] = None if pitch is None else pitch > V1_PITCH_DEG
        s["park_brake_set"] = None
        s["speedbrake_armed"] = None

    def _fuel(self, inputs, s: dict) -> None:
        port = _port(inputs, "fuel")
        fob = None
        for n in FCMC_UNITS:
            unit = f"fcmc_{n}"
            v = _source(port, unit)
            r = _reading(v, "fcmc_status")
            st = r.value if r is not None and r.ok else None
            lost = self._lost(unit, r)
            fault = _field(st, "fault")
            s[f"fcmc{n}_fault"] = True if (lost or fault) else (None if lost is None and fault is None else False)
            if fob is None:
                fob = _value(v, "fuel_on_board")
        s["fuel_on_board_kg"] = fob
        alerts = None                             # the master-first FCMC's fuel_alerts word
        for n in FCMC_UNITS:
            r = _reading(_source(port, f"fcmc_{n}"), "fuel_alerts")
            if r is not None and r.ok and r.value is not None:
                alerts = r.value
                break
        press = None if alerts is None else int(alerts.get("press_eng", 0))
        for n in ENGINES:
            s[f"fuel_main{n}_kg"] = None          # tank quantities: not on the EICAS port
            s[f"fuel_press_eng{n}_low"] = None if press is None else bool(press >> (n - 1) & 1)
        for sig, fld in FCMC_ALERT_SIGNALS.items():
            s[sig] = _field(alerts, fld)
        s["xfeed_config_fault"] = s["fcmc_xfeed_config"]
        if self._fuel_started and self._fuel_at_start is None and fob is not None:
            self._fuel_at_start = fob + self._fuel_used_kg
        s["fuel_at_start_kg"] = self._fuel_at_start

    def _gpws_xpdr(self, inputs, s: dict) -> None:
        gp = _port(inputs, "gpws")
        v = _source(gp, "gpws")
        r = _reading(v, "gpws_status")
        st = r.value if r is not None and r.ok else None
        lost = self._lost("gpws", r)
        fault = _field(st, "fault")
        s["gpws_fault"] = True if (lost or fault) else (None if lost is None and fault is None else False)
        d = _value(v, "gpws_discrete")
        s["gpws_pull_up"] = None if d is None else bool(d.get("pull_up") or d.get("terrain_pull_up"))
        s["gpws_windshear"] = _field(_value(v, "gpws_alerts"), "windshear")
        xp = _port(inputs, "transponder")
        for u, unit in (("l", "xpdr_1"), ("r", "xpdr_2")):
            v = _source(xp, unit)
            r = _reading(v, "xpdr_status")
            st = r.value if r is not None and r.ok else None
            lost = self._lost(unit, r)
            fault = _field(st, "fault")
            s[f"xpdr_{u}_fault"] = True if (lost or fault) else (None if lost is None and fault is None else False)

    # ------------------------------------------------------------ outputs
    def outputs(self) -> dict:
        al = self.alerting
        out: dict = {}
        for stem, param in ENGINE_LABELS.items():
            for n in ENGINES:
                v = self.si_values[n - 1].get(stem)
                c = self.colours[n - 1].get(param)
                pad = (c or 0) | (int(self.engines.red_box(n, param)) << 2)
                out[f"eicas_{stem}_{n}"] = None if v is None else Out(v, Status.NORMAL, pad)
        if "alerting_fail" in self.failures:
            fw = Out(None, Status.FAILURE_WARNING)
            for name in ("eicas_warnings", "eicas_cautions", "eicas_status", "eicas_status_entry",
                         "eicas_status_time") + LINE_LABELS:
                out[name] = fw
            return out
        lines = {pl.line: pl for pl in al.page_lines()}
        codes = self.table.level_codes
        for i, name in enumerate(LINE_LABELS, start=1):
            pl = lines.get(i)
            out[name] = ({"message": pl.msg.number, "level": codes[pl.msg.level], "line": i} if pl is not None
                         else {"message": 0, "level": 0, "line": i})
        aural = al.aural if "aural_fail" not in self.failures else None
        boxed = 0
        for n in self.engines.boxed_engines():
            boxed |= 1 << (n - 1)
        cancelled = any(a.cancelled for a in al.active.values())
        out["eicas_status"] = {
            "master_warning": int(al.master_warning), "master_caution": int(al.master_caution),
            "aural": self.table.aurals[aural].code if aural else 0, "page": min(al.page, 7),
            "pages": min(al.page_count(), 7), "recall": int(al.recall), "status_cue": int(al.status_cue),
            "cancelled": int(cancelled), "red_box": boxed}
        out.update(self._summary())
        records = al.maintenance[-STATUS_ENTRIES_MAX:]
        if records:
            k = self._status_index % len(records)
            self._status_index += 1
            rec = records[k]
            out["eicas_status_entry"] = {"index": k, "count": len(records), "message": rec.number}
            out["eicas_status_time"] = Out(float(round(rec.t_on)), Status.NORMAL, int(rec.t_off is None))
        else:
            out["eicas_status_entry"] = {"index": 0, "count": 0, "message": 0}
            out["eicas_status_time"] = None
        return out

    def _summary(self) -> dict:
        active = self.alerting.active
        al = self.alerting

        def bits(groups):
            v = 0
            for i, g in enumerate(groups):
                ids = g if isinstance(g, list) else [g]
                if any(x in active for x in ids):
                    v |= 1 << i
            return v

        w = {k: bits(v) for k, v in SUMMARY_WARNINGS.items()}
        w["master_warning"], w["master_caution"] = int(al.master_warning), int(al.master_caution)
        c = {k: bits(v) for k, v in SUMMARY_CAUTIONS.items()}
        return {"eicas_warnings": w, "eicas_cautions": c}

    # ------------------------------------------------------------ reports
    def status(self) -> dict:
        al = self.alerting
        return {"master_warning": al.master_warning, "master_caution": al.master_caution, "aural": al.aural or "",
                "messages": " / ".join(pl.msg.text for pl in al.page_lines()),
                "failures": ",".join(sorted(self.failures))}


def aircraft_data(aircraft: str) -> tuple[EngineLimits, tuple[int, ...]]:
    """The type's engine limits (the ``engine_indication`` section of its data file) and
    its take-off flap detent indices."""
    from avionics_common.aircraft import load_aircraft

    perf = load_aircraft(aircraft)
    limits = EngineLimits.from_dict(perf.engine_indication, f"{perf.path.name}: engine_indication")
    detents = tuple(sorted(perf.detent(name).index for name in perf.takeoff_detents))
    return limits, detents


def monitored_sources(unit_name: str = "eicas") -> frozenset:
    """The sources of the unit's ports that run in this build: hosted by the plant, or of
    an equipment whose package has a node (the registry's convention)."""
    import importlib.util

    from avionics_bus.config import load_wiring

    wiring = load_wiring()
    unit = wiring.units[unit_name]
    out = set()
    for conn in unit.connections.values():
        for src in conn.sources:
            u = wiring.units.get(src)
            if u is None:
                continue
            eq = u.equipment
            if eq.hosted_by:
                out.add(src)
                continue
            try:
                built = bool(eq.package) and importlib.util.find_spec(f"{eq.package}.node") is not None
            except ModuleNotFoundError:
                built = False
            if built:
                out.add(src)
    return frozenset(out)


def make_core(unit_name: str, params) -> EicasCore:
    """The EICAS of the flight in ``params`` (aircraft type: engine limits, take-off flaps)."""
    limits, detents = aircraft_data(params.aircraft)
    return EicasCore(unit_name, AlertTable.load(), limits, detents, monitored_sources(unit_name))
