"""Signal scenarios for EICAS without the bus: a nominal cruise (the base the message
tests change one thing of) and a nominal gate-to-roll-out sequence (which must raise no
WARNING or CAUTION). The figures are plausible 747-400 values of the kind the plant
flies (the aircraft files' ``engine_model`` figures for the engines); they are test
inputs, not data.
"""
from __future__ import annotations

from .signals import ADC_UNITS, CATALOGUE, ENGINES, FCC_UNITS, FCMC_UNITS, FMC_UNITS, IRS_UNITS, XPDR_UNITS

__all__ = ["cruise_signals", "nominal_flight", "ground_signals"]

TAKEOFF_DETENT = 3      # flaps 10 on the 747-400 (index in the type's configurations)
LANDING_DETENT = 6      # flaps 30


def _engines(s: dict, n1, n2, egt, ff, oil_p, oil_t, lever, running=True, starting=False) -> None:
    for n in ENGINES:
        s.update({f"eng{n}_n1_pct": n1, f"eng{n}_n2_pct": n2, f"eng{n}_egt_c": egt, f"eng{n}_ff_kg_h": ff,
                  f"eng{n}_oil_press_psi": oil_p, f"eng{n}_oil_temp_c": oil_t, f"eng{n}_oil_qty_qt": 18.0,
                  f"eng{n}_vib_units": 0.8, f"eng{n}_running": running, f"eng{n}_starting": starting,
                  f"eng{n}_flameout": False, f"eng{n}_fire": False, f"eng{n}_reverser_deployed": False,
                  f"eng{n}_eec_fault": False, f"eng{n}_n1_fail": False, f"eng{n}_fuel_cutoff": not (running or starting),
                  f"eng{n}_lever_pct": lever})
    s["eng_run_count"] = sum(not s[f"eng{n}_fuel_cutoff"] for n in ENGINES)
    s["eng_starting_any"] = any(s[f"eng{n}_starting"] for n in ENGINES)


def cruise_signals() -> dict:
    """Every catalogue signal a unit produces, at a nominal cruise (FL350, M0.85)."""
    s: dict = {"takeoff_thrust_n1_pct": 75.0}
    _engines(s, 90.0, 95.0, 750.0, 3000.0, 60.0, 100.0, 85.0)
    for n in ADC_UNITS:
        s.update({f"adc{n}_cas_kt": 280.0, f"adc{n}_altitude_ft": 35000.0, f"adc{n}_fault": False,
                  f"adc{n}_probe_heat_fault": False})
    s.update(cas_kt=280.0, vmo_kt=330.0, radio_height_ft=None, pitch_deg=2.5)
    for u in IRS_UNITS:
        s.update({f"irs_{u}_fault": False, f"irs_{u}_align_fault": False, f"irs_{u}_att_mode": False,
                  f"irs_{u}_nav_mode": True, f"irs_{u}_align_mode": False, f"irs_{u}_motion": False})
    for u in FCC_UNITS:
        s.update({f"fcc_{u}_valid": True, f"fcc_{u}_isolated": False, f"fcc_{u}_fault": False})
    s.update(ap_engaged=True, ap_disconnect_warning=False, ap_lateral_mode=2, ap_vertical_mode=3,
             autothrottle_mode=2, autothrottle_disconnected=False, autoland_status=0, toga_mode=False)
    for u in FMC_UNITS:
        s.update({f"fmc_{u}_fault": False, f"fmc_{u}_master": u == "l"})
    s.update(fmc_master_count=1, v1_kt=150.0, fmc_fuel_kg=100000.0)
    s.update(on_ground=False, gear_down_locked=False, gear_lever_down=False, flap_lever=0, flaps_takeoff=False,
             flaps_landing=False, v1_passed=True, park_brake_set=False, speedbrake_armed=False)
    for n in FCMC_UNITS:
        s[f"fcmc{n}_fault"] = False
    s.update(fuel_on_board_kg=100000.0, fuel_used_kg=50000.0, fuel_at_start_kg=150000.0, xfeed_config_fault=False)
    s.update({name: False for name in ("fcmc_qty_low", "fcmc_imbal_a", "fcmc_imbal_b", "fcmc_imbal_c", "fcmc_xfeed_config",
                                       "fcmc_fuel_leak", "fcmc_jett_sys", "fcmc_low_level", "fcmc_pump_disagree",
                                       "fcmc_valve_disagree")})
    for n in ENGINES:
        s[f"fuel_main{n}_kg"] = 20000.0
        s[f"fuel_press_eng{n}_low"] = False
    s.update(gpws_fault=False, gpws_pull_up=False, gpws_windshear=False)
    for u in XPDR_UNITS:
        s[f"xpdr_{u}_fault"] = False
    unknown = set(s) - set(CATALOGUE)
    if unknown:
        raise KeyError(f"scenario uses signals not in the catalogue: {sorted(unknown)}")
    return s


def ground_signals() -> dict:
    """At the gate: on the ground, engines running at idle, flaps up, gear down."""
    s = cruise_signals()
    _engines(s, 22.0, 63.0, 420.0, 800.0, 30.0, 60.0, 0.0)
    for n in ADC_UNITS:
        s[f"adc{n}_cas_kt"] = None
        s[f"adc{n}_altitude_ft"] = 50.0
    s.update(cas_kt=None, radio_height_ft=0.0, pitch_deg=0.5, on_ground=True, gear_down_locked=True,
             gear_lever_down=True, ap_engaged=False, ap_lateral_mode=0, ap_vertical_mode=0, autothrottle_mode=1,
             v1_passed=False, fuel_used_kg=0.0, fuel_on_board_kg=150000.0, fmc_fuel_kg=150000.0)
    return s


def _ramp(t, t0, t1, v0, v1):
    if t <= t0:
        return v0
    if t >= t1:
        return v1
    return v0 + (v1 - v0) * (t - t0) / (t1 - t0)


def nominal_flight(dt: float = 0.1):
    """(t, signals) from the gate (engines off) through engine start, take-off, climb,
    cruise, descent, an autoland with LAND 3 and the roll-out to 60 kt."""
    t = 0.0
    end = 1900.0
    t_to, t_rot, t_lof = 200.0, 264.0, 268.0
    t_cruise, t_descent, t_gear, t_flaps30, t_td = 600.0, 900.0, 1560.0, 1580.0, 1700.0
    while t <= end + 1e-9:
        s = ground_signals()
        # ------------------------------------------------ engines
        for n in ENGINES:
            start = 20.0 + 15.0 * (n - 1)
            if t < start:
                vals = dict(n1=0.0, n2=0.0, egt=30.0, ff=0.0, op=0.0, ot=30.0, running=False, starting=False)
            elif t < start + 50.0:
                f = (t - start) / 50.0
                vals = dict(n1=22.0 * f, n2=63.0 * f, egt=30.0 + 570.0 * min(1.0, 2 * f), ff=800.0 * f,
                            op=30.0 * f, ot=30.0 + 20 * f, running=False, starting=True)
            else:
                if t < t_to:
                    n1, egt, ff, op = 22.0, 420.0, 800.0, 30.0
                elif t < t_cruise:
                    n1 = _ramp(t, t_to, t_to + 7.0, 22.0, 100.0) if t < t_lof + 60 else 95.0
                    egt = _ramp(t, t_to, t_to + 7.0, 420.0, 880.0) if t < t_lof + 60 else 850.0
                    ff, op = 9000.0, 75.0
                elif t < t_descent:
                    n1, egt, ff, op = 90.0, 750.0, 3000.0, 60.0
                elif t < t_gear:
                    n1, egt, ff, op = 30.0, 450.0, 900.0, 35.0
                elif t < t_td + 2:
                    n1, egt, ff, op = 60.0, 600.0, 2500.0, 50.0
                else:
                    n1, egt, ff, op = 70.0, 650.0, 2000.0, 55.0     # reverse thrust
                vals = dict(n1=n1, n2=63.0 + 0.38 * (n1 - 22.0), egt=egt, ff=ff, op=op,
                            ot=_ramp(t, start + 50.0, start + 400.0, 50.0, 100.0), running=True, starting=False)
            s.update({f"eng{n}_n1_pct": vals["n1"], f"eng{n}_n2_pct": vals["n2"], f"eng{n}_egt_c": vals["egt"],
                      f"eng{n}_ff_kg_h": vals["ff"], f"eng{n}_oil_press_psi": vals["op"],
                      f"eng{n}_oil_temp_c": vals["ot"], f"eng{n}_running": vals["running"],
                      f"eng{n}_starting": vals["starting"],
                      f"eng{n}_fuel_cutoff": not (vals["running"] or vals["starting"]),
                      f"eng{n}_reverser_deployed": t_td + 1.0 <= t,
                      f"eng{n}_lever_pct": (100.0 if t_to <= t < t_lof + 60 else 85.0 if t < t_descent
                                            else 0.0 if t < t_gear else 50.0 if t < t_td - 3 else 0.0)})
        s["eng_run_count"] = sum(not s[f"eng{n}_fuel_cutoff"] for n in ENGINES)
        s["eng_starting_any"] = any(s[f"eng{n}_starting"] for n in ENGINES)
        # ------------------------------------------------ speed, height, attitude
        if t < t_to:
            cas, height, pitch = None, 0.0, 0.5
        elif t < t_lof:
            v = 2.5 * (t - t_to)
            cas = v if v >= 30.0 else None
            height = 0.0
            pitch = 0.5 if t < t_rot else 0.5 + 2.5 * (t - t_rot)
        elif t < t_td:
            if t < t_cruise:
                cas = min(170.0 + 1.0 * (t - t_lof), 300.0)
            elif t < t_descent:
                cas = 280.0
            else:
                cas = max(280.0 - 0.25 * (t - t_descent), 150.0)
            if t < t_cruise:
                height = 33.0 * (t - t_lof)
            elif t < t_descent:
                height = 10000.0
            else:
                height = max(10000.0 - 12.0 * (t - t_descent), 0.0) if t < t_td - 40 else 13.0 * (t_td - t)
            pitch = 10.0 if t < t_cruise else 2.5
        else:
            cas = max(140.0 - 3.0 * (t - t_td), 60.0)
            height, pitch = 0.0, 0.5
        on_ground = t < t_lof or t >= t_td
        for n in ADC_UNITS:
            s[f"adc{n}_cas_kt"] = cas
            s[f"adc{n}_altitude_ft"] = 50.0 + height
        s["cas_kt"] = cas
        s["vmo_kt"] = 365.0
        s["radio_height_ft"] = height if height <= 2500.0 else None
        s["pitch_deg"] = pitch
        s["on_ground"] = on_ground
        s["v1_passed"] = (cas is not None and cas >= 150.0) if on_ground else True
        # ------------------------------------------------ configuration
        gear_up = t_lof + 4.0 <= t < t_gear
        s["gear_down_locked"] = not (t_lof + 4.0 <= t < t_gear + 8.0)
        s["gear_lever_down"] = not gear_up
        if t < 120.0:
            lever, transit = 0, False
        elif t < t_lof + 80.0:
            lever, transit = TAKEOFF_DETENT, t < 125.0
        elif t < t_flaps30:
            lever, transit = 0, t < t_lof + 120.0
        else:
            lever, transit = LANDING_DETENT, t < t_flaps30 + 30.0
        s["flap_lever"] = lever
        s["flaps_takeoff"] = lever == TAKEOFF_DETENT and not transit
        s["flaps_landing"] = lever == LANDING_DETENT
        # ------------------------------------------------ autoflight
        toga = t_to <= t < t_lof + 15.0
        ap = t_lof + 20.0 <= t < t_td + 30.0
        approach = t_gear <= t
        s["toga_mode"] = toga
        s["ap_engaged"] = ap
        s["ap_lateral_mode"] = 1 if toga else (5 if approach and t < t_td else 6 if t >= t_td else 2) if (ap or toga) else 0
        s["ap_vertical_mode"] = (1 if toga else (8 if t_td - 4 <= t < t_td else 7 if approach and t < t_td
                                                 else 0 if t >= t_td else 3)) if (ap or toga) else 0
        s["autothrottle_mode"] = 1 if t < t_lof + 60 else (2 if t < t_td else 0)
        s["autoland_status"] = 3 if (approach and height < 1500.0) or t >= t_td else 0
        # ------------------------------------------------ fuel
        used = 0.0 if t < 20.0 else 4 * 2.0 * (t - 20.0)
        s["fuel_used_kg"] = used if t >= 20.0 else None
        s["fuel_at_start_kg"] = 150000.0 if t >= 20.0 else None
        s["fuel_on_board_kg"] = 150000.0 - used
        s["fmc_fuel_kg"] = 150000.0 - used
        for n in ENGINES:
            s[f"fuel_main{n}_kg"] = 30000.0 - used / 4
        yield round(t, 6), s
        t += dt
