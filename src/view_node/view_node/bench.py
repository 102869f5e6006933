"""Benchmark of the view's bridge (``./avionics bench``): its CPU cost and its display lag.

The frames of the sample recording (every bus of the graph) go into the bridge's
monitor; the figures are the CPU per frame taken in (CDR parse and
monitor; rclpy's own per-message cost is not in it), per 10 Hz update built (health,
cockpit, one unit, as JSON), the CPU share of one core that holds the whole graph at
1x and at 10x real time, and the lag of a websocket client (this process, not a
browser: the page's own drawing is not in it) between a frame reaching the bridge and
the update that carries it arriving, with the frames fed at the graph's pace at 10x.
"""
from __future__ import annotations

import asyncio
import json
import threading
import time
from pathlib import Path

SAMPLE = Path(__file__).resolve().parents[3] / "bag_recordings" / "sample_takeoff_60s.mcap"


def _frames(path, limit: int | None):
    from avionics_ros.messages import from_cdr
    from flight_recordings.mcapfile import RecordingFile

    out, raw = [], []
    with RecordingFile(path) as rec:
        ids = [cid for cid in rec.channel_ids() if rec.topic_of(cid).startswith("/a429/")]
        for _, _, data in rec.iter_messages(ids):
            out.append(from_cdr(data, False))
            raw.append(bytes(data))
            if limit and len(out) >= limit:
                break
    return out, raw


class _Fed:
    def __init__(self, monitor):
        self.monitor, self.lock, self.newest_frame_wall = monitor, threading.Lock(), None

    def info(self):
        return {"mode": "bench"}

    def tick(self):
        pass

    def inject(self, text):
        return {"ok": False, "message": "error: bench"}


def bench_bridge(quick: bool = False, path=SAMPLE) -> list[dict]:
    from avionics_bus.config import load_wiring

    from .layout import layout, svg
    from .model import BusMonitor
    from .server import build_update, make_app, start

    wiring = load_wiring()
    from avionics_ros.messages import from_cdr

    frames, raw = _frames(path, 20_000 if quick else None)
    sim_s = (frames[-1].frame - frames[0].frame) * wiring.base_frame_ns / 1e9
    frames_per_sim_s = len(frames) / sim_s
    mon = BusMonitor(wiring)
    t0 = time.process_time()
    for data in raw:                      # what the bridge's callback does: parse the CDR, take it in
        mon.deliver(from_cdr(data, False))
    per_frame = (time.process_time() - t0) / len(frames)
    src = _Fed(mon)
    n = 20 if quick else 100
    t0 = time.process_time()
    for _ in range(n):
        json.dumps(build_update(src, "fcc_l"))
    per_update = (time.process_time() - t0) / n
    share = {speed: frames_per_sim_s * speed * per_frame + 10 * per_update for speed in (1, 10)}

    # the lag: frames fed at 10x real time from a thread; a websocket client measures
    lay = layout(wiring)
    live = _Fed(BusMonitor(wiring))
    lags = []
    feed_s = 3.0 if quick else 5.5        # within the recording's 60 s at 10x

    def feed(stop):
        start_wall, first = time.monotonic(), frames[0].frame
        for m in frames:
            if stop.is_set():
                return
            due = start_wall + (m.frame - first) * wiring.base_frame_ns / 1e9 / 10.0
            while time.monotonic() < due:
                time.sleep(0.001)
            with live.lock:
                live.monitor.deliver(m)
                live.newest_frame_wall = time.time()

    async def client():
        import aiohttp

        runner, url = await start(make_app(live, svg(lay), lay.as_dict()))
        stop = threading.Event()
        th = threading.Thread(target=feed, args=(stop,), daemon=True)
        th.start()
        cpu0, wall0 = time.process_time(), time.monotonic()
        try:
            async with aiohttp.ClientSession() as s, s.ws_connect(url + "ws") as ws:
                await ws.send_json({"select": "fcc_l"})
                while time.monotonic() - wall0 < feed_s:
                    msg = json.loads((await ws.receive()).data)
                    if msg.get("type") == "update" and msg.get("newest_frame_wall"):
                        lags.append(time.time() - msg["newest_frame_wall"])
        finally:
            stop.set()
            th.join(timeout=2)
            await runner.cleanup()
        return (time.process_time() - cpu0) / (time.monotonic() - wall0)

    measured_share = asyncio.run(client())
    lags.sort()
    return [
        {"name": "view_bridge_cpu_per_frame", "value": round(per_frame * 1e6, 1), "unit": "us",
         "higher_is_better": False},
        {"name": "view_bridge_cpu_per_update", "value": round(per_update * 1e3, 2), "unit": "ms",
         "higher_is_better": False},
        {"name": "view_bridge_cpu_share_1x", "value": round(100 * share[1], 1), "unit": "% of a core",
         "higher_is_better": False},
        {"name": "view_bridge_cpu_share_10x", "value": round(100 * share[10], 1), "unit": "% of a core",
         "higher_is_better": False},
        {"name": "view_bridge_cpu_share_10x_measured", "value": round(100 * measured_share, 1),
         "unit": "% of a core (bridge, feeder and client in one process)", "higher_is_better": False},
        {"name": "view_update_lag_mean", "value": round(1e3 * sum(lags) / max(1, len(lags)), 1), "unit": "ms",
         "higher_is_better": False},
        {"name": "view_update_lag_p95", "value": round(1e3 * lags[int(0.95 * (len(lags) - 1))], 1) if lags else None,
         "unit": "ms", "higher_is_better": False},
        {"name": "view_updates_per_s", "value": round(len(lags) / feed_s, 1), "unit": "1/s", "higher_is_better": True},
    ]
