"""Mode 6 callouts on a nominal approach, voice priorities, the terrain clearance floor
around a runway and the runway field clearance floor."""
import math

import pytest

from avionics_common.terrain import FlatTerrain

MARGIN = 0.01
CALLOUT_TEXT = {2500: "TWENTY FIVE HUNDRED", 1000: "ONE THOUSAND", 500: "FIVE HUNDRED", 100: "ONE HUNDRED",
                50: "FIFTY", 40: "FORTY", 30: "THIRTY", 20: "TWENTY", 10: "TEN"}


def approach_inputs(h, rw, t, start_along_m, gs_kt=145.0, dh_ft=200.0, path_deg=3.0, tch_ft=50.0):
    """A stabilised 3-deg approach to ``rw`` in landing configuration, on the centreline and
    the glideslope, to touchdown (then rolling on at the same speed); the real RA's range:
    no computed data above 2500 ft."""
    gs = gs_kt * h.KT
    along = start_along_m + gs * t
    touchdown = tch_ft * h.FT / math.tan(math.radians(path_deg))
    height = max(0.0, (touchdown - along) * math.tan(math.radians(path_deg)))
    vs = -gs * math.tan(math.radians(path_deg)) if height > 0 else 0.0
    lat, lon = rw.point(along)
    ra = height if height <= 2500 * h.FT else None
    return h.GpwsInputs(radio_altitude_m=ra, baro_altitude_m=rw.elevation_m + height, baro_altitude_rate_m_s=vs,
                        cas_m_s=gs, inertial_vertical_speed_m_s=vs, roll_rad=0.0, lat_rad=lat, lon_rad=lon,
                        ground_speed_m_s=gs, track_rad=rw.heading_true_rad, glideslope_ddm=0.0 if height > 0 else None,
                        localizer_ddm=0.0, flaps_landing=True, gear_down=True,
                        decision_height_m=None if dh_ft is None else dh_ft * h.FT)


def fly_approach(h, dh_ft=200.0, from_ft=3000.0):
    rw = h.runway()
    terrain = FlatTerrain(rw.elevation_m)
    s = h.Sim(runways=[rw], terrain=terrain)
    start = (50 * h.FT - from_ft * h.FT) / math.tan(math.radians(3.0))  # along from the threshold (negative)
    inp = lambda t: approach_inputs(h, rw, t, start, dh_ft=dh_ft)
    s.airborne(inp(0.0))
    t0 = s.t
    duration = (-start + 50 * h.FT / math.tan(math.radians(3.0))) / (145.0 * h.KT) + 5.0
    s.run(inp, duration)
    return s, t0, lambda t: inp(t - t0)


def test_callouts_on_a_nominal_approach_each_once_at_its_height_in_order(h):
    s, t0, inp = fly_approach(h)
    sounded = s.aurals(t0)
    texts = [text for _, text in sounded]
    want = ["TWENTY FIVE HUNDRED", "ONE THOUSAND", "FIVE HUNDRED", "MINIMUMS", "ONE HUNDRED", "FIFTY", "FORTY",
            "THIRTY", "TWENTY", "TEN"]
    assert texts == want  # each once, in order, and nothing else sounds
    step_ft = 145.0 * h.KT * math.tan(math.radians(3.0)) * h.DT / h.FT  # height lost in one step
    heights = dict(CALLOUT_TEXT.items())
    for t, text in sounded:
        ra_ft = (inp(t).radio_altitude_m or 0.0) / h.FT
        ft = 200.0 if text == "MINIMUMS" else next(k for k, v in heights.items() if v == text)
        assert ft - step_ft - 1e-6 <= ra_ft <= ft + 1e-6, (text, ra_ft)
    outs = [o for t, o in s.log if t >= t0]
    assert not any(o.warning_lamp or o.caution_lamp for o in outs)
    assert not any(o.alerts - {"callout", "minimums"} for o in outs)
    codes = {o.callout_ft for o in outs if o.callout_ft}
    assert codes == set(CALLOUT_TEXT)


def test_callout_near_minimums_gives_way_to_minimums(h):
    """DH 100 ft: ONE HUNDRED is within -3..+6 ft of DH below 200 ft [MK8], so only MINIMUMS."""
    s, t0, _ = fly_approach(h, dh_ft=100.0)
    texts = [text for _, text in s.aurals(t0)]
    assert "ONE HUNDRED" not in texts and texts.count("MINIMUMS") == 1
    assert texts.index("MINIMUMS") == texts.index("FIVE HUNDRED") + 1


def test_no_decision_height_no_minimums(h):
    s, t0, _ = fly_approach(h, dh_ft=None)
    assert "MINIMUMS" not in [text for _, text in s.aurals(t0)]


def test_callouts_rearm_above_1000_ft(h):
    """A go-around at 400 ft, a climb to 1500 ft, a second approach: 500 is called again."""
    rw = h.runway()
    s = h.Sim(runways=[rw], terrain=FlatTerrain(rw.elevation_m))
    base = dict(cas_kt=160.0, gear_down=True, flaps_landing=True)
    s.airborne(h.air(1200.0, **base))
    s.run(lambda t: h.air(1200.0 - 20 * t, descent_fpm=1200.0, **base), 40.0)     # down to 400 ft
    s.run(lambda t: h.air(400.0 + 20 * t, descent_fpm=-1200.0, **base), 60.0)     # up to 1600 ft
    t1 = s.t
    s.run(lambda t: h.air(1600.0 - 20 * t, descent_fpm=1200.0, **base), 60.0)     # down to 400 ft
    texts = [text for _, text in s.aurals()]
    assert texts.count("FIVE HUNDRED") == 2 and texts.count("ONE THOUSAND") == 2
    assert [text for _, text in s.aurals(t1)] == ["ONE THOUSAND", "FIVE HUNDRED"]


def test_callouts_not_rearmed_below_1000_ft(h):
    s = h.Sim().airborne(h.air(800.0, cas_kt=160.0, gear_down=True))
    base = dict(cas_kt=160.0, gear_down=True, flaps_landing=True)
    s.run(lambda t: h.air(800.0 - 20 * t, descent_fpm=1200.0, **base), 20.0)    # through 500 to 400 ft
    s.run(lambda t: h.air(400.0 + 20 * t, descent_fpm=-1200.0, **base), 25.0)   # up to 900 ft, below 1000
    s.run(lambda t: h.air(900.0 - 20 * t, descent_fpm=1200.0, **base), 25.0)    # through 500 again
    assert [text for _, text in s.aurals()].count("FIVE HUNDRED") == 1


# ---------------------------------------------------------------- voice priorities
def test_two_conditions_at_once_give_the_higher(h):
    """TOO LOW GEAR (gear up under 190 kt, below 500 ft) outranks SINK RATE [MK8 6.9.2]."""
    sink_fpm = (400 + 572) / 0.6035 * 1.1  # inside SINK RATE at 400 ft, short of PULL UP (2000 ft/min)
    inp = h.air(400.0, cas_kt=180.0, descent_fpm=sink_fpm)
    s = h.Sim().airborne(inp)
    t0 = s.t
    outs = s.run(inp, 2.0)[:12]
    both = [o for o in outs if {"mode1_sink_rate", "mode4_too_low_gear"} <= o.alerts]
    assert both and all(o.aural == "TOO LOW GEAR" for o in both)
    assert s.first(lambda o: o.aural == "SINK RATE", t0) == pytest.approx(t0 + 1.2)  # after TOO LOW GEAR is said


def test_warning_silences_cautions_and_takes_the_lamp(h):
    """Mode 1 PULL UP with TOO LOW GEAR active: PULL UP sounds, red lamp only."""
    pull_fpm = 3000.0  # PULL UP line at 400 ft: 1995 ft/min
    inp = h.air(400.0, cas_kt=180.0, descent_fpm=pull_fpm)
    s = h.Sim().airborne(inp)
    outs = s.run(inp, 2.0)
    late = outs[5:]
    assert all(o.aural == "PULL UP" and o.warning_lamp and not o.caution_lamp for o in late)
    assert all({"mode1_pull_up", "mode4_too_low_gear"} <= o.alerts for o in late)


def test_one_aural_at_a_time_and_priority_order_is_the_file_order(h):
    from gpws_node.voice import VoicePlayer

    env = h.ENV
    order = sorted(env.aurals.values(), key=lambda a: a.priority)
    assert [a.alert for a in order][:5] == ["mode1_pull_up", "mode2_preface", "mode2_pull_up", "lookahead_warning",
                                            "mode2_terrain"]
    v = VoicePlayer(env.aurals, env.event_stale_s)
    v.ask("bank_angle", 0.0)
    assert v.step(0.0, set()).text == "BANK ANGLE"
    v.ask("mode1_sink_rate", 0.5)                      # higher: interrupts the lower event
    assert v.step(0.5, set()).text == "SINK RATE"
    assert v.step(0.6, {"mode5_hard"}).text == "SINK RATE"   # a lower continuous waits
    assert v.step(0.6 + 1.6, {"mode5_hard"}).text == "GLIDESLOPE"
    assert v.step(2.3, {"mode5_hard", "mode1_pull_up"}).text == "PULL UP"
    v.ask("callout", 3.0, "FIFTY", 0.5, tag=50)
    assert v.step(3.0, set()).text == "FIFTY"
    v.ask("callout", 3.2, "FORTY", 0.5, tag=40)         # the next callout replaces the one being said
    assert v.step(3.2, set()).tag == 40
    v.ask("bank_angle", 4.0)
    assert v.step(4.0, {"mode2_terrain"}).text == "TERRAIN"
    assert v.step(4.9, {"mode2_terrain"}).text == "TERRAIN"
    assert v.step(5.1, set()) is None                   # BANK ANGLE waited more than 1 s: dropped


# ---------------------------------------------------------------- terrain clearance floor
def _tcf_point(h, rw, edge_nm, abeam=False):
    """A position whose distance to the runway's envelope edge (NM from its end, less 0.25 NM)
    is ``edge_nm``: on the extended centreline before the threshold, or abeam the centre."""
    k = 0.25 * h.NM
    if abeam:
        return rw.point(0.5 * rw.length_m, -(0.5 * rw.length_m + k + edge_nm * h.NM))
    return rw.point(-(k + edge_nm * h.NM))


def _tcf(h, rw, edge_nm, ra_ft, abeam=False, above_field_ft=3000.0):
    lat, lon = _tcf_point(h, rw, edge_nm, abeam)
    inp = h.air(ra_ft, cas_kt=180.0, gear_down=True, flaps_landing=True, lat_rad=lat, lon_rad=lon,
                baro_altitude_m=rw.elevation_m + above_field_ft * h.FT)  # field floor out of the way
    s = h.Sim(runways=[rw]).airborne(inp)
    return s.step(inp)


@pytest.mark.parametrize("edge_nm, floor_ft", [
    (20.0, 700.0), (15.0, 700.0), (13.5, 100 * 13.5 - 800), (12.0, 400.0), (8.0, 400.0), (4.0, 400.0),
    (3.0, 66.67 * 3 + 133.33), (2.45, 66.67 * 2.45 + 133.33),
    (1.5, 66.67 * 1.5 + 133.33), (1.0, 200.0), (0.5, 200 * 0.5), (0.1, 200 * 0.1)])
def test_tcf_floor_around_a_runway(h, edge_nm, floor_ft):
    """[REF] 700 beyond 15 NM, 100 d - 800 at 12-15, 400 at 4-12, 66.7 d + 133 at 2.45-4 and
    inside the end triangles down to 1 NM, 200 d below 1 NM (d = NM to the runway edge)."""
    rw = h.runway()
    out = _tcf(h, rw, edge_nm, floor_ft * (1 - MARGIN))
    assert "tcf_too_low_terrain" in out.alerts and out.aural == "TOO LOW TERRAIN" and out.caution_lamp
    out = _tcf(h, rw, edge_nm, floor_ft * (1 + MARGIN))
    assert "tcf_too_low_terrain" not in out.alerts


def test_tcf_abeam_the_runway_and_over_it(h):
    rw = h.runway()
    assert "tcf_too_low_terrain" in _tcf(h, rw, 1.0, 245 * (1 - MARGIN), abeam=True).alerts
    assert "tcf_too_low_terrain" not in _tcf(h, rw, 1.0, 245 * (1 + MARGIN), abeam=True).alerts
    lat, lon = rw.point(0.5 * rw.length_m)   # over the runway: the bias area
    inp = h.air(40.0, cas_kt=150.0, gear_down=True, flaps_landing=True, lat_rad=lat, lon_rad=lon,
                baro_altitude_m=rw.elevation_m + 40 * h.FT)
    s = h.Sim(runways=[rw]).airborne(inp)
    assert "tcf_too_low_terrain" not in s.step(inp).alerts


def test_tcf_terrain_inhibit_switch(h):
    rw = h.runway()
    lat, lon = _tcf_point(h, rw, 8.0)
    inp = h.air(300.0, cas_kt=180.0, gear_down=True, flaps_landing=True, lat_rad=lat, lon_rad=lon,
                baro_altitude_m=rw.elevation_m + 3000 * h.FT, terrain_inhibit=True)
    s = h.Sim(runways=[rw]).airborne(inp)
    assert "tcf_too_low_terrain" not in s.step(inp).alerts


def test_no_field_clearance_alert_over_the_runway_in_the_flare(h):
    """Over the runway (inside the envelope edge) a baro altitude a few metres under the field
    elevation (static-source error in the flare, seen in a nominal flight) is no TOO LOW TERRAIN;
    just outside the edge the floor applies."""
    rw = h.runway()
    for along_m in (-0.2 * h.NM, 0.0, 300.0):        # inside the 0.25 NM margin, the threshold, past it
        lat, lon = rw.point(along_m)
        inp = h.air(20.0, cas_kt=140.0, gear_down=True, flaps_landing=True, lat_rad=lat, lon_rad=lon,
                    baro_altitude_m=rw.elevation_m - 5.0)
        assert "tcf_too_low_terrain" not in h.Sim(runways=[rw]).airborne(inp).step(inp).alerts, along_m
    lat, lon = _tcf_point(h, rw, 0.1)
    inp = h.air(2000.0, cas_kt=140.0, gear_down=True, flaps_landing=True, lat_rad=lat, lon_rad=lon,
                baro_altitude_m=rw.elevation_m - 5.0)
    assert "tcf_too_low_terrain" in h.Sim(runways=[rw]).airborne(inp).step(inp).alerts


@pytest.mark.parametrize("edge_nm, floor_ft", [(4.0, 300.0), (1.5, 300.0), (1.0, 200.0), (0.5, 100.0)])
def test_runway_field_clearance_floor(h, edge_nm, floor_ft):
    """[REF] 300 ft above the field at 1.5-5 NM, 200 d inside (RA out of the TCF's way)."""
    rw = h.runway()
    out = _tcf(h, rw, edge_nm, 2000.0, above_field_ft=floor_ft * (1 - MARGIN))
    assert "tcf_too_low_terrain" in out.alerts
    out = _tcf(h, rw, edge_nm, 2000.0, above_field_ft=floor_ft * (1 + MARGIN))
    assert "tcf_too_low_terrain" not in out.alerts
