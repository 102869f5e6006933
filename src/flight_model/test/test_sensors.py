"""Sensor models: thresholds, signs, coverage and seeded errors."""
import math

import pytest
from geographiclib.geodesic import Geodesic

from avionics_common import earth
from flight_model.sensors import (
    FT,
    NM,
    RA_MAX_M,
    DmeInterrogator,
    IlsInstallation,
    IlsReceiver,
    PitotStaticLine,
    RadioAltimeter,
    RadioStation,
    SyntheticTerrain,
    VorReceiver,
)

G = Geodesic.WGS84
THR = (1.3500, 103.9900)  # a runway threshold near Singapore, heading 023 deg true
HDG = 23.0


def ecef(lat_deg, lon_deg, h):
    """WGS-84 geodetic to ECEF (the textbook closed form, written here independently)."""
    a, f = 6378137.0, 1 / 298.257223563
    e2 = f * (2 - f)
    la, lo = math.radians(lat_deg), math.radians(lon_deg)
    n = a / math.sqrt(1 - e2 * math.sin(la) ** 2)
    return ((n + h) * math.cos(la) * math.cos(lo), (n + h) * math.cos(la) * math.sin(lo),
            (n * (1 - e2) + h) * math.sin(la))


def point(bearing_deg, distance_m, origin=THR):
    g = G.Direct(origin[0], origin[1], bearing_deg, distance_m)
    return math.radians(g["lat2"]), math.radians(g["lon2"])


@pytest.fixture
def ils():
    loc = point(HDG, 4000 + 300)    # 4000 m runway, localizer 300 m beyond the stop end
    gs = point(HDG, 300)            # glideslope antenna 300 m past the threshold (abeam, on the centreline here)
    inst = IlsInstallation(math.radians(HDG), math.radians(THR[0]), math.radians(THR[1]), 7.0,
                           loc[0], loc[1], gs[0], gs[1])
    r = IlsReceiver(seed=1, name="ils_1", noise_ddm=0.0)
    r.tune(inst)
    return r


def on_approach(distance_m, offset_right_m=0.0, angle_deg=3.0):
    lat, lon = point(HDG + 180, distance_m)
    if offset_right_m:
        lat, lon = point(HDG + 90, offset_right_m, (math.degrees(lat), math.degrees(lon)))
    h = 7.0 + (distance_m + 300) * math.tan(math.radians(angle_deg))
    return lat, lon, h


def test_on_course_and_on_path_reads_zero(ils):
    out = ils.measure(*on_approach(5 * NM))
    assert out["localizer_deviation"] == pytest.approx(0.0, abs=2e-4)
    assert out["glideslope_deviation"] == pytest.approx(0.0, abs=2e-4)


def test_localizer_half_width_is_105_m_at_the_threshold_and_left_of_course_is_fly_right(ils):
    # at the threshold, 105 m left of the centreline: 0.155 DDM, positive (fly right)
    lat, lon = point(HDG - 90, 105.0)
    out = ils.measure(lat, lon, 7 + 300 * math.tan(math.radians(3)))
    assert out["localizer_deviation"] == pytest.approx(0.155, rel=0.02)
    lat, lon = point(HDG + 90, 105.0)
    assert ils.measure(lat, lon, 30)["localizer_deviation"] == pytest.approx(-0.155, rel=0.02)


def test_glideslope_sensitivity_0_0875_ddm_at_0_12_theta_above_is_fly_down(ils):
    above = ils.measure(*on_approach(4 * NM, angle_deg=3.0 * 1.12))["glideslope_deviation"]
    below = ils.measure(*on_approach(4 * NM, angle_deg=3.0 * 0.88))["glideslope_deviation"]
    assert above == pytest.approx(0.0875, rel=0.03) and below == pytest.approx(-0.0875, rel=0.03)


def test_coverage_limits(ils):
    # localizer coverage: 25 nm from its antenna (4300 m beyond the threshold here)
    assert ils.measure(*on_approach(22.5 * NM))["localizer_deviation"] is not None
    assert ils.measure(*on_approach(23 * NM))["localizer_deviation"] is None
    assert ils.measure(*on_approach(9.5 * NM))["glideslope_deviation"] is not None
    assert ils.measure(*on_approach(10.5 * NM))["glideslope_deviation"] is None
    # below 0.45 theta the glideslope is out of coverage
    assert ils.measure(*on_approach(5 * NM, angle_deg=1.3))["glideslope_deviation"] is None
    lat, lon = point(HDG, 8000)  # beyond the localizer antenna
    assert ils.measure(lat, lon, 500)["localizer_deviation"] is None


def test_radio_altimeter_ncd_above_2500_ft():
    ra = RadioAltimeter(seed=1, name="ra_1", noise_m=0.0, scale_error=0.0)
    assert ra.measure(RA_MAX_M - 0.01)["radio_height"] == pytest.approx(RA_MAX_M - 0.01)
    assert ra.measure(RA_MAX_M + 0.01)["radio_height"] is None
    ra.failed = True
    assert ra.measure(100.0)["radio_height"] is None


def test_dme_slant_range_and_accuracy_and_range_limit():
    st_lat, st_lon = point(0, 0)
    st = RadioStation("VTK", "vordme", st_lat, st_lon, 10.0, 114.1e6, 130 * NM)
    dme = DmeInterrogator(seed=3, name="dme_1")
    dme.tune([st])
    lat, lon = point(90, 40 * NM)
    h = 10000.0
    # the true slant range: the straight line between the two points, in ECEF
    truth = math.dist(ecef(math.degrees(lat), math.degrees(lon), h), ecef(THR[0], THR[1], 10.0))
    errors = []
    for _ in range(300):
        out = dme.measure(lat, lon, h)[0]
        errors.append(out["dme_distance"] - truth)
    assert out["dme_frequency"] == {"tens_mhz": 1, "units_mhz": 4, "tenths_mhz": 1, "plus_50khz": 0}
    errors.sort()
    assert abs(errors[int(0.95 * len(errors))]) < 0.1 * NM + 0.00125 * 40 * NM + 0.05 * NM
    # low and far: beyond the radio horizon
    far = point(90, 120 * NM)
    assert dme.measure(far[0], far[1], 300.0)[0]["dme_distance"] is None


def test_dme_keeps_channels_of_stations_it_still_wants():
    a, b, c = (RadioStation(n, "dme", 0.0, i * 0.01, 0.0, 110.0e6 + i * 1e5, 100 * NM) for i, n in enumerate("ABC"))
    dme = DmeInterrogator(seed=1, name="dme_1")
    dme.tune([a, b])
    dme.tune([c, b])
    assert dme.stations[1] is b and dme.stations[0] is c


def test_vor_radial_is_the_bearing_from_the_station():
    st_lat, st_lon = point(0, 0)
    vor = VorReceiver(seed=1, name="vor_1", bias_sigma_deg=0.0, noise_deg=0.0)
    vor.tune(RadioStation("VJR", "vor", st_lat, st_lon, 10.0, 112.5e6, 130 * NM))
    lat, lon = point(135, 30 * NM)
    out = vor.measure(lat, lon, 6000.0)
    assert math.degrees(out["vor_omnibearing"]) == pytest.approx(135.0, abs=0.01)
    assert out["vor_frequency"]["units_mhz"] == 2 and out["vor_frequency"]["tenths_mhz"] == 5


def test_pitot_static_errors_are_small_seeded_and_differ_between_lines():
    a, a2, b = PitotStaticLine(1, "pitot_static_1"), PitotStaticLine(1, "pitot_static_1"), PitotStaticLine(1, "pitot_static_2")
    ps, pt, t = 23842.0, 35000.0, 218.8
    sa, sa2, sb = a.sample(ps, pt, t, 0.84), a2.sample(ps, pt, t, 0.84), b.sample(ps, pt, t, 0.84)
    assert sa == sa2 and sa != sb
    assert abs(sa[1] - ps) < 0.02 * (pt - ps) + 40 and abs(sa[0] - pt) < 40
    assert sa[2] == pytest.approx(t * (1 + 0.2 * 0.98 * 0.84 ** 2), abs=1.0)


def test_synthetic_terrain_is_flat_at_airports_and_has_relief_elsewhere():
    airport = (math.radians(1.35), math.radians(103.99), 7.0)
    t = SyntheticTerrain([airport])
    assert t.elevation_m(airport[0], airport[1]) == 7.0
    lat, lon = point(200, 10_000)
    assert t.elevation_m(lat, lon) == 7.0  # inside the flat radius
    far = [t.elevation_m(*point(b, 80 * NM)) for b in range(0, 360, 30)]
    assert max(far) > 50 and min(far) >= 0.0
