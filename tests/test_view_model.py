"""What the page shows, built from bus words without ROS (view_node.model, .faults,
.server, .replay): bus health at its thresholds, a unit's labels and selected sources,
the cockpit displays against the words they come from, the fault checks, the messages."""
import asyncio
import json
import subprocess
from pathlib import Path

import pytest

from avionics_bus.a429 import Status
from avionics_bus.config import load_wiring
from avionics_bus.runner import Message
from avionics_bus.units import from_si
from view_node import faults as view_faults
from view_node.model import SILENT_ALLOWANCE_S, BusMonitor

ROOT = Path(__file__).resolve().parents[1]
SAMPLE = ROOT / "bag_recordings" / "sample_takeoff_60s.mcap"
FRAME_NS = 20_000_000


@pytest.fixture(scope="module")
def flown():
    """14 s of the demo flight in fast time with the monitor as a tap: adc_2's words go
    failure warning at 5 s, irs_c falls silent at 6 s, xpdr_2 never speaks. Also every frame, for re-feeding."""
    from avionics_cli.fasttime import build_engine
    from avionics_cli.flight import FlyOptions, prepare

    opts = FlyOptions(faults=["adc_2:bad_ssm@5s", "irs_c:silent@6s", "xpdr_2:silent@0s"], duration_s=14)
    wiring, faults, _ = prepare(opts)
    mon = BusMonitor(wiring)
    frames = []
    engine, _ = build_engine(opts, wiring, faults, [mon.deliver, frames.append])
    engine.run(14)
    for r in list(engine.runners.values()) + [engine.plant]:
        for e in r.failures.drain_events():
            mon.fault_event(e.as_dict())
    return mon, frames, wiring


def test_health_of_good_failed_silent_and_unbuilt_buses(flown):
    mon, _, wiring = flown
    h = mon.snapshot()["buses"]
    assert h["irs_l"]["state"] == "ok" and h["adc_1"]["state"] == "ok" and h["fcc_l"]["state"] == "ok"
    assert h["adc_2"]["state"] == "failed" and h["adc_2"]["worst_ssm"] == "FAILURE_WARNING"
    assert h["irs_c"]["state"] == "silent"
    assert h["xpdr_2"]["state"] == "none"                   # never heard
    assert h["fcmc_1"]["state"] == "ok" and h["fcmc_2"]["state"] == "ok"
    json.dumps(mon.snapshot())


def test_word_rate_is_the_sum_of_the_label_rates(flown):
    mon, _, wiring = flown
    eq = wiring.units["irs_l"].equipment
    expected = sum(1000.0 / (t.interval_frames * wiring.base_frame_ms) for t in eq.transmits)
    assert mon.bus_health("irs_l")["rate_wps"] == pytest.approx(expected, rel=0.02)


def _feed(mon, frames, source, at_frame, other_frame):
    """One frame of ``source`` at ``at_frame`` and one of every other bus at ``other_frame``."""
    payloads = {}
    for m in frames:
        if not m.is_channel:
            payloads[m.source] = m.payload
    mon.deliver(Message(source, at_frame, payloads[source]))
    for name, p in payloads.items():
        if name != source:
            mon.deliver(Message(name, other_frame, p))


def test_a_bus_is_silent_just_after_its_slowest_label_could_be_stale(flown):
    _, frames, wiring = flown
    probe = BusMonitor(wiring)
    limit_ns = probe.silent_after_ns["irs_l"]
    assert limit_ns == pytest.approx((0.2 * wiring.freshness_margin + SILENT_ALLOWANCE_S) * 1e9)
    inside, outside = int(limit_ns // FRAME_NS), int(limit_ns // FRAME_NS) + 1
    for later, state in ((inside, "ok"), (outside, "silent")):
        mon = BusMonitor(wiring)
        _feed(mon, frames, "irs_l", 1000, 1000 + later)
        mon.snapshot()
        assert mon.bus_health("irs_l")["state"] in (state, "degraded" if state == "ok" else state), later


def test_a_fault_event_makes_the_bus_failed_until_it_ends(flown):
    _, frames, wiring = flown
    mon = BusMonitor(wiring)
    _feed(mon, frames, "fmc_r", 500, 500)
    assert mon.bus_health("fmc_r")["state"] != "failed"
    mon.fault_event({"time_s": 10.0, "event": "start", "unit": "fmc_r", "kind": "frozen", "spec": "fmc_r:frozen@10s"})
    assert mon.bus_health("fmc_r")["state"] == "failed" and mon.bus_health("fmc_r")["faults"] == ["fmc_r:frozen@10s"]
    mon.fault_event({"time_s": 20.0, "event": "end", "unit": "fmc_r", "kind": "frozen", "spec": "fmc_r:frozen@10s"})
    assert mon.bus_health("fmc_r")["state"] != "failed"


def test_unit_detail_decodes_its_labels_and_shows_each_ports_selected_source(flown):
    mon, _, wiring = flown
    d = mon.unit_detail("fcc_c")
    ports = {p["port"]: p for p in d["ports"]}
    # fcc_c prefers irs_c (silent) and adc_3: it reads irs_l, the next in its order
    assert ports["inertial"]["sources"] == ["irs_c", "irs_l", "irs_r"]
    assert ports["inertial"]["selected"] == "irs_l" and ports["inertial"]["source_state"]["irs_c"] == "silent"
    assert ports["air_data"]["selected"] == "adc_3"
    assert ports["cross_channel"]["select"] == "each" and ports["cross_channel"]["selected"] == ["fcc_l", "fcc_r"]
    adc2 = {r["name"]: r for r in mon.unit_detail("adc_2")["labels"]}
    assert adc2["pressure_altitude"]["ssm"] == "FAILURE_WARNING" and adc2["pressure_altitude"]["value"] is None
    adc1 = {r["name"]: r for r in mon.unit_detail("adc_1")["labels"]}
    spec = wiring.labels.get("adc", "pressure_altitude")
    value, status = spec.decode(int(adc1["pressure_altitude"]["word"], 16))
    assert status is Status.NORMAL and adc1["pressure_altitude"]["value"] == pytest.approx(from_si(value, "ft"))
    assert adc1["pressure_altitude"]["unit"] == "ft" and 0.0 <= adc1["pressure_altitude"]["age_s"] < 0.1
    with pytest.raises(KeyError):
        mon.unit_detail("nope")


def test_pfd_and_nd_show_the_words_of_the_sources_a_captain_selects(flown):
    mon, _, wiring = flown
    c = mon.cockpit()
    pfd, nd = c["pfd"], c["nd"]
    assert pfd["sources"] == {"attitude": "irs_l", "air_data": "adc_1", "fma": "fcc_l"}
    table = mon.shared.buses["adc_1"]
    spec = wiring.labels.get("adc", "baro_corrected_altitude")
    word = table.slots[spec.label | (1 << 8)][0]
    assert pfd["altitude_ft"] == round(from_si(spec.decode(word)[0], "ft"))
    assert pfd["fma"].startswith("THR REF | TO/GA") and pfd["cas_kt"] > 40   # the take-off roll
    fmc = mon.shared.buses["fmc_l"]
    lat = wiring.labels.get("fmc", "fmc_latitude")
    slot = fmc.slots.get(lat.label) or fmc.slots.get(lat.label | (1 << 8))
    assert nd["lat_deg"] == round(from_si(lat.decode(slot[0])[0], "deg"), 6) and nd["position_source"] == "fmc_l"
    assert nd["active_waypoint"] is not None and len(nd["trail"]) >= 2
    assert c["eicas"]["available"] and len(c["eicas"]["engines"]) == 4 and c["eicas"]["engines"][0]["n1"] > 20
    assert c["cdu"]["available"] is False and "No CDU screen heard" in c["cdu"]["reason"]
    json.dumps(c)


def test_a_wrong_fault_spec_gets_the_clis_own_error():
    from avionics_cli.flight import check_fault_specs

    wiring = load_wiring()
    checker = lambda spec: check_fault_specs([spec], wiring)   # noqa: E731
    spec, msg = view_faults.check("adc_2:bogus@30s", 12.0, checker)
    assert spec is None
    r = subprocess.run([str(ROOT / "avionics"), "fly", "--fault", "adc_2:bogus@30s"], capture_output=True,
                       text=True, timeout=300, cwd=ROOT)
    assert r.returncode == 2 and r.stderr.strip() == f"avionics fly: {msg}"
    assert view_faults.check("adc_2:pitot_blockage@now:for=1m", 12.0, checker) == (
        "adc_2:pitot_blockage@12.01s:for=1m", "requested adc_2:pitot_blockage@12.01s:for=1m")
    assert view_faults.check("dme_1:kill@now", 1.0, checker)[1].endswith("(the plant hosts it); use a unit-level kind")
    assert view_faults.check("irs_l:kill@now", 1.0, None)[0] is None
    assert view_faults.check("  ", 1.0, checker)[0] is None


class _Source:
    def __init__(self, mon):
        import threading

        self.monitor, self.lock, self.injected = mon, threading.Lock(), []
        self.newest_frame_wall = None

    def info(self):
        return {"mode": "test"}

    def tick(self):
        pass

    def inject(self, text):
        self.injected.append(text)
        return {"ok": False, "message": "error: test"}


def test_the_server_serves_the_page_and_pushes_updates(flown):
    import aiohttp

    from view_node.layout import layout, svg
    from view_node.server import handle_request, make_app, start

    mon, _, wiring = flown
    lay = layout(wiring)
    source = _Source(mon)
    state = {"selected": None}
    assert handle_request(source, {"select": "irs_l"}, state) is None and state["selected"] == "irs_l"
    assert handle_request(source, {"what": 1}, state)["type"] == "error"

    async def run():
        runner, url = await start(make_app(source, svg(lay), lay.as_dict(), period_s=0.05))
        assert url.startswith("http://127.0.0.1:")
        try:
            async with aiohttp.ClientSession() as s:
                async with s.get(url) as r:
                    assert r.status == 200 and "view.js" in await r.text()
                async with s.get(url + "static/view.js") as r:
                    assert r.status == 200
                async with s.get(url + "api/layout.svg") as r:
                    assert "bus-irs_l" in await r.text()
                async with s.ws_connect(url + "ws") as ws:
                    assert (await ws.receive_json())["type"] == "hello"
                    await ws.send_json({"select": "fcc_c"})
                    await ws.send_json({"fault": "x"})
                    got = {}
                    while "fault_result" not in got or "unit" not in got.get("update", {}):
                        m = await ws.receive_json(timeout=5)
                        got[m["type"]] = m
            return got
        finally:
            await runner.cleanup()

    got = asyncio.run(run())
    assert got["fault_result"]["message"] == "error: test" and source.injected == ["x"]
    u = got["update"]
    assert u["unit"]["unit"] == "fcc_c" and u["health"]["buses"]["irs_c"]["state"] == "silent"
    assert u["cockpit"]["pfd"]["altitude_ft"] == mon.cockpit()["pfd"]["altitude_ft"]


def test_replay_seeks_to_the_recorded_words_and_refuses_faults():
    from view_node.replay import ReplaySource

    src = ReplaySource(str(SAMPLE), load_wiring(), speed=0)
    assert src.start_s == 0.0 and 59.0 < src.end_s <= 60.0
    src.seek(40.0)
    pfd = src.monitor.cockpit()["pfd"]
    assert src.monitor.now_ns / 1e9 == pytest.approx(40.0, abs=0.05)
    assert 300 < pfd["altitude_ft"] < 600 and pfd["phase"] == "TAKEOFF"
    early = src.monitor.cockpit()["nd"]["trail"]
    src.seek(1e6)
    assert src.t_s == src.end_s and len(src.monitor.cockpit()["nd"]["trail"]) > len(early)
    src.seek(10.0)
    alt10 = src.monitor.cockpit()["pfd"]["altitude_ft"]
    src.play(100.0)
    src.tick()
    src._last_wall -= 0.3        # 0.3 s of wall time at 100x: 30 s later
    src.tick()
    assert src.t_s == pytest.approx(40.0, abs=0.5) and src.monitor.cockpit()["pfd"]["altitude_ft"] > alt10 + 200
    assert src.inject("irs_l:kill@now")["ok"] is False


def test_the_view_command_refuses_what_it_cannot_show():
    def run(*args):
        return subprocess.run([str(ROOT / "avionics"), *args], capture_output=True, text=True, timeout=300, cwd=ROOT)

    r = run("view", "/nonexistent/rec.mcap")
    assert r.returncode == 2 and "no such recording" in r.stderr
    r = run("fly", "--engine", "fasttime", "--view", "--duration", "1s")
    assert r.returncode == 2 and "--view needs the ROS engine" in r.stderr


def test_the_cdu_shows_the_guiding_fmcs_screen_when_heard_and_keys_go_to_it(flown):
    from view_node.model import BusMonitor
    from view_node.server import handle_request

    mon, _, wiring = flown
    assert mon.cdu()["available"] is False and "No CDU screen heard" in mon.cdu()["reason"]
    fresh = BusMonitor(wiring)
    screen = "\n".join(["ACT RTE 1 LEGS      1/2"] + [" " * 24] * 13)
    fresh.cdu_screen("fmc_r", screen)
    c = fresh.cdu()
    assert c["available"] and c["fmc"] == "fmc_r" and c["lines"][0].startswith("ACT RTE 1 LEGS")

    class Keys:
        def __init__(self):
            self.pressed = []

        def cdu_key(self, fmc, key):
            self.pressed.append((fmc, key))
            return {"ok": True}

    k = Keys()
    assert handle_request(k, {"cdu_key": "EXEC", "fmc": "fmc_l"}, {}) == {"type": "cdu_result", "ok": True}
    assert k.pressed == [("fmc_l", "EXEC")]
    assert handle_request(object(), {"cdu_key": "EXEC", "fmc": "fmc_l"}, {})["ok"] is False   # a replay


def test_replay_shows_a_recorded_fault_from_its_time_on(tmp_path):
    from view_node.replay import ReplaySource

    rec = tmp_path / "fault.mcap"
    r = subprocess.run([str(ROOT / "avionics"), "fly", "--quiet", "--engine", "fasttime", "--duration", "8s",
                        "--fault", "adc_2:bad_ssm@4s", "--record", str(rec)], capture_output=True, text=True,
                       timeout=600, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    src = ReplaySource(str(rec), load_wiring(), speed=0)
    src.seek(3.9)
    assert src.monitor.bus_health("adc_2")["state"] == "ok" and not src.monitor.faults.get("adc_2")
    src.play(10.0)
    src.tick()
    src._last_wall -= 0.05       # 0.5 s later: the fault has begun
    src.tick()
    assert src.monitor.bus_health("adc_2")["faults"] == ["adc_2:bad_ssm@4s"]
    assert src.monitor.bus_health("adc_2")["state"] == "failed"
    src.seek(6.0)                 # a seek past it: the same
    assert src.monitor.bus_health("adc_2")["faults"] == ["adc_2:bad_ssm@4s"]
