"""Adding an aircraft type is adding a data file: a derived type (``b74x``: the 747-400's file
with 6 t more empty mass and 5 % more engine thrust), written to a workspace of its own (the
real config and scenarios, an aircraft folder with the new file only), is flown in fast time
by every unit (``./avionics fly --aircraft b74x``) without a line of code for it.

One more file is needed today: the autobrake settings are per type in
``config/autobrake.yaml`` (the plant's brake control unit, ``flight_model/brakes.py``), so the
flown workspace adds a ``b74x`` entry there (the 747-400's); the strict xfail below turns
into a pass, and must then be un-marked, once the autobrake lives in the type file.
"""
import json
import os
import subprocess
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.slow
OEW_EXTRA_KG = 6000.0
THRUST_FACTOR = 1.05


def derived_type(b744: dict) -> dict:
    doc = json.loads(json.dumps(b744))       # a deep copy of plain data
    doc["type"] = "b74x"
    doc["name"] = "Boeing 747-400 (derived test type)"
    m = doc["masses"]
    for key in ("oew_kg", "mzfw_kg"):
        m[key] += OEW_EXTRA_KG
    m["source"] = "derived from b744.yaml for the type-file test: OEW and MZFW + 6 t"
    doc["engines"]["rated_thrust_n"] = round(doc["engines"]["rated_thrust_n"] * THRUST_FACTOR)
    return doc


def make_workspace(ws: Path, autobrake_entry: bool) -> Path:
    ws.mkdir(exist_ok=True)
    real = ROOT / "ros2_ws"
    for entry in real.iterdir():
        if entry.name not in ("aircraft", "config", "build", "install", "log"):
            (ws / entry.name).symlink_to(entry)
    (ws / "config").mkdir()
    for entry in (real / "config").iterdir():
        if not (autobrake_entry and entry.name == "autobrake.yaml"):
            (ws / "config" / entry.name).symlink_to(entry)
    if autobrake_entry:
        table = yaml.safe_load((real / "config" / "autobrake.yaml").read_text())
        table["b74x"] = table["b744"]
        (ws / "config" / "autobrake.yaml").write_text(yaml.safe_dump(table, sort_keys=False))
    (ws / "aircraft").mkdir()
    b744 = yaml.safe_load((real / "aircraft" / "b744.yaml").read_text())
    (ws / "aircraft" / "b74x.yaml").write_text(yaml.safe_dump(derived_type(b744), sort_keys=False))
    return ws


def fly_b74x(ws: Path, summary: Path, duration: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "AVIONICS_WORKSPACE": str(ws)}
    return subprocess.run([str(ROOT / "avionics"), "fly", "--quiet", "--engine", "fasttime", "--aircraft", "b74x",
                           "--duration", duration, "--summary-json", str(summary)],
                          capture_output=True, text=True, timeout=1200, cwd=ROOT, env=env)


@pytest.fixture(scope="module")
def workspace(tmp_path_factory):
    return make_workspace(tmp_path_factory.mktemp("ws"), autobrake_entry=True)


@pytest.mark.xfail(strict=True, reason="config/autobrake.yaml is per type: a new type needs an entry there too")
def test_the_type_file_alone_is_enough(tmp_path):
    ws = make_workspace(tmp_path / "ws", autobrake_entry=False)
    r = fly_b74x(ws, tmp_path / "summary.json", "1s")
    assert r.returncode == 0, r.stdout + r.stderr


def test_the_derived_file_loads_with_its_own_figures(workspace, monkeypatch):
    from avionics_common.aircraft import load_aircraft

    monkeypatch.setenv("AVIONICS_WORKSPACE", str(workspace))
    new, old = load_aircraft("b74x"), load_aircraft(ROOT / "ros2_ws" / "aircraft" / "b744.yaml")
    assert new.type == "b74x" and new.path == workspace / "aircraft" / "b74x.yaml"
    assert new.masses.oew == pytest.approx(old.masses.oew + OEW_EXTRA_KG)
    assert new.max_thrust("takeoff", 101325.0, 288.15, 0.0) == pytest.approx(
        THRUST_FACTOR * old.max_thrust("takeoff", 101325.0, 288.15, 0.0), rel=1e-5)


@pytest.fixture(scope="module")
def flight(workspace, tmp_path_factory):
    summary = tmp_path_factory.mktemp("b74x") / "summary.json"
    r = fly_b74x(workspace, summary, "240s")
    assert r.returncode == 0, r.stdout + r.stderr
    return json.loads(summary.read_text())


def test_the_derived_type_flies_in_fast_time(flight):
    assert flight["aircraft"] == "b74x"
    assert flight["completed"] is False            # cut at 240 s, in the climb
    assert [p["phase"] for p in flight["phases"]][:3] == ["preflight", "takeoff", "climb"]
    assert [x["by"] for x in flight["flown_by"]] == ["fcc"]
    assert flight["alerts"] == []


def test_the_units_use_the_derived_file(workspace, flight):
    # the default zero-fuel weight is OEW + 60 % of the maximum payload of the flown type's file
    m = yaml.safe_load((workspace / "aircraft" / "b74x.yaml").read_text())["masses"]
    oew, mzfw = m["oew_kg"], m["mzfw_kg"]
    assert flight["loading"]["zfw_kg"] == pytest.approx(oew + 0.6 * (mzfw - oew), abs=1.0)
