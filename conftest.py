"""Test-session set-up shared by every package's tests and the system tests."""
import os

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.pop("ROS_DOMAIN_ID", None)  # never the caller's domain: a fresh one per run

from avionics_ros.domain import ensure_own_domain  # noqa: E402

ensure_own_domain()


# ------------------------------------------------------------------ flights shared by tests
import fcntl  # noqa: E402
import hashlib  # noqa: E402
import json  # noqa: E402
import subprocess  # noqa: E402
from dataclasses import dataclass  # noqa: E402
from pathlib import Path  # noqa: E402

import pytest  # noqa: E402

ROOT = Path(__file__).resolve().parent


@dataclass
class FlownFlight:
    """A fast-time flight flown once per test run: its summary, its recording and its output."""
    args: tuple
    returncode: int
    stdout: str
    stderr: str
    summary: dict | None
    recording: Path

    def check(self) -> "FlownFlight":
        assert self.returncode == 0, f"fly {' '.join(self.args)}: exit {self.returncode}\n{self.stdout}{self.stderr}"
        return self


def _refuse_nan(name):
    raise ValueError(f"{name} in the summary JSON")


@pytest.fixture(scope="session")
def flown(tmp_path_factory):
    """``flown(*fly_args)``: ``./avionics fly --quiet --engine fasttime --record ...
    --summary-json ... *fly_args``, flown once per test run whichever module or xdist
    worker asks first (a file lock in the run's shared temporary directory); the others
    wait for it and read the same files. Tests that need the same flight share it: ask for
    the same arguments."""
    base = tmp_path_factory.getbasetemp()
    shared = (base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base) / "flown"
    shared.mkdir(parents=True, exist_ok=True)

    def fly(*args: str, timeout: float = 1800.0) -> FlownFlight:
        key = hashlib.sha1("\0".join(args).encode()).hexdigest()[:12]
        d = shared / key
        d.mkdir(exist_ok=True)
        rec, summary, done = d / "flight.mcap", d / "summary.json", d / "result.json"
        with open(d / "lock", "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)      # one flies, the others wait for it
            if not done.exists():
                r = subprocess.run([str(ROOT / "avionics"), "fly", "--quiet", "--engine", "fasttime", "--record",
                                    str(rec), "--overwrite", "--summary-json", str(summary), *args],
                                   capture_output=True, text=True, timeout=timeout, cwd=ROOT)
                done.write_text(json.dumps({"returncode": r.returncode, "stdout": r.stdout, "stderr": r.stderr}))
        result = json.loads(done.read_text())
        s = json.loads(summary.read_text(), parse_constant=_refuse_nan) if summary.exists() else None
        return FlownFlight(tuple(args), result["returncode"], result["stdout"], result["stderr"], s, rec)

    return fly
