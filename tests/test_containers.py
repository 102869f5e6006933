"""``fly --containers sides``: every LRU its own node, four processes; one unit fails alone.

The grouping and the container's control commands without ROS; then a real flight in side
containers: a killed unit goes silent and its container's other units fly on, a frozen unit
resumes, a restarted unit comes back, and the flight gives the words fast time gives."""
import json
import subprocess
from pathlib import Path

import pytest

from avionics_bus.config import load_wiring
from avionics_cli import registry
from avionics_cli.launcher import side_containers
from avionics_ros.container import Container, ControlFile
from avionics_ros.messages import from_cdr

ROOT = Path(__file__).resolve().parents[1]
AVIONICS = str(ROOT / "avionics")


def test_sides_put_each_side_s_units_together_and_the_plant_alone():
    wiring = load_wiring()
    groups = side_containers(wiring, registry.built_processes(wiring))
    assert list(groups) == ["plant", "left", "centre", "right"]
    assert groups["plant"] == [wiring.plant.name]
    assert {"irs_l", "adc_1", "fmc_l", "fcc_l"} <= set(groups["left"])
    assert {"irs_r", "adc_2", "fmc_r", "fcc_r"} <= set(groups["right"])
    assert {"irs_c", "adc_3", "fcc_c", "eicas", "fdr"} <= set(groups["centre"])
    every = [u for members in groups.values() for u in members]
    assert sorted(every) == sorted(u.name for u in registry.built_processes(wiring))   # each once


class FakeExecutor:
    def __init__(self):
        self.nodes = []

    def add_node(self, n):
        assert n not in self.nodes
        self.nodes.append(n)

    def remove_node(self, n):
        self.nodes.remove(n)


class FakeNode:
    made = 0

    def __init__(self, unit):
        FakeNode.made += 1
        self.unit, self.serial, self.destroyed = unit, FakeNode.made, False

    def destroy_node(self):
        self.destroyed = True


def test_the_container_kills_freezes_resumes_and_restarts_one_node():
    ex = FakeExecutor()
    c = Container(["adc_1", "irs_l"], FakeNode, ex)
    adc, irs = c.nodes["adc_1"], c.nodes["irs_l"]
    c.apply({"unit": "irs_l", "action": "freeze"})
    assert ex.nodes == [adc]
    c.apply({"unit": "irs_l", "action": "resume"})
    assert ex.nodes == [adc, irs]
    c.apply({"unit": "adc_1", "action": "kill"})
    assert ex.nodes == [irs] and "adc_1" not in c.nodes and not adc.destroyed   # destroyed at the end
    c.apply({"unit": "irs_l", "action": "restart"})
    assert c.nodes["irs_l"] is not irs and ex.nodes == [c.nodes["irs_l"]]       # a fresh node
    with pytest.raises(ValueError, match="'adc_1' is not running"):
        c.apply({"unit": "adc_1", "action": "freeze"})
    with pytest.raises(ValueError, match="unknown container action 'pause'"):
        c.apply({"unit": "irs_l", "action": "pause"})
    c.close()
    assert adc.destroyed and irs.destroyed and c.nodes == {} and ex.nodes == []


def test_the_control_file_gives_each_complete_line_once(tmp_path):
    path = tmp_path / "left.control"
    cf = ControlFile(str(path))
    assert cf.commands() == []                     # no file yet
    path.write_text('{"unit": "adc_1", "action": "kill"}\n{"unit": "irs_l", "act')
    cf.signalled()
    assert cf.pending
    assert cf.commands() == [{"unit": "adc_1", "action": "kill"}] and not cf.pending
    with open(path, "a") as fh:
        fh.write('ion": "freeze"}\n')
    assert cf.commands() == [{"unit": "irs_l", "action": "freeze"}]
    assert cf.commands() == []


def bus_frames(path, topic):
    from fdr_node.bag import BagReader

    return [(m.frame, m.payload) for m in (from_cdr(msg.data, False) for msg in BagReader(path)
                                           if msg.topic == topic)]


@pytest.mark.system
@pytest.mark.slow
def test_in_side_containers_one_unit_fails_alone_and_the_others_fly_on(tmp_path):
    rec, summary = tmp_path / "sides.mcap", tmp_path / "sides.json"
    r = subprocess.run([AVIONICS, "fly", "--quiet", "--containers", "sides", "--speed", "max", "--duration", "40s",
                        "--fault", "adc_1:kill@10s", "--fault", "irs_c:freeze@15s:for=5s",
                        "--fault", "fmc_r:restart@20s", "--record", str(rec), "--summary-json", str(summary)],
                       capture_output=True, text=True, timeout=900, cwd=ROOT)
    assert r.returncode == 0, r.stdout + r.stderr
    s = json.loads(summary.read_text())
    assert s["engine"] == "ros-containers-sides" and s["stopped_by"] == "--duration"
    assert [(f["spec"], f["fired"]) for f in s["faults"]] == [
        ("adc_1:kill@10s", True), ("irs_c:freeze@15s:for=5s", True), ("fmc_r:restart@20s", True)]
    adc1 = bus_frames(rec, "/a429/adc_1")
    assert 10 * 50 - 50 <= adc1[-1][0] <= 10 * 50 + 100          # silent from the kill (wall-time act)
    for same_container in ("/a429/irs_l", "/a429/fmc_l", "/a429/fcc_l"):
        assert bus_frames(rec, same_container)[-1][0] >= 39 * 50   # the left side flies on
    irs_c = [f for f, _ in bus_frames(rec, "/a429/irs_c")]
    assert irs_c[-1] >= 39 * 50                                   # resumed after its freeze
    gaps = [b - a for a, b in zip(irs_c, irs_c[1:])]
    assert max(gaps) >= 3 * 50                                    # ... and was silent while frozen
    fmc_r = [f for f, _ in bus_frames(rec, "/a429/fmc_r")]
    assert fmc_r[-1] >= 39 * 50                                   # the restarted FMC speaks again


@pytest.mark.system
@pytest.mark.slow
def test_side_containers_give_the_words_of_fast_time(tmp_path, flown):
    fast = flown("--duration", "30s").check()
    rec = tmp_path / "sides.mcap"
    r = subprocess.run([AVIONICS, "fly", "--quiet", "--containers", "sides", "--speed", "max", "--duration", "30s",
                        "--record", str(rec)], capture_output=True, text=True, timeout=900, cwd=ROOT)
    assert r.returncode == 0, r.stdout + r.stderr
    for bus in ("/a429/irs_l", "/a429/adc_2", "/a429/fmc_l", "/a429/fcc_c", "/a429/eicas"):
        assert bus_frames(rec, bus) == bus_frames(fast.recording, bus), bus


def test_containers_are_refused_with_fast_time_or_one_process():
    for extra in (["--engine", "fasttime"], ["--single-process"]):
        r = subprocess.run([AVIONICS, "fly", "--containers", "sides", "--duration", "5s", *extra],
                           capture_output=True, text=True, timeout=120, cwd=ROOT)
        assert r.returncode == 2 and "--containers sides is a way to run the ROS graph" in r.stderr
