"""3-DOF dynamics: conservation, steady states, stall, inner loops, ground model, take-off
performance against published figures, bad input.

Where each comparison figure comes from is stated at the test. Physics identities (energy,
turn rate, trim) come from the thesis' eqs. 3.9, 3.26-3.29, 3.37, 3.59-3.65; published
aircraft figures from the documents named at the take-off test.
"""
import math

import pytest

from avionics_common import earth
from avionics_common.aircraft import load_aircraft
from avionics_common.atmosphere import StandardAtmosphere
from avionics_common.winds import ConstantWind
from flight_model.dynamics import (
    FT,
    KT,
    AircraftState,
    Controls,
    Dynamics,
    G,
    LiftModel,
    Runway,
    alpha_from_attitude,
    pitch_from_alpha,
    plant_defaults,
)

TYPES = ("b744", "a343")
DT = 0.02
RAD = math.radians
RWY = Runway(RAD(1.3), RAD(104.0), RAD(23.0), 7.0, 4000.0)


@pytest.fixture(scope="module", params=TYPES)
def perf(request):
    return load_aircraft(request.param)


@pytest.fixture(scope="module")
def atm():
    return StandardAtmosphere()


def _fuel(perf, kg):
    """kg spread over the tanks in proportion to their capacity."""
    cap = sum(t.capacity_kg for t in perf.tanks)
    return [kg * t.capacity_kg / cap for t in perf.tanks]


def _mass(perf, fuel):
    return perf.masses.oew + 30000.0 + sum(fuel)


def _cruise(perf, atm, h=10000.0, mach=0.8, bank=0.0, winds=None, fuel_kg=40000.0):
    dyn = Dynamics(perf, atm, winds)
    fuel = _fuel(perf, fuel_kg)
    m = _mass(perf, fuel)
    v = mach * atm.at_altitude(h).speed_of_sound_m_s
    pitch, thrust = dyn.trim(h, v, 0.0, bank, m)
    s = dyn.reset_in_flight(RAD(2.0), RAD(102.0), h, v, RAD(300.0), m, fuel, bank_rad=bank, pitch_rad=pitch,
                            thrust_n=thrust)
    return dyn, s, pitch, thrust


# ------------------------------------------------------------------------ conservation
def test_fuel_burned_equals_integral_of_fuel_flow(perf, atm):
    """Weight equation (eqs. 3.26-3.28): mass loss = sum(flow dt), to 1e-9 relative."""
    dyn, s, pitch, thrust = _cruise(perf, atm)
    m0, fuel0 = s.mass_kg, s.fuel_kg
    zfw = m0 - fuel0
    c = Controls(pitch, 0.0, (0.5,) * 4, 0, False, 0.0, 0.0)
    flows = []
    for k in range(30000):                     # 600 s, unequal and varying flows
        ff = tuple(1.0 + 0.1 * i + 0.3 * math.sin(0.01 * k + i) for i in range(4))
        flows.append(sum(ff) * DT)
        s = dyn.step(c, (thrust / 4,) * 4, ff, DT)
    burned = math.fsum(flows)
    assert abs((m0 - s.mass_kg) - burned) <= 1e-9 * burned
    assert abs(s.fuel_used_kg - burned) <= 1e-9 * burned
    assert abs(s.mass_kg - zfw - s.fuel_kg) <= 1e-6          # mass = ZFW + what the tanks hold
    assert abs(sum(s.fuel_by_tank_kg) - s.fuel_kg) <= 1e-6


def test_fuel_feed_order_centre_first_and_exhaustion(perf, atm):
    """Tanks empty in FUEL_FEED_ORDER (centre first); once dry, no more mass is lost."""
    dyn = Dynamics(perf, atm)
    names = [t.name for t in perf.tanks]
    fuel = [0.0] * len(names)
    ci = next(i for i, n in enumerate(names) if "center" in n)
    mains = [i for i, n in enumerate(names) if "main" in n or "inner" in n]
    fuel[ci] = 1000.0
    for i in mains:
        fuel[i] = 500.0
    m = perf.masses.oew + sum(fuel)
    h, v = 10000.0, 230.0
    pitch, thrust = dyn.trim(h, v, 0.0, 0.0, m)
    s = dyn.reset_in_flight(0.0, 0.0, h, v, 0.0, m, fuel, pitch_rad=pitch, thrust_n=thrust)
    c = Controls(pitch, 0.0, (0.5,) * 4, 0, False, 0.0, 0.0)
    for _ in range(400):                       # 8 s at 100 kg/s: 800 kg, all from the centre tank
        s = dyn.step(c, (thrust / 4,) * 4, (25.0,) * 4, DT)
    assert s.fuel_by_tank_kg[ci] == pytest.approx(200.0, abs=1e-6)
    assert all(s.fuel_by_tank_kg[i] == 500.0 for i in mains)
    for _ in range(2000):                      # far more than is left
        s = dyn.step(c, (thrust / 4,) * 4, (25.0,) * 4, DT)
    assert s.fuel_kg == 0.0
    assert s.mass_kg == pytest.approx(perf.masses.oew, abs=1e-6)
    assert s.fuel_used_kg == pytest.approx(sum(fuel), abs=1e-6)


def test_glide_energy_balance_has_no_drift(perf, atm):
    """Engines at zero thrust: E(t) - E(0) = -int(D V dt) (eq. 3.9 times V: dE/dt = -D V).

    E = m g h + m V^2 / 2 (air-relative V, no wind, constant mass). The test integrates D V
    with the trapezoidal rule from the states; an integrator with drift (explicit Euler
    gives about 1e-3 here) would fail the 1e-7 relative tolerance; Heun gives ~1e-11."""
    h0 = 10000.0
    dyn = Dynamics(perf, atm)
    fuel = _fuel(perf, 40000.0)
    m = _mass(perf, fuel)
    v = 200.0
    pitch, _ = dyn.trim(h0, v, RAD(-3.0), 0.0, m)
    s = dyn.reset_in_flight(0.0, 0.0, h0, v, 0.0, m, fuel, gamma_rad=RAD(-3.0), pitch_rad=pitch, thrust_n=0.0)
    c = Controls(pitch + 0.02, 0.0, (0.0,) * 4, 0, False, 0.0, 0.0)   # off-trim: a phugoid
    e0 = s.energy_j
    work, prev, worst = 0.0, s, 0.0
    for k in range(15000):                     # 300 s
        s = dyn.step(c, (0.0,) * 4, (0.0,) * 4, DT)
        work += 0.5 * DT * (prev.drag_n * prev.tas_m_s + s.drag_n * s.tas_m_s)
        prev = s
        if k % 500 == 499:
            worst = max(worst, abs(s.energy_j - e0 + work) / work)
    assert h0 - s.h_m > 1500.0                 # it really glided
    assert worst < 1e-7, f"energy balance error {worst:.2e} of the drag work"


# ------------------------------------------------------------------------ steady states
def test_level_cruise_at_trim_holds_altitude(perf, atm):
    """At the trim attitude and thrust (T cos a = D, L + T sin a = W: eq. 3.37 steady) the
    altitude and speed hold; 120 s, no fuel flow (constant weight)."""
    dyn, s, pitch, thrust = _cruise(perf, atm, h=10000.0, mach=0.8)
    h0, v0 = s.h_m, s.tas_m_s
    c = Controls(pitch, 0.0, (0.5,) * 4, 0, False, 0.0, 0.0)
    for _ in range(6000):
        s = dyn.step(c, (thrust / 4,) * 4, (0.0,) * 4, DT)
    assert abs(s.h_m - h0) < 0.05
    assert abs(s.tas_m_s - v0) < 0.005
    assert abs(s.load_factor - 1.0) < 1e-6
    # and the attitude is plausible: alpha = theta - gamma (wings level), a few degrees
    assert s.alpha_rad == pytest.approx(s.pitch_rad - s.gamma_rad, abs=1e-12)
    assert 0.0 < math.degrees(s.pitch_rad) < 5.0


@pytest.mark.parametrize("bank_deg,mach", [(15.0, 0.6), (25.0, 0.8), (30.0, 0.5)])
def test_coordinated_turn_rate_and_radius(perf, atm, bank_deg, mach):
    """Level coordinated turn at bank phi: turn rate g tan(phi) / V = g sqrt(n^2 - 1) / V
    (eqs. 3.60-3.63), load factor n = 1 / cos(phi) (3.61), radius V^2 / (g tan(phi)) (3.64-3.65)."""
    mu = RAD(bank_deg)
    dyn, s, pitch, thrust = _cruise(perf, atm, h=9000.0, mach=mach, bank=mu)
    v = s.tas_m_s
    c = Controls(pitch, mu, (0.5,) * 4, 0, False, 0.0, 0.0)
    chi0, n = s.heading_rad, 1500
    pts = [(s.lat_rad, s.lon_rad)]
    for _ in range(n):
        s = dyn.step(c, (thrust / 4,) * 4, (0.0,) * 4, DT)
    pts.append((s.lat_rad, s.lon_rad))
    rate = ((s.heading_rad - chi0) % (2 * math.pi)) / (n * DT)
    assert rate == pytest.approx(G * math.tan(mu) / v, rel=1e-9)
    assert s.load_factor == pytest.approx(1.0 / math.cos(mu), rel=1e-9)
    assert abs(s.h_m - 9000.0) < 0.05
    # radius from the chord between start and end: chord = 2 R sin(dchi / 2)
    rn, re = earth.radii(pts[0][0])
    dn = (pts[1][0] - pts[0][0]) * (rn + 9000.0)
    de = (pts[1][1] - pts[0][1]) * (re + 9000.0) * math.cos(pts[0][0])
    radius = math.hypot(dn, de) / (2.0 * math.sin(0.5 * rate * n * DT))
    assert radius == pytest.approx(v * v / (G * math.tan(mu)), rel=2e-4)


def test_alpha_attitude_relation():
    """Wings level alpha = theta - gamma exactly; banked, pitch_from_alpha inverts alpha_from_attitude."""
    for theta, gamma in ((0.1, 0.03), (-0.05, -0.07), (0.3, 0.2)):
        assert alpha_from_attitude(theta, gamma, 0.0) == pytest.approx(theta - gamma, abs=1e-15)
    for theta, gamma, mu in ((0.05, 0.0, 0.5), (0.12, 0.05, -0.6), (-0.02, -0.05, 0.3)):
        a = alpha_from_attitude(theta, gamma, mu)
        assert pitch_from_alpha(a, gamma, mu) == pytest.approx(theta, abs=1e-14)
    # level banked flight needs more alpha for the same pitch (cos(mu) < 1)
    assert alpha_from_attitude(0.05, 0.0, 0.6) > 0.05


def test_wind_adds_to_air_velocity_and_positions_use_wgs84_radii(perf, atm):
    """Ground velocity = air velocity + wind; lat/lon advance with earth.geodetic_rates (trapezoid)."""
    wind = ConstantWind(270.0, 30.0)           # from the west: blows east at 30 m/s
    dyn, s0, pitch, thrust = _cruise(perf, atm, winds=wind)
    c = Controls(pitch, 0.0, (0.5,) * 4, 0, False, 0.0, 0.0)
    s1 = dyn.step(c, (thrust / 4,) * 4, (0.0,) * 4, DT)
    for s in (s0, s1):
        vh = s.tas_m_s * math.cos(s.gamma_rad)
        assert s.v_north_m_s == pytest.approx(vh * math.cos(s.heading_rad), abs=1e-9)
        assert s.v_east_m_s == pytest.approx(vh * math.sin(s.heading_rad) + 30.0, abs=1e-9)
    r0 = earth.geodetic_rates(s0.lat_rad, s0.h_m, s0.v_north_m_s, s0.v_east_m_s, s0.v_down_m_s)
    r1 = earth.geodetic_rates(s1.lat_rad, s1.h_m, s1.v_north_m_s, s1.v_east_m_s, s1.v_down_m_s)
    assert s1.lat_rad - s0.lat_rad == pytest.approx(0.5 * DT * (r0[0] + r1[0]), rel=1e-9)
    assert s1.lon_rad - s0.lon_rad == pytest.approx(0.5 * DT * (r0[1] + r1[1]), rel=1e-9)


# ------------------------------------------------------------------------ stall
def test_lift_curve_is_capped_and_flattens_at_the_stall(perf):
    """CL <= CL_max always; the slope falls to zero approaching CL_max (no lift from more alpha)."""
    lift = LiftModel(perf)
    for flap in range(len(perf.detents)):
        clmax = perf.cl_max(perf.configuration(flap))
        alphas = [RAD(0.1 * i) for i in range(-100, 400)]
        cls = [lift.lift_coefficient(a, flap) for a in alphas]
        assert max(cls) <= clmax
        assert all(b >= a - 1e-15 for a, b in zip(cls, cls[1:]))      # never decreasing...
        assert cls[-1] == clmax and cls[-50] == clmax                 # ...but flat past the stall
        # slope near the cap is small against the linear slope
        i = next(k for k, c in enumerate(cls) if c > 0.999 * clmax)
        slope = (cls[i + 1] - cls[i - 1]) / (alphas[i + 1] - alphas[i - 1])
        assert slope < 0.15 * lift.cl_alpha    # sqrt(0.001 / 0.1) = 0.1 of the linear slope
        # the inverse used by the pilot
        for cl in (0.2, 0.5, 0.9 * clmax, 0.97 * clmax):
            assert lift.lift_coefficient(lift.alpha_for_cl(cl, flap), flap) == pytest.approx(cl, abs=1e-12)


def test_lift_never_exceeds_clmax_qs_when_pitching_into_a_stall(perf, atm):
    """Pitch up at constant thrust at low speed: L <= CL_max q S every frame; at the stall a
    further pitch-up brings no more lift."""
    dyn = Dynamics(perf, atm)
    fuel = _fuel(perf, 30000.0)
    m = _mass(perf, fuel)
    v = 1.35 * perf.stall_speed_cas(m, perf.configuration(0))      # sea level-ish: CAS ~ TAS
    pitch, thrust = dyn.trim(1000.0, v, 0.0, 0.0, m)
    s = dyn.reset_in_flight(0.0, 0.0, 1000.0, v, 0.0, m, fuel, pitch_rad=pitch, thrust_n=thrust)
    clmax = perf.cl_max(perf.configuration(0))
    s_area = perf.wing_area
    lifts, stalled_seen = [], False
    for k in range(3000):
        c = Controls(min(RAD(25.0), pitch + 0.003 * k), 0.0, (0.5,) * 4, 0, False, 0.0, 0.0)
        s = dyn.step(c, (thrust / 4,) * 4, (0.0,) * 4, DT)
        assert s.lift_n <= clmax * s.dynamic_pressure_pa * s_area * (1 + 1e-12)
        assert s.cl <= clmax
        if s.stalled:
            stalled_seen = True
            lifts.append((s.alpha_rad, s.cl))
    assert stalled_seen
    a_hi = [cl for a, cl in lifts if a > max(x for x, _ in lifts) - 0.01]
    assert all(cl == clmax for cl in a_hi)


# ------------------------------------------------------------------------ inner loops
def test_pitch_and_bank_inner_loops(perf, atm):
    """Pitch: second order, rate <= 3 deg/s; bank: first order, rate <= limit, |bank| <= 35 deg."""
    d = perf.handling
    dyn, s, pitch, thrust = _cruise(perf, atm)
    c = Controls(pitch + RAD(5.0), RAD(60.0), (0.5,) * 4, 0, False, 0.0, 0.0)
    prev = s
    t90 = None
    for k in range(1000):
        s = dyn.step(c, (thrust / 4,) * 4, (0.0,) * 4, DT)
        assert abs(s.pitch_rad - prev.pitch_rad) <= d.pitch_rate_max_rad_s * DT + 1e-12
        assert abs(s.bank_rad - prev.bank_rad) <= d.roll_rate_max_rad_s * DT + 1e-12
        assert abs(s.bank_rad) <= RAD(35.0) + 1e-12
        if t90 is None and s.pitch_rad - pitch >= 0.9 * RAD(5.0):
            t90 = (k + 1) * DT
        prev = s
    assert s.bank_rad == pytest.approx(RAD(35.0), abs=1e-6)
    assert s.pitch_rad == pytest.approx(pitch + RAD(5.0), abs=1e-4)
    # 5 deg at 3 deg/s needs 1.67 s at the rate limit; second order ~1 s on top
    assert 1.4 < t90 < 3.0


# ------------------------------------------------------------------------ ground
def test_ground_roll_friction_braking_and_stop(perf, atm):
    """On the ground dV/dt = (T cos(theta) - D - (mu_r + mu_b brakes) N) / m with
    N = m g - L - T sin(theta); the aircraft stops and stays stopped (no rolling back)."""
    d = perf.handling
    dyn = Dynamics(perf, atm)
    fuel = _fuel(perf, 30000.0)
    m = _mass(perf, fuel)
    s = dyn.reset_on_runway(RWY, m, fuel)
    thrust = 0.6 * perf.max_thrust("takeoff", 101325.0, 288.15, 0.0)
    c = Controls(0.0, 0.0, (0.6,) * 4, 0, True, 0.0, 0.0)
    while s.ground_speed_m_s < 50.0:
        s = dyn.step(c, (thrust,) * 4, (1.0,) * 4, DT)
    assert s.on_ground and s.weight_on_wheels and s.pitch_rad == 0.0
    along, cross = RWY.along_cross(s.lat_rad, s.lon_rad)
    assert abs(cross) < 0.01 and along > 0.0            # on the centreline
    # brakes on, idle thrust: compare the speed change with the force balance at mid-step
    c = Controls(0.0, 0.0, (0.0,) * 4, 0, True, 1.0, 1.0)
    idle = 5000.0
    prev = dyn.step(c, (idle,) * 4, (0.3,) * 4, DT)     # let the speedbrake start to move
    for _ in range(5):
        s = dyn.step(c, (idle,) * 4, (0.3,) * 4, DT)
        accel = (s.ground_speed_m_s - prev.ground_speed_m_s) / DT
        mid = lambda a, b: 0.5 * (a + b)
        n = mid(prev.normal_force_n, s.normal_force_n)
        force = 4 * idle - mid(prev.drag_n, s.drag_n) - (d.rolling_friction + d.braking_friction) * n
        assert accel == pytest.approx(force / mid(prev.mass_kg, s.mass_kg), rel=2e-3)
        prev = s
    while s.ground_speed_m_s > 0.0:
        s = dyn.step(c, (idle,) * 4, (0.3,) * 4, DT)
    for _ in range(200):
        s = dyn.step(c, (idle,) * 4, (0.3,) * 4, DT)
        assert s.ground_speed_m_s == 0.0


def test_tail_strike_flag_and_ground_pitch_limit(perf, atm):
    """Rotating past the tail-strike attitude on the ground is clamped there and flagged."""
    d = perf.handling
    dyn = Dynamics(perf, atm)
    fuel = _fuel(perf, 30000.0)
    s = dyn.reset_on_runway(RWY, _mass(perf, fuel), fuel)
    c = Controls(RAD(20.0), 0.0, (0.0,) * 4, 0, True, 0.0, 1.0)
    for _ in range(500):                        # stationary: it cannot lift off
        s = dyn.step(c, (0.0,) * 4, (0.0,) * 4, DT)
        assert s.pitch_rad <= d.tail_strike_pitch_rad
    assert s.on_ground and s.tail_strike


def test_takeoff_distance_and_initial_climb_against_published_figures(perf):
    """All-engines take-off at MTOW, sea level ISA, no wind, from the pilot's procedure.

    Published FAR take-off field lengths (MTOW, SL, ISA) as given in the brief:
      b744: 3,000-3,300 m, Boeing D6-58326-1 (747-400 Airplane Characteristics for Airport
            Planning), take-off runway length chart (875,000 lb, CF6-80C2B1F): taken 3,150 m;
      a343: about 3,000 m, Airbus A340 Aircraft Characteristics (AC), section 3-3-1.
    The FAR field length is max(1.15 x all-engines distance to 35 ft, engine-out distance,
    accelerate-stop) (FAR 25.113); the model has no engine-out case, so it must satisfy
    all-engines distance to 35 ft < FAR length, and 1.15 x that distance is compared with
    the FAR length within 20 % (for four-engine airliners the engine-out and the factored
    all-engines distances are close; the margin covers the performance data's estimates:
    thrust lapse, flap drag, the 1.10 VS1G rotation speed).
    Climb: FAR 25.121(b) requires a 3.0 % second-segment gradient with one of four engines
    out at V2, gear up, take-off flaps; a certified aircraft at MTOW at sea level ISA (not
    climb-limited there) meets it: (3/4 T - D) / W >= 0.030 at V2 + 10 kt.
    """
    from flight_model.scripted_flight import fly_scripted

    published = {"b744": 3150.0, "a343": 3000.0}[perf.type]
    fuel = [0.9 * t.capacity_kg for t in perf.tanks]
    log = fly_scripted(perf, mass_kg=perf.masses.mtow, fuel_by_tank_kg=fuel, cruise_altitude_m=7000.0,
                       cruise_mach=0.78, keep_every=25, max_time_s=110.0)
    d35 = log.takeoff_distance_35ft_m
    print(f"\n{perf.type}: all-engines distance to 35 ft {d35:.0f} m (x1.15 = {1.15 * d35:.0f} m, "
          f"published FAR {published:.0f} m), ground roll {log.liftoff.ground_roll_m:.0f} m, "
          f"lift-off {log.liftoff.cas_m_s / KT:.1f} kt CAS at {math.degrees(log.liftoff.pitch_rad):.1f} deg")
    assert d35 < published
    assert abs(1.15 * d35 / published - 1.0) < 0.20
    climb = [s for s in log.states if s.height_agl_m > 800 * FT and s.gear_position == 0.0][0]
    gradient_oei = (0.75 * climb.thrust_n - climb.drag_n) / (climb.mass_kg * G)
    roc = -climb.v_down_m_s
    print(f"{perf.type}: initial climb {roc / FT * 60:.0f} ft/min at {climb.cas_m_s / KT:.0f} kt, "
          f"all-engines gradient {(climb.thrust_n - climb.drag_n) / (climb.mass_kg * G):.3f}, "
          f"one-engine-out gradient {gradient_oei:.3f}")
    assert gradient_oei >= 0.030
    assert 5.0 < roc < 20.0      # 1,000-3,900 ft/min: a heavy airliner's initial climb
    assert not log.tail_strike


# ------------------------------------------------------------------------ bad input
def test_bad_input_raises_value_error_naming_the_quantity(perf, atm):
    dyn = Dynamics(perf, atm)
    fuel = _fuel(perf, 30000.0)
    m = _mass(perf, fuel)
    with pytest.raises(ValueError, match="mass_kg"):
        dyn.reset_on_runway(RWY, -1000.0, fuel)
    with pytest.raises(ValueError, match="mass_kg"):
        dyn.reset_on_runway(RWY, float("nan"), fuel)
    with pytest.raises(ValueError, match="fuel_by_tank_kg"):
        dyn.reset_on_runway(RWY, m, [-1.0] + fuel[1:])
    with pytest.raises(ValueError, match="fuel_by_tank_kg"):
        dyn.reset_on_runway(RWY, m, {"no_such_tank": 10.0})
    with pytest.raises(ValueError, match="flap_lever"):
        dyn.reset_on_runway(RWY, m, fuel, flap_lever=42)
    with pytest.raises(RuntimeError):
        dyn.step(Controls(), (0.0,) * 4, (0.0,) * 4, DT)
    dyn.reset_on_runway(RWY, m, fuel)
    good = Controls(0.0, 0.0, (0.0,) * 4, 0, True, 0.0, 0.0)
    z = (0.0,) * 4
    cases = [
        (Controls(float("nan"), 0.0, z, 0, True, 0.0, 0.0), z, z, DT, "pitch_attitude_cmd_rad"),
        (Controls(0.0, float("nan"), z, 0, True, 0.0, 0.0), z, z, DT, "bank_cmd_rad"),
        (Controls(0.0, 0.0, z, 9, True, 0.0, 0.0), z, z, DT, "flap_lever"),
        (Controls(0.0, 0.0, z, 1.5, True, 0.0, 0.0), z, z, DT, "flap_lever"),
        (Controls(0.0, 0.0, z, 0, True, float("nan"), 0.0), z, z, DT, "speedbrake"),
        (Controls(0.0, 0.0, z, 0, True, 0.0, 2.0), z, z, DT, "brakes"),
        (Controls(0.0, 0.0, z, 0, 1, 0.0, 0.0), z, z, DT, "gear_down"),
        (good, (0.0, 0.0, float("nan"), 0.0), z, DT, "engines_thrust_n"),
        (good, (0.0,) * 3, z, DT, "engines_thrust_n"),
        (good, z, (0.0, -1.0, 0.0, 0.0), DT, "fuel_flow_kg_s"),
        (good, z, z, 0.0, "dt"),
        (good, z, z, -0.02, "dt"),
        (good, z, z, float("nan"), "dt"),
    ]
    for c, t, f, dt, word in cases:
        with pytest.raises(ValueError, match=word):
            dyn.step(c, t, f, dt)
    with pytest.raises(ValueError, match="tas_m_s"):
        dyn.reset_in_flight(0.0, 0.0, 5000.0, 0.0, 0.0, m, fuel)


def test_deterministic(perf, atm):
    """Same inputs, same states, bit for bit (no global state)."""
    def run():
        dyn, s, pitch, thrust = _cruise(perf, atm, winds=ConstantWind(200.0, 15.0))
        for k in range(500):
            c = Controls(pitch + 0.01 * math.sin(0.01 * k), 0.2, (0.5,) * 4, 0, False, 0.0, 0.0)
            s = dyn.step(c, (thrust / 4,) * 4, (1.0,) * 4, DT)
        return s
    a, b = run(), run()
    assert a == b and isinstance(a, AircraftState)


def test_bench_flight_model_reports_rates():
    from flight_model.bench import bench_flight_model

    rows = bench_flight_model(steps=500)
    assert rows and all(set(r) == {"name", "value", "unit", "higher_is_better"} for r in rows)
    assert all(r["value"] > 0 and r["unit"] == "steps/s" for r in rows)
