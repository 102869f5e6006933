"""Engines: EEC thrust scheduling and limits, spool dynamics, fuel flow from the
performance model's SFC, indications, start / flameout / fire / shutdown, reversers,
bad input. Comparison figures: the performance model (ratings, idle, fuel flow), the
brief's spool requirement (idle to 90 % take-off thrust in 6-8 s) and the engine
defaults' own anchors (the type file's ``engine_model:``)."""

import pytest

from avionics_common.aircraft import load_aircraft
from avionics_common.atmosphere import StandardAtmosphere
from flight_model.engines import Engines

TYPES = ("b744", "a343")
DT = 0.02


@pytest.fixture(scope="module", params=TYPES)
def perf(request):
    return load_aircraft(request.param)


def _air(h=0.0, dev=0.0):
    return StandardAtmosphere(dev).at_altitude(h)


def _settle(eng, lever, air, mach, seconds=40.0, **kw):
    out = None
    for _ in range(int(seconds / DT)):
        out = eng.step((lever,) * eng.n if not isinstance(lever, tuple) else lever, air, mach, DT, **kw)
    return out


def _rated(perf, air, mach):
    p, t = air.pressure_pa, air.temperature_k
    return perf.idle_thrust(p, t, mach), perf.max_thrust("takeoff", p, t, mach)


def test_spool_up_idle_to_90_percent_in_6_to_8_s(perf):
    """Brief: idle to 90 % of the take-off thrust in about 6-8 s (first-order N1 lag)."""
    air = _air()
    eng = Engines(perf)
    idle, to = _rated(perf, air, 0.0)
    t = 0.0
    out = eng.step((0.0,) * 4, air, 0.0, DT)
    assert out.thrust_n[0] == pytest.approx(idle, rel=1e-12)
    while (out.thrust_n[0] - idle) / (to - idle) < 0.9:
        out = eng.step((1.0,) * 4, air, 0.0, DT)
        t += DT
    assert 6.0 <= t <= 8.0, t
    # and down again: faster than up, monotone
    prev = out.thrust_n[0]
    for _ in range(500):
        out = eng.step((0.0,) * 4, air, 0.0, DT)
        assert out.thrust_n[0] <= prev + 1e-9
        prev = out.thrust_n[0]
    assert out.thrust_n[0] == pytest.approx(idle, rel=1e-3)


@pytest.mark.parametrize("h,mach,dev", [(0.0, 0.0, 0.0), (0.0, 0.2, 20.0), (10000.0, 0.8, 0.0), (5000.0, 0.5, -10.0)])
def test_lever_schedules_thrust_between_idle_and_takeoff_rating(perf, h, mach, dev):
    """Steady thrust = idle + lever (TO - idle); lever 1 gives exactly the take-off rating and
    no lever position gives more (the EEC limit)."""
    air = _air(h, dev)
    idle, to = _rated(perf, air, mach)
    for lever in (0.0, 0.3, 0.7, 1.0):
        eng = Engines(perf)
        out = _settle(eng, lever, air, mach)
        assert out.thrust_n[0] == pytest.approx(idle + lever * (to - idle), rel=1e-6)
        assert max(out.thrust_n) <= to * (1 + 1e-12)
        assert eng.lever_for_thrust(out.thrust_n[0], air, mach) == pytest.approx(lever, abs=1e-6)
    eng = Engines(perf)
    out = _settle(eng, eng.lever_for_rating("max_climb", air, mach), air, mach)
    assert out.thrust_n[0] == pytest.approx(perf.max_thrust("max_climb", air.pressure_pa, air.temperature_k, mach),
                                            rel=1e-6)


def test_fuel_flow_is_the_performance_models(perf):
    """Running forward: Wf = perf.fuel_flow(T) (corrected SFC, eqs. 3.43-3.49) per engine."""
    air = _air(9000.0)
    eng = Engines(perf)
    out = _settle(eng, (0.2, 0.5, 0.8, 1.0), air, 0.78)
    for t, f in zip(out.thrust_n, out.fuel_flow_kg_s):
        assert f == pytest.approx(perf.fuel_flow(t, air.pressure_pa, air.temperature_k, 0.78), rel=1e-12)
    assert out.fuel_flow_kg_s == tuple(sorted(out.fuel_flow_kg_s))
    assert out.total_fuel_flow_kg_s == pytest.approx(sum(out.fuel_flow_kg_s))


def test_indications_rise_with_thrust_and_egt_with_oat(perf):
    """N1, N2, EGT, oil pressure rise with thrust; EGT at take-off thrust rises with OAT;
    idle and take-off anchors as in the engine_model section (sea level ISA, static)."""
    d = perf.engine_model
    air = _air()
    lo = _settle(Engines(perf, seed=1), 0.0, air, 0.0, seconds=60)
    hi = _settle(Engines(perf, seed=1), 1.0, air, 0.0, seconds=60)
    for key in ("n1_pct", "n2_pct", "egt_c", "oil_pressure_psi"):
        assert all(b > a for a, b in zip(getattr(lo, key), getattr(hi, key))), key
    assert lo.n1_pct[0] == pytest.approx(d.n1_idle_pct, abs=1.0)
    assert hi.n1_pct[0] == pytest.approx(d.n1_takeoff_pct, abs=1.0)
    assert hi.egt_c[0] == pytest.approx(d.egt_takeoff_c, abs=30.0)       # engine scatter: ~8 C
    hot = _settle(Engines(perf, seed=1), 1.0, _air(0.0, 15.0), 0.0, seconds=60)
    assert all(h > c + 30.0 for h, c in zip(hot.egt_c, hi.egt_c))
    assert all(o > 0.0 for o in hi.oil_pressure_psi)


def test_flameout_windmill_and_restart(perf):
    d = perf.engine_model
    air = _air(10000.0)
    eng = Engines(perf)
    _settle(eng, 0.8, air, 0.8, seconds=20)
    eng.fail(1, "flameout")
    out = _settle(eng, 0.8, air, 0.8, seconds=30)
    assert out.state[1] == "flameout" and out.thrust_n[1] == 0.0 and out.fuel_flow_kg_s[1] == 0.0
    assert out.n1_pct[1] == pytest.approx(d.windmill_n1_pct_per_mach * 0.8, rel=0.01)
    assert out.state[0] == "running" and out.thrust_n[0] > 0.0
    eng.fail(1, "restart")
    out = eng.step((0.8,) * 4, air, 0.8, DT)
    assert out.state[1] == "starting"
    out = _settle(eng, 0.0, air, 0.8, seconds=d.start_time_s + 1.0)
    assert out.state[1] == "running"
    out = _settle(eng, 0.0, air, 0.8, seconds=20)
    assert out.thrust_n[1] == pytest.approx(out.thrust_n[0], rel=1e-6)


def test_start_sequence_from_off(perf):
    d = perf.engine_model
    air = _air()
    eng = Engines(perf, running=False)
    out = eng.step((0.0,) * 4, air, 0.0, DT)
    assert set(out.state) == {"off"} and sum(out.thrust_n) == 0.0
    eng.start(2)
    n2, t, peak = [], 0.0, 0.0
    while t < d.start_time_s + 2.0:
        out = eng.step((0.0,) * 4, air, 0.0, DT)
        n2.append(out.n2_pct[2])
        peak = max(peak, out.egt_c[2])
        t += DT
    assert out.state == ("off", "off", "running", "off")
    assert all(b >= a - 1e-9 for a, b in zip(n2, n2[1:]))        # N2 rises through the start
    assert out.n2_pct[2] == pytest.approx(d.n2_idle_pct, abs=0.5)
    assert peak > d.egt_idle_c                                    # light-off EGT peak


def test_fire_flag_until_shutdown(perf):
    air = _air()
    eng = Engines(perf)
    _settle(eng, 0.5, air, 0.0, seconds=10)
    eng.fail(3, "fire")
    out = _settle(eng, 0.5, air, 0.0, seconds=2)
    assert out.fire[3] and out.state[3] == "fire" and out.thrust_n[3] == pytest.approx(out.thrust_n[0])
    eng.fail(3, "shutdown")
    out = _settle(eng, 0.5, air, 0.0, seconds=10)
    assert not out.fire[3] and out.state[3] == "off" and out.thrust_n[3] == 0.0 and out.fuel_flow_kg_s[3] == 0.0


def test_reversers(perf):
    """Lever < 0 on the ground: 2 s transit, then -fraction x forward thrust, only where a
    reverser is fitted (the A340-300 has them on engines 2 and 3 only); inhibited in the air."""
    d = perf.engine_model
    air = _air()
    eng = Engines(perf)
    out = eng.step((-1.0,) * 4, air, 0.15, DT, weight_on_wheels=True)
    assert not any(out.reverser_deployed)
    out = _settle(eng, -1.0, air, 0.15, seconds=60, weight_on_wheels=True)
    idle, to = _rated(perf, air, 0.15)
    for i in range(4):
        if d.reverser_fitted[i]:
            assert out.reverser_deployed[i]
            x = d.reverse_max_spool
            assert out.thrust_n[i] == pytest.approx(-d.reverse_thrust_fraction * (idle + x * x * (to - idle)), rel=1e-6)
        else:
            assert not out.reverser_deployed[i] and out.thrust_n[i] == pytest.approx(idle, rel=1e-9)
    air_eng = Engines(perf)
    out = _settle(air_eng, -1.0, _air(3000.0), 0.4, seconds=5, weight_on_wheels=False)
    assert not any(out.reverser_deployed) and min(out.thrust_n) > 0.0
    if perf.type == "a343":
        assert d.reverser_fitted == (False, True, True, False)


def test_deterministic_per_seed(perf):
    air = _air()
    a = _settle(Engines(perf, seed=7), 0.6, air, 0.1, seconds=5)
    b = _settle(Engines(perf, seed=7), 0.6, air, 0.1, seconds=5)
    c = _settle(Engines(perf, seed=8), 0.6, air, 0.1, seconds=5)
    assert a == b
    assert a.egt_c != c.egt_c and a.thrust_n == c.thrust_n     # scatter in indications, not thrust


def test_bad_input(perf):
    air = _air()
    eng = Engines(perf)
    with pytest.raises(ValueError, match=r"thrust_lever\[2\]"):
        eng.step((0.0, 0.0, float("nan"), 0.0), air, 0.0, DT)
    with pytest.raises(ValueError, match=r"thrust_lever\[0\]"):
        eng.step((1.5, 0.0, 0.0, 0.0), air, 0.0, DT)
    with pytest.raises(ValueError, match="thrust_lever"):
        eng.step((0.0,) * 3, air, 0.0, DT)
    with pytest.raises(ValueError, match="dt"):
        eng.step((0.0,) * 4, air, 0.0, 0.0)
    with pytest.raises(ValueError, match="mach"):
        eng.step((0.0,) * 4, air, float("nan"), DT)
    with pytest.raises(ValueError, match="kind"):
        eng.fail(0, "explode")
    with pytest.raises(ValueError, match="engine_index"):
        eng.fail(4, "fire")


# ---------------------------------------------------------------- oil, EGT and N1 sensor failures
def test_oil_quantity_holds_without_a_leak(perf):
    from flight_model.engines import OIL_QTY_QT

    eng = Engines(perf, seed=3)
    out = _settle(eng, 0.8, _air(7000.0), 0.78, seconds=60.0)
    assert all(abs(q - OIL_QTY_QT) <= 0.5 for q in out.oil_quantity_qt)
    assert out.n1_valid == (True,) * eng.n


def test_oil_leak_quantity_then_pressure_fall_over_minutes_then_the_engine_seizes(perf):
    from flight_model.engines import OIL_LEAK_QT_PER_MIN, OIL_PRESS_QTY_QT, OIL_STARVED_S

    eng = Engines(perf, seed=1)
    air = _air(7000.0)
    before = _settle(eng, 0.6, air, 0.78, seconds=20.0)
    q0, p0 = before.oil_quantity_qt[1], before.oil_pressure_psi[1]
    eng.fail(1, "oil_leak")
    out = _settle(eng, 0.6, air, 0.78, seconds=60.0)
    assert out.oil_quantity_qt[1] == pytest.approx(q0 - OIL_LEAK_QT_PER_MIN, abs=0.01)
    assert out.oil_pressure_psi[1] == pytest.approx(p0, abs=0.5), "pressure holds while the pump has oil"
    assert out.oil_quantity_qt[0] == before.oil_quantity_qt[0], "the other engines keep their oil"
    minutes_to_low = (q0 - OIL_PRESS_QTY_QT) / OIL_LEAK_QT_PER_MIN
    out = _settle(eng, 0.6, air, 0.78, seconds=(minutes_to_low - 1.0) * 60.0 + 30.0)
    q = out.oil_quantity_qt[1]
    assert 0.0 < q < OIL_PRESS_QTY_QT
    assert out.oil_pressure_psi[1] == pytest.approx(p0 * q / OIL_PRESS_QTY_QT, rel=0.05), "pressure falls with it"
    assert out.oil_temperature_c[1] > out.oil_temperature_c[0] + 1.0, "less oil runs hotter"
    out = _settle(eng, 0.6, air, 0.78, seconds=q / OIL_LEAK_QT_PER_MIN * 60.0 + OIL_STARVED_S - 2.0)
    assert out.oil_quantity_qt[1] == 0.0 and out.oil_pressure_psi[1] == 0.0 and out.state[1] == "running"
    out = _settle(eng, 0.6, air, 0.78, seconds=3.0)
    assert out.state[1] == "flameout" and out.thrust_n[1] == 0.0, "seized without oil"
    eng.fail(1, "restart")
    assert _settle(eng, 0.6, air, 0.78, seconds=2.0).state[1] == "flameout", "a seized engine does not start"


def test_oil_leak_rate_and_its_end(perf):
    eng = Engines(perf)
    air = _air(0.0)
    q0 = _settle(eng, 0.3, air, 0.2, seconds=5.0).oil_quantity_qt[0]
    eng.fail(0, "oil_leak", rate_qt_per_min=6.0)
    q1 = _settle(eng, 0.3, air, 0.2, seconds=30.0).oil_quantity_qt[0]
    assert q1 == pytest.approx(q0 - 3.0, abs=0.01)
    eng.clear(0, "oil_leak")
    assert _settle(eng, 0.3, air, 0.2, seconds=30.0).oil_quantity_qt[0] == q1, "the oil lost stays lost"


def test_egt_overtemp_adds_its_delta_while_fuel_burns(perf):
    from flight_model.engines import EGT_OVERTEMP_C

    eng = Engines(perf, seed=2)
    air = _air(7000.0)
    before = _settle(eng, 0.6, air, 0.78, seconds=60.0)
    eng.fail(2, "egt_overtemp")
    out = _settle(eng, 0.6, air, 0.78, seconds=20.0)
    assert out.egt_c[2] - before.egt_c[2] == pytest.approx(EGT_OVERTEMP_C, abs=1.0)
    assert out.egt_c[2] > 960.0, "over the red line at cruise thrust"
    assert out.egt_c[1] == pytest.approx(before.egt_c[1], abs=0.1) and out.thrust_n[2] == out.thrust_n[1]
    eng.clear(2, "egt_overtemp")
    eng.fail(3, "egt_overtemp", delta_c=100.0)
    out = _settle(eng, 0.6, air, 0.78, seconds=20.0)
    assert out.egt_c[2] == pytest.approx(before.egt_c[2], abs=1.0)
    assert out.egt_c[3] - before.egt_c[3] == pytest.approx(100.0, abs=1.0)
    eng.fail(3, "shutdown")
    out = _settle(eng, 0.6, air, 0.78, seconds=30.0)
    assert out.egt_c[3] < 300.0, "no fuel, no overtemperature"


def test_n1_sensor_failure_flags_the_n1_only(perf):
    eng = Engines(perf)
    air = _air(0.0)
    before = _settle(eng, 0.5, air, 0.2, seconds=60.0)
    eng.fail(0, "n1_sensor")
    out = _settle(eng, 0.5, air, 0.2, seconds=5.0)
    assert out.n1_valid == (False, True, True, True)
    assert out.thrust_n[0] == pytest.approx(before.thrust_n[0]) and out.state[0] == "running"
    eng.clear(0, "n1_sensor")
    assert _settle(eng, 0.5, air, 0.2, seconds=0.1).n1_valid == (True,) * eng.n


@pytest.mark.parametrize("kwargs", [{"rate_qt_per_min": 0.0}, {"rate_qt_per_min": 101.0}])
def test_bad_oil_leak_rates_are_refused(perf, kwargs):
    with pytest.raises(ValueError, match="rate_qt_per_min"):
        Engines(perf).fail(0, "oil_leak", **kwargs)


def test_bad_egt_delta_is_refused(perf):
    with pytest.raises(ValueError, match="delta_c"):
        Engines(perf).fail(0, "egt_overtemp", delta_c=-5.0)
