"""The aircraft's fuel system as physics the plant hosts: tanks, pumps, valves, manifolds,
the feed to each engine, transfers, jettison, leaks, and the sensors the fuel computers read.

Pure Python, SI inside (kg, m, m^3, s), deterministic (seeded sensor errors), no rclpy.
Built from the type's ``fuel_system:`` data (:func:`build_layout`; the proposed sections
for the 747-400 and the A340-300 are in ``src/fcmc_node/fcmc_node/fuel_layouts/``).

Model
-----
* Tanks hold usable fuel (kg); ``unusable_kg`` lies below every pick-up and belongs to the
  operating empty weight: it is carried as data for weight and balance, never moved.
  Capacities are volumes; their mass follows from the loaded fuel's density.
* Engine feed: every engine has a feed line; a crossfeed valve joins it to the common
  manifold. Lines joined through open valves form one pressure zone; in each zone the
  running pumps of the highest pressure rank deliver first (equal-rank pumps share
  equally, each up to its rate and the fuel above its pick-up), the next rank supplies what
  the higher could not (the check valves of a lower-pressure pump stay shut while a higher
  one delivers: 747-400 FCOM 12.20 p.1454 pressure order "2 CWT pumps > O/J 2/3 > main
  boost pumps"). A pump whose partner (same tank, kind and outlet) is not running loses
  ``pair_pressure_loss`` of rank: "a single CWT pump cannot override O/J 2/3 nor the two
  pumps of an outboard main" (same page). What the pumps cannot deliver each engine draws
  by suction from its own tank (the suction bypass, FCOM p.1455) while that tank has fuel;
  an engine whose own tank is dry gets what is left, possibly zero (the plant flames it
  out). No altitude limit on suction feed is modelled: the FCOM only says flameout is
  possible at altitude in a climb, without figures to build a model on.
* Transfers: transfer and scavenge pumps move fuel to their destination tanks (equal
  split) while their path valve (``via``) is open and the destination has room; gravity
  transfers run through a valve at a fixed rate down to a stop level in the source.
* Jettison: pumps with a ``jettison_valve`` feed the jettison manifold through it with
  the capacity they have left after feeding the engines and transferring; the open
  nozzle valves limit the total (their ``rate_kg_s``).
* Valves travel at 1/``travel_s`` of their stroke per second and pass fuel when at least
  half open; a stuck valve stays where it is. A failed pump delivers nothing.
* Leaks: a tank loses ``rate`` kg/s down to empty (below the pick-ups too).
* Sensors (seeded, see :class:`SensorSpec`): per tank a capacitance probe (volume) and a
  densitometer where fitted; a low-level float switch per tank, independent of the probes;
  pump low-pressure switches; valve fully-open / fully-closed switches.

Mass, moment and CG: the usable fuel's mass and moment about the datum; with a zero-fuel
mass and its CG, :meth:`FuelSystem.cg_mac` gives the CG as a fraction of the MAC
((x - LEMAC) / MAC; the bus unit %mac is 100 times that).
"""
from __future__ import annotations

import math
import zlib
from dataclasses import dataclass, field
from typing import Iterable, Mapping, Sequence

import numpy as np

__all__ = ["FuelLayoutError", "DataReader", "TankSpec", "EngineFeedSpec", "PumpSpec", "ValveSpec", "GravitySpec",
           "SensorSpec", "FuelLayout", "FuelCommands", "FuelSystem", "build_layout", "load_layout_file",
           "probe_channel_fields", "PROBE_SLOTS", "MAX_PUMPS", "MAX_VALVES", "FAILURE_KINDS",
           "bench_fuel_system"]

LITRE = 1e-3            # m^3
PROBE_SLOTS = 8         # tanks one probe channel carries (the 747-400 has 8)
MAX_PUMPS = 18          # pumps one status word carries (bits 12-29 of a command word)
MAX_VALVES = 18
OPEN_AT = 0.5           # a valve passes fuel from half open
PUMP_KINDS = ("boost", "override", "transfer", "scavenge")
VALVE_KINDS = ("crossfeed", "transfer", "jettison", "nozzle", "isolation")
MANIFOLD = "manifold"

FAILURE_KINDS = {
    "pump_failure": "a pump stops (no pressure, no flow): pump=NAME",
    "valve_stuck": "a valve sticks where it is (or at position=open|closed): valve=NAME",
    "leak": "a tank leaks overboard: tank=NAME, rate_kg_min= (default 60)",
}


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
    import yaml
    from pathlib import Path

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
    """The proposed ``fuel_probes`` channel: volume (m^3) and density (kg/m^3) per tank slot."""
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


def _rng(seed: int, name: str) -> np.random.Generator:
    return np.random.default_rng([int(seed), zlib.crc32(name.encode())])


# ============================================================================ the model
class FuelSystem:
    """The fuel system of one aircraft in flight (see the module docstring)."""

    def __init__(self, layout: FuelLayout, seed: int = 0, density_kg_m3: float | None = None,
                 sensor_errors: bool = True):
        self.layout = lay = layout
        self.density = float(density_kg_m3 or layout.density_kg_m3)
        if not 700.0 <= self.density <= 900.0:
            raise FuelLayoutError(f"fuel density {self.density:g} kg/m^3 is outside 700..900")
        nt, npmp, nv, ne = len(lay.tanks), len(lay.pumps), len(lay.valves), len(lay.engines)
        self.capacity = lay.capacity_kg(self.density)
        self.mass = [0.0] * nt
        self.pump_cmd = [False] * npmp
        self.pump_failed = [False] * npmp
        self.valve_cmd = [False] * nv
        self.valve_pos = [0.0] * nv
        self.valve_stuck: dict[int, float | None] = {}
        self.leaks: dict[int, float] = {}
        self.t_s = 0.0
        self.burned_kg = [0.0] * ne
        self.jettisoned_kg = 0.0
        self.leaked_kg = 0.0
        self.removed_last_kg = 0.0       # fuel that left the aircraft in the last step (weight equation)
        self.suction = [False] * ne      # engine drew fuel by suction in the last step
        self.pump_flow = [0.0] * npmp    # kg/s each pump delivered in the last step
        self.jettison_rate = 0.0
        # precomputed topology
        self._tank_of_pump = [lay.tank_index[p.tank] for p in lay.pumps]
        self._partners = [[q.index for q in lay.pumps if q.index != p.index and q.tank == p.tank and q.kind == p.kind
                           and q.feeds == p.feeds and q.to == p.to] for p in lay.pumps]
        self._node_of_pump = [(ne if p.feeds == MANIFOLD else lay.engine_index[p.feeds]) if p.feeds else None
                              for p in lay.pumps]
        self._xfeed = [lay.valve_index[e.crossfeed] if e.crossfeed else None for e in lay.engines]
        self._own_tank = [lay.tank_index[e.tank] for e in lay.engines]
        self._via = [lay.valve_index[p.via] if p.via else None for p in lay.pumps]
        self._jv = [lay.valve_index[p.jettison_valve] if p.jettison_valve else None for p in lay.pumps]
        self._dest = [tuple(lay.tank_index[d] for d in p.to) for p in lay.pumps]
        self._gravity = [(lay.tank_index[g.source], lay.tank_index[g.dest], lay.valve_index[g.valve], g.rate_kg_s,
                          g.stop_kg) for g in lay.gravity]
        self._nozzles = [(v.index, v.rate_kg_s) for v in lay.valves if v.kind == "nozzle"]
        self._travel = [v.travel_s for v in lay.valves]
        self._feed_pumps = [i for i, p in enumerate(lay.pumps) if p.feeds]
        self._xfer_pumps = [i for i, p in enumerate(lay.pumps) if p.to]
        # sensors: biases drawn once per flight
        s = lay.sensors
        k = 1.0 if sensor_errors else 0.0
        rng = _rng(seed, f"fqis_{lay.type}")
        self._probe_scale = [k * float(rng.normal(0.0, s.probe_scale_sigma)) for _ in range(nt)]
        self._probe_offset = [k * float(rng.normal(0.0, s.probe_offset_sigma)) * t.capacity_m3 for t in lay.tanks]
        self._dens_bias = [k * float(rng.normal(0.0, s.densitometer_bias_sigma)) for _ in range(nt)]
        self._float_bias = [k * float(rng.normal(0.0, s.float_switch_sigma_kg)) for _ in range(nt)]
        self._noise_k = k
        self._noise_rng = _rng(seed, f"fqis_noise_{lay.type}")
        self._float_dry = [False] * nt

    # ------------------------------------------------------------------ loading
    def load(self, fuel_by_tank_kg) -> None:
        """Sets the usable fuel per tank (a sequence in layout order or a name -> kg mapping)."""
        names = self.layout.tank_names
        if isinstance(fuel_by_tank_kg, Mapping):
            unknown = [k for k in fuel_by_tank_kg if k not in self.layout.tank_index]
            if unknown:
                raise FuelLayoutError(f"fuel load: unknown tank {unknown[0]!r} (tanks: {', '.join(names)})")
            fuel = [fuel_by_tank_kg.get(n, 0.0) for n in names]
        else:
            fuel = list(fuel_by_tank_kg)
            if len(fuel) != len(names):
                raise FuelLayoutError(f"fuel load has {len(fuel)} entries; the {self.layout.type} has "
                                      f"{len(names)} tanks ({', '.join(names)})")
        for i, f in enumerate(fuel):
            if isinstance(f, bool) or not isinstance(f, (int, float)) or not math.isfinite(f) or f < 0:
                raise FuelLayoutError(f"fuel load: {names[i]} = {f!r}: must be a number >= 0 kg")
            if f > self.capacity[i] * (1 + 1e-9):
                raise FuelLayoutError(f"fuel load: {names[i]} = {f:.0f} kg is above the tank's capacity "
                                      f"{self.capacity[i]:.0f} kg")
        self.mass = [min(float(f), c) for f, c in zip(fuel, self.capacity)]

    def distribution(self, fuel_kg: float) -> list[float]:
        """Fuel per tank for a total, filled group by group in the layout's loading order
        (within a group in proportion to capacity). Raises if above the total capacity."""
        total = sum(self.capacity)
        if isinstance(fuel_kg, bool) or not isinstance(fuel_kg, (int, float)) or not math.isfinite(fuel_kg) or fuel_kg < 0:
            raise FuelLayoutError(f"fuel load {fuel_kg!r} kg must be a number >= 0")
        if fuel_kg > total * (1 + 1e-9):
            raise FuelLayoutError(f"fuel load {fuel_kg:.0f} kg is above the {self.layout.type} capacity {total:.0f} kg")
        out = [0.0] * len(self.capacity)
        left = float(fuel_kg)
        for group in self.layout.loading:
            idx = [self.layout.tank_index[n] for n in group]
            room = sum(self.capacity[i] for i in idx)
            take = min(left, room)
            for i in idx:
                out[i] = take * self.capacity[i] / room
            left -= take
        return out

    def load_total(self, fuel_kg: float) -> None:
        self.load(self.distribution(fuel_kg))

    # ------------------------------------------------------------------ commands and failures
    def command(self, commands: FuelCommands) -> None:
        lay = self.layout
        for n in commands.pumps_on:
            if n not in lay.pump_index:
                raise KeyError(f"no pump {n!r} in the {lay.type} fuel system")
        for n in commands.valves_open:
            if n not in lay.valve_index:
                raise KeyError(f"no valve {n!r} in the {lay.type} fuel system")
        self.pump_cmd = [p.name in commands.pumps_on for p in lay.pumps]
        self.valve_cmd = [v.name in commands.valves_open for v in lay.valves]

    def apply_failure(self, f) -> None:
        """A :class:`avionics_bus.failures.Failure` of :data:`FAILURE_KINDS`."""
        kind, prm = f.kind, f.params
        if kind == "pump_failure":
            self.pump_failed[self._pump(prm.get("pump"))] = True
        elif kind == "valve_stuck":
            i = self._valve(prm.get("valve"))
            pos = prm.get("position")
            if pos not in (None, "open", "closed"):
                raise ValueError(f"valve_stuck: position={pos!r}: open or closed")
            self.valve_stuck[i] = None if pos is None else (1.0 if pos == "open" else 0.0)
            if pos is not None:
                self.valve_pos[i] = self.valve_stuck[i]
        elif kind == "leak":
            i = self._tank(prm.get("tank"))
            rate = float(prm["rate_kg_s"]) if "rate_kg_s" in prm else float(prm.get("rate_kg_min", 60.0)) / 60.0
            if not rate > 0:
                raise ValueError(f"leak: rate {rate!r} kg/s must be positive")
            self.leaks[i] = rate
        else:
            raise ValueError(f"unknown fuel-system failure {kind!r} (known: {', '.join(FAILURE_KINDS)})")

    def clear_failure(self, f) -> None:
        kind, prm = f.kind, f.params
        if kind == "pump_failure":
            self.pump_failed[self._pump(prm.get("pump"))] = False
        elif kind == "valve_stuck":
            self.valve_stuck.pop(self._valve(prm.get("valve")), None)
        elif kind == "leak":
            self.leaks.pop(self._tank(prm.get("tank")), None)

    def _pump(self, name) -> int:
        if name not in self.layout.pump_index:
            raise ValueError(f"pump={name!r}: no such pump (pumps: {', '.join(self.layout.pump_index)})")
        return self.layout.pump_index[name]

    def _valve(self, name) -> int:
        if name not in self.layout.valve_index:
            raise ValueError(f"valve={name!r}: no such valve (valves: {', '.join(self.layout.valve_index)})")
        return self.layout.valve_index[name]

    def _tank(self, name) -> int:
        if name not in self.layout.tank_index:
            raise ValueError(f"tank={name!r}: no such tank (tanks: {', '.join(self.layout.tank_index)})")
        return self.layout.tank_index[name]

    # ------------------------------------------------------------------ state
    @property
    def tank_kg(self) -> tuple[float, ...]:
        return tuple(self.mass)

    @property
    def fuel_kg(self) -> float:
        return sum(self.mass)

    @property
    def moment_kg_m(self) -> float:
        return sum(m * t.arm_m for m, t in zip(self.mass, self.layout.tanks))

    def cg_arm_m(self, zero_fuel_mass_kg: float, zero_fuel_cg_mac: float) -> float:
        """The aircraft's CG (m aft of the datum) from the zero-fuel mass and its CG (fraction of MAC)."""
        m = zero_fuel_mass_kg + self.fuel_kg
        return (zero_fuel_mass_kg * self.layout.arm_of_mac(zero_fuel_cg_mac) + self.moment_kg_m) / m

    def cg_mac(self, zero_fuel_mass_kg: float, zero_fuel_cg_mac: float) -> float:
        return self.layout.mac_fraction(self.cg_arm_m(zero_fuel_mass_kg, zero_fuel_cg_mac))

    def valve_open(self, name: str) -> bool:
        return self.valve_pos[self.layout.valve_index[name]] >= OPEN_AT

    def pump_running(self, i: int) -> bool:
        """Commanded, not failed and covered: it makes pressure (delivering or not)."""
        return self.pump_cmd[i] and not self.pump_failed[i] and \
            self.mass[self._tank_of_pump[i]] > self.layout.pumps[i].pickup_kg + 1e-6

    # ------------------------------------------------------------------ the step
    def step(self, dt: float, engine_demand_kg_s: Sequence[float], commands: FuelCommands | None = None) -> list[float]:
        """Advances ``dt`` s; returns the fuel delivered to each engine (kg/s)."""
        lay = self.layout
        ne = len(lay.engines)
        if not (isinstance(dt, (int, float)) and math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt={dt!r} must be a positive number of seconds")
        if len(engine_demand_kg_s) != ne:
            raise ValueError(f"engine_demand_kg_s has {len(engine_demand_kg_s)} entries; the {lay.type} has {ne} engines")
        demand = []
        for i, q in enumerate(engine_demand_kg_s):
            if isinstance(q, bool) or not isinstance(q, (int, float)) or not math.isfinite(q) or q < 0:
                raise ValueError(f"engine_demand_kg_s[{i}]={q!r} must be a number >= 0")
            demand.append(float(q))
        if commands is not None:
            self.command(commands)
        self._move_valves(dt)
        pos = self.valve_pos
        left = list(self.mass)                  # kg still available this step
        npmp = len(lay.pumps)
        running = [self.pump_running(i) for i in range(npmp)]
        flow = [0.0] * npmp                     # kg/s
        pumps = lay.pumps

        pumps_pickup = [p.pickup_kg for p in pumps]

        def draw(i: int, want: float) -> float:
            """Pump i delivers up to ``want`` kg/s more; returns what it gave."""
            t = self._tank_of_pump[i]
            cap = min(pumps[i].rate_kg_s - flow[i], max(0.0, left[t] - pumps_pickup[i]) / dt)
            give = min(want, max(0.0, cap))
            flow[i] += give
            left[t] -= give * dt
            return give

        # --- engine feed: pressure zones (engine lines + manifold joined by open crossfeeds)
        parent = list(range(ne + 1))

        def find(a):
            while parent[a] != a:
                parent[a] = parent[parent[a]]
                a = parent[a]
            return a

        for e, v in enumerate(self._xfeed):
            if v is not None and pos[v] >= OPEN_AT:
                parent[find(e)] = find(ne)
        delivered = [0.0] * ne
        zones: dict[int, list[int]] = {}
        for e in range(ne):
            zones.setdefault(find(e), []).append(e)
        for root, members in zones.items():
            need = sum(demand[e] for e in members)
            if need <= 0.0:
                continue
            srcs = [i for i in self._feed_pumps if running[i] and find(self._node_of_pump[i]) == root]
            supplied = 0.0
            if srcs:
                levels: dict[float, list[int]] = {}
                for i in srcs:
                    lvl = pumps[i].rank
                    if any(not running[j] for j in self._partners[i]):
                        lvl -= lay.pair_pressure_loss
                    levels.setdefault(lvl, []).append(i)
                for lvl in sorted(levels, reverse=True):
                    group = levels[lvl]
                    rest = need - supplied
                    for _ in range(len(group)):      # water-filling among equal pressures
                        if rest <= 1e-12:
                            break
                        live = [i for i in group if flow[i] < pumps[i].rate_kg_s - 1e-12
                                and left[self._tank_of_pump[i]] - pumps_pickup[i] > 1e-9]
                        if not live:
                            break
                        share = rest / len(live)
                        for i in live:
                            rest -= draw(i, share)
                    supplied = need - rest
                    if supplied >= need - 1e-12:
                        break
            frac = min(1.0, supplied / need)
            for e in members:
                delivered[e] = demand[e] * frac
        # suction feed from the engine's own tank for what the pumps could not deliver
        suction = [False] * ne
        for e in range(ne):
            short = demand[e] - delivered[e]
            if short > 1e-12:
                t = self._own_tank[e]
                take = min(short, left[t] / dt)
                if take > 0.0:
                    left[t] -= take * dt
                    delivered[e] += take
                    suction[e] = True
        self.suction = suction
        # --- pump transfers
        inflow = [0.0] * len(left)
        for i in self._xfer_pumps:
            if not running[i]:
                continue
            v = self._via[i]
            if v is not None and pos[v] < OPEN_AT:
                continue
            dests = self._dest[i]
            room = [max(0.0, self.capacity[d] - self.mass[d] - inflow[d] * dt) for d in dests]
            want = min(sum(room) / dt, pumps[i].rate_kg_s)
            got = draw(i, want)
            if got > 0.0:
                per = [got * r / sum(room) for r in room]
                for d, q in zip(dests, per):
                    inflow[d] += q
        # --- gravity transfers
        for src, dst, v, rate, stop in self._gravity:
            if pos[v] < OPEN_AT:
                continue
            room = max(0.0, self.capacity[dst] - self.mass[dst] - inflow[dst] * dt)
            q = min(rate, max(0.0, left[src] - stop) / dt, room / dt)
            if q > 0.0:
                left[src] -= q * dt
                inflow[dst] += q
        # --- jettison: the pumps' spare capacity through open jettison valves, up to the nozzles
        nozzle_cap = sum(rate for v, rate in self._nozzles if pos[v] >= OPEN_AT)
        jett = 0.0
        if nozzle_cap > 0.0:
            spare = {}
            for i in range(npmp):
                jv = self._jv[i]
                if jv is not None and running[i] and pos[jv] >= OPEN_AT:
                    t = self._tank_of_pump[i]
                    spare[i] = max(0.0, min(pumps[i].rate_kg_s - flow[i], (left[t] - pumps_pickup[i]) / dt))
            total = sum(spare.values())
            if total > 0.0:
                scale = min(1.0, nozzle_cap / total)
                for i, s in spare.items():
                    jett += draw(i, s * scale)
        self.jettison_rate = jett
        # --- leaks
        leaked = 0.0
        for t, rate in self.leaks.items():
            q = min(rate, left[t] / dt)
            left[t] -= q * dt
            leaked += q * dt
        # --- integrate
        for t in range(len(left)):
            m = left[t] + inflow[t] * dt
            self.mass[t] = 0.0 if m < 1e-9 else min(m, self.capacity[t])
        self.pump_flow = flow
        burned = 0.0
        for e in range(ne):
            self.burned_kg[e] += delivered[e] * dt
            burned += delivered[e] * dt
        self.jettisoned_kg += jett * dt
        self.leaked_kg += leaked
        self.removed_last_kg = burned + jett * dt + leaked
        self.t_s += dt
        return delivered

    def _move_valves(self, dt: float) -> None:
        for i, cmd in enumerate(self.valve_cmd):
            if i in self.valve_stuck:
                continue
            target = 1.0 if cmd else 0.0
            p = self.valve_pos[i]
            if p != target:
                stepv = dt / self._travel[i]
                p = min(target, p + stepv) if target > p else max(target, p - stepv)
                self.valve_pos[i] = p

    # ------------------------------------------------------------------ sensors
    def probe_readings(self, slots: int = PROBE_SLOTS) -> tuple[float, ...]:
        """The ``fuel_probes`` channel: ``volume_1..slots`` (m^3, capacitance probes) then
        ``density_1..slots`` (kg/m^3; 0 = no densitometer or uncovered), tanks in layout order."""
        lay, s = self.layout, self.layout.sensors
        n = len(lay.tanks)
        noise = self._noise_rng.normal(0.0, 1.0, size=2 * n) * self._noise_k
        vol, dens = [0.0] * slots, [0.0] * slots
        for i, t in enumerate(lay.tanks):
            v = self.mass[i] / self.density
            # slosh noise grows with the depth of fuel (none in a dry tank): sqrt of the fill
            slosh = s.probe_noise_sigma * t.capacity_m3 * math.sqrt(min(1.0, v / t.capacity_m3))
            meas = v * (1.0 + self._probe_scale[i]) + self._probe_offset[i] + float(noise[i]) * slosh
            vol[i] = meas if meas > 0.0 else 0.0
            if t.densitometer and v >= s.densitometer_min_fraction * t.capacity_m3:
                dens[i] = self.density * (1.0 + self._dens_bias[i] + float(noise[n + i]) * s.densitometer_noise_sigma)
        return tuple(vol + dens)

    def legacy_probe_readings(self, width: int = PROBE_SLOTS) -> tuple[float, ...]:
        """Mass per tank (kg) as the channel carries it today (``tank_1..8``)."""
        vol = self.probe_readings(width)
        out = []
        dvals = [d for d in vol[width:width + len(self.layout.tanks)] if d > 0.0]
        mean_d = sum(dvals) / len(dvals) if dvals else self.density
        for i in range(width):
            d = vol[width + i] or mean_d
            out.append(vol[i] * d if i < len(self.layout.tanks) else 0.0)
        return tuple(out)

    def low_level_dry(self) -> list[bool]:
        """Float switches: True when the fuel is below the switch (independent of the probes)."""
        s = self.layout.sensors
        out = self._float_dry
        for i, t in enumerate(self.layout.tanks):
            if t.low_level_kg is None:
                out[i] = False
                continue
            trip = t.low_level_kg + self._float_bias[i]
            if out[i]:
                out[i] = self.mass[i] < trip + s.float_switch_hysteresis_kg
            else:
                out[i] = self.mass[i] < trip
        return list(out)

    def pump_low_pressure(self) -> list[bool]:
        return [not self.pump_running(i) for i in range(len(self.layout.pumps))]

    def valve_switches(self) -> tuple[list[bool], list[bool]]:
        """(fully open, fully closed) per valve."""
        return [p >= 0.999 for p in self.valve_pos], [p <= 0.001 for p in self.valve_pos]

    def discretes(self) -> dict[str, dict[str, int]]:
        """The fuel-system interface box's words (proposed fsib labels), as field dicts."""
        lp = self.pump_low_pressure()
        op, cl = self.valve_switches()
        dry = self.low_level_dry()
        return {"fuel_pump_pressure": {"low_pressure": sum(1 << i for i, b in enumerate(lp) if b)},
                "fuel_valves_open": {"open": sum(1 << i for i, b in enumerate(op) if b)},
                "fuel_valves_closed": {"closed": sum(1 << i for i, b in enumerate(cl) if b)},
                "fuel_low_level": {"dry": sum(1 << i for i, b in enumerate(dry) if b)}}


# ============================================================================ benchmark
def bench_fuel_system(layout: FuelLayout, seconds: float = 3600.0, dt: float = 0.02) -> dict:
    """Model steps per second (20 ms steps, four engines at cruise flow, probes at 5 Hz)."""
    import time

    fs = FuelSystem(layout, seed=1)
    fs.load_total(0.6 * sum(fs.capacity))
    cmd = FuelCommands.of([p.name for p in layout.pumps if p.kind == "boost"],
                          [v.name for v in layout.valves if v.kind == "crossfeed"])
    demand = [0.8] * len(layout.engines)
    n = int(seconds / dt)
    t0 = time.perf_counter()
    for k in range(n):
        fs.step(dt, demand, cmd if k == 0 else None)
        if k % 10 == 0:
            fs.probe_readings()
    wall = time.perf_counter() - t0
    return {"steps_per_s": n / wall, "steps": n}
