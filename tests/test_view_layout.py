"""The architecture picture (view_node.layout): every box placed in its system, one
arrow per bus to exactly the wiring's readers, redundancy drawn as such; no ROS."""
import xml.etree.ElementTree as ET

import pytest

from avionics_bus.config import load_wiring
from view_node.layout import layout, svg, system_of


@pytest.fixture(scope="module")
def wiring():
    return load_wiring()


@pytest.fixture(scope="module")
def lay(wiring):
    return layout(wiring)


def test_every_unit_has_one_box_inside_its_systems_group(wiring, lay):
    assert set(lay.boxes) == set(wiring.units)
    groups = {g.system: g for g in lay.groups}
    for b in lay.boxes.values():
        g = groups[b.system]
        assert g.x <= b.x and b.x + b.w <= g.x + g.w and g.y <= b.y and b.y + b.h <= g.y + g.h, b.name
        assert b.system == system_of(wiring.units[b.name].equipment.name)[0]


def test_no_two_boxes_or_groups_overlap(lay):
    def overlap(a, b):
        return a.x < b.x + b.w and b.x < a.x + a.w and a.y < b.y + b.h and b.y < a.y + a.h
    boxes = list(lay.boxes.values())
    assert not [(a.name, b.name) for i, a in enumerate(boxes) for b in boxes[i + 1:] if overlap(a, b)]
    assert not [(a.system, b.system) for i, a in enumerate(lay.groups) for b in lay.groups[i + 1:] if overlap(a, b)]


def test_one_bus_per_transmitter_with_one_branch_per_reader_of_the_wiring(wiring, lay):
    transmitters = {u.name for u in wiring.units.values() if u.transmits_a429}
    assert [b.bus for b in lay.buses] == [n for n in wiring.units if n in transmitters]
    for bus in lay.buses:
        expected = {r for r, _, _ in wiring.readers_of(bus.bus) if r != "fdr"}
        assert len(bus.branches) == len(expected)
        assert {br.reader for br in bus.branches} == expected
        assert bus.recorded          # the recorder reads every bus: drawn once, not 35 arrows
        # the trunk leaves the transmitter's right side; every branch starts where the trunk ends
        t = lay.boxes[bus.bus]
        assert bus.trunk[0][1:] == (t.x + t.w, t.cy)
        for br in bus.branches:
            if not br.cross_channel:
                assert br.path[0][1:] == bus.trunk[-1][1:]


def test_redundant_units_sit_together_and_the_fcc_cross_channel_links_are_arcs(lay):
    irs = [lay.boxes[n] for n in ("irs_l", "irs_c", "irs_r")]
    assert len({b.system for b in irs}) == 1 and len({b.x for b in irs}) == 1
    assert irs[1].y - irs[0].y == irs[2].y - irs[1].y == irs[0].h + 5.0        # one under the other
    xchan = [(bus.bus, br.reader) for bus in lay.buses for br in bus.branches if br.cross_channel]
    fccs, fcmcs = ("fcc_l", "fcc_c", "fcc_r"), ("fcmc_1", "fcmc_2")    # the FCMCs: master and standby
    assert sorted(xchan) == sorted([(a, b) for a in fccs for b in fccs if a != b]
                                   + [(a, b) for a in fcmcs for b in fcmcs if a != b])


def test_groups_flow_from_sensors_to_alerting_left_to_right(lay):
    x = {g.system: g.x for g in lay.groups}
    assert x["plant"] < x["radio_navigation"] < x["navigation"] < x["flight_management"] < x["flight_control"] \
        < x["alerting"]
    assert x["navigation"] == x["air_data"] and x["alerting"] == x["recording"]


def test_svg_is_well_formed_with_an_element_per_bus_and_box(wiring, lay):
    text = svg(lay, "title & <escaped>")
    root = ET.fromstring(text)
    ids = {e.get("id") for e in root.iter() if e.get("id")}
    for u in wiring.units.values():
        assert f"box-{u.name}" in ids
        if u.transmits_a429:
            assert f"bus-{u.name}" in ids and f"rate-{u.name}" in ids
    assert "title &amp; &lt;escaped&gt;" in text


def test_layout_as_dict_is_json(lay):
    import json

    d = json.loads(json.dumps(lay.as_dict()))
    assert set(d["boxes"]) == set(lay.boxes) and len(d["buses"]) == len(lay.buses)


def test_the_readers_in_one_group_share_one_curve_then_fork(lay):
    for bus in lay.buses:
        by_group = {}
        for br in bus.branches:
            if not br.cross_channel:
                by_group.setdefault(lay.boxes[br.reader].system, set()).add(br.path[1])
        assert all(len(curves) == 1 for curves in by_group.values()), bus.bus
    irs_l = next(b for b in lay.buses if b.bus == "irs_l")
    fcc = [br for br in irs_l.branches if br.reader.startswith("fcc_")]
    assert len(fcc) == 3 and len({br.path[-1][-2:] for br in fcc}) == 3    # then one end per reader
