"""Whole flights in fast time (``./avionics fly --engine fasttime``: the same words as the
ROS graph, see test_flight_graph.py), B744 WSSS 02C -> WMKK 32L, seed 1.

* The demo, flown by the three FCCs on the real IRS, ADC and FMC cores, gate to stop:
  touchdown 300-600 m past the threshold within 3 m of the centreline at under 3 ft/s;
  the phases (from the FMC's status word and the FCCs' FMA) in order; no crew-flown
  time; no alert on the EICAS page (the crew's own autopilot disconnect after the roll-out
  is a normal one).
* A second FCC failure (``fcc_c`` pitch hardover at 600 s, isolated; ``fcc_l`` silent at
  700 s: redundancy lost, the autopilot disconnects): the crew takes over, flies the rest
  of the flight plan by hand and lands on the destination runway; the distance flown stays
  near the route's (it doubled when the crew turned back towards the departure).
* A flight cut short by ``--duration`` is not completed.
* The FMC's predicted trip fuel against the fuel burned: the demo; the demo with engines that
  burn 3 % more than the book (the plant's ``--fuel-flow-factor``), predicted without and
  with the PERF FACTOR entered.
"""
import json
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
pytestmark = [pytest.mark.system, pytest.mark.slow]
PERF_FACTOR = 1.03          # the plant's engines burn 3 % more than the book (--fuel-flow-factor)
DEMO_PHASES = ["preflight", "takeoff", "climb", "cruise", "descent", "approach", "flare", "rollout", "stopped"]


def refuse(name):
    raise ValueError(f"{name} in the summary JSON")


def fly(tmp_path_factory, name, *args):
    summary = tmp_path_factory.mktemp(name) / "summary.json"
    r = subprocess.run([str(ROOT / "avionics"), "fly", "--quiet", "--engine", "fasttime", "--summary-json",
                        str(summary), *args], capture_output=True, text=True, timeout=1800, cwd=ROOT)
    s = json.loads(summary.read_text(), parse_constant=refuse)     # strict JSON: no NaN
    print("\n", name, json.dumps({k: s.get(k) for k in ("total_time_s", "trip_fuel_kg", "distance_nm", "touchdown",
                                                         "flown_by", "alerts", "normal_alerts", "speedup")}))
    return r, s


@pytest.fixture(scope="module")
def demo(flown):
    """The demo as ``make demo`` flies it (shared with every test that flies it: conftest's ``flown``)."""
    return flown().check().summary


@pytest.fixture(scope="module")
def perf_factor(flown):
    f = flown("--fuel-flow-factor", str(PERF_FACTOR))
    assert f.returncode == 0 and f.summary["completed"], f.stdout + f.stderr
    return f.summary


@pytest.fixture(scope="module")
def second_failure(flown):
    f = flown("--fault", "fcc_c:hardover@600s:axis=pitch", "--fault", "fcc_l:silent@700s")
    return f, f.summary


def test_the_fccs_fly_the_demo_from_take_off_to_the_stop(demo):
    assert demo["completed"]
    assert [x["by"] for x in demo["flown_by"]] == ["fcc"], "no crew-flown time in a nominal flight"
    assert demo["flown_by"][0]["from_s"] < 1.0 and demo["flown_by"][0]["to_s"] == pytest.approx(
        demo["total_time_s"], abs=0.1)
    assert [p["phase"] for p in demo["phases"]] == DEMO_PHASES
    assert all(p["time_s"] > 0 for p in demo["phases"][:-1])


def test_the_autoland_touches_down_in_the_zone_on_the_centreline(demo):
    td = demo["touchdown"]
    assert td["runway"] == "WMKK 32L"
    assert 300.0 <= td["distance_past_threshold_m"] <= 600.0
    assert abs(td["lateral_offset_m"]) < 3.0
    assert 0.0 < td["sink_rate_ft_s"] < 3.0


def test_no_alert_in_the_nominal_flight_and_the_crews_disconnect_is_normal(demo):
    assert demo["alerts"] == []
    normal = demo["normal_alerts"]
    assert [(a["text"], a["level"], a["phase"], a["normal"]) for a in normal] == [
        (">AUTOPILOT DISC", "WARNING", "rollout", True)]
    rollout_start = sum(p["time_s"] for p in demo["phases"][:DEMO_PHASES.index("rollout")])
    assert normal[0]["time_s"] >= rollout_start, "the autopilot stayed engaged until the roll-out"


def fmc_prediction(summary, fuel_flow_factor=1.0):
    """The FMC's trajectory prediction (its performance page) for the loading the flight had,
    with the PERF FACTOR for fuel flow the crew entered."""
    from avionics_common.aircraft import FT, load_aircraft
    from fmc_node.performance import predict
    from navdata import parse_route

    load = summary["loading"]
    perf = load_aircraft(summary["aircraft"]).with_perf_factors(1.0, fuel_flow_factor)
    return predict(parse_route(summary["route"]), perf, cruise_altitude_m=load["cruise_altitude_ft"] * FT,
                   cost_index_kg_min=load["cost_index"], zero_fuel_mass_kg=load["zfw_kg"], fuel_kg=load["fuel_kg"])


def prediction_error(summary, fuel_flow_factor=1.0):
    pred = fmc_prediction(summary, fuel_flow_factor)
    burned = summary["touchdown"]["fuel_used_kg"]
    error = (pred.trip_fuel_kg - burned) / burned
    print(f"\npredicted trip fuel {pred.trip_fuel_kg:.0f} kg (PERF FACTOR {fuel_flow_factor}), burned to "
          f"touchdown {burned:.0f} kg ({error:+.2%})")
    return error


def test_the_fmc_predicted_the_fuel_the_flight_burned(demo):
    """The FMC's prediction against what the plant burned from the gate to touchdown: within
    1 % on this 160 nm flight. The FMC models the approach as the crew flies it (clean to the
    minimum manoeuvre speed, the gear where the glideslope comes alive, the landing flap on
    the glide path); with the flaps out from 11 nm it predicted 2.2 % too much."""
    assert abs(prediction_error(demo)) < 0.01


def test_a_perf_factor_the_fmc_is_not_told_shows_in_the_fuel_and_entered_it_is_predicted(perf_factor):
    """Engines burning 3 % more than the book: the FMC without the PERF FACTOR predicts about
    3 % less than the flight burns; with the factor entered, within 1 %."""
    assert -0.04 < prediction_error(perf_factor) < -0.02
    assert abs(prediction_error(perf_factor, PERF_FACTOR)) < 0.01


def test_after_a_second_fcc_failure_the_crew_flies_the_plan_to_the_destination(demo, second_failure):
    r, s = second_failure
    assert r.returncode == 0 and s["completed"], r.stdout + r.stderr
    # the FCCs fly to the second failure, the crew from there to the stop
    flown = s["flown_by"]
    assert [x["by"] for x in flown] == ["fcc", "crew"]
    assert 700.0 < flown[1]["from_s"] < 702.0 and flown[1]["to_s"] == pytest.approx(s["total_time_s"], abs=0.1)
    texts = [(a["text"], a["level"]) for a in s["alerts"]]
    assert texts[:4] == [("FCC C ISOLATED", "ADVISORY"), (">AUTOPILOT DISC", "WARNING"), (">AUTOTHROT DISC", "CAUTION"),
                         ("FCC L FAIL", "ADVISORY")], "the EICAS page, in the order the messages came up"
    assert 600.0 < s["alerts"][0]["time_s"] < 601.0 and 700.0 < s["alerts"][1]["time_s"] < 701.0
    assert not any(a.get("normal") for a in s["alerts"])
    # on to the destination along the plan: the distance near the route's, landed on the runway
    assert s["distance_nm"] == pytest.approx(demo["distance_nm"], rel=0.05)
    td = s["touchdown"]
    assert td["runway"] == "WMKK 32L" and td["distance_past_threshold_m"] is not None
    assert 0.0 <= td["distance_past_threshold_m"] <= 1500.0 and abs(td["lateral_offset_m"]) < 10.0
    assert td["sink_rate_ft_s"] < 6.0
    # the phases are still the avionics' (the FMC flies on), without the FMA's flare
    names = [p["phase"] for p in s["phases"]]
    assert names[:6] == DEMO_PHASES[:6] and names[-2:] == ["rollout", "stopped"]


def test_a_flight_cut_short_by_the_duration_is_not_completed(tmp_path_factory):
    r, s = fly(tmp_path_factory, "short", "--duration", "60s")
    assert r.returncode == 0, r.stdout + r.stderr          # flown as far as asked
    assert s["completed"] is False and s["stopped_by"] == "--duration"
    assert [x["by"] for x in s["flown_by"]] == ["fcc"] and s["phases"][0]["phase"] == "preflight"
