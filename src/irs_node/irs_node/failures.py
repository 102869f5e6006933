"""IRS failures: the kinds, their parameters, and what applying and clearing one does.
"""
from __future__ import annotations

import math

from avionics_bus.failures import Param
from avionics_bus.units import DEG

from .constants import ALIGN, DEFAULT_DRIFT_DPH, NAV, OFF

FAILURE_KINDS = {
    "total": "IRU failure: every label failure warning, iru_fault in the 270 word",
    "drift": "excessive drift: a gyro bias from now on (bias_dph=, default 0.1; or rate_nm_per_h=; "
             "axis=x|y|z|xy); SSM stays normal",
    "gyro_failure": "gyro failure: attitude invalid, failure warning on attitude-derived labels, iru_fault",
    "frozen": "frozen output: the last values repeat with normal SSM",
    "adc_loss": "loss of ADC input: free-inertial vertical channel, wind NCD, adc_fault",
    "power_loss": "power loss: silent; on recovery aligns again (ground) or comes up in ATT (flight)",
    "alignment_loss": "loss of alignment: in flight NAV -> ATT (attitude and heading only)",
}
FAILURE_PARAMS = {
    "drift": {"bias_dph": Param("gyro bias (default 0.1)", low=0.0, high=100.0, unit="deg/h"),
              "rate_nm_per_h": Param("drift rate instead of the bias (1 deg/h is about 60 nm/h)", low=0.0,
                                     high=6000.0, unit="nm/h"),
              "axis": Param("gyro axes the bias acts on (default xy)", choices=("x", "y", "z", "xy"))},
}


def _drift_vector(f) -> tuple[float, float, float]:
    if "rate_nm_per_h" in f.params:
        dph = f.param("rate_nm_per_h", 6.0) / 60.0     # R * bias: 1 deg/h ~ 60 nm/h
    else:
        dph = f.param("bias_dph", DEFAULT_DRIFT_DPH)
    b = dph * DEG / 3600.0
    axis = str(f.params.get("axis", "xy"))
    if axis == "x":
        return (b, 0.0, 0.0)
    if axis == "y":
        return (0.0, b, 0.0)
    if axis == "z":
        return (0.0, 0.0, b)
    return (b / math.sqrt(2.0), b / math.sqrt(2.0), 0.0)


class FailuresMixin:
    """Failures applied to and cleared from the unit."""

    # ================================================================ failures
    def apply_failure(self, f) -> None:
        if f.kind not in FAILURE_KINDS:
            raise KeyError(f"{self.unit_name}: no failure kind {f.kind!r}; kinds: {', '.join(FAILURE_KINDS)}")
        self.failures[f.kind] = f
        if f.kind == "power_loss":
            self._unpowered = True
            self._shut_down()
        elif f.kind == "frozen":
            self._frozen = self._last_out if self._last_out is not None else {}
        elif f.kind == "drift":
            self._drift = _drift_vector(f)
        elif f.kind == "adc_loss":
            self._air = (None, None)
        elif f.kind == "alignment_loss":
            if self.mode == NAV:
                self._enter_att(retain=True)
            elif self.mode == ALIGN:
                self._begin_alignment(fast=self.fast_realigning)

    def clear_failure(self, f) -> None:
        self.failures.pop(f.kind, None)
        if f.kind == "power_loss":
            self._unpowered = False
            if self.selector != OFF:
                self._powerup_pending = True
        elif f.kind == "frozen":
            self._frozen = None
        elif f.kind == "drift":
            self._drift = (0.0, 0.0, 0.0)
        elif f.kind == "gyro_failure":
            self._shut_down()
            self._powerup_pending = self.selector != OFF
