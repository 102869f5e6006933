"""The ground station as a ROS node: ``ssr_ground_station --ros-args -p route:=... ``.

It hears every transponder's 1090 MHz frames (``/rf/<unit>`` of each radio unit in the
wiring, ``std_msgs/UInt8MultiArray`` stamped ``<unit>@<frame>``), decodes them with
pyModeS (:class:`GroundStation`) and publishes what a controller sees on ``/atc/tracks``:
a ``std_msgs/String`` holding JSON ``{"t_s": simulated time, "site": name, "tracks":
[Track.display(), ...]}`` once every ``publish_period_s`` of simulated time (the frames'
own stamps: replayed or fast, the picture is the same). The station is outside the
aircraft: it is not a wiring unit, reads no A429 bus and no truth.

Parameters: ``route`` (the station stands at its departure threshold unless
``site_lat_deg``/``site_lon_deg`` are given), ``site_elevation_m``, ``antenna_height_m``
(15 m), ``publish_period_s`` (1 s), ``topic`` (``/atc/tracks``).
"""
from __future__ import annotations

import json
import math

from .propagation import Site
from .station import GroundStation

TRACKS_TOPIC = "/atc/tracks"


def site_for(route: str = "", lat_deg: float | None = None, lon_deg: float | None = None,
             elevation_m: float = 0.0, antenna_height_m: float = 15.0) -> Site:
    """The station's site: given in degrees, or at the route's departure threshold."""
    if lat_deg is not None and lon_deg is not None:
        return Site(math.radians(lat_deg), math.radians(lon_deg), elevation_m, antenna_height_m, "SSR")
    if not route:
        raise ValueError("the ground station needs a site: site_lat_deg and site_lon_deg, or a route")
    from navdata import parse_route

    rwy = parse_route(route).departure_runway
    if rwy is None:
        raise ValueError(f"route {route!r} has no departure runway to put the station at")
    return Site(math.radians(rwy.threshold_lat_deg), math.radians(rwy.threshold_lon_deg), rwy.elevation_m,
                antenna_height_m, f"{rwy.airport} SSR")


class TrackPublisher:
    """The station and its publishing schedule, without ROS: ``receive`` each frame,
    ``due`` gives the JSON picture when a period of simulated time has passed."""

    def __init__(self, site: Site, publish_period_s: float = 1.0):
        if not publish_period_s > 0:
            raise ValueError(f"publish_period_s {publish_period_s!r} must be positive")
        self.station = GroundStation(site)
        self.period = float(publish_period_s)
        self.next_s: float | None = None
        self.t_s = 0.0

    def receive(self, data: bytes, t_s: float) -> None:
        self.station.receive(bytes(data), t_s)
        self.t_s = max(self.t_s, t_s)

    def picture(self) -> dict:
        tracks = [t.display() for t in self.station.tracks().values() if t.latitude_rad is not None]
        return {"t_s": round(self.t_s, 3), "site": self.station.site.name, "tracks": tracks}

    def due(self) -> str | None:
        if self.next_s is None:
            self.next_s = self.t_s + self.period
            return None
        if self.t_s < self.next_s:
            return None
        self.next_s += self.period * max(1, math.floor((self.t_s - self.next_s) / self.period) + 1)
        return json.dumps(self.picture(), default=str)


def make_node(node_name: str = "ssr_ground_station", parameters: dict | None = None):
    """The node (after ``rclpy.init``); ``parameters`` override the declared defaults."""
    from rclpy.node import Node
    from rclpy.parameter import Parameter
    from std_msgs.msg import String, UInt8MultiArray

    from avionics_bus.config import load_wiring
    from avionics_bus.wiring import rf_topic
    from avionics_ros.messages import BUS_QOS, rf_of_cdr

    node = Node(node_name, parameter_overrides=[Parameter(k, value=v) for k, v in (parameters or {}).items()])
    route = node.declare_parameter("route", "").value
    lat = node.declare_parameter("site_lat_deg", float("nan")).value
    lon = node.declare_parameter("site_lon_deg", float("nan")).value
    elevation = node.declare_parameter("site_elevation_m", 0.0).value
    antenna = node.declare_parameter("antenna_height_m", 15.0).value
    period = node.declare_parameter("publish_period_s", 1.0).value
    topic = node.declare_parameter("topic", TRACKS_TOPIC).value
    given = math.isfinite(lat) and math.isfinite(lon)
    site = site_for(route, lat if given else None, lon if given else None, elevation, antenna)
    wiring = load_wiring()
    frame_s = wiring.base_frame_ns / 1e9
    publisher = TrackPublisher(site, period)
    pub = node.create_publisher(String, topic, 10)

    def heard(raw: bytes) -> None:
        _, frame, data = rf_of_cdr(raw)
        publisher.receive(data, frame * frame_s)
        text = publisher.due()
        if text is not None:
            pub.publish(String(data=text))

    radios = [u.name for u in wiring.units.values() if u.equipment.radio]
    for unit in radios:
        node.create_subscription(UInt8MultiArray, rf_topic(unit), heard, BUS_QOS, raw=True)
    node.publisher = publisher
    node.get_logger().info(f"{site.name}: listening to {', '.join(rf_topic(u) for u in radios)}; tracks on {topic}")
    return node


def main(args=None) -> int:
    import rclpy

    rclpy.init(args=args)
    node = make_node()
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
