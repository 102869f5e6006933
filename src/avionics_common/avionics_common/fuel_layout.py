"""The aircraft's fuel-system layout as data: tanks, engine feeds, pumps, valves, gravity
transfers, loading order and the FQIS error model, read strictly from the type's
``fuel_system:`` section (``ros2_ws/aircraft/<type>.yaml``), and the pump/valve commands the
fuel computers send. Shared by the plant (``flight_model.fuel_system``, the physics) and the
FCMCs (``fcmc_node``), which must not import the plant. SI units inside (m^3, kg, m, s).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Iterable, Mapping

__all__ = ["FuelLayoutError", "DataReader", "TankSpec", "EngineFeedSpec", "PumpSpec", "ValveSpec", "GravitySpec",
           "SensorSpec", "FuelLayout", "FuelCommands", "build_layout", "load_layout_file", "load_type_layout",
           "probe_channel_fields", "PROBE_SLOTS", "MAX_PUMPS", "MAX_VALVES", "LITRE", "OPEN_AT", "MANIFOLD"]

LITRE = 1e-3            # m^3
PROBE_SLOTS = 8         # tanks one probe channel carries (the 747-400 has 8)
MAX_PUMPS = 18          # pumps one status word carries (bits 12-29 of a command word)
MAX_VALVES = 18
OPEN_AT = 0.5           # a valve passes fuel from half open
PUMP_KINDS = ("boost", "override", "transfer", "scavenge")
VALVE_KINDS = ("crossfeed", "transfer", "jettison", "nozzle", "isolation")
MANIFOLD = "manifold"


class FuelLayoutError(ValueError):
    """A fuel-system layout or load that does not close; the message names what is wrong."""


# ============================================================================ data
@dataclass(frozen=True)
class TankSpec:
    name: str
    index: int
    capacity_m3: float
    arm_m: float            # m aft of the datum
    unusable_kg: float
    densitometer: bool
    low_level_kg: float | None   # float-switch level; None: no low-level sensor


@dataclass(frozen=True)
class EngineFeedSpec:
    name: str
    index: int
    tank: str               # the tank it suction-feeds from
    crossfeed: str | None   # the valve joining its line to the manifold


@dataclass(frozen=True)
class PumpSpec:
    name: str
    index: int
    tank: str
    kind: str               # boost | override | transfer | scavenge
    feeds: str | None       # engine name or "manifold" (boost / override)
    to: tuple[str, ...]     # destination tanks (transfer / scavenge)
    via: str | None         # valve the transfer path needs open
    rate_kg_s: float
    rank: float             # pressure rank: higher delivers first
    pickup_kg: float        # fuel left in the tank when the pump uncovers
    jettison_valve: str | None


@dataclass(frozen=True)
class ValveSpec:
    name: str
    index: int
    kind: str
    travel_s: float
    rate_kg_s: float | None  # nozzles: jettison flow through the open nozzle


@dataclass(frozen=True)
class GravitySpec:
    name: str
    source: str
    dest: str
    valve: str
    rate_kg_s: float
    stop_kg: float          # the source keeps this much (standpipe)


@dataclass(frozen=True)
class SensorSpec:
    """FQIS error model: 1-sigma figures, drawn once per flight (biases) or per sample.

    The 747-400 FQIS accuracy is not published (reference fuel.md: an AMM quoting +-0.6 %
    empty to +-3 % full is unconfirmed); these figures are the project's specification of
    the FQIS, chosen so that FOB is good to 0.5 % and the leak monitor can work, and the
    FCMC's leak thresholds are derived from them (fcmc_node/fuel_management.py).
    """

    source: str
    probe_scale_sigma: float        # probe gain error, fraction of the reading
    probe_offset_sigma: float       # probe zero error, fraction of the tank's capacity
    probe_noise_sigma: float        # per sample (slosh) in a full tank, fraction of capacity (x sqrt(fill))
    densitometer_bias_sigma: float  # fraction of the density
    densitometer_noise_sigma: float
    densitometer_min_fraction: float  # below this fill the densitometer is uncovered (reads 0)
    float_switch_sigma_kg: float    # float-switch trip-level error
    float_switch_hysteresis_kg: float


@dataclass(frozen=True)
class FuelLayout:
    type: str
    source: str
    density_kg_m3: float
    usable_capacity_m3: float
    lemac_m: float
    mac_m: float
    nose_m: float
    tail_m: float
    pair_pressure_loss: float
    tanks: tuple[TankSpec, ...]
    engines: tuple[EngineFeedSpec, ...]
    pumps: tuple[PumpSpec, ...]
    valves: tuple[ValveSpec, ...]
    gravity: tuple[GravitySpec, ...]
    loading: tuple[tuple[str, ...], ...]
    sensors: SensorSpec
    tank_index: dict = field(default_factory=dict, compare=False, hash=False)
    pump_index: dict = field(default_factory=dict, compare=False, hash=False)
    valve_index: dict = field(default_factory=dict, compare=False, hash=False)
    engine_index: dict = field(default_factory=dict, compare=False, hash=False)

    @property
    def tank_names(self) -> tuple[str, ...]:
        return tuple(t.name for t in self.tanks)

    def capacity_kg(self, density_kg_m3: float | None = None) -> list[float]:
        rho = self.density_kg_m3 if density_kg_m3 is None else density_kg_m3
        return [t.capacity_m3 * rho for t in self.tanks]

    def mac_fraction(self, x_m: float) -> float:
        """CG position as a fraction of the MAC aft of its leading edge (0.25 = 25 %MAC)."""
        return (x_m - self.lemac_m) / self.mac_m

    def arm_of_mac(self, fraction: float) -> float:
        return self.lemac_m + fraction * self.mac_m

    def pumps_of(self, kind: str | None = None, tank: str | None = None) -> list[PumpSpec]:
        return [p for p in self.pumps if (kind is None or p.kind == kind) and (tank is None or p.tank == tank)]


# ============================================================================ the reader
class DataReader:
    """One mapping of the layout, read strictly: every error names the file and the key."""

    def __init__(self, file: str, key: str, data):
        if not isinstance(data, Mapping):
            raise FuelLayoutError(f"{file}: {key} must be a mapping, got {type(data).__name__}")
        self.file, self.key, self.data, self.used = file, key, data, set()

    def path(self, name) -> str:
        return f"{self.key}.{name}"

    def error(self, name, msg: str) -> FuelLayoutError:
        if name in self.data:
            return FuelLayoutError(f"{self.file}: {self.path(name)} = {self.data[name]!r}: {msg}")
        return FuelLayoutError(f"{self.file}: {self.path(name)}: {msg}")

    def _get(self, name, required: bool):
        self.used.add(name)
        if name not in self.data or self.data[name] is None:
            if required:
                raise self.error(name, "missing")
            return None
        return self.data[name]

    def raw(self, name, required: bool = True):
        """The value as it is (None when absent and not required)."""
        return self._get(name, required)

    def number(self, name, low=None, high=None, required=True, default=None, low_open=False) -> float | None:
        v = self._get(name, required)
        if v is None:
            return default
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise self.error(name, "must be a finite number")
        if low is not None and (v < low or (low_open and v == low)):
            raise self.error(name, f"must be {'>' if low_open else '>='} {low:g}")
        if high is not None and v > high:
            raise self.error(name, f"must be <= {high:g}")
        return float(v)

    def text(self, name, required=True, default=None, choices=None) -> str | None:
        v = self._get(name, required)
        if v is None:
            return default
        if not isinstance(v, str) or not v.strip():
            raise self.error(name, "must be a non-empty string")
        if choices is not None and v not in choices:
            raise self.error(name, f"must be one of {', '.join(choices)}")
        return v

    def boolean(self, name, default: bool) -> bool:
        v = self._get(name, False)
        if v is None:
            return default
        if not isinstance(v, bool):
            raise self.error(name, "must be true or false")
        return v

    def names(self, name, required=True) -> list[str]:
        v = self._get(name, required)
        if v is None:
            return []
        if isinstance(v, str):
            v = [v]
        if not isinstance(v, list) or not all(isinstance(x, str) and x for x in v):
            raise self.error(name, "must be a name or a list of names")
        return list(v)

    def items(self, name, required=True) -> list["DataReader"]:
        v = self._get(name, required)
        if v is None:
            return []
        if not isinstance(v, list):
            raise self.error(name, "must be a list")
        return [DataReader(self.file, f"{self.path(name)}[{i}]", e) for i, e in enumerate(v)]

    def section(self, name) -> "DataReader":
        return DataReader(self.file, self.path(name), self._get(name, True))

    def finish(self) -> None:
        extra = [k for k in self.data if k not in self.used]
        if extra:
            raise FuelLayoutError(f"{self.file}: {self.path(extra[0])}: unknown key "
                                  f"(known: {', '.join(sorted(self.used))})")


def _unique(readers_names: Iterable[tuple["DataReader", str]], what: str) -> None:
    seen: set[str] = set()
    for r, n in readers_names:
        if n in seen:
            raise r.error("name", f"duplicate {what} name")
        seen.add(n)


def build_layout(data: Mapping, *, type_name: str = "", file: str = "<fuel_system>",
                 key: str = "fuel_system", type_total_l: float | None = None) -> FuelLayout:
    """The validated layout from the type's ``fuel_system:`` mapping.

    ``type_total_l``: the type's published usable capacity (``fuel.usable_capacity_l``);
    when given, the section's own total must agree with it within 1 %. Raises
    :class:`FuelLayoutError` naming the file, the key and what is wrong: unknown or
    missing keys, duplicate names, a pump in an unknown tank, an engine with no feed path,
    an arm outside the aircraft, capacities that do not add up to the total.
    """
    r = DataReader(file, key, data)
    source = r.text("source")
    density = r.number("density_kg_per_l", low=0.7, high=0.9) / LITRE
    total_l = r.number("usable_capacity_l", low=0, low_open=True)
    r.text("datum")
    lemac = r.number("lemac_m", low=0)
    mac = r.number("mac_m", low=0, low_open=True)
    ext = r._get("fuselage_m", True)
    if not (isinstance(ext, list) and len(ext) == 2 and all(isinstance(x, (int, float)) and not isinstance(x, bool)
                                                           for x in ext) and ext[0] < ext[1]):
        raise r.error("fuselage_m", "must be [nose, tail], metres aft of the datum, nose < tail")
    nose, tail = float(ext[0]), float(ext[1])
    if not nose <= lemac <= tail or not lemac + mac <= tail:
        raise r.error("lemac_m", f"the MAC ({lemac:g} .. {lemac + mac:g} m) must lie inside the fuselage "
                                 f"({nose:g} .. {tail:g} m)")
    pair_loss = r.number("pair_pressure_loss", low=0)

    # --- tanks
    tanks: list[TankSpec] = []
    treaders = r.items("tanks")
    _unique(((t, t.data.get("name")) for t in treaders), "tank")
    if not treaders:
        raise r.error("tanks", "no tanks")
    if len(treaders) > PROBE_SLOTS:
        raise r.error("tanks", f"{len(treaders)} tanks; the probe channel carries {PROBE_SLOTS}")
    for i, t in enumerate(treaders):
        name = t.text("name")
        cap_l = t.number("capacity_l", low=0, low_open=True)
        arm = t.number("arm_m")
        if not nose <= arm <= tail:
            raise t.error("arm_m", f"outside the aircraft ({nose:g} .. {tail:g} m aft of the datum)")
        unusable_l = t.number("unusable_l", low=0, default=0.0, required=False)
        if unusable_l >= cap_l:
            raise t.error("unusable_l", f"must be below the capacity {cap_l:g} L")
        low = t.number("low_level_kg", low=0, required=False)
        if low is not None and low >= cap_l * LITRE * density:
            raise t.error("low_level_kg", "must be below the tank's capacity")
        tanks.append(TankSpec(name, i, cap_l * LITRE, arm, unusable_l * LITRE * density,
                              t.boolean("densitometer", True), low))
        t.finish()
    tank_index = {t.name: t.index for t in tanks}
    total_tanks_l = sum(t.capacity_m3 for t in tanks) / LITRE
    if abs(total_tanks_l - total_l) > 0.01 * total_l:
        raise r.error("usable_capacity_l", f"the tanks add up to {total_tanks_l:.0f} L, more than 1 % "
                                           f"away from the total")
    if type_total_l is not None and abs(total_l - type_total_l) > 0.01 * type_total_l:
        raise r.error("usable_capacity_l", f"differs from the type's usable capacity {type_total_l:g} L "
                                           f"by more than 1 %")

    # --- valves
    valves: list[ValveSpec] = []
    vreaders = r.items("valves")
    _unique(((v, v.data.get("name")) for v in vreaders), "valve")
    if len(vreaders) > MAX_VALVES:
        raise r.error("valves", f"{len(vreaders)} valves; a status word carries {MAX_VALVES}")
    for i, v in enumerate(vreaders):
        kind = v.text("kind", choices=VALVE_KINDS)
        rate = v.number("rate_kg_s", low=0, low_open=True, required=kind == "nozzle")
        if kind != "nozzle" and rate is not None:
            raise v.error("rate_kg_s", "only nozzles have a rate")
        valves.append(ValveSpec(v.text("name"), i, kind, v.number("travel_s", low=0, low_open=True), rate))
        v.finish()
    valve_index = {v.name: v.index for v in valves}

    def need_valve(rd: DataReader, key: str, name: str | None, kinds: tuple[str, ...]) -> None:
        if name is None:
            return
        if name not in valve_index:
            raise rd.error(key, f"no such valve (valves: {', '.join(valve_index) or 'none'})")
        if valves[valve_index[name]].kind not in kinds:
            raise rd.error(key, f"valve {name} is a {valves[valve_index[name]].kind} valve; needs {' or '.join(kinds)}")

    def need_tank(rd: DataReader, key: str, name: str) -> None:
        if name not in tank_index:
            raise rd.error(key, f"no such tank (tanks: {', '.join(tank_index)})")

    # --- engines
    engines: list[EngineFeedSpec] = []
    ereaders = r.items("engines")
    _unique(((e, e.data.get("name")) for e in ereaders), "engine")
    if not ereaders:
        raise r.error("engines", "no engines")
    for i, e in enumerate(ereaders):
        tank = e.text("tank")
        need_tank(e, "tank", tank)
        xf = e.text("crossfeed", required=False)
        need_valve(e, "crossfeed", xf, ("crossfeed",))
        engines.append(EngineFeedSpec(e.text("name"), i, tank, xf))
        e.finish()
    engine_index = {e.name: e.index for e in engines}

    # --- pumps
    pumps: list[PumpSpec] = []
    preaders = r.items("pumps")
    _unique(((p, p.data.get("name")) for p in preaders), "pump")
    if len(preaders) > MAX_PUMPS:
        raise r.error("pumps", f"{len(preaders)} pumps; a status word carries {MAX_PUMPS}")
    for i, p in enumerate(preaders):
        name = p.text("name")
        tank = p.text("tank")
        need_tank(p, "tank", tank)
        kind = p.text("kind", choices=PUMP_KINDS)
        feeds = p.text("feeds", required=kind in ("boost", "override"))
        to = p.names("to", required=kind in ("transfer", "scavenge"))
        if kind in ("boost", "override"):
            if to:
                raise p.error("to", f"a {kind} pump feeds engines, not tanks")
            if feeds != MANIFOLD and feeds not in engine_index:
                raise p.error("feeds", f"must be '{MANIFOLD}' or an engine ({', '.join(engine_index)})")
        else:
            if feeds is not None:
                raise p.error("feeds", f"a {kind} pump feeds tanks ('to'), not engines")
            for d in to:
                need_tank(p, "to", d)
                if d == tank:
                    raise p.error("to", "a pump cannot transfer into its own tank")
        via = p.text("via", required=False)
        need_valve(p, "via", via, ("transfer", "isolation"))
        jv = p.text("jettison_valve", required=False)
        need_valve(p, "jettison_valve", jv, ("jettison",))
        pickup = p.number("pickup_kg", low=0, default=0.0, required=False)
        if pickup >= tanks[tank_index[tank]].capacity_m3 * density:
            raise p.error("pickup_kg", f"must be below the capacity of {tank}")
        pumps.append(PumpSpec(name, i, tank, kind, feeds, tuple(to), via,
                              p.number("rate_kg_s", low=0, low_open=True), p.number("rank", default=0.0, required=False),
                              pickup, jv))
        p.finish()
    pump_index = {p.name: p.index for p in pumps}

    # --- gravity transfers
    gravity: list[GravitySpec] = []
    greaders = r.items("gravity", required=False)
    _unique(((g, g.data.get("name")) for g in greaders), "gravity transfer")
    for g in greaders:
        src, dst = g.text("from"), g.text("to")
        need_tank(g, "from", src)
        need_tank(g, "to", dst)
        if src == dst:
            raise g.error("to", "a transfer needs two different tanks")
        valve = g.text("valve")
        need_valve(g, "valve", valve, ("transfer",))
        stop = g.number("stop_kg", low=0, default=0.0, required=False)
        gravity.append(GravitySpec(g.text("name"), src, dst, valve, g.number("rate_kg_s", low=0, low_open=True), stop))
        g.finish()

    # --- every engine must have a feed path: a pump on its line, or a crossfeed to a fed manifold
    manifold_pumps = [p for p in pumps if p.feeds == MANIFOLD]
    line_pumped = {p.feeds for p in pumps if p.feeds not in (None, MANIFOLD)}
    for e, er in zip(engines, ereaders):
        if e.name not in line_pumped and not (e.crossfeed and (manifold_pumps or len(line_pumped) > 0)):
            raise er.error("name", "no feed path: no pump feeds its line and no crossfeed joins it to a pumped manifold")
    if manifold_pumps and not any(e.crossfeed for e in engines):
        raise r.error("pumps", "pumps feed the manifold but no crossfeed valve joins it to an engine")
    if any(v.kind == "nozzle" for v in valves) != any(p.jettison_valve for p in pumps):
        raise r.error("valves", "jettison needs both nozzle valves and pumps with a jettison_valve")

    # --- loading order
    loading: list[tuple[str, ...]] = []
    raw = r._get("loading", True)
    if not isinstance(raw, list) or not raw:
        raise r.error("loading", "must be a list of tank groups, filled in order")
    seen: set[str] = set()
    for i, grp in enumerate(raw):
        if not isinstance(grp, list) or not grp:
            raise r.error("loading", f"group {i} must be a non-empty list of tanks")
        for n in grp:
            if n not in tank_index:
                raise r.error("loading", f"group {i}: no such tank {n!r}")
            if n in seen:
                raise r.error("loading", f"tank {n} appears twice")
            seen.add(n)
        loading.append(tuple(grp))
    missing = [n for n in tank_index if n not in seen]
    if missing:
        raise r.error("loading", f"tank(s) {', '.join(missing)} in no group")

    s = r.section("sensors")
    sensors = SensorSpec(s.text("source"), s.number("probe_scale_sigma", low=0, high=0.05),
                         s.number("probe_offset_sigma", low=0, high=0.05), s.number("probe_noise_sigma", low=0, high=0.05),
                         s.number("densitometer_bias_sigma", low=0, high=0.05),
                         s.number("densitometer_noise_sigma", low=0, high=0.05),
                         s.number("densitometer_min_fraction", low=0, high=0.5),
                         s.number("float_switch_sigma_kg", low=0), s.number("float_switch_hysteresis_kg", low=0))
    s.finish()
    r.finish()
    if sum(1 for t in tanks if t.densitometer) == 0:
        raise r.error("tanks", "no tank has a densitometer")
    return FuelLayout(type_name, source, density, total_l * LITRE, lemac, mac, nose, tail, pair_loss,
                      tuple(tanks), tuple(engines), tuple(pumps), tuple(valves), tuple(gravity), tuple(loading),
                      sensors, tank_index, pump_index, valve_index, engine_index)


def load_layout_file(path, type_total_l: float | None = None) -> FuelLayout:
    """A layout from a YAML file holding a ``fuel_system:`` mapping (or a type file)."""
    from pathlib import Path

    import yaml

    p = Path(path)
    with open(p) as fh:
        doc = yaml.safe_load(fh)
    if not isinstance(doc, Mapping) or "fuel_system" not in doc:
        raise FuelLayoutError(f"{p.name}: no fuel_system section")
    type_name = str(doc.get("type", p.stem))
    if type_total_l is None and isinstance(doc.get("fuel"), Mapping):
        type_total_l = doc["fuel"].get("usable_capacity_l")
    return build_layout(doc["fuel_system"], type_name=type_name, file=p.name, type_total_l=type_total_l)


def probe_channel_fields(slots: int = PROBE_SLOTS) -> list[str]:
    """The ``fuel_probes`` channel: volume (m^3) and density (kg/m^3) per tank slot."""
    return [f"volume_{i + 1}" for i in range(slots)] + [f"density_{i + 1}" for i in range(slots)]


# ============================================================================ commands
@dataclass(frozen=True)
class FuelCommands:
    """What the fuel computer commands: pumps running and valves open (all others off/closed)."""

    pumps_on: frozenset = frozenset()
    valves_open: frozenset = frozenset()

    @classmethod
    def of(cls, pumps: Iterable[str] = (), valves: Iterable[str] = ()) -> "FuelCommands":
        return cls(frozenset(pumps), frozenset(valves))

    def masks(self, layout: FuelLayout) -> tuple[int, int]:
        """(pump bits, valve bits) in the layout's order, for the command words."""
        pm = sum(1 << layout.pump_index[n] for n in self.pumps_on)
        vm = sum(1 << layout.valve_index[n] for n in self.valves_open)
        return pm, vm

    @classmethod
    def from_masks(cls, layout: FuelLayout, pump_mask: int, valve_mask: int) -> "FuelCommands":
        return cls(frozenset(p.name for p in layout.pumps if pump_mask >> p.index & 1),
                   frozenset(v.name for v in layout.valves if valve_mask >> v.index & 1))




def load_type_layout(aircraft: str) -> FuelLayout:
    """The layout of a type: the ``fuel_system:`` section of ``ros2_ws/aircraft/<type>.yaml``,
    checked against the type's ``fuel.usable_capacity_l``."""
    from avionics_common.aircraft import aircraft_dir

    path = aircraft_dir() / f"{str(aircraft).lower()}.yaml"
    if not path.is_file():
        raise FuelLayoutError(f"unknown aircraft type {aircraft!r}: no {path}")
    return load_layout_file(path)
