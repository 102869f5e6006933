"""The type files' fuel_system sections: loaded with the aircraft, the same tanks as
fuel.tanks, and a section that does not close refused with the file and the key."""
import re
from pathlib import Path

import pytest

from avionics_common.aircraft import AircraftDataError, aircraft_dir, load_aircraft
from avionics_common.fuel_layout import FuelCommands, load_type_layout


@pytest.mark.parametrize("t", ["b744", "a343"])
def test_the_type_files_carry_a_fuel_system_that_matches_fuel_tanks(t):
    perf = load_aircraft(t)
    lay = perf.fuel_layout
    assert lay is not None and lay.tank_names == tuple(x.name for x in perf.tanks)
    for a, b in zip(perf.tanks, lay.tanks):
        assert a.capacity_l == pytest.approx(b.capacity_m3 * 1000.0, abs=0.1)
        assert a.arm + lay.lemac_m == pytest.approx(b.arm_m, abs=0.01)
    assert load_type_layout(t) == lay


def edited(tmp_path, t, old, new):
    text = (aircraft_dir() / f"{t}.yaml").read_text()
    assert text.count(old) >= 1, old
    path = Path(tmp_path) / f"{t}.yaml"
    path.write_text(text.replace(old, new, 1))
    return path


def test_a_fuel_system_tank_capacity_other_than_fuel_tanks_is_refused(tmp_path):
    p = edited(tmp_path, "b744", "{name: main_1, capacity_l: 16549.8, arm_m: 42.03",
               "{name: main_1, capacity_l: 16600.0, arm_m: 42.03")
    with pytest.raises(AircraftDataError, match=r"b744.yaml.*fuel_system.*main_1.*capacity 16600 L differs"):
        load_aircraft(p)


def test_a_fuel_system_arm_other_than_fuel_tanks_is_refused(tmp_path):
    p = edited(tmp_path, "a343", "{name: trim, capacity_l: 6230, arm_m: 54.2", "{name: trim, capacity_l: 6230, arm_m: 55.2")
    with pytest.raises(AircraftDataError, match=r"trim.*arm 55.2 m aft of the datum"):
        load_aircraft(p)


def test_a_tank_outside_the_aircraft_is_refused_with_its_key(tmp_path):
    p = edited(tmp_path, "b744", "{name: stabilizer, capacity_l: 12491.9, arm_m: 62.53",
               "{name: stabilizer, capacity_l: 12491.9, arm_m: 92.53")
    with pytest.raises(AircraftDataError, match=re.escape("fuel_system.tanks[7].arm_m = 92.53: outside the aircraft")):
        load_aircraft(p)


def test_tanks_that_do_not_add_up_to_the_total_are_refused(tmp_path):
    p = edited(tmp_path, "a343", "  usable_capacity_l: 141500\n  datum", "  usable_capacity_l: 151500\n  datum")
    with pytest.raises(AircraftDataError, match=r"usable_capacity_l.*(more than 1 %|by more than 1 %)"):
        load_aircraft(p)


def test_an_unknown_key_in_the_fuel_system_is_refused(tmp_path):
    p = edited(tmp_path, "b744", "  pair_pressure_loss: 2.5\n", "  pair_pressure_loss: 2.5\n  pair_presure_loss: 2.5\n")
    with pytest.raises(AircraftDataError, match=r"fuel_system.pair_presure_loss: unknown key"):
        load_aircraft(p)


def test_commands_round_trip_through_the_masks():
    lay = load_type_layout("b744")
    c = FuelCommands.of(["ctr_l", "main_4_aft"], ["xfeed_1", "nozzle_r"])
    assert FuelCommands.from_masks(lay, *c.masks(lay)) == c
