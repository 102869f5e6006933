"""The FMC's optimisations: ECON cruise Mach, ECON climb and descent CAS (cost index), the
maximum altitude (thrust and buffet limits), the optimum altitude, the holding fuel flow.
"""
from __future__ import annotations

import math

from avionics_bus.units import FT, G0, KT, NM
from avionics_bus.units import FT_PER_MIN as FPM
from avionics_common.aircraft import AircraftPerformance, load_aircraft

from .perf_model import _cas_to_mach, _Model, buffet_cl
from .perf_types import CI_MAX_KG_MIN, CostIndexError, MaxAltitude, ProfileOptions, SpeedSchedule
from .profile import _Profile
from .profile_state import _ClimbCeiling, _Rec, _St


# ============================================================================ ECON, altitudes
def _cruise_cost_per_m(md: _Model, hp, mass, mach, ci_kg_s, along=0.0, cross=0.0):
    air = md.air(hp)
    v = mach * air.a
    d = md.drag(mass, v, air)
    ff = md.fuel_flow(d, air, mach)
    gs = math.sqrt(max(v * v - cross * cross, 1.0)) + along
    return (ff + ci_kg_s) / max(gs, 1.0), ff, gs, d


def _golden(f, lo, hi, tol):
    """Minimise a unimodal f on [lo, hi] (golden section)."""
    r = (math.sqrt(5.0) - 1.0) / 2.0
    a, b = lo, hi
    c, d = b - r * (b - a), a + r * (b - a)
    fc, fd = f(c), f(d)
    while b - a > tol:
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - r * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + r * (b - a)
            fd = f(d)
    return 0.5 * (a + b)


def _residual_climb(md: _Model, hp, mass, mach):
    """Rate of climb (m/s, pressure altitude) at the max-cruise rating at constant Mach (eq. 3.50)."""
    air = md.air(hp)
    v = mach * air.a
    dvdh = mach * (md.air(hp + 50.0).a - md.air(hp - 50.0).a) / 100.0
    t = md.thrust("max_cruise", air, mach)
    d = md.drag(mass, v, air)
    return ((t - d) * v / (mass * G0)) / (air.ratio + v / G0 * dvdh)


def _mach_bounds(md: _Model, hp, mass, residual_m_s=300.0 * FPM):
    """The Mach range of the ECON search at a level: from 0.60 (or the lowest Mach with a 300 ft/min
    residual climb at max cruise) to the lowest of MMO - 0.02, M(VMO - 10 kt) and the highest Mach
    with that residual climb (the same margin as the maximum altitude). The climb margin peaks at an
    intermediate Mach, so the feasible interval is found on a 0.01 grid and its ends refined."""
    perf = md.perf
    air = md.air(hp)
    hi = min(perf.limits.mmo - 0.02, _cas_to_mach(perf.limits.vmo_cas - 10.0 * KT, air.p))
    lo = 0.60
    if hi <= lo:
        return hi, hi

    def excess(m):
        return _residual_climb(md, hp, mass, m) - residual_m_s

    n = max(2, int((hi - lo) / 0.01) + 1)
    grid = [lo + (hi - lo) * k / (n - 1) for k in range(n)]
    ex = [excess(m) for m in grid]
    ok = [k for k in range(n) if ex[k] >= 0.0]
    if not ok:
        best = grid[max(range(n), key=lambda k: ex[k])]
        return best, best

    def refine(a, b):  # excess(a) >= 0 > excess(b)
        for _ in range(25):
            c = 0.5 * (a + b)
            if excess(c) >= 0.0:
                a = c
            else:
                b = c
        return a

    k_lo, k_hi = ok[0], ok[-1]
    m_lo = grid[k_lo] if k_lo == 0 else refine(grid[k_lo], grid[k_lo - 1])
    m_hi = grid[k_hi] if k_hi == n - 1 else refine(grid[k_hi], grid[k_hi + 1])
    return m_lo, m_hi


def _econ_mach(md: _Model, hp, mass, ci_kg_min, along=0.0, cross=0.0):
    lo, hi = _mach_bounds(md, hp, mass)
    if hi <= lo:
        return lo
    ci = ci_kg_min / 60.0
    m = _golden(lambda x: _cruise_cost_per_m(md, hp, mass, x, ci, along, cross)[0], lo, hi, 2e-4)
    return round(min(max(m, lo), hi), 3)


def _check_ci(ci):
    if ci is None or isinstance(ci, bool) or not isinstance(ci, (int, float)) or not math.isfinite(ci) \
            or not 0.0 <= ci <= CI_MAX_KG_MIN:
        raise CostIndexError(f"cost index {ci!r} must be within 0..{CI_MAX_KG_MIN:g} kg/min", "INVALID ENTRY")
    return float(ci)


def econ_mach(perf: AircraftPerformance | str, pressure_altitude_m: float, mass_kg: float,
              cost_index_kg_min: float, isa_deviation_k: float = 0.0, tailwind_m_s: float = 0.0) -> float:
    """ECON cruise Mach: argmin over Mach of (fuel flow + CI) / ground speed (eq. 3.73-3.74)."""
    perf = load_aircraft(perf) if isinstance(perf, str) else perf
    ci = _check_ci(cost_index_kg_min)
    return _econ_mach(_Model(perf, isa_deviation_k), pressure_altitude_m, mass_kg, ci, tailwind_m_s)


def _max_altitude(md: _Model, mass, mach, residual_m_s=300.0 * FPM, margin_g=1.3) -> MaxAltitude:
    perf = md.perf
    top = perf.limits.max_operating_altitude
    lo_h = 5000.0

    def climb_rate(hp):
        return _residual_climb(md, hp, mass, mach)                         # eq. 3.50 at constant Mach

    def buffet_margin(hp):
        air = md.air(hp)
        v = mach * air.a
        cl = perf.lift_coefficient(mass, v, air.rho, margin_g)
        return buffet_cl(perf, mach) - cl

    def highest(f, hi):
        if f(hi) >= 0.0:
            return hi
        if f(lo_h) < 0.0:
            return lo_h
        a, b = lo_h, hi
        for _ in range(40):
            c = 0.5 * (a + b)
            if f(c) >= 0.0:
                a = c
            else:
                b = c
        return a

    thrust = highest(lambda h: climb_rate(h) - residual_m_s, top + 5000.0 * FT)
    buffet = highest(buffet_margin, top + 10000.0 * FT)
    alt = min(thrust, buffet, top)
    limit = "certified" if alt == top else ("thrust" if thrust <= buffet else "buffet")
    return MaxAltitude(alt, thrust, buffet, top, limit)


def maximum_altitude(perf: AircraftPerformance | str, mass_kg: float, mach: float, isa_deviation_k: float = 0.0,
                     residual_climb_fpm: float = 300.0, buffet_margin_g: float = 1.3) -> MaxAltitude:
    """Maximum altitude at a weight and Mach: thrust limit (max cruise, 300 ft/min residual),
    buffet limit (1.3 g margin) and the certified ceiling, whichever is lowest."""
    perf = load_aircraft(perf) if isinstance(perf, str) else perf
    return _max_altitude(_Model(perf, isa_deviation_k), mass_kg, mach, residual_climb_fpm * FPM, buffet_margin_g)


def _optimum_altitude(md: _Model, mass, ci_kg_min, mach=None, h_max=None):
    """Best specific range (still air) at the ECON Mach of each level (or a fixed Mach)."""
    if h_max is None:
        m_ref = mach if mach is not None else _econ_mach(md, 10000.0, mass, ci_kg_min)
        h_max = _max_altitude(md, mass, m_ref).altitude_m
    lo = min(20000.0 * FT, h_max - 100.0)

    def neg_sr(hp):
        m = mach if mach is not None else _econ_mach(md, hp, mass, ci_kg_min)
        air = md.air(hp)
        v = m * air.a
        ff = md.fuel_flow(md.drag(mass, v, air), air, m)
        return -v / ff

    return _golden(neg_sr, lo, h_max, 30.0)


def optimum_altitude(perf: AircraftPerformance | str, mass_kg: float, cost_index_kg_min: float,
                     isa_deviation_k: float = 0.0, mach: float | None = None) -> float:
    """Optimum altitude (pressure altitude, m): best specific range for the weight."""
    perf = load_aircraft(perf) if isinstance(perf, str) else perf
    ci = _check_ci(cost_index_kg_min)
    return _optimum_altitude(_Model(perf, isa_deviation_k), mass_kg, ci, mach)


def _econ_climb_cas(md: _Model, opts, h_cr, mass, mach, ci_kg_min, dep_hp):
    """ECON climb CAS: minimise fuel + CI * time, 10,000 ft to the cruise level (documented rule)."""
    perf = md.perf
    ci = ci_kg_min / 60.0
    cost_cr = _cruise_cost_per_m(md, h_cr, mass, mach, ci)[0]
    d_ref = 250.0 * NM
    h_lim = max(opts.speed_limit_altitude_m, dep_hp + opts.acceleration_height_m)
    if h_cr <= h_lim + 100.0:
        return min(opts.speed_limit_cas_m_s, perf.limits.vmo_cas - 10.0 * KT)

    def cost(cas):
        sp = SpeedSchedule(cas, mach, mach, cas, mach)
        pr = _Profile(md, opts, sp, 1e9, dep_hp, dep_hp, [], [])
        v0 = md.tas(max(opts.speed_limit_cas_m_s, 1.3 * md.vs1g(mass, 0) + 5.0 * KT), md.air(h_lim))
        st = _St(0.0, 0.0, h_lim, v0, mass, 0.0)
        try:
            pr._forward(st, h_cr, _Rec())
        except _ClimbCeiling:
            return 1e12
        return st.f + ci * st.t + (d_ref - st.s) * cost_cr

    lo, hi = 260.0 * KT, perf.limits.vmo_cas - 10.0 * KT
    return round(_golden(cost, lo, hi, 1.0 * KT) / KT) * KT


def _econ_descent_cas(md: _Model, opts, h_cr, mass, mach, ci_kg_min, arr_hp):
    perf = md.perf
    ci = ci_kg_min / 60.0
    cost_cr = _cruise_cost_per_m(md, h_cr, mass, mach, ci)[0]
    d_ref = 200.0 * NM
    h_lim = opts.speed_limit_altitude_m
    if h_cr <= h_lim + 100.0:
        return min(opts.speed_limit_cas_m_s, perf.limits.vmo_cas - 10.0 * KT)

    def cost(cas):
        sp = SpeedSchedule(cas, mach, mach, cas, mach)
        pr = _Profile(md, opts, sp, 1e9, arr_hp, arr_hp, [], [])
        v0 = md.tas(max(opts.speed_limit_cas_m_s, 1.3 * md.vs1g(mass, 0) + 5.0 * KT), md.air(h_lim))
        st = _St(0.0, 0.0, h_lim, v0, mass, 0.0)
        pr._backward(st, h_cr, _Rec(), ())
        return st.f + ci * st.t + (d_ref - st.s) * cost_cr

    lo, hi = 250.0 * KT, perf.limits.vmo_cas - 10.0 * KT
    return round(_golden(cost, lo, hi, 1.0 * KT) / KT) * KT


def econ_speeds(perf: AircraftPerformance | str, cruise_altitude_m: float, mass_kg: float,
                cost_index_kg_min: float, isa_deviation_k: float = 0.0,
                landing_mass_kg: float | None = None) -> SpeedSchedule:
    """The ECON climb CAS/Mach, cruise Mach and descent Mach/CAS for a cost index (kg/min)."""
    perf = load_aircraft(perf) if isinstance(perf, str) else perf
    ci = _check_ci(cost_index_kg_min)
    md = _Model(perf, isa_deviation_k)
    opts = ProfileOptions()
    mach = _econ_mach(md, cruise_altitude_m, mass_kg, ci)
    clb = _econ_climb_cas(md, opts, cruise_altitude_m, mass_kg, mach, ci, 0.0)
    des = _econ_descent_cas(md, opts, cruise_altitude_m, landing_mass_kg or mass_kg, mach, ci, 0.0)
    return SpeedSchedule(clb, mach, mach, des, mach, ci)

def _holding(md: _Model, hp, mass, duration_s):
    """Fuel for a holding at the maximum-endurance CAS (>= 1.3 VS1G clean), in 5 steps."""
    air = md.air(hp)
    v_min = 1.3 * md.vs1g(mass, 0)

    def ff_at(cas, m):
        v = md.tas(cas, air)
        return md.fuel_flow(md.drag(m, v, air), air, v / air.a)

    cas = _golden(lambda c: ff_at(c, mass), v_min, max(v_min + 1.0, 300.0 * KT), 0.5 * KT)
    cas = max(cas, v_min)
    m, fuel = mass, 0.0
    for _ in range(5):
        dt = duration_s / 5.0
        ff = ff_at(cas, m - 0.5 * ff_at(cas, m) * dt)
        fuel += ff * dt
        m -= ff * dt
    return fuel, cas
