"""Benchmarks of the plant (``./avionics bench``). Not used in flight."""
from __future__ import annotations

import math
import time

from .dynamics import Controls, Dynamics


def bench_flight_model(aircraft: str = "b744", steps: int = 20000) -> list[dict]:
    """Steps per second of Dynamics.step + Engines.step in cruise (no assertions; for the bench report)."""
    from avionics_common.aircraft import load_aircraft
    from avionics_common.atmosphere import StandardAtmosphere
    from avionics_common.winds import ConstantWind
    from flight_model.engines import Engines

    perf = load_aircraft(aircraft)
    atm = StandardAtmosphere()
    dyn = Dynamics(perf, atm, ConstantWind(270.0, 20.0))
    eng = Engines(perf, seed=1)
    fuel = [0.5 * t.capacity_kg for t in perf.tanks]
    mass = perf.masses.oew + 30000.0 + sum(fuel)
    h = 10000.0
    air = atm.at_altitude(h)
    v = 0.8 * air.speed_of_sound_m_s
    thrust = perf.drag_force(mass, v, air.density_kg_m3, 0.8)
    s = dyn.reset_in_flight(0.02, 1.8, h, v, 0.5, mass, fuel, thrust_n=thrust)
    lever = eng.lever_for_thrust(thrust / perf.engine.count, air, 0.8)
    eng.reset_running(lever, air, 0.8)
    c = Controls(s.pitch_rad, 0.1, (lever,) * 4, 0, False, 0.0, 0.0)

    thrust4 = (thrust / 4,) * 4
    ff4 = (1.0,) * 4

    def both(n):
        st = s
        for _ in range(n):
            out = eng.step(c.thrust_lever, air, st.mach, 0.02)
            st = dyn.step(c, out.thrust_n, out.fuel_flow_kg_s, 0.02)

    def dyn_only(n):
        for _ in range(n):
            dyn.step(c, thrust4, ff4, 0.02)

    def rate(fn):
        # best of several chunks: the machine's other load only ever slows a chunk down
        fn(200)
        chunk = max(1, steps // 5)
        best = math.inf
        for _ in range(5):
            t0 = time.perf_counter()
            fn(chunk)
            best = min(best, time.perf_counter() - t0)
        return chunk / best

    return [
        {"name": f"flight_model.Dynamics.step + Engines.step ({aircraft}, cruise)", "value": rate(both),
         "unit": "steps/s", "higher_is_better": True},
        {"name": f"flight_model.Dynamics.step ({aircraft}, cruise)", "value": rate(dyn_only),
         "unit": "steps/s", "higher_is_better": True},
    ]


def bench_crew(frames: int = 2000) -> list[dict]:
    """The crew's cost per scan: reading the cockpit (the plant's ports) and the procedures,
    on a plant lined up with three scripted FCCs (no assertions; for the bench report)."""
    import dataclasses

    from avionics_bus.testbed import TestBed
    from avionics_ros.params import FlightParams

    from .cockpit import read_cockpit
    from .core import make_plant

    plant = make_plant(dataclasses.replace(FlightParams(), zfw_kg=219_100.0, fuel_kg=15_200.0,
                                           cruise_altitude_ft=24_000.0))

    def fcc(t):
        return {"pitch_attitude_command": 0.0, "roll_attitude_command": 0.0, "thrust_lever_1": 0.0,
                "thrust_lever_2": 0.0, "thrust_lever_3": 0.0, "thrust_lever_4": 0.0,
                "fcc_status": {"channel_valid": 1}, "fma": {"lateral_mode": 1, "vertical_mode": 1}}

    bed = TestBed().with_plant(plant)
    for u in ("fcc_l", "fcc_c", "fcc_r"):
        bed.with_source(u, fcc)
    bed.run(1.0)
    runner = bed.engine.plant
    inputs = runner.inputs.inputs(runner.frame)
    cockpit = read_cockpit(inputs)

    def best(fn):
        fn()
        chunk = max(1, frames // 5)
        out = math.inf
        for _ in range(5):
            t0 = time.perf_counter()
            for _ in range(chunk):
                fn()
            out = min(out, time.perf_counter() - t0)
        return chunk / out

    return [
        {"name": "flight_model.read_cockpit (the crew's displays)", "value": best(lambda: read_cockpit(inputs)),
         "unit": "scans/s", "higher_is_better": True},
        {"name": "flight_model.Crew.step (procedures)", "value": best(lambda: plant.crew.step(cockpit, True)),
         "unit": "scans/s", "higher_is_better": True},
    ]


def bench_fuel(aircraft: str = "b744", seconds: float = 600.0) -> list[dict]:
    """The fuel system model's steps per second at the plant's 200 ms fuel step and at 20 ms."""
    from avionics_common.aircraft import load_aircraft

    from .fuel_system import bench_fuel_system

    layout = load_aircraft(aircraft).fuel_layout
    out = []
    for dt in (0.2, 0.02):
        r = bench_fuel_system(layout, seconds=seconds if dt == 0.2 else seconds / 10, dt=dt)
        out.append({"name": f"flight_model.FuelSystem.step ({aircraft}, {dt * 1000:.0f} ms)",
                    "value": r["steps_per_s"], "unit": "steps/s", "higher_is_better": True})
    return out
