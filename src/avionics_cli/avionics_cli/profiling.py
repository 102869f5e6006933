"""``./avionics bench --profile``: where a flight's time goes, layer by layer.

Runs the demo flight under cProfile (fast time with and without the recorder, and the ROS
graph in one process, whose executor and waits then show), keeps each profile
(``profile-<run>.prof``, open it with ``python -m pstats`` or snakeviz) and prints the
time per layer: bus encode, bus receive/decode, engine scheduling and delivery, each unit
core, the plant, the recorder, the ROS executor and its waits. A library function (numpy,
geographiclib, the shared physics of avionics_common, builtins) counts for the layer that
called it, in proportion to the time each caller spent in it.
"""
from __future__ import annotations

import cProfile
import json
import os
import pstats
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

_ENCODE_FUNCS = {"encode", "_encode_labels", "_snapshot", "encode_word", "pack", "words_of", "due"}
_WAIT_FUNCS = ("acquire", "wait", "sleep", "select", "poll", "spin_once", "epoll")


def layer_of(key: tuple) -> str | None:
    """The layer a profiled function belongs to, or None for a library (attributed to its
    callers). ``key`` is pstats' (file, line, function)."""
    path, _, func = key
    p = path.replace("\\", "/")
    if "/avionics_bus/" in p:
        name = p.rsplit("/", 1)[-1]
        if name in ("testbed.py", "plant_runner.py", "failures.py"):
            return "engine scheduling and delivery"
        if name == "runner.py" and func in ("step", "scheduled", "deliver", "missing", "update", "ingest"):
            return "engine scheduling and delivery"
        if func in _ENCODE_FUNCS or "encode" in func:
            return "bus encode"
        return "bus receive/decode"
    if "/fdr_node/" in p:
        return "recorder"
    if "/flight_model/" in p:
        return "plant"
    if p.endswith("/avionics_ros/messages.py"):
        return "CDR messages"
    if "/avionics_ros/" in p or "/rclpy/" in p:
        return "ROS executor"
    if "/avionics_cli/" in p:
        return "engine scheduling and delivery"
    for part in p.split("/"):
        if part.endswith("_node") and part not in ("fdr_node",):
            return f"core {part[:-5]}"
        if part in ("ssr_ground_station",):
            return f"core {part}"
    if path == "~" and any(w in func for w in _WAIT_FUNCS):
        return "ROS waits"
    return None


def layer_breakdown(stats: pstats.Stats) -> dict[str, float]:
    """Seconds of own time per layer; library time goes to its callers' layers."""
    raw = stats.stats  # key -> (cc, nc, tt, ct, callers{caller: (cc, nc, tt, ct)})
    memo: dict[tuple, dict[str, float]] = {}

    def share(key: tuple, depth: int = 0) -> dict[str, float]:
        """How a function's time divides among layers (fractions summing to 1)."""
        own = layer_of(key)
        if own is not None:
            return {own: 1.0}
        if key in memo:
            return memo[key]
        memo[key] = {"other": 1.0}     # a recursion guard while this one is being worked out
        callers = raw.get(key, (0, 0, 0.0, 0.0, {}))[4]
        total = sum(edge[3] for edge in callers.values())
        if depth > 30 or not callers or total <= 0.0:
            memo[key] = {"other": 1.0}
            return memo[key]
        out: dict[str, float] = defaultdict(float)
        for caller, edge in callers.items():
            for layer, f in share(caller, depth + 1).items():
                out[layer] += f * edge[3] / total
        memo[key] = dict(out)
        return memo[key]

    seconds: dict[str, float] = defaultdict(float)
    for key, (_, _, tt, _, _) in raw.items():
        for layer, f in share(key).items():
            seconds[layer] += tt * f
    return dict(sorted(seconds.items(), key=lambda kv: -kv[1]))


def format_breakdown(title: str, seconds_simulated: float, wall_s: float, layers: dict[str, float]) -> str:
    total = sum(layers.values()) or 1.0
    lines = [f"{title}: {seconds_simulated:g} s simulated in {wall_s:.1f} s under the profiler",
             f"  {'layer':<34}{'seconds':>9}{'share':>8}{'us per sim. s':>15}"]
    for layer, s in layers.items():
        lines.append(f"  {layer:<34}{s:>9.2f}{100 * s / total:>7.1f}%{1e6 * s / seconds_simulated:>15,.0f}")
    return "\n".join(lines)


def _profile_fasttime(seconds: float, record: bool, prof_path: Path) -> tuple[float, pstats.Stats]:
    from avionics_bus.config import load_wiring

    from .fasttime import run_fasttime
    from .flight import FlyOptions, StatusLine, plan

    opts = FlyOptions(duration_s=seconds)
    plan(opts)
    with tempfile.TemporaryDirectory() as d:
        record_path = str(Path(d) / "profile.mcap") if record else ""
        opts.overwrite = True
        profiler = cProfile.Profile()
        t0 = time.perf_counter()
        profiler.enable()
        run_fasttime(opts, load_wiring(), [], record_path, StatusLine(quiet=True))
        profiler.disable()
        wall = time.perf_counter() - t0
    profiler.dump_stats(str(prof_path))
    return wall, pstats.Stats(str(prof_path))


def _profile_single_process(seconds: float, prof_path: Path) -> tuple[float, pstats.Stats]:
    """The ROS graph in one process, profiled from inside (``AVIONICS_PROFILE``)."""
    root = Path(os.environ.get("AVIONICS_ROOT", Path(__file__).resolve().parents[3]))
    env = dict(os.environ, AVIONICS_PROFILE=str(prof_path))
    t0 = time.perf_counter()
    subprocess.run([str(root / "avionics"), "fly", "--quiet", "--single-process", "--speed", "max",
                    "--duration", f"{seconds:g}s"], check=True, capture_output=True, env=env, timeout=3600)
    return time.perf_counter() - t0, pstats.Stats(str(prof_path))


def run_profile(out_dir: str, seconds: float = 300.0, runs=("fasttime", "fasttime-record", "ros-single-process"),
                out=sys.stdout) -> int:
    """Profile each run; write ``profile-<run>.prof`` / ``.txt`` and ``profile.json``."""
    d = Path(out_dir)
    d.mkdir(parents=True, exist_ok=True)
    report = {}
    for run in runs:
        prof = d / f"profile-{run}.prof"
        if run == "ros-single-process":
            wall, stats = _profile_single_process(seconds, prof)
        else:
            wall, stats = _profile_fasttime(seconds, run.endswith("record"), prof)
        layers = layer_breakdown(stats)
        text = format_breakdown(run, seconds, wall, layers)
        (d / f"profile-{run}.txt").write_text(f"{text}\n\ntop 25 functions by own time:\n{_top(prof, 25)}")
        print(text, file=out, flush=True)
        report[run] = {"simulated_s": seconds, "wall_s": round(wall, 2),
                       "layers_s": {k: round(v, 3) for k, v in layers.items()}}
    (d / "profile.json").write_text(json.dumps(report, indent=2) + "\n")
    print(f"wrote {d}/profile-*.prof, profile-*.txt and profile.json", file=out)
    return 0


def _top(prof: Path, n: int) -> str:
    import io

    s = io.StringIO()
    pstats.Stats(str(prof), stream=s).sort_stats("tottime").print_stats(n)
    return s.getvalue()


def profiled(fn):
    """Run ``fn()`` under cProfile when ``AVIONICS_PROFILE`` names a file (the ROS graph in
    one process uses it); otherwise just run it."""
    path = os.environ.get("AVIONICS_PROFILE")
    if not path:
        return fn()
    profiler = cProfile.Profile()
    profiler.enable()
    try:
        return fn()
    finally:
        profiler.disable()
        profiler.dump_stats(path)
