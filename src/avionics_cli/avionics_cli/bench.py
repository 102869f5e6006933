"""``./avionics bench``: the benchmark figures, printed and written to bench-results.json.

Each benchmark returns [{name, value, unit, higher_is_better}]. Benchmarks of modules
that are not built yet are skipped with a note. Timing lives here only, never in tests.
"""
from __future__ import annotations

import importlib
import json
import os
import subprocess
import sys
import time

import numpy as np


def bench_a429(quick: bool = False) -> list[dict]:
    """Vectorised encode + decode of whole frames of mixed IRS labels."""
    from avionics_bus.a429_vec import FrameCodec
    from avionics_bus.config import load_wiring

    specs = [s for s in load_wiring().labels if s.equipment == "irs" and s.encoding == "bnr"]
    codec = FrameCodec(specs)
    n = 200_000 if quick else 2_000_000
    rng = np.random.default_rng(1)
    idx = rng.integers(0, len(specs), n)
    values = rng.uniform(-0.9, 0.9, n) * np.array([s.range * 0.0174533 if s.unit == "deg" else
                                                   s.range * 0.3 for s in specs])[idx]
    best_enc = best_dec = 1e9
    for _ in range(3):
        t0 = time.perf_counter()
        words = codec.encode(values, index=idx)
        t1 = time.perf_counter()
        codec.decode(words)
        t2 = time.perf_counter()
        best_enc, best_dec = min(best_enc, t1 - t0), min(best_dec, t2 - t1)
    return [
        {"name": "a429_encode_vectorised", "value": round(n / best_enc), "unit": "words/s", "higher_is_better": True},
        {"name": "a429_decode_vectorised", "value": round(n / best_dec), "unit": "words/s", "higher_is_better": True},
        {"name": "a429_encode_plus_decode_vectorised", "value": round(n / (best_enc + best_dec)),
         "unit": "words/s", "higher_is_better": True},
    ]


_LATENCY_RECEIVER = r"""
import json, sys, time, rclpy
from rclpy.experimental import EventsExecutor
from std_msgs.msg import UInt32MultiArray, Bool
from avionics_ros.messages import BUS_QOS, LATCHED_QOS
n = int(sys.argv[1]); lat = []
rclpy.init()
node = rclpy.create_node('bench_receiver')
def cb(m):
    sent = (m.data[0] << 32) | m.data[1]
    lat.append(time.monotonic_ns() - sent)
node.create_subscription(UInt32MultiArray, '/bench/bus', cb, BUS_QOS)
ready = node.create_publisher(Bool, '/bench/ready', LATCHED_QOS)
ex = EventsExecutor(); ex.add_node(node)
t0 = time.monotonic()
while len(lat) < n and time.monotonic() - t0 < 60:
    if node.count_publishers('/bench/bus'):
        ready.publish(Bool(data=True))
    ex.spin_once(timeout_sec=0.01)
print(json.dumps(lat))
"""


def bench_bus_latency(quick: bool = False) -> list[dict]:
    """One-way latency of a 32-word bus frame between two processes (CLOCK_MONOTONIC)."""
    import rclpy
    from rclpy.experimental import EventsExecutor
    from std_msgs.msg import Bool, UInt32MultiArray

    from avionics_ros.domain import allocate_domain_id
    from avionics_ros.messages import BUS_QOS, LATCHED_QOS

    n = 300 if quick else 3000
    env = dict(os.environ, ROS_DOMAIN_ID=str(allocate_domain_id()), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    os.environ["ROS_DOMAIN_ID"] = env["ROS_DOMAIN_ID"]
    child = subprocess.Popen([sys.executable, "-c", _LATENCY_RECEIVER, str(n)], env=env,
                             stdout=subprocess.PIPE, text=True)
    rclpy.init(args=[])
    try:
        node = rclpy.create_node("bench_sender")
        pub = node.create_publisher(UInt32MultiArray, "/bench/bus", BUS_QOS)
        ready = []
        node.create_subscription(Bool, "/bench/ready", lambda m: ready.append(1), LATCHED_QOS)
        ex = EventsExecutor()
        ex.add_node(node)
        t0 = time.monotonic()
        while not ready and time.monotonic() - t0 < 30:
            ex.spin_once(timeout_sec=0.01)
        msg = UInt32MultiArray()
        payload = [0] * 32
        for _ in range(n):
            now = time.monotonic_ns()
            payload[0], payload[1] = now >> 32, now & 0xFFFFFFFF
            msg.data = payload
            pub.publish(msg)
            time.sleep(0.002)  # 500 frames/s, the rate of the busiest graph
        out, _ = child.communicate(timeout=60)
        node.destroy_node()
    finally:
        if child.poll() is None:
            child.kill()
        rclpy.shutdown()
    lat_us = np.array(json.loads(out)) / 1000.0
    return [
        {"name": "bus_latency_two_processes_median", "value": round(float(np.median(lat_us)), 1),
         "unit": "us", "higher_is_better": False},
        {"name": "bus_latency_two_processes_p99", "value": round(float(np.percentile(lat_us, 99)), 1),
         "unit": "us", "higher_is_better": False},
    ]


def bench_recording_decode(quick: bool = False) -> list[dict]:
    """The recording tools' vectorised decoder against mcap_ros2's, on a fast-time
    recording of the demo's first minutes (the same messages for both)."""
    import tempfile
    from pathlib import Path

    from flight_recordings.decode import bench_decode

    root = Path(os.environ.get("AVIONICS_ROOT", "."))
    with tempfile.TemporaryDirectory() as d:
        rec = Path(d) / "decode.mcap"
        subprocess.run([str(root / "avionics"), "fly", "--quiet", "--engine", "fasttime", "--duration",
                        "60s" if quick else "300s", "--record", str(rec)], check=True, capture_output=True,
                       timeout=1800)
        r = bench_decode(rec, max_messages=20_000 if quick else 100_000)
    return [
        {"name": "recording_decode_vectorised", "value": r["flight_recordings_msgs_per_s"], "unit": "messages/s",
         "higher_is_better": True},
        {"name": "recording_decode_mcap_ros2", "value": r["mcap_ros2_msgs_per_s"], "unit": "messages/s",
         "higher_is_better": True},
        {"name": "recording_decode_speedup_over_mcap_ros2", "value": r["speedup"], "unit": "x (goal >= 10)",
         "higher_is_better": True},
    ]


def bench_replay(quick: bool = False) -> list[dict]:
    """``./avionics replay --rate max`` of the repository's sample recording onto a ROS
    domain of its own: messages published per second of wall time."""
    import io
    from pathlib import Path

    from flight_recordings.replay import replay

    root = Path(os.environ.get("AVIONICS_ROOT", "."))
    sample = root / "bag_recordings" / "sample_takeoff_60s.mcap"

    class _NoKeys:
        active = False

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            return False

        def __call__(self):
            return None

    t0 = time.perf_counter()
    r = replay(sample, rate=None, delay_s=0.0, end_s=20.0 if quick else None, out=io.StringIO(), keys=_NoKeys())
    wall = time.perf_counter() - t0
    return [{"name": "replay_max_rate_messages_per_s", "value": round(r["messages"] / wall), "unit": "messages/s",
             "higher_is_better": True},
            {"name": "replay_max_rate_speedup", "value": round((20.0 if quick else 60.0) / wall, 1),
             "unit": "x real time", "higher_is_better": True}]


# module, function: benchmarks that other packages provide
PROVIDED = [
    ("fdr_node.bench", "bench_bag_writer"),
    ("navdata.bench", "bench_navdata"),
    ("fmc_node.bench", "bench_prediction"),
    ("fmc_node.bench", "bench_fmc"),
    ("fcc_node.bench", "bench_fcc"),
    ("fdr_node.bench", "bench_recorder_live"),
    ("avionics_common.bench", "bench_atmosphere"),
    ("avionics_common.bench", "bench_performance"),
    ("flight_model.bench", "bench_flight_model"),
    ("flight_model.bench", "bench_crew"),
    ("flight_model.bench", "bench_fuel"),
    ("fcmc_node.bench", "bench_fcmc"),
    ("adc_node.bench", "bench_adc"),
    ("irs_node.bench", "bench_strapdown"),
    ("irs_node.bench", "bench_irs"),
    ("eicas_node.bench", "bench_steps"),
    ("gpws_node.bench", "bench_steps"),
    ("xpdr_node.bench", "bench_frames"),
    ("avionics_cli.fasttime_bench", "bench_flight_speedup"),
    ("avionics_cli.scenarios", "bench_scenarios"),
    ("view_node.bench", "bench_bridge"),
]


def run_bench(output: str, quick: bool = False) -> int:
    results: list[dict] = []
    notes: list[str] = []
    benches = [("avionics_bus", bench_a429), ("avionics_ros", bench_bus_latency),
               ("flight_recordings", bench_recording_decode), ("flight_recordings", bench_replay)]
    for module, fn in PROVIDED:
        try:
            benches.append((module, getattr(importlib.import_module(module), fn)))
        except (ImportError, AttributeError):
            notes.append(f"skipped {module}.{fn} (not built yet)")
    for module, fn in benches:
        t0 = time.perf_counter()
        try:
            figures = fn(quick=quick) if "quick" in fn.__code__.co_varnames else fn()
        except Exception as exc:  # a broken benchmark must not hide the others
            notes.append(f"{module}.{fn.__name__} failed: {exc!r}")
            continue
        for f in figures:
            v = f["value"]
            shown = f"{v:,.0f}" if isinstance(v, (int, float)) and abs(v) >= 1000 else f"{v:.4g}"
            print(f"{f['name']:<56} {shown:>14} {f['unit']}", flush=True)
        results.extend(figures)
        print(f"  ({module}.{fn.__name__}: {time.perf_counter() - t0:.1f} s)", flush=True)
    for n in notes:
        print(n)
    with open(output, "w") as fh:
        json.dump(results, fh, indent=2)
    print(f"wrote {output} ({len(results)} figures)")
    return 0 if results else 1


if __name__ == "__main__":
    sys.exit(run_bench("bench-results.json", quick="--quick" in sys.argv))
