"""The view of a recording: the same page, fed from an MCAP file with a time slider.

The recording's bus frames go into a :class:`~view_node.model.BusMonitor` exactly as
the live bridge's do (the recorder keeps the CDR bytes the buses carried). Playing moves
simulated time on by ``speed`` x the wall time between updates; a seek rebuilds the
monitor from the frames of the last :data:`WARM_S` seconds before the new time (enough
for every label's freshness window) and the fault events before it; the ND's track is
sampled once from the whole recording.
"""
from __future__ import annotations

import json
import struct
import threading
import time

from avionics_bus.runner import Message

from .model import TRAIL_EVERY_S, TRAIL_POINTS, BusMonitor

WARM_S = 3.0
FAULT_TOPIC = "/avionics/fault"


def _string_of_cdr(data: bytes) -> str:
    (n,) = struct.unpack_from("<I", data, 4)
    return data[8:8 + n - 1].decode("utf-8", "replace")


class ReplaySource:
    def __init__(self, path: str, wiring, speed: float = 1.0):
        from avionics_ros.messages import from_cdr
        from flight_recordings.mcapfile import RecordingFile

        self.path = path
        self.wiring = wiring
        self._from_cdr = from_cdr
        self.rec = RecordingFile(path)
        self.lock = threading.Lock()
        self.origin_ns = self.rec.time_origin_ns()
        span = self.rec.time_range_ns()
        if span is None:
            raise ValueError(f"{path}: the recording holds no messages")
        self.start_s = max(0.0, (span[0] - self.origin_ns) / 1e9)
        self.end_s = (span[1] - self.origin_ns) / 1e9
        buses = {u.name for u in wiring.units.values() if u.transmits_a429}
        self.bus_ids = {cid: topic.rsplit("/", 1)[-1] for cid in self.rec.channel_ids()
                        for topic in [self.rec.topic_of(cid)]
                        if topic.startswith("/a429/") and topic.rsplit("/", 1)[-1] in buses}
        self.fault_ids = set(self.rec.channel_ids(FAULT_TOPIC))
        self.fault_events = [json.loads(_string_of_cdr(d)) for _, _, d in self.rec.iter_messages(self.fault_ids)]
        self.trail = self._sample_trail()
        self.speed = speed
        self.newest_frame_wall = None
        self._last_wall = None
        self.seek(self.start_s)

    def _sample_trail(self) -> list[tuple]:
        """The ND's own-ship track from the whole recording (the FMC's position words)."""
        for names in (("fmc_l", "fmc_r"), ("irs_l", "irs_c", "irs_r")):   # the IRSs only without FMC words
            probe = BusMonitor(self.wiring)
            ids = [cid for cid, name in self.bus_ids.items() if name in names]
            for _, _, data in self.rec.iter_messages(ids):
                probe.deliver(self._from_cdr(data, False))
            if probe.trail:
                return probe.trail
        return []

    # ------------------------------------------------------------ time
    def seek(self, t_s: float) -> None:
        t_s = min(max(t_s, self.start_s), self.end_s)
        self.monitor = BusMonitor(self.wiring)
        self.monitor.trail = [p for p in self.trail if p[0] <= t_s][-TRAIL_POINTS:]
        self.monitor._next_trail_ns = int(1e18)          # the trail is the recording's, not re-sampled
        self.t_s = max(self.start_s, t_s - WARM_S)
        for e in self.fault_events:
            if e.get("time_s", 0.0) <= self.t_s:
                self.monitor.fault_event(e)
        self._it = self.rec.iter_messages(list(self.bus_ids), start_ns=self.origin_ns + int(self.t_s * 1e9))
        self._pending = None
        self._feed_to(t_s)
        self._last_wall = None

    def play(self, speed: float) -> None:
        self.speed = max(0.0, min(speed, 100.0))
        self._last_wall = None

    def _feed_to(self, t_s: float) -> None:
        limit = self.origin_ns + int(t_s * 1e9)
        while True:
            if self._pending is None:
                try:
                    self._pending = next(self._it)
                except StopIteration:
                    break
            cid, t, data = self._pending
            if t > limit:
                break
            self._pending = None
            m = self._from_cdr(data, False)
            self.monitor.deliver(Message(self.bus_ids[cid], m.frame, m.payload))
        for e in self.fault_events:          # the fault events as their time comes
            if self.t_s < e.get("time_s", 0.0) <= t_s:
                self.monitor.fault_event(e)
        self.monitor.clock(int(t_s * 1e9))
        self.t_s = t_s

    def tick(self) -> None:
        now = time.monotonic()
        if self._last_wall is not None and self.speed > 0 and self.t_s < self.end_s:
            self._feed_to(min(self.end_s, self.t_s + (now - self._last_wall) * self.speed))
        self._last_wall = now

    # ------------------------------------------------------------ the server's calls
    def info(self) -> dict:
        return {"mode": "replay", "file": self.path, "t_s": round(self.t_s, 3), "start_s": self.start_s,
                "end_s": round(self.end_s, 3), "speed": self.speed, "trail_every_s": TRAIL_EVERY_S}

    def inject(self, text: str) -> dict:
        return {"ok": False, "message": "error: a recording cannot take faults (they happened, or did not, "
                                        "when it was flown; replay it on a graph with ./avionics rerun)"}


def run_replay(path: str, wiring, port: int = 0, speed: float = 1.0, on_url=print, stop=None) -> int:
    from .layout import layout, svg
    from .server import serve

    lay = layout(wiring)
    source = ReplaySource(path, wiring, speed)
    serve(source, svg(lay), lay.as_dict(), port=port, on_url=on_url, stop=stop)
    return 0
