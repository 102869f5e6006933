"""``./avionics predict`` (fmc_node.predict_cli): the flight-log table, --json, --csv, and every bad entry
with its message and exit code 2.

The comparison figures are the Python API's own results (fmc_node.performance.predict with the same
entries): the CLI must print and write exactly what the performance function computed; the limits
in the error messages come from the aircraft file (ros2_ws/aircraft/b744.yaml: MTOW 396,893 kg,
MZFW 246,074 kg, usable fuel 216,840 L x 0.785 kg/L = 170,219 kg, ceiling 45,100 ft).
"""
import argparse
import csv
import json
import os
import subprocess
import sys

import pytest

from fmc_node import predict_cli
from fmc_node.performance import predict
from navdata import parse_route

FT = 0.3048
KT = 1852.0 / 3600.0
BRIEF = ["--aircraft", "b744", "--route", "WSSS DCT VHHH", "--ci", "80", "--fl", "350", "--tow", "300000"]


def parser():
    p = argparse.ArgumentParser(prog="avionics predict")
    predict_cli.add_arguments(p)
    return p


def call(argv, capsys):
    rc = predict_cli.run(parser().parse_args(argv))
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.fixture(scope="module")
def api():
    return predict(parse_route("WSSS DCT VHHH"), "b744", cruise_altitude_m=35000 * FT, cost_index_kg_min=80.0,
                   takeoff_mass_kg=300000.0)


def test_brief_command_prints_the_flight_log(capsys, api):
    rc, out, err = call(BRIEF, capsys)
    assert rc == 0 and err == ""
    lines = out.splitlines()
    assert lines[0].startswith("FMC PREDICTION  B744")
    header = next(i for i, ln in enumerate(lines) if ln.startswith("WPT"))
    for col in ("CRS", "LEG", "DIST", "ALT", "CAS", "MACH", "GS", "ETA", "FUEL", "GW"):
        assert col in lines[header]
    body = lines[header + 2: header + 2 + len(api.points)]
    assert [ln[:10].strip() for ln in body] == [p.ident for p in api.points]
    # the T/C line: distance, altitude and fuel as computed by the API
    tc = next(ln for ln in body if ln.startswith("(T/C)")).split()
    assert int(tc[3]) == round(api.top_of_climb.distance_m / 1852.0)
    assert int(tc[4]) == round(api.top_of_climb.pressure_altitude_m / FT)
    assert int(tc[-2]) == round(api.top_of_climb.fuel_remaining_kg)
    trip = next(ln for ln in lines if ln.startswith("TRIP"))
    assert f"{api.trip_fuel_kg:,.0f} kg" in trip and "1,380 nm" in trip
    assert any(ln.startswith("RESERVES") for ln in lines)
    assert "30 min holding" in out and "5 % contingency" in out
    assert "CI 80 kg/min" in out and "TOW - MZFW" in out


def test_json_to_stdout(capsys, api):
    rc, out, err = call(BRIEF + ["--json"], capsys)
    assert rc == 0 and err == ""
    doc = json.loads(out)
    assert doc["trip_fuel_kg"] == pytest.approx(api.trip_fuel_kg)
    assert doc["trip_time_s"] == pytest.approx(api.trip_time_s)
    assert doc["reserves"]["total_kg"] == pytest.approx(api.reserves.total_kg)
    assert [p["ident"] for p in doc["points"]] == [p.ident for p in api.points]
    assert doc["top_of_descent"]["distance_m"] == pytest.approx(api.top_of_descent.distance_m)
    assert doc["speeds"]["cruise_mach"] == api.speeds.cruise_mach
    assert doc["cruise_flight_level"] == 350


def test_csv_file(tmp_path, capsys, api):
    path = tmp_path / "log.csv"
    rc, out, err = call(BRIEF + ["--csv", str(path)], capsys)
    assert rc == 0 and err == "" and f"wrote {path}" in out
    rows = list(csv.DictReader(path.open()))
    assert tuple(rows[0].keys()) == predict_cli.CSV_COLUMNS
    assert [r["ident"] for r in rows] == [p.ident for p in api.points]
    last = rows[-1]
    assert float(last["fuel_remaining_kg"]) == pytest.approx(api.points[-1].fuel_remaining_kg, abs=0.5)
    assert float(last["distance_nm"]) == pytest.approx(api.trip_distance_m / 1852.0, abs=0.05)
    assert last["elapsed_hms"].count(":") == 2


def test_zfw_fuel_wind_isa(capsys):
    rc, out, err = call(["--route", "WSSS DCT VHHH", "--fl", "370", "--zfw", "230000", "--fuel", "50000", "--allow-fuel-shortage",
                         "--wind", "045/60", "--isa-dev", "10", "--json"], capsys)
    assert rc == 0, err
    doc = json.loads(out)
    assert doc["takeoff_mass_kg"] == pytest.approx(280000.0)
    assert doc["zero_fuel_mass_kg"] == pytest.approx(230000.0)
    assert doc["isa_deviation_k"] == 10.0 and doc["wind"] == "045/60 kt"
    assert doc["points"][1]["wind_speed_m_s"] == pytest.approx(60 * KT)
    assert doc["air_distance_m"] > doc["trip_distance_m"]   # a headwind component on a 024-deg course


def test_selected_mach_and_step_climb(capsys):
    rc, out, err = call(["--route", "WSSS DCT VHHH", "--fl", "330", "--tow", "300000", "--mach", "0.84", "--json"],
                        capsys)
    assert rc == 0 and json.loads(out)["speeds"]["cruise_mach"] == 0.84, err
    rc, out, err = call(["--route", "WSSS DCT EGLL", "--fl", "290", "--tow", "390000", "--fuel", "169000", "--allow-fuel-shortage",
                         "--step-climb", "2000", "--json"], capsys)
    assert rc == 0, err
    doc = json.loads(out)
    assert doc["top_of_descent"]["pressure_altitude_m"] > 29000 * FT


@pytest.mark.parametrize("argv, words", [
    (["--route", "WSSS DCT XYZZY VHHH", "--fl", "350", "--tow", "300000"], ["unknown waypoint", "'XYZZY'"]),
    (["--route", "WSSS DCT DCT VHHH", "--fl", "350", "--tow", "300000"], ["malformed route", "DCT twice"]),
    (["--route", "WSSS", "--fl", "350", "--tow", "300000"], ["malformed route"]),
    (["--route", "WSSS DCT QQQQ", "--fl", "350", "--tow", "300000"], ["unknown airport", "QQQQ"]),
    (["--route", "WSSS/09X DCT VHHH", "--fl", "350", "--tow", "300000"], ["runway", "09X"]),
    (["--route", "WSSS DCT VHHH", "--fl", "460", "--tow", "300000"], ["above the b744 ceiling", "45,100 ft",
                                                                       "MAX ALT FL451"]),
    (["--route", "WSSS DCT VHHH", "--fl", "390", "--tow", "300000"], ["above the maximum altitude", "MAX ALT FL3"]),
    (["--route", "WSSS DCT VHHH", "--fl", "350", "--zfw", "250000", "--fuel", "40000"],
     ["zero-fuel mass 250000 kg is above the MZFW 246074 kg"]),
    (["--route", "WSSS DCT VHHH", "--fl", "350", "--tow", "400000"],
     ["take-off mass 400000 kg is above the MTOW 396893 kg"]),
    (["--route", "WSSS DCT VHHH", "--fl", "350", "--zfw", "200000", "--fuel", "180000"],
     ["fuel 180000 kg is above the usable capacity 169200 kg"]),
    (["--route", "WSSS DCT VHHH", "--fl", "350"], ["give --tow"]),
    (["--route", "WSSS DCT VHHH", "--fl", "350", "--tow", "300000", "--aircraft", "b777"],
     ["unknown aircraft type 'b777'"]),
    (["--route", "WSSS DCT VHHH", "--fl", "350", "--tow", "300000", "--zfw", "240000", "--fuel", "50000"],
     ["not ZFW"]),
])
def test_bad_input_message_and_exit_code_2(capsys, argv, words):
    rc, out, err = call(argv, capsys)
    assert rc == 2
    assert out == ""
    assert err.startswith("avionics predict: error: ")
    for w in words:
        assert w in err, err


@pytest.mark.parametrize("argv, words", [
    (["--route", "WSSS DCT VHHH", "--fl", "350", "--tow", "300000", "--wind", "27050"], "DIR/SPEED"),
    (["--route", "WSSS DCT VHHH", "--fl", "350", "--tow", "300000", "--wind", "400/50"], "direction"),
    (["--route", "WSSS DCT VHHH", "--fl", "abc", "--tow", "300000"], "not a flight level"),
    (["--route", "WSSS DCT VHHH", "--fl", "350", "--tow", "-5"], "non-negative"),
    (["--route", "WSSS DCT VHHH", "--fl", "350", "--tow", "300000", "--ci", "2000"], "0..999"),
    (["--route", "WSSS DCT VHHH", "--fl", "350", "--tow", "300000", "--isa-dev", "hot"], "temperature deviation"),
    (["--fl", "350", "--tow", "300000"], "--route"),
])
def test_malformed_option_values_are_argparse_errors(capsys, argv, words):
    with pytest.raises(SystemExit) as exc:
        parser().parse_args(argv)
    assert exc.value.code == 2
    assert words in capsys.readouterr().err


def test_unwritable_csv_path(capsys, tmp_path):
    rc, out, err = call(BRIEF + ["--csv", str(tmp_path / "no" / "such" / "dir.csv")], capsys)
    assert rc == 2 and out == "" and "cannot write" in err


def test_standalone_entry_exit_codes():
    """The module as a process (what ./avionics predict will run): 0 and 2."""
    env = dict(os.environ)
    ok = subprocess.run([sys.executable, "-m", "fmc_node.predict_cli", *BRIEF, "--json"], capture_output=True,
                        text=True, env=env, timeout=300)
    assert ok.returncode == 0, ok.stderr
    assert json.loads(ok.stdout)["aircraft"] == "b744"
    bad = subprocess.run([sys.executable, "-m", "fmc_node.predict_cli", "--route", "WSSS DCT VHHH", "--fl", "460",
                          "--tow", "300000"], capture_output=True, text=True, env=env, timeout=300)
    assert bad.returncode == 2 and "ceiling" in bad.stderr


# ---------------------------------------------------------------- what a new user found (issue 9.4)
def test_the_optimum_altitude_is_the_aircraft_s_not_the_maximum(capsys):
    """Light: the optimum lies below the maximum; heavy: above it, and the table says that
    the weight limits the level (before, OPT was clamped to MAX: FL317/317)."""
    from avionics_common.aircraft import load_aircraft
    from fmc_node.performance import maximum_altitude, optimum_altitude

    perf = load_aircraft("b744")
    light = optimum_altitude(perf, 220_000.0, 80.0)
    assert light < perf.limits.max_operating_altitude - 1000.0 * FT
    heavy = predict(parse_route("WSSS DCT VHHH"), "b744", cruise_altitude_m=31000 * FT, cost_index_kg_min=80.0,
                    takeoff_mass_kg=380_000.0)
    assert heavy.optimum_altitude_m > heavy.maximum_altitude.altitude_m + 100.0
    assert maximum_altitude(perf, 220_000.0, 0.82).altitude_m > light
    rc, out, _ = call(["--aircraft", "b744", "--route", "WSSS DCT VHHH", "--fl", "310", "--tow", "380000"], capsys)
    assert rc == 0 and "above MAX: the weight limits the level" in out


@pytest.mark.parametrize("wind,runway", [("270/60", "RW27"), ("090/60", "RW09")])
def test_the_departure_runway_is_into_the_wind(capsys, wind, runway):
    rc, out, _ = call(["--aircraft", "b744", "--route", "EGLL KJFK", "--fl", "320", "--tow", "340000",
                       "--wind", wind], capsys)
    assert rc == 0
    assert out.splitlines()[1].split()[0].startswith(runway), out.splitlines()[1]


def test_an_airbus_shows_no_boeing_cost_index(capsys):
    rc, out, _ = call(["--aircraft", "a343", "--route", "WSSS DCT WMKK", "--fl", "240", "--tow", "200000"], capsys)
    assert rc == 0 and "CI 80 kg/min" in out and "Boeing CI" not in out
    rc, out, _ = call(BRIEF, capsys)
    assert "Boeing CI 106" in out


def test_a_fuel_shortage_exits_2_whether_fuel_or_tow_is_given(capsys):
    rc, _, err = call(["--aircraft", "b744", "--route", "WSSS DCT VHHH", "--fl", "350", "--zfw", "230000",
                       "--fuel", "30000"], capsys)
    assert rc == 2 and "short by" in err and "cannot reach the destination" in err
    rc, out, _ = call(["--aircraft", "b744", "--route", "WSSS DCT VHHH", "--fl", "350", "--zfw", "230000",
                       "--fuel", "30000", "--allow-fuel-shortage"], capsys)
    assert rc == 0 and "INSUFFICIENT FUEL" in out
