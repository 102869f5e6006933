"""``./avionics view [FILE]`` and ``fly --view``: the teaching view (view_node) in a browser.

Live, it joins the running flight's ROS domain (found as ``bus echo`` finds it) and
checks a fault typed into the page with ``--fault``'s own checks; with FILE it replays a
recording with a time slider. It prints one URL, on the loopback (127.0.0.1).
"""
from __future__ import annotations

import os
import subprocess
import sys
import time

URL_WAIT_S = 30.0


def announce(url: str) -> None:
    print(f"view: {url}", flush=True)


def run(args) -> int:
    from avionics_bus.config import load_wiring

    wiring = load_wiring()
    if args.file:
        from view_node.replay import run_replay

        if not os.path.isfile(args.file):
            raise FileNotFoundError(f"{args.file}: no such recording")
        return run_replay(args.file, wiring, port=args.port, speed=args.speed, on_url=announce)
    from view_node.node import run_live

    from . import registry
    from .bus_echo import find_domain
    from .flight import check_fault_specs

    registry.failure_kinds(wiring)     # imports every core now, not at the first fault typed in
    domain = find_domain(args.domain_id)
    os.environ["ROS_DOMAIN_ID"] = str(domain)
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    return run_live(wiring, lambda spec: check_fault_specs([spec], wiring), domain, port=args.port, on_url=announce)


class ViewProcess:
    """``fly --view``: the view in a process of its own on the flight's domain."""

    def __init__(self, domain: int, port: int = 0):
        env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
        self.proc = subprocess.Popen([sys.executable, "-m", "avionics_cli", "view", "--domain-id", str(domain),
                                      "--port", str(port)], env=env, stdout=subprocess.PIPE, text=True,
                                     start_new_session=True)
        self.url = None
        deadline = time.monotonic() + URL_WAIT_S
        while time.monotonic() < deadline and self.proc.poll() is None:
            line = self.proc.stdout.readline()
            if line.startswith("view: "):
                self.url = line.split(" ", 1)[1].strip()
                break
        if self.url is None:
            self.stop()
            raise RuntimeError("--view: the view did not start (run ./avionics view --domain-id "
                               f"{domain} to see why)")

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout=5)
