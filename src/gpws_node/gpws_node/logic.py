"""The ground proximity warning computer's logic (Honeywell MK V/VII-style EGPWS), pure.

``Gpws.step(inputs, t_s)`` takes one :class:`GpwsInputs` (SI values, None = invalid) and
the time, and returns :class:`GpwsOutputs`: the one aural sounding, the warning lamp
(red PULL UP), the caution lamp (amber GND PROX) and the per-mode alert flags. No bus, no
clock, no randomness: the same inputs at the same times give the same outputs.

Modes (numbers and their sources in ``envelopes.yaml``, the Boeing "G" set):
1 excessive descent rate (SINK RATE, PULL UP); 2A/2B excessive terrain closure rate
(TERRAIN TERRAIN, PULL UP; TERRAIN with gear and flaps down or while regaining height);
3 altitude loss after take-off or go-around (DON'T SINK); 4A/4B/4C unsafe terrain
clearance (TOO LOW GEAR, TOO LOW FLAPS, TOO LOW TERRAIN); 5 below glideslope (GLIDESLOPE,
soft and hard); 6 altitude callouts, MINIMUMS and BANK ANGLE; the terrain clearance floor
around the runways (TOO LOW TERRAIN); the EGPWS terrain look-ahead (CAUTION TERRAIN,
TERRAIN TERRAIN PULL UP). Windshear (mode 7) is aircraft-specific and not public: absent.

States as the MK VIII emulation keeps them (FlightGear ``mk_viii.cxx``): *airborne* after
CAS > 60 kt and RA > 30 ft for 1 s, *on ground* when CAS < 40 kt and RA < 30 ft; *take-off
mode* from the ground (or, on an approach in landing configuration, below the Mode 4B
flaps height, so that a go-around is in take-off mode) until the terrain clearance (75 %
of the RA averaged over 15 s, peak-held) exceeds the Mode 4A floor.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import Sequence

from .envelopes import FT, Envelopes, load_envelopes
from .lookahead import LookAheadPredictor
from .runways import RunwayInfo
from .voice import VoicePlayer

EPS = 1e-9


@dataclass(frozen=True)
class GpwsInputs:
    """One step's inputs, SI; None = invalid or not available."""

    radio_altitude_m: float | None = None
    radio_altitude_failed: bool = False          # None with this False: no computed data (above range)
    baro_altitude_m: float | None = None         # barometric-corrected altitude (MSL)
    baro_altitude_rate_m_s: float | None = None  # up positive
    cas_m_s: float | None = None
    inertial_vertical_speed_m_s: float | None = None  # up positive
    roll_rad: float | None = None                # right wing down positive
    lat_rad: float | None = None
    lon_rad: float | None = None
    ground_speed_m_s: float | None = None
    track_rad: float | None = None               # true
    glideslope_ddm: float | None = None          # + = fly down (above the beam), as ARINC 429 label 174
    localizer_ddm: float | None = None           # + = fly right, as label 173
    flaps_landing: bool | None = None            # flap lever in a landing position
    gear_down: bool | None = None                # all gear down and locked
    autopilot_engaged: bool | None = None        # (the Boeing bank-angle set does not use it)
    decision_height_m: float | None = None       # radio minimums
    flap_override: bool = False                  # GND PROX FLAP OVRD switch (flaps taken as landing)
    glideslope_cancel: bool = False              # G/S INHIBIT push (momentary)
    terrain_inhibit: bool = False                # TERR OVRD switch: look-ahead and TCF off
    self_test: bool = False                      # GND PROX test push (momentary)


@dataclass(frozen=True)
class GpwsOutputs:
    aural: str | None                # the words sounding now
    aural_alert: str | None          # which alert they belong to
    warning_lamp: bool               # red PULL UP
    caution_lamp: bool               # amber GND PROX
    alerts: frozenset[str]           # every alert condition active now (per-mode flags)
    callout_ft: int | None           # the altitude callout sounding now
    airborne: bool
    takeoff_mode: bool
    glideslope_cancelled: bool
    self_test: bool
    booted: bool
    fault: bool                      # GPWS INOP
    terrain_database_valid: bool
    time_to_conflict_s: float | None
    closure_rate_m_s: float | None   # Mode 2 filtered terrain closure rate (+ = closing)
    fault_lamp: bool = False         # lit by the self-test

    def active(self, alert: str) -> bool:
        return alert in self.alerts


@dataclass
class _Derived:
    ra: float | None
    ra_failed: bool
    ra_high: bool          # no computed data, not failed: above the RA's range
    baro: float | None
    descent: float | None  # m/s, + = down (inertial vertical speed preferred)
    cas: float | None
    gs_dots: float | None  # dots below the beam (+ = below, fly up)
    loc_dots: float | None
    flaps: bool            # landing flaps or flap override
    real_flaps: bool
    gear: bool


class _Persist:
    """How long a condition has held (None while it does not)."""

    __slots__ = ("since",)

    def __init__(self):
        self.since: float | None = None

    def update(self, cond: bool, t: float) -> float | None:
        if not cond:
            self.since = None
            return None
        if self.since is None:
            self.since = t
        return t - self.since


@dataclass
class _Mode2Phase:
    started: float | None = None      # preface started
    pull_up: bool = False


@dataclass
class _State:
    ground: bool = True
    takeoff: bool = True
    airborne_timer: _Persist = field(default_factory=_Persist)
    tc_samples: deque = field(default_factory=deque)
    tc_value: float = 0.0
    tc_valid: bool = False
    left_ground_s: float | None = None   # Mode 2B: 60 s after take-off or go-around


class Gpws:
    """The GPWS/EGPWS computer. ``runways``: its runway database; ``terrain``: its terrain
    database (a :class:`avionics_common.terrain.Terrain`; None = no look-ahead)."""

    def __init__(self, envelopes: Envelopes | None = None, runways: Sequence[RunwayInfo] = (), terrain=None):
        self.env = envelopes or load_envelopes()
        self.runways = tuple(r for r in runways if r.length_m >= self.env.tcf.min_runway_length)
        self.terrain = terrain
        self.terrain_failed = False
        self.ra_input_failed = False
        self.computer_failed = False
        self.lookahead = LookAheadPredictor(self.env.lookahead, terrain, self.runways) if terrain is not None else None
        self.voice = VoicePlayer(self.env.aurals, self.env.event_stale_s)
        self._power_on_s: float | None = None
        self._reset_all()

    # ------------------------------------------------------------ state
    def _reset_all(self) -> None:
        self.s = _State()
        self.m1_sink = _Persist()
        self.m1_pull = _Persist()
        self.m1_sink_alert = False
        self.m1_tti_called: float | None = None
        self.m2_next_update: float | None = None
        self.m2_last: tuple[float, float] | None = None     # (ra, baro) at the last update
        self.m2_lp = [0.0, 0.0]                              # last input, last output
        self.m2_hp = [0.0, 0.0]
        self.closure: float | None = None
        self.m2a = _Mode2Phase()
        self.m2b = _Mode2Phase()
        self.m2a_gain: tuple[float, float] | None = None     # (started, baro altitude) of the altitude gain
        self.m3_peak: float | None = None
        self.m3_alert = False
        self.m3_loss_called = 0.0
        self.m4_alert: str | None = None
        self.m4_ra_called = 0.0
        self.m4c_alert = False
        self.m4c_ra_called = 0.0
        self.m5_soft = _Persist()
        self.m5_hard = _Persist()
        self.m5_soft_alert = False
        self.m5_soft_dots_called = 0.0
        self.gs_cancelled = False
        self._last_gs_cancel_input = False
        self.m6_issued = {ft: False for ft in self.env.mode6.callout_ft}
        self.m6_minimums_issued = False
        self.m6_prev_ra: float | None = None     # math.inf: above the RA's range
        self.bank_next = 0
        self.tcf_alert = False
        self.tcf_called = 0.0
        self.la_caution_since: float | None = None
        self.la_last_caution_call: float | None = None
        self.ttc: float | None = None
        self.self_test_started: float | None = None
        self._last_self_test_input = False
        self.voice.reset()

    def reposition(self, inp: GpwsInputs, t_s: float) -> None:
        """Synchronises the states with the present situation (a simulator reposition,
        MK VIII SPEC 6.0.5): airborne unless CAS <= 60 kt or RA <= 30 ft, take-off mode
        only on the ground; filters, timers and callouts start afresh."""
        self._reset_all()
        d = self._derive(inp)
        ag = self.env.air_ground
        airborne = d.cas is not None and d.cas > ag.airborne_cas and d.ra is not None and d.ra > ag.airborne_ra
        self.s.ground = not airborne
        self.s.takeoff = self.s.ground
        if not self.s.ground and d.ra is not None:
            self.m6_issued = {ft: d.ra <= ft * FT for ft in self.env.mode6.callout_ft}
        self.m6_prev_ra = math.inf if d.ra_high else d.ra  # no callout for heights not crossed
        if self._power_on_s is None:
            self._power_on_s = t_s - self.env.boot_time_s

    def powered_since(self, t_s: float) -> None:
        """The computer has had power since ``t_s`` (a flight that starts at the gate with
        the aircraft powered: the boot is long over)."""
        self._power_on_s = t_s

    # ------------------------------------------------------------ inputs
    def _derive(self, inp: GpwsInputs) -> _Derived:
        m5 = self.env.mode5
        ra_failed = inp.radio_altitude_failed or self.ra_input_failed
        ra = None if ra_failed or inp.radio_altitude_m is None else max(0.0, inp.radio_altitude_m)
        vs = inp.inertial_vertical_speed_m_s
        if vs is None:
            vs = inp.baro_altitude_rate_m_s
        gs = None if inp.glideslope_ddm is None else -inp.glideslope_ddm / m5.dot_ddm
        loc = None if inp.localizer_ddm is None else inp.localizer_ddm / m5.localizer_dot_ddm
        real_flaps = bool(inp.flaps_landing)
        return _Derived(ra, ra_failed, ra is None and not ra_failed, inp.baro_altitude_m,
                        None if vs is None else -vs, inp.cas_m_s, gs, loc,
                        real_flaps or inp.flap_override, real_flaps, bool(inp.gear_down))

    # ------------------------------------------------------------ step
    def step(self, inp: GpwsInputs, t_s: float) -> GpwsOutputs:
        if self._power_on_s is None:
            self._power_on_s = t_s
        tv = self.terrain is not None and not self.terrain_failed
        if self.computer_failed or t_s - self._power_on_s < self.env.boot_time_s - EPS:
            return self._quiet(booted=False, fault=True, terrain_valid=tv)
        d = self._derive(inp)
        self._air_ground(d, t_s)
        self._takeoff_mode(d, t_s)
        test = self._self_test(inp, t_s)
        if test is not None:
            return test
        alerts: set[str] = set()
        self._glideslope_cancel(inp, d)
        self._mode1(d, t_s, alerts)
        self._mode2(d, t_s, alerts)
        self._mode3(d, t_s, alerts)
        self._mode4(d, t_s, alerts)
        self._mode5(d, t_s, alerts)
        self._mode6(inp, d, t_s, alerts)
        self._tcf(inp, d, t_s, alerts)
        self._lookahead(inp, d, t_s, alerts, tv)
        continuous = {a for a in alerts if self.env.aurals[a].kind == "continuous"}
        sounding = self.voice.step(t_s, continuous)
        if sounding is not None and sounding.alert in ("minimums", "callout"):
            alerts.add(sounding.alert)  # one-shot messages are flagged while they sound
        warning = any(self.env.aurals[a].lamp == "warning" for a in alerts)
        caution = not warning and any(self.env.aurals[a].lamp == "caution" for a in alerts)
        fault = d.ra_failed or (not self.s.ground and (d.baro is None or d.cas is None))  # GPWS INOP
        return GpwsOutputs(
            aural=sounding.text if sounding else None, aural_alert=sounding.alert if sounding else None,
            warning_lamp=warning, caution_lamp=caution, alerts=frozenset(alerts),
            callout_ft=sounding.tag if sounding is not None and sounding.alert == "callout" else None,
            airborne=not self.s.ground, takeoff_mode=self.s.takeoff, glideslope_cancelled=self.gs_cancelled,
            self_test=False, booted=True, fault=fault, terrain_database_valid=tv,
            time_to_conflict_s=self.ttc, closure_rate_m_s=self.closure)

    def _quiet(self, booted: bool, fault: bool, terrain_valid: bool, **kw) -> GpwsOutputs:
        base = dict(aural=None, aural_alert=None, warning_lamp=False, caution_lamp=False, alerts=frozenset(),
                    callout_ft=None, airborne=not self.s.ground, takeoff_mode=self.s.takeoff,
                    glideslope_cancelled=self.gs_cancelled, self_test=False, booted=booted, fault=fault,
                    terrain_database_valid=terrain_valid, time_to_conflict_s=None, closure_rate_m_s=None)
        base.update(kw)
        return GpwsOutputs(**base)

    # ------------------------------------------------------------ air/ground, take-off mode
    def _air_ground(self, d: _Derived, t: float) -> None:
        ag, s = self.env.air_ground, self.s
        if s.ground:
            up = d.cas is not None and d.cas > ag.airborne_cas and d.ra is not None and d.ra > ag.airborne_ra
            held = s.airborne_timer.update(up, t)
            if held is not None and held >= ag.airborne_confirm_s - EPS:
                s.ground = False
                s.airborne_timer.since = None
                s.left_ground_s = t
        elif d.cas is not None and d.cas < ag.ground_cas and d.ra is not None and d.ra < ag.ground_ra:
            s.ground = True
            self._reset_terrain_clearance()
            if not s.takeoff:
                self._enter_takeoff(t)

    def _reset_terrain_clearance(self) -> None:
        self.s.tc_samples.clear()
        self.s.tc_value = 0.0

    def _enter_takeoff(self, t: float) -> None:
        s = self.s
        s.takeoff = True
        self._reset_terrain_clearance()
        s.left_ground_s = t   # Mode 2B after take-off (a go-around restarts it)
        self.m3_peak = None
        self.m6_issued = {ft: False for ft in self.m6_issued}
        self.m6_minimums_issued = False

    def _takeoff_mode(self, d: _Derived, t: float) -> None:
        s, m4 = self.s, self.env.mode4
        if d.ra is not None:  # terrain clearance: 75 % of RA averaged over 15 s, peak-held
            s.tc_samples.append((t, d.ra))
            while s.tc_samples and t - s.tc_samples[0][0] >= m4.c_average_s - EPS:
                s.tc_samples.popleft()
            mean = sum(v for _, v in s.tc_samples) / len(s.tc_samples)
            s.tc_value = max(s.tc_value, m4.c_clearance_factor * mean)
            s.tc_valid = True
        else:
            s.tc_valid = False
        if s.takeoff:
            if s.tc_valid and d.cas is not None and s.tc_value > m4.a_terrain_line(d.cas):
                s.takeoff = False
                self.m6_issued = {ft: False for ft in self.m6_issued}
                self.m6_minimums_issued = False
        elif d.ra is not None and d.ra < m4.b_flaps_ra and d.flaps and d.gear:
            self._enter_takeoff(t)

    # ------------------------------------------------------------ self-test
    def _self_test(self, inp: GpwsInputs, t: float) -> GpwsOutputs | None:
        pressed = inp.self_test and not self._last_self_test_input
        self._last_self_test_input = inp.self_test
        if self.self_test_started is None:
            if not (pressed and self.s.ground):
                return None
            self.self_test_started = t
            self.voice.reset()
        if not self.s.ground or (pressed and t > self.self_test_started):  # airborne or pushed again: cancelled
            self.self_test_started = None
            return None
        elapsed = t - self.self_test_started
        for step in self.env.self_test:
            if elapsed < step.duration_s - EPS:
                return self._quiet(booted=True, fault=step.fault_lamp, terrain_valid=self.terrain is not None
                                   and not self.terrain_failed, aural=step.aural, aural_alert="self_test" if step.aural else None,
                                   warning_lamp=step.warning_lamp, caution_lamp=step.caution_lamp, self_test=True,
                                   fault_lamp=step.fault_lamp)
            elapsed -= step.duration_s
        self.self_test_started = None
        return None

    # ------------------------------------------------------------ mode 1
    def _mode1(self, d: _Derived, t: float, alerts: set) -> None:
        m = self.env.mode1
        ok = (not self.s.ground and d.ra is not None and d.descent is not None and m.ra_min < d.ra < m.ra_max)
        bias = 0.0
        if ok and d.gs_dots is not None and d.gs_dots < 0:  # above the beam: less sensitive
            bias = min(m.gs_bias_max, -d.gs_dots * m.gs_bias_per_dot)
            if d.ra < m.gs_bias_full_below_ra:
                bias *= d.ra / m.gs_bias_full_below_ra
        sink_in = ok and d.ra < m.sink_rate_line(d.descent - bias)
        pull_in = ok and d.ra < m.pull_up_line(d.descent)
        held = self.m1_sink.update(sink_in, t)
        if held is not None and held >= m.sink_rate_confirm_s - EPS:
            alerts.add("mode1_sink_rate")
            tti = d.ra / d.descent  # the sink-rate line needs a descent
            if not self.m1_sink_alert or tti <= self.m1_tti_called * m.sink_rate_repeat_tti_factor:
                self.voice.ask("mode1_sink_rate", t)
                self.m1_tti_called = tti
            self.m1_sink_alert = True
        else:
            self.m1_sink_alert = False
        held = self.m1_pull.update(pull_in, t)
        saying_sink = self.voice.playing is not None and self.voice.playing.alert == "mode1_sink_rate"
        if held is not None and (held >= m.pull_up_confirm_s - EPS or saying_sink):
            alerts.add("mode1_pull_up")

    # ------------------------------------------------------------ mode 2
    def _closure_filter(self, d: _Derived, t: float) -> None:
        f = self.env.mode2.filter
        if self.m2_next_update is not None and t < self.m2_next_update - EPS:
            return
        elapsed = None if self.m2_next_update is None else t - (self.m2_next_update - f.update_s)
        self.m2_next_update = t + f.update_s
        if d.ra is None or d.baro is None:
            self.m2_lp, self.m2_hp, self.m2_last, self.closure = [0.0, 0.0], [0.0, 0.0], None, None
            return
        last, self.m2_last = self.m2_last, (d.ra, d.baro)
        if last is None or not elapsed:
            self.closure = None
            return
        ra_rate = -(d.ra - last[0]) / elapsed
        baro_rate = -(d.baro - last[1]) / elapsed
        on_gs = d.gs_dots is not None and abs(d.gs_dots) <= f.on_glideslope_dots
        cfg = "gear_and_flaps" if d.gear and d.flaps else "gear_or_flaps" if d.gear or d.flaps else "clean"
        lim = f.limits[(on_gs, cfg)]
        if lim is not None:
            ra_rate = min(max(ra_rate, lim[0]), lim[1])
        a0, a1, b1 = f.lowpass
        lp = a0 * ra_rate + a1 * self.m2_lp[0] + b1 * self.m2_lp[1]
        self.m2_lp = [ra_rate, lp]
        a0, a1, b1 = f.highpass
        hp = a0 * baro_rate + a1 * self.m2_hp[0] + b1 * self.m2_hp[1]
        self.m2_hp = [baro_rate, hp]
        self.closure = lp + hp

    def mode2a_inside(self, ra: float, closure: float, cas: float) -> bool:
        """The Mode 2A envelope alone (flaps not in landing, no G/S, not just after take-off)."""
        m = self.env.mode2
        return m.a_ra_min < ra < min(m.a_upper_limit(cas), m.a_line(closure))

    def mode2b_inside(self, ra: float, closure: float, descent: float | None, flaps: bool) -> bool:
        m = self.env.mode2
        floor = m.b_ra_min_flaps_down(descent if descent is not None else 0.0) if flaps else m.b_ra_min_flaps_up
        return floor < ra < m.b_ra_max and ra < m.b_line(closure)

    def _mode2(self, d: _Derived, t: float, alerts: set) -> None:
        m = self.env.mode2
        self._closure_filter(d, t)
        s = self.s
        after_takeoff = s.left_ground_s is not None and t - s.left_ground_s < m.b_after_takeoff_s - EPS
        b_cond = d.flaps or (d.gs_dots is not None and abs(d.gs_dots) < m.filter.on_glideslope_dots) or after_takeoff
        valid = not s.ground and d.ra is not None and self.closure is not None
        a_in = valid and not b_cond and d.cas is not None and self.mode2a_inside(d.ra, self.closure, d.cas)
        b_in = valid and b_cond and d.descent is not None and self.mode2b_inside(d.ra, self.closure, d.descent, d.flaps)
        # 2A: preface, then PULL UP; on leaving after > 3 s inside, TERRAIN until height regained
        if a_in:
            self.m2a_gain = None
            self._mode2_phase(self.m2a, t, alerts)
        else:
            if self.m2a.started is not None:
                long_enough = t - self.m2a.started > m.a_gain_after_inside_s + EPS
                if long_enough and not s.ground and not d.flaps and d.ra is not None and d.baro is not None:
                    self.m2a_gain = (t, d.baro)
                self.m2a = _Mode2Phase()
            if self.m2a_gain is not None:
                t0, h0 = self.m2a_gain
                if (s.ground or d.flaps or d.ra is None or d.baro is None or t - t0 >= m.a_gain_max_s - EPS
                        or d.baro - h0 >= m.a_gain_altitude - EPS):
                    self.m2a_gain = None
                elif self.closure is not None and self.closure > 0:
                    alerts.add("mode2_terrain")
        # 2B: the same, but only TERRAIN with gear and flaps both down
        if b_in and not (d.gear and d.flaps):
            self._mode2_phase(self.m2b, t, alerts)
        else:
            self.m2b = _Mode2Phase()
            if b_in:
                alerts.add("mode2_terrain")

    def _mode2_phase(self, phase: _Mode2Phase, t: float, alerts: set) -> None:
        if phase.started is None:
            phase.started = t
        if not phase.pull_up and t - phase.started >= self.env.mode2.a_pull_up_after_s - EPS:
            phase.pull_up = True
        alerts.add("mode2_pull_up" if phase.pull_up else "mode2_preface")

    # ------------------------------------------------------------ mode 3
    def _mode3(self, d: _Derived, t: float, alerts: set) -> None:
        m = self.env.mode3
        s = self.s
        if not s.takeoff or d.baro is None or d.ra is None or d.ra >= m.ra_max:
            self.m3_peak = None
        elif self.m3_peak is None or d.baro > self.m3_peak:
            self.m3_peak = d.baro
        inside, loss = False, 0.0
        if (self.m3_peak is not None and not s.ground and not (d.gear and d.flaps) and d.descent is not None
                and d.descent > 0 and m.ra_min < d.ra < m.ra_max):
            loss = self.m3_peak - d.baro
            inside = loss > m.allowed_loss(d.ra)
        if inside:
            alerts.add("mode3_dont_sink")
            if not self.m3_alert or loss >= self.m3_loss_called * m.repeat_loss_factor:
                self.voice.ask("mode3_dont_sink", t)
                self.m3_loss_called = loss
        self.m3_alert = inside

    # ------------------------------------------------------------ mode 4
    def mode4_floor_4a(self, cas: float) -> float:
        """The Mode 4A TOO LOW TERRAIN floor (also the 4C limit and the take-off-mode exit)."""
        return self.env.mode4.a_terrain_line(cas)

    def _mode4(self, d: _Derived, t: float, alerts: set) -> None:
        m = self.env.mode4
        s = self.s
        which, floor = None, 0.0
        if not s.ground and not s.takeoff and d.ra is not None and d.cas is not None and d.ra > m.ra_min:
            use_b = d.gear or d.flaps
            below_cas = m.b_flaps_below_cas if use_b else m.a_gear_below_cas
            low_ra = m.b_flaps_ra if use_b else m.a_gear_ra
            if d.cas < below_cas:
                if d.gear:
                    if not d.flaps and d.ra < low_ra:
                        which, floor = "mode4_too_low_flaps", low_ra
                elif d.ra < low_ra:
                    which, floor = "mode4_too_low_gear", low_ra
            else:
                floor = (m.b_terrain_line if use_b else m.a_terrain_line)(d.cas)
                if d.ra < floor:
                    which = "mode4_too_low_terrain"
        if which is not None:
            alerts.add(which)
            if which != self.m4_alert or d.ra <= self.m4_ra_called * m.repeat_ra_factor:
                self.voice.ask(which, t)
                self.m4_ra_called = d.ra
        self.m4_alert = which
        # 4C: after take-off, below 75 % of the height gained (averaged, peak-held)
        inside = (not s.ground and s.takeoff and d.ra is not None and s.tc_valid and d.cas is not None
                  and d.ra > m.ra_min and not (d.gear and d.flaps) and d.ra < self.mode4_floor_4a(d.cas)
                  and d.ra < s.tc_value)
        if inside:
            alerts.add("mode4c_too_low_terrain")
            if not self.m4c_alert or d.ra <= self.m4c_ra_called * m.repeat_ra_factor:
                self.voice.ask("mode4c_too_low_terrain", t)
                self.m4c_ra_called = d.ra
        self.m4c_alert = inside

    # ------------------------------------------------------------ mode 5
    def _glideslope_cancel(self, inp: GpwsInputs, d: _Derived) -> None:
        m = self.env.mode5
        pressed = inp.glideslope_cancel and not self._last_gs_cancel_input
        self._last_gs_cancel_input = inp.glideslope_cancel
        in_band = d.gs_dots is not None and d.ra is not None and m.cancel_ra_min <= d.ra <= m.cancel_ra_max
        if pressed and in_band:
            self.gs_cancelled = True
        elif self.gs_cancelled and not in_band:
            self.gs_cancelled = False

    def mode5_soft_inside(self, ra: float, dots: float, descent: float | None, extra_dots: float = 0.0) -> bool:
        m = self.env.mode5
        if not (ra > m.soft_ra_min and dots > m.soft_dots + extra_dots):
            return False
        if ra < m.soft_desensitised_below:
            return ra > m.soft_desensitised(dots - extra_dots)
        upper = m.soft_upper_limit(descent) if descent is not None else m.soft_upper_limit.ys[-1]
        return ra < upper

    def mode5_hard_inside(self, ra: float, dots: float) -> bool:
        m = self.env.mode5
        if not (m.hard_ra_min < ra < m.hard_ra_max and dots > m.hard_dots):
            return False
        return ra > m.hard_desensitised(dots) if ra < m.hard_desensitised_below else True

    def _mode5(self, d: _Derived, t: float, alerts: set) -> None:
        m = self.env.mode5
        s = self.s
        armed = (not s.ground and d.ra is not None and d.gs_dots is not None and not self.gs_cancelled and d.gear
                 and (not s.takeoff or d.flaps)
                 and (d.ra >= m.localizer_check_below or d.loc_dots is None or abs(d.loc_dots) < m.localizer_dots))
        hard = armed and self.mode5_hard_inside(d.ra, d.gs_dots)
        soft = armed and self.mode5_soft_inside(d.ra, d.gs_dots, d.descent)
        held = self.m5_hard.update(hard, t)
        if held is not None and held >= m.hard_confirm_s - EPS:
            alerts.add("mode5_hard")
        held = self.m5_soft.update(soft, t)
        if held is not None and held >= m.soft_confirm_s - EPS:
            alerts.add("mode5_soft")
            if not self.m5_soft_alert or d.gs_dots >= self.m5_soft_dots_called + m.soft_repeat_dots - EPS:
                self.voice.ask("mode5_soft", t)
                self.m5_soft_dots_called = d.gs_dots
            self.m5_soft_alert = True
        else:
            self.m5_soft_alert = False

    # ------------------------------------------------------------ mode 6
    def _near_minimums(self, callout: float, ra: float, dh: float | None) -> bool:
        m = self.env.mode6
        if dh is None:
            return False
        diff = callout - dh
        if ra >= 200 * FT:
            return abs(diff) <= m.near_minimums_above_200 + EPS
        return m.near_minimums_below_200[0] - EPS <= diff <= m.near_minimums_below_200[1] + EPS

    def _smart_500_inhibit(self, d: _Derived) -> bool:
        """Smart 500: no FIVE HUNDRED on a precision approach (G/S and localizer within 2 dots)."""
        if d.gs_dots is None or self.gs_cancelled:
            return False
        dots = d.loc_dots if d.loc_dots is not None else d.gs_dots
        return abs(dots) <= 2.0

    def _mode6(self, inp: GpwsInputs, d: _Derived, t: float, alerts: set) -> None:
        m = self.env.mode6
        s = self.s
        prev = self.m6_prev_ra
        now = math.inf if d.ra_high else d.ra
        self.m6_prev_ra = now
        if not s.takeoff and now is not None:  # re-armed above 1000 ft RA (callouts above it: above themselves)
            for ft in self.m6_issued:
                if now > max(m.rearm_above, ft * FT * (1.0 + m.rearm_hysteresis)):
                    self.m6_issued[ft] = False
            if now > m.rearm_above:
                self.m6_minimums_issued = False
        if not s.ground and d.ra is not None:
            crossed = [ft for ft in m.callout_ft
                       if not self.m6_issued[ft] and d.ra <= ft * FT and (prev is None or prev > ft * FT)]
            if crossed:
                lowest = min(crossed)
                for ft in self.m6_issued:  # lock out this one and every callout above it
                    if ft >= lowest:
                        self.m6_issued[ft] = True
                h = lowest * FT
                band = m.band_above_150 if d.ra > 150 * FT else m.band_below_150
                if (d.ra >= h - band - EPS and not self._near_minimums(h, d.ra, inp.decision_height_m)
                        and not (m.smart_500 and lowest == 500 and self._smart_500_inhibit(d))):
                    text, duration = self.env.callout_voices[lowest]
                    self.voice.ask("callout", t, text, duration, tag=lowest)
            dh = inp.decision_height_m
            if (m.minimums and dh is not None and d.gear and not self.m6_minimums_issued and d.ra <= dh
                    and (prev is None or prev > dh)):
                self.m6_minimums_issued = True
                self.voice.ask("minimums", t)
        # bank angle (Boeing option): BANK ANGLE past each threshold, re-armed below the reset angle
        if not s.ground and inp.roll_rad is not None:
            roll = abs(inp.roll_rad)
            if roll < m.bank_reset:
                self.bank_next = 0
            passed = self.bank_next
            while passed < len(m.bank_thresholds) and roll > m.bank_thresholds[passed]:
                passed += 1
            if passed > self.bank_next:
                self.bank_next = passed
                self.voice.ask("bank_angle", t)
            if roll > m.bank_thresholds[0]:
                alerts.add("bank_angle")
        else:
            self.bank_next = 0

    # ------------------------------------------------------------ terrain clearance floor
    def nearest_runway(self, lat: float, lon: float) -> tuple[RunwayInfo, float] | None:
        """The runway whose envelope edge is nearest, and the distance to that edge (m)."""
        best = None
        k = self.env.tcf.runway_margin
        for rw in self.runways:
            x, y = rw.centre_frame(lat, lon)
            edge = math.hypot(x, y) - 0.5 * rw.length_m - k
            if best is None or edge < best[1]:
                best = (rw, edge)
        return best

    def tcf_floor(self, lat: float, lon: float) -> float | None:
        """The TCF floor (RA, m) at a position; None where there is none (over the runway)."""
        c = self.env.tcf
        near = self.nearest_runway(lat, lon)
        if near is None:
            return c.outer.ys[-1]
        rw, edge = near
        if edge >= c.outer.xs[0]:
            return c.outer(edge)
        x, y = rw.centre_frame(lat, lon)
        half = 0.5 * rw.length_m
        in_triangle = abs(y) <= abs(x) - half  # the 45-deg wedges beyond each end
        if in_triangle:
            return c.triangle(edge) if edge >= c.triangle_min else None
        in_bias_area = abs(x) <= half + c.runway_margin and abs(y) <= 0.5 * rw.width_m + c.runway_margin
        return None if in_bias_area else c.abeam_ra

    def _tcf(self, inp: GpwsInputs, d: _Derived, t: float, alerts: set) -> None:
        c = self.env.tcf
        value = None
        if (not self.s.ground and not inp.terrain_inhibit and d.ra is not None and d.ra > c.ra_min
                and inp.lat_rad is not None and inp.lon_rad is not None):
            floor = self.tcf_floor(inp.lat_rad, inp.lon_rad)
            if floor is not None and d.ra < floor:
                value = d.ra
            elif d.baro is not None and self.runways:  # runway field clearance floor
                rw, edge = self.nearest_runway(inp.lat_rad, inp.lon_rad)
                # not within the runway's envelope edge: over the runway the floor is 0 and a few
                # metres of static-source error in the flare would sound TOO LOW TERRAIN at touchdown
                if 0.0 < edge <= c.field_max:
                    above = d.baro - rw.elevation_m
                    if above < c.field_floor(max(edge, 0.0)):
                        value = max(above, 0.0)
        if value is not None:
            alerts.add("tcf_too_low_terrain")
            if not self.tcf_alert or value <= self.tcf_called * c.repeat_ra_factor:
                self.voice.ask("tcf_too_low_terrain", t)
                self.tcf_called = value
        self.tcf_alert = value is not None

    # ------------------------------------------------------------ look-ahead
    def _lookahead(self, inp: GpwsInputs, d: _Derived, t: float, alerts: set, terrain_valid: bool) -> None:
        la = self.env.lookahead
        self.ttc = None
        vs = None if d.descent is None else -d.descent
        if (terrain_valid and self.lookahead is not None and not self.s.ground and not inp.terrain_inhibit
                and None not in (inp.lat_rad, inp.lon_rad, d.baro, inp.ground_speed_m_s, inp.track_rad, vs)):
            self.ttc = self.lookahead.time_to_conflict(inp.lat_rad, inp.lon_rad, d.baro, inp.ground_speed_m_s,
                                                       inp.track_rad, vs)
        if self.ttc is not None and self.ttc <= la.warning_time_s + EPS:
            alerts.add("lookahead_warning")
            self.la_caution_since = None
        elif self.ttc is not None and self.ttc <= la.caution_time_s + EPS:
            alerts.add("lookahead_caution")
            if self.la_caution_since is None:
                self.la_caution_since = t
                self.la_last_caution_call = None
            if self.la_last_caution_call is None or t - self.la_last_caution_call >= la.caution_repeat_s - EPS:
                self.voice.ask("lookahead_caution", t)
                self.la_last_caution_call = t
        else:
            self.la_caution_since = None
