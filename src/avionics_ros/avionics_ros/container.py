"""A component container: several LRU nodes in one process, one executor
(``./avionics fly --containers sides``).

Every unit stays its own node with its own name, topics and parameters, exactly as when
it runs alone; only the process is shared, so a message between two units of one
container costs no context switch. The launcher still fails units one by one: it appends
a JSON line ``{"unit": ..., "action": "kill" | "freeze" | "resume" | "restart"}`` to the
container's control file and sends SIGUSR1; the container then takes the node out of its
executor for good (kill: it never runs or sends again), stops spinning it (freeze: its
timers and subscriptions wait, as a stopped process's do), spins it again (resume), or
takes it out and makes it anew (restart: a fresh core, as a restarted process). A node
taken out is destroyed when the container ends, not at once: the executor may still hold
events of its entities, and destroying them under it fails. When the plant is in the container,
the container ends with the flight (the plant's exit code is the process's).

``python -m avionics_ros.container --units irs_l,adc_1,fmc_l --control FILE --ros-args ...``
"""
from __future__ import annotations

import argparse
import importlib
import json
import signal
import sys
import time
from pathlib import Path

ACTIONS = ("kill", "freeze", "resume", "restart")


class Container:
    """The nodes of one container process and the control commands that act on them."""

    def __init__(self, units: list[str], make_node_for, executor):
        self.make_node_for = make_node_for
        self.executor = executor
        self.nodes: dict[str, object] = {}
        self.spinning: set[str] = set()
        self.retired: list = []      # nodes taken out, destroyed at close
        for u in units:
            self._start(u)

    def _start(self, unit: str) -> None:
        node = self.make_node_for(unit)
        self.nodes[unit] = node
        self.executor.add_node(node)
        self.spinning.add(unit)

    def _stop_spinning(self, unit: str) -> None:
        if unit in self.spinning:
            self.executor.remove_node(self.nodes[unit])
            self.spinning.discard(unit)

    def _retire(self, unit: str) -> None:
        self._stop_spinning(unit)
        node = self.nodes.pop(unit, None)
        if node is not None:
            self.retired.append(node)

    def apply(self, command: dict) -> str:
        """Carries out one control command; returns what it did (for the log)."""
        unit, action = command.get("unit"), command.get("action")
        if action not in ACTIONS:
            raise ValueError(f"unknown container action {action!r} (one of {', '.join(ACTIONS)})")
        if action == "restart":
            self._retire(unit)
            self._start(unit)
            return f"{unit} restarted"
        if unit not in self.nodes:
            raise ValueError(f"{unit!r} is not running in this container ({', '.join(sorted(self.nodes))})")
        if action == "kill":
            self._retire(unit)
        elif action == "freeze":
            self._stop_spinning(unit)
        elif unit not in self.spinning:
            self.executor.add_node(self.nodes[unit])
            self.spinning.add(unit)
        return f"{unit} {action}"

    def close(self) -> None:
        for unit in list(self.nodes):
            self._retire(unit)
        for node in self.retired:
            close = getattr(node, "close", None)
            if close is not None:
                close()
            node.destroy_node()
        self.retired = []


class ControlFile:
    """The launcher's commands: new JSON lines of a file, read when SIGUSR1 says so."""

    def __init__(self, path: str):
        self.path = Path(path)
        self.offset = 0
        self.pending = False

    def signalled(self, *_):
        self.pending = True

    def commands(self) -> list[dict]:
        self.pending = False
        try:
            with open(self.path, "rb") as fh:
                fh.seek(self.offset)
                data = fh.read()
        except FileNotFoundError:
            return []
        end = data.rfind(b"\n") + 1            # a line still being written waits for the next signal
        self.offset += end
        return [json.loads(line) for line in data[:end].splitlines() if line.strip()]


def main(argv: list[str] | None = None) -> int:
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.experimental import EventsExecutor

    from avionics_bus.config import load_wiring

    argv = list(sys.argv[1:] if argv is None else argv)
    ros_args = argv[argv.index("--ros-args"):] if "--ros-args" in argv else []
    parser = argparse.ArgumentParser(prog="avionics_ros.container")
    parser.add_argument("--units", required=True, help="comma-separated unit names")
    parser.add_argument("--control", required=True, help="the launcher's control file")
    args = parser.parse_args(argv[:len(argv) - len(ros_args)])
    wiring = load_wiring()
    units = [u for u in args.units.split(",") if u]
    unknown = [u for u in units if u not in wiring.units]
    if unknown:
        print(f"error: unknown units {', '.join(unknown)}", file=sys.stderr)
        return 2

    def make_node_for(unit: str):
        package = wiring.units[unit].equipment.package
        return importlib.import_module(f"{package}.node").make_node(unit)

    rclpy.init(args=["container", *ros_args])
    control = ControlFile(args.control)
    signal.signal(signal.SIGUSR1, control.signalled)
    executor = EventsExecutor()
    container = None
    plant_name = wiring.plant.name
    code = 0
    try:
        container = Container(units, make_node_for, executor)
        plant = container.nodes.get(plant_name)
        while rclpy.ok() and not (plant is not None and plant.done):
            executor.spin_once(timeout_sec=0.05)
            if control.pending:
                for command in control.commands():
                    try:
                        print(f"container: {container.apply(command)}", file=sys.stderr, flush=True)
                    except ValueError as exc:
                        print(f"container: {exc}", file=sys.stderr, flush=True)
        if plant is not None:
            deadline = time.monotonic() + 0.5     # the last frames on their way to the others
            while rclpy.ok() and time.monotonic() < deadline:
                executor.spin_once(timeout_sec=0.02)
            code = plant.exit_code_value
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except ValueError as exc:        # a bad parameter or wiring: say so, exit non-zero
        print(f"error: {exc}", file=sys.stderr)
        code = 2
    finally:
        if container is not None:
            container.close()
        executor.shutdown()
        if rclpy.ok():
            rclpy.shutdown()
    return code


if __name__ == "__main__":
    raise SystemExit(main())
