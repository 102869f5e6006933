"""FCC monitor lane: what the channel and the other two transmit, to the cross-channel
monitor (``monitor.py``); isolation, redundancy loss, the autopilot disconnect, the autoland status.
"""
from __future__ import annotations

from .constants import AUTOLAND_HEIGHT_M, DISCONNECT_WARNING_S
from .modes import Autoland, Lateral, Vertical
from .monitor import CHANNELS
from .sensing import Sensed


class MonitorLaneMixin:
    """Step 4 of the FCC: the monitor lane."""

    # ------------------------------------------------------------------ monitor lane
    def channel_ok(self) -> bool:
        return self.inputs_ok and not self.monitor.isolated[self.unit_name] and not self.monitor.redundancy_lost

    def _monitor(self, inputs, s: Sensed, tx: dict, dt: float) -> None:
        """What this channel transmits and what the other two transmit, to the monitor.
        The thrust axis is lever 1: the channel commands the four levers alike, and a
        thrust failure of the command lane acts on all four."""
        mon = self.monitor
        samples, reports = {}, {}
        self._xch = {}
        own_ok = self.inputs_ok and not mon.isolated[self.unit_name] and not mon.redundancy_lost
        # on the runway after touchdown the crew has the levers in hand (reverse): not compared
        ground_rollout = self.on_ground and self.touchdown_t is not None
        samples[self.unit_name] = ({"pitch": tx["pitch"], "roll": tx["roll"],
                                    "thrust": None if ground_rollout else tx["levers"][0]} if own_ok else None)
        xc = inputs["cross_channel"]
        for c in self.others:
            v = xc[c]
            pitch = v.value("pitch_attitude_command")
            roll = v.value("roll_attitude_command")
            st = v.value("fcc_status")
            reports[c] = st
            lever = v.value("thrust_lever_1")
            if pitch is None or roll is None or st is None or not st.get("channel_valid") or lever is None:
                samples[c] = None
                self._xch[c] = None
                continue
            samples[c] = {"pitch": pitch, "roll": roll, "thrust": None if ground_rollout else lever}
            self._xch[c] = {"lever": lever, "pitch": pitch, "roll": roll, "fma": v.value("fma")}
        was = (set(c for c in CHANNELS if mon.isolated[c]), mon.redundancy_lost)
        if not self.engaged:
            return                    # standby: the monitor starts (with its grace period) with the channel
        mon.update(self.t, dt, samples, reports)
        now = (set(c for c in CHANNELS if mon.isolated[c]), mon.redundancy_lost)
        if now != was:
            for c in now[0] - was[0]:
                self._event(f"monitor: {c} isolated ({mon.reason.get(c)})")
            if now[1] and not was[1]:
                self._event(f"monitor: redundancy lost ({mon.redundancy_reason})")
                if self.ap_engaged:
                    self._disconnect("monitor: fewer than two good channels")
                else:
                    self.warning_until = self.t + DISCONNECT_WARNING_S
        if mon.isolated[self.unit_name] and self.ap_engaged:
            self.ap_engaged = False
            self._event("autopilot off in this channel (isolated)")

    def _disconnect(self, why: str, warn_s: float = DISCONNECT_WARNING_S) -> None:
        self.ap_engaged = False
        self.warning_until = self.t + warn_s
        self._event(f"autopilot disconnect: {why}")

    # ------------------------------------------------------------------ outputs
    def _autoland_status(self) -> Autoland:
        if self.touchdown_t is not None and self.ver == Vertical.NONE:
            return Autoland.NONE
        if self.lat in (Lateral.LOC, Lateral.ROLLOUT) and self.ver in (Vertical.GS, Vertical.FLARE, Vertical.NONE) \
                and (self.touchdown_t is not None or (self.h_rwy is not None and self.h_rwy < AUTOLAND_HEIGHT_M)):
            if self.monitor.redundancy_lost or not self.ap_engaged:
                return Autoland.NO_AUTOLAND
            n = self.monitor.good_channels()
            return Autoland.LAND_3 if n >= 3 else (Autoland.LAND_2 if n == 2 else Autoland.NO_AUTOLAND)
        return Autoland.NONE
