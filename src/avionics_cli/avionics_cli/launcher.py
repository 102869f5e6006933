"""The process launcher of ``./avionics fly`` (there is no ros2 launch on PyPI).

Starts every built LRU as its own OS process (or all in this process with
``--single-process``, or grouped into component containers with ``--containers sides``:
see :mod:`avionics_ros.container`), in a ROS domain of its own, and waits for the plant to end the
flight. It watches the processes, stops them all cleanly on Ctrl-C / SIGTERM (SIGINT
first so the recorder finalises its file, then SIGTERM, then SIGKILL), and carries out
process-level faults (kill, freeze, restart) at their simulated time.
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

from avionics_bus.failures import Failure
from avionics_bus.wiring import UnitSpec, Wiring

from . import registry

STOP_GRACE_S = 10.0
SIDES = {1: "left", 2: "right", 3: "centre"}
CONTAINER_CHOICES = ("sides",)


def side_containers(wiring: Wiring, units: list[UnitSpec]) -> dict[str, list[str]]:
    """``--containers sides``: the plant alone; the left, centre and right units by their SDI
    (1, 3, 2: irs_l, adc_1, fmc_l, fcc_l on the left); the recorder and the units of no side
    in the centre."""
    groups: dict[str, list[str]] = {"plant": [], "left": [], "centre": [], "right": []}
    for u in units:
        if u.role == "plant":
            groups["plant"].append(u.name)
        elif u.role == "recorder":
            groups["centre"].append(u.name)
        else:
            groups[SIDES.get(u.sdi, "centre")].append(u.name)
    return {name: members for name, members in groups.items() if members}


@dataclass
class Child:
    unit: UnitSpec
    argv: list[str]
    log_path: Path
    proc: subprocess.Popen | None = None
    frozen: bool = False
    expected_exit: bool = False
    restarts: int = 0
    container: "Container | None" = None   # the process hosting the unit, if shared
    removed: bool = False                   # killed inside its container

    @property
    def pid(self) -> int | None:
        return self.proc.pid if self.proc else None

    def alive(self) -> bool:
        return self.proc is not None and self.proc.poll() is None and not self.removed


@dataclass
class Container:
    """A component container process (several units' nodes) and its control file."""
    name: str
    argv: list[str]
    log_path: Path
    control_path: Path
    proc: subprocess.Popen | None = None


@dataclass
class ProcessFaultSchedule:
    """Process-level failures, acted on when simulated time reaches them."""

    pending: list[Failure] = field(default_factory=list)
    resumes: list[tuple[float, Failure]] = field(default_factory=list)  # (time, fault) to SIGCONT

    def due(self, t_s: float) -> list[Failure]:
        now = [f for f in self.pending if f.start_s <= t_s]
        self.pending = [f for f in self.pending if f.start_s > t_s]
        return now


class ProcessLauncher:
    def __init__(self, wiring: Wiring, units: list[UnitSpec], params_file: str, env: dict,
                 run_dir: Path, process_faults: list[Failure], log=print, on_event=None,
                 containers: dict[str, list[str]] | None = None):
        self.wiring = wiring
        self.env = env
        self.run_dir = run_dir
        self.log = log
        self.children: dict[str, Child] = {}
        self.containers: dict[str, Container] = {}
        for name, members in (containers or {}).items():
            control = run_dir / f"{name}.control"
            argv = [sys.executable, "-m", "avionics_ros.container", "--units", ",".join(members),
                    "--control", str(control), "--ros-args", "--params-file", params_file, "--log-level", "warn"]
            self.containers[name] = Container(name, argv, run_dir / f"container-{name}.log", control)
        host = {m: self.containers[name] for name, members in (containers or {}).items() for m in members}
        for u in units:
            argv = [sys.executable, registry.executable(u), "--ros-args", "-r", f"__node:={u.name}",
                    "-p", f"unit:={u.name}", "--params-file", params_file,
                    "--log-level", "warn"]
            c = host.get(u.name)
            self.children[u.name] = Child(u, argv, c.log_path if c else run_dir / f"{u.name}.log", container=c)
        self.faults = ProcessFaultSchedule(sorted(process_faults, key=lambda f: f.start_s))
        self.events: list[dict] = []
        self.on_event = on_event  # each process fault as it acts (a fault event dict)

    # ------------------------------------------------------------ life cycle
    def start(self, name: str) -> None:
        c = self.children[name]
        if c.container is not None:
            self._start_container(c.container)
            return
        log = open(c.log_path, "ab")
        # a session of its own: the terminal's Ctrl-C reaches the launcher only, which
        # then stops the children in order
        c.proc = subprocess.Popen(c.argv, env=self.env, stdout=log, stderr=subprocess.STDOUT,
                                  start_new_session=True)
        log.close()
        c.frozen = False
        c.expected_exit = False

    def _start_container(self, k: Container) -> None:
        if k.proc is not None and k.proc.poll() is None:
            return
        log = open(k.log_path, "ab")
        k.proc = subprocess.Popen(k.argv, env=self.env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        log.close()
        for c in self.children.values():
            if c.container is k:
                c.proc, c.frozen, c.expected_exit, c.removed = k.proc, False, False, False

    def start_all(self) -> None:
        plant = self.wiring.plant.name
        order = sorted(self.children, key=lambda n: (n == plant, self.children[n].unit.role != "recorder"))
        if self.containers:   # the containers in the same order: the plant's last
            hosts = {self.children[n].container.name: None for n in order}
            order = sorted(self.children, key=lambda n: list(hosts).index(self.children[n].container.name))
        for name in order:  # recorder first, plant last
            self.start(name)

    def signal(self, name: str, sig: int) -> None:
        c = self.children[name]
        if c.container is not None:      # a unit inside a container: the container acts on its node
            action = {signal.SIGKILL: "kill", signal.SIGSTOP: "freeze", signal.SIGCONT: "resume"}.get(sig)
            if action is None:
                raise ValueError(f"{name} runs in container {c.container.name}: no per-unit {signal.Signals(sig).name}")
            if c.alive() or (action == "resume" and c.proc is not None and c.proc.poll() is None):
                self._control(c.container, name, action)
                c.removed = action == "kill"
            return
        if c.alive():
            os.kill(c.pid, sig)

    def _control(self, k: Container, unit: str, action: str) -> None:
        with open(k.control_path, "a") as fh:
            fh.write(json.dumps({"unit": unit, "action": action}) + "\n")
        os.kill(k.proc.pid, signal.SIGUSR1)

    def stop_all(self) -> None:
        """SIGINT every live child (after SIGCONT for frozen ones), wait, then escalate."""
        live = [c for c in self.children.values() if c.alive() and c.container is None]
        live += [Child(self.children[next(n for n, c in self.children.items() if c.container is k)].unit,
                       k.argv, k.log_path, proc=k.proc)
                 for k in self.containers.values() if k.proc is not None and k.proc.poll() is None]
        for c in live:
            c.expected_exit = True
            if c.frozen:
                os.kill(c.pid, signal.SIGCONT)
            os.kill(c.pid, signal.SIGINT)
        deadline = time.monotonic() + STOP_GRACE_S
        for sig in (signal.SIGTERM, signal.SIGKILL):
            while time.monotonic() < deadline and any(c.alive() for c in live):
                time.sleep(0.05)
            stubborn = [c for c in live if c.alive()]
            if not stubborn:
                break
            for c in stubborn:
                self.log(f"launcher: {c.unit.name} (pid {c.pid}) did not stop; sending {signal.Signals(sig).name}")
                os.kill(c.pid, sig)
            deadline = time.monotonic() + 3.0
        for c in live:
            if c.proc:
                c.proc.wait(timeout=5)

    # ------------------------------------------------------------ faults
    def act(self, t_s: float) -> None:
        for t, f in list(self.faults.resumes):
            if t <= t_s:
                self.faults.resumes.remove((t, f))
                self.signal(f.unit, signal.SIGCONT)
                self.children[f.unit].frozen = False
                self._event(t_s, f, "end", "resumed" + ("" if self.children[f.unit].container else " (SIGCONT)"))
        for f in self.faults.due(t_s):
            c = self.children.get(f.unit)
            if c is None:
                self.log(f"launcher: fault {f.spec()}: {f.unit} is not running")
                continue
            where = f" in container {c.container.name}" if c.container is not None else ""
            if f.kind == "kill":
                c.expected_exit = True
                self.signal(f.unit, signal.SIGKILL)
                self._event(t_s, f, "start", f"killed{where or ' (SIGKILL)'}")
            elif f.kind == "freeze":
                self.signal(f.unit, signal.SIGSTOP)
                c.frozen = True
                self._event(t_s, f, "start", f"frozen{where or ' (SIGSTOP)'}")
                if f.duration_s is not None:
                    self.faults.resumes.append((f.start_s + f.duration_s, f))
            elif f.kind == "restart" and c.container is not None:
                self._control(c.container, f.unit, "restart")
                c.restarts += 1
                c.removed = c.frozen = False
                self._event(t_s, f, "start", f"restarted in container {c.container.name}")
            elif f.kind == "restart":
                c.expected_exit = True
                self.signal(f.unit, signal.SIGKILL)
                if c.proc:
                    c.proc.wait(timeout=5)
                c.restarts += 1
                self.start(f.unit)
                self._event(t_s, f, "start", "restarted")

    def _event(self, t_s: float, f: Failure, event: str, what: str) -> None:
        e = {"time_s": round(t_s, 3), "event": event, "unit": f.unit, "kind": f.kind, "level": "process",
             "spec": f.spec(), "action": what}
        self.events.append(e)
        if self.on_event is not None:
            self.on_event(e)
        else:
            self.log(f"launcher: t={t_s:.1f} s {f.unit} {what}")

    def unexpected_exits(self) -> list[Child]:
        out = []
        for c in self.children.values():
            if c.proc is not None and c.proc.poll() is not None and not c.expected_exit:
                c.expected_exit = True  # report once
                out.append(c)
        return out

    def tail_log(self, name: str, lines: int = 15) -> str:
        try:
            text = self.children[name].log_path.read_text(errors="replace").splitlines()
        except OSError:
            return ""
        return "\n".join(text[-lines:])


def child_env(domain_id: int) -> dict:
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(domain_id)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env.setdefault("RCUTILS_COLORIZED_OUTPUT", "0")
    return env


def make_run_dir() -> Path:
    return Path(tempfile.mkdtemp(prefix="avionics-run-"))


def read_summary(path: str) -> dict | None:
    try:
        with open(path) as fh:
            return json.load(fh)
    except (OSError, ValueError):
        return None
