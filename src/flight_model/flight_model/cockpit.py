"""What the crew sees: the cockpit displays as one snapshot of the bus words the plant
receives on its input ports (``wiring.yaml``, equipment ``flight_model``), in SI.

The crew (``crew.py``) decides from this and its own levers only; the plant's phases and
alerts come from it too. A value is None when its word is missing, stale or not normal
(the receivers' verdict), as a display would blank it.
"""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class Cockpit:
    t_s: float
    cas: float | None = None                  # ADC computed airspeed (captain's ADC first)
    ground_speed: float | None = None         # IRS
    vertical_speed: float | None = None       # IRS inertial vertical velocity, up positive
    lat: float | None = None                  # IRS present position, rad
    lon: float | None = None
    irs_aligning: bool = False                # an IRS reports its align mode
    irs_nav: bool = False                     # every IRS that transmits reports NAV (and one does)
    radio_height: float | None = None         # RA (no computed data above 2500 ft)
    fmc: dict | None = None                   # the FMC's status word (phase, take-off flap, ...)
    target_cas: float | None = None
    v2: float | None = None
    vr: float | None = None
    vref: float | None = None
    n1_limit: float | None = None             # fraction (1.0 = 100 %)
    gross_weight: float | None = None         # kg
    localizer: float | None = None            # DDM
    glideslope: float | None = None           # DDM
    runway_heading: float | None = None       # rad, the tuned ILS's front course
    n1: list = field(default_factory=list)    # per engine, fraction (None: no word)
    engines: list = field(default_factory=list)   # per engine, the EEC status word (None: no word)
    flap_lever: dict | None = None            # the SFCC's lever word
    gear: dict | None = None                  # the LGCIU's gear word
    mcp: dict | None = None                   # the MCP word as it went out
    fmas: list = field(default_factory=list)  # per FCC channel that sends one: (channel_valid, FMA fields)
    fcc_valid: int = 0                        # channels that assert channel_valid
    isolated: set = field(default_factory=set)   # channel letters a valid FCC reports isolated (l, c, r)
    eicas_lines: list | None = None           # the upper EICAS page: (message number, level code) per line shown
    eicas_pages: int = 0                      # pages of messages (the page word's count)
    master_warning: bool = False              # the master WARNING / CAUTION lights
    master_caution: bool = False

    # ------------------------------------------------------------------ derived
    @property
    def fma(self) -> dict | None:
        """The FMA the crew reads: the first valid channel's, else the first one sent."""
        for valid, f in self.fmas:
            if valid:
                return f
        return self.fmas[0][1] if self.fmas else None

    @property
    def fmc_phase(self) -> int | None:
        return None if self.fmc is None else int(self.fmc.get("phase", 0))

    @property
    def weight_on_wheels(self) -> bool | None:
        return None if self.gear is None else bool(self.gear.get("weight_on_wheels"))

    @property
    def ap_engaged(self) -> bool:
        return any(f.get("autopilot_engaged") for _, f in self.fmas)

    @property
    def ap_disconnect_warning(self) -> bool:
        return any(f.get("autopilot_disconnect_warning") for _, f in self.fmas)

    @property
    def flaps_in_transit(self) -> bool:
        return bool((self.flap_lever or {}).get("in_transit", 0))

    @property
    def flap_position(self) -> int | None:
        return None if self.flap_lever is None else int(self.flap_lever.get("lever_position", 0))


def _first(view, name):
    """The first valid value of ``name`` over a ``select: each`` port."""
    for v in view:
        x = v.value(name)
        if x is not None:
            return x
    return None


def read_cockpit(inputs) -> Cockpit:
    """The snapshot from the plant's ports (a port not wired, or a silent box, reads None)."""
    c = Cockpit(inputs.time_s)
    if "commands" in inputs:
        for _, view in inputs["commands"].items():
            st = view.value("fcc_status")
            f = view.value("fma")
            valid = bool(st and st.get("channel_valid", 0))
            c.fcc_valid += int(valid and view.value("pitch_attitude_command") is not None
                               and view.value("roll_attitude_command") is not None)
            if f is not None:
                c.fmas.append((valid, f))
            for key, flag in (st or {}).items():
                if valid and key.startswith("isolated_") and flag:
                    c.isolated.add(key[-1])
    if "inertial" in inputs:
        ine = inputs["inertial"]
        words = [w for w in (v.value("irs_discrete") for v in ine) if w is not None]
        c.irs_aligning = any(w.get("align_mode") for w in words)
        c.irs_nav = bool(words) and all(w.get("nav_mode") for w in words)
        c.ground_speed = _first(ine, "ground_speed")
        c.vertical_speed = _first(ine, "inertial_vertical_velocity")
        for v in ine:
            lat, lon = v.value("present_position_latitude"), v.value("present_position_longitude")
            if lat is not None and lon is not None:
                c.lat, c.lon = lat, lon
                break
    if "air_data" in inputs:
        c.cas = inputs["air_data"].value("computed_airspeed")
    if "guidance" in inputs:
        g = inputs["guidance"]
        c.fmc = g.value("fmc_status")
        c.target_cas = g.value("target_airspeed")
        c.v2, c.vr, c.vref = g.value("v2"), g.value("vr"), g.value("vref")
        c.n1_limit = g.value("n1_limit")
        c.gross_weight = g.value("gross_weight")
    if "radio_altitude" in inputs:
        c.radio_height = inputs["radio_altitude"].value("radio_height")
    if "ils" in inputs:
        il = inputs["ils"]
        c.localizer, c.glideslope = il.value("localizer_deviation"), il.value("glideslope_deviation")
        c.runway_heading = il.value("runway_heading")
    if "engines" in inputs:
        for v in inputs["engines"]:
            c.n1.append(v.value("n1_actual"))
            c.engines.append(v.value("eec_status"))
    if "flaps" in inputs:
        c.flap_lever = inputs["flaps"].value("flap_lever")
    if "gear" in inputs:
        c.gear = inputs["gear"].value("gear_status")
    if "mcp" in inputs:
        c.mcp = inputs["mcp"].value("mcp_discrete")
    if "eicas" in inputs:
        _eicas(inputs["eicas"], c)
    return c


LINE_LABELS = tuple(f"eicas_line_{i}" for i in range(1, 12))


def _eicas(view, c: Cockpit) -> None:
    """The upper EICAS page: the message lines (number and level) and the master lights;
    ``eicas_lines`` stays None without the EICAS status word (a blank display)."""
    status = view.value("eicas_status")
    if status is None:
        return
    c.master_warning, c.master_caution = bool(status.get("master_warning")), bool(status.get("master_caution"))
    c.eicas_pages = int(status.get("pages", 0))
    lines = []
    for name in LINE_LABELS:
        w = view.value(name)
        if w and w.get("message"):
            lines.append((int(w["message"]), int(w.get("level", 0))))
    c.eicas_lines = lines
