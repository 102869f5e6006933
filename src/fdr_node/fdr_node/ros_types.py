"""ROS 2 type metadata for the flight data recorder, without rclpy.

- ``schema_text(type_name)``: the ``ros2msg`` schema that rosbag2 (Jazzy) stores in MCAP,
  built exactly like ``rosbag2_cpp::LocalMessageDefinitionSource::get_full_text``.
- ``type_hash(type_name)``: the ``RIHS01_...`` type description hash from the installed
  ``share/<pkg>/msg/<Type>.json``.
- ``QosProfile`` / ``qos_yaml(profiles)``: a publisher's offered QoS serialised the way
  ``rosbag2_storage::serialize_rclcpp_qos_vector`` does in metadata version 9 (yaml-cpp
  block style, policy names as ``rmw_qos_*_policy_to_str`` spells them).
- ``yaml_cpp_dump(node)``: the small yaml-cpp style emitter used for both.
"""
from __future__ import annotations

import functools
import json
import os
import re
from dataclasses import dataclass

import yaml

# rmw: RMW_DURATION_INFINITE, what a publisher discovered through the graph reports for
# deadline / lifespan / liveliness_lease_duration left at their defaults (Fast DDS, Jazzy)
DURATION_INFINITE_NS = 2**63 - 1
DURATION_UNSPECIFIED_NS = 0

# policy names as rosbag2 writes them (version 9) -> rmw enum value (versions <= 8 wrote ints)
HISTORY = {"system_default": 0, "keep_last": 1, "keep_all": 2, "unknown": 3}
RELIABILITY = {"system_default": 0, "reliable": 1, "best_effort": 2, "unknown": 3,
               "best_available": 4}
DURABILITY = {"system_default": 0, "transient_local": 1, "volatile": 2, "unknown": 3,
              "best_available": 4}
LIVELINESS = {"system_default": 0, "automatic": 1, "manual_by_topic": 3, "unknown": 4,
              "best_available": 5}

DELIMITER = "=" * 80 + "\n"
_PACKAGE_TYPENAME = re.compile(r"^([a-zA-Z0-9_]+)/(?:msg/|srv/)?([a-zA-Z0-9_]+)$")
# rosbag2's MSG_FIELD_TYPE_REGEX: the first token of each field line
_FIELD_TYPE = re.compile(r"(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+", re.ASCII)
_PRIMITIVES = frozenset({"bool", "byte", "char", "float32", "float64", "int8", "uint8",
                         "int16", "uint16", "int32", "uint32", "int64", "uint64", "string"})


class TypeNotFoundError(LookupError):
    """A message type whose definition is not installed (or a malformed type name)."""


# ----------------------------------------------------------------------------- lookup
def _split_type(type_name: str) -> tuple[str, str]:
    match = _PACKAGE_TYPENAME.match(type_name)
    if not match:
        raise TypeNotFoundError(f"type name {type_name!r} is not of the form pkg/msg/Type")
    return match.group(1), match.group(2)


def _share_file(type_name: str, extension: str) -> str:
    from ament_index_python.packages import PackageNotFoundError, get_package_share_directory
    package, name = _split_type(type_name)
    try:
        share = get_package_share_directory(package)
    except (PackageNotFoundError, ValueError, LookupError) as exc:
        raise TypeNotFoundError(
            f"package {package!r} of {type_name!r} is not on the ament index "
            f"(AMENT_PREFIX_PATH={os.environ.get('AMENT_PREFIX_PATH', '')!r}): {exc}") from None
    path = os.path.join(share, "msg", name + extension)
    if not os.path.isfile(path):
        raise TypeNotFoundError(f"no definition of {type_name!r}: {path} does not exist")
    return path


@functools.lru_cache(maxsize=None)
def msg_text(type_name: str) -> str:
    """The verbatim text of the type's installed .msg file."""
    with open(_share_file(type_name, ".msg"), encoding="utf-8") as f:
        return f.read()


def _dependencies(text: str, package: str) -> list[str]:
    """Non-primitive field types, as rosbag2 finds them: a sorted set, names as written."""
    found = set()
    for match in _FIELD_TYPE.finditer(text):
        field_type = match.group(1)
        if field_type in _PRIMITIVES:
            continue
        found.add(field_type if "/" in field_type else f"{package}/{field_type}")
    return sorted(found)


@functools.lru_cache(maxsize=None)
def schema_text(type_name: str) -> str:
    """The ros2msg schema: the type's .msg text, then each nested type once, depth-first.

    Each nested type follows as ``"\\n" + "=" * 80 + "\\n" + "MSG: pkg/Type\\n" + text``,
    dependencies of a type in sorted order, exactly as rosbag2 Jazzy writes it.
    """
    seen: set[str] = set()

    def append(name: str, depth: int) -> str:
        if depth <= 0:
            raise TypeNotFoundError(f"recursion too deep resolving {type_name!r}")
        text = msg_text(name)
        result = text
        for dep in _dependencies(text, _split_type(name)[0]):
            if dep not in seen:
                seen.add(dep)
                result += "\n" + DELIMITER + "MSG: " + dep + "\n" + append(dep, depth - 1)
        return result

    return append(type_name, 50)


def nested_types(type_name: str) -> list[str]:
    """The ``MSG:`` sections of the schema, in order (``pkg/Type`` names)."""
    return re.findall(r"^MSG: (\S+)$", schema_text(type_name), flags=re.M)


@functools.lru_cache(maxsize=None)
def type_hash(type_name: str) -> str:
    """The ``RIHS01_<sha256>`` hash of the type, from its installed .json description."""
    package, name = _split_type(type_name)
    full_name = f"{package}/msg/{name}"
    path = _share_file(type_name, ".json")
    with open(path, encoding="utf-8") as f:
        description = json.load(f)
    for entry in description.get("type_hashes", []):
        if entry.get("type_name") == full_name:
            return entry["hash_string"]
    raise TypeNotFoundError(f"{path} has no type hash for {full_name}")


def full_type_name(type_name: str) -> str:
    """``pkg/Type`` or ``pkg/msg/Type`` -> ``pkg/msg/Type``."""
    package, name = _split_type(type_name)
    return f"{package}/msg/{name}"


# ----------------------------------------------------------------------------- QoS
@dataclass(frozen=True)
class QosProfile:
    """A publisher's offered QoS, as recorded in ``offered_qos_profiles``.

    Policy values are the rosbag2 v9 names (see HISTORY, RELIABILITY, DURABILITY,
    LIVELINESS); durations are nanoseconds, infinite by default as the ROS graph reports
    unset ones. ``from_rclpy`` converts an ``rclpy.qos.QoSProfile`` (e.g. the ``qos_profile``
    of ``node.get_publishers_info_by_topic()``, which is what ``ros2 bag record`` stores).
    """

    reliability: str = "reliable"
    durability: str = "volatile"
    history: str = "keep_last"
    depth: int = 10
    deadline_ns: int = DURATION_INFINITE_NS
    lifespan_ns: int = DURATION_INFINITE_NS
    liveliness: str = "automatic"
    liveliness_lease_duration_ns: int = DURATION_INFINITE_NS
    avoid_ros_namespace_conventions: bool = False

    def __post_init__(self):
        for field, allowed in (("reliability", RELIABILITY), ("durability", DURABILITY),
                               ("history", HISTORY), ("liveliness", LIVELINESS)):
            value = getattr(self, field)
            if value not in allowed:
                raise ValueError(f"QoS {field} {value!r} is not one of {sorted(allowed)}")
        for field in ("depth", "deadline_ns", "lifespan_ns", "liveliness_lease_duration_ns"):
            value = getattr(self, field)
            if not isinstance(value, int) or isinstance(value, bool) or value < 0:
                raise ValueError(f"QoS {field} must be a non-negative int, not {value!r}")

    @classmethod
    def latched(cls, depth: int = 1) -> "QosProfile":
        """Reliable, transient local (a player re-latches the last messages)."""
        return cls(reliability="reliable", durability="transient_local", depth=depth)

    @classmethod
    def sensor_data(cls, depth: int = 5) -> "QosProfile":
        """Best effort, volatile (rclpy's qos_profile_sensor_data)."""
        return cls(reliability="best_effort", durability="volatile", depth=depth)

    @classmethod
    def keep_all(cls, reliability: str = "reliable",
                 durability: str = "volatile") -> "QosProfile":
        return cls(reliability=reliability, durability=durability, history="keep_all", depth=0)

    @classmethod
    def from_rclpy(cls, qos) -> "QosProfile":
        """From an rclpy QoSProfile (duck-typed: enums with ``.value``, Durations)."""
        def name(table, policy):
            value = getattr(policy, "value", policy)
            for key, number in table.items():
                if number == value:
                    return key
            return "unknown"

        def nanoseconds(duration):
            return int(getattr(duration, "nanoseconds", duration))

        return cls(reliability=name(RELIABILITY, qos.reliability),
                   durability=name(DURABILITY, qos.durability),
                   history=name(HISTORY, qos.history),
                   depth=int(qos.depth),
                   deadline_ns=nanoseconds(qos.deadline),
                   lifespan_ns=nanoseconds(qos.lifespan),
                   liveliness=name(LIVELINESS, qos.liveliness),
                   liveliness_lease_duration_ns=nanoseconds(qos.liveliness_lease_duration),
                   avoid_ros_namespace_conventions=bool(qos.avoid_ros_namespace_conventions))

    def as_node(self) -> dict:
        """The YAML node rosbag2 writes for one profile (field order of qos.cpp)."""
        return {
            "history": self.history,
            "depth": self.depth,
            "reliability": self.reliability,
            "durability": self.durability,
            "deadline": rmw_time(self.deadline_ns),
            "lifespan": rmw_time(self.lifespan_ns),
            "liveliness": self.liveliness,
            "liveliness_lease_duration": rmw_time(self.liveliness_lease_duration_ns),
            "avoid_ros_namespace_conventions": self.avoid_ros_namespace_conventions,
        }


def rmw_time(nanoseconds: int) -> dict:
    """rmw_time_t as rosbag2 writes it: {sec, nsec}."""
    return {"sec": nanoseconds // 1_000_000_000, "nsec": nanoseconds % 1_000_000_000}


def qos_yaml(profiles) -> str:
    """The ``offered_qos_profiles`` string of a channel (YAML sequence, rosbag2 v9 style)."""
    return yaml_cpp_dump([profile.as_node() for profile in profiles])


def parse_qos_yaml(text) -> list[QosProfile]:
    """``offered_qos_profiles`` (a YAML string, or the parsed list) -> profiles.

    Reads the v9 names and the integers of versions <= 8.
    """
    items = yaml.safe_load(text) if isinstance(text, str) else text
    if not items:
        return []

    def policy(table, value):
        if isinstance(value, int):
            return next((k for k, v in table.items() if v == value), "unknown")
        return value if value in table else "unknown"

    def nanoseconds(node):
        return int(node["sec"]) * 1_000_000_000 + int(node["nsec"])

    return [QosProfile(reliability=policy(RELIABILITY, item["reliability"]),
                       durability=policy(DURABILITY, item["durability"]),
                       history=policy(HISTORY, item["history"]),
                       depth=int(item["depth"]),
                       deadline_ns=nanoseconds(item["deadline"]),
                       lifespan_ns=nanoseconds(item["lifespan"]),
                       liveliness=policy(LIVELINESS, item["liveliness"]),
                       liveliness_lease_duration_ns=nanoseconds(
                           item["liveliness_lease_duration"]),
                       avoid_ros_namespace_conventions=bool(
                           item["avoid_ros_namespace_conventions"]))
            for item in items]


# ----------------------------------------------------------------------------- YAML
_PLAIN = re.compile(r"[A-Za-z0-9_./@+-][A-Za-z0-9_./@+:=-]*( [A-Za-z0-9_./@+:=()-]+)*")


def _scalar(value) -> str:
    if value is None:
        return "~"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)
    return _string_scalar(str(value))


@functools.lru_cache(maxsize=4096)
def _string_scalar(text: str) -> str:
    """A string as a YAML scalar (cached: the bag's metadata, rewritten with every chunk,
    repeats the same topic and type names)."""
    # plain when yaml-cpp and PyYAML both read it back as this same string
    if _PLAIN.fullmatch(text) and not text.endswith(":") and ": " not in text:
        try:
            if yaml.safe_load(text) == text:
                return text
        except yaml.YAMLError:
            pass
    return _quote(text)


def _quote(text: str) -> str:
    """A double-quoted YAML scalar (escapes read by yaml-cpp and PyYAML alike)."""
    out = ['"']
    for char in text:
        code = ord(char)
        if char == '"':
            out.append('\\"')
        elif char == "\\":
            out.append("\\\\")
        elif char == "\n":
            out.append("\\n")
        elif char == "\t":
            out.append("\\t")
        elif 0x20 <= code < 0x7F:
            out.append(char)
        elif code <= 0xFF:
            out.append(f"\\x{code:02x}")
        elif code <= 0xFFFF:
            out.append(f"\\u{code:04x}")
        else:
            out.append(f"\\U{code:08x}")
    out.append('"')
    return "".join(out)


def _emit(node, indent: int, lines: list[str], prefix: str) -> None:
    """Block-style lines of ``node``; ``prefix`` begins the first line (a key or a dash)."""
    pad = " " * indent
    if isinstance(node, dict):
        if not node:
            lines.append(prefix + "{}")
            return
        first = True
        for key, value in node.items():
            head = (prefix if first else pad) + _scalar(key) + ":"
            first = False
            if isinstance(value, dict) and value:
                lines.append(head)
                _emit(value, indent + 2, lines, " " * (indent + 2))
            elif isinstance(value, list) and value:
                lines.append(head)
                _emit(value, indent + 2, lines, " " * (indent + 2))
            elif isinstance(value, (list, dict)):
                lines.append(head)
                lines.append(" " * (indent + 2) + ("[]" if isinstance(value, list) else "{}"))
            else:
                lines.append(head + " " + _scalar(value))
    elif isinstance(node, list):
        if not node:
            lines.append(prefix + "[]")
            return
        for i, item in enumerate(node):
            dash = (prefix if i == 0 else pad) + "- "
            if isinstance(item, (dict, list)) and item:
                _emit(item, indent + 2, lines, dash)
            else:
                lines.append(dash + (_scalar(item) if not isinstance(item, (dict, list))
                                     else ("[]" if isinstance(item, list) else "{}")))
    else:
        lines.append(prefix + _scalar(node))


def yaml_cpp_dump(node) -> str:
    """YAML as yaml-cpp's ``YAML::Dump`` writes it (block style, no trailing newline)."""
    lines: list[str] = []
    _emit(node, 0, lines, "")
    return "\n".join(lines)
