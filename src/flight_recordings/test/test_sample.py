"""The repository's sample recording (bag_recordings/sample_takeoff_60s.mcap) is made by
today's graph: the same topics and types as a fast-time recording made now, and it and
that recording open with rosbags (every message deserialised, the radio frames too)."""
from __future__ import annotations

from pathlib import Path

import pytest

SAMPLE = Path(__file__).resolve().parents[3] / "bag_recordings" / "sample_takeoff_60s.mcap"


def topics_and_counts(path: Path) -> tuple[dict[str, str], dict[str, int]]:
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    counts: dict[str, int] = {}
    with AnyReader([path], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        for conn, _, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            counts[conn.topic] = counts.get(conn.topic, 0) + 1
            if conn.topic.startswith(("/a429/", "/rf/")):
                unit = conn.topic.split("/")[2]
                assert msg.layout.dim[0].label.startswith(unit + "@"), conn.topic
            if conn.topic.startswith("/rf/"):
                assert len(msg.data) in (2, 7, 14), (conn.topic, len(msg.data))
    return types, counts


@pytest.fixture(scope="module")
def sample():
    assert SAMPLE.is_file(), f"{SAMPLE} is missing"
    return topics_and_counts(SAMPLE)


def test_the_sample_opens_with_rosbags_and_holds_every_kind_of_topic(sample):
    types, counts = sample
    for topic in ("/clock", "/a429/adc_1", "/a429/eicas", "/a429/gpws", "/a429/xpdr_1", "/rf/xpdr_1",
                  "/sensors/imu_l", "/truth/navsat", "/diagnostics", "/avionics/flight_status"):
        assert counts.get(topic, 0) > 0, topic
    assert types["/rf/xpdr_1"] == "std_msgs/msg/UInt8MultiArray"
    assert counts["/clock"] == 3000   # 60 s of 20 ms frames


def test_the_sample_has_the_topics_of_a_recording_made_today(sample, flight):
    today_types, _ = topics_and_counts(flight)
    types, _ = sample
    assert types == today_types
