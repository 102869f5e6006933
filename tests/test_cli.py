"""The ./avionics command line: help, bad input, the graph."""
import json
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
AVIONICS = str(ROOT / "avionics")


def run(*args, timeout=120):
    return subprocess.run([AVIONICS, *args], capture_output=True, text=True, timeout=timeout, cwd=ROOT)


@pytest.mark.parametrize("cmd", [[], ["fly"], ["graph"], ["bus", "echo"], ["bench"]])
def test_every_command_has_help(cmd):
    r = run(*cmd, "--help")
    assert r.returncode == 0 and "usage: avionics" in r.stdout


def test_unknown_option_is_refused_with_a_message():
    r = run("fly", "--no-such-option")
    assert r.returncode == 2 and "unrecognized arguments: --no-such-option" in r.stderr


@pytest.mark.parametrize("args,message", [
    (["fly", "--speed", "fast"], "is not a speed-up factor"),
    (["fly", "--speed", "-3"], "must be positive"),
    (["fly", "--seed", "-1"], "must not be negative"),
    (["fly", "--duration", "ten"], "is not a time"),
    (["fly", "--engine", "warp"], "invalid choice"),
    (["fly", "--ci", "-3"], "not negative"),
    (["fly", "--fuel", "lots"], "is not a number"),
])
def test_bad_option_values_are_refused(args, message):
    r = run(*args)
    assert r.returncode == 2 and message in r.stderr


def test_graph_names_every_unit_and_who_reads_a_label():
    r = run("graph")
    assert r.returncode == 0
    for unit in ("flight_model", "irs_l", "irs_c", "irs_r", "adc_1", "fmc_l", "fcc_c", "eicas", "gpws",
                 "fcmc_1", "xpdr_1", "fdr"):
        assert f"\n{unit}  [" in r.stdout or r.stdout.startswith(f"{unit}  [")
    # label 324 pitch of irs_l is read by the FCCs' inertial ports
    line = next(l for l in r.stdout.splitlines() if l.strip().startswith("324 pitch_angle"))
    assert "fcc_l.inertial" in line and "fcc_c.inertial" in line


def test_graph_formats_and_picture(tmp_path):
    dot = run("graph", "--format", "dot").stdout
    assert dot.startswith("digraph avionics") and "irs_l -> fcc_l" in dot
    assert "irs_l -->|inertial| fcc_l" in run("graph", "--format", "mermaid").stdout
    png = tmp_path / "graph.png"
    r = run("graph", "-o", str(png))
    assert r.returncode == 0 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bus_echo_refuses_an_unknown_bus():
    r = run("bus", "echo", "/a429/nope")
    assert r.returncode == 2 and "no bus 'nope'" in r.stderr


def test_colcon_lists_every_package_as_ament_python():
    r = subprocess.run(["bash", "-c", "source ros2_ws/env.sh && cd ros2_ws && colcon list"], cwd=ROOT,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    lines = [l for l in r.stdout.splitlines() if l.strip()]
    packages = {p.name for p in (ROOT / "src").iterdir() if (p / "package.xml").exists()}
    assert {l.split()[0] for l in lines} == packages
    assert all(l.endswith("(ros.ament_python)") for l in lines), r.stdout


def test_a_malformed_label_table_stops_the_command_with_the_row_named(tmp_path):
    import shutil

    ws = tmp_path / "ws"
    shutil.copytree(ROOT / "ros2_ws" / "config", ws / "config")
    table = ws / "config" / "labels.csv"
    table.write_text(table.read_text().replace("adc,206,computed_airspeed,bnr,kt,1024,14,0.0625",
                                               "adc,206,computed_airspeed,bnr,kt,1024,14,0.5"))
    r = subprocess.run([AVIONICS, "graph"], capture_output=True, text=True, timeout=120, cwd=ROOT,
                       env={**__import__("os").environ, "AVIONICS_WORKSPACE": str(ws)})
    assert r.returncode == 2
    assert "label 206 of adc" in r.stderr and "does not match range/2^sig_bits" in r.stderr


@pytest.mark.parametrize("args,message", [
    (["--aircraft", "a380"], "a380"),
    (["--route", "WSSS DCT NOSUCHFIX WMKK"], "NOSUCHFIX"),
    (["--route", "ZZZZ WMKK"], "ZZZZ"),
    (["--fl", "460"], "FL460 is above the b744 ceiling FL451"),
    (["--zfw", "300000"], "zero fuel weight 300000 kg is above the b744 MZFW"),
    (["--zfw", "200000", "--fuel", "200000"], "take-off mass 400000 kg is above the b744 MTOW"),
    (["--aircraft", "a343", "--fuel", "200000"], "exceeds the a343 tank capacity"),
    # the FMC's own prediction decides what the flight can make (a new user flew on 2.5 t)
    (["--fuel", "2500"], "cannot reach the destination (add --allow-fuel-shortage"),
    (["--fl", "450"], "FL450 is above the maximum altitude"),
    (["--route", "WSSS/02C KJFK/31L"], "beyond the b744 tanks"),
    (["--start-time", "yesterday"], "is not an ISO 8601 date"),
    (["--drag-factor", "2"], "must be within 0.8..1.25"),
    (["--squawk", "7778"], "--squawk: Mode A code '7778' is not four octal digits"),
    (["--squawk", "7700@soon"], "--squawk: squawk change '7700@soon'"),
    (["--callsign", "TOOLONGCALL"], "--callsign: call sign 'TOOLONGCALL' has 11 characters; at most 8"),
    (["--terrain", "{peak: {lat_deg: 2.2}}"], "--terrain: terrain spec: features[0].peak.lon_deg: missing"),
])
def test_unknown_aircraft_route_or_bad_loading_is_refused_before_the_flight(args, message):
    r = run("fly", "--quiet", "--duration", "5s", *args)
    assert r.returncode == 2 and message in r.stderr, r.stderr


def test_faults_lists_every_unit_s_kinds_and_parameters():
    r = run("faults")
    assert r.returncode == 0 and "UNIT:KIND@TIME" in r.stdout
    assert "irs_l, irs_c, irs_r  (irs)" in r.stdout and "rate_nm_per_h=0..6000 nm/h" in r.stdout
    assert "fcc_l, fcc_c, fcc_r  (fcc)" in r.stdout and "hardover" in r.stdout
    one = json.loads(run("faults", "adc_2", "--json").stdout)
    assert {row["kind"] for row in one} >= {"pitot_blockage", "kill", "babble"}
    assert run("faults", "nope").returncode == 2


@pytest.mark.parametrize("fault,message", [
    ("irs_c:drift@60s:axis=q", "axis='q' must be one of x, y, z, xy"),
    ("irs_c:drift@60s:speed=3", "takes no parameter 'speed'"),
    ("adc_2:heater_failure@60s:delay=ten", "delay='ten' is not a number"),
    ("adc_2:babble@60s:fraction=2", "fraction=2 is outside 0..1"),
])
def test_bad_fault_parameters_are_refused_when_the_spec_is_parsed(fault, message):
    r = run("fly", "--engine", "fasttime", "--quiet", "--duration", "5s", "--fault", fault)
    assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr, r.stderr


@pytest.mark.parametrize("args,message", [
    (["fly", "--domain-id", "300"], "ROS domain 300 is outside 0-232"),
    (["bus", "echo", "adc_1", "--domain-id", "233"], "ROS domain 233 is outside 0-232"),
    (["fly", "--duration", "-5m"], "'-5m' must not be negative"),
])
def test_bad_domains_and_negative_durations_are_named(args, message):
    r = run(*args)
    assert r.returncode == 2 and message in r.stderr, r.stderr


@pytest.mark.slow
def test_bus_echo_says_it_waits_and_stops_cleanly_on_sigterm():
    import signal
    import time

    from avionics_ros.domain import allocate_domain_id

    quiet = allocate_domain_id()   # held by this test: nobody transmits there
    p = subprocess.Popen([AVIONICS, "bus", "echo", "adc_1", "--domain-id", str(quiet)], cwd=ROOT,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(14)
    p.send_signal(signal.SIGTERM)
    out, err = p.communicate(timeout=30)
    assert p.returncode == 0 and "Traceback" not in err, err
    assert f"listening to /a429/adc_1 on ROS domain {quiet}" in err and "still waiting: no transmitter" in err


def test_graph_pictures_by_extension_and_unbuilt_units_marked(tmp_path):
    jpg = tmp_path / "graph.jpg"
    assert run("graph", "-o", str(jpg)).returncode == 0 and jpg.read_bytes()[:3] == b"\xff\xd8\xff"
    r = run("graph", "-o", str(tmp_path / "graph.xyz"))
    assert r.returncode == 2 and "unknown output type .xyz" in r.stderr
    mmd = run("graph", "--format", "mermaid").stdout
    assert "classDef notbuilt" not in mmd            # every unit of today's wiring is built
    # a workspace whose transponders name a package nobody built: marked as such
    import os
    import shutil

    ws = tmp_path / "ws"
    shutil.copytree(ROOT / "ros2_ws" / "config", ws / "config")
    shutil.copytree(ROOT / "ros2_ws" / "aircraft", ws / "aircraft")
    wiring = ws / "config" / "wiring.yaml"
    wiring.write_text(wiring.read_text().replace("package: xpdr_node", "package: no_such_node"))
    r = subprocess.run([AVIONICS, "graph", "--format", "mermaid"], capture_output=True, text=True, timeout=120,
                       cwd=ROOT, env=dict(os.environ, AVIONICS_WORKSPACE=str(ws)))
    assert r.returncode == 0, r.stderr
    mmd = r.stdout
    assert "classDef notbuilt" in mmd and "class xpdr_1" in mmd.replace(",", " ")
