"""Air data computer: altitudes, airspeeds, Mach and temperatures from the pitot-static
line and the total-air-temperature probe, with the flight model's atmosphere inverted.

Outputs (ARINC 429, equipment 006): 203 pressure altitude (1013.25 hPa), 204
baro-corrected altitude for the set QNH, 205 Mach, 206 CAS, 207 VMO/MMO as a CAS,
210 TAS, 211 TAT, 212 altitude rate, 213 SAT, 234 the QNH set, 270 discretes.

Below 30 kt the airspeeds, Mach and TAS go as no computed data: the pressure
difference is too small to mean anything (real ADCs clamp or flag there too).

Failures a real ADC cannot see itself keep their labels NORMAL with wrong data; only
comparison with the other ADCs (in the FCCs and EICAS) catches them:
- ``pitot_blockage`` (``drain=blocked``, the default: the total pressure is trapped, so
  CAS follows altitude like an altimeter, rising in a climb; ``drain=open``: the trapped
  pressure leaks to static through the drain hole and CAS falls to zero);
- ``static_blockage``: static pressure frozen: altitude and altitude rate freeze, CAS
  reads low in a climb and high in a descent;
- ``heater_failure``: the probe-heat fault shows at once in the 270 word; the pitot
  tube ices and blocks ``delay=`` seconds later (default 60);
- ``total``: the computer detects its own failure: every label failure warning.
"""
from __future__ import annotations

import math

from avionics_bus.a429 import Status
from avionics_bus.failures import Param
from avionics_bus.runner import Out
from avionics_bus.units import KT
from avionics_common import atmosphere as atm

FAILURE_KINDS = {
    "pitot_blockage": "pitot tube blocked; drain=blocked (CAS acts as an altimeter) or drain=open (CAS to 0)",
    "static_blockage": "static port blocked: altitude frozen, CAS wrong in climb and descent",
    "heater_failure": "probe heat fails; the pitot tube ices and blocks after delay= s (default 60)",
    "total": "computer failure: every label failure warning",
}
FAILURE_PARAMS = {
    "pitot_blockage": {"drain": Param("the drain hole: blocked (default) or open", choices=("blocked", "open"))},
    "heater_failure": {"delay": Param("time from the heater failure to the blockage (default 60)", low=0.0,
                                      high=3600.0, unit="s")},
}

MIN_AIRSPEED = 30 * KT
ALTITUDE_RATE_TAU_S = 1.0
DRAIN_TIME_CONSTANT_S = 5.0
TAT_RECOVERY = 0.98


class AdcCore:
    def __init__(self, unit_name: str, qnh_pa: float = atm.P0, vmo_cas_m_s: float = 365 * KT, mmo: float = 0.92):
        self.unit_name = unit_name
        self.qnh_pa = qnh_pa
        self.vmo = vmo_cas_m_s
        self.mmo = mmo
        self.failures: dict[str, object] = {}
        self.trapped_pt: float | None = None
        self.frozen_ps: float | None = None
        self.heater_failed_at: float | None = None
        self.t = 0.0
        self.last_hp: float | None = None
        self.altitude_rate = 0.0

    # -------------------------------------------------------- failures
    def apply_failure(self, f) -> None:
        self.failures[f.kind] = f
        if f.kind == "heater_failure":
            self.heater_failed_at = self.t

    def clear_failure(self, f) -> None:
        self.failures.pop(f.kind, None)
        if f.kind in ("pitot_blockage", "heater_failure"):
            self.trapped_pt = None
            self.heater_failed_at = None
        if f.kind == "static_blockage":
            self.frozen_ps = None

    def _pitot_blocked(self) -> bool:
        if "pitot_blockage" in self.failures:
            return True
        f = self.failures.get("heater_failure")
        return f is not None and self.t - self.heater_failed_at >= f.param("delay", 60.0)

    def _drain_open(self) -> bool:
        f = self.failures.get("pitot_blockage")
        return f is not None and str(f.params.get("drain", "blocked")) == "open"

    # -------------------------------------------------------- step
    def step(self, inputs, dt: float):
        self.t = inputs.time_s + dt   # the end of this step: the flight's clock, also after a restart
        line = inputs["pitot_static"]
        if "total" in self.failures:
            return {name: Out(None, Status.FAILURE_WARNING) for name in _ALL_LABELS} | {
                "adc_discrete": Out(self._discrete(computer_fail=1), Status.NORMAL)}
        if line.values is None:  # the pneumatic line is gone (should not happen): nothing computed
            return {"adc_discrete": self._discrete()}
        pt = line.get("total_pressure")
        ps = line.get("static_pressure")
        tat = line.get("total_air_temperature")
        if "static_blockage" in self.failures:
            self.frozen_ps = ps if self.frozen_ps is None else self.frozen_ps
            ps = self.frozen_ps
        if self._pitot_blocked():
            if self.trapped_pt is None:
                self.trapped_pt = pt
            elif self._drain_open():
                self.trapped_pt += (ps - self.trapped_pt) * min(1.0, dt / DRAIN_TIME_CONSTANT_S)
            pt = self.trapped_pt
        qc = max(pt - ps, 0.0)
        hp = atm.pressure_altitude_from_static(ps)
        baro = atm.baro_altitude(ps, self.qnh_pa)
        if self.last_hp is not None:
            rate = (hp - self.last_hp) / dt
            self.altitude_rate += (rate - self.altitude_rate) * min(1.0, dt / ALTITUDE_RATE_TAU_S)
        self.last_hp = hp
        out = {"pressure_altitude": hp, "baro_corrected_altitude": baro, "altitude_rate": self.altitude_rate,
               "baro_correction": self.qnh_pa, "total_air_temperature": tat,
               "adc_discrete": self._discrete()}
        cas = atm.cas_from_impact_pressure(qc)
        mach = atm.mach_from_pressures(ps + qc, ps)
        sat = atm.static_temperature(tat, mach, TAT_RECOVERY)
        out["static_air_temperature"] = sat
        out["max_allowable_airspeed"] = min(self.vmo, atm.mach_to_cas(self.mmo, ps))
        if cas >= MIN_AIRSPEED:
            out["computed_airspeed"] = cas
            out["mach"] = mach
            out["true_airspeed"] = atm.mach_to_tas(mach, sat)
        return out

    def _discrete(self, computer_fail: int = 0) -> dict:
        heater = "heater_failure" in self.failures
        return {"pitot_heat_on": 0 if heater else 1, "pitot_static_heat_on": 0 if heater else 1,
                "static_heat_on": 1, "tat_heat_on": 1, "computer_fail": computer_fail,
                "heater_fault": int(heater), "pitot_fault": 0, "static_fault": 0}

    def status(self) -> dict:
        return {"qnh_hpa": round(self.qnh_pa / 100, 1), "failures": ",".join(sorted(self.failures))}


_ALL_LABELS = ("pressure_altitude", "baro_corrected_altitude", "mach", "computed_airspeed",
               "max_allowable_airspeed", "true_airspeed", "total_air_temperature", "altitude_rate",
               "static_air_temperature", "baro_correction")


def make_core(unit_name: str, params) -> AdcCore:
    """The ADC of ``unit_name`` for the flight in ``params`` (aircraft limits, QNH)."""
    from avionics_common.aircraft import load_aircraft

    perf = load_aircraft(params.aircraft)
    setting_hpa = float(getattr(params, "altimeter_setting_hpa", 0.0) or params.qnh_hpa)  # the crew's setting
    return AdcCore(unit_name, setting_hpa * 100.0, perf.limits.vmo_cas, perf.limits.mmo)
