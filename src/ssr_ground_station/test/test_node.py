"""The ground station node: what it publishes on /atc/tracks from the transponder's frames
of a recorded flight (the repository's sample take-off) matches the recorded truth.

The core test feeds the frames to the node's publisher without ROS; the system test
replays them onto a ROS domain of its own and reads the node's topic."""
from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from ssr_ground_station.node import TrackPublisher, site_for

ROOT = Path(__file__).resolve().parents[3]
SAMPLE = ROOT / "bag_recordings" / "sample_takeoff_60s.mcap"
ADDRESS = "76CAFE"      # the project's default ICAO address
FT = 0.3048


def recorded(path: Path):
    """(rf frames [(raw CDR, t_s)], truth fixes [(t_s, lat_rad, lon_rad, alt_m)], route)."""
    from rclpy.serialization import deserialize_message
    from sensor_msgs.msg import NavSatFix

    from avionics_bus.config import load_wiring
    from avionics_ros.messages import rf_of_cdr
    from fdr_node.bag import BagReader

    frame_s = load_wiring().base_frame_ns / 1e9
    frames, fixes = [], []
    reader = BagReader(str(path))
    for m in reader:
        if m.topic == "/rf/xpdr_1":
            frames.append((bytes(m.data), rf_of_cdr(m.data)[1] * frame_s))
        elif m.topic == "/truth/navsat":
            f = deserialize_message(m.data, NavSatFix)
            fixes.append((f.header.stamp.sec + f.header.stamp.nanosec * 1e-9, math.radians(f.latitude),
                          math.radians(f.longitude), f.altitude))
    return frames, fixes, reader.custom_data.get("route", "WSSS/02C WMKK/32L")


@pytest.fixture(scope="module")
def sample():
    if not SAMPLE.is_file():
        pytest.skip(f"{SAMPLE} missing")
    return recorded(SAMPLE)


def truth_at(fixes, t):
    return min(fixes, key=lambda f: abs(f[0] - t))


def check_picture(picture: dict, fixes) -> None:
    from avionics_common.geodesy import distance_m

    (track,) = [t for t in picture["tracks"] if t["address"] == ADDRESS]
    fix = truth_at(fixes, track["last_update_s"])
    assert abs(fix[0] - track["last_update_s"]) < 0.5
    d = distance_m(math.radians(track["latitude_deg"]), math.radians(track["longitude_deg"]), fix[1], fix[2])
    # the truth moves up to 80 m/s: the track is at most one position update (0.5 s) behind it
    assert d < 50.0 + 80.0 * 0.5, d
    # barometric altitude (ISA, standard QNH: the pressure altitude is the true altitude) within 25 ft of the
    # truth over the last second (the altitude comes with the position message, up to a second old)
    alts = [f[3] for f in fixes if track["last_update_s"] - 1.0 <= f[0] <= track["last_update_s"]]
    assert min(alts) - 25 * FT <= track["altitude_ft"] * FT <= max(alts) + 25 * FT, (track["altitude_ft"], alts)


def test_the_publisher_sends_a_picture_each_second_of_flight(sample):
    frames, fixes, route = sample
    from avionics_ros.messages import rf_of_cdr

    pub = TrackPublisher(site_for(route), publish_period_s=1.0)
    pictures = []
    for raw, t in frames:
        pub.receive(rf_of_cdr(raw)[2], t)
        text = pub.due()
        if text is not None:
            pictures.append(json.loads(text))
    span = frames[-1][1] - frames[0][1]
    assert span - 2 <= len(pictures) <= span + 1
    assert [p["t_s"] for p in pictures] == sorted(p["t_s"] for p in pictures)
    final = pub.picture()
    check_picture(final, fixes)
    assert final["site"] == "WSSS SSR"


def test_site_must_be_given_or_come_from_the_route():
    s = site_for(lat_deg=1.0, lon_deg=104.0)
    assert (math.degrees(s.latitude_rad), math.degrees(s.longitude_rad)) == pytest.approx((1.0, 104.0))
    with pytest.raises(ValueError, match="needs a site"):
        site_for()
    with pytest.raises(ValueError, match="positive"):
        TrackPublisher(s, publish_period_s=0.0)


@pytest.mark.system
def test_the_node_publishes_tracks_that_match_truth(sample):
    """The node on a ROS domain of its own; the sample's frames published to it as the
    transponder would; the last picture on /atc/tracks is checked against the truth."""
    import os
    import time

    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.serialization import deserialize_message
    from std_msgs.msg import String, UInt8MultiArray

    from avionics_ros.domain import allocate_domain_id
    from avionics_ros.messages import BUS_QOS
    from ssr_ground_station.node import TRACKS_TOPIC, make_node

    frames, fixes, route = sample
    os.environ["ROS_DOMAIN_ID"] = str(allocate_domain_id())
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    rclpy.init(args=[])
    try:
        station = make_node(parameters={"route": route})
        feeder = rclpy.create_node("rf_feeder")
        pub = feeder.create_publisher(UInt8MultiArray, "/rf/xpdr_1", BUS_QOS)
        pictures = []
        feeder.create_subscription(String, TRACKS_TOPIC, lambda m: pictures.append(json.loads(m.data)), 10)
        ex = SingleThreadedExecutor()
        ex.add_node(station)
        ex.add_node(feeder)
        t0 = time.monotonic()
        while (pub.get_subscription_count() == 0 or feeder.count_publishers(TRACKS_TOPIC) == 0) \
                and time.monotonic() - t0 < 30:
            ex.spin_once(timeout_sec=0.05)
        for raw, _ in frames:
            pub.publish(deserialize_message(raw, UInt8MultiArray))
            ex.spin_once(timeout_sec=0.0)
        t1 = time.monotonic()
        while time.monotonic() - t1 < 5 and (not pictures or pictures[-1]["t_s"] < frames[-1][1] - 1.0):
            ex.spin_once(timeout_sec=0.05)
        assert pictures, "nothing on /atc/tracks"
        check_picture(pictures[-1], fixes)
        station.destroy_node()
        feeder.destroy_node()
    finally:
        rclpy.shutdown()
