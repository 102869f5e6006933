"""The plant's fuel system: the weight follows the tanks, the master FCMC's commands are
obeyed, an engine whose feed runs dry flames out, fuel faults are checked before the flight."""
import math

import pytest

from avionics_bus.failures import parse_fault
from avionics_bus.testbed import TestBed
from avionics_common.fuel_layout import FuelCommands
from avionics_ros.params import FlightParams
from flight_model.core import FUEL_STEP_FRAMES, check_fuel_faults, make_plant

RAD = math.pi / 180
ZFW = 219_100.0


def fcc(lever):
    def script(t):
        return {"pitch_attitude_command": 0.0, "roll_attitude_command": 0.0, "fcc_status": {"channel_valid": 1},
                **{f"thrust_lever_{i}": lever for i in range(1, 5)}}
    return script


def bed(fuel_kg, lever=0.9, extra=()):
    plant = make_plant(FlightParams(zfw_kg=ZFW, fuel_kg=fuel_kg, cruise_altitude_ft=24_000.0))
    b = TestBed().with_plant(plant).with_source("fcc_l", fcc(lever))
    for name, script in extra:
        b.with_source(name, script)
    return b, plant


def test_every_engine_flames_out_when_its_feed_runs_dry():
    b, plant = bed(400.0)                      # 100 kg a main tank: about 35 s at take-off thrust
    b.run(60.0)
    assert [f["engine"] for f in plant.flamed_out] == [1, 2, 3, 4]
    assert all(s == "flameout" for s in plant.engine_out.state)
    assert plant.fuel.fuel_kg < 1.0
    s = plant.summary()
    assert s["ended"] == "fuel exhaustion: all engines flamed out" and s["completed"] is False
    assert s["fuel"]["flameouts"][0]["tank"] == "main_1"


def test_with_fuel_in_the_tanks_no_engine_flames_out():
    b, plant = bed(15_200.0)
    b.run(60.0)
    assert plant.flamed_out == [] and all(s == "running" for s in plant.engine_out.state)
    assert plant.summary()["ended"] != "fuel exhaustion: all engines flamed out"


def test_the_weight_follows_the_fuel_system_with_a_leak():
    b, plant = bed(15_200.0, lever=0.3)
    b.fail("fsib_1:leak@0s:tank=main_2,rate=600")        # 10 kg/s
    b.run(30.0 + 0.02 * FUEL_STEP_FRAMES / 2)
    b.run(0.02 * (FUEL_STEP_FRAMES - plant._fuel_frames))  # to a fuel step: the accounts close there
    fs = plant.fuel
    assert plant.state.mass_kg == pytest.approx(ZFW + fs.fuel_kg, abs=1e-6)
    assert fs.leaked_kg == pytest.approx(300.0, rel=0.02)
    assert fs.tank_kg[fs.layout.tank_index["main_2"]] < fs.tank_kg[fs.layout.tank_index["main_3"]] - 250.0


def test_the_master_fcmc_commands_the_pumps_and_valves():
    lay = make_plant(FlightParams(zfw_kg=ZFW, fuel_kg=15_200.0, cruise_altitude_ft=24_000.0)).fuel.layout
    only = FuelCommands.of(["main_1_fwd", "main_4_aft"], ["xfeed_2"])
    pm, vm = only.masks(lay)

    def words(master):
        return lambda t: {"fuel_pump_commands": {"master": master, "on": pm},
                          "fuel_valve_commands": {"master": master, "open": vm}}
    b, plant = bed(15_200.0, lever=0.3, extra=[("fcmc_1", words(0)), ("fcmc_2", words(1))])
    b.run(2.0)
    assert plant.fuel_commands == only
    b2, plant2 = bed(15_200.0, lever=0.3, extra=[("fcmc_1", words(0))])   # no master: the crew's settings
    b2.run(2.0)
    assert plant2.fuel_commands.pumps_on == {p.name for p in lay.pumps if p.kind == "boost"}
    assert plant2.fuel_commands.valves_open == {"xfeed_1", "xfeed_2", "xfeed_3", "xfeed_4"}


def test_the_probe_fault_biases_its_tank_only():
    b, plant = bed(15_200.0, lever=0.3)
    before = plant.fuel.probe_readings()
    plant.apply_failure(parse_fault("fsib_1:probe@0s:tank=main_3,error=0.2"))
    after = plant.fuel.probe_readings()
    i = plant.fuel.layout.tank_index["main_3"]
    assert after[i] == pytest.approx(1.2 * before[i], rel=0.01)
    j = plant.fuel.layout.tank_index["main_2"]
    assert after[j] == pytest.approx(before[j], rel=0.01)


@pytest.mark.parametrize("spec, aircraft, ok", [
    ("fsib_1:leak@900s:tank=main_2,rate=60", "b744", True),
    ("fsib_1:leak@900s:tank=main_9,rate=60", "b744", False),
    ("fsib_1:leak@900s:tank=main_2,rate=60", "a343", False),      # the A340 has inner/outer tanks
    ("fsib_1:pump@1h:pump=ovrd_2_fwd", "b744", True),
    ("fsib_1:pump@1h:pump=ovrd_9", "b744", False),
    ("fsib_1:valve@30m:valve=xfeed_2,position=closed", "b744", True),
    ("fsib_1:valve@30m:valve=nozzle_l", "a343", False),
    ("fsib_1:probe@10m:tank=trim,error=0.05", "a343", True),
])
def test_fuel_faults_name_what_the_type_has(spec, aircraft, ok):
    f = parse_fault(spec)
    if ok:
        check_fuel_faults(aircraft, [f])
    else:
        with pytest.raises(ValueError, match=f"the {aircraft} has no"):
            check_fuel_faults(aircraft, [f])
