"""Speed-up over real time of the whole demo flight (gate to stop): fast time without and
with the recorder, the ROS graph in one process and with one process per box, each next to
its goal (issue 11); and the ROS graph in side containers and to the figure measured before the speed work (same machine class:
two cores)."""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

# the figures the speed issue measured before the work, on two cores from a fresh clone
BEFORE = {"demo_speedup_fasttime": 12.0, "demo_speedup_fasttime_record": 4.0,
          "demo_speedup_ros_one_process_per_unit": 1.6}
GOALS = {"demo_speedup_fasttime": 50.0, "demo_speedup_fasttime_record": 40.0,
         "demo_speedup_ros_one_process_per_unit": 5.0, "demo_speedup_ros_single_process": 15.0,
         "demo_speedup_ros_side_containers": 10.0}


def _root() -> Path:
    here = Path(__file__).resolve().parents[3]
    return Path(os.environ.get("AVIONICS_ROOT", here if (here / "avionics").exists() else "."))


def _fly(args: list[str]) -> dict:
    """A flight with ``./avionics fly``: its summary (speedup, simulated and wall time)."""
    with tempfile.TemporaryDirectory() as d:
        summary = Path(d) / "s.json"
        rec = ["--record", str(Path(d) / "r.mcap")] if "--record" in args else []
        argv = [str(_root() / "avionics"), "fly", "--quiet", "--summary-json", str(summary),
                *[a for a in args if a != "--record"], *rec]
        subprocess.run(argv, check=True, capture_output=True, timeout=7200)
        return json.loads(summary.read_text())


def _figure(name: str, value: float, simulated_s: float) -> dict:
    goal, before = GOALS.get(name), BEFORE.get(name)
    notes = [f"goal >= {goal:g}" if goal else "", f"before {before:g}" if before else ""]
    return {"name": name, "value": round(value, 1), "unit": "x real time (" + ", ".join(n for n in notes if n) + ")",
            "higher_is_better": True, "goal": goal, "before": before, "simulated_s": round(simulated_s, 1)}


def bench_flight_speedup(quick: bool = False) -> list[dict]:
    """The demo gate to stop in each engine (``quick``: its first 60 s)."""
    limit = ["--duration", "60s"] if quick else []
    runs = [("demo_speedup_fasttime", ["--engine", "fasttime"]),
            ("demo_speedup_fasttime_record", ["--engine", "fasttime", "--record"]),
            ("demo_speedup_ros_single_process", ["--single-process", "--speed", "max"]),
            ("demo_speedup_ros_side_containers", ["--containers", "sides", "--speed", "max"]),
            ("demo_speedup_ros_one_process_per_unit", ["--speed", "max"])]
    out = []
    for name, args in runs:
        s = _fly(args + limit)
        simulated = s.get("stopped_at_s") or s.get("total_time_s") or 0.0
        out.append(_figure(name, float(s["speedup"]), simulated))
    by = {f["name"]: f for f in out}
    no_rec, rec = by["demo_speedup_fasttime"], by["demo_speedup_fasttime_record"]
    share = 100.0 * (1.0 / rec["value"] - 1.0 / no_rec["value"]) / (1.0 / rec["value"])
    out.append({"name": "fasttime_recording_share_of_flight_cost", "value": round(share, 1),
                "unit": "% (goal < 25)", "higher_is_better": False, "goal": 25.0})
    return out


if __name__ == "__main__":
    for f in bench_flight_speedup(quick="--quick" in sys.argv):
        print(f)
