"""FCMC core: the fuel control and monitoring computer on the bus. No rclpy.

Reads the wiring's ``fcmc`` ports: ``fuel_probes`` (the plant's probe channel,
``volume_i``/``density_i``; the older ``tank_i`` masses are still understood), ``engines``
(each EEC's ``fuel_flow``), ``entries`` (the FMC's ``zero_fuel_weight`` and
``zero_fuel_cg``), ``fuel_system`` (the fuel-system interface box ``fsib_1``: pump
pressure, valve position and low-level switches), ``air_data``, ``inertial``, ``flaps``,
``gear`` (the flight's state for the sequence) and ``cross_channel`` (the other FCMC's
status word).

Master and standby: both FCMCs compute everything and always transmit; the ``master`` bit
of ``fcmc_status`` (and of the command words) says which one drives the pumps and valves.
FCMC 1 is master while healthy unless FCMC 2 already is; FCMC 2 takes over when FCMC 1's
status word has been missing, failed or not master for ``TAKEOVER_S`` and keeps the role.
Receivers of FOB, GW and CG (FMC, EICAS) read [fcmc_1, fcmc_2] in order of preference, so
when the master fails they get the standby's words, which never stopped: no gap.

Labels (SI values; the label table converts): fuel_on_board, zero_fuel_weight, gross_weight,
center_of_gravity (fraction of MAC), fuel_warnings (270), fcmc_status (300), fuel_alerts,
fuel_pump_commands, fuel_valve_commands, tank_quantity_1..8, fuel_used, fuel_to_remain,
jettison_time_to_go, zero_fuel_cg. Discrete fields the label table lacks are left out.
"""
from __future__ import annotations

from avionics_bus.a429 import Status
from avionics_bus.runner import Out

from .fuel_management import FcmcInputs, FcmcResult, FlightState, FuelManagement, load_layout, load_schedule

FAILURE_KINDS = {
    "total": "computer failure: every label failure warning, the other FCMC becomes master",
    "jettison": "crew action (747-400): jettison selector armed and nozzles on, to ftr_kg= (fuel to remain); "
                "'for=' ends it (carried on the fault schedule until the flight deck panel exists)",
}
TAKEOVER_S = 1.0       # the standby takes over after the master's status has been bad this long
LABELS = ("fuel_on_board", "zero_fuel_weight", "gross_weight", "center_of_gravity", "fuel_warnings", "fcmc_status",
          "fuel_alerts", "fuel_pump_commands", "fuel_valve_commands", "fuel_used", "fuel_to_remain",
          "jettison_time_to_go", "zero_fuel_cg") + tuple(f"tank_quantity_{i}" for i in range(1, 9))


def _bits(mask, n: int) -> list[bool] | None:
    if mask is None:
        return None
    return [bool(int(mask) >> i & 1) for i in range(n)]


def _mask(flags) -> int:
    return sum(1 << i for i, f in enumerate(flags) if f)


class FcmcCore:
    def __init__(self, unit_name: str, management: FuelManagement, label_fields: dict | None = None):
        self.unit_name = unit_name
        self.side = 2 if unit_name.endswith("2") else 1
        self.fm = management
        self.layout = management.layout
        self.label_fields = label_fields       # label -> set of field names the table has (None: all)
        self.failures: dict[str, object] = {}
        self.master = False
        self._other_bad_since: float | None = None
        self.t = 0.0
        self.result: FcmcResult | None = None

    # ------------------------------------------------------------------ failures
    def apply_failure(self, f) -> None:
        if f.kind not in FAILURE_KINDS:
            raise ValueError(f"{self.unit_name}: unknown failure {f.kind!r} (known: {', '.join(FAILURE_KINDS)})")
        self.failures[f.kind] = f
        if f.kind == "jettison":
            self.fm.select_jettison(float(f.params.get("ftr_kg", 0.0)))
        if f.kind == "total":
            self.master = False

    def clear_failure(self, f) -> None:
        self.failures.pop(f.kind, None)
        if f.kind == "jettison":
            self.fm.cancel_jettison()

    def status(self) -> dict:
        r = self.result
        return {"master": self.master, "fob_kg": None if r is None or r.fob_kg is None else round(r.fob_kg),
                "leak_discrepancy_kg": None if r is None else round(r.leak.discrepancy_kg),
                "failures": ",".join(sorted(self.failures))}

    # ------------------------------------------------------------------ inputs
    @staticmethod
    def _value(inputs, port: str, label: str):
        if port not in inputs:
            return None
        try:
            return inputs[port].value(label)
        except KeyError:
            return None

    def read_inputs(self, inputs) -> tuple[FcmcInputs, dict | None]:
        lay = self.layout
        n, npmp, nv = len(lay.tanks), len(lay.pumps), len(lay.valves)
        inp = FcmcInputs()
        ch = inputs["fuel_probes"].as_dict() if "fuel_probes" in inputs else None
        if ch:
            if "volume_1" in ch:
                inp.probe_volume_m3 = [ch.get(f"volume_{i + 1}") for i in range(n)]
                inp.probe_density = [ch.get(f"density_{i + 1}", 0.0) for i in range(n)]
            elif "tank_1" in ch:
                inp.probe_mass_kg = [ch.get(f"tank_{i + 1}") for i in range(n)]
        if "engines" in inputs:
            inp.fuel_flow_kg_s = [v.value("fuel_flow") for v in inputs["engines"]]
        inp.zfw_kg = self._value(inputs, "entries", "zero_fuel_weight")
        inp.zfw_cg_mac = self._value(inputs, "entries", "zero_fuel_cg")
        lp = self._value(inputs, "fuel_system", "fuel_pump_pressure")
        vo = self._value(inputs, "fuel_system", "fuel_valves_open")
        vc = self._value(inputs, "fuel_system", "fuel_valves_closed")
        dry = self._value(inputs, "fuel_system", "fuel_low_level")
        inp.pump_low_pressure = _bits(lp.get("low_pressure"), npmp) if lp is not None else None
        inp.valve_open = _bits(vo.get("open"), nv) if vo is not None else None
        inp.valve_closed = _bits(vc.get("closed"), nv) if vc is not None else None
        inp.low_level_dry = _bits(dry.get("dry"), n) if dry is not None else None
        gear = self._value(inputs, "gear", "gear_status")
        inp.flight = FlightState(
            on_ground=None if gear is None else bool(gear.get("weight_on_wheels")),
            flap_deg=self._value(inputs, "flaps", "flap_angle"),
            pressure_altitude_m=self._value(inputs, "air_data", "pressure_altitude"),
            pitch_rad=self._value(inputs, "inertial", "pitch_angle"))
        other = self._value(inputs, "cross_channel", "fcmc_status")
        return inp, other

    # ------------------------------------------------------------------ master / standby
    def _decide_master(self, other: dict | None, dt: float) -> None:
        healthy = "total" not in self.failures
        other_master = other is not None and bool(other.get("master")) and not other.get("fault")
        if not healthy:
            self.master = False
            return
        if self.side == 1:
            self.master = not other_master
            return
        if self.master:
            return
        if other_master:
            self._other_bad_since = None
            return
        if self._other_bad_since is None:
            self._other_bad_since = self.t
        if self.t - self._other_bad_since >= TAKEOVER_S - 1e-9:
            self.master = True

    # ------------------------------------------------------------------ the step
    def _fit(self, label: str, fields: dict) -> dict:
        have = None if self.label_fields is None else self.label_fields.get(label)
        return fields if have is None else {k: v for k, v in fields.items() if k in have}

    def step(self, inputs, dt: float):
        self.t += dt
        inp, other = self.read_inputs(inputs)
        if "total" in self.failures:
            self.master = False
            return {name: Out(None, Status.FAILURE_WARNING) for name in LABELS}
        self._decide_master(other, dt)
        r = self.result = self.fm.step(dt, inp)
        lay = self.layout
        al = r.alerts
        pm, vm = r.commands.masks(lay)
        tanks = r.tank_kg
        n = len(lay.tanks)
        feeds = [any(p.feeds == e.name and p.name in r.commands.pumps_on for p in lay.pumps) for e in lay.engines]
        imb = list(al.imbalance.values()) + [False] * 3
        empty = [tanks is not None and tanks[i] <= 0.005 * lay.tanks[i].capacity_m3 * lay.density_kg_m3
                 for i in range(n)]
        low = al.low_level
        watched = {lay.tank_index[n] for n in self.fm.schedule.alerts.qty_low_tanks}
        feed_tanks = [lay.tank_index[e.tank] for e in lay.engines]
        def low_of(engines):
            return int(any(low[feed_tanks[e]] for e in engines if e < len(feed_tanks))) if low else 0
        out = {
            "fuel_on_board": r.fob_kg,
            "zero_fuel_weight": r.zfw_kg,
            "gross_weight": r.gross_weight_kg,
            "center_of_gravity": r.cg_mac,
            "fuel_warnings": self._fit("fuel_warnings", {
                "fob_unusable": int(r.fob_kg is None),
                "tank_unusable": (_mask([True] * n) if tanks is None else 0) & 0x7F,
                "tank_empty": _mask(empty[:7]),
                "inner_12_low": low_of((0, 1)), "inner_34_low": low_of((2, 3)),
                "all_inners_low": int(low_of((0, 1)) and low_of((2, 3)))}),
            "fcmc_status": self._fit("fcmc_status", {
                "imbalance": int(al.any_imbalance),
                "fault": int(any(al.pump_disagree) or any(al.valve_disagree)),
                "transfer_active": int(r.transfer_active), "pumps_on": _mask(feeds[:4]),
                "master": int(self.master), "jettison_active": int(r.jettison_active),
                "cg_control": int(r.cg_control_active), "leak_monitor": int(r.leak.armed)}),
            "fuel_alerts": self._fit("fuel_alerts", {
                "qty_low": int(al.qty_low), "imbalance_a": int(imb[0]), "imbalance_b": int(imb[1]),
                "imbalance_c": int(imb[2]), "press_eng": _mask(al.press_eng[:4]), "xfeed_config": int(al.xfeed_config),
                "leak": int(al.leak), "pump_disagree": int(any(al.pump_disagree)),
                "valve_disagree": int(any(al.valve_disagree)), "tank_to_engine": int(al.tank_to_engine),
                "low_center": int(al.low_center), "jettison_system": int(al.jettison_system),
                "res_xfr": int(al.reserve_transfer), "low_level": int(any(low[i] for i in watched))}),
            "fuel_pump_commands": self._fit("fuel_pump_commands", {"master": int(self.master), "on": pm}),
            "fuel_valve_commands": self._fit("fuel_valve_commands", {"master": int(self.master), "open": vm}),
            "fuel_used": sum(r.fuel_used_kg),
            "fuel_to_remain": r.fuel_to_remain_kg,
            "jettison_time_to_go": r.jettison_time_to_go_s,
            "zero_fuel_cg": inp.zfw_cg_mac if inp.zfw_cg_mac is not None else self.fm.schedule.zfw_cg_default_mac,
        }
        for i in range(8):
            out[f"tank_quantity_{i + 1}"] = tanks[i] if tanks is not None and i < n else None
        return out


def make_core(unit_name: str, params) -> FcmcCore:
    """The FCMC ``unit_name`` (fcmc_1 master, fcmc_2 standby) for ``params.aircraft``."""
    aircraft = getattr(params, "aircraft", "b744")
    layout = load_layout(aircraft)
    fm = FuelManagement(layout, load_schedule(aircraft, layout))
    return FcmcCore(unit_name, fm, _label_fields())


def _label_fields() -> dict | None:
    """Discrete fields the label table has for the FCMC's words (None if the table is not there)."""
    try:
        from avionics_bus.config import load_wiring

        labels = load_wiring().labels
    except Exception:  # noqa: BLE001 - no workspace: emit every field
        return None
    out = {}
    for name in ("fuel_warnings", "fcmc_status", "fuel_alerts", "fuel_pump_commands", "fuel_valve_commands"):
        try:
            out[name] = set(labels.get("fcmc", name).fields)
        except KeyError:
            out[name] = set()
    return out


