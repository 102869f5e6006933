"""The three FCCs flying the real plant, WSSS 02C -> WMKK 32L, in fast time (no ROS).

Sources: the real ADC cores, perfect IRS / FMC scripted from the plant's truth
(``fcc_harness``) and, for one flight, the real IRS cores; the plant's own radio
altimeters, ILS receivers, EECs, SFCC and LGCIU. Achieved numbers are printed
(``pytest -s``).

* nominal flights (several seeds): touchdown 300-600 m past the threshold, within 3 m of
  the centreline, sink under 3 ft/s; cruise altitude held within 50 ft; cross-track under
  0.1 nm on straight legs; no limit exceeded; no isolation with the sensors' noise;
* the failure matrix: every failure class (the FCC's own kinds and the bus-level silence
  and babble that stand for a killed / frozen process and a babbling transmitter) in one
  FCC at each phase (take-off, climb, cruise, descent, approach), the FCC and the axis
  rotating: isolated by both other channels within 1 s of the failure showing in the
  commands, no autopilot disconnect, attitude transient under 2 deg and altitude within
  100 ft of the same flight without the failure (from the same snapshot);
* a second failure: the autopilot disconnects with the warning, every channel drops
  ``channel_valid`` and the plant's crew takes over and flies on by hand (it lands the
  aircraft);
* MCP modes from the cruise: HDG SEL, FLCH with the altitude capture, V/S, ALT HOLD.
"""
import math
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
from fcc_harness import DEG, FT, KT, Flight, build_flight, flight_metrics  # noqa: E402

from fcc_node.laws import mid  # noqa: E402
from fcc_node.modes import Autoland, Autothrottle, Lateral, Vertical  # noqa: E402
from fcc_node.monitor import CHANNELS, FILTER_TAU_S, THRESHOLDS  # noqa: E402

pytestmark = pytest.mark.slow

NOMINAL = [(1, "scripted"), (2, "scripted"), (3, "real")]
PHASES = ("takeoff", "climb", "cruise", "descent", "approach")
WINDOW_S = 45.0
_CACHE: dict = {}


def _irs_available() -> bool:
    try:
        import irs_node.core  # noqa: F401
    except Exception:  # noqa: BLE001
        return False
    return True


# ---------------------------------------------------------------------------- flights
class Snapshots:
    """Takes a snapshot of the flight at the first frame of each phase trigger."""

    def __init__(self, fl: Flight):
        self.fl = fl
        self.taken: dict = {}

    def __call__(self) -> bool:
        fl = self.fl
        if fl.bed.engine.frame % 10 == 0 and len(self.taken) < len(PHASES):
            s = fl.plant.state
            guide = fl.fmc.guide            # the FMC's route and descent path
            phase = fl.plant.phase          # the flight's phase (from the bus)
            c = fl.cores["fcc_l"]
            want = None
            if "takeoff" not in self.taken and s.t_s >= 20.0:
                want = "takeoff"
            elif "climb" not in self.taken and s.height_agl_m >= 9000 * FT:
                want = "climb"
            elif "cruise" not in self.taken and phase == "cruise" and c.vnav_state == "level":
                # 25 s before the top of descent, so that the window holds the pitch-over
                dist = guide.distance_to_go(s) - guide._descent_path(s.h_m, inverse=True)
                if dist < 25.0 * s.ground_speed_m_s:
                    want = "cruise"
            elif "descent" not in self.taken and phase == "descent" and s.h_m < 11000 * FT:
                want = "descent"
            elif ("approach" not in self.taken and c.lat == Lateral.LOC and c.gs_dev is not None
                  and c.gs_dev > -90.0):
                want = "approach"
            if want:
                self.taken[want] = fl.snapshot()
        return fl.plant.finished


def nominal_flight(seed: int, irs: str):
    key = (seed, irs)
    if key not in _CACHE:
        fl = build_flight(seed=seed, irs=irs)
        snaps = Snapshots(fl) if (seed, irs) == NOMINAL[0] else None
        fl.run(2600.0, snaps or (lambda: fl.plant.finished))
        _CACHE[key] = (fl, flight_metrics(fl), snaps.taken if snaps else {})
    return _CACHE[key]


@pytest.fixture(scope="module", params=NOMINAL, ids=[f"seed{s}-{i}-irs" for s, i in NOMINAL])
def nominal(request):
    seed, irs = request.param
    if irs == "real" and not _irs_available():
        pytest.skip("the IRS core is not built")
    return nominal_flight(seed, irs)


@pytest.fixture(scope="module")
def snapshots():
    return nominal_flight(*NOMINAL[0])[2]


def test_nominal_flight(nominal):
    fl, m, _ = nominal
    print("\n", {k: v for k, v in m.items() if k not in ("isolated",)})
    assert m["completed"] and m["flown_by_fcc"], "the FCCs fly the whole flight, gate to stop"
    td = m["touchdown"]
    assert td["runway"] == "WMKK 32L" and td["on_runway"]
    assert 300.0 <= td["distance_m"] <= 600.0
    assert abs(td["lateral_m"]) < 3.0
    assert td["sink_ft_s"] < 3.0
    assert m["cruise_alt_error_ft"] < 50.0 and m["cruise_s"] > 60.0
    assert m["xtk_max_nm"] < 0.1 and m["xtk_samples"] > 1000
    # limits
    lo, hi = m["pitch_range_deg"]
    assert -10.0 <= lo and hi <= 20.0
    assert m["bank_max_deg"] <= 30.0
    nlo, nhi = m["load_factor_range"]
    assert 0.7 <= nlo and nhi <= 1.4
    assert m["cas_over_vmo_kt"] < 0 and m["mach_over_mmo"] < 0 and m["vfe_excess_kt"] < 0
    assert not m["tail_strike"] and not m["stalled"]
    # no nuisance isolation, with margin
    assert not any(m["isolated"].values()) and not m["redundancy_lost"]
    for axis, v in m["monitor_max"].items():
        assert v < 0.7 * THRESHOLDS[axis], f"nominal {axis} disagreement {v} too near the threshold"


def test_nominal_mode_sequence_and_annunciations(nominal):
    fl, _, _ = nominal
    seen = {x.modes for x in fl.log if x.modes}
    lat = {m[0] for m in seen}
    ver = {m[1] for m in seen}
    at = {m[2] for m in seen}
    assert {"TOGA", "LNAV", "LOC", "ROLLOUT"} <= lat
    assert {"TOGA", "VNAV_SPD", "ALT_CAP", "VNAV_PTH", "GS", "FLARE"} <= ver
    assert {"THR_REF", "HOLD", "SPD", "IDLE", "RETARD"} <= at
    ev = [e for _, e in fl.cores["fcc_l"].events]
    order = ["rotate", "lift-off", "LNAV", "autopilot engaged", "VNAV", "APP armed", "LOC capture", "G/S capture",
             "FLARE", "touchdown", "stopped"]
    missing = [o for o in order if not any(e.startswith(o) for e in ev)]
    assert not missing, f"{missing} not in {ev}"
    idx = [next(i for i, e in enumerate(ev) if e.startswith(o)) for o in order]
    assert idx == sorted(idx)
    # the autopilot engaged from 250 ft to the end of the roll-out, LAND 3 on the approach
    air = [x for x in fl.log if x.agl > 300 * FT and not x.on_ground]
    assert all(x.modes[3] for x in air)
    final = [x for x in fl.log if x.modes and x.modes[1] == "GS" and x.agl < 1400 * FT]
    assert final and all(x.autoland == Autoland.LAND_3 for x in final)


# ---------------------------------------------------------------------------- failures
# The axis of each command-lane failure per phase: every axis for every kind, and no thrust
# bias or hardover towards the stop the lever is already at (a +30 % bias on the take-off or
# climb lever is clipped to nothing by the stop: harmless and invisible).
AXIS = {"bias": ("pitch", "roll", "thrust", "pitch", "roll"),
        "noisy": ("roll", "pitch", "thrust", "roll", "thrust"),
        "hardover": ("thrust", "roll", "pitch", "thrust", "pitch")}


def _spec(kind: str, j: int, unit: str, axis: str = "") -> str:
    """The failure of a class at phase j (on ``axis``, else the table's); a thrust hardover
    runs to the stop away from the lever (idle at take-off, full on the descent)."""
    if kind in AXIS:
        axis = axis or AXIS[kind][j]
        tail = f",sign={-1 if j < 3 else 1}" if (kind == "hardover" and axis == "thrust") else ""
        return f"{unit}:{kind}@0:axis={axis}{tail}"
    if kind == "wrong_input":
        # a roll attitude error shows at half its size in the roll command (the lead term)
        return f"{unit}:wrong_input@0:input=pitch,value=5" if j % 2 == 0 else f"{unit}:wrong_input@0:input=roll,value=8"
    return f"{unit}:{kind}@0"


KINDS = ("bias", "hardover", "frozen", "noisy", "wrong_input", "silent", "babble")
MATRIX = [(kind, phase, CHANNELS[(i + j) % 3], "") for i, kind in enumerate(KINDS) for j, phase in enumerate(PHASES)]
# and noise on a lever held at its stop (THR REF in the climb): the stop clips half of it
MATRIX += [("noisy", "climb", "fcc_r", "thrust"), ("noisy", "takeoff", "fcc_l", "thrust")]


class Divergence:
    """Per FCC step: when does the failed channel's command first differ from the good ones'
    mid-value by more than the monitor threshold (|difference| filtered like the monitor)."""

    def __init__(self, fl: Flight, unit: str):
        self.fl, self.unit = fl, unit
        self.good = [u for u in CHANNELS if u != unit]
        self.filt = {a: 0.0 for a in THRESHOLDS}
        self.onset = None
        self.max_excess = 0.0

    def __call__(self) -> bool:
        fl = self.fl
        if fl.bed.engine.frame % 2 == 1 and self.onset is None:
            bad = fl.cores[self.unit].tx
            goods = [fl.cores[u].tx for u in self.good]
            if bad is not None and all(g is not None for g in goods):
                a = min(1.0, 0.04 / FILTER_TAU_S)
                for axis, key in (("pitch", "pitch"), ("roll", "roll"), ("thrust", "levers")):
                    b = bad[key][0] if axis == "thrust" else bad[key]
                    m = mid([(g[key][0] if axis == "thrust" else g[key]) for g in goods])
                    self.filt[axis] += a * (abs(b - m) - self.filt[axis])
                    if self.filt[axis] > THRESHOLDS[axis]:
                        self.onset = fl.t
        return False


def _window(snap: Flight, spec: str | None, seconds: float = WINDOW_S):
    fl = snap.snapshot()
    fl.every = 2
    t0 = fl.t
    div = None
    if spec:
        unit = spec.split(":")[0]
        div = Divergence(fl, unit)
        fl.fail(spec)
        fl.run(seconds, div)
    else:
        fl.run(seconds)
    return fl, t0, div


def _reference(snapshots, phase):
    key = ("ref", phase)
    if key not in _CACHE:
        _CACHE[key] = _window(snapshots[phase], None)[0]
    return _CACHE[key]


@pytest.mark.parametrize("kind,phase,unit,axis", MATRIX, ids=[f"{k}-{p}-{u}" + (f"-{a}" if a else "")
                                                              for k, p, u, a in MATRIX])
def test_single_failure_is_isolated_without_disconnect(snapshots, kind, phase, unit, axis):
    snap = snapshots[phase]
    ap0 = {u: snap.cores[u].ap_engaged for u in CHANNELS}
    ref = _reference(snapshots, phase)
    spec = _spec(kind, PHASES.index(phase), unit, axis)
    fl, t0, div = _window(snap, spec)
    good = [u for u in CHANNELS if u != unit]
    if kind == "frozen" and div.onset is None:
        # latent while the commands hold still (harmless: the good channels' mid-value is flown);
        # it is caught as soon as they move: fly on until they do
        _no_effect(fl, ref, spec)
        fl = fl.snapshot()
        div = Divergence(fl, unit)
        fl.run(400.0, lambda: div() or (div.onset is not None and fl.t > div.onset + 2.0))
        assert div.onset is not None
        print(f"\n{spec}: latent for {div.onset - t0:.0f} s, until the commands moved")
    # detected and isolated by both good channels
    iso = [fl.cores[u].monitor.isolated_at.get(unit) for u in good]
    assert all(t is not None for t in iso), f"{spec}: not isolated ({[fl.cores[u].monitor.report() for u in good]})"
    t_iso = max(iso)
    bus_level = kind in ("silent", "babble")
    onset = t0 if bus_level else (div.onset if div.onset is not None else t0)
    latency = t_iso - onset
    print(f"\n{spec:45s} {phase:9s} isolated {t_iso - t0:5.2f} s after the injection, {latency:4.2f} s after onset")
    assert 0.0 <= latency <= 1.0
    # only the failed channel, the failed channel takes itself out, the redundancy is kept
    for u in good:
        mon = fl.cores[u].monitor
        assert [c for c in CHANNELS if mon.isolated[c]] == [unit]
        assert not mon.redundancy_lost
        assert fl.cores[u].channel_ok()
        assert fl.status(u)["isolated_" + unit[-1]] == 1
        assert fl.t >= fl.cores[u].warning_until, "no disconnect warning"
        if ap0[u]:
            assert fl.cores[u].ap_engaged, "no autopilot disconnect"
    if not bus_level:
        assert not fl.cores[unit].channel_ok() and fl.status(unit)["channel_valid"] == 0
    assert all(x.flown_by == "fcc" for x in fl.log)
    if kind != "frozen" or fl.log[0].t - t0 < 1.0:
        _no_effect(fl, ref, spec)


def _no_effect(fl, ref, spec):
    """Attitude and altitude against the same window without the failure."""
    n = min(len(fl.log), len(ref.log))
    dth = max(abs(a.pitch - b.pitch) for a, b in zip(fl.log[:n], ref.log[:n])) / DEG
    dph = max(abs(a.roll - b.roll) for a, b in zip(fl.log[:n], ref.log[:n])) / DEG
    dh = max(abs(a.h - b.h) for a, b in zip(fl.log[:n], ref.log[:n])) / FT
    print(f"{spec:45s} transient pitch {dth:.2f} deg, roll {dph:.2f} deg, altitude {dh:.1f} ft")
    assert dth < 2.0 and dph < 2.0 and dh < 100.0


def test_partial_babble_is_harmless(snapshots):
    """A transmitter corrupting half its words: the good words still carry the right values;
    the receivers keep the last good word until it goes stale; the flight does not notice."""
    ref = _reference(snapshots, "cruise")
    fl, t0, _ = _window(snapshots["cruise"], "fcc_c:babble@0:fraction=0.5")
    assert not any(fl.cores[u].monitor.redundancy_lost for u in CHANNELS)
    assert all(fl.cores[u].ap_engaged for u in ("fcc_l", "fcc_r"))
    n = min(len(fl.log), len(ref.log))
    assert max(abs(a.h - b.h) for a, b in zip(fl.log[:n], ref.log[:n])) < 100 * FT


# ---------------------------------------------------------------------------- second failures
def _controllable(log, t_from, seconds):
    part = [x for x in log if t_from <= x.t <= t_from + seconds and not x.on_ground]
    assert part
    assert max(abs(x.roll) for x in part) < 35 * DEG
    assert all(-15 * DEG < x.pitch < 25 * DEG for x in part)
    assert all(0.5 < x.load_factor < 1.6 for x in part)
    return part


def test_second_failure_in_the_climb_disconnects_and_the_crew_flies_on(snapshots):
    fl = snapshots["climb"].snapshot()
    fl.fail("fcc_c:hardover@0:axis=pitch")
    fl.run(10.0)
    assert all(fl.cores[u].monitor.isolated["fcc_c"] for u in ("fcc_l", "fcc_r"))
    assert all(fl.cores[u].ap_engaged for u in ("fcc_l", "fcc_r"))
    h0 = fl.plant.state.h_m
    t1 = fl.t
    fl.fail("fcc_r:bias@0:axis=roll,value=6")
    warned = []

    def watch():
        warned.append(bool(fl.bed.value("fcc_l", "fma")["autopilot_disconnect_warning"]))
        return False

    fl.run(1.5, watch)
    for u in ("fcc_l", "fcc_r"):
        mon = fl.cores[u].monitor
        assert mon.redundancy_lost and mon.redundancy_lost_at - t1 < 1.0
        assert not fl.cores[u].ap_engaged
    assert any(warned), "the aural disconnect warning"
    assert all(fl.status(u)["channel_valid"] == 0 for u in CHANNELS)
    fl.run(120.0)
    assert fl.plant.flown_by == "crew", "the crew took over and flies by hand"
    assert any("take-over" in what for _, what in fl.plant.crew.log), "the crew's log (the EICAS has the alerts)"
    assert not fl.bed.value("fcc_l", "fma")["autopilot_disconnect_warning"], "the warning lasts a few seconds"
    part = _controllable(fl.log, t1, 120.0)
    lim = fl.plant.perf.limits
    assert all(x.cas < lim.vmo_cas for x in part) and min(x.cas for x in part) > 200 * KT
    assert part[-1].h > h0, "the crew climbs on towards the cruise level"
    print(f"\nsecond failure: redundancy lost {fl.cores['fcc_l'].monitor.redundancy_lost_at - t1:.2f} s after it, "
          f"pitch {min(x.pitch for x in part) / DEG:.1f}..{max(x.pitch for x in part) / DEG:.1f} deg")


def test_second_failure_on_the_approach_no_autoland_and_the_crew_lands(snapshots):
    fl = snapshots["approach"].snapshot()
    fl.fail("fcc_l:silent@0")
    fl.run(15.0)
    assert all(fl.cores[u].monitor.isolated["fcc_l"] for u in ("fcc_c", "fcc_r"))
    fl.run(300.0, lambda: (fl.cores["fcc_r"].h_rwy or 1e9) < 1300 * FT)
    land = []

    def watch():
        if fl.bed.engine.frame % 10 == 0:
            f = fl.bed.value("fcc_r", "fma")
            land.append((fl.t, f["autoland_status"], f["autopilot_disconnect_warning"]))
        return fl.plant.finished

    fl.run(10.0, watch)
    assert {a for _, a, _ in land} == {Autoland.LAND_2}, "fail-passive with two channels"
    t1 = fl.t
    fl.fail("fcc_c:noisy@0:axis=roll")
    fl.run(600.0, watch)
    after = [(a, w) for t, a, w in land if t > t1 + 1.5]
    assert any(w for _, w in after) and after[0][0] == Autoland.NO_AUTOLAND
    assert fl.cores["fcc_r"].monitor.redundancy_lost
    assert fl.plant.finished and fl.plant.flown_by == "crew"
    td = fl.plant.state.touchdown
    print(f"\ncrew landing after the second failure: {td.distance_past_threshold_m:.0f} m, "
          f"{td.lateral_offset_m:.1f} m, {td.sink_rate_m_s / FT:.1f} ft/s")
    assert td.on_runway and td.runway.name == "WMKK 32L"


# ---------------------------------------------------------------------------- MCP modes
def test_mcp_modes_from_the_cruise(snapshots):
    fl = snapshots["climb"].snapshot()
    fl.run(400.0, lambda: fl.cores["fcc_l"].vnav_state == "level" and fl.plant.phase == "cruise")
    fl.run(30.0)
    cores = fl.cores.values()
    hdg0 = fl.cores["fcc_l"].s.psi
    h0 = fl.cores["fcc_l"].s.h
    target_hdg = math.degrees(hdg0) + 30.0
    target_alt = h0 / FT - 3000.0
    for c in cores:
        c.select(lateral="HDG SEL", vertical="FLCH", heading_deg=target_hdg, altitude_ft=target_alt, speed_kt=300.0)
    seen = set()

    def watch():
        c = fl.cores["fcc_l"]
        seen.add((c.lat, c.ver, c.at))
        return False

    fl.run(200.0, watch)
    c = fl.cores["fcc_l"]
    assert (Lateral.HDG_SEL, Vertical.FLCH, Autothrottle.IDLE) in seen or (Lateral.HDG_SEL, Vertical.FLCH, Autothrottle.HOLD) in seen
    assert any(v == Vertical.ALT_CAP for _, v, _ in seen)
    assert c.ver == Vertical.ALT_HOLD and abs(c.s.h - target_alt * FT) < 50 * FT
    err = (math.degrees(c.s.psi) - target_hdg + 180.0) % 360.0 - 180.0
    assert abs(err) < 1.0
    assert abs(c.cas - 300 * KT) < 8 * KT
    # V/S up 1500 ft at 1000 ft/min, captured
    for cc in cores:
        cc.select(vertical="V/S", vs_fpm=1000.0, altitude_ft=target_alt + 1500.0)
    fl.run(30.0)
    assert abs(fl.plant.state.vertical_speed_m_s - 1000 * FT / 60) < 150 * FT / 60
    fl.run(120.0)
    assert c.ver == Vertical.ALT_HOLD and abs(c.s.h - (target_alt + 1500.0) * FT) < 50 * FT
    # and back to LNAV
    for cc in cores:
        cc.select(lateral="LNAV")
    fl.run(5.0)
    assert c.lat == Lateral.LNAV
    assert not any(cc.monitor.isolated[u] for cc in cores for u in CHANNELS)
