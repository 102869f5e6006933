"""Flight management computer core (FMC-L, FMC-R): navigation, flight plan, LNAV/VNAV
guidance, performance predictions and the CDU, on the FMC bus of the wiring table.

The thesis (2.5.2.6) gives the FMC's main functions: navigation, guidance, performance and
thrust management. Here:

* navigation (:mod:`fmc_node.navigation`): the three IRSs mixed, radio updated by
  DME/DME, VOR/DME or VOR/VOR through a Kalman filter on the IRS error; ANP from its
  covariance against the RNP of the phase;
* the flight plan (:mod:`fmc_node.flightplan`): the crew's INIT route entry
  (``params.route``) with a departure (runway heading to 1,500 ft, then direct to the first
  point) and an arrival to the ILS (an intercept point 12 nm out at 3,000 ft above the
  threshold, then the final approach course); the modify / EXEC / ERASE cycle;
* guidance (:mod:`fmc_node.guidance`): LNAV (roll steering with fly-by turns from eq.
  3.65) and VNAV (phases, speed and altitude targets, the descent path, thrust ratings and
  the N1 limit);
* performance: ``fmc_node.performance.predict`` (another engineer's module: trajectory
  prediction, ECON speeds, T/D, trip fuel, reserves) for the descent path, the ECON
  schedule and the LEGS / PROGRESS predictions; when it refuses the plan the documented
  simple rule of :meth:`DescentPath.by_rule` and the scripted crew's speeds stand in;
* the CDU (:mod:`fmc_node.cdu`): ``cdu_key(key)`` queues a key, the next ``step`` applies
  it; ``cdu_screen()`` is the 14 x 24 screen rendered at that step.

Bus (labels.csv, SI values; the codec converts): 310/311 FMC position; 041/042 the POS
INIT entry for the IRSs (the departure threshold; only in the preflight phase); 001 DTG and
002 TTG to the active waypoint; 114 desired track (true); 116 cross-track error, right of
the path positive; 117 vertical deviation, above the path positive; 121 roll steering
command, right wing down positive; 102 target altitude (in the 204 reference); 077 target
CAS; 106 target Mach; 104 target V/S (up positive); 075 gross weight; 074 ZFW; 167 ANP;
171 RNP; 341 N1 limit of the active rating; 070-073 VREF/V2/VR/V1; 300 the status word
(phase, lnav_valid, vnav_valid, master, nav_source, rating, mach_target, vnav_path,
takeoff_flap). Not computed = no computed data: no position without a valid IRS, no
LNAV labels without an active leg, no path labels outside the descent and approach, no
V1/VR/V2 after the climb.

Both FMCs run the same core; the left (SDI 1) is the master (``master=1``), the right
computes the same and says ``master=0``. The two CDUs are separate (there is no FMC
cross-talk bus in the wiring table): a modification made on one is not seen by the other.

Failures (``FAILURE_KINDS``) show on the bus at the first transmission of the affected
labels: ``total`` sets failure warning on every label (the BCD labels 001/002, which have no
such code, go no computed data) and blanks the CDU, the 60-ms labels (116, 117, 121, 106)
at the next step, the others at their next transmission (within two steps);
``nav_degraded`` and ``database_corrupt`` show as ``nav_source`` 0 in the status word (120
ms) and a growing ANP; ``frozen_output`` repeats the last words with their normal SSM (the
latent failure a receiver catches only by comparison) while the status word goes failure
warning (the output monitor's verdict) at its next transmission.

An FMC that starts (or restarts) in flight (above 100 kt and 2,000 ft above the departure)
takes the leg the aircraft is on as the active leg, and its phase from the altitude and the
distance to go.
"""
from __future__ import annotations

import bisect
import math

from avionics_bus.a429 import Status
from avionics_bus.runner import Out
from avionics_common import geodesy

from . import guidance as gd
from .cdu import Cdu
from .flightplan import (
    FT,
    KT,
    NM,
    FlightPlan,
    FmcEntryError,
    InvalidEntry,
    NotInDatabase,
    PerfInit,
    build_plan,
    check_perf,
    parse_altitude_entry,
    parse_constraint_entry,
    waypoint_from_ident,
)
from .guidance import DescentPath, Lnav, Schedule, Vnav, VnavContext
from .navigation import Navigator, rnp_for

FAILURE_KINDS = {
    "total": "computer failure: every label failure warning",
    "nav_degraded": "radio position updating lost: IRS-only navigation (nav_source 0), ANP grows",
    "frozen_output": "the outputs freeze at their last values (SSM normal); the output monitor sets the "
                     "status word to failure warning",
    "database_corrupt": "navigation database corrupt: NOT IN DATA BASE for every ident, no radio "
                        "station identification (IRS-only navigation)",
}
FAILURE_PARAMS: dict = {}   # no kind takes parameters (but for=)

LABELS = ("fmc_latitude", "fmc_longitude", "set_latitude", "set_longitude", "distance_to_go", "time_to_go",
          "desired_track", "cross_track_distance", "vertical_deviation", "roll_command", "target_altitude",
          "target_airspeed", "target_mach", "target_vertical_speed", "gross_weight", "zero_fuel_weight",
          "actual_navigation_performance", "required_navigation_performance", "n1_limit", "vref", "v2", "vr",
          "v1", "fmc_status", "zero_fuel_cg")
CDU_RENDER_EVERY_S = 0.5
# FUEL DISAGREE (project threshold): FCMC FOB and the FMC's calculated fuel (FOB when first
# received minus the engines' fuel used since) apart by more than this for this long
FUEL_DISAGREE_KG = 1000.0
FUEL_DISAGREE_S = 60.0
DTG_MAX_M = 3999.9 * NM
TTG_MAX_S = 399.9 * 60.0


class PredictionView:
    """The predictor's trajectory along a plan: distance from the origin -> time, fuel used,
    altitude, speeds; for the LEGS / PROGRESS pages and the re-anchored ETAs."""

    def __init__(self, pred, plan: FlightPlan):
        self.pred = pred
        self.plan = plan
        tr = pred.trajectory
        self.s = [x.distance_m for x in tr]
        self.t = [x.time_s for x in tr]
        self.f = [x.fuel_used_kg for x in tr]
        self.h = [x.pressure_altitude_m for x in tr]
        self.cas = [x.cas_m_s for x in tr]
        self.mach = [x.mach for x in tr]

    def _interp(self, ys, s):
        xs = self.s
        if s <= xs[0]:
            return ys[0]
        if s >= xs[-1]:
            return ys[-1]
        i = bisect.bisect_right(xs, s) - 1
        x0, x1 = xs[i], xs[i + 1]
        return ys[i] + (ys[i + 1] - ys[i]) * (s - x0) / (x1 - x0) if x1 > x0 else ys[i + 1]

    def at(self, s: float) -> dict:
        return {"time": self._interp(self.t, s), "fuel_used": self._interp(self.f, s),
                "altitude": self._interp(self.h, s), "cas": self._interp(self.cas, s),
                "mach": self._interp(self.mach, s)}


class FmcCore:
    """One FMC (module docstring). ``params`` are the flight's parameters (the INIT entries
    the crew made before the flight: route, cost index, cruise level, ZFW, fuel, forecast)."""

    def __init__(self, unit_name: str, params, db=None, perf=None):
        from avionics_common.aircraft import load_aircraft
        from navdata import get_database

        self.unit_name = unit_name
        self.master = not unit_name.endswith("_r")
        self.params = params
        # the FMC's performance database: the type's book, with the PERF FACTOR the crew entered
        self.perf = perf or load_aircraft(params.aircraft).with_perf_factors(
            float(getattr(params, "fmc_drag_factor", 1.0)), float(getattr(params, "fmc_fuel_flow_factor", 1.0)))
        self.db = db or get_database()
        proc = self.perf.procedures
        self.takeoff_flap, self.landing_flap = proc.takeoff_flap, proc.landing_flap
        self._rule_speeds = (proc.climb_cas, proc.descent_cas)
        init = initial_perf(params, self.perf, self.db)
        check_perf(self.perf, init)
        self.plan: FlightPlan = build_plan(params.route, init, self.db)
        self.pending: FlightPlan | None = None
        self.prediction: PredictionView | None = None
        self.pending_prediction: PredictionView | None = None
        self.messages: list[str] = []
        self.nav = Navigator(self.db)
        self.lnav = Lnav(self.perf.limits.autopilot_max_bank)
        self.vnav = Vnav(self.perf)
        self.cdu = Cdu(self)
        self.failures: dict[str, object] = {}
        self.t = 0.0
        self.steps = 0
        self.fuel_used_kg = 0.0
        self.fuel_on_board_kg: float | None = init.fuel_kg
        self.gross_weight_kg: float | None = init.gross_weight_kg
        self.fuel_at_takeoff_kg: float | None = None
        self.fuel_source = "calculated"          # "fcmc" while an FCMC's FOB is received
        self._calc_start: tuple[float, float] | None = None   # (FCMC FOB, fuel used) when first received
        self._disagree_s = 0.0
        self.fuel_disagree = False
        self.rnp_m = 1.0 * NM
        self._frozen: dict | None = None
        self._last_out: dict = {}
        self._last_render = -math.inf
        self._screen = self.cdu.render()
        self._screen_version = 0
        self.cdu_blank = False
        self._synced = False
        self.plan, pred = self._place_ca(self.plan, self._predict(self.plan))
        if self.plan.perf.reserves_kg <= 0 and pred is not None:
            self.plan = self.plan.with_perf(reserves_kg=pred.pred.reserves.total_kg)
            pred = PredictionView(pred.pred, self.plan)
        self._install_prediction(pred)
        self.lnav.set_plan(self.plan, None)
        self._screen = self.cdu.render()

    # ================================================================ failures
    def apply_failure(self, f) -> None:
        self.failures[f.kind] = f
        if f.kind == "nav_degraded":
            self.nav.radio_enabled = False
        if f.kind == "database_corrupt":
            self.nav.cache.corrupt = True
            self.nav.cache.by_freq = {}
            self.nav.cache._at = None
        if f.kind == "frozen_output":
            self._frozen = dict(self._last_out)

    def clear_failure(self, f) -> None:
        self.failures.pop(f.kind, None)
        if f.kind == "nav_degraded":
            self.nav.radio_enabled = True
        if f.kind == "database_corrupt":
            self.nav.cache.corrupt = False
            self.nav.cache._at = None
        if f.kind == "frozen_output":
            self._frozen = None

    # ================================================================ CDU interface
    def cdu_key(self, key: str) -> None:
        """Queues one CDU key; it is applied at the next step."""
        self.cdu.key(key)

    def cdu_screen(self) -> list[str]:
        """The 14 lines of 24 characters as rendered at the last step."""
        return list(self._screen)

    @property
    def screen_version(self) -> int:
        return self._screen_version

    @property
    def display_plan(self) -> FlightPlan:
        return self.pending if self.pending is not None else self.plan

    @property
    def display_prediction(self):
        pv = self.pending_prediction if self.pending is not None else self.prediction
        return None if pv is None else pv.pred

    def _check_db(self) -> None:
        if "database_corrupt" in self.failures:
            raise NotInDatabase("the navigation database is corrupt: no ident can be found")

    def _set_pending(self, plan: FlightPlan, trial_prediction: bool = True) -> None:
        pred = None
        if trial_prediction:
            from .performance import PredictionError

            try:
                pred = self._predict(plan, raise_errors=True)
            except PredictionError as exc:
                raise FmcEntryError(str(exc), exc.scratchpad) from None
            plan, pred = self._place_ca(plan, pred)
        self.pending = plan
        self.pending_prediction = pred

    def modify_route(self, text: str) -> None:
        self._check_db()
        base = self.display_plan
        plan = build_plan(text, base.perf, self.db, base.revision + 1)
        if self.vnav.phase not in (gd.PHASE_PREFLIGHT,):
            # in flight: direct to the first point of the new route after the departure
            ppos = self._ppos()
            first = next((i for i, w in enumerate(plan.waypoints) if i >= 2 and w.kind != "CA"), 2)
            if ppos is not None:
                plan = plan.with_active(1).direct_to(first, ppos) if first > 1 else plan
        self._set_pending(plan)

    def modify_perf(self, **changes) -> None:
        base = self.display_plan
        from dataclasses import replace

        trial = replace(base.perf, **changes)
        check_perf(self.perf, trial)
        self._set_pending(base.with_perf(**changes))

    def modify_cruise_level(self, text: str) -> None:
        alt = parse_altitude_entry(text, self.perf.limits.max_operating_altitude)
        self.modify_perf(cruise_altitude_m=alt)

    def modify_direct_to(self, ident: str) -> None:
        self._check_db()
        base = self.display_plan
        ppos = self._ppos()
        if ppos is None:
            raise InvalidEntry("no present position for a direct-to", "NO PRESENT POSITION")
        idx = base.index_of(ident.strip().upper(), base.active_index)
        target = idx if idx is not None else waypoint_from_ident(ident, ppos, self.db)
        self._set_pending(base.direct_to(target, ppos))

    def modify_insert(self, index: int, ident: str) -> None:
        self._check_db()
        base = self.display_plan
        idx = base.index_of(ident.strip().upper(), index + 1)
        if idx is not None:
            self._set_pending(base.close_up(index, idx))
            return
        prev = base.waypoints[index - 1]
        wp = waypoint_from_ident(ident, (prev.lat_deg, prev.lon_deg), self.db)
        self._set_pending(base.insert(index, wp))

    def modify_delete(self, index: int) -> None:
        self._set_pending(self.display_plan.delete(index))

    def modify_constraint(self, index: int, text: str | None) -> None:
        base = self.display_plan
        if text is None:
            self._set_pending(base.with_constraint(index, None, None, None))
            return
        ch = parse_constraint_entry(text, self.perf.limits.max_operating_altitude, self.perf.limits.vmo_cas)
        self._set_pending(base.with_constraint(index, **ch))

    def exec_pending(self) -> None:
        if self.pending is None:
            return
        plan, pv = self.pending, self.pending_prediction
        self.pending = self.pending_prediction = None
        self.plan = plan
        self._install_prediction(pv if pv is not None else self._predict(plan))
        self.lnav.set_plan(plan, self._ppos())

    def erase_pending(self) -> None:
        self.pending = self.pending_prediction = None

    def _ppos(self) -> tuple[float, float] | None:
        sol = self.nav.solution
        if not sol.valid:
            return None
        return math.degrees(sol.lat), math.degrees(sol.lon)

    # ================================================================ predictions
    def _predict(self, plan: FlightPlan, raise_errors: bool = False) -> PredictionView | None:
        from .performance import PredictionError, ProfileOptions, predict

        p = plan.perf
        wind = None
        if p.wind_speed_m_s > 0:
            from avionics_common.winds import ConstantWind

            wind = ConstantWind(p.wind_from_deg, p.wind_speed_m_s)
        fuel = self.fuel_at_takeoff_kg if getattr(self, "fuel_at_takeoff_kg", None) else p.fuel_kg
        try:
            pred = predict(plan.to_route(), self.perf, cruise_altitude_m=p.cruise_altitude_m,
                           cost_index_kg_min=p.cost_index, zero_fuel_mass_kg=p.zfw_kg, fuel_kg=fuel,
                           isa_deviation_k=p.isa_deviation_k, wind=wind,
                           options=ProfileOptions(takeoff_flap=self.takeoff_flap, landing_flap=self.landing_flap))
        except PredictionError as exc:
            if raise_errors:
                raise
            self.messages.append(exc.scratchpad)
            return None
        except (ValueError, RuntimeError, ArithmeticError) as exc:   # the predictor failed: the rule stands in
            self.messages.append("PREDICTION UNAVAILABLE")
            if raise_errors:
                raise FmcEntryError(f"prediction failed: {exc}", "INVALID ENTRY") from None
            return None
        for m in pred.messages:
            if m.startswith("UNABLE CRZ ALT"):
                self.messages.append("UNABLE CRZ ALT")
        return PredictionView(pred, plan)

    def _place_ca(self, plan: FlightPlan, pv: PredictionView | None) -> tuple[FlightPlan, PredictionView | None]:
        """Moves the CA terminator to where the predicted climb reaches its altitude and
        predicts again (before take-off only)."""
        if pv is None or self.vnav.phase != gd.PHASE_PREFLIGHT:
            return plan, pv
        i = next((k for k, w in enumerate(plan.waypoints) if w.leg == "CA"), None)
        if i is None:
            return plan, pv
        w = plan.waypoints[i]
        h0 = pv.h[0]
        target = h0 + (w.ca_altitude_m - plan.dep_elevation_m)
        s_ca = None
        for k in range(1, len(pv.s)):
            if pv.h[k - 1] < target <= pv.h[k]:
                f = (target - pv.h[k - 1]) / (pv.h[k] - pv.h[k - 1])
                s_ca = pv.s[k - 1] + f * (pv.s[k] - pv.s[k - 1])
                break
        if s_ca is None or abs(s_ca - plan.legs[i].distance_m) < 50.0:
            return plan, pv
        new = plan.with_ca_distance(s_ca)
        pv2 = self._predict(new)
        return (new, pv2) if pv2 is not None else (plan, pv)

    def _install_prediction(self, pv: PredictionView | None) -> None:
        self.prediction = pv
        plan = self.plan
        if pv is not None:
            sp = pv.pred.speeds
            self.vnav.schedule = Schedule(sp.climb_cas_m_s, sp.climb_mach, sp.cruise_mach, sp.descent_cas_m_s,
                                          sp.descent_mach, "ECON")
            self.vnav.cruise_hp = pv.pred.cruise_altitude_m
            self.vnav.path = DescentPath.from_prediction(pv.pred)
        if pv is None or self.vnav.path is None:
            mach = self.perf.procedures.cruise_mach
            self.vnav.schedule = Schedule(self._rule_speeds[0], mach, mach, self._rule_speeds[1], mach, "RULE")
            self.vnav.cruise_hp = plan.perf.cruise_altitude_m
            ip = plan.intercept_index
            x_ip = plan.remaining_after(ip)
            app = plan.waypoints[ip].alt_min_m or plan.arr_elevation_m + 3000 * FT
            self.vnav.path = DescentPath.by_rule(plan.perf.cruise_altitude_m, plan.arr_elevation_m, app, x_ip)

    def predicted_at(self, index: int) -> dict | None:
        plan = self.display_plan
        pv = self.pending_prediction if self.pending is not None else self.prediction
        if pv is None or index >= len(plan.waypoints):
            return None
        a = pv.at(plan.cumulative_m[index])
        # the LEGS page shows the Mach above FL200 (where the schedules fly Mach), else the CAS
        a["mach_shown"] = a["altitude"] > 20000 * FT and a["mach"] >= 0.5
        return a

    def distance_to(self, index: int) -> float | None:
        out = self.lnav.out
        if out.dtg is None or self.lnav.plan is None:
            return None
        a = self.lnav.active
        if index < a:
            return None
        return out.dtg + self.plan.cumulative_m[index] - self.plan.cumulative_m[a]

    def eta_fuel_at(self, index: int) -> tuple[float | None, float | None]:
        d = self.distance_to(index)
        if d is None:
            return None, None
        pv = self.prediction
        along = self.lnav.out.along
        fob = self.fuel_on_board_kg
        if pv is not None and along is not None:
            s_i = along + d
            now = pv.at(max(along, 0.0))
            then = pv.at(s_i)
            eta = self.t + then["time"] - now["time"]
            fuel = None if fob is None else fob - (then["fuel_used"] - now["fuel_used"])
            return eta, fuel
        gs = self.nav.solution.ground_speed
        if gs is None or gs < 30.0:
            return None, None
        return self.t + d / gs, fob

    def top_of_descent(self) -> tuple[float, float | None] | None:
        path = self.vnav.path
        x = self.lnav.out.dtg_total
        if path is None or x is None or x < path.x_td:
            return None
        d = x - path.x_td
        pv = self.prediction
        along = self.lnav.out.along
        if pv is not None and along is not None:
            return d, self.t + pv.at(along + d)["time"] - pv.at(max(along, 0.0))["time"]
        gs = self.nav.solution.ground_speed
        return d, (self.t + d / gs) if gs and gs > 30 else None

    # ================================================================ step
    def step(self, inputs, dt: float):
        self.t = inputs.time_s + dt   # the end of this step: the flight's clock, also after a restart
        self.steps += 1
        keys = self.cdu.process()
        if self.messages and self.cdu.message is None:
            self.cdu.show(self.messages.pop(0))
        if "total" in self.failures:
            self._render(keys, force_blank=True)
            return {name: Out(None, Status.FAILURE_WARNING) for name in LABELS}
        out = self._compute(inputs, dt)
        self._render(keys)
        if "frozen_output" in self.failures:
            if self._frozen is None:
                self._frozen = dict(out)
            frozen = dict(self._frozen)
            st = frozen.get("fmc_status")
            fields = st.value if isinstance(st, Out) else st
            frozen["fmc_status"] = Out(fields, Status.FAILURE_WARNING)
            return frozen
        self._last_out = out
        return out

    def _render(self, keys: bool, force_blank: bool = False) -> None:
        self.cdu_blank = force_blank
        if keys or force_blank or self.t - self._last_render >= CDU_RENDER_EVERY_S - 1e-9:
            screen = self.cdu.render()
            self._last_render = self.t
            if screen != self._screen:
                self._screen = list(screen)
                self._screen_version += 1

    def _compute(self, inputs, dt: float) -> dict:
        ad = inputs["air_data"] if "air_data" in inputs else None
        hp = ad.value("pressure_altitude") if ad is not None else None
        baro = ad.value("baro_corrected_altitude") if ad is not None else None
        cas = ad.value("computed_airspeed") if ad is not None else None
        mach = ad.value("mach") if ad is not None else None
        tas = ad.value("true_airspeed") if ad is not None else None
        sat = ad.value("static_air_temperature") if ad is not None else None
        altitude = baro if baro is not None else hp
        if baro is None and hp is not None:
            baro = hp
        sol = self.nav.step(inputs, dt, self.t, altitude)
        self._fuel(inputs, dt)
        if not self._synced and sol.valid:
            self._synced = True
            if cas is not None and cas > 100 * KT and altitude is not None \
                    and altitude - self.plan.dep_elevation_m > 2000 * FT:
                # started (or restarted) in flight: the leg the aircraft is on
                i = self.plan.leg_for_position(math.degrees(sol.lat), math.degrees(sol.lon))
                self.plan = self.plan.with_active(i)
                self.lnav.set_plan(self.plan, None)
        plan = self.plan
        phase = self.vnav.phase
        airborne = phase in (gd.PHASE_TAKEOFF, gd.PHASE_CLIMB, gd.PHASE_CRUISE, gd.PHASE_DESCENT,
                             gd.PHASE_APPROACH) and altitude is not None and \
            (altitude - plan.dep_elevation_m > 50.0 * FT or phase >= gd.PHASE_CLIMB)
        lnav = gd.LnavOutput()
        if sol.valid:
            lnav = self.lnav.step(self.t, math.degrees(sol.lat), math.degrees(sol.lon), sol.ground_speed, sol.track,
                                  tas, sol.wind_speed, altitude, airborne)
        landing_weight = None
        if self.gross_weight_kg is not None:
            landing_weight = self.gross_weight_kg - self._fuel_to_destination()
        ctx = VnavContext(altitude, hp, cas, mach, sat, sol.ground_speed, sol.vertical_speed, lnav.dtg_total,
                          lnav.along, self.lnav.active, self.gross_weight_kg, landing_weight)
        v = self.vnav.step(plan, ctx)
        if v.phase == gd.PHASE_TAKEOFF and self.fuel_at_takeoff_kg is None:
            self.fuel_at_takeoff_kg = self.fuel_on_board_kg
        d_dep = d_arr = None
        if sol.valid:
            d_dep = _distance(sol.lat, sol.lon, plan.waypoints[0])
            d_arr = _distance(sol.lat, sol.lon, plan.waypoints[-1])
        self.rnp_m = rnp_for(v.phase, d_dep, d_arr, altitude)
        # ---- outputs
        out: dict = {name: None for name in LABELS}
        if sol.valid:
            out["fmc_latitude"], out["fmc_longitude"] = sol.lat, sol.lon
        if v.phase == gd.PHASE_PREFLIGHT:
            thr = plan.waypoints[0]
            out["set_latitude"], out["set_longitude"] = math.radians(thr.lat_deg), math.radians(thr.lon_deg)
        lnav_valid = lnav.valid and v.phase != gd.PHASE_DONE
        if lnav_valid:
            out["distance_to_go"] = min(lnav.dtg, DTG_MAX_M)
            out["time_to_go"] = None if lnav.ttg is None else min(lnav.ttg, TTG_MAX_S)
            out["desired_track"] = lnav.desired_track
            out["cross_track_distance"] = lnav.xtk
            out["roll_command"] = lnav.roll_command
        vnav_valid = v.valid and sol.valid and v.target_cas is not None
        if vnav_valid:
            out["target_altitude"] = v.target_altitude
            out["target_airspeed"] = v.target_cas
            out["target_mach"] = v.target_mach
            if v.vnav_path:
                out["vertical_deviation"] = v.vertical_deviation
                out["target_vertical_speed"] = v.target_vs
        out["n1_limit"] = v.n1_limit
        if self.gross_weight_kg is not None:
            out["gross_weight"] = self.gross_weight_kg
        out["zero_fuel_weight"] = plan.perf.zfw_kg
        out["zero_fuel_cg"] = self.perf.zfw_cg_mac
        out["actual_navigation_performance"] = sol.anp_m
        out["required_navigation_performance"] = self.rnp_m
        if v.phase <= gd.PHASE_CLIMB and self.gross_weight_kg is not None:
            v1, vr, v2 = self.vnav.vspeeds_frozen or self.vnav.takeoff_speeds(self.gross_weight_kg)
            out["v1"], out["vr"], out["v2"] = v1, vr, v2
        if landing_weight is not None:
            out["vref"] = self.vnav.vref(landing_weight)
        out["fmc_status"] = {
            "phase": v.phase, "lnav_valid": int(lnav_valid), "vnav_valid": int(vnav_valid),
            "master": int(self.master), "nav_source": sol.source if sol.valid else 0, "rating": v.rating,
            "mach_target": int(v.mach_target and vnav_valid), "vnav_path": int(v.vnav_path and vnav_valid),
            "takeoff_flap": self.vnav.to_flap & 7,
        }
        return out

    def _fuel(self, inputs, dt: float) -> None:
        ff = 0.0
        if "engines" in inputs:
            for view in inputs["engines"]:
                f = view.value("fuel_flow")
                if f is not None:
                    ff += f
        self.fuel_used_kg += ff * dt
        fob_sensed = gw_sensed = None
        if "fuel" in inputs:
            fob_sensed = inputs["fuel"].value("fuel_on_board")
            gw_sensed = inputs["fuel"].value("gross_weight")
        p = self.plan.perf
        if fob_sensed is not None and self._calc_start is None:
            self._calc_start = (fob_sensed, self.fuel_used_kg)
        start_fob, start_used = self._calc_start or (p.fuel_kg, 0.0)
        calculated = max(0.0, start_fob - (self.fuel_used_kg - start_used))
        source = "fcmc" if fob_sensed is not None else "calculated"
        if source != self.fuel_source and source == "calculated":
            self.messages.append("FUEL QTY LOST-CALC")    # both FCMCs lost: the FMC's own integration
        self.fuel_source = source
        # FUEL DISAGREE: the FCMCs' FOB against the FMC's calculated fuel (a leak, or a gauge)
        if fob_sensed is not None and abs(calculated - fob_sensed) > FUEL_DISAGREE_KG:
            self._disagree_s += dt
            if self._disagree_s >= FUEL_DISAGREE_S and not self.fuel_disagree:
                self.fuel_disagree = True
                self.messages.append("FUEL DISAGREE-PROG 2/2")
        else:
            self._disagree_s = 0.0
        self.fuel_on_board_kg = fob_sensed if fob_sensed is not None else calculated
        self.gross_weight_kg = gw_sensed if gw_sensed is not None else p.zfw_kg + self.fuel_on_board_kg

    def _fuel_to_destination(self) -> float:
        pv = self.prediction
        along = self.lnav.out.along
        if pv is None:
            return 0.0
        s_end = self.plan.total_distance_m
        now = pv.at(max(along or 0.0, 0.0))
        return max(0.0, pv.at(s_end)["fuel_used"] - now["fuel_used"])

    def status(self) -> dict:
        sol = self.nav.solution
        return {"phase": gd.PHASE_NAMES[self.vnav.phase], "nav_source": sol.source,
                "anp_nm": round(sol.anp_m / NM, 3), "active_waypoint": getattr(self.lnav.active_waypoint, "ident", ""),
                "failures": ",".join(sorted(self.failures)), "mod_pending": int(self.pending is not None),
                "fuel_source": self.fuel_source}


def _distance(lat_rad: float, lon_rad: float, wp) -> float:
    """Great-circle distance (mean sphere; for the terminal-area test of the RNP only)."""
    return geodesy.distance_m(lat_rad, lon_rad, math.radians(wp.lat_deg), math.radians(wp.lon_deg))


def initial_perf(params, perf, db=None) -> PerfInit:
    """The INIT page as the crew filled it before the flight (``params``); entries left at
    0 (ZFW, cruise level, fuel) are the dispatcher's plan (``planning.plan_loading``)."""
    import dataclasses

    from navdata import RouteError, UnknownIdentError, parse_route

    from .flightplan import InvalidEntry, check_perf, route_error
    from .planning import LoadingError, default_zfw_kg, plan_loading, rule_cruise_altitude_ft

    try:
        route = parse_route(params.route, db)
    except (RouteError, UnknownIdentError) as exc:
        raise route_error(exc) from None
    zfw, fuel, cruise_ft = (float(getattr(params, k, 0.0) or 0.0) for k in ("zfw_kg", "fuel_kg", "cruise_altitude_ft"))
    init = PerfInit(zfw_kg=zfw or default_zfw_kg(perf), fuel_kg=fuel, reserves_kg=0.0,
                    cost_index=float(params.cost_index),
                    cruise_altitude_m=(cruise_ft or rule_cruise_altitude_ft(route.total_distance_m / NM, perf)) * FT,
                    isa_deviation_k=float(getattr(params, "forecast_isa_deviation_k", 0.0)),
                    wind_from_deg=float(getattr(params, "forecast_wind_from_deg", 0.0)),
                    wind_speed_m_s=float(getattr(params, "forecast_wind_speed_kt", 0.0)) * KT,
                    qnh_pa=float(params.qnh_hpa) * 100.0)
    check_perf(perf, init)   # the crew's entries, with the FMC's typed errors
    if zfw and fuel and cruise_ft:
        return init
    try:
        loading = plan_loading(params, perf, db, allow_fuel_shortage=True)
    except LoadingError as exc:
        raise InvalidEntry(str(exc)) from None
    return dataclasses.replace(init, zfw_kg=loading.zfw_kg, fuel_kg=loading.fuel_kg,
                               cruise_altitude_m=loading.cruise_altitude_ft * FT)


def make_core(unit_name: str, params) -> FmcCore:
    """The FMC ``unit_name`` (fmc_l master, fmc_r slave) for the flight in ``params``.
    Raises an :class:`~fmc_node.flightplan.FmcEntryError` (a ValueError) naming the fault
    for a route, level or weight the FMC refuses."""
    return FmcCore(unit_name, params)


