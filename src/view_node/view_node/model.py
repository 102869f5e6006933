"""What the page shows, from bus words only: bus health, a unit's labels and ports, the
cockpit displays. Pure (no ROS): the bridge node, the replay and the tests feed it
:class:`~avionics_bus.runner.Message` frames and fault events.

Bus health (one colour per bus, :data:`HEALTH`), judged in simulated time:
``none``   never heard (not built, not running);
``ok``     frames arriving, every label fresh and in normal operation;
``degraded`` some label in functional test, or no longer refreshed by its transmitter
           (stale in the bus's own frames); no computed data alone is normal (counted);
``failed`` a label says failure warning, or the unit has an active injected fault;
``silent`` no frame for longer than the bus's slowest label may be stale (a killed,
           frozen or silenced unit).
"""
from __future__ import annotations

import math
from collections import deque

from avionics_bus.a429 import Status
from avionics_bus.receiver import Receiver
from avionics_bus.runner import InputSide, Message, SharedBus
from avionics_bus.units import from_si

HEALTH = {"none": "#aaaaaa", "ok": "#2a9d3a", "degraded": "#e0a000", "failed": "#d62828", "silent": "#d62828"}
RATE_WINDOW_S = 2.0
SILENT_ALLOWANCE_S = 0.5     # units may lag the plant's clock by a few frames
TRAIL_EVERY_S = 5.0
TRAIL_POINTS = 720
NO_CDU = ("No CDU screen heard from this FMC (its /<fmc>/cdu/screen topic; a recording carries none), so the "
          "keys are off; shown instead: what the FMC's own bus says.")

# display sources as a captain's instruments select them (first = own side)
PFD_PORTS = {
    "inertial": ("irs", ["irs_l", "irs_c", "irs_r"], ["pitch_angle", "roll_angle", "true_heading", "magnetic_heading",
                                                       "track_angle_true", "ground_speed", "inertial_vertical_velocity",
                                                       "present_position_latitude", "present_position_longitude",
                                                       "wind_speed", "wind_direction_true"]),
    "air_data": ("adc", ["adc_1", "adc_3", "adc_2"], ["computed_airspeed", "mach", "baro_corrected_altitude",
                                                       "pressure_altitude", "altitude_rate", "max_allowable_airspeed"]),
    "autoflight": ("fcc", ["fcc_l", "fcc_c", "fcc_r"], ["fma"]),
    "ils": ("ils", ["ils_1", "ils_3", "ils_2"], ["localizer_deviation", "glideslope_deviation", "runway_heading"]),
    "radio_altitude": ("ra", ["ra_1", "ra_3", "ra_2"], ["radio_height"]),
    "guidance": ("fmc", ["fmc_l", "fmc_r"], ["target_airspeed", "target_altitude", "target_mach", "v1", "vr", "v2",
                                              "vref", "fmc_latitude", "fmc_longitude", "desired_track",
                                              "distance_to_go", "cross_track_distance", "fmc_status",
                                              "actual_navigation_performance", "time_to_go"]),
    "dme": ("dme", ["dme_1", "dme_2"], ["dme_distance", "dme_frequency"]),
    "vor": ("vor", ["vor_1", "vor_2"], ["vor_omnibearing", "vor_frequency"]),
}
PHASES = ["PREFLIGHT", "TAKEOFF", "CLIMB", "CRUISE", "DESCENT", "APPROACH", "DONE"]


def _fmt(value, unit: str):
    if isinstance(value, dict):
        return " ".join(f"{k}={v}" for k, v in value.items())
    if value is None:
        return None
    shown = from_si(value, unit) if unit else value
    return float(f"{shown:.6g}")


class BusMonitor:
    """Every bus as a display unit or a bus analyser sees it."""

    def __init__(self, wiring):
        self.wiring = wiring
        self.frame_ns = wiring.base_frame_ns
        self.shared = SharedBus(wiring)
        self.transmitters = [u.name for u in wiring.units.values() if u.transmits_a429]
        self.cdu_screens: dict[str, list[str]] = {}       # FMC -> its CDU's 14 lines (live only)
        for name in self.transmitters:
            self.shared.bus(name)
        self.inputs = {u.name: InputSide(u, wiring, self.shared) for u in wiring.units.values() if u.connections}
        margin = wiring.freshness_margin
        self.stale_after_ns = {}
        self.silent_after_ns = {}
        for name in self.transmitters:
            eq = wiring.units[name].equipment
            windows = [t.spec.max_interval_s * margin * 1e9 for t in eq.transmits]
            self.stale_after_ns[name] = {t.spec.name: w for t, w in zip(eq.transmits, windows)}
            self.silent_after_ns[name] = max(windows) + SILENT_ALLOWANCE_S * 1e9
        self.now_ns = 0            # reads and ages are judged at this time (see _reference_now)
        self._newest_ns = 0
        self.clock_ns = 0
        self._frames: dict[str, deque] = {n: deque() for n in self.transmitters}
        self._last_words_ns: dict[str, int] = {}
        self.words_total = dict.fromkeys(self.transmitters, 0)
        self.faults: dict[str, dict[str, dict]] = {}     # unit -> spec -> event of the active faults
        self.fault_events: list[dict] = []
        self.display = self._display_receivers()
        self._eicas = None
        self.trail: list[tuple[float, float, float]] = []   # (t_s, lat, lon) of the ND's own position
        self._next_trail_ns = 0
        self.messages = 0

    # ------------------------------------------------------------ input
    def deliver(self, msg: Message) -> None:
        if msg.is_channel:
            self.shared.accept(msg)
            return
        if msg.source not in self._frames:
            return
        t = msg.frame * self.frame_ns
        self.messages += 1
        self.shared.accept(msg)
        q = self._frames[msg.source]
        q.append((t, len(msg.payload)))
        if msg.payload:                # a silenced transmitter still sends empty frames
            self._last_words_ns[msg.source] = t
        self.words_total[msg.source] += len(msg.payload)
        if t > self._newest_ns:
            self._newest_ns = t
        while q and q[0][0] < self._newest_ns - RATE_WINDOW_S * 1e9:
            q.popleft()
        if msg.source == "eicas":
            self._feed_eicas(msg.payload)
        if self._newest_ns >= self._next_trail_ns:
            self._reference_now()
            self._sample_trail()

    def clock(self, t_ns: int) -> None:
        """The plant's /clock (shown; health is judged from the buses' own frames)."""
        self.clock_ns = max(self.clock_ns, int(t_ns))

    def _reference_now(self) -> None:
        """The time reads are judged at: the median of the latest frame times of the buses
        heard lately. Buses reach a bridge with different delays (the units lag the plant
        by a few frames, a busy bridge takes them in bursts); against the median a bus is
        silent only when it has really stopped, not when another bus came in first."""
        newest = self._newest_ns
        recent = sorted(t for t in self._last_words_ns.values() if newest - t < 2e9)
        self.now_ns = recent[len(recent) // 2] if recent else newest

    def fault_event(self, event: dict) -> None:
        """A /avionics/fault event (JSON dict: time_s, event start/end, unit, kind, spec)."""
        self.fault_events.append(event)
        unit, spec = event.get("unit", ""), event.get("spec", "")
        active = self.faults.setdefault(unit, {})
        if event.get("event") == "start":
            active[spec] = event
        else:
            active.pop(spec, None)

    # ------------------------------------------------------------ health
    def bus_health(self, bus: str) -> dict:
        table = self.shared.buses[bus]
        q = self._frames[bus]
        rate = sum(n for t, n in q if t > self.now_ns - RATE_WINDOW_S * 1e9) / RATE_WINDOW_S
        last = self._last_words_ns.get(bus)
        if last is None:
            return {"state": "none", "rate_wps": 0.0, "age_s": None, "words": 0, "faults": sorted(self.faults.get(bus, {}))}
        age = self.now_ns - last
        worst = Status.NORMAL
        stale = ncd = 0
        windows = self.stale_after_ns[bus]
        for word, t, _ in table.slots.values():
            spec = table.specs.get(word & 0xFF)
            if table.last_rx_ns - t > windows.get(spec.name, math.inf):
                stale += 1
                continue
            try:
                _, status = spec.decode(word)
            except ValueError:
                status = Status.NO_COMPUTED_DATA
            if status is Status.NO_COMPUTED_DATA:
                ncd += 1          # normal on a healthy bus (e.g. no glideslope at take-off)
            else:
                worst = max(worst, status)
        faults = sorted(self.faults.get(bus, {}))
        if age > self.silent_after_ns[bus]:
            state = "silent"
        elif worst is Status.FAILURE_WARNING or faults:
            state = "failed"
        elif worst is not Status.NORMAL or stale:
            state = "degraded"
        else:
            state = "ok"
        return {"state": state, "rate_wps": round(rate, 1), "age_s": round(age / 1e9, 3), "words": self.words_total[bus],
                "worst_ssm": worst.name, "stale_labels": stale, "ncd_labels": ncd, "faults": faults}

    def snapshot(self) -> dict:
        """The architecture page's state: every bus's health, the active faults, the time."""
        self._reference_now()
        return {"type": "health", "t_s": round(self.now_ns / 1e9, 3), "clock_s": round(self.clock_ns / 1e9, 3),
                "buses": {b: self.bus_health(b) for b in self.transmitters},
                "faults": {u: sorted(s) for u, s in self.faults.items() if s},
                "colours": HEALTH}

    # ------------------------------------------------------------ one unit
    def unit_detail(self, unit: str) -> dict:
        """A unit's transmitted labels decoded (value, unit, SSM, age) and its input ports
        with the source each port selected (``best``) or every source (``each``)."""
        if unit not in self.wiring.units:
            raise KeyError(f"no unit {unit!r}")
        self._reference_now()
        u = self.wiring.units[unit]
        labels = []
        if u.transmits_a429:
            table = self.shared.buses[unit]
            by_label = {}
            for key, (word, t, _) in table.slots.items():
                by_label.setdefault(key & 0xFF, []).append((key >> 8, word, t))
            for tr in u.equipment.transmits:
                spec = tr.spec
                entries = by_label.get(spec.label) or [(None, None, None)]
                for sdi, word, t in sorted(entries, key=lambda e: (e[0] is None, e[0] or 0)):
                    row = {"octal": spec.octal, "name": spec.name, "unit": spec.unit,
                           "interval_ms": tr.interval_frames * self.wiring.base_frame_ms}
                    if word is None:
                        row.update(value=None, ssm="MISSING", age_s=None)
                    else:
                        try:
                            value, status = spec.decode(word)
                        except ValueError:
                            value, status = None, Status.NO_COMPUTED_DATA
                        stale = table.last_rx_ns - t > self.stale_after_ns[unit].get(spec.name, math.inf)
                        row.update(value=_fmt(value, spec.unit) if status is Status.NORMAL else None,
                                   ssm="STALE" if stale else status.name, age_s=round((self.now_ns - t) / 1e9, 3),
                                   word=f"{word:08x}", sdi=sdi if spec.sdi else None)
                    labels.append(row)
        ports = []
        side = self.inputs.get(unit)
        for name, c in u.connections.items():
            entry = {"port": name, "select": c.port.select, "sources": list(c.sources),
                     "channel": bool(c.port.channel)}
            if side is not None and name in side.receivers:
                rx = side.receivers[name]
                first = c.port.labels[0]
                if c.port.select == "each":
                    entry["selected"] = [s for s in c.sources if rx.read(first, self.now_ns, s).ok]
                else:
                    r = rx.read(first, self.now_ns)
                    entry["selected"] = r.source if r.ok else None
                entry["source_state"] = {s: self.bus_health(s)["state"] for s in c.sources}
            ports.append(entry)
        return {"type": "unit", "unit": unit, "equipment": u.equipment.name, "sdi": u.sdi,
                "description": u.equipment.description, "labels": labels, "ports": ports,
                "health": self.bus_health(unit) if u.transmits_a429 else None,
                "faults": sorted(self.faults.get(unit, {})), "t_s": round(self.now_ns / 1e9, 3)}

    # ------------------------------------------------------------ cockpit
    def _display_receivers(self) -> dict[str, Receiver]:
        out = {}
        labels = self.wiring.labels
        for port, (eq, sources, names) in PFD_PORTS.items():
            present = [s for s in sources if s in self.shared.buses]
            if not present:
                continue
            specs = [labels.get(eq, n) for n in names]
            srcs = [(s, self.wiring.units[s].sdi) for s in present]
            out[port] = Receiver(f"display.{port}", specs, srcs, self.wiring.freshness_margin, "best",
                                 {s: self.shared.buses[s] for s in present})
        return out

    def _read(self, port: str, name: str):
        rx = self.display.get(port)
        if rx is None:
            return None, None
        r = rx.read(name, self.now_ns)
        return (r.value if r.ok else None), (r.source if r.ok else None)

    def _v(self, port: str, name: str, unit: str | None = None, digits: int = 2):
        v, _ = self._read(port, name)
        if v is None or isinstance(v, dict):
            return v
        return round(from_si(v, unit), digits) if unit else round(v, digits)

    def _sample_trail(self) -> None:
        self._next_trail_ns = self.now_ns + int(TRAIL_EVERY_S * 1e9)
        lat, lon = self._v("guidance", "fmc_latitude", "deg", 6), self._v("guidance", "fmc_longitude", "deg", 6)
        if lat is None or lon is None:
            lat, lon = (self._v("inertial", "present_position_latitude", "deg", 6),
                        self._v("inertial", "present_position_longitude", "deg", 6))
        if lat is not None and lon is not None:
            self.trail.append((round(self.now_ns / 1e9, 1), lat, lon))
            del self.trail[:-TRAIL_POINTS]

    def _feed_eicas(self, words) -> None:
        if self._eicas is None:
            try:
                from eicas_node.alert_table import load_table
                from eicas_node.display import EicasDisplay
            except ImportError:
                self._eicas = False
                return
            self._eicas = EicasDisplay(load_table(), list(self.wiring.labels))
        if self._eicas:
            self._eicas.feed(words)

    def pfd(self) -> dict:
        fma, fma_src = self._read("autoflight", "fma")
        try:
            from fcc_node.modes import fma_text
            text = fma_text(fma) if fma else None
        except ImportError:
            text = None
        status, _ = self._read("guidance", "fmc_status")
        _, att_src = self._read("inertial", "pitch_angle")
        _, air_src = self._read("air_data", "computed_airspeed")
        return {
            "pitch_deg": self._v("inertial", "pitch_angle", "deg"), "roll_deg": self._v("inertial", "roll_angle", "deg"),
            "heading_deg": self._bearing("inertial", "magnetic_heading"),
            "cas_kt": self._v("air_data", "computed_airspeed", "kt", 1), "mach": self._v("air_data", "mach", "mach", 3),
            "vmo_kt": self._v("air_data", "max_allowable_airspeed", "kt", 1),
            "altitude_ft": self._v("air_data", "baro_corrected_altitude", "ft", 0),
            "vs_fpm": self._v("air_data", "altitude_rate", "ft/min", 0),
            "radio_height_ft": self._v("radio_altitude", "radio_height", "ft", 0),
            "loc_ddm": self._v("ils", "localizer_deviation", None, 4),
            "gs_ddm": self._v("ils", "glideslope_deviation", None, 4),
            "target_speed_kt": self._v("guidance", "target_airspeed", "kt", 0),
            "target_altitude_ft": self._v("guidance", "target_altitude", "ft", 0),
            "v1_kt": self._v("guidance", "v1", "kt", 0), "vr_kt": self._v("guidance", "vr", "kt", 0),
            "v2_kt": self._v("guidance", "v2", "kt", 0), "vref_kt": self._v("guidance", "vref", "kt", 0),
            "fma": text, "fma_fields": fma, "phase": PHASES[status["phase"]] if status and
            status.get("phase", 99) < len(PHASES) else None,
            "sources": {"attitude": att_src, "air_data": air_src, "fma": fma_src},
        }

    def _bearing(self, port: str, name: str, digits: int = 1):
        """A direction in degrees 0-360 (the bus carries them as +-180)."""
        v = self._v(port, name, "deg", digits)
        return None if v is None else round(v % 360.0, digits)

    def nd(self) -> dict:
        lat, src = self._read("guidance", "fmc_latitude")
        lon, _ = self._read("guidance", "fmc_longitude")
        if lat is None or lon is None:
            lat, src = self._read("inertial", "present_position_latitude")
            lon, _ = self._read("inertial", "present_position_longitude")
        lat = None if lat is None else round(from_si(lat, "deg"), 6)
        lon = None if lon is None else round(from_si(lon, "deg"), 6)
        dtk = self._bearing("guidance", "desired_track")
        dtg = self._v("guidance", "distance_to_go", "nm", 1)
        wpt = None
        if lat is not None and lon is not None and dtk is not None and dtg is not None:
            # the active waypoint: the FMC's distance to go along its desired track (flat earth, near)
            d = dtg / 60.0
            wpt = [round(lat + d * math.cos(math.radians(dtk)), 5),
                   round(lon + d * math.sin(math.radians(dtk)) / max(0.05, math.cos(math.radians(lat))), 5)]
        dme_freq, _ = self._read("dme", "dme_frequency")
        vor_freq, _ = self._read("vor", "vor_frequency")
        return {"lat_deg": lat, "lon_deg": lon, "position_source": src,
                "heading_deg": self._bearing("inertial", "true_heading"),
                "track_deg": self._bearing("inertial", "track_angle_true"),
                "ground_speed_kt": self._v("inertial", "ground_speed", "kt", 0),
                "wind_dir_deg": self._bearing("inertial", "wind_direction_true", 0),
                "wind_speed_kt": self._v("inertial", "wind_speed", "kt", 0),
                "desired_track_deg": dtk, "distance_to_go_nm": dtg,
                "cross_track_nm": self._v("guidance", "cross_track_distance", "nm", 2),
                "anp_nm": self._v("guidance", "actual_navigation_performance", "nm", 2),
                "active_waypoint": wpt,
                "dme_nm": self._v("dme", "dme_distance", "nm", 1), "dme_frequency": dme_freq,
                "vor_bearing_deg": self._bearing("vor", "vor_omnibearing"), "vor_frequency": vor_freq,
                "trail": [[la, lo] for _, la, lo in self.trail]}

    def eicas(self) -> dict:
        d = self._eicas
        if not d:
            return {"available": False}
        engines = []
        for n in range(1, d.engines + 1):
            e = {}
            for stem in ("n1", "n2", "egt", "ff", "oil_press", "oil_temp"):
                value, status, pad = d.words.get(f"eicas_{stem}_{n}", (None, Status.MISSING, {}))
                e[stem] = None if value is None else round(value, 1)
                e[stem + "_colour"] = {0: "white", 1: "amber", 2: "red"}.get(pad.get("colour", 0), "white")
                e[stem + "_red_box"] = bool(pad.get("red_box"))
            engines.append(e)
        lines = d.message_lines()
        return {"available": True, "engines": engines,
                "messages": [{"text": t, "level": lv} for t, lv in lines] if lines is not None else None,
                "status": d.state()}

    def cdu_screen(self, fmc: str, text: str) -> None:
        """The screen an FMC published for its CDU (``/<fmc>/cdu/screen``: 14 lines of 24)."""
        self.cdu_screens[fmc] = text.split("\n")

    def cdu(self) -> dict:
        """The CDU of the FMC that guides (the source the FCCs' guidance port selected): its
        own screen when heard, with working keys; else what the FMC's bus says."""
        status, src = self._read("guidance", "fmc_status")
        fmc = src if src in self.cdu_screens else next(iter(sorted(self.cdu_screens)), src)
        if fmc in self.cdu_screens:
            return {"available": True, "reason": "", "fmc": fmc, "lines": self.cdu_screens[fmc]}
        return {"available": False, "reason": NO_CDU, "fmc": src,
                "lines": self._fmc_lines(status)}

    def _fmc_lines(self, status) -> list[str]:
        """What the FMC's bus does say, as a page (not the CDU's own screen)."""
        def show(name, unit, fmt):
            v = self._bearing("guidance", name, 3) if unit == "deg" else self._v("guidance", name, unit, 3)
            return "-----" if v is None else fmt.format(v)
        phase = PHASES[status["phase"]] if status and status.get("phase", 99) < len(PHASES) else "-----"
        return ["  FMC BUS (NOT THE CDU)  ",
                f"PHASE {phase:>18}",
                f"TGT SPD {show('target_airspeed', 'kt', '{:.0f}KT'):>16}",
                f"TGT ALT {show('target_altitude', 'ft', '{:.0f}FT'):>16}",
                f"DTK {show('desired_track', 'deg', '{:05.1f}'):>20}",
                f"DIST TO GO {show('distance_to_go', 'nm', '{:.1f}NM'):>13}",
                f"XTK {show('cross_track_distance', 'nm', '{:.2f}NM'):>20}",
                f"ANP {show('actual_navigation_performance', 'nm', '{:.2f}NM'):>20}",
                f"V1/VR/V2 {show('v1', 'kt', '{:.0f}')}/{show('vr', 'kt', '{:.0f}')}/{show('v2', 'kt', '{:.0f}')}",
                f"VREF {show('vref', 'kt', '{:.0f}KT'):>19}"]

    def cockpit(self) -> dict:
        self._reference_now()
        return {"type": "cockpit", "t_s": round(self.now_ns / 1e9, 3), "pfd": self.pfd(), "nd": self.nd(),
                "eicas": self.eicas(), "cdu": self.cdu()}

