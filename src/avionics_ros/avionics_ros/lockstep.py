"""Thin ROS nodes around the lock-step runners of avionics_bus.

:class:`UnitNode` carries one LRU: it subscribes to its input buses and to ``/clock``,
delivers every frame to its :class:`~avionics_bus.runner.UnitRunner`, and steps when the
frame has begun and every input it must see has arrived. :class:`PlantNode` carries the
plant: it publishes the sensor boxes, the channels and ``/clock`` for a frame, waits for
every running unit's output of that frame, integrates, and paces the next frame to the
speed-up factor. No rclpy timer drives frame work (they drop ticks at high speed-up);
timers only watch for silent units and pace wall time.

A unit that stays silent longer than ``absence_timeout_s`` (wall time) is treated as
absent until it speaks again: killed or frozen units do not stop the flight, and their
receivers see the bus go stale in simulated time.
"""
from __future__ import annotations

import json
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock as ClockMsg
from std_msgs.msg import Float64MultiArray, String, UInt8MultiArray, UInt32MultiArray, UInt64

from avionics_bus.config import load_wiring
from avionics_bus.failures import parse_fault
from avionics_bus.runner import Message, UnitRunner, check_core, unit_health
from avionics_bus.wiring import a429_topic, rf_topic, sensor_topic

from . import params as params_mod
from .messages import (
    BUS_QOS,
    CLOCK_QOS,
    CLOCK_TOPIC,
    DIAGNOSTICS_TOPIC,
    FAULT_REQUEST_TOPIC,
    FAULT_TOPIC,
    LATCHED_QOS,
    LATCHED_READER_QOS,
    READY_TOPIC,
    RECORDER_ACK_TOPIC,
    from_cdr,
    rf_cdr,
    to_cdr,
)

STEADY = ClockType.STEADY_TIME
CATCH_UP_LIMIT_FRAMES = 50  # further behind than this (1 s), a unit skips instead of catching up
DIAGNOSTICS_EVERY_S = 1.0


class _LockstepBase(Node):
    def __init__(self, node_name: str, unit_name: str | None = None, params: params_mod.FlightParams | None = None):
        super().__init__(node_name, parameter_overrides=[Parameter("use_sim_time", value=True)])
        self.params = params or params_mod.declare(self)
        if unit_name:
            self.params.unit = unit_name
        self.wiring = load_wiring()
        if self.params.unit not in self.wiring.units:
            raise ValueError(f"unit {self.params.unit!r} is not in the wiring table")
        self.unit = self.wiring.units[self.params.unit]
        self.frame_ns = self.wiring.base_frame_ns
        running = self.params.running()
        self.running = set(running) if running else {u.name for u in self.wiring.processes()}
        self.faults = [parse_fault(f) for f in self.params.fault_list()]
        self._steady = Clock(clock_type=STEADY)
        self._ready_pub = self.create_publisher(String, READY_TOPIC, LATCHED_QOS)
        self._diag_pub = self.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC, 10)
        self._fault_pub = self.create_publisher(String, FAULT_TOPIC, 100)
        self._fault_req_sub = self.create_subscription(String, FAULT_REQUEST_TOPIC, self._on_fault_request, 10)
        self._ready_sent = False
        self._absent: set[str] = set()
        self._waiting_since: float | None = None
        self._last_diag_frame = -10**9

    # -------------------------------------------------------- helpers
    def _wall(self) -> float:
        return time.monotonic()

    def _live_sources(self, sources: list[str]) -> list[str]:
        """Sources that are expected to speak: running and not declared absent."""
        out = []
        for s in sources:
            host = self.wiring.host_of(s) if s in self.wiring.units else self.wiring.plant.name
            if host in self.running and s not in self._absent and host not in self._absent:
                out.append(s)
        return out

    def _note_heard(self, source: str) -> None:
        host = self.wiring.host_of(source) if source in self.wiring.units else self.wiring.plant.name
        if host in self._absent:
            self._absent.discard(host)
            self.get_logger().info(f"{host} is transmitting again")

    def _declare_absent(self, sources: list[str]) -> None:
        for s in sources:
            host = self.wiring.host_of(s) if s in self.wiring.units else self.wiring.plant.name
            if host not in self._absent:
                self._absent.add(host)
                self.get_logger().warning(f"no frame from {host} for {self.params.absence_timeout_s:g} s "
                                          f"(wall): going on without it")

    def _publish_ready(self, detail: str = "") -> None:
        self._ready_pub.publish(String(data=json.dumps({"node": self.get_name(), "unit": self.unit.name,
                                                        "detail": detail})))
        self._ready_sent = True

    def _publish_fault_event(self, event) -> None:
        """A failure that began or ended (``/avionics/fault``, JSON): in the log and the recording."""
        self.get_logger().warning(f"fault {event.event}: {event.failure.spec()} at {event.time_s:.1f} s")
        self._fault_pub.publish(String(data=json.dumps(event.as_dict())))

    def _on_fault_request(self, msg: String) -> None:
        """A fault injected during the flight (checked by its sender, ``./avionics view``):
        the unit it names takes it, as if it had been given at the start."""
        try:
            failure = parse_fault(msg.data)
        except ValueError as exc:
            self.get_logger().warning(f"fault request {msg.data!r} refused: {exc}")
            return
        if failure.level != "process":
            self._inject(failure)

    def _inject(self, failure) -> None:
        """Overridden: deliver ``failure`` if it is this node's."""

    def _publish_diagnostics(self, frame: int, level: int, message: str, values: dict) -> None:
        if (frame - self._last_diag_frame) * self.frame_ns < DIAGNOSTICS_EVERY_S * 1e9:
            return
        self._last_diag_frame = frame
        status = DiagnosticStatus(level=bytes([level]), name=self.unit.name, message=message,
                                  hardware_id=f"{self.unit.equipment.name}/sdi{self.unit.sdi}",
                                  values=[KeyValue(key=k, value=str(v)) for k, v in values.items()])
        msg = DiagnosticArray(status=[status])
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(frame * self.frame_ns, 1_000_000_000)
        self._diag_pub.publish(msg)


class UnitNode(_LockstepBase):
    """One lock-step LRU on the ROS graph."""

    def __init__(self, core_factory, unit_name: str | None = None, params=None):
        # started alone (`irs_node --ros-args -r __node:=irs_l -p unit:=irs_l`) the remap
        # names the node; in one process the launcher passes unit_name
        super().__init__(unit_name or "lru", unit_name, params)
        core = check_core(core_factory(self.unit.name, self.params), self.unit.name)
        self.runner = UnitRunner(self.unit, self.wiring, core, self.faults, seed=self.params.seed)
        self._pub = self.create_publisher(UInt32MultiArray, a429_topic(self.unit.name), BUS_QOS)
        # a radio transmitter's frames (the transponder's replies and squitters)
        self._rf_pub = (self.create_publisher(UInt8MultiArray, rf_topic(self.unit.name), BUS_QOS)
                        if self.unit.equipment.radio else None)
        self._subs = []
        for source, is_channel in self.runner.inputs.sources:
            if is_channel:
                self._subs.append(self.create_subscription(
                    Float64MultiArray, sensor_topic(source), self._on_channel, BUS_QOS, raw=True))
            else:
                self._subs.append(self.create_subscription(
                    UInt32MultiArray, a429_topic(source), self._on_bus, BUS_QOS, raw=True))
        self._clock_sub = self.create_subscription(ClockMsg, CLOCK_TOPIC, self._on_clock, CLOCK_QOS)
        self._tick = -1
        self._next = 0
        self._timer = self.create_timer(0.05, self._watch, clock=self._steady)
        self._inputs_by_topic = {s.topic_name: s for s in self._subs}

    def _inject(self, failure) -> None:
        if failure.unit == self.unit.name:
            self.runner.inject(failure)

    # -------------------------------------------------------- callbacks
    def _on_clock(self, msg: ClockMsg) -> None:
        frame = (msg.clock.sec * 1_000_000_000 + msg.clock.nanosec) // self.frame_ns
        if frame <= self._tick:
            return
        if self._tick < 0 and frame > 0:
            self._next = frame  # started (or restarted) in mid-flight: begin now
        elif frame - self._next > CATCH_UP_LIMIT_FRAMES:
            # resumed after a freeze: a real box does not replay the time it missed
            self.get_logger().warning(f"{frame - self._next} frames behind (frozen?): skipping to frame {frame}")
            self._next = frame
        self._tick = frame
        self._try_step()

    def _on_bus(self, raw: bytes) -> None:
        m = from_cdr(raw, False)
        self._note_heard(m.source)
        self.runner.deliver(m)
        self._try_step()

    def _on_channel(self, raw: bytes) -> None:
        m = from_cdr(raw, True)
        self._note_heard(self.wiring.plant.name)
        self.runner.deliver(m)
        self._try_step()

    def _watch(self) -> None:
        if not self._ready_sent:
            self._check_ready()
        if self._waiting_since is not None and self._wall() - self._waiting_since > self.params.absence_timeout_s:
            self._declare_absent(self._live_sources(self.runner.missing(self._next)))
            self._try_step()

    def _check_ready(self) -> None:
        """Ready when our subscriptions matched every running producer and our bus
        publisher matched every running reader (both sides: DDS matches each alone)."""
        for sub in self._subs:
            if self._producer_of(sub.topic_name) in self.running and sub.get_publisher_count() < 1:
                return
        if self._clock_sub.get_publisher_count() < 1:
            return
        if self._pub.get_subscription_count() < expected_subscriptions(self.wiring, self.unit.name, self.running):
            return
        self._publish_ready()

    def _producer_of(self, topic: str) -> str:
        name = topic.rsplit("/", 1)[-1]
        if topic.startswith("/sensors/"):
            return self.wiring.plant.name
        return self.wiring.host_of(name)

    # -------------------------------------------------------- stepping
    def _try_step(self) -> None:
        while self._next <= self._tick:
            k = self._next
            if not self.runner.scheduled(k):
                self._next += 1
                continue
            waiting = self._live_sources(self.runner.missing(k))
            if waiting:
                if self._waiting_since is None:
                    self._waiting_since = self._wall()
                return
            self._waiting_since = None
            words = self.runner.step(k)
            self._next += 1
            self._pub.publish(to_cdr(Message(self.unit.name, k, tuple(words))))
            if self._rf_pub is not None:   # each radio frame stamped with the frame it went out in
                for t_s, data in self.runner.core.radio_frames():
                    self._rf_pub.publish(rf_cdr(self.unit.name, round(t_s * 1e9 / self.frame_ns), data))
            self._diagnose(k)

    def _diagnose(self, frame: int) -> None:
        for event in self.runner.failures.drain_events():
            self._publish_fault_event(event)
        level, message, values = unit_health(self.runner, self._absent)
        self._publish_diagnostics(frame, level, message, {"frame": frame, **values})


def expected_subscriptions(wiring, source: str, running: set[str]) -> int:
    """How many subscriptions the bus or channel ``source`` has when ``running`` is up:
    one per running reader process, plus the plant's barrier and the recorder."""
    readers = set()
    for u in wiring.units.values():
        host = wiring.host_of(u.name)
        if host not in running:
            continue
        for c in u.connections.values():
            if source in c.sources and (c.port.channel == (source in wiring.channels)):
                readers.add(host)
    plant = wiring.plant.name
    if source in wiring.units and wiring.units[source].role == "unit" and not wiring.units[source].equipment.hosted_by:
        readers.add(plant)  # the frame barrier listens to every unit
    readers.discard(wiring.host_of(source) if source in wiring.units else plant)
    recorder = wiring.recorder
    return len(readers) + (1 if recorder is not None and recorder.name in running else 0)


class PlantNode(_LockstepBase):
    """The plant on the ROS graph: owns simulated time and the frame barrier.

    ``plant`` is an :class:`~avionics_bus.plant_runner.PlantRunner`, or a function
    ``params -> PlantRunner`` called once the parameters are declared. Subclasses may
    override :meth:`on_frame_done` (truth topics), :meth:`on_finish` and :meth:`finished`.
    """

    def __init__(self, plant, params=None):
        plant_name = load_wiring().plant.name
        super().__init__(plant_name, plant_name, params)
        self.plant = plant(self.params) if callable(plant) else plant
        self._clock_pub = self.create_publisher(ClockMsg, CLOCK_TOPIC, CLOCK_QOS)
        self._bus_pubs = {name: self.create_publisher(UInt32MultiArray, a429_topic(name), BUS_QOS)
                          for name in self.plant.hosted}
        self._chan_pubs = {name: self.create_publisher(Float64MultiArray, sensor_topic(name), BUS_QOS)
                           for name in self.wiring.channels}
        self.lockstep = [u for u in self.wiring.lockstep_units() if u.name in self.running]
        self._heard: dict[str, int] = {u.name: -1 for u in self.lockstep}
        self._plant_sources = {src for src, is_channel in self.plant.inputs.sources if not is_channel}
        self._subs = [self.create_subscription(UInt32MultiArray, a429_topic(u.name), self._on_bus, BUS_QOS,
                                               raw=True) for u in self.lockstep]
        self._ready_nodes: set[str] = set()
        self._ready_sub = self.create_subscription(String, READY_TOPIC, self._on_ready, LATCHED_READER_QOS)
        recorder = self.wiring.recorder
        self._recorder = recorder.name if recorder and recorder.name in self.running else None
        self._recorder_frames = -1
        self._ack_sub = self.create_subscription(UInt64, RECORDER_ACK_TOPIC, self._on_ack, 10)
        self.frame = 0
        self.started = False
        self.done = False
        self._published = -1
        self._wall_start = 0.0
        self._ready_deadline = self._wall() + self.params.ready_timeout_s
        self.wall_per_frame = (self.frame_ns / 1e9 / self.params.speed) if self.params.speed > 0 else 0.0
        self._pace = self.create_timer(min(max(self.wall_per_frame, 0.002), 0.02) if self.wall_per_frame
                                       else 0.002, self._on_pace, clock=self._steady)
        self.failed_to_start = False
        self.end_frame = (round(self.params.max_sim_time_s * 1e9 / self.frame_ns)
                          if self.params.max_sim_time_s > 0 else None)
        self.stats = {"frames": 0, "absent_events": 0}

    def _inject(self, failure) -> None:
        if failure.unit == self.unit.name or failure.unit in self.plant.hosted:
            self.plant.failures.add(failure)

    # -------------------------------------------------------- start-up
    def expected_ready(self) -> set[str]:
        names = {u.name for u in self.lockstep}
        if self._recorder:
            names.add(self._recorder)
        return names

    def _on_ready(self, msg: String) -> None:
        try:
            self._ready_nodes.add(json.loads(msg.data)["unit"])
        except (ValueError, KeyError):
            self.get_logger().warning(f"unreadable ready message {msg.data!r}")

    def graph_complete(self) -> bool:
        if not self.expected_ready() <= self._ready_nodes:
            return False
        if any(sub.get_publisher_count() < 1 for sub in self._subs):
            return False
        for name, pub in {**self._bus_pubs, **self._chan_pubs}.items():
            if pub.get_subscription_count() < expected_subscriptions(self.wiring, name, self.running):
                return False
        return self._clock_pub.get_subscription_count() >= len(self.lockstep) + (1 if self._recorder else 0)

    def _on_ack(self, msg: UInt64) -> None:
        self._recorder_frames = int(msg.data)
        self._pump()

    # -------------------------------------------------------- frames
    def _on_pace(self) -> None:
        if self.done:
            return
        if not self.started:
            if self.graph_complete():
                self.started = True
                self.get_logger().info(f"graph complete ({len(self.lockstep)} units): flight starts")
                self._wall_start = self._wall()
            elif self._wall() > self._ready_deadline:
                missing = sorted(self.expected_ready() - self._ready_nodes)
                self.get_logger().error(f"graph not complete after {self.params.ready_timeout_s:g} s; "
                                        f"not ready: {', '.join(missing) or 'subscriptions unmatched'}")
                self.failed_to_start = True
                self.done = True
                return
            else:
                return
        waiting = self._waiting() if self._published == self.frame else []
        if waiting and self._waiting_since is not None and \
                self._wall() - self._waiting_since > self.params.absence_timeout_s:
            self.stats["absent_events"] += 1
            self._declare_absent(waiting)
        self._pump()

    def _due(self) -> bool:
        return self.wall_per_frame == 0 or self._wall() >= self._wall_start + self.frame * self.wall_per_frame

    def _publish_frame(self) -> None:
        k = self.frame
        for msg in self.plant.sense(k):
            pub = self._chan_pubs.get(msg.source) if msg.is_channel else self._bus_pubs.get(msg.source)
            pub.publish(to_cdr(msg))
        clock = ClockMsg()
        clock.clock.sec, clock.clock.nanosec = divmod(k * self.frame_ns, 1_000_000_000)
        self._clock_pub.publish(clock)
        self._published = k

    def _waiting(self) -> list[str]:
        """Who the plant waits for before it integrates frame ``k``: the units it reads
        (the FCCs' commands) with their frame ``k``, and every other unit with a frame no
        older than the lag window, so that units pipeline but queues stay bounded. What
        each step sees is fixed by the frame numbers, so this changes only the pacing."""
        k = self.frame
        out = [s for s in self.plant.missing(k) if s not in self._absent and s in self.running]
        horizon = k - self.params.lag_window_frames
        if horizon >= 0:
            for u in self.lockstep:
                if u.name in self._absent or u.name in self._plant_sources:
                    continue
                need = horizon - horizon % u.period_frames
                if self._heard[u.name] < need:
                    out.append(u.name)
        window = self.params.recorder_window_frames
        if self._recorder and window > 0 and self._recorder not in self._absent \
                and self._recorder_frames < k - window:
            out.append(self._recorder)
        return out

    def _on_bus(self, raw: bytes) -> None:
        m = from_cdr(raw, False)
        self._note_heard(m.source)
        if m.frame > self._heard.get(m.source, -1):
            self._heard[m.source] = m.frame
        self.plant.deliver(m)
        self._pump()

    def _pump(self, budget: int = 500) -> None:
        """Publishes, waits, integrates: as many frames as are ready and due."""
        while self.started and not self.done and budget > 0:
            budget -= 1
            if self._published < self.frame:
                if not self._due():
                    return  # the pacing timer comes back
                self._publish_frame()
            if self._waiting():
                if self._waiting_since is None:
                    self._waiting_since = self._wall()
                return
            self._waiting_since = None
            k = self.frame
            self.plant.advance(k)
            for event in self.plant.failures.drain_events():
                self._publish_fault_event(event)
            self.stats["frames"] += 1
            self.on_frame_done(k)
            self.frame = k + 1
            if self.finished() or (self.end_frame is not None and self.frame >= self.end_frame):
                self.done = True
                self.on_finish()

    def on_frame_done(self, frame: int) -> None:
        """Hook after each frame (truth topics, status)."""

    def on_finish(self) -> None:
        """Hook once the flight is over (summary)."""

    def finished(self) -> bool:
        """True when the flight is over (the plant core decides)."""
        return bool(getattr(self.plant.core, "finished", False))


def unit_entry_points(make_core):
    """``make_node, main`` for an LRU package's node.py::

        from avionics_ros.lockstep import unit_entry_points
        from .core import make_core
        make_node, main = unit_entry_points(make_core)
    """
    from .spin import main_for

    def make_node(unit_name: str | None = None):
        return UnitNode(make_core, unit_name)

    def main() -> int:
        return main_for(lambda: UnitNode(make_core))

    return make_node, main
