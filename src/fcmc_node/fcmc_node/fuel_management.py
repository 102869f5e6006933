"""The fuel control and monitoring computer's logic, without the bus (pure, no rclpy).

:class:`FuelManagement` is one FCMC: each step it takes what its inputs show
(:class:`FcmcInputs`: probe channel, pump pressure switches, valve position switches,
low-level float switches, the engines' fuel flows, the crew's ZFW and ZFW CG, the flight's
state) and gives (:class:`FcmcResult`) quantity per tank and fuel on board, fuel used per
engine, gross weight and CG, the pump and valve commands of the type's feed and transfer
sequence, the alerts, the leak monitor and the jettison state. The type's numbers are data:
the layout (the ``fuel_system:`` section of ``ros2_ws/aircraft/<type>.yaml``) and the
schedule (``schedules/<type>.yaml``).

Quantity: per tank, probe volume x density (its own densitometer when it reads, else the
mean of those that do, else the layout's density), smoothed over ``tank_filter_s``. FOB is
a complementary filter: FOB + fuel used (which only a leak or a jettison changes) is
smoothed over ``fob_filter_s`` and the fuel used taken off again, so FOB has the probes'
noise removed and no lag.

Leak detection (the principle of the Airbus FUEL F.USED/FOB DISAGREE and the Boeing FMC
FUEL DISAGREE, reference fuel.md): the discrepancy D = (FOB + fuel used) at engine start -
(FOB + fuel used) now, which only a leak (or a jettison, when the monitor is off) makes
grow. Its error comes from the FQIS (layout ``sensors``): probe gain s_i and densitometer
bias d_i are fixed per flight, so a tank's mass error changes by (s_i + d_i) dq_i when its
contents change by dq_i (offsets cancel; the filtered noise is a few kg). With sigma =
sqrt(probe_scale_sigma^2 + densitometer_bias_sigma^2) (0.18 % for the project's FQIS) the
error of D after the tanks have moved m_i kg each is at most about sigma sqrt(sum m_i^2)
(1 sigma; m_i is the path the tank's contents have travelled, which bounds |dq_i|). Two
tests, each at k_sigma (5) of that error plus a floor for what the error model leaves out:

* cumulative: D > cumulative_floor_kg + k sigma sqrt(sum m_i^2) [+ k fuel_flow_sigma x used];
* window: the growth of D over the last window_s (10 min) > window_floor_kg + k sigma
  sqrt(sum (m_i over the window)^2). In 10 min a 747-400 in climb moves about 7 t, so the
  window threshold stays near 150 + 5 x 0.0018 x 7,000 = 210 kg: a 60 kg/min leak crosses
  it after about 4 min and, with persistence_s (2 min), raises FUEL LEAK after about 6 min
  wherever in the flight it starts; a slow leak is caught by the cumulative test.

Either held for persistence_s raises FUEL LEAK (latched until on the ground). The monitor
stops (and re-latches its reference so that D carries on from its last value) while a
jettison runs and for settle_s after, and while any fuel flow or the probes are invalid.
"""
from __future__ import annotations

import dataclasses
import math
from bisect import bisect_left
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping, Sequence

import yaml

from avionics_common.fuel_layout import DataReader, FuelCommands, FuelLayout, FuelLayoutError, load_type_layout

__all__ = ["FlightState", "FcmcInputs", "FcmcResult", "Alerts", "FuelManagement", "Schedule", "load_layout",
           "load_schedule", "ScheduleError", "SCHEDULE_DIR"]

FT = 0.3048
SCHEDULE_DIR = Path(__file__).parent / "schedules"


class ScheduleError(FuelLayoutError):
    """A schedule file that does not fit its layout or the logic; names the file and key."""


# ============================================================================ data
def load_layout(aircraft: str) -> FuelLayout:
    """The type's layout: the ``fuel_system:`` section of ``ros2_ws/aircraft/<type>.yaml``."""
    return load_type_layout(aircraft)


@dataclass(frozen=True)
class Imbalance:
    name: str
    a: tuple[str, ...]
    b: tuple[str, ...]
    set_kg: float
    clear_kg: float
    after_tank_to_engine: bool


@dataclass(frozen=True)
class XfeedConfig:
    outboard: tuple[str, ...]
    inboard: tuple[str, ...]
    pairs: tuple[tuple[str, str], ...]
    unequal_kg: float
    persistence_s: float


@dataclass(frozen=True)
class AlertSpec:
    qty_low_tanks: tuple[str, ...]
    qty_low_set_kg: float
    qty_low_clear_kg: float
    imbalances: tuple[Imbalance, ...]
    xfeed_config: XfeedConfig | None
    tank_to_engine_pairs: tuple[tuple[str, str], ...]
    low_level_persistence_s: float
    press_eng_persistence_s: float
    pump_disagree_s: float
    pump_covered_margin_kg: float
    valve_disagree_margin_s: float


@dataclass(frozen=True)
class LeakSpec:
    window_s: float
    window_floor_kg: float
    cumulative_floor_kg: float
    k_sigma: float
    persistence_s: float
    settle_s: float
    sample_s: float
    fuel_flow_sigma: float


@dataclass(frozen=True)
class JettisonSpec:
    rate_kg_s: float
    time_refine_s: float
    main_balance_kg: float
    main_transfer_at_kg: float
    reserve_transfer_at_kg: float
    pump_margin_kg: float
    fob_filter_s: float


@dataclass(frozen=True)
class Schedule:
    type: str
    logic: str
    source: str
    zfw_cg_default_mac: float
    tank_filter_s: float
    fob_filter_s: float
    crew_delay_s: float
    sequence: dict
    jettison: JettisonSpec | None
    alerts: AlertSpec
    leak: LeakSpec
    cg_target_mac: tuple[tuple[float, float], ...] = ()


# what each logic needs in ``sequence:`` (key -> (low, high))
_SEQUENCE_KEYS = {
    "b744": {"ctr_pumps_on_min_kg": (0, 60000), "ctr_low_climb_kg": (0, 20000), "ctr_low_cruise_kg": (0, 20000),
             "ctr_override_cruise_kg": (0, 20000), "climb_pitch_deg": (0, 20), "takeoff_flap_low_deg": (0, 40),
             "takeoff_flap_high_deg": (0, 40), "xfeed23_close_delay_s": (0, 600), "ctr_pump_lp_delay_s": (0, 60),
             "hst_transfer_ctr_max_kg": (0, 60000), "hst_pumps_on_min_kg": (0, 20000), "hst_empty_kg": (0, 2000),
             "scavenge_main_below_kg": (0, 60000), "scavenge_ctr_below_kg": (0, 60000),
             "reserve_transfer_main_kg": (0, 60000)},
    "a343": {"ctr_transfer_start_below_full_kg": (0, 20000), "ctr_transfer_stop_below_full_kg": (0, 20000),
             "ctr_empty_kg": (0, 2000), "standby_pump_delay_s": (0, 60), "cg_control_on_ft": (0, 45000),
             "cg_control_off_ft": (0, 45000), "cg_control_end_time_to_destination_s": (0, 36000),
             "aft_transfer_min_inner_kg": (0, 60000), "aft_source_ctr_min_kg": (0, 60000),
             "forward_start_margin_mac": (0, 0.05), "forward_stop_below_target_mac": (0, 0.05),
             "inner_low_forward_kg": (0, 60000), "inner_refill_kg": (0, 60000), "outer_transfer_inner_kg": (0, 60000),
             "trim_full_margin_kg": (0, 5000), "trim_empty_kg": (0, 2000)},
}
# the tanks, pumps and valves each logic drives by name
_NAMES = {
    "b744": {"tanks": ("main_1", "main_2", "main_3", "main_4", "reserve_2", "reserve_3", "center", "stabilizer"),
             "pumps": ("ctr_l", "ctr_r", "ovrd_2_fwd", "ovrd_2_aft", "ovrd_3_fwd", "ovrd_3_aft", "stab_l", "stab_r",
                       "scav_2", "scav_3"),
             "valves": ("xfeed_1", "xfeed_2", "xfeed_3", "xfeed_4", "res_2a", "res_2b", "res_3a", "res_3b",
                        "main_xfr_1", "main_xfr_4", "stab_xfr", "jett_ctr", "jett_main_2", "jett_main_3", "jett_stab",
                        "nozzle_l", "nozzle_r")},
    "a343": {"tanks": ("inner_left", "inner_right", "center", "trim", "outer_left", "outer_right"),
             "pumps": ("ctr_l", "ctr_r", "trim_fwd", "trim_aft_ctr", "trim_aft_l", "trim_aft_r"),
             "valves": ("outer_xfr_l", "outer_xfr_r", "trim_isol")},
}


def _tank_list(r: DataReader, key: str, layout: FuelLayout) -> tuple[str, ...]:
    names = r.names(key)
    for n in names:
        if n not in layout.tank_index:
            raise ScheduleError(f"{r.file}: {r.path(key)}: no tank {n!r} in the {layout.type} layout")
    return tuple(names)


def _pairs(r: DataReader, key: str, layout: FuelLayout, kind: str = "tank") -> tuple[tuple[str, str], ...]:
    raw = r.raw(key)
    index = layout.tank_index if kind == "tank" else layout.valve_index
    if not isinstance(raw, list) or not all(isinstance(p, list) and len(p) == 2 for p in raw):
        raise r.error(key, "must be a list of [a, b] pairs")
    for p in raw:
        for n in p:
            if n not in index:
                raise ScheduleError(f"{r.file}: {r.path(key)}: no {kind} {n!r} in the {layout.type} layout")
    return tuple((a, b) for a, b in raw)


def load_schedule(aircraft: str, layout: FuelLayout, path: Path | None = None) -> Schedule:
    """The FCMC schedule of ``aircraft`` (``schedules/<type>.yaml``), checked against ``layout``.
    A type without a schedule of its own (a type derived from another, with its fuel
    system) gets the first schedule whose tanks, pumps and valves its layout has."""
    p = Path(path) if path is not None else SCHEDULE_DIR / f"{aircraft}.yaml"
    if path is None and not p.exists():
        for q in sorted(SCHEDULE_DIR.glob("*.yaml")):
            try:
                schedule = build_schedule(yaml.safe_load(q.read_text()), layout, file=q.name)
            except ScheduleError:
                continue
            return dataclasses.replace(schedule, type=layout.type)
    if not p.exists():
        raise ScheduleError(f"no FCMC schedule for aircraft {aircraft!r} ({p.name})")
    with open(p) as fh:
        doc = yaml.safe_load(fh)
    return build_schedule(doc, layout, file=p.name)


def build_schedule(doc, layout: FuelLayout, file: str = "<schedule>") -> Schedule:
    r = DataReader(file, "schedule", doc)
    type_ = r.text("type")
    logic = r.text("logic", choices=tuple(_SEQUENCE_KEYS))
    for kind, names in _NAMES[logic].items():
        index = {"tanks": layout.tank_index, "pumps": layout.pump_index, "valves": layout.valve_index}[kind]
        missing = [n for n in names if n not in index]
        if missing:
            raise ScheduleError(f"{file}: logic {logic} drives {kind[:-1]} {missing[0]!r}, which the "
                                f"{layout.type} layout does not have")
    seq_r = r.section("sequence")
    seq = {k: seq_r.number(k, low=lo, high=hi) for k, (lo, hi) in _SEQUENCE_KEYS[logic].items()}
    seq_r.finish()
    jett = None
    if r.raw("jettison", required=False) is not None:
        j = r.section("jettison")
        jett = JettisonSpec(j.number("rate_kg_s", low=0, low_open=True), j.number("time_refine_s", low=0),
                            j.number("main_balance_kg", low=0), j.number("main_transfer_at_kg", low=0),
                            j.number("reserve_transfer_at_kg", low=0), j.number("pump_margin_kg", low=0),
                            j.number("fob_filter_s", low=0))
        j.finish()
        if not any(v.kind == "nozzle" for v in layout.valves):
            raise r.error("jettison", f"the {layout.type} layout has no jettison nozzles")
    a = r.section("alerts")
    q = a.section("qty_low")
    qty_tanks = _tank_list(q, "tanks", layout)
    qty_set, qty_clear = q.number("set_kg", low=0), q.number("clear_kg", low=0)
    if qty_clear < qty_set:
        raise q.error("clear_kg", "must not be below set_kg")
    q.finish()
    imbs = []
    for im in a.items("imbalance"):
        s_kg, c_kg = im.number("set_kg", low=0, low_open=True), im.number("clear_kg", low=0)
        if c_kg >= s_kg:
            raise im.error("clear_kg", "must be below set_kg")
        imbs.append(Imbalance(im.text("name"), _tank_list(im, "a", layout), _tank_list(im, "b", layout), s_kg, c_kg,
                              im.boolean("after_tank_to_engine", False)))
        im.finish()
    xfc = None
    if a.raw("xfeed_config", required=False) is not None:
        x = a.section("xfeed_config")
        outb, inb = x.names("outboard"), x.names("inboard")
        for n in outb + inb:
            if n not in layout.valve_index:
                raise ScheduleError(f"{file}: {x.key}: no valve {n!r} in the {layout.type} layout")
        xfc = XfeedConfig(tuple(outb), tuple(inb), _pairs(x, "pairs", layout), x.number("unequal_kg", low=0),
                          x.number("persistence_s", low=0))
        x.finish()
    t2e = ()
    if a.raw("tank_to_engine", required=False) is not None:
        te = a.section("tank_to_engine")
        t2e = _pairs(te, "pairs", layout)
        te.finish()
    alerts = AlertSpec(qty_tanks, qty_set, qty_clear, tuple(imbs), xfc, t2e,
                       a.number("low_level_persistence_s", low=0), a.number("press_eng_persistence_s", low=0),
                       a.number("pump_disagree_s", low=0), a.number("pump_covered_margin_kg", low=0),
                       a.number("valve_disagree_margin_s", low=0))
    a.finish()
    lk = r.section("leak")
    leak = LeakSpec(lk.number("window_s", low=60), lk.number("window_floor_kg", low=0),
                    lk.number("cumulative_floor_kg", low=0), lk.number("k_sigma", low=1),
                    lk.number("persistence_s", low=0), lk.number("settle_s", low=0), lk.number("sample_s", low=1),
                    lk.number("fuel_flow_sigma", low=0, high=0.1))
    lk.finish()
    table = ()
    raw = r.raw("cg_target_mac", required=logic == "a343")
    if raw is not None:
        if not (isinstance(raw, list) and raw and all(isinstance(e, list) and len(e) == 2 and
                                                      all(isinstance(v, (int, float)) for v in e) for e in raw)):
            raise r.error("cg_target_mac", "must be a list of [gross weight kg, CG fraction of MAC]")
        table = tuple((float(w), float(c)) for w, c in raw)
        if any(b[0] <= a_[0] for a_, b in zip(table, table[1:])):
            raise r.error("cg_target_mac", "gross weights must increase")
        if not all(0.0 < c < 0.6 for _, c in table):
            raise r.error("cg_target_mac", "targets must lie between 0 and 60 %MAC")
    sch = Schedule(type_, logic, r.text("source"), r.number("zfw_cg_default_mac", low=-0.5, high=1.0),
                   r.number("tank_filter_s", low=0), r.number("fob_filter_s", low=0), r.number("crew_delay_s", low=0),
                   seq, jett, alerts, leak, table)
    r.finish()
    return sch


# ============================================================================ inputs and results
@dataclass
class FlightState:
    """What the FCMC knows of the flight from other buses (None: not known)."""

    on_ground: bool | None = None
    flap_deg: float | None = None
    pressure_altitude_m: float | None = None
    pitch_rad: float | None = None
    time_to_destination_s: float | None = None


@dataclass
class FcmcInputs:
    """One step's inputs. Probes either as volume + density (the channel) or as mass (the older channel)."""

    probe_volume_m3: Sequence[float] | None = None
    probe_density: Sequence[float] | None = None     # 0: no densitometer / uncovered
    probe_mass_kg: Sequence[float] | None = None     # today's channel (tank_1..8)
    pump_low_pressure: Sequence[bool] | None = None
    valve_open: Sequence[bool] | None = None
    valve_closed: Sequence[bool] | None = None
    low_level_dry: Sequence[bool] | None = None
    fuel_flow_kg_s: Sequence[float | None] = ()
    zfw_kg: float | None = None
    zfw_cg_mac: float | None = None
    flight: FlightState = field(default_factory=FlightState)


@dataclass
class Alerts:
    qty_low: bool = False
    imbalance: dict = field(default_factory=dict)      # name -> bool, in schedule order
    press_eng: list = field(default_factory=list)      # per engine
    xfeed_config: bool = False
    leak: bool = False
    pump_disagree: list = field(default_factory=list)  # per pump
    valve_disagree: list = field(default_factory=list)  # per valve
    low_level: list = field(default_factory=list)      # per tank (float switch, persisted)
    tank_to_engine: bool = False
    low_center: bool = False
    jettison_system: bool = False
    reserve_transfer: bool = False                      # FUEL RES XFR: a reserve valve pair not at command

    @property
    def any_imbalance(self) -> bool:
        return any(self.imbalance.values())


@dataclass
class LeakStatus:
    armed: bool = False
    discrepancy_kg: float = 0.0
    window_growth_kg: float = 0.0
    cumulative_threshold_kg: float = 0.0
    window_threshold_kg: float = 0.0
    leak: bool = False


@dataclass
class FcmcResult:
    tank_kg: tuple | None
    fob_kg: float | None
    fuel_used_kg: tuple
    zfw_kg: float | None
    gross_weight_kg: float | None
    cg_mac: float | None
    commands: FuelCommands
    alerts: Alerts
    leak: LeakStatus
    jettison_active: bool = False
    fuel_to_remain_kg: float | None = None
    jettison_time_to_go_s: float | None = None
    transfer_active: bool = False
    cg_control_active: bool = False


# ============================================================================ helpers
class _Held:
    """A condition that must hold for a time."""

    __slots__ = ("since",)

    def __init__(self):
        self.since: float | None = None

    def update(self, cond: bool, t: float, hold_s: float) -> bool:
        if not cond:
            self.since = None
            return False
        if self.since is None:
            self.since = t
        return t - self.since >= hold_s - 1e-9


def _lerp_table(table, x: float) -> float:
    xs = [a for a, _ in table]
    if x <= xs[0]:
        return table[0][1]
    if x >= xs[-1]:
        return table[-1][1]
    i = bisect_left(xs, x)
    (x0, y0), (x1, y1) = table[i - 1], table[i]
    return y0 + (y1 - y0) * (x - x0) / (x1 - x0)


# ============================================================================ quantity
class QuantityEstimator:
    """Probe readings to mass per tank and FOB (see the module docstring)."""

    def __init__(self, layout: FuelLayout, schedule: Schedule):
        self.layout = layout
        self.tau_tank = schedule.tank_filter_s
        self.tau_fob = schedule.fob_filter_s
        self.tank: list[float] | None = None
        self.y: float | None = None          # filtered FOB + fuel used
        self.density_last = layout.density_kg_m3
        self.samples = 0

    def raw_masses(self, inp: FcmcInputs) -> list[float] | None:
        n = len(self.layout.tanks)
        if inp.probe_volume_m3 is not None and inp.probe_density is not None:
            vol, dens = list(inp.probe_volume_m3)[:n], list(inp.probe_density)[:n]
            if len(vol) < n or any(v is None or not math.isfinite(v) for v in vol):
                return None
            valid = [d for d, t in zip(dens, self.layout.tanks) if t.densitometer and d and math.isfinite(d) and d > 0]
            if valid:
                self.density_last = sum(valid) / len(valid)
            return [v * (d if (t.densitometer and d and math.isfinite(d) and d > 0) else self.density_last)
                    for v, d, t in zip(vol, dens, self.layout.tanks)]
        if inp.probe_mass_kg is not None:
            m = list(inp.probe_mass_kg)[:n]
            if len(m) < n or any(v is None or not math.isfinite(v) for v in m):
                return None
            return [float(v) for v in m]
        return None

    def update(self, dt: float, inp: FcmcInputs, used_kg: float,
               fob_tau_s: float | None = None) -> tuple[list[float] | None, float | None]:
        """``fob_tau_s``: another FOB time constant (jettison: FOB + fuel used falls fast)."""
        raw = self.raw_masses(inp)
        if raw is None:
            return None, None
        self.samples += 1
        if self.tank is None:
            self.tank = list(raw)
            self.y = sum(raw) + used_kg
        else:
            # a running mean until the filters' time constants are reached (fast start)
            a = max(min(1.0, dt / self.tau_tank) if self.tau_tank > 0 else 1.0, 1.0 / self.samples)
            self.tank = [x + (r - x) * a for x, r in zip(self.tank, raw)]
            tau = self.tau_fob if fob_tau_s is None else fob_tau_s
            b = max(min(1.0, dt / tau) if tau > 0 else 1.0, 1.0 / self.samples)
            self.y += (sum(raw) + used_kg - self.y) * b
        return list(self.tank), self.y - used_kg


# ============================================================================ leak monitor
class LeakMonitor:
    """FOB + fuel used against the value at engine start (see the module docstring)."""

    def __init__(self, layout: FuelLayout, spec: LeakSpec):
        self.spec = spec
        s = layout.sensors
        self.sigma = math.hypot(s.probe_scale_sigma, s.densitometer_bias_sigma)
        self.n = len(layout.tanks)
        self.ref: float | None = None
        self.d_last = 0.0
        self.used_at_ref = 0.0
        self.moved = [0.0] * self.n
        self._q_sample: list[float] | None = None
        self._t_sample = -math.inf
        self.hist: deque = deque()          # (t, D, moved tuple)
        self._cond = _Held()
        self.leak = False
        self.resume_at = -math.inf
        self.started = False
        self.status = LeakStatus()

    def stop(self, t: float, settle: bool = True) -> None:
        """No monitoring (jettison, invalid data): D carries on from its last value later."""
        if self.ref is not None:
            self.ref = None
        self.hist.clear()
        self._cond.update(False, t, 0.0)
        if settle:
            self.resume_at = t + self.spec.settle_s

    def update(self, t: float, y: float, tank_kg: Sequence[float], used_kg: float, engines_running: bool,
               on_ground: bool | None) -> LeakStatus:
        spec = self.spec
        if on_ground and not engines_running:
            self.leak = False                 # reset on the ground, engines stopped
        if engines_running and not self.started:
            self.started = True
            self.resume_at = max(self.resume_at, t + spec.settle_s)   # the filters settle first
        if not self.started or t < self.resume_at:
            self.status = LeakStatus(leak=self.leak)
            return self.status
        if self.ref is None:
            self.ref = y + self.d_last
            self._q_sample = list(tank_kg)
            self._t_sample = t
        d = self.ref - y
        self.d_last = d
        if t - self._t_sample >= spec.sample_s - 1e-9:
            self.moved = [m + abs(q - q0) for m, q, q0 in zip(self.moved, tank_kg, self._q_sample)]
            self._q_sample = list(tank_kg)
            self._t_sample = t
            self.hist.append((t, d, tuple(self.moved)))
            while len(self.hist) > 1 and self.hist[1][0] <= t - spec.window_s + 1e-9:
                self.hist.popleft()
        k, sig = spec.k_sigma, self.sigma
        t_cum = spec.cumulative_floor_kg + k * sig * math.sqrt(sum(m * m for m in self.moved)) \
            + k * spec.fuel_flow_sigma * used_kg
        if self.hist:
            t0, d0, m0 = self.hist[0]
            growth = d - d0
            mw = [m - a for m, a in zip(self.moved, m0)]
        else:
            growth, mw = 0.0, [0.0] * self.n
        t_win = spec.window_floor_kg + k * sig * math.sqrt(sum(m * m for m in mw))
        cond = d > t_cum or growth > t_win
        if self._cond.update(cond, t, spec.persistence_s):
            self.leak = True
        self.status = LeakStatus(True, d, growth, t_cum, t_win, self.leak)
        return self.status


# ============================================================================ jettison (747-400)
class Jettison:
    """Jettison to a fuel-to-remain: the FJCC's pumps and valves, time to go."""

    def __init__(self, layout: FuelLayout, spec: JettisonSpec):
        self.layout = layout
        self.spec = spec
        self.armed = False
        self.ftr_kg: float | None = None
        self.started_at: float | None = None
        self.complete = False
        self.main_xfr = False
        self._fob_hist: deque = deque()
        self.time_to_go_s: float | None = None
        self._pickup = {p.name: p.pickup_kg for p in layout.pumps}
        # stop early by what still flows: the FOB filter's lag and half the nozzles' travel
        noz = [v.travel_s for v in layout.valves if v.kind == "nozzle"]
        self.stop_lead_s = spec.fob_filter_s + 0.5 * (max(noz) if noz else 0.0)

    def select(self, ftr_kg: float) -> None:
        if not (isinstance(ftr_kg, (int, float)) and math.isfinite(ftr_kg) and ftr_kg >= 0):
            raise ValueError(f"fuel to remain {ftr_kg!r} kg must be a number >= 0")
        self.armed, self.ftr_kg, self.started_at, self.complete = True, float(ftr_kg), None, False
        self._fob_hist.clear()

    def cancel(self) -> None:
        self.armed, self.started_at, self.time_to_go_s = False, None, None

    @property
    def active(self) -> bool:
        return self.armed and not self.complete

    def update(self, t: float, q: Mapping[str, float], fob: float) -> tuple[set, set]:
        """(pumps on, valves open) the jettison adds while it runs; both empty otherwise."""
        if not self.active:
            self.time_to_go_s = None
            return set(), set()
        sp = self.spec
        if self.started_at is None:
            self.started_at = t
        self._fob_hist.append((t, fob))
        while len(self._fob_hist) > 2 and self._fob_hist[1][0] <= t - 60.0:
            self._fob_hist.popleft()
        rate = sp.rate_kg_s
        if t - self.started_at >= sp.time_refine_s and len(self._fob_hist) > 1:
            (t0, f0) = self._fob_hist[0]
            if t > t0 and f0 > fob:
                rate = (f0 - fob) / (t - t0)
        measuring = t - self.started_at > self.stop_lead_s
        if fob - (rate * self.stop_lead_s if measuring else 0.0) <= self.ftr_kg:
            self.complete = True
            self.time_to_go_s = 0.0
            return set(), set()
        self.time_to_go_s = (fob - self.ftr_kg) / rate if rate > 0 else None
        m2, m3 = q["main_2"], q["main_3"]
        pumps, valves = set(), {"nozzle_l", "nozzle_r"}
        for side, mine, other in (("2", m2, m3), ("3", m3, m2)):
            if mine > self._pickup[f"ovrd_{side}_fwd"] + sp.pump_margin_kg and not other - mine > sp.main_balance_kg:
                pumps |= {f"ovrd_{side}_fwd", f"ovrd_{side}_aft"}
                valves.add(f"jett_main_{side}")
        if q["center"] > self._pickup["ctr_l"] + sp.pump_margin_kg:
            pumps |= {"ctr_l", "ctr_r"}
            valves.add("jett_ctr")
        if q["stabilizer"] > sp.pump_margin_kg:
            pumps |= {"stab_l", "stab_r"}
            valves.add("jett_stab")
        if m2 <= sp.main_transfer_at_kg or m3 <= sp.main_transfer_at_kg:
            self.main_xfr = True
        if self.main_xfr:
            valves |= {"main_xfr_1", "main_xfr_4"}
        return pumps, valves


# ============================================================================ sequencers
class _Sequencer:
    def __init__(self, layout: FuelLayout, schedule: Schedule):
        self.layout = layout
        self.schedule = schedule
        self.p = schedule.sequence
        self.flags: dict[str, bool] = {}

    @staticmethod
    def airborne(flight: FlightState) -> bool:
        return flight.on_ground is not True   # unknown: taken as airborne (transfers are allowed)


class Sequencer744(_Sequencer):
    """747-400: centre tank first, stabiliser to centre, reserve to mains, tank-to-engine."""

    def __init__(self, layout, schedule):
        super().__init__(layout, schedule)
        self.ctr_on: bool | None = None       # the crew's CTR L/R switches
        self.hst_on = False
        self.tank_to_engine = False
        self.reserve_xfr = False
        self.xfeed23_close = False
        self._flaps_to = _Held()
        self._ctr_lp = _Held()
        self._low_ctr = _Held()
        self._ovd_ctr = _Held()
        self._pmp_stb = _Held()
        self._tank_eng = _Held()
        self._stb_empty = _Held()
        self.boost = [p.name for p in layout.pumps if p.kind == "boost"]

    def update(self, t: float, q: Mapping[str, float], flight: FlightState, lp: Mapping[str, bool] | None,
               jett: Jettison | None, commanded: FuelCommands, fob: float) -> FuelCommands:
        p, crew = self.p, self.schedule.crew_delay_s
        air = self.airborne(flight)
        on_ground = flight.on_ground is True
        flap = flight.flap_deg
        flaps_to = flap is not None and p["takeoff_flap_low_deg"] < math.degrees(flap) < p["takeoff_flap_high_deg"]
        climbing = flight.pitch_rad is not None and math.degrees(flight.pitch_rad) >= p["climb_pitch_deg"]
        jetting = jett is not None and jett.active
        ctr = q["center"]
        if self.ctr_on is None:                # before start: CTR pumps ON with enough in the CWT
            self.ctr_on = ctr >= p["ctr_pumps_on_min_kg"]
        # >FUEL LOW CTR -> crew CTR OFF; >FUEL OVD CTR in cruise -> crew CTR ON
        low_lvl = p["ctr_low_climb_kg"] if climbing else p["ctr_low_cruise_kg"]
        low_ctr = self.ctr_on and air and ctr <= low_lvl and not jetting
        self.flags["low_center"] = low_ctr
        if self._low_ctr.update(low_ctr, t, crew):
            self.ctr_on = False
        ovd = (not self.ctr_on) and air and not climbing and ctr >= p["ctr_override_cruise_kg"] and not jetting
        if self._ovd_ctr.update(ovd, t, crew):
            self.ctr_on = True
        # xfeed 2/3 (ATA p.461-463): close on the ground with take-off flaps > 40 s, hold in the air
        in_to = self._flaps_to.update(flaps_to, t, p["xfeed23_close_delay_s"])
        self.xfeed23_close = (on_ground or self.xfeed23_close) and in_to
        # O/J 2/3: run by the FSMC with both CTR switches off or a CWT pump low on pressure
        ctr_lp = self.ctr_on and lp is not None and "ctr_l" in commanded.pumps_on and (lp["ctr_l"] or lp["ctr_r"])
        ctr_low_press = self._ctr_lp.update(bool(ctr_lp), t, p["ctr_pump_lp_delay_s"])
        ovrd_on = (not self.ctr_on or ctr_low_press) and not self.tank_to_engine
        # stabiliser tank to CWT (FCOM p.1466); crew STAB ON at >FUEL PMP STB, OFF once empty
        stab = q["stabilizer"]
        pmp_stb = (not self.hst_on) and air and not flaps_to and ctr <= p["hst_transfer_ctr_max_kg"] \
            and stab >= p["hst_pumps_on_min_kg"]
        if self._pmp_stb.update(pmp_stb, t, crew):
            self.hst_on = True
        stab_lp = lp is not None and lp["stab_l"] and lp["stab_r"] and "stab_l" in commanded.pumps_on
        if self.hst_on and self._stb_empty.update(stab <= p["hst_empty_kg"] or bool(stab_lp), t, crew):
            self.hst_on = False
        # reserve transfer (in flight), latched until landing
        if on_ground:
            self.reserve_xfr = False
        res_at = p["reserve_transfer_main_kg"]
        if jetting:
            res_at = max(res_at, jett.spec.reserve_transfer_at_kg)
        if air and (q["main_2"] <= res_at or q["main_3"] <= res_at):
            self.reserve_xfr = True
        # tank to engine: >FUEL TANK/ENG -> crew OVRD 2/3 OFF, X FEED 1/4 closed
        tank_eng = (not self.tank_to_engine) and air and not jetting and \
            any(q[a] <= q[b] for a, b in self.schedule.alerts.tank_to_engine_pairs)
        self.flags["tank_to_engine"] = tank_eng
        if self._tank_eng.update(tank_eng, t, crew):
            self.tank_to_engine = True
        scav = air and ctr > p["hst_empty_kg"] and ctr < p["scavenge_ctr_below_kg"] and \
            (q["main_2"] < p["scavenge_main_below_kg"] or q["main_3"] < p["scavenge_main_below_kg"])
        pumps = set(self.boost)
        valves = set()
        if self.ctr_on:
            pumps |= {"ctr_l", "ctr_r"}
        if ovrd_on:
            pumps |= {"ovrd_2_fwd", "ovrd_2_aft", "ovrd_3_fwd", "ovrd_3_aft"}
        if self.hst_on:
            pumps |= {"stab_l", "stab_r"}
            valves.add("stab_xfr")
        if scav:
            pumps |= {"scav_2", "scav_3"}
        if not self.tank_to_engine:
            valves |= {"xfeed_1", "xfeed_4"}
        if not self.xfeed23_close:
            valves |= {"xfeed_2", "xfeed_3"}
        if self.reserve_xfr:
            valves |= {"res_2a", "res_2b", "res_3a", "res_3b"}
        if jetting:
            jp, jv = jett.update(t, q, fob)
            if jett.active:
                pumps = (pumps - {"ctr_l", "ctr_r", "ovrd_2_fwd", "ovrd_2_aft", "ovrd_3_fwd", "ovrd_3_aft",
                                  "stab_l", "stab_r"}) | jp
                valves = (valves - {"stab_xfr"}) | jv
        self.flags["transfer"] = self.hst_on or self.reserve_xfr or scav or jetting
        return FuelCommands.of(pumps, valves)


class SequencerA343(_Sequencer):
    """A340-300: inner tanks feed; centre transfer; trim-tank CG control; outers last."""

    def __init__(self, layout, schedule):
        super().__init__(layout, schedule)
        self.ctr_xfr = {"inner_left": False, "inner_right": False}
        self.cg_enabled = False
        self.cg_was_enabled = False
        self.cg_ended = False
        self.aft_active = False
        self.aft_done = False
        self.fwd_reason: str | None = None
        self.outer_xfr = False
        self._stby = {e.name: _Held() for e in layout.engines}
        self.trim_cap = layout.capacity_kg()[layout.tank_index["trim"]]
        caps = layout.capacity_kg()
        self.inner_cap = {n: caps[layout.tank_index[n]] for n in ("inner_left", "inner_right")}

    def update(self, t: float, q: Mapping[str, float], flight: FlightState, lp: Mapping[str, bool] | None,
               cg_mac: float | None, gw_kg: float | None) -> FuelCommands:
        p = self.p
        air = self.airborne(flight)
        pumps, valves = set(), set()
        # feed: main pump per engine, standby when the main one shows low pressure
        for e in self.layout.engines:
            main, stby = f"{e.name}_main", f"{e.name}_stby"
            pumps.add(main)
            if lp is not None and self._stby[e.name].update(bool(lp.get(main)), t, p["standby_pump_delay_s"]):
                pumps.add(stby)
        # centre transfer keeps each inner between full - start and full - stop
        ctr = q["center"]
        for side, pump in (("inner_left", "ctr_l"), ("inner_right", "ctr_r")):
            cap = self.inner_cap[side]
            if q[side] <= cap - p["ctr_transfer_start_below_full_kg"]:
                self.ctr_xfr[side] = True
            if q[side] >= cap - p["ctr_transfer_stop_below_full_kg"] or ctr <= p["ctr_empty_kg"]:
                self.ctr_xfr[side] = False
            if self.ctr_xfr[side]:
                pumps.add(pump)
        # CG control window: FL255 up, off below FL245 or near the destination
        alt = flight.pressure_altitude_m
        ttd = flight.time_to_destination_s
        if air and alt is not None:
            if alt >= p["cg_control_on_ft"] * FT:
                self.cg_enabled = True
            elif alt < p["cg_control_off_ft"] * FT:
                self.cg_enabled = False
        else:
            self.cg_enabled = False
        if ttd is not None and ttd < p["cg_control_end_time_to_destination_s"]:
            self.cg_enabled = False
        if self.cg_enabled:
            self.cg_was_enabled = True
        elif self.cg_was_enabled:
            self.cg_ended = True            # descent: the trim tank's fuel goes forward
        trim = q["trim"]
        inners = (q["inner_left"], q["inner_right"])
        trim_empty = trim <= p["trim_empty_kg"]
        target = _lerp_table(self.schedule.cg_target_mac, gw_kg) if gw_kg is not None else None
        cg_ok = cg_mac is not None and target is not None
        # aft transfer (once per flight), stops at the target
        if self.cg_enabled and not self.aft_done and not self.cg_ended and cg_ok and cg_mac < target \
                and trim < self.trim_cap - p["trim_full_margin_kg"] and min(inners) > p["aft_transfer_min_inner_kg"]:
            self.aft_active = True
        if self.aft_active and (not self.cg_enabled or not cg_ok or cg_mac >= target or
                                trim >= self.trim_cap - p["trim_full_margin_kg"] or
                                min(inners) <= p["aft_transfer_min_inner_kg"]):
            self.aft_active = False
            self.aft_done = True
        # forward transfer: at the target, an inner tank low, the end of cruise
        if self.fwd_reason is None and not trim_empty and not self.aft_active:
            if self.cg_ended:
                self.fwd_reason = "end"
            elif min(inners) <= p["inner_low_forward_kg"]:
                self.fwd_reason = "inner_low"
            elif self.cg_enabled and self.aft_done and cg_ok and cg_mac > target + p["forward_start_margin_mac"]:
                self.fwd_reason = "cg"
        if self.fwd_reason is not None:
            if trim_empty:
                self.fwd_reason = None
            elif self.fwd_reason == "cg" and (self.cg_ended or (cg_ok and cg_mac <= target - p["forward_stop_below_target_mac"])):
                self.fwd_reason = "end" if self.cg_ended else None
            elif self.fwd_reason == "inner_low" and min(inners) >= p["inner_refill_kg"]:
                self.fwd_reason = "end" if self.cg_ended else None
        if self.cg_ended and not trim_empty and not self.aft_active:
            self.fwd_reason = "end"
        if self.aft_active:
            valves.add("trim_isol")
            if ctr > p["aft_source_ctr_min_kg"]:
                pumps.add("trim_aft_ctr")
            else:
                pumps |= {"trim_aft_l", "trim_aft_r"}
        elif self.fwd_reason is not None:
            valves.add("trim_isol")
            pumps.add("trim_fwd")
        # outer tanks by gravity last
        if min(inners) <= p["outer_transfer_inner_kg"] and trim_empty:
            self.outer_xfr = True
        if self.outer_xfr:
            valves |= {"outer_xfr_l", "outer_xfr_r"}
        self.flags["transfer"] = any(self.ctr_xfr.values()) or self.aft_active or self.fwd_reason is not None \
            or self.outer_xfr
        self.flags["cg_control"] = self.cg_enabled
        self.flags["low_center"] = False
        self.flags["tank_to_engine"] = False
        return FuelCommands.of(pumps, valves)


# ============================================================================ alerts
class AlertLogic:
    def __init__(self, layout: FuelLayout, schedule: Schedule):
        self.layout = layout
        self.spec = schedule.alerts
        self.qty_low = False
        self.imbal = {im.name: False for im in self.spec.imbalances}
        self._press = [_Held() for _ in layout.engines]
        self._low_level = [_Held() for _ in layout.tanks]
        self._pump = [_Held() for _ in layout.pumps]
        self._valve = [_Held() for _ in layout.valves]
        self._xfc = _Held()
        self._jett = _Held()
        self._xfeed = [layout.valve_index[e.crossfeed] if e.crossfeed else None for e in layout.engines]
        self._line_pumps = [[p.index for p in layout.pumps if p.feeds == e.name] for e in layout.engines]
        self._manifold_pumps = [p.index for p in layout.pumps if p.feeds == "manifold"]
        self._res_pairs = [(layout.valve_index[a], layout.valve_index[b]) for a, b in
                           (("res_2a", "res_2b"), ("res_3a", "res_3b")) if a in layout.valve_index and b in layout.valve_index]

    def update(self, t: float, q: Sequence[float], inp: FcmcInputs, commanded: FuelCommands,
               flags: Mapping[str, bool], tank_to_engine_done: bool, ff_running: Sequence[bool],
               jett: Jettison | None, fob: float) -> Alerts:
        lay, sp = self.layout, self.spec
        qd = {t_.name: q[t_.index] for t_ in lay.tanks}
        al = Alerts()
        # FUEL QTY LOW (FQIS) with the float switches as an independent path
        lows = [qd[n] for n in sp.qty_low_tanks]
        if self.qty_low:
            self.qty_low = min(lows) <= sp.qty_low_clear_kg
        else:
            self.qty_low = min(lows) <= sp.qty_low_set_kg
        dry = inp.low_level_dry
        al.low_level = [bool(dry is not None and i < len(dry) and dry[i]) for i in range(len(lay.tanks))]
        al.low_level = [h.update(d, t, sp.low_level_persistence_s) for h, d in zip(self._low_level, al.low_level)]
        al.qty_low = self.qty_low or any(al.low_level[lay.tank_index[n]] for n in sp.qty_low_tanks)
        # imbalances, with hysteresis
        for im in sp.imbalances:
            diff = abs(sum(qd[n] for n in im.a) - sum(qd[n] for n in im.b))
            active = (not im.after_tank_to_engine) or tank_to_engine_done
            if self.imbal[im.name]:
                self.imbal[im.name] = active and diff >= im.clear_kg
            else:
                self.imbal[im.name] = active and diff >= im.set_kg
        al.imbalance = dict(self.imbal)
        lp, vo, vc = inp.pump_low_pressure, inp.valve_open, inp.valve_closed
        # FUEL PRESS ENG n: no pressurised pump reaches the engine's line (suction feed)
        if lp is not None and vo is not None:
            pressed = [not lp[i] for i in range(len(lay.pumps))]
            line_ok = [any(pressed[i] for i in pumps) for pumps in self._line_pumps]
            joined = [v is not None and vo[v] for v in self._xfeed]
            manifold_ok = any(pressed[i] for i in self._manifold_pumps) or \
                any(j and ok for j, ok in zip(joined, line_ok))
            al.press_eng = [h.update(ff_running[e] and not (line_ok[e] or (joined[e] and manifold_ok)), t,
                                     sp.press_eng_persistence_s) for e, h in enumerate(self._press)]
        else:
            al.press_eng = [False] * len(lay.engines)
        # pump disagreement: commanded on but low pressure while covered, or off with pressure
        if lp is not None:
            for p in lay.pumps:
                on = p.name in commanded.pumps_on
                covered = qd[p.tank] > p.pickup_kg + sp.pump_covered_margin_kg
                bad = (on and lp[p.index] and covered) or (not on and not lp[p.index])
                al.pump_disagree.append(self._pump[p.index].update(bad, t, sp.pump_disagree_s))
        else:
            al.pump_disagree = [False] * len(lay.pumps)
        # valve disagreement: not at the commanded end after its travel time and a margin
        if vo is not None and vc is not None:
            for v in lay.valves:
                want_open = v.name in commanded.valves_open
                bad = (want_open and not vo[v.index]) or (not want_open and not vc[v.index])
                al.valve_disagree.append(self._valve[v.index].update(bad, t, v.travel_s + sp.valve_disagree_margin_s))
            al.reserve_transfer = any(al.valve_disagree[a] and al.valve_disagree[b] for a, b in self._res_pairs)
        else:
            al.valve_disagree = [False] * len(lay.valves)
        # X FEED CONFIG (747-400)
        xc = sp.xfeed_config
        if xc is not None and vc is not None:
            outb_closed = any(vc[lay.valve_index[n]] for n in xc.outboard)
            unequal = any(abs(qd[a] - qd[b]) > xc.unequal_kg for a, b in xc.pairs)
            inb_closed = any(vc[lay.valve_index[n]] for n in xc.inboard)
            flap = inp.flight.flap_deg
            p = flags.get("_flap_range")
            flaps_to = flap is not None and p is not None and p[0] < math.degrees(flap) < p[1]
            cond = (outb_closed and unequal) or (inb_closed and flap is not None and not flaps_to)
            al.xfeed_config = self._xfc.update(cond, t, xc.persistence_s)
        # FUEL JETT SYS: a nozzle open below the fuel to remain
        if jett is not None and vo is not None and jett.ftr_kg is not None:
            noz_open = any(vo[v.index] for v in lay.valves if v.kind == "nozzle")
            al.jettison_system = self._jett.update(noz_open and fob < jett.ftr_kg - 100.0, t, 10.0)
        al.tank_to_engine = bool(flags.get("tank_to_engine"))
        al.low_center = bool(flags.get("low_center"))
        return al


# ============================================================================ the FCMC
class FuelManagement:
    """One FCMC's logic (see the module docstring)."""

    def __init__(self, layout: FuelLayout, schedule: Schedule):
        if schedule.type != layout.type and layout.type:
            raise ScheduleError(f"schedule for {schedule.type!r} does not fit the {layout.type!r} layout")
        self.layout = layout
        self.schedule = schedule
        ne = len(layout.engines)
        self.quantities = QuantityEstimator(layout, schedule)
        self.used = [0.0] * ne
        self._ff_last: list[float | None] = [None] * ne
        self.jettison = Jettison(layout, schedule.jettison) if schedule.jettison else None
        self.sequencer = Sequencer744(layout, schedule) if schedule.logic == "b744" else SequencerA343(layout, schedule)
        self.alert_logic = AlertLogic(layout, schedule)
        self.leak = LeakMonitor(layout, schedule.leak)
        self.t = 0.0
        self.commands = FuelCommands()
        self.result: FcmcResult | None = None
        self._flap_range = (schedule.sequence.get("takeoff_flap_low_deg"), schedule.sequence.get("takeoff_flap_high_deg"))
        self.balancing = False

    def _balance(self, cmds: FuelCommands, alerts: Alerts, q: Mapping[str, float]) -> FuelCommands:
        """Crossfeed management for a FUEL IMBAL between two single tanks (the crew's
        procedure, done by the FCMC): the crossfeeds of the engines both tanks feed open and
        the lighter tank's feed pumps off, so the heavier one feeds them all, until the
        imbalance clears (its ``clear_kg``)."""
        lay = self.layout
        pumps, valves = set(cmds.pumps_on), set(cmds.valves_open)
        changed = False
        for im in self.schedule.alerts.imbalances:
            if not alerts.imbalance.get(im.name) or len(im.a) != 1 or len(im.b) != 1:
                continue
            a, b = im.a[0], im.b[0]
            light = a if q[a] < q[b] else b
            engines = [e for e in lay.engines if e.tank in (a, b)]
            if any(e.crossfeed is None for e in engines):
                continue
            valves |= {e.crossfeed for e in engines}
            pumps -= {p.name for p in lay.pumps if p.tank == light and p.feeds is not None}
            changed = True
        self.balancing = changed
        return FuelCommands.of(pumps, valves) if changed else cmds

    def select_jettison(self, fuel_to_remain_kg: float) -> None:
        if self.jettison is None:
            raise ValueError(f"the {self.layout.type} has no jettison system")
        self.jettison.select(fuel_to_remain_kg)

    def cancel_jettison(self) -> None:
        if self.jettison is not None:
            self.jettison.cancel()

    def step(self, dt: float, inp: FcmcInputs) -> FcmcResult:
        lay = self.layout
        self.t += dt
        t = self.t
        ne = len(lay.engines)
        ff = list(inp.fuel_flow_kg_s) + [None] * (ne - len(inp.fuel_flow_kg_s))
        ff_valid = all(f is not None and math.isfinite(f) for f in ff[:ne])
        for e in range(ne):
            f = ff[e]
            if f is None or not math.isfinite(f):
                self._ff_last[e] = None
                continue
            prev = self._ff_last[e]
            self.used[e] += 0.5 * (f + (prev if prev is not None else f)) * dt
            self._ff_last[e] = f
        running = [f is not None and f > 0.0 for f in ff[:ne]]
        used = sum(self.used)
        jet_tau = self.schedule.jettison.fob_filter_s if self.jettison is not None and self.jettison.active else None
        tank, fob = self.quantities.update(dt, inp, used, jet_tau)
        zfw = inp.zfw_kg
        if tank is None:
            self.leak.stop(t, settle=False)
            self.result = FcmcResult(None, None, tuple(self.used), zfw, None, None, self.commands, Alerts(),
                                     LeakStatus(leak=self.leak.leak))
            return self.result
        q = {tk.name: tank[tk.index] for tk in lay.tanks}
        zcg = inp.zfw_cg_mac if inp.zfw_cg_mac is not None else self.schedule.zfw_cg_default_mac
        gw = zfw + fob if zfw is not None else None
        cg = None
        if zfw is not None:
            mass = zfw + sum(tank)
            cg = lay.mac_fraction((zfw * lay.arm_of_mac(zcg) + sum(m * tk.arm_m for m, tk in zip(tank, lay.tanks))) / mass)
        lp = None if inp.pump_low_pressure is None else {p.name: bool(inp.pump_low_pressure[p.index]) for p in lay.pumps}
        seq = self.sequencer
        if isinstance(seq, Sequencer744):
            cmds = seq.update(t, q, inp.flight, lp, self.jettison, self.commands, fob)
        else:
            cmds = seq.update(t, q, inp.flight, lp, cg, gw)
        flags = dict(seq.flags)
        flags["_flap_range"] = self._flap_range
        alerts = self.alert_logic.update(t, tank, inp, self.commands, flags,
                                         getattr(seq, "tank_to_engine", False), running, self.jettison, fob)
        cmds = self._balance(cmds, alerts, q)
        self.commands = cmds
        jetting = self.jettison is not None and self.jettison.active
        if jetting or not ff_valid:
            self.leak.stop(t, settle=True)
            leak = LeakStatus(leak=self.leak.leak)
        else:
            leak = self.leak.update(t, self.quantities.y, tank, used, any(running), inp.flight.on_ground)
        alerts.leak = leak.leak
        j = self.jettison
        self.result = FcmcResult(tuple(tank), fob, tuple(self.used), zfw, gw, cg, cmds, alerts, leak,
                                 jettison_active=jetting, fuel_to_remain_kg=j.ftr_kg if j and j.armed else None,
                                 jettison_time_to_go_s=j.time_to_go_s if j else None,
                                 transfer_active=bool(flags.get("transfer")),
                                 cg_control_active=bool(flags.get("cg_control")))
        return self.result
