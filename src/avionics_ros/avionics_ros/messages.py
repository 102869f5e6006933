"""Bus frames as ROS messages, QoS profiles, and the topic names that are not buses.

A bus frame (one transmitter's words for one frame) is a ``std_msgs/UInt32MultiArray``
on ``/a429/<unit>``; an analog channel sample is a ``std_msgs/Float64MultiArray`` on
``/sensors/<channel>``. In both, ``layout.dim[0]`` is ``label: "<source>@<frame>"``,
``size`` = ``stride`` = the number of elements: the frame number is what lock-step
needs, and the label keeps ``ros2 topic echo`` readable.
"""
from __future__ import annotations

import struct

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Float64MultiArray, MultiArrayDimension, UInt32MultiArray

from avionics_bus.runner import Message

CLOCK_TOPIC = "/clock"
READY_TOPIC = "/avionics/ready"          # std_msgs/String, one per node, latched
DIAGNOSTICS_TOPIC = "/diagnostics"       # diagnostic_msgs/DiagnosticArray
STATUS_TOPIC = "/avionics/flight_status"  # std_msgs/String (JSON), from the plant
RECORDER_ACK_TOPIC = "/avionics/recorder_ack"  # std_msgs/UInt64: frames recorded
FAULT_TOPIC = "/avionics/fault"          # std_msgs/String: a fault spec, live
FAULT_REQUEST_TOPIC = "/avionics/fault_request"  # std_msgs/String: a fault spec to inject now (./avionics view)

# Flight-test instrumentation: the plant's true state, for analysis only (no unit reads it).
TRUTH_TOPICS = {
    "/truth/navsat": "sensor_msgs/msg/NavSatFix",      # position (WGS-84, altitude above MSL)
    "/truth/odometry": "nav_msgs/msg/Odometry",        # ENU about the departure runway; body twist
    "/truth/state": "sensor_msgs/msg/JointState",      # named values: speeds, angles, mass, fuel, config
}
# Every topic the recorder takes besides the buses and channels.
OTHER_RECORDED_TOPICS = {
    CLOCK_TOPIC: "rosgraph_msgs/msg/Clock",
    DIAGNOSTICS_TOPIC: "diagnostic_msgs/msg/DiagnosticArray",
    STATUS_TOPIC: "std_msgs/msg/String",
    FAULT_TOPIC: "std_msgs/msg/String",
    **TRUTH_TOPICS,
}
TRUTH_EVERY_FRAMES = 5  # 10 Hz

# Reliable, deep enough that a consumer a few frames behind loses nothing.
BUS_QOS = QoSProfile(depth=64, history=HistoryPolicy.KEEP_LAST,
                     reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
CLOCK_QOS = QoSProfile(depth=64, history=HistoryPolicy.KEEP_LAST,
                       reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
LATCHED_QOS = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                         reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
# A reader's KEEP_LAST depth counts samples of all writers together (unkeyed topic): the
# ready listener must hold one per node.
LATCHED_READER_QOS = QoSProfile(depth=100, history=HistoryPolicy.KEEP_LAST,
                                reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
RECORDER_QOS = QoSProfile(depth=1000, history=HistoryPolicy.KEEP_LAST,
                          reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)


_HEADER = b"\x00\x01\x00\x00"  # CDR little endian, options 0


def to_cdr(msg: Message) -> bytes:
    """The serialized (CDR) bytes of :func:`to_ros`'s message, built directly.

    Publishing bytes skips rclpy's Python-to-C conversion (about twice as fast); the
    tests check the bytes equal rclpy's own serialization.
    """
    label = f"{msg.source}@{msg.frame}".encode() + b"\0"
    n = len(msg.payload)
    head = struct.pack("<II", 1, len(label)) + label
    head += b"\0" * (-len(head) % 4) + struct.pack("<IIII", n, n, 0, n)
    if not msg.is_channel:
        return _HEADER + head + struct.pack(f"<{n}I", *msg.payload)
    return _HEADER + head + b"\0" * (-len(head) % 8) + struct.pack(f"<{n}d", *msg.payload)


def from_cdr(data: bytes, is_channel: bool) -> Message:
    """The inverse of :func:`to_cdr` for any serialized frame (raw subscriptions)."""
    try:
        n_dims, length = struct.unpack_from("<II", data, 4)
        if n_dims < 1:
            raise ValueError("bus frame without a layout dimension")
        label = data[12:12 + length - 1].decode()
        pos = 12 + length
        pos += -pos % 4
        if n_dims > 1:
            raise ValueError("bus frame with more than one layout dimension")
        pos += 12  # size and stride of the dimension, then data_offset
        (n,) = struct.unpack_from("<I", data, pos)
        pos += 4
        if is_channel:
            pos += -(pos - 4) % 8
            payload = struct.unpack_from(f"<{n}d", data, pos)
        else:
            payload = struct.unpack_from(f"<{n}I", data, pos)
    except struct.error as exc:
        raise ValueError(f"truncated bus frame ({exc})") from None
    source, at, frame = label.rpartition("@")
    if not at:
        raise ValueError("bus frame without a 'source@frame' layout label")
    return Message(source, int(frame), payload, is_channel)


def to_ros(msg: Message):
    out = Float64MultiArray() if msg.is_channel else UInt32MultiArray()
    n = len(msg.payload)
    out.layout.dim = [MultiArrayDimension(label=f"{msg.source}@{msg.frame}", size=n, stride=n)]
    out.data = list(msg.payload)
    return out


def from_ros(ros_msg, is_channel: bool) -> Message:
    """The inverse of :func:`to_ros`; raises ValueError for a frame without its label."""
    dims = ros_msg.layout.dim
    if not dims or "@" not in dims[0].label:
        raise ValueError("bus frame without a 'source@frame' layout label")
    source, _, frame = dims[0].label.rpartition("@")
    return Message(source, int(frame), tuple(ros_msg.data), is_channel)


# ---------------------------------------------------------------- built CDR for the other topics
def clock_cdr(t_ns: int) -> bytes:
    """rosgraph_msgs/Clock."""
    from .cdr import CdrWriter

    w = CdrWriter()
    sec, nsec = divmod(int(t_ns), 1_000_000_000)
    w.int32(sec)
    w.uint32(nsec)
    return w.bytes()


def string_cdr(text: str) -> bytes:
    """std_msgs/String (the flight status and the fault events, JSON)."""
    from .cdr import CdrWriter

    w = CdrWriter()
    w.string(text)
    return w.bytes()


def diagnostics_cdr(t_ns: int, unit, level: int, message: str, values: dict) -> bytes:
    """diagnostic_msgs/DiagnosticArray with one DiagnosticStatus (a unit's health)."""
    from .cdr import CdrWriter

    w = CdrWriter()
    w.header(t_ns, "")
    w.uint32(1)
    w.uint8(level)
    w.string(unit.name)
    w.string(message)
    w.string(f"{unit.equipment.name}/sdi{unit.sdi}")
    w.uint32(len(values))
    for k, v in values.items():
        w.string(str(k))
        w.string(str(v))
    return w.bytes()


def rf_cdr(unit: str, frame: int, data: bytes) -> bytes:
    """std_msgs/UInt8MultiArray: one radio frame (2, 7 or 14 bytes as transmitted);
    ``layout.dim[0].label`` is ``<unit>@<frame>`` as on the buses."""
    from .cdr import CdrWriter

    w = CdrWriter()
    n = len(data)
    w.uint32(1)
    w.string(f"{unit}@{frame}")
    w.uint32(n)
    w.uint32(n)
    w.uint32(0)   # data_offset
    w.uint32(n)
    return w.bytes() + bytes(data)


def rf_of_cdr(cdr: bytes) -> tuple[str, int, bytes]:
    """(unit, frame, frame bytes) of :func:`rf_cdr`'s message."""
    n_dims, length = struct.unpack_from("<II", cdr, 4)
    label = cdr[12:12 + length - 1].decode()
    pos = 12 + length
    pos += -(pos - 4) % 4
    pos += 12
    (n,) = struct.unpack_from("<I", cdr, pos)
    unit, _, frame = label.rpartition("@")
    return unit, int(frame), bytes(cdr[pos + 4:pos + 4 + n])
