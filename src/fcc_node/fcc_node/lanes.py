"""FCC command lane: the failure kinds and what they do to the transmitted commands
(the monitor lane, ``monitor_lane.py``, keeps working).
"""
from __future__ import annotations

from .laws import DEG, clamp

FAILURE_KINDS = {
    "bias": "command lane: a constant added to one axis (axis=pitch|roll|thrust; value= deg, or % of lever; "
            "default 5 deg / 30 %)",
    "hardover": "command lane: one axis driven to its limit (axis=pitch|roll|thrust; sign=+1|-1)",
    "frozen": "command lane: the attitude and lever commands repeat their last values (the monitor lane goes on)",
    "noisy": "command lane: white noise on one axis (axis=pitch|roll|thrust; sigma= deg or % of lever; "
             "default 3 deg / 5 deg roll / 30 %)",
    "wrong_input": "the channel uses a wrong sensor value: input=pitch|roll|heading|cas|altitude biased by "
                   "value= (deg, kt or ft; default 5)",
}
AXES = ("pitch", "roll", "thrust")
HARDOVER = {"pitch": (25.0 * DEG, -15.0 * DEG), "roll": (35.0 * DEG, -35.0 * DEG), "thrust": (1.0, 0.0)}


def _axis(f) -> str:
    axis = str(f.params.get("axis", "pitch"))
    if axis not in AXES:
        raise ValueError(f"{f.spec()}: axis must be one of {', '.join(AXES)}")
    return axis


class CommandLaneMixin:
    """Failures applied to and cleared from the channel; the command lane's output."""

    # ================================================================== failures
    def apply_failure(self, f) -> None:
        if f.kind not in FAILURE_KINDS:
            raise ValueError(f"{self.unit_name}: unknown failure kind {f.kind!r}")
        if f.kind in ("bias", "hardover", "noisy"):
            _axis(f)
        if f.kind == "wrong_input" and str(f.params.get("input", "pitch")) not in (
                "pitch", "roll", "heading", "cas", "altitude"):
            raise ValueError(f"{f.spec()}: input must be pitch, roll, heading, cas or altitude")
        self.failures[f.kind] = f
        if f.kind == "frozen":
            self.frozen_tx = dict(self.last_tx) if self.last_tx else None
        self._event(f"failure {f.kind} {f.params}")

    def clear_failure(self, f) -> None:
        self.failures.pop(f.kind, None)
        if f.kind == "frozen":
            self.frozen_tx = None
        self._event(f"failure {f.kind} cleared")

    # ------------------------------------------------------------------ command-lane failures
    def _command_lane_failures(self, cmd: dict) -> dict:
        tx = {"pitch": cmd["pitch"], "roll": cmd["roll"], "levers": tuple(cmd["levers"])}
        if not self.failures:
            return tx
        if "frozen" in self.failures:
            if self.frozen_tx is None:
                self.frozen_tx = dict(tx)
            fz = self.frozen_tx
            tx["pitch"], tx["roll"], tx["levers"] = fz["pitch"], fz["roll"], tuple(fz["levers"])
        f = self.failures.get("bias")
        if f is not None:
            axis = _axis(f)
            if axis == "thrust":
                b = f.param("value", 30.0) / 100.0
                tx["levers"] = tuple(clamp(x + b, -1.0, 1.0) for x in tx["levers"])
            else:
                tx[axis] = tx[axis] + f.param("value", 5.0) * DEG
        f = self.failures.get("hardover")
        if f is not None:
            axis = _axis(f)
            hi, lo = HARDOVER[axis]
            v = hi if f.param("sign", 1.0) >= 0 else lo
            if axis == "thrust":
                tx["levers"] = (v,) * len(tx["levers"])
            else:
                tx[axis] = v
        f = self.failures.get("noisy")
        if f is not None:
            axis = _axis(f)
            if axis == "thrust":
                sig = f.param("sigma", 30.0) / 100.0
                tx["levers"] = tuple(clamp(x + self.rng.gauss(0.0, sig), -1.0, 1.0) for x in tx["levers"])
            else:
                sig = f.param("sigma", 5.0 if axis == "roll" else 3.0) * DEG
                tx[axis] = tx[axis] + self.rng.gauss(0.0, sig)
        tx["pitch"] = clamp(tx["pitch"], -89 * DEG, 89 * DEG)
        tx["roll"] = clamp(tx["roll"], -89 * DEG, 89 * DEG)
        return tx
