"""The teaching view in a real browser on a real flight: ``./avionics fly --view`` at 1x,
the page in headless Chromium (Debian's ``chromium``; playwright drives it), checked from
the DOM: the PFD's altitude and the ND's position are the bus's and no more than 1 s
behind the flight's clock; a killed IRS turns its bus red; a fault typed into the page
reaches the unit and the recording; a wrong one shows the CLI's error.

Skips (with the reason) where no Chromium is installed: ``apt-get install chromium``, or
point ``AVIONICS_CHROMIUM`` at a Chromium/Chrome executable.
"""
import json
import os
import shutil
import signal
import subprocess
import threading
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
AVIONICS = str(ROOT / "avionics")
CHROMIUM = os.environ.get("AVIONICS_CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
pytestmark = [pytest.mark.system, pytest.mark.slow,
              pytest.mark.skipif(not CHROMIUM, reason="no Chromium: apt-get install chromium, or set "
                                                      "AVIONICS_CHROMIUM to a Chromium/Chrome executable")]
KILL_AT_S = 40.0
DURATION_S = 70.0


class _Clock:
    """The flight's /clock heard by this test (its own ROS context on the flight's domain)."""

    def __init__(self, domain: int):
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rosgraph_msgs.msg import Clock

        from avionics_ros.messages import CLOCK_QOS

        self.t_s = None
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx, domain_id=domain)
        self.node = rclpy.create_node("view_test_clock", context=self.ctx)
        self.node.create_subscription(Clock, "/clock", self._on, CLOCK_QOS)
        self.ex = SingleThreadedExecutor(context=self.ctx)
        self.ex.add_node(self.node)
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _on(self, msg):
        self.t_s = msg.clock.sec + msg.clock.nanosec * 1e-9

    def _spin(self):
        while self.ctx.ok():
            try:
                self.ex.spin_once(timeout_sec=0.1)
            except Exception:   # noqa: BLE001 (shut down)
                return

    def close(self):
        self.ex.shutdown(timeout_sec=1)
        self.node.destroy_node()
        self.ctx.shutdown()


def _wait(pred, timeout_s, what):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        v = pred()
        if v:
            return v
        time.sleep(0.1)
    raise AssertionError(f"not within {timeout_s} s: {what}")


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    from playwright.sync_api import sync_playwright

    tmp = tmp_path_factory.mktemp("view")
    rec = tmp / "view.mcap"
    proc = subprocess.Popen([AVIONICS, "fly", "--quiet", "--speed", "1", "--duration", f"{DURATION_S:g}s", "--view",
                             "--record", str(rec), "--fault", f"irs_c:kill@{KILL_AT_S:g}s"], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=open(tmp / "fly.err", "w"), text=True)
    obs = {"samples": [], "recording": rec}
    clock = None
    try:
        line = _wait(lambda: proc.stdout.readline(), 120, "the view's URL")
        assert line.startswith("view: http://127.0.0.1:"), line
        url = line.split(" ", 1)[1].strip()
        obs["url"] = url
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
            page = browser.new_page(viewport={"width": 1800, "height": 1150})
            errors = []
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.goto(url)
            mode = _wait(lambda: "domain" in page.inner_text("#mode") and page.inner_text("#mode"), 30, "hello")
            clock = _Clock(int(mode.rsplit(" ", 1)[1]))
            sim = lambda: float(page.get_attribute("body", "data-sim-time") or 0)  # noqa: E731
            _wait(lambda: sim() > 5.0, 120, "the flight under way on the page")
            while sim() < 30.0:
                # one instant: the flight's clock (this test's) and what the page shows
                t_flight = clock.t_s
                shown = page.evaluate("[document.body.dataset.simTime, $('pfd-alt').textContent, "
                                      "$('nd-lat').textContent, $('nd-lon').textContent, $('lag').dataset.seconds]")
                obs["samples"].append((t_flight, float(shown[0]), shown[1], shown[2], shown[3]))
                if shown[4]:
                    obs.setdefault("page_lag_s", []).append(float(shown[4]))
                time.sleep(0.7)
            page.click("#box-adc_2")
            page.fill("#fault-spec", "adc_2:bogus@30s")
            page.click("#fault-form button")
            obs["wrong"] = _wait(lambda: page.inner_text("#fault-result").startswith("error")
                                 and page.inner_text("#fault-result"), 20, "the refusal")
            page.fill("#fault-spec", "adc_2:bad_ssm@now")
            page.click("#fault-form button")
            obs["requested"] = _wait(lambda: page.inner_text("#fault-result").startswith("requested")
                                     and page.inner_text("#fault-result"), 20, "the request")
            obs["adc_2_state"] = _wait(lambda: page.get_attribute("#bus-adc_2", "data-state") == "failed"
                                       and "failed", 15, "adc_2's bus failed")
            spec = obs["requested"].split()[1]
            obs["adc_2_active"] = _wait(lambda: spec in page.inner_text("#unit-health")
                                        and page.inner_text("#unit-health"), 10, "the fault event on the page")
            # the CDU: the FMC's own screen, and a page key pressed on the page turns its page
            _wait(lambda: "the CDU of fmc_" in page.inner_text("#cdu-note"), 20, "the FMC's CDU screen")
            page.click('#cdu-keys button[data-key="LEGS"]')
            obs["cdu_legs"] = _wait(lambda: "LEGS" in page.inner_text("#cdu-screen").split("\n")[0]
                                    and page.inner_text("#cdu-screen"), 20, "the LEGS page")
            _wait(lambda: sim() > KILL_AT_S + 4.0, 60, "past the kill")
            obs["view_cpu"] = _view_cpu_share(int(mode.rsplit(" ", 1)[1]))
            obs["irs_c_state"] = page.get_attribute("#bus-irs_c", "data-state")
            obs["irs_c_stroke"] = page.get_attribute("#bus-irs_c", "stroke")
            obs["irs_l_state"] = page.get_attribute("#bus-irs_l", "data-state")
            page.screenshot(path=str(tmp / "view.png"), full_page=True)
            obs["errors"] = errors
            browser.close()
        proc.wait(timeout=DURATION_S + 120)
        obs["returncode"] = proc.returncode
    finally:
        if clock is not None:
            clock.close()
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
            proc.wait(timeout=60)
    return obs


def _view_cpu_share(domain: int, window_s: float = 5.0):
    """The view process's CPU share over a few seconds of the flight (a figure for the
    report, printed, not asserted), from /proc."""
    want = f"avionics_cli view --domain-id {domain} "
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            cmd = open(f"/proc/{pid}/cmdline", "rb").read().replace(b"\0", b" ").decode()
        except OSError:
            continue
        if want in cmd:
            def cpu():
                fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
                return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
            c0, t0 = cpu(), time.monotonic()
            time.sleep(window_s)
            share = (cpu() - c0) / (time.monotonic() - t0)
            print(f"view process {pid}: {100 * share:.1f} % of a core over {window_s:g} s")
            return share
    return None


def _series(rec, bus, label_name):
    """(time s, value in the label's unit) of one label on one bus of a recording."""
    from avionics_bus.a429 import Status, label_of
    from avionics_bus.config import load_wiring
    from avionics_bus.units import from_si
    from avionics_ros.messages import from_cdr
    from flight_recordings.mcapfile import RecordingFile

    wiring = load_wiring()
    spec = wiring.labels.get(wiring.units[bus].equipment.name, label_name)
    out = []
    with RecordingFile(rec) as r:
        for _, _, data in r.iter_messages(r.channel_ids(f"/a429/{bus}")):
            m = from_cdr(data, False)
            for w in m.payload:
                if label_of(w) == spec.label:
                    v, st = spec.decode(w)
                    if st is Status.NORMAL:
                        out.append((m.frame * 0.02, from_si(v, spec.unit)))
    return out


def test_the_page_runs_without_errors_and_the_flight_completes(session):
    lags = sorted(session.get("page_lag_s", []))
    if lags:   # a figure for the report (wall time from a frame reaching the bridge to the page), not asserted
        print(f"page lag over {len(lags)} samples: median {lags[len(lags) // 2]:.3f} s, max {lags[-1]:.3f} s")
    assert session["errors"] == []
    assert session["returncode"] == 0
    assert len(session["samples"]) >= 15


def test_pfd_altitude_and_nd_position_are_the_bus_words_within_one_second(session):
    alt = _series(session["recording"], "adc_1", "baro_corrected_altitude")
    lat = _series(session["recording"], "fmc_l", "fmc_latitude")
    lon = _series(session["recording"], "fmc_l", "fmc_longitude")

    def sent_within_1s(series, t0, t1, shown, digits):
        """Whether the page's ``shown`` text is, to its digits, a value the bus carried from
        a second before the flight's clock read ``t0`` to ``t1`` (the clock may run a frame
        or two ahead of the last word heard)."""
        half = 0.5 * 10.0 ** -digits + 0.5e-6      # the page's rounding after the bridge's (6 decimals)
        return any(abs(float(shown) - v) <= half for ts, v in series if t0 - 1.0 <= ts <= t1 + 0.1)

    for t_flight, t_page, alt_s, lat_s, lon_s in session["samples"]:
        # at 1x, 1 s of wall time. The page may be ahead of this test's own clock: the test
        # hears /clock later than the view on a loaded machine; what is checked is that the
        # page never lags the flight by more than a second
        assert t_flight - t_page <= 1.0, (t_flight, t_page)
        t1 = max(t_flight, t_page)
        assert sent_within_1s(alt, t_flight, t1, alt_s, 0), (t_flight, alt_s)
        assert sent_within_1s(lat, t_flight, t1, lat_s, 5), (t_flight, lat_s)
        assert sent_within_1s(lon, t_flight, t1, lon_s, 5), (t_flight, lon_s)
    assert len({s[3] for s in session["samples"]}) > 5    # the take-off roll: the position moved with the bus


def test_a_killed_irs_turns_its_bus_red(session):
    from view_node.model import HEALTH

    assert session["irs_c_state"] == "silent" and session["irs_c_stroke"] == HEALTH["silent"] == "#d62828"
    assert session["irs_l_state"] == "ok"


def test_a_fault_injected_from_the_page_reaches_the_unit_and_the_recording(session):
    from flight_recordings.mcapfile import RecordingFile
    from view_node.replay import _string_of_cdr

    spec = session["requested"].split()[1]
    assert spec.startswith("adc_2:bad_ssm@") and session["adc_2_state"] == "failed"
    assert spec in session["adc_2_active"]
    with RecordingFile(session["recording"]) as r:
        events = [json.loads(_string_of_cdr(d)) for _, _, d in r.iter_messages(r.channel_ids("/avionics/fault"))]
    assert any(e["unit"] == "adc_2" and e["event"] == "start" and e["spec"] == spec for e in events), events
    assert any(e["unit"] == "irs_c" and e["kind"] == "kill" for e in events)


def test_a_wrong_spec_typed_into_the_page_shows_the_clis_error(session):
    from avionics_bus.config import load_wiring
    from avionics_cli.flight import check_fault_specs

    with pytest.raises(RuntimeError) as exc:
        check_fault_specs(["adc_2:bogus@30s"], load_wiring())
    assert session["wrong"] == f"error: {exc.value}"


def test_the_cdu_is_the_fmcs_own_screen_and_its_keys_work(session):
    lines = session["cdu_legs"].split("\n")
    assert "LEGS" in lines[0] and len(lines) == 14
