"""EGPWS terrain look-ahead: level flight at 250 kt towards a peak gives CAUTION TERRAIN
40-60 s and TERRAIN TERRAIN PULL UP 20-30 s before the impact; over it with clearance,
nothing. Impact time oracle: the peak's raised-cosine shape solved in closed form."""
import math

import pytest

from avionics_common.terrain import FlatTerrain, Peak, TerrainWithFeatures

R = 6_371_008.8
PEAK_LAT, PEAK_LON = 1.0, 103.0
HEIGHT_M, RADIUS_M = 1000.0, 5000.0


def _terrain():
    return TerrainWithFeatures(FlatTerrain(0.0), [Peak(PEAK_LAT, PEAK_LON, HEIGHT_M, RADIUS_M)])


def _impact_distance_m(altitude_m):
    """Distance from the peak's centre where its surface reaches ``altitude_m``:
    H (1 + cos(pi d / r)) / 2 = h."""
    return RADIUS_M / math.pi * math.acos(2 * altitude_m / HEIGHT_M - 1)


def _fly(h, altitude_m, seconds, start_m=15000.0, gs_kt=250.0, terrain=None, heading_deg=90.0, **kw):
    """Level flight due east towards the peak, starting ``start_m`` west of it."""
    terrain = terrain or _terrain()
    gs = gs_kt * h.KT
    lat0 = math.radians(PEAK_LAT)
    lon_peak = math.radians(PEAK_LON)

    def inp(t):
        x = -start_m + gs * t  # east of the peak's centre
        lat, lon = lat0, lon_peak + x / (R * math.cos(lat0))
        ground = float(terrain.elevation_m(lat, lon))
        ra = altitude_m - ground
        return h.air(ra / h.FT if ra < 2500 * h.FT else 3000.0, cas_kt=gs_kt, baro_altitude_m=altitude_m,
                     lat_rad=lat, lon_rad=lon, ground_speed_m_s=gs, track_rad=math.radians(heading_deg),
                     radio_altitude_m=ra if ra < 2500 * h.FT else None, **kw)

    s = h.Sim(terrain=terrain).airborne(inp(0.0))
    t0 = s.t
    s.run(inp, seconds)
    return s, t0, gs


@pytest.mark.parametrize("altitude_m", [400.0, 700.0, 900.0])
def test_caution_then_warning_before_impact(h, altitude_m):
    start = 15000.0
    s, t0, gs = _fly(h, altitude_m, 120.0, start)
    impact = (start - _impact_distance_m(altitude_m)) / gs  # seconds after t0
    caution = s.first(lambda o: "lookahead_caution" in o.alerts, t0)
    warning = s.first(lambda o: "lookahead_warning" in o.alerts, t0)
    assert caution is not None and warning is not None
    assert 40.0 <= impact - (caution - t0) <= 60.0
    assert 20.0 <= impact - (warning - t0) <= 30.0
    assert s.first(lambda o: o.aural == "CAUTION TERRAIN", t0) == pytest.approx(caution)
    assert s.first(lambda o: o.aural == "TERRAIN TERRAIN PULL UP" and o.warning_lamp, t0) == pytest.approx(warning)
    between = [o for t, o in s.log if caution <= t < warning]
    assert all(o.caution_lamp and not o.warning_lamp for o in between)


def test_caution_repeats_every_7_s(h):
    s, t0, _ = _fly(h, 700.0, 110.0, start_m=20000.0)
    calls = [t for t, text in s.aurals(t0) if text == "CAUTION TERRAIN"]
    assert len(calls) >= 2 and calls[1] - calls[0] == pytest.approx(7.0)


@pytest.mark.parametrize("clearance_ft", [500.0, 2000.0])
def test_over_the_peak_with_clearance_no_lookahead_alert(h, clearance_ft):
    altitude = HEIGHT_M + clearance_ft * h.FT
    s, t0, _ = _fly(h, altitude, 150.0, start_m=15000.0)
    assert s.first(lambda o: o.alerts & {"lookahead_caution", "lookahead_warning"}, t0) is None
    if clearance_ft >= 2000.0:  # well clear: no alert at all (the RA comes alive: TWENTY FIVE HUNDRED)
        assert [text for _, text in s.aurals(t0)] == ["TWENTY FIVE HUNDRED"]
        assert not any(o.alerts - {"callout"} for t, o in s.log if t >= t0)


def test_passing_beside_the_peak_no_alert(h):
    """On a track 8 km north of the peak (beyond its 5 km footprint and the ribbon)."""
    terrain = _terrain()
    gs = 250 * h.KT
    lat = math.radians(PEAK_LAT) + 8000.0 / R

    def inp(t):
        lon = math.radians(PEAK_LON) + (-15000.0 + gs * t) / (R * math.cos(lat))
        return h.air(2000.0, cas_kt=250.0, baro_altitude_m=700.0, lat_rad=lat, lon_rad=lon, ground_speed_m_s=gs,
                     track_rad=math.radians(90.0), radio_altitude_m=700.0)

    s = h.Sim(terrain=terrain).airborne(inp(0.0))
    s.run(inp, 120.0)
    assert s.first(lambda o: o.alerts & {"lookahead_caution", "lookahead_warning"}) is None


def test_terrain_inhibit_and_lost_database(h):
    s, t0, _ = _fly(h, 700.0, 90.0, terrain_inhibit=True)
    assert s.first(lambda o: o.alerts & {"lookahead_caution", "lookahead_warning"}, t0) is None
    s, t0, _ = _fly(h, 700.0, 70.0)
    assert s.log[-1][1].terrain_database_valid and "lookahead_caution" in s.log[-1][1].alerts
    s.g.terrain_failed = True
    out = s.step(h.air(2000.0, baro_altitude_m=700.0))
    assert not out.terrain_database_valid and out.time_to_conflict_s is None


def test_descending_towards_flat_ground_far_from_a_runway(h):
    """No runway near: a 2000 ft/min descent from 1500 ft over flat sea-level ground conflicts
    once the path is under 100 ft of clearance within the horizon (oracle: straight line)."""
    terrain = FlatTerrain(0.0)
    alt0 = 1500 * h.FT
    vs = -2000 * h.FPM
    inp = lambda t: h.air((alt0 + vs * t) / h.FT, descent_fpm=2000.0, lat_rad=0.1, lon_rad=1.8,
                          ground_speed_m_s=128.0, track_rad=0.0, baro_altitude_m=alt0 + vs * t)
    s = h.Sim(terrain=terrain).airborne(inp(0.0))
    out = s.step(inp(0.0))
    expect = (alt0 - 100 * h.FT) / -vs
    assert out.time_to_conflict_s == pytest.approx(expect, abs=1e-6)
    assert "lookahead_caution" in out.alerts if expect <= 50 else "lookahead_caution" not in out.alerts
