"""The aircraft's fuel system as physics the plant hosts: tanks, pumps, valves, manifolds,
the feed to each engine, transfers, jettison, leaks, and the sensors the fuel computers read.

Pure Python, SI inside (kg, m, m^3, s), deterministic (seeded sensor errors), no rclpy.
Built from the type's ``fuel_system:`` data (``ros2_ws/aircraft/<type>.yaml``, read by
:func:`avionics_common.fuel_layout.build_layout`, which the FCMCs share).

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
from typing import Mapping, Sequence

import numpy as np

from avionics_common.fuel_layout import (  # noqa: F401
    LITRE,
    MANIFOLD,
    MAX_PUMPS,
    MAX_VALVES,
    OPEN_AT,
    PROBE_SLOTS,
    DataReader,
    EngineFeedSpec,
    FuelCommands,
    FuelLayout,
    FuelLayoutError,
    GravitySpec,
    PumpSpec,
    SensorSpec,
    TankSpec,
    ValveSpec,
    build_layout,
    load_layout_file,
    probe_channel_fields,
)

__all__ = ["FuelLayoutError", "DataReader", "TankSpec", "EngineFeedSpec", "PumpSpec", "ValveSpec", "GravitySpec",
           "SensorSpec", "FuelLayout", "FuelCommands", "FuelSystem", "build_layout", "load_layout_file",
           "probe_channel_fields", "PROBE_SLOTS", "MAX_PUMPS", "MAX_VALVES", "FAILURE_KINDS",
           "check_failure", "bench_fuel_system"]

FAILURE_KINDS = {
    "leak": "a tank leaks overboard: tank=NAME, rate= kg/min (default 60)",
    "pump": "a pump fails (no pressure, no flow): pump=NAME",
    "valve": "a valve sticks where it is (or at position=open|closed): valve=NAME",
    "probe": "a tank's quantity probe reads wrong: tank=NAME, error= fraction of the reading (default 0.1)",
}
# the kinds' earlier names (fuel-core)
_ALIASES = {"pump_failure": "pump", "valve_stuck": "valve"}


def check_failure(layout: FuelLayout, f) -> None:
    """Refuses (ValueError naming the spec) a fuel-system failure whose tank, pump or valve
    this layout does not have: before the flight."""
    kind = _ALIASES.get(f.kind, f.kind)
    key, names = {"leak": ("tank", layout.tank_index), "probe": ("tank", layout.tank_index),
                  "pump": ("pump", layout.pump_index), "valve": ("valve", layout.valve_index)}.get(kind, (None, None))
    if key is None:
        raise ValueError(f"fault {f.spec()}: no fuel-system failure {f.kind!r} (kinds: {', '.join(FAILURE_KINDS)})")
    if f.params.get(key) not in names:
        raise ValueError(f"fault {f.spec()}: the {layout.type} has no {key} {f.params.get(key)!r}; "
                         f"{key}s: {', '.join(names)}")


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
        self.probe_error: dict[int, float] = {}     # failed probes: tank -> error (fraction of the reading)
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
        kind, prm = _ALIASES.get(f.kind, f.kind), f.params
        if kind == "pump":
            self.pump_failed[self._pump(prm.get("pump"))] = True
        elif kind == "probe":
            self.probe_error[self._tank(prm.get("tank"))] = float(prm.get("error", 0.1))
        elif kind == "valve":
            i = self._valve(prm.get("valve"))
            pos = prm.get("position")
            if pos not in (None, "open", "closed"):
                raise ValueError(f"valve_stuck: position={pos!r}: open or closed")
            self.valve_stuck[i] = None if pos is None else (1.0 if pos == "open" else 0.0)
            if pos is not None:
                self.valve_pos[i] = self.valve_stuck[i]
        elif kind == "leak":
            i = self._tank(prm.get("tank"))
            rate = (float(prm["rate_kg_s"]) if "rate_kg_s" in prm
                    else float(prm.get("rate", prm.get("rate_kg_min", 60.0))) / 60.0)
            if not rate > 0:
                raise ValueError(f"leak: rate {rate!r} kg/s must be positive")
            self.leaks[i] = rate
        else:
            raise ValueError(f"unknown fuel-system failure {kind!r} (known: {', '.join(FAILURE_KINDS)})")

    def clear_failure(self, f) -> None:
        kind, prm = _ALIASES.get(f.kind, f.kind), f.params
        if kind == "pump":
            self.pump_failed[self._pump(prm.get("pump"))] = False
        elif kind == "probe":
            self.probe_error.pop(self._tank(prm.get("tank")), None)
        elif kind == "valve":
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
            if i in self.probe_error:
                meas *= 1.0 + self.probe_error[i]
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
        """The fuel-system interface box's words (fsib labels), as field dicts."""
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
