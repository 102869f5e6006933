"""Shared helpers of the EICAS tests: the worktree's tables, the proposed wiring built
from PROPOSED_CHANGES.md, a signal-level driver, and scripted bus sources."""
from __future__ import annotations

import math
from functools import lru_cache
from pathlib import Path

from avionics_bus.a429 import Status
from avionics_bus.labels import LabelTable
from avionics_bus.runner import SILENT, Out
from avionics_bus.wiring import Wiring
from eicas_node.alert_table import AlertTable
from eicas_node.alerting import Alerting
from eicas_node.scenario import cruise_signals, ground_signals

ROOT = Path(__file__).resolve().parents[3]
CONFIG = ROOT / "ros2_ws" / "config"
TABLE_PATH = CONFIG / "alerts.yaml"
DT = 0.1
KT = 1852.0 / 3600.0
FT = 0.3048
PSI = 6894.757293168
QT = 0.946352946e-3
DEG = math.pi / 180.0


@lru_cache(maxsize=None)
def table() -> AlertTable:
    return AlertTable.load(TABLE_PATH)


@lru_cache(maxsize=None)
def current_wiring() -> Wiring:
    return Wiring.load(CONFIG / "wiring.yaml", LabelTable.load(CONFIG / "labels.csv"))


proposed_wiring = current_wiring   # the EICAS rows and ports are in the project's tables now


class Driver:
    """Alerting on signals at fixed 100 ms steps from ``t0``: ``run(seconds, **changes)``."""

    def __init__(self, base: dict, t0: float = 100.0, tab: AlertTable | None = None, warm_s: float = 6.0):
        self.al = Alerting(tab or table())
        self.sig = dict(base)
        self.t0 = t0
        self.k = 0
        self.run(warm_s)

    @property
    def t(self) -> float:
        return round(self.t0 + self.k * DT, 6)

    def step(self, **changes) -> "Driver":
        self.sig.update(changes)
        self.al.step(self.sig, self.t)
        self.k += 1
        return self

    def run(self, seconds: float, **changes) -> "Driver":
        self.sig.update(changes)
        for _ in range(round(seconds / DT)):
            self.step()
        return self

    def skip(self, seconds: float) -> "Driver":
        """Let time pass without a step (the timers are times, not step counts)."""
        self.k += round(seconds / DT)
        return self

    def active(self, msg_id: str) -> bool:
        return msg_id in self.al.active

    def shown(self, msg_id: str) -> bool:
        return self.al.is_shown(msg_id)

    def texts(self) -> list[str]:
        return [pl.msg.text for pl in self.al.page_lines()]

    def ids(self) -> list[str]:
        return [pl.msg.id for pl in self.al.page_lines()]


# ---------------------------------------------------------------------- bus sources
class World:
    """What the scripted sources transmit (SI, as the cores would), changeable in a test."""

    def __init__(self):
        self.n1 = [0.90] * 4
        self.n2 = [0.95] * 4
        self.egt_k = [750 + 273.15] * 4
        self.ff = [3000 / 3600.0] * 4
        self.oil_p = [60 * PSI] * 4
        self.oil_t = [100 + 273.15] * 4
        self.oil_q = [18 * QT] * 4
        self.n1_failed: set = set()     # engine indices whose EEC sends N1 with failure warning
        self.eec = [{"running": 1, "starting": 0, "flameout": 0, "fire": 0, "reverser_deployed": 0, "fault": 0}
                    for _ in range(4)]
        self.irs = {u: {"nav_mode": 1} for u in "lcr"}
        self.pitch = 2.5 * DEG
        self.adc = {n: {"cas": 280 * KT, "alt": 35000 * FT, "vmo": 330 * KT, "discrete": {}} for n in (1, 2, 3)}
        self.fcc = {u: {"status": {"channel_valid": 1}, "lever": 0.85,
                        "fma": {"lateral_mode": 2, "vertical_mode": 3, "autothrottle_mode": 2, "autopilot_engaged": 1,
                                "autoland_status": 0, "autopilot_disconnect_warning": 0}} for u in "lcr"}
        self.fmc = {u: {"master": int(u == "l"), "phase": 3} for u in "lr"}
        self.v1 = 150 * KT
        self.gw, self.zfw = 300000.0, 200000.0
        self.ra = None
        self.gear = {"nose_down_locked": 0, "left_down_locked": 0, "right_down_locked": 0, "in_transit": 0,
                     "weight_on_wheels": 0, "lever_down": 0}
        self.flaps = {"lever_position": 0, "in_transit": 0, "landing_configuration": 0}
        self.silent: set = set()

    def sources(self, wiring: Wiring, skip=()) -> dict:
        """unit name -> script(t) for every source EICAS reads that the wiring has."""
        w = self
        out = {}

        def silent_or(name, fn):
            return lambda t: SILENT if name in w.silent else fn(t)

        for i in range(4):
            def eec(t, i=i):
                n1 = Out(None, Status.FAILURE_WARNING) if i in w.n1_failed else w.n1[i]
                return {"n1_actual": n1, "n2_actual": w.n2[i], "exhaust_gas_temperature": w.egt_k[i],
                        "fuel_flow": w.ff[i], "oil_pressure": w.oil_p[i], "oil_temperature": w.oil_t[i],
                        "oil_quantity": w.oil_q[i], "eec_status": w.eec[i]}
            out[f"eec_{i + 1}"] = silent_or(f"eec_{i + 1}", eec)
        for u in "lcr":
            def irs(t, u=u):
                return {"irs_discrete": w.irs[u], "pitch_angle": w.pitch}
            out[f"irs_{u}"] = silent_or(f"irs_{u}", irs)

            def fcc(t, u=u):
                f = w.fcc[u]
                return {"fcc_status": f["status"], "fma": f["fma"], **{f"thrust_lever_{n}": f["lever"] for n in (1, 2, 3, 4)}}
            out[f"fcc_{u}"] = silent_or(f"fcc_{u}", fcc)
        for n in (1, 2, 3):
            def adc(t, n=n):
                a = w.adc[n]
                return {"computed_airspeed": a["cas"], "baro_corrected_altitude": a["alt"],
                        "max_allowable_airspeed": a["vmo"], "adc_discrete": a["discrete"]}
            out[f"adc_{n}"] = silent_or(f"adc_{n}", adc)
        for u in "lr":
            def fmc(t, u=u):
                return {"fmc_status": w.fmc[u], "v1": w.v1, "gross_weight": w.gw, "zero_fuel_weight": w.zfw}
            out[f"fmc_{u}"] = silent_or(f"fmc_{u}", fmc)
        for n in (1, 2, 3):
            out[f"ra_{n}"] = silent_or(f"ra_{n}", lambda t: {"radio_height": w.ra})
        out["sfcc_1"] = silent_or("sfcc_1", lambda t: {"flap_lever": w.flaps})
        out["lgciu_1"] = silent_or("lgciu_1", lambda t: {"gear_status": w.gear})
        return {k: v for k, v in out.items() if k in wiring.units and k not in skip}


def bed_with(core, wiring: Wiring, world: World, units: dict | None = None):
    """EICAS on a test bed; ``units``: real cores (name -> core) instead of scripted sources."""
    from avionics_bus.testbed import TestBed

    bed = TestBed(wiring=wiring).with_unit("eicas", core)
    for name, unit_core in (units or {}).items():
        bed.with_unit(name, unit_core)
    for name, script in world.sources(wiring, skip=tuple(units or ())).items():
        bed.with_source(name, script)
    return bed


def base(name: str) -> dict:
    """The signals a message's condition is driven from: cruise, or lined up for take-off."""
    if name == "cruise":
        return cruise_signals()
    s = ground_signals()          # take-off configuration check: on the ground at idle, flaps 10
    s.update(flap_lever=3, flaps_takeoff=True, cas_kt=None, v1_passed=False)
    return s
