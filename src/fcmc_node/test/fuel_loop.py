"""The fuel system model and one FCMC in a closed loop, without the plant or the bus: a simple
flight profile sets the engines' fuel demand and the flight state; the model's probe
readings and discretes go to the FCMC, its commands back to the model. Used by the tests
(whole-flight burns, accuracy, leak detection) and by :func:`bench_steps`.

The profile is deliberately simple (figures estimated, not from a performance manual):
taxi with take-off flaps, take-off, climb at 8 deg pitch to the cruise level, cruise at a
fuel flow proportional to the gross weight (747-400 about 9.5e-6 /s, i.e. 12 t/h at 350 t;
A340-300 about 7.5e-6 /s), descent at idle when the fuel reaches ``landing_fuel_kg`` plus
the descent's fuel, approach with landing flaps, landing.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from fcmc_node.fuel_management import FcmcInputs, FlightState, FuelManagement, load_layout, load_schedule
from flight_model.fuel_system import FuelSystem

FT = 0.3048
DEG = 0.017453292519943295

# per type: ZFW kg, ZFW CG (fraction of MAC), take-off and climb flow per engine kg/s,
# cruise flow per kg of gross weight (all engines) 1/s, idle flow per engine kg/s, cruise ft
TYPE_PROFILE = {
    "b744": dict(zfw_kg=230_000.0, zfw_cg_mac=0.25, takeoff_kg_s=3.0, climb_kg_s=2.2, cruise_per_kg=9.5e-6,
                 idle_kg_s=0.30, taxi_kg_s=0.25, cruise_ft=35_000.0, takeoff_flap=20.0, landing_flap=30.0),
    "a343": dict(zfw_kg=170_000.0, zfw_cg_mac=0.27, takeoff_kg_s=1.6, climb_kg_s=1.2, cruise_per_kg=7.5e-6,
                 idle_kg_s=0.15, taxi_kg_s=0.12, cruise_ft=37_000.0, takeoff_flap=20.0, landing_flap=32.0),
}


@dataclass
class Profile:
    """Phase machine: ``at(t, fob_kg, gw_kg) -> (demand per engine, FlightState, phase)``."""

    aircraft: str
    landing_fuel_kg: float = 12_000.0
    taxi_s: float = 600.0
    takeoff_s: float = 60.0
    climb_s: float = 1500.0
    descent_s: float = 1200.0
    approach_s: float = 600.0
    phase: str = "taxi"
    t_phase: float = 0.0
    ended: bool = False
    p: dict = field(default_factory=dict)

    def __post_init__(self):
        self.p = dict(TYPE_PROFILE[self.aircraft])

    def at(self, t: float, fob_kg: float, gw_kg: float, n_engines: int = 4):
        p = self.p
        el = t - self.t_phase
        ph = self.phase
        nxt = {"taxi": ("takeoff", self.taxi_s), "takeoff": ("climb", self.takeoff_s), "climb": ("cruise", self.climb_s),
               "descent": ("approach", self.descent_s), "approach": ("landed", self.approach_s)}
        if ph in nxt and el >= nxt[ph][1]:
            self.phase, self.t_phase, el = nxt[ph][0], t, 0.0
        end_fuel = self.landing_fuel_kg + (self.descent_s + self.approach_s) * n_engines * p["idle_kg_s"] * 1.5
        if self.phase == "cruise" and fob_kg <= end_fuel:
            self.phase, self.t_phase, el = "descent", t, 0.0
        ph = self.phase
        cruise_m = p["cruise_ft"] * FT
        if ph == "taxi":
            ff, fs = p["taxi_kg_s"], FlightState(True, p["takeoff_flap"] * DEG if el > 60 else 0.0, 0.0, 0.0, None)
        elif ph == "takeoff":
            ff, fs = p["takeoff_kg_s"], FlightState(el < 40, p["takeoff_flap"] * DEG, 0.0, 0.0 if el < 35 else 8 * DEG, None)
        elif ph == "climb":
            frac = min(1.0, el / self.climb_s)
            flap = p["takeoff_flap"] * DEG * max(0.0, 1.0 - el / 120.0)
            ff = p["climb_kg_s"] - 0.6 * frac
            fs = FlightState(False, flap, cruise_m * frac, 8 * DEG, None)
        elif ph == "cruise":
            ff = p["cruise_per_kg"] * gw_kg / n_engines
            ttd = (fob_kg - end_fuel) / (ff * n_engines) + self.descent_s + self.approach_s   # the FMS's estimate
            fs = FlightState(False, 0.0, cruise_m, 2.5 * DEG, ttd)
        elif ph == "descent":
            frac = min(1.0, el / self.descent_s)
            ff = p["idle_kg_s"]
            fs = FlightState(False, 0.0, cruise_m * (1 - frac) + 3000 * FT * frac, -2 * DEG,
                             max(0.0, self.descent_s + self.approach_s - el))
        elif ph == "approach":
            ff = p["idle_kg_s"] * 1.8
            fs = FlightState(False, p["landing_flap"] * DEG, 1500 * FT, 2 * DEG, max(0.0, self.approach_s - el))
        else:
            self.ended = True
            ff, fs = 0.0, FlightState(True, 0.0, 0.0, 0.0, 0.0)
        return [ff] * n_engines, fs, ph


@dataclass
class Trace:
    """What a run recorded, one row every ``record_s``."""

    t: list = field(default_factory=list)
    phase: list = field(default_factory=list)
    true_tanks: list = field(default_factory=list)
    true_fob: list = field(default_factory=list)
    true_cg: list = field(default_factory=list)
    fcmc: list = field(default_factory=list)          # FcmcResult
    commands: list = field(default_factory=list)
    delivered: list = field(default_factory=list)
    leak_first_s: float | None = None


def make_pair(aircraft: str, seed: int = 1, sensor_errors: bool = True):
    layout = load_layout(aircraft)
    schedule = load_schedule(aircraft, layout)
    return FuelSystem(layout, seed=seed, sensor_errors=sensor_errors), FuelManagement(layout, schedule)


def fcmc_inputs(fs: FuelSystem, ff, zfw_kg, zfw_cg_mac, flight: FlightState) -> FcmcInputs:
    n = len(fs.layout.tanks)
    ch = fs.probe_readings()
    slots = len(ch) // 2
    op, cl = fs.valve_switches()
    return FcmcInputs(probe_volume_m3=ch[:n], probe_density=ch[slots:slots + n], pump_low_pressure=fs.pump_low_pressure(),
                      valve_open=op, valve_closed=cl, low_level_dry=fs.low_level_dry(), fuel_flow_kg_s=list(ff),
                      zfw_kg=zfw_kg, zfw_cg_mac=zfw_cg_mac, flight=flight)


def run_flight(aircraft: str, fuel_kg: float, seed: int = 1, dt: float = 1.0, sensor_errors: bool = True,
               leak: tuple[str, float, float] | None = None, record_s: float = 60.0, max_s: float = 20 * 3600.0,
               profile: Profile | None = None, events=()) -> Trace:
    """A whole flight. ``leak``: (tank, rate kg/s, start s). ``events``: (time s, callable(fs, fcmc))."""
    fs, fm = make_pair(aircraft, seed, sensor_errors)
    fs.load_total(fuel_kg)
    prof = profile or Profile(aircraft)
    zfw, zcg = prof.p["zfw_kg"], prof.p["zfw_cg_mac"]
    ne = len(fs.layout.engines)
    tr = Trace()
    delivered = [0.0] * ne
    t, next_rec = 0.0, 0.0
    pending = sorted(events, key=lambda e: e[0])
    from avionics_bus.failures import Failure

    leak_on = False
    while t < max_s and not prof.ended:
        demand, flight, phase = prof.at(t, fs.fuel_kg, zfw + fs.fuel_kg, ne)
        if leak is not None and not leak_on and t >= leak[2]:
            fs.apply_failure(Failure("fsib_1", "leak", t, {"tank": leak[0], "rate_kg_s": leak[1]}))
            leak_on = True
        while pending and pending[0][0] <= t:
            pending.pop(0)[1](fs, fm)
        res = fm.step(dt, fcmc_inputs(fs, delivered, zfw, zcg, flight))
        if res.alerts.leak and tr.leak_first_s is None:
            tr.leak_first_s = t
        delivered = fs.step(dt, demand, res.commands)
        t += dt
        if t >= next_rec:
            next_rec += record_s
            tr.t.append(t)
            tr.phase.append(phase)
            tr.true_tanks.append(fs.tank_kg)
            tr.true_fob.append(fs.fuel_kg)
            tr.true_cg.append(fs.cg_mac(zfw, zcg))
            tr.fcmc.append(res)
            tr.commands.append(res.commands)
            tr.delivered.append(tuple(delivered))
    return tr


