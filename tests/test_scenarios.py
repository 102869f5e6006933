"""Fault scenarios as tests (``ros2_ws/scenarios/*.yaml``).

Every file of the library is loaded and checked; the ones tagged ``quick`` are flown
(slow: whole short flights in fast time) and must pass, so ``make test`` runs them.
Bad files are refused with the file, the line and the reason; the JUnit XML the runner
writes is read back with junitparser (a standard JUnit reader); the same scenarios give
the same results in this process, on a process pool and on a Dask LocalCluster.
"""
from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from avionics_cli import scenarios
from avionics_cli.scenarios import Result, ScenarioError, junit_xml, load, run_many, run_scenario

ROOT = Path(__file__).resolve().parents[1]
LIBRARY = sorted((ROOT / "ros2_ws" / "scenarios").glob("*.yaml"))
QUICK = [p for p in LIBRARY if "quick" in load(p).tags]


def test_the_library_covers_several_units_and_failure_classes():
    units = {f.split(":")[0] for p in LIBRARY for f in load(p).faults}
    assert len(LIBRARY) >= 12 and len(units) >= 10, sorted(units)
    assert QUICK, "no scenario is tagged quick: make test would fly none"


@pytest.mark.parametrize("path", LIBRARY, ids=[p.stem for p in LIBRARY])
def test_every_library_scenario_loads(path):
    sc = load(path)
    assert sc.expect, f"{path.name} expects nothing"
    assert sc.name and "duration" in sc.flight or "completed" in {e.kind for e in sc.expect}


@pytest.mark.slow
@pytest.mark.parametrize("path", QUICK, ids=[p.stem for p in QUICK])
def test_quick_scenarios_pass(path):
    r = run_scenario(str(path))
    assert not r.error, r.error
    failed = [f"{w}: {why}" for ok, w, why in r.checks if not ok]
    assert r.passed and not failed, failed


# ---------------------------------------------------------------- refused files
def write(tmp_path: Path, text: str, name: str = "bad.yaml") -> Path:
    p = tmp_path / name
    p.write_text(textwrap.dedent(text).lstrip())
    return p


BASE = """\
name: test
flight: {aircraft: b744, route: WSSS/02C WMKK/32L, seed: 1, duration: 20s}
"""


@pytest.mark.parametrize("body,line,reason", [
    ("faults:\n  - adc_9:pitot_blockage@10s\nexpect:\n  - completed: false\n", 3, "adc_9"),
    ("faults:\n  - adc_2:pitot_blockage@ten\nexpect:\n  - completed: false\n", 4, "ten"),
    ("faults:\n  - adc_2:warp_drive@10s\nexpect:\n  - completed: false\n", 3, "warp_drive"),
    ("expect:\n  - completed: false\n  - eicas_shows: {message: FIRE ENG 3}\n", 5, "unknown expectation 'eicas_shows'"),
    ("expect:\n  - eicas: {message: FIRE ENG 3, within: soon}\n", 4, "soon"),
    ("expect:\n  - eicas: {message: FIRE ENG 3, level: LOUD}\n", 4, "level 'LOUD'"),
    ("expect:\n  - gpws: {aural: WHOOP WHOOP}\n", 4, "WHOOP WHOOP"),
    ("expect:\n  - isolated: {unit: fcc_c, after: fcc_c:hardover}\n", 4, "names no fault"),
    ("expect:\n  - max_altitude_ft: high\n", 4, "takes a number"),
    ("colour: red\nexpect:\n  - completed: false\n", 3, "unknown key 'colour'"),
    ("tags: Quick\nexpect:\n  - completed: false\n", 3, "tags"),
])
def test_a_bad_scenario_is_refused_with_file_line_and_reason(tmp_path, body, line, reason):
    p = write(tmp_path, BASE + body)
    with pytest.raises(ScenarioError) as exc:
        load(p)
    assert str(exc.value).startswith(f"{p}:{line}:"), str(exc.value)
    assert reason in str(exc.value)


def test_a_bad_flight_key_and_a_bad_duration_name_their_line(tmp_path):
    p = write(tmp_path, "name: t\nflight:\n  aircraft: b744\n  duration: ten\nexpect:\n  - completed: false\n")
    with pytest.raises(ScenarioError, match=rf"^{p}:4: .*ten"):
        load(p)
    p = write(tmp_path, "name: t\nflight:\n  aircraft: b744\n  airplane: a380\nexpect:\n  - completed: false\n")
    with pytest.raises(ScenarioError, match=rf"^{p}:4: unknown flight key 'airplane'"):
        load(p)


def test_not_yaml_and_not_a_mapping_are_refused(tmp_path):
    with pytest.raises(ScenarioError, match=r":2: not valid YAML"):
        load(write(tmp_path, "name: t\nflight: a: b\n"))
    with pytest.raises(ScenarioError, match=r":1: a scenario is a mapping"):
        load(write(tmp_path, "- just\n- a list\n"))


# ---------------------------------------------------------------- JUnit XML
def test_junit_xml_reads_back_with_a_standard_junit_reader(tmp_path):
    from junitparser import Error, Failure, JUnitXml

    results = [
        Result("a/fire.yaml", "engine fire", True, [(True, "eicas: FIRE ENG 3", "at 0:11:40")], {}, 12.5),
        Result("a/hardover.yaml", "FCC hard-over", False,
               [(True, "isolated: fcc_c", "at 0:10:00"), (False, "no_autopilot_disconnect: true", "at 0:10:02 <&>")],
               {}, 20.25),
        Result("a/broken.yaml", "broken", False, [], {}, 0.0, error="a/broken.yaml:3: unknown unit 'adc_9'"),
    ]
    path = tmp_path / "results.xml"
    path.write_text(junit_xml(results))
    xml = JUnitXml.fromfile(str(path))
    suites = list(xml) if xml._tag == "testsuites" else [xml]
    suite = suites[0]
    assert (suite.tests, suite.failures, suite.errors) == (3, 1, 1)
    assert suite.time == pytest.approx(32.75)
    cases = {c.name: c for c in suite}
    assert set(cases) == {"engine fire", "FCC hard-over", "broken"}
    assert cases["engine fire"].is_passed and cases["engine fire"].classname == "fire"
    (failure,) = cases["FCC hard-over"].result
    assert isinstance(failure, Failure) and "1 expectation(s) not met" in failure.message
    assert "no_autopilot_disconnect: true: at 0:10:02 <&>" in failure.text
    (error,) = cases["broken"].result
    assert isinstance(error, Error) and "unknown unit 'adc_9'" in error.message
    assert cases["FCC hard-over"].time == pytest.approx(20.25)


# ---------------------------------------------------------------- pool and Dask
TINY = """\
name: {name}
flight: {{aircraft: b744, route: WSSS/02C WMKK/32L, seed: {seed}, duration: 12s}}
faults:
  - adc_2:bad_ssm@5s
expect:
  - completed: false
  - max_altitude_ft: {limit}
"""


@pytest.fixture(scope="module")
def tiny_scenarios(tmp_path_factory) -> list[str]:
    d = tmp_path_factory.mktemp("tiny")
    paths = []
    for name, seed, limit in (("passes", 1, 500), ("fails", 2, -100)):
        p = d / f"{name}.yaml"
        p.write_text(TINY.format(name=name, seed=seed, limit=limit))
        paths.append(str(p))
    broken = d / "broken.yaml"
    broken.write_text(BASE + "faults:\n  - adc_9:total@5s\nexpect:\n  - completed: false\n")
    return paths + [str(broken)]


def outcome(results: list[Result]) -> list[tuple]:
    return [(Path(r.scenario).name, r.passed, r.checks, r.error) for r in results]


@pytest.fixture(scope="module")
def serial(tiny_scenarios) -> list[Result]:
    return run_many(tiny_scenarios, workers=1)


@pytest.mark.slow
def test_tiny_scenarios_in_this_process(serial):
    names = [(n, ok) for n, ok, _, _ in outcome(serial)]
    assert names == [("passes.yaml", True), ("fails.yaml", False), ("broken.yaml", False)]
    assert "highest" in serial[1].checks[1][2] and not serial[1].checks[1][0]
    assert "adc_9" in serial[2].error


@pytest.mark.slow
def test_a_process_pool_gives_the_same_results(tiny_scenarios, serial):
    assert outcome(run_many(tiny_scenarios, workers=2)) == outcome(serial)


@pytest.mark.slow
def test_a_dask_local_cluster_gives_the_same_results(tiny_scenarios, serial):
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        results = run_many(tiny_scenarios, dask_address=cluster.scheduler_address)
    assert outcome(results) == outcome(serial)


@pytest.mark.slow
def test_the_command_writes_junit_and_exits_non_zero_on_a_failure(tiny_scenarios, tmp_path):
    import io
    from types import SimpleNamespace

    from junitparser import JUnitXml

    out = io.StringIO()
    junit = tmp_path / "out.xml"
    code = scenarios.run(SimpleNamespace(files=tiny_scenarios[:2], scenario_command="run", workers=1, dask=None,
                                         junit=str(junit)), out=out)
    assert code == 1 and "1/2 scenarios passed" in out.getvalue()
    suite = JUnitXml.fromfile(str(junit))
    assert (suite.tests, suite.failures, suite.errors) == (2, 1, 0)


def test_the_weather_qnh_and_a_wrong_altimeter_setting_reach_the_plant_and_the_adcs(tmp_path):
    from adc_node.core import make_core
    from avionics_cli.flight import params_of

    p = write(tmp_path, "name: t\nflight: {duration: 10s, qnh: 980, altimeter_setting: 1013.25}\n"
                        "expect:\n  - completed: false\n")
    params = params_of(scenarios._options(load(p)))
    assert (params.qnh_hpa, params.altimeter_setting_hpa) == (980.0, 1013.25)
    assert make_core("adc_1", params).qnh_pa == pytest.approx(101325.0)
    from dataclasses import replace

    assert make_core("adc_1", replace(params, altimeter_setting_hpa=0.0)).qnh_pa == pytest.approx(98000.0)
    from avionics_ros.params import validate

    assert "altimeter_setting_hpa 500" in validate(replace(params, altimeter_setting_hpa=500.0))


def test_no_eicas_counts_a_failure_disconnect_but_not_the_crews_after_the_roll_out():
    from avionics_cli.scenarios import Expectation, Observations, evaluate

    summary = {"phases": [{"phase": "approach", "time_s": 100.0}, {"phase": "rollout", "time_s": 30.0}]}
    obs = Observations(eicas=[(120.0, ">AUTOPILOT DISC", "WARNING")])
    assert evaluate(Expectation("no_eicas", ["WARNING"], 1), obs, summary, {})[0]           # at 120 s: the crew's
    obs = Observations(eicas=[(99.0, ">AUTOPILOT DISC", "WARNING"), (120.0, "ENG 2 FAIL", "CAUTION")])
    ok, _, why = evaluate(Expectation("no_eicas", ["WARNING"], 1), obs, summary, {})
    assert not ok and ">AUTOPILOT DISC (WARNING) at 0:01:39" in why                          # before the roll-out
    ok, _, why = evaluate(Expectation("no_eicas", {"level": ["WARNING", "CAUTION"], "ignore": [">autopilot disc"]},
                                      1), obs, summary, {})
    assert not ok and why == "ENG 2 FAIL (CAUTION) at 0:02:00"


def test_terrain_in_a_scenario_is_checked_at_load_and_passed_to_the_flight(tmp_path):
    from avionics_cli.flight import params_of
    from avionics_common.terrain import spec_from_parameter

    p = write(tmp_path, "name: t\nflight:\n  duration: 10s\n  terrain: {peak: {lat_deg: 51.5, lon_deg: -1.0, "
                        "height_m: 900, radius_m: 4000}}\nexpect:\n  - completed: false\n")
    params = params_of(scenarios._options(load(p)))
    assert spec_from_parameter(params.terrain) == {"peak": {"lat_deg": 51.5, "lon_deg": -1.0, "height_m": 900,
                                                            "radius_m": 4000}}
    p = write(tmp_path, "name: t\nflight:\n  duration: 10s\n  terrain: {peak: {lat_deg: 51.5, lon_deg: -1.0, "
                        "height_m: 900}}\nexpect:\n  - completed: false\n")
    with pytest.raises(ScenarioError, match=rf"^{p}:4: terrain: features\[0\]\.peak\.radius_m: missing"):
        load(p)
