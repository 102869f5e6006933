"""The live bridge: a node on the flight's graph that listens to every bus (as a bus
analyser does), to
``/clock`` and to the fault events, and serves the page (:mod:`view_node.server`).

A fault typed into the page is checked with the command line's own checks, then sent on
``/avionics/fault_request``: the unit it names (or the launcher, for kill, freeze,
restart) takes it; the unit's fault event on ``/avionics/fault`` comes back to the page
and goes into the recording.
"""
from __future__ import annotations

import json
import threading
import time

from avionics_bus.runner import Message

from . import faults
from .model import BusMonitor


class LiveSource:
    def __init__(self, wiring, checker=None, domain: int | None = None):
        import rclpy
        from rosgraph_msgs.msg import Clock
        from std_msgs.msg import String, UInt32MultiArray

        from avionics_ros.messages import BUS_QOS, CLOCK_QOS, CLOCK_TOPIC, FAULT_REQUEST_TOPIC, FAULT_TOPIC, from_cdr

        self.wiring = wiring
        self.checker = checker
        self.domain = domain
        self.lock = threading.Lock()
        self.monitor = BusMonitor(wiring)
        self.newest_frame_wall = None
        self.requests: list[dict] = []
        self._from_cdr = from_cdr
        self._String = String
        if not rclpy.ok():
            rclpy.init(args=[])
        self.node = rclpy.create_node("avionics_view")
        # the QoS every unit and `bus echo` read the buses with; best effort lost whole seconds
        # of the IRSs' 50 Hz frames on the loaded machine
        self._subs = [self.node.create_subscription(UInt32MultiArray, f"/a429/{name}", self._on_bus, BUS_QOS,
                                                    raw=True) for name in self.monitor.transmitters]
        self._subs.append(self.node.create_subscription(Clock, CLOCK_TOPIC, self._on_clock, CLOCK_QOS))
        self._subs.append(self.node.create_subscription(String, FAULT_TOPIC, self._on_fault, 100))
        self._req_pub = self.node.create_publisher(String, FAULT_REQUEST_TOPIC, 10)
        # the CDUs: the FMC node's screen and key topics (fmc_node.node.cdu_topics)
        from avionics_ros.messages import LATCHED_QOS

        self._cdu_pubs = {}
        for fmc in sorted(u.name for u in wiring.units.values() if u.equipment.name == "fmc"):
            self._subs.append(self.node.create_subscription(
                String, f"/{fmc}/cdu/screen", lambda msg, fmc=fmc: self._on_cdu(fmc, msg), LATCHED_QOS))
            self._cdu_pubs[fmc] = self.node.create_publisher(String, f"/{fmc}/cdu/keys", 50)
        self._executor = rclpy.executors.SingleThreadedExecutor()
        self._executor.add_node(self.node)
        self._thread = threading.Thread(target=self._spin, name="view-ros", daemon=True)
        self._running = True
        self._thread.start()

    def _spin(self) -> None:
        from rclpy.executors import ExternalShutdownException

        while self._running:
            try:
                self._executor.spin_once(timeout_sec=0.1)
            except ExternalShutdownException:    # SIGINT/SIGTERM: rclpy shut down, the server stops
                return

    def stopped(self) -> bool:
        import rclpy

        return not rclpy.ok()

    def _on_bus(self, raw: bytes) -> None:
        try:
            m = self._from_cdr(raw, False)
        except ValueError:
            return
        with self.lock:
            self.monitor.deliver(Message(m.source, m.frame, m.payload))
            self.newest_frame_wall = time.time()

    def _on_clock(self, msg) -> None:
        with self.lock:
            self.monitor.clock(msg.clock.sec * 1_000_000_000 + msg.clock.nanosec)

    def _on_cdu(self, fmc: str, msg) -> None:
        with self.lock:
            self.monitor.cdu_screen(fmc, msg.data)

    def _on_fault(self, msg) -> None:
        try:
            event = json.loads(msg.data)
        except ValueError:
            return
        with self.lock:
            self.monitor.fault_event(event)

    # ------------------------------------------------------------ the server's calls
    def info(self) -> dict:
        return {"mode": "live", "domain": self.domain, "t_s": round(self.monitor.now_ns / 1e9, 3)}

    def tick(self) -> None:
        pass

    def inject(self, text: str) -> dict:
        spec, message = faults.check(text, self.monitor.now_ns / 1e9, self.checker)
        if spec is None:
            return {"ok": False, "message": message}
        self._req_pub.publish(self._String(data=spec))
        self.requests.append({"spec": spec, "t_s": self.monitor.now_ns / 1e9})
        return {"ok": True, "spec": spec, "message": message + " (sent on /avionics/fault_request)"}

    def cdu_key(self, fmc: str, key: str) -> dict:
        """A CDU key pressed on the page, sent to that FMC (applied at its next step)."""
        pub = self._cdu_pubs.get(fmc)
        if pub is None:
            return {"ok": False, "message": f"no CDU for {fmc!r} (FMCs: {', '.join(self._cdu_pubs)})"}
        if not key or len(key) > 12:
            return {"ok": False, "message": f"bad CDU key {key!r}"}
        pub.publish(self._String(data=key))
        return {"ok": True, "fmc": fmc, "key": key}

    def close(self) -> None:
        import rclpy

        self._running = False
        self._thread.join(timeout=2)
        self._executor.shutdown(timeout_sec=1)
        self.node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()


def run_live(wiring, checker=None, domain: int | None = None, port: int = 0, on_url=print, stop=None) -> int:
    from .layout import layout, svg

    lay = layout(wiring)
    source = LiveSource(wiring, checker, domain)
    try:
        from .server import serve

        serve(source, svg(lay), lay.as_dict(), port=port, on_url=on_url,
              stop=lambda: source.stopped() or (stop is not None and stop()))
    finally:
        source.close()
    return 0


def main() -> int:
    """The console script: the view of the flight on this ROS domain (faults need
    ``./avionics view``, which brings the command line's fault checks)."""
    from avionics_bus.config import load_wiring

    return run_live(load_wiring(), on_url=lambda url: print(f"view: {url}", flush=True))
