"""Benchmarks of the FMC (``./avionics bench``): core steps, predictions. Not used in flight."""
from __future__ import annotations

import math
import time

from avionics_bus.units import FT
from avionics_common.aircraft import load_aircraft

from .performance import ProfileOptions, predict
from .testing import cruise_bed


def bench_fmc(seconds: float = 20.0, quick: bool = False) -> list[dict]:
    """FMC core steps per second on the test bed, in cruise with DME/DME updating (three
    IRSs, an ADC, two scanning DMEs with four channels each), LNAV and VNAV: the core alone
    (time inside ``step``) and with the bus around it (the runner's receivers and encoding
    and the bed's scripted transmitters)."""
    if quick:
        seconds = min(seconds, 3.0)
    bed, core = cruise_bed()
    bed.run(5.0)
    inner = [0.0]
    step = core.step

    def timed(inputs, dt):
        t = time.perf_counter()
        out = step(inputs, dt)
        inner[0] += time.perf_counter() - t
        return out
    core.step = timed
    n0 = core.steps
    t0 = time.perf_counter()
    bed.run(seconds)
    wall = time.perf_counter() - t0
    core.step = step
    steps = core.steps - n0
    return [{"name": "fmc_core_steps", "value": round(steps / inner[0]), "unit": "steps/s", "higher_is_better": True},
            {"name": "fmc_core_steps_with_bus", "value": round(steps / wall), "unit": "steps/s",
             "higher_is_better": True},
            {"name": "fmc_core_realtime_factor", "value": round(steps / inner[0] * 0.06, 1), "unit": "x real time",
             "higher_is_better": True}]


def bench_prediction(quick: bool = False, repeats: int = 5) -> list[dict]:
    """Milliseconds for a full prediction (ECON speeds, climb, cruise, backward descent, maximum and
    optimum altitude, reserves with the alternate flight) of the 5,880-nm WSSS-EGLL direct route
    (B744, 390 t with 170 t of fuel, FL290, CI 80; also with 2,000-ft step climbs) and of the
    1,380-nm WSSS-VHHH flight (300 t, FL350); the best of ``repeats`` runs (1 if ``quick``). The
    aircraft file is loaded and the route parsed (navigation database) before the clock starts.
    For ``avionics_cli.bench.PROVIDED``: ("fmc_node.performance", "bench_prediction")."""
    from navdata import parse_route

    perf = load_aircraft("b744")
    rows = []
    cases = (("5880nm WSSS-EGLL FL290", "WSSS DCT EGLL", 290, 390000.0, 169000.0, None),
             ("5880nm WSSS-EGLL FL290 + step climbs", "WSSS DCT EGLL", 290, 390000.0, 169000.0, 2000.0 * FT),
             ("1380nm WSSS-VHHH FL350", "WSSS DCT VHHH", 350, 300000.0, None, None))
    if quick:
        repeats = 1
    for name, text, fl, tow, fuel, step in cases:
        route = parse_route(text)
        kw = dict(cruise_altitude_m=fl * 100 * FT, cost_index_kg_min=80.0, takeoff_mass_kg=tow, fuel_kg=fuel,
                  options=ProfileOptions(step_climb_m=step))
        predict(route, perf, **kw)
        best = math.inf
        for _ in range(max(1, repeats)):
            t0 = time.perf_counter()
            predict(route, perf, **kw)
            best = min(best, time.perf_counter() - t0)
        rows.append({"name": f"fmc.predict {name}", "value": best * 1000.0, "unit": "ms", "higher_is_better": False})
    return rows
