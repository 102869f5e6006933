"""The FMC takes FOB and gross weight from the FCMCs (master first), falls back to its own
calculated fuel with a message when both are lost, raises FUEL DISAGREE when the FCMCs'
FOB and its calculated fuel part, and sends the ZFW CG."""
import pytest

from avionics_bus.testbed import TestBed
from avionics_ros.params import FlightParams
from fmc_node.core import FUEL_DISAGREE_KG, FUEL_DISAGREE_S, FmcCore

ZFW = 219_100.0


def bed_with(fob):
    """fob(t) -> kg or None (the FCMCs silent); engines at 1 kg/s each."""
    core = FmcCore("fmc_l", FlightParams(zfw_kg=ZFW, fuel_kg=15_200.0, cruise_altitude_ft=24_000.0))
    bed = TestBed().with_unit("fmc_l", core)
    for i in range(1, 5):
        bed.with_source(f"eec_{i}", lambda t: {"fuel_flow": 1.0, "n1_actual": 0.9})
    for u in ("fcmc_1", "fcmc_2"):
        bed.with_source(u, lambda t: {} if fob(t) is None else {"fuel_on_board": fob(t), "gross_weight": ZFW + fob(t)})
    return bed, core


def test_fob_and_gw_from_the_fcmcs_then_calculated_with_a_message_when_both_are_lost():
    bed, core = bed_with(lambda t: 15_000.0 - 4.0 * t if t < 30.0 else None)
    bed.run(20.0)
    assert core.fuel_source == "fcmc" and core.fuel_on_board_kg == pytest.approx(15_000.0 - 80.0, abs=25.0)
    bed.run(20.0)
    assert core.fuel_source == "calculated"
    # from the first FCMC FOB (15,000 kg) less the engines' 4 kg/s since
    assert core.fuel_on_board_kg == pytest.approx(15_000.0 - 4.0 * 40.0, abs=30.0)
    assert core.gross_weight_kg == pytest.approx(ZFW + core.fuel_on_board_kg, abs=1.0)
    assert "FUEL QTY LOST-CALC" in core.messages or core.cdu.message == "FUEL QTY LOST-CALC"
    assert bed.value("fmc_l", "zero_fuel_cg") == pytest.approx(0.25, abs=1e-3)


@pytest.mark.parametrize("apart, raised", [(FUEL_DISAGREE_KG - 50.0, False), (FUEL_DISAGREE_KG + 50.0, True)])
def test_fuel_disagree_just_inside_and_outside_its_threshold(apart, raised):
    # the FCMC FOB falls faster than the engines burn: a leak of ``apart`` kg in the first 10 s
    bed, core = bed_with(lambda t: 15_000.0 - 4.0 * t - apart * min(1.0, max(0.0, t - 1.0) / 10.0))
    bed.run(12.0 + FUEL_DISAGREE_S + 2.0)
    assert core.fuel_disagree is raised
