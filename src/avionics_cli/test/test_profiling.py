"""``./avionics bench --profile``: functions go to their layer, library time to its callers."""
from types import SimpleNamespace

import pytest

from avionics_cli.profiling import format_breakdown, layer_breakdown, layer_of

B = "/ws/build"


@pytest.mark.parametrize("key, layer", [
    ((f"{B}/avionics_bus/avionics_bus/runner.py", 376, "_encode_labels"), "bus encode"),
    ((f"{B}/avionics_bus/avionics_bus/labels.py", 91, "encode"), "bus encode"),
    ((f"{B}/avionics_bus/avionics_bus/receiver.py", 180, "value"), "bus receive/decode"),
    ((f"{B}/avionics_bus/avionics_bus/runner.py", 452, "step"), "engine scheduling and delivery"),
    ((f"{B}/avionics_bus/avionics_bus/testbed.py", 105, "step_frame"), "engine scheduling and delivery"),
    ((f"{B}/fmc_node/fmc_node/navigation.py", 340, "step"), "core fmc"),
    ((f"{B}/fcc_node/fcc_node/monitor.py", 129, "update"), "core fcc"),
    ((f"{B}/flight_model/flight_model/engines.py", 207, "step"), "plant"),
    ((f"{B}/fdr_node/fdr_node/bag.py", 294, "write"), "recorder"),
    ((f"{B}/avionics_ros/avionics_ros/messages.py", 59, "to_cdr"), "CDR messages"),
    (("/venv/site-packages/rclpy/executors.py", 700, "spin_once"), "ROS executor"),
    (("~", 0, "<method 'acquire' of '_thread.lock' objects>"), "ROS waits"),
    (("/venv/site-packages/geographiclib/geodesic.py", 702, "_GenInverse"), None),
    ((f"{B}/avionics_common/avionics_common/atmosphere.py", 10, "isa"), None),
    (("~", 0, "<method 'get' of 'dict' objects>"), None),
])
def test_each_function_goes_to_its_layer_and_libraries_to_none(key, layer):
    assert layer_of(key) == layer


def test_library_time_is_shared_among_its_callers_by_the_time_each_spent_in_it():
    fmc = (f"{B}/fmc_node/fmc_node/guidance.py", 1, "step")
    plant = (f"{B}/flight_model/flight_model/core.py", 1, "advance")
    helper = ("/venv/site-packages/geographiclib/geodesic.py", 1, "Inverse")      # a library calling
    inner = ("/venv/site-packages/geographiclib/geomath.py", 1, "polyval")        # another library
    stats = SimpleNamespace(stats={
        fmc: (1, 1, 2.0, 8.0, {}),
        plant: (1, 1, 1.0, 3.0, {}),
        # Inverse: 4 s own; 3 s of its cumulative time from the FMC, 1 s from the plant
        helper: (4, 4, 4.0, 6.0, {fmc: (3, 3, 3.0, 4.5), plant: (1, 1, 1.0, 1.5)}),
        inner: (9, 9, 2.0, 2.0, {helper: (9, 9, 2.0, 2.0)}),
    })
    layers = layer_breakdown(stats)
    assert layers["core fmc"] == pytest.approx(2.0 + 0.75 * 4.0 + 0.75 * 2.0)
    assert layers["plant"] == pytest.approx(1.0 + 0.25 * 4.0 + 0.25 * 2.0)
    assert sum(layers.values()) == pytest.approx(9.0)          # all own time, none lost or counted twice
    assert list(layers) == ["core fmc", "plant"]               # largest first


def test_a_function_nobody_called_and_recursion_end_up_as_other():
    a = ("/lib/a.py", 1, "a")
    b = ("/lib/b.py", 1, "b")
    stats = SimpleNamespace(stats={a: (1, 1, 1.0, 2.0, {b: (1, 1, 1.0, 2.0)}),
                                   b: (1, 1, 1.0, 2.0, {a: (1, 1, 1.0, 2.0)})})
    assert layer_breakdown(stats) == {"other": pytest.approx(2.0)}


def test_the_breakdown_table_names_each_layer_with_its_share_and_cost_per_simulated_second():
    text = format_breakdown("fasttime", 10.0, 4.0, {"bus encode": 3.0, "plant": 1.0})
    assert "fasttime: 10 s simulated in 4.0 s" in text
    assert "bus encode" in text and "75.0%" in text and "300,000" in text
