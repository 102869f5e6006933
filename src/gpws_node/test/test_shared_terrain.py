"""A scenario's terrain features are seen alike by the plant (its ground model), its radio
altimeters (height above that ground) and the GPWS (its terrain database)."""
import dataclasses
import math

import numpy as np
import pytest

from avionics_common.terrain import TerrainWithFeatures
from avionics_ros.params import FlightParams
from flight_model.core import make_plant
from gpws_node.core import make_core

LOADING = {"zfw_kg": 219_100.0, "fuel_kg": 15_200.0, "cruise_altitude_ft": 24_000.0}
PEAK = "{peak: {lat_deg: 2.1, lon_deg: 102.9, height_m: 900, radius_m: 4000}}"
RIDGE = "[{ridge: {lat1_deg: 2.3, lon1_deg: 102.6, lat2_deg: 2.4, lon2_deg: 102.8, height_m: 600, half_width_m: 3000}}]"


@pytest.fixture(scope="module", params=[PEAK, RIDGE], ids=["peak", "ridge"])
def flight(request):
    params = dataclasses.replace(FlightParams(), terrain=request.param, **LOADING)
    return make_plant(params), make_core("gpws", params), request.param


def grid(lat_deg, lon_deg, half_deg=0.06, n=25):
    la, lo = np.meshgrid(np.linspace(lat_deg - half_deg, lat_deg + half_deg, n),
                         np.linspace(lon_deg - half_deg, lon_deg + half_deg, n))
    return np.radians(la.ravel()), np.radians(lo.ravel())


def test_plant_and_gpws_have_the_same_ground_with_the_feature(flight):
    plant, gpws, spec = flight
    assert isinstance(plant.terrain, TerrainWithFeatures) and len(plant.terrain.features) == 1
    lat, lon = grid(2.1, 102.9) if "peak" in spec else grid(2.35, 102.7)
    ours = plant.terrain.elevations_m(lat, lon)
    theirs = gpws.gpws.terrain.elevations_m(lat, lon)
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-9)
    # the plant's ground model (what the dynamics and the radio altimeters use) is that terrain
    ground = [plant.dyn._ground_height(a, b, 10_000.0) for a, b in zip(lat[::37], lon[::37])]
    np.testing.assert_allclose(ground, ours[::37], rtol=0, atol=1e-9)


def test_the_peak_stands_on_the_synthetic_relief():
    params = dataclasses.replace(FlightParams(), terrain=PEAK, **LOADING)
    plain = make_plant(dataclasses.replace(params, terrain=""))
    plant = make_plant(params)
    top = (math.radians(2.1), math.radians(102.9))
    assert plant.terrain.elevation_m(*top) == pytest.approx(plain.terrain.elevation_m(*top) + 900.0, abs=1e-6)
    outside = (math.radians(2.1 + 4001.0 / 6_371_008.8 * 180 / math.pi), math.radians(102.9))  # just past the radius
    assert plant.terrain.elevation_m(*outside) == pytest.approx(plain.terrain.elevation_m(*outside), abs=1e-9)
    inside = (math.radians(2.1 + 3900.0 / 6_371_008.8 * 180 / math.pi), math.radians(102.9))
    assert plant.terrain.elevation_m(*inside) > plain.terrain.elevation_m(*inside) + 0.5


def test_the_radio_altimeter_measures_from_the_peak():
    """The plant's state over the peak: its height above ground is 900 m less than over the plain."""
    params = dataclasses.replace(FlightParams(), terrain=PEAK, **LOADING)
    plant = make_plant(params)
    plain = make_plant(dataclasses.replace(params, terrain=""))
    top = (math.radians(2.1), math.radians(102.9))
    h = 2000.0
    assert h - plant.dyn._ground_height(*top, h) == pytest.approx(h - plain.dyn._ground_height(*top, h) - 900.0,
                                                                  abs=1e-6)


def test_a_bad_terrain_parameter_is_refused_by_the_plant_naming_the_key():
    params = dataclasses.replace(FlightParams(), terrain="{peak: {lat_deg: 2.1, lon_deg: 102.9, height_m: -5, "
                                 "radius_m: 4000}}", **LOADING)
    with pytest.raises(ValueError, match=r"peak\.height_m: must be positive"):
        make_plant(params)
