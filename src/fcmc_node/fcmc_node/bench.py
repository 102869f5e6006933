"""Benchmark of the FCMC (``./avionics bench``): its logic stepped on generated inputs (a
cruise with the tanks draining at the engines' flow), no plant, no bus. Not used in flight."""
from __future__ import annotations

import time

from .fuel_management import FcmcInputs, FlightState, FuelManagement, load_layout, load_schedule


def bench_fcmc(aircraft: str = "b744", seconds: float = 1800.0, dt: float = 0.2) -> list[dict]:
    """FuelManagement.step per second at the FCMC's 200 ms period."""
    layout = load_layout(aircraft)
    fm = FuelManagement(layout, load_schedule(aircraft, layout))
    n_t, n_e = len(layout.tanks), len(layout.engines)
    rho = layout.density_kg_m3
    vol = [0.6 * t.capacity_m3 for t in layout.tanks]
    flight = FlightState(False, 0.0, 10_000.0, 0.04, None)
    ff = [0.8] * n_e
    drain = sum(ff) * dt / rho / n_t
    n = int(seconds / dt)
    t0 = time.perf_counter()
    for _ in range(n):
        vol = [max(0.0, v - drain) for v in vol]
        fm.step(dt, FcmcInputs(probe_volume_m3=vol, probe_density=[rho if t.densitometer else 0.0 for t in layout.tanks],
                               pump_low_pressure=[False] * len(layout.pumps), valve_open=[False] * len(layout.valves),
                               valve_closed=[True] * len(layout.valves), low_level_dry=[False] * n_t,
                               fuel_flow_kg_s=ff, zfw_kg=230_000.0, zfw_cg_mac=0.25, flight=flight))
    wall = time.perf_counter() - t0
    return [{"name": f"fcmc_node.FuelManagement.step ({aircraft}, 200 ms)", "value": n / wall, "unit": "steps/s",
             "higher_is_better": True}]
