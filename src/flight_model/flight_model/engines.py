"""Four (n) turbofans: lever -> EEC thrust demand -> spool dynamics -> thrust, fuel flow, indications.

Pure Python on scalar floats, SI inside (N, kg/s, K); the indications carry their unit in
the name (``n1_pct``, ``egt_c``, ``oil_pressure_psi``). Deterministic for a given seed.

Model (per engine)
------------------
* EEC thrust demand (thesis eqs. 3.43-3.48: thrust is a function of altitude, speed and
  power setting; the rated and idle thrusts come from ``performance.py`` in corrected
  form). The lever 0..1 schedules the thrust fraction F between flight idle and the
  take-off rating at the current conditions: T = T_idle + F (T_TO - T_idle); a lever at 1
  gives exactly the take-off rating (the EEC limits thrust to the rating the lever
  reaches; nothing above it). Lever < 0: reverse, with ``reverse_thrust_fraction`` of the
  forward thrust at the same spool speed, only on engines with a reverser fitted.
* Spool: a normalised spool speed x (0 at idle, 1 at the take-off rating, so corrected N1 =
  N1_idle + (N1_TO - N1_idle) x) follows its target sqrt(F) through a first-order lag,
  tau_up accelerating and tau_down decelerating; thrust fraction = x^2 (fan thrust grows
  roughly with the square of its speed). With tau_up = 2.3 s idle -> 90 % of the take-off
  thrust takes 6.9 s (brief: 6-8 s; FAR 33.73(b) demands 95 % within 5 s from *flight*
  idle, the figure here is from ground idle and includes the EEC's acceleration schedule).
* Fuel flow: ``performance.fuel_flow`` at the forward thrust the spool makes (its corrected
  SFC, eqs. 3.43-3.49 and the weight equation 3.26-3.28); 0 when the engine is off or
  flamed out; a ramp during the start.
* N2, EGT, oil pressure and oil temperature are plausible smooth shapes, not fitted to any
  engine: N2 = N2_idle + (N2_TO - N2_idle) x; EGT = TAT + (dEGT_idle + (dEGT_TO -
  dEGT_idle) F) sqrt(theta_t) through a 2 s thermal lag (so EGT rises with thrust and with
  OAT, about +3.5 C per C at take-off thrust); oil pressure rises with N2; oil temperature
  drifts (120 s) towards 60 + 50 F C. Their idle / take-off anchors per type are in
  the type file's ``engine_model:`` (figures of the kind an EICAS shows, recalled, not certified data).
* States: ``off``, ``starting`` (starter to 25 % N2, light-off, accelerate to idle:
  ``start_time_s``), ``running``, ``flameout`` (no fuel burns, thrust 0, spools
  windmilling at about 30 % N1 per unit Mach), ``fire`` (the engine keeps running with the
  fire flag set until it is shut down; shutting it down is taken to fire the bottle and
  the flag clears). ``fail(i, kind)``: 'flameout', 'fire', 'shutdown', 'restart'.
* Oil quantity (``oil_quantity_qt``, US quarts) holds its filled level (about 18 qt, a
  little scatter per engine). Failures of the oil system and the sensors (``fail(i, kind,
  **params)``, ended by ``clear(i, kind)``):
  'oil_leak' (``rate_qt_per_min``, default 1.5): the quantity falls while the engine
  turns; below ``OIL_PRESS_QTY_QT`` the pump loses suction and the pressure falls with
  the quantity, and the oil runs hotter; after ``OIL_STARVED_S`` with no oil the engine
  seizes (flameout, it cannot be restarted);
  'egt_overtemp' (``delta_c``, default 450): the turbine runs hot, EGT that much above
  its normal value while the engine burns fuel;
  'n1_sensor': the N1 speed sensor fails (``n1_valid`` False: the EEC sends its N1 word
  with failure warning); the engine runs on.
* Reverser: lever < 0 unlocks it; deployment (and stowing) takes ``reverser_transit_s``,
  during which the engine is held at idle. ``step(..., weight_on_wheels=False)`` inhibits
  deployment (air/ground logic); None leaves the interlock to the caller.
"""
from __future__ import annotations

import math
import random
from dataclasses import dataclass

__all__ = ["engine_defaults", "EngineOutputs", "Engines", "FAILURE_KINDS",
           "ENGINE_STATES"]

_T0 = 288.15
FAILURE_KINDS = ("flameout", "fire", "shutdown", "restart", "oil_leak", "egt_overtemp", "n1_sensor")
OIL_QTY_QT = 18.0            # filled oil quantity (the EICAS shows about 18-20 qt on the CF6)
OIL_LEAK_QT_PER_MIN = 1.5    # default leak: the 4 qt low level in about 9 min
OIL_PRESS_QTY_QT = 3.0       # below this the oil pressure falls with the quantity
OIL_STARVED_S = 60.0         # this long without oil, running: the engine seizes
EGT_OVERTEMP_C = 450.0       # default overtemperature: over the red line (960 C) from cruise thrust up
ENGINE_STATES = ("off", "starting", "running", "flameout", "fire")


def engine_defaults(perf):
    """The engines' dynamic model data: the ``engine_model:`` section of the type's data
    file (avionics_common.aircraft.EngineModel)."""
    return perf.engine_model


@dataclass(slots=True)
class EngineOutputs:
    """Per-engine outputs as tuples indexed by engine (0 = engine 1, the left outboard).

    A snapshot (a new one every step; not frozen only because that costs time to build)."""

    thrust_n: tuple
    fuel_flow_kg_s: tuple
    n1_pct: tuple
    n2_pct: tuple
    egt_c: tuple
    oil_pressure_psi: tuple
    oil_temperature_c: tuple
    state: tuple
    reverser_deployed: tuple
    fire: tuple
    oil_quantity_qt: tuple = ()
    n1_valid: tuple = ()

    @property
    def total_thrust_n(self) -> float:
        return sum(self.thrust_n)

    @property
    def total_fuel_flow_kg_s(self) -> float:
        return sum(self.fuel_flow_kg_s)

    def engine(self, i: int) -> dict:
        """One engine's readings as a dict."""
        return {k: getattr(self, k)[i] for k in self.__slots__}


def _check_air(air, mach, dt):
    if isinstance(dt, bool) or not isinstance(dt, (int, float)) or not dt > 0.0 or dt == math.inf:
        raise ValueError(f"dt={dt!r} s must be positive and finite")
    if not 0.0 <= mach < 5.0:
        raise ValueError(f"mach={mach!r} must be within [0, 5)")
    p, t = air.pressure_pa, air.temperature_k
    if not (0.0 < p < 2e5) or not (100.0 < t < 400.0):
        raise ValueError(f"air: pressure_pa={p!r} / temperature_k={t!r} out of range")


class Engines:
    """The aircraft's engines (``perf.engine.count``, normally four)."""

    def __init__(self, perf, n: int | None = None, seed: int = 0, running: bool = True,
                 defaults=None):
        self.perf = perf
        self.n = int(perf.engine.count if n is None else n)
        if self.n < 1:
            raise ValueError(f"n={n!r} engines must be at least 1")
        self.defaults = d = defaults or engine_defaults(perf)
        fitted = tuple(d.reverser_fitted)
        if len(fitted) != self.n:
            fitted = (fitted + (fitted[-1],) * self.n)[: self.n]
        self._fitted = fitted
        rng = random.Random(seed)
        # engine-to-engine scatter (deterministic per seed): EGT margin, N1 trim, oil pressure
        self._egt_off = [rng.gauss(0.0, 8.0) for _ in range(self.n)]
        self._n1_off = [rng.gauss(0.0, 0.2) for _ in range(self.n)]
        self._oil_off = [rng.gauss(0.0, 2.0) for _ in range(self.n)]
        self._oil_qty = [OIL_QTY_QT + rng.uniform(-0.5, 0.5) for _ in range(self.n)]
        self._leak_qt_s = [0.0] * self.n     # oil leak rate while the engine turns
        self._starved_s = [0.0] * self.n     # time run without oil
        self._seized = [False] * self.n
        self._egt_extra = [0.0] * self.n     # overtemperature, deg C
        self._n1_ok = [True] * self.n
        self._x = [0.0] * self.n            # normalised spool speed while running (0 idle .. 1 TO)
        self._n1 = [0.0] * self.n
        self._n2 = [0.0] * self.n
        self._egt = [15.0] * self.n
        self._oilt = [15.0] * self.n
        self._rev = [0.0] * self.n          # reverser position 0 stowed .. 1 deployed
        self._state = ["running" if running else "off"] * self.n
        self._fire = [False] * self.n
        self._start_t = [0.0] * self.n
        self._out: EngineOutputs | None = None
        if running:
            for i in range(self.n):
                self._n1[i], self._n2[i] = d.n1_idle_pct, d.n2_idle_pct
                self._egt[i], self._oilt[i] = d.egt_idle_c, 60.0

    # ------------------------------------------------------------------ helpers
    @property
    def reverser_fitted(self) -> tuple:
        """Per engine: True where a thrust reverser is fitted."""
        return self._fitted

    def lever_for_thrust(self, thrust_per_engine_n: float, air, mach: float) -> float:
        """The forward lever (0..1) whose steady thrust is ``thrust_per_engine_n`` (clamped)."""
        return self.perf.lever_for_thrust(thrust_per_engine_n, air.pressure_pa, air.temperature_k, mach)

    def lever_for_rating(self, rating: str, air, mach: float) -> float:
        """The lever that gives a rating's thrust (max_climb, max_cruise, ...)."""
        return self.perf.lever_for_rating(rating, air.pressure_pa, air.temperature_k, mach)

    def reset_running(self, lever: float | tuple = 0.0, air=None, mach: float = 0.0) -> None:
        """All engines running and spooled up to the steady state of ``lever`` (forward)."""
        levers = lever if isinstance(lever, (tuple, list)) else (lever,) * self.n
        d = self.defaults
        for i in range(self.n):
            f = min(max(float(levers[i]), 0.0), 1.0)
            x = math.sqrt(f)
            self._state[i] = "running"
            self._fire[i] = False
            self._x[i] = x
            self._n1[i] = d.n1_idle_pct + (d.n1_takeoff_pct - d.n1_idle_pct) * x
            self._n2[i] = d.n2_idle_pct + (d.n2_takeoff_pct - d.n2_idle_pct) * x
            tat = 15.0 if air is None else air.temperature_k * (1.0 + 0.2 * mach * mach) - 273.15
            th = 1.0 if air is None else math.sqrt(air.temperature_k * (1.0 + 0.2 * mach * mach) / _T0)
            self._egt[i] = tat + ((d.egt_idle_c - 15.0) + (d.egt_takeoff_c - d.egt_idle_c) * f) * th
            self._oilt[i] = 60.0 + 50.0 * f
            self._rev[i] = 0.0

    def _check(self, engine_index, kind) -> None:
        if isinstance(engine_index, bool) or not isinstance(engine_index, int) or not 0 <= engine_index < self.n:
            raise ValueError(f"engine_index={engine_index!r} must be 0..{self.n - 1}")
        if kind not in FAILURE_KINDS:
            raise ValueError(f"kind={kind!r} must be one of {', '.join(FAILURE_KINDS)}")

    def fail(self, engine_index: int, kind: str, rate_qt_per_min: float | None = None,
             delta_c: float | None = None) -> None:
        """Inject a failure or crew action: 'flameout', 'fire', 'shutdown', 'restart',
        'oil_leak' (``rate_qt_per_min``), 'egt_overtemp' (``delta_c``), 'n1_sensor'."""
        self._check(engine_index, kind)
        i = engine_index
        st = self._state[i]
        if kind == "oil_leak":
            rate = OIL_LEAK_QT_PER_MIN if rate_qt_per_min is None else float(rate_qt_per_min)
            if not 0.0 < rate <= 100.0:
                raise ValueError(f"rate_qt_per_min={rate_qt_per_min!r} must be in (0, 100]")
            self._leak_qt_s[i] = rate / 60.0
        elif kind == "egt_overtemp":
            delta = EGT_OVERTEMP_C if delta_c is None else float(delta_c)
            if not 0.0 < delta <= 1000.0:
                raise ValueError(f"delta_c={delta_c!r} must be in (0, 1000]")
            self._egt_extra[i] = delta
        elif kind == "n1_sensor":
            self._n1_ok[i] = False
        if kind == "flameout":
            if st in ("running", "fire", "starting"):
                self._state[i] = "flameout"
                self._x[i] = 0.0
        elif kind == "fire":
            self._fire[i] = True
            if st == "running":
                self._state[i] = "fire"
        elif kind == "shutdown":
            self._state[i] = "off"
            self._fire[i] = False
            self._x[i] = 0.0
        elif kind == "restart":
            if st in ("off", "flameout") and not self._seized[i]:
                self._state[i] = "starting"
                self._start_t[i] = 0.0

    def clear(self, engine_index: int, kind: str) -> None:
        """A failure ends: the leak stops (the oil lost stays lost), the EGT and the N1
        sensor are normal again. The engine states (fire, flameout, shutdown) stay."""
        self._check(engine_index, kind)
        if kind == "oil_leak":
            self._leak_qt_s[engine_index] = 0.0
        elif kind == "egt_overtemp":
            self._egt_extra[engine_index] = 0.0
        elif kind == "n1_sensor":
            self._n1_ok[engine_index] = True

    def start(self, engine_index: int) -> None:
        """Begin the start sequence of an engine that is off (same as fail(i, 'restart'))."""
        self.fail(engine_index, "restart")

    @property
    def outputs(self) -> EngineOutputs | None:
        return self._out

    # ------------------------------------------------------------------ the step
    def _coefficients(self, dt):
        d = self.defaults
        c = (1.0 - math.exp(-dt / d.tau_up_s), 1.0 - math.exp(-dt / d.tau_down_s),
             1.0 - math.exp(-dt / 2.0), 1.0 - math.exp(-dt / 120.0), 1.0 - math.exp(-dt / 5.0),
             dt / d.reverser_transit_s)
        self._coef = (dt, c)
        return c

    def step(self, thrust_lever, air, mach: float, dt: float, weight_on_wheels: bool | None = None) -> EngineOutputs:
        """Advance the engines by ``dt`` with the levers (-1..1 each) at ambient ``air`` and ``mach``."""
        n = self.n
        if len(thrust_lever) != n:
            raise ValueError(f"thrust_lever has {len(thrust_lever)} entries; there are {n} engines")
        for i in range(n):
            lv = thrust_lever[i]
            if not -1.0 <= lv <= 1.0:
                if isinstance(lv, bool) or not isinstance(lv, (int, float)) or lv != lv:
                    raise ValueError(f"thrust_lever[{i}]={lv!r} is not a number")
                raise ValueError(f"thrust_lever[{i}]={lv!r} is outside [-1, 1]")
        _check_air(air, mach, dt)
        coef = getattr(self, "_coef", None)
        a_up, a_dn, a_egt, a_oil, a_wm, rev_step = coef[1] if coef is not None and coef[0] == dt else self._coefficients(dt)
        d = self.defaults
        perf = self.perf
        p, t = air.pressure_pa, air.temperature_k
        tat_k = t * (1.0 + 0.2 * mach * mach)
        tat_c = tat_k - 273.15
        sqrt_th = math.sqrt(tat_k / _T0)
        idle = perf.idle_thrust(p, t, mach)
        to = perf.max_thrust("takeoff", p, t, mach)
        span = to - idle if to > idle else 0.0
        egt_base = tat_c + (d.egt_idle_c - 15.0) * sqrt_th
        egt_gain = (d.egt_takeoff_c - d.egt_idle_c) * sqrt_th
        n1i, n1s = d.n1_idle_pct, d.n1_takeoff_pct - d.n1_idle_pct
        n2i, n2s = d.n2_idle_pct, d.n2_takeoff_pct - d.n2_idle_pct
        op_i, op_s = d.oil_pressure_idle_psi, d.oil_pressure_takeoff_psi - d.oil_pressure_idle_psi
        rev_frac = d.reverse_thrust_fraction
        xs, n1v, n2v, egtv, oiltv, revv, states_v = (self._x, self._n1, self._n2, self._egt, self._oilt,
                                                     self._rev, self._state)
        thrusts, flows, oilp = [0.0] * n, [0.0] * n, [0.0] * n
        last_fwd, last_ff = -1.0, 0.0
        for i in range(n):
            lv = thrust_lever[i]
            st = states_v[i]
            r = revv[i]
            running = st == "running" or st == "fire"
            if running and lv >= 0.0 and r == 0.0:
                # ---- the common case: forward thrust, reverser stowed
                target = math.sqrt(lv)
                x = xs[i]
                x += (target - x) * (a_up if target > x else a_dn)
                xs[i] = x
                f = x * x
                thrust = idle + f * span
                if thrust != last_fwd:
                    last_fwd, last_ff = thrust, perf.fuel_flow(thrust, p, t, mach)
                ff = last_ff
                n1v[i] = n1i + n1s * x + self._n1_off[i]
                n2 = n2v[i] = n2i + n2s * x
                egt_t = egt_base + egt_gain * f + self._egt_off[i]
                oil_t = 60.0 + 50.0 * f
            elif running:
                # ---- reverser in transit or deployed
                want = lv < 0.0 and self._fitted[i] and weight_on_wheels is not False
                if want and r < 1.0:
                    r = min(1.0, r + rev_step)
                elif not want and r > 0.0:
                    r = max(0.0, r - rev_step)
                revv[i] = r
                if r >= 1.0 and lv < 0.0:
                    target = math.sqrt(-lv) * d.reverse_max_spool
                else:
                    target = math.sqrt(lv) if (lv > 0.0 and r == 0.0) else 0.0
                x = xs[i]
                x += (target - x) * (a_up if target > x else a_dn)
                xs[i] = x
                f = x * x
                fwd = idle + f * span
                if r >= 1.0:
                    thrust = -rev_frac * fwd
                elif r > 0.0:   # in transit: held at idle, from forward to reverse
                    thrust = idle * (1.0 - r * (1.0 + rev_frac))
                else:
                    thrust = fwd
                ff = perf.fuel_flow(fwd, p, t, mach)
                n1v[i] = n1i + n1s * x + self._n1_off[i]
                n2 = n2v[i] = n2i + n2s * x
                egt_t = egt_base + egt_gain * f + self._egt_off[i]
                oil_t = 60.0 + 50.0 * f
            elif st == "starting":
                self._start_t[i] += dt
                ts = self._start_t[i] / d.start_time_s       # 0..1 through the start
                # starter to 25 % N2 in the first third, light-off, then accelerate to idle
                if ts < 0.33:
                    curve, frac = 25.0 * ts / 0.33, -1.0
                else:
                    frac = min(1.0, (ts - 0.33) / 0.67)
                    curve = 25.0 + (n2i - 25.0) * frac
                n2 = max(n2v[i], curve)
                n2v[i] = n2
                n1v[i] = n1i * (n2 / n2i) ** 2
                if frac >= 0.0:
                    thrust = idle * frac * frac
                    ff = perf.fuel_flow(idle, p, t, mach) * (0.4 + 0.6 * frac)
                    egt_t = egt_base + (d.egt_start_peak_c - egt_base) * math.sin(math.pi * frac)
                else:
                    thrust, ff, egt_t = 0.0, 0.0, tat_c
                oil_t = 40.0
                if ts >= 1.0:
                    states_v[i] = "fire" if self._fire[i] else "running"
                    xs[i] = 0.0
            else:
                # ---- off, flameout: no fuel, windmilling
                thrust, ff = 0.0, 0.0
                n1v[i] += (d.windmill_n1_pct_per_mach * mach - n1v[i]) * a_wm
                n2 = n2v[i] = n2v[i] + (d.windmill_n2_pct_per_mach * mach - n2v[i]) * a_wm
                if r > 0.0:
                    revv[i] = max(0.0, r - rev_step)
                egt_t = tat_c
                oil_t = tat_c
            if running and self._fire[i]:
                states_v[i] = "fire"
            if ff > 0.0 and self._egt_extra[i]:
                egt_t += self._egt_extra[i]
            qty = self._oil_qty[i]
            if self._leak_qt_s[i] and qty > 0.0 and n2 > 5.0:
                qty = self._oil_qty[i] = max(0.0, qty - self._leak_qt_s[i] * dt)
            if qty < OIL_PRESS_QTY_QT:
                oil_t += 40.0 * (1.0 - qty / OIL_PRESS_QTY_QT)      # less oil, less cooling
            egtv[i] += (egt_t - egtv[i]) * a_egt
            oiltv[i] += (oil_t - oiltv[i]) * a_oil
            thrusts[i] = thrust
            flows[i] = ff
            # oil pressure: quadratic in N2 up to idle, linear above (plausible shape)
            if n2 < n2i:
                k = n2 / n2i
                op = op_i * k * k + self._oil_off[i] * k
            else:
                op = op_i + op_s * (n2 - n2i) / (d.n2_takeoff_pct - n2i) + self._oil_off[i]
            if qty < OIL_PRESS_QTY_QT:
                op *= qty / OIL_PRESS_QTY_QT
                if running and qty <= 0.0:
                    self._starved_s[i] += dt
                    if self._starved_s[i] >= OIL_STARVED_S:
                        self._seized[i] = True
                        states_v[i] = "flameout"
                        xs[i] = 0.0
            oilp[i] = op if op > 0.0 else 0.0
        self._out = EngineOutputs(tuple(thrusts), tuple(flows), tuple(n1v), tuple(n2v), tuple(egtv), tuple(oilp),
                                  tuple(oiltv), tuple(states_v), tuple(r >= 1.0 for r in revv), tuple(self._fire),
                                  tuple(self._oil_qty), tuple(self._n1_ok))
        return self._out
