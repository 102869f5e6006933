"""Fuel faults and jettison on the command line: checked before the flight, named."""
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("args,message", [
    (["--fault", "fuel:leak@900s:tank=main_9,rate=60"], "tank='main_9' must be one of"),
    (["--aircraft", "a343", "--fault", "fuel:leak@900s:tank=main_2,rate=60"], "the a343 has no tank 'main_2'"),
    (["--fault", "fuel:pump@1h:pump=boost_9"], "pump='boost_9' must be one of"),
    (["--fault", "fuel:leak@900s:tank=main_2,rate=0"], "rate=0 is outside 0.1..6000 kg/min"),
    (["--fault", "fuel:valve@30m:valve=xfeed_2,position=ajar"], "position='ajar' must be one of open, closed"),
    (["--aircraft", "a343", "--jettison", "60000@40m"], "--jettison: the a343 has no fuel jettison system"),
    (["--jettison", "lots@40m"], "the fuel to remain 'lots' is not a number"),
])
def test_bad_fuel_faults_and_jettison_are_refused_before_the_flight(args, message):
    r = subprocess.run([str(ROOT / "avionics"), "fly", "--engine", "fasttime", "--quiet", "--duration", "5s", *args],
                       capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr, r.stderr
