"""EICAS in flight: what an injected failure shows the crew, and the summary's alerts.

Fast time, the demo (B744 WSSS 02C -> WMKK 32L, seed 1). The demo is flown once to 595 s
(levelled off at its cruise level, FL240); every fault then flies on from a deep copy of that engine
(cores, receivers, plant, the taps), so each costs only its own minutes:

* ``eec_3:fire@700s``: FIRE ENG 3 and master WARNING within 1 s; the crew's fire drill
  cuts engine 3 off, >ENG 3 SHUTDOWN follows, the autopilot stays in and the aircraft
  cruises on three engines;
* ``adc_2:pitot_blockage@600s``: the air-data disagreement caution (IAS DISAGREE, once
  the descent begins);
* ``irs_l:silent@600s`` (a killed IRS in fast time: its bus goes silent; the ROS kill is
  in ``test_a_killed_irs_on_the_ros_graph_is_its_message``): IRS L;
* ``fcc_c:hardover@600s:axis=pitch``: FCC C ISOLATED and no AUTOPILOT DISC;
* ``eec_4:egt_overtemp@600s``: ENG 4 EGT, the crew's cutoff;
and each shows in the plant's summary with its time and level. One whole flight with
``eec_2:oil_leak`` (and ``eec_3:n1_sensor``) to the stop: OIL QTY, OIL PRESS, the
crew's cutoff, N1 IND, and the landing on three engines. Nominal flights: the demo in
``test_whole_flight.py`` (alerts == []), the A340 on another seed here.
"""
import copy
import json
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
pytestmark = [pytest.mark.slow]
SNAPSHOT_S = 595.0


class Lights:
    """A tap on the EICAS bus: the onsets of the master WARNING and CAUTION lights."""

    def __init__(self, wiring):
        self.spec = wiring.labels.get("eicas", "eicas_status")
        self.frame_s = wiring.base_frame_ns / 1e9
        self.onsets = {"master_warning": [], "master_caution": []}
        self._on = {k: False for k in self.onsets}

    def __call__(self, msg) -> None:
        from avionics_bus.a429 import label_of

        if msg.is_channel or msg.source != "eicas":
            return
        for w in msg.payload:
            if label_of(w) != self.spec.label:
                continue
            value, status = self.spec.decode(w)
            if status != 0:
                continue
            for k in self.onsets:
                on = bool(value.get(k))
                if on and not self._on[k]:
                    self.onsets[k].append(msg.frame * self.frame_s)
                self._on[k] = on


class Flight:
    def __init__(self, engine, plant, observer, lights):
        self.engine, self.plant, self.observer, self.lights = engine, plant, observer, lights

    def copy(self) -> "Flight":
        from navdata import get_database

        db = get_database()
        wiring = self.engine.wiring
        memo = {id(db): db, id(wiring): wiring, id(wiring.labels): wiring.labels}
        return copy.deepcopy(self, memo)

    def fail(self, spec: str) -> None:
        from avionics_bus.failures import parse_fault

        f = parse_fault(spec)
        runner = self.engine.runners.get(f.unit)
        if runner is not None:
            runner.inject(f)
        else:
            self.engine.plant.failures.add(f)

    def run_to(self, t_s: float, until=None) -> None:
        frames = round(t_s * 1e9 / self.engine.wiring.base_frame_ns) - self.engine.frame
        self.engine.run_frames(frames, until)

    @property
    def eicas(self) -> list:
        return self.observer.obs.eicas

    def first(self, text: str):
        return next(((t, lv) for t, tx, lv in self.eicas if tx == text), None)

    def alert(self, text: str) -> dict | None:
        return next((a for a in self.plant.summary()["alerts"] if a["text"] == text), None)


@pytest.fixture(scope="module")
def airborne():
    from avionics_cli.fasttime import build_engine
    from avionics_cli.flight import FlyOptions, prepare
    from avionics_cli.scenarios import Observer

    opts = FlyOptions(engine="fasttime", quiet=True)
    wiring, _, _ = prepare(opts)
    observer, lights = Observer(wiring), Lights(wiring)
    engine, plant = build_engine(opts, wiring, [], taps=[observer, lights])
    fl = Flight(engine, plant, observer, lights)
    fl.run_to(SNAPSHOT_S)
    assert plant.phase in ("climb", "cruise") and fl.plant.summary()["alerts"] == [], "nominal so far"
    return fl


def fly_on(airborne, faults, until_s, until=None):
    fl = airborne.copy()
    for spec in faults:
        fl.fail(spec)
    fl.run_to(until_s, until and (lambda: until(fl)))
    print("\n", faults, [(round(t, 2), tx, lv) for t, tx, lv in fl.eicas],
          [(a["text"], a["level"], a["time_s"], a["end_s"]) for a in fl.plant.summary()["alerts"]])
    return fl


@pytest.fixture(scope="module")
def fire(airborne):
    return fly_on(airborne, ["eec_3:fire@700s"], 760.0)


def test_engine_fire_warning_and_master_warning_within_1_s(fire):
    t, level = fire.first("FIRE ENG 3")
    assert level == "WARNING" and 700.0 <= t <= 701.0
    assert any(700.0 <= x <= 701.0 for x in fire.lights.onsets["master_warning"])
    a = fire.alert("FIRE ENG 3")
    assert a["level"] == "WARNING" and 700.0 <= a["time_s"] <= 701.0 and a["phase"] == "cruise"
    assert a["at"] == "0:11:40"


def test_the_crews_fire_drill_shuts_the_engine_down_and_it_flies_on_three(fire):
    from flight_model.crew import ENGINE_DRILL_S

    a = fire.alert("FIRE ENG 3")
    assert a["end_s"] == pytest.approx(700.0 + ENGINE_DRILL_S["FIRE_ENG_{n}"], abs=1.0), "the bottle put it out"
    assert fire.plant.crew.fuel_cutoff == {3}
    assert [fire.plant.engine_out.state[i] for i in range(4)] == ["running", "running", "off", "running"]
    shutdown = fire.alert(">ENG 3 SHUTDOWN")
    assert shutdown["level"] == "CAUTION" and shutdown["time_s"] > a["time_s"]
    texts = [x["text"] for x in fire.plant.summary()["alerts"]]
    assert ">AUTOPILOT DISC" not in texts and fire.plant.flown_by == "fcc"
    s = fire.plant.state
    assert abs(s.v_down_m_s) < 5.0 and s.cas_m_s > 230 * 0.514444, "level at its speed on three engines"


def test_pitot_blockage_gives_the_air_data_disagreement_caution(airborne):
    """In the cruise the blocked pitot reads right (CAS held); from the top of descent
    (about 800 s) its CAS acts as an altimeter and falls away from the other two."""
    fl = fly_on(airborne, ["adc_2:pitot_blockage@600s"], 1000.0, until=lambda f: f.first("IAS DISAGREE"))
    t, level = fl.first("IAS DISAGREE")
    assert level == "CAUTION" and 600.0 < t <= 1000.0
    a = fl.alert("IAS DISAGREE")
    assert a["level"] == "CAUTION" and a["time_s"] == pytest.approx(t, abs=0.2)
    assert ">AUTOPILOT DISC" not in [x["text"] for x in fl.plant.summary()["alerts"]]


def test_a_silent_irs_is_its_message(airborne):
    fl = fly_on(airborne, ["irs_l:silent@600s"], 615.0)
    t, level = fl.first("IRS L")
    assert level == "ADVISORY" and 602.0 <= t <= 604.0, "2 s confirmation, then the page"
    assert fl.alert("IRS L")["level"] == "ADVISORY"


def test_a_hard_over_fcc_is_its_channel_message_and_no_autopilot_disconnect(airborne):
    fl = fly_on(airborne, ["fcc_c:hardover@600s:axis=pitch"], 640.0)
    t, level = fl.first("FCC C ISOLATED")
    assert level == "ADVISORY" and 600.0 < t <= 602.0
    texts = [x["text"] for x in fl.plant.summary()["alerts"]]
    assert "FCC C ISOLATED" in texts and ">AUTOPILOT DISC" not in texts
    assert fl.first(">AUTOPILOT DISC") is None and fl.plant.flown_by == "fcc"


def test_an_egt_overtemperature_is_its_caution_and_the_crew_cuts_the_engine_off(airborne):
    from flight_model.crew import ENGINE_DRILL_S

    fl = fly_on(airborne, ["eec_4:egt_overtemp@600s"], 650.0)
    a = fl.alert("ENG 4 EGT")
    assert a is not None and a["level"] == "CAUTION" and 600.0 < a["time_s"] < 610.0
    assert any(600.0 < x < 610.0 for x in fl.lights.onsets["master_caution"])
    assert a["end_s"] == pytest.approx(a["time_s"] + ENGINE_DRILL_S["ENG_{n}_EGT"], abs=3.0)
    assert fl.plant.crew.fuel_cutoff == {4} and fl.alert(">ENG 4 SHUTDOWN") is not None


# ---------------------------------------------------------------- whole flights
def fly(tmp_path_factory, name, *args):
    summary = tmp_path_factory.mktemp(name) / "summary.json"
    r = subprocess.run([str(ROOT / "avionics"), "fly", "--quiet", "--engine", "fasttime", "--summary-json",
                        str(summary), *args], capture_output=True, text=True, timeout=1800, cwd=ROOT)
    assert r.returncode == 0, r.stdout + r.stderr
    s = json.loads(summary.read_text())
    print("\n", name, json.dumps({k: s.get(k) for k in ("total_time_s", "touchdown", "alerts", "normal_alerts")}))
    return s


def test_an_oil_leak_shows_quantity_then_pressure_the_crew_cuts_off_and_lands_on_three(tmp_path_factory):
    s = fly(tmp_path_factory, "oil-leak", "--seed", "3", "--fault", "eec_2:oil_leak@400s:rate_qt_per_min=2",
            "--fault", "eec_3:n1_sensor@1200s")
    by_text = {a["text"]: a for a in s["alerts"]}
    qty, press, cut = by_text["ENG 2 OIL QTY"], by_text["ENG 2 OIL PRESS"], by_text[">ENG 2 SHUTDOWN"]
    assert qty["level"] == "ADVISORY" and press["level"] == "ADVISORY" and cut["level"] == "CAUTION"
    assert 400.0 + 6 * 60 < qty["time_s"] < press["time_s"] < cut["time_s"], "over minutes, quantity first"
    n1 = by_text[">ENG 3 N1 IND"]
    assert n1["level"] == "ADVISORY" and 1200.0 < n1["time_s"] < 1204.0
    assert not {"WARNING"} & {a["level"] for a in s["alerts"]}
    assert s["completed"] and [x["by"] for x in s["flown_by"]] == ["fcc"]
    td = s["touchdown"]
    assert td["runway"] == "WMKK 32L" and 200.0 <= td["distance_past_threshold_m"] <= 800.0
    assert abs(td["lateral_offset_m"]) < 5.0 and td["sink_rate_ft_s"] < 4.0


@pytest.mark.xfail(strict=True, reason="known gap (issue 13): the A343's planned 9.6 t is loaded outer tanks first "
                   "(a343.yaml fuel_system.loading), leaving each inner tank about 1.1 t, under the FCMC's FUEL QTY "
                   "LOW threshold (1,640 kg): a CAUTION in the climb of a nominal flight")
def test_a_nominal_a340_flight_has_no_warning_or_caution_take_off_to_stop(tmp_path_factory):
    s = fly(tmp_path_factory, "a343-nominal", "--aircraft", "a343", "--seed", "2")
    assert s["completed"]
    assert [a for a in s["alerts"] if a["level"] in ("WARNING", "CAUTION")] == []
    assert [(a["text"], a["phase"]) for a in s["normal_alerts"]] == [(">AUTOPILOT DISC", "rollout")]


@pytest.mark.system
def test_a_killed_irs_on_the_ros_graph_is_its_message(tmp_path):
    summary = tmp_path / "summary.json"
    r = subprocess.run([str(ROOT / "avionics"), "fly", "--quiet", "--speed", "max", "--duration", "25s",
                        "--fault", "irs_l:kill@10s", "--summary-json", str(summary)],
                       capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert r.returncode == 0, r.stdout + r.stderr
    s = json.loads(summary.read_text())
    a = next(a for a in s["alerts"] if a["text"] == "IRS L")
    assert a["level"] == "ADVISORY" and 12.0 <= a["time_s"] <= 16.0, a
