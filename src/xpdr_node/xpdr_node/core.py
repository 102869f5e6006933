"""ATC transponder unit: the bus adapter around :class:`xpdr_node.transponder.Transponder`
(a draft for the integrator: the wiring's ``xpdr`` equipment).

Inputs (wiring.yaml, ``xpdr``): ``air_data`` pressure altitude (ADC 203); ``inertial``
present position (IRS 310/311), ground speed (312), true track (313), inertial
vertical velocity (365, baro-inertial, so reported as a barometric vertical rate).
Optional labels and ports, read when the wiring gives them (all wired today): ``gear``
(LGCIU weight on wheels: on ground); for the Comm-B registers, ``air_data``
computed_airspeed (sent as the BDS 6,0 IAS: the ADC has no IAS label), mach,
true_airspeed, altitude_rate, baro_correction; ``inertial`` roll_angle,
magnetic_heading; ``guidance`` (FMC) target_altitude (the BDS 4,0 FMS altitude).

Outputs: 031 ``beacon_code`` (the Mode A code the unit replies with, IDENT, ALT OFF,
7500, which ADC feeds the altitude) and 300 ``xpdr_status`` (mode 0 standby, 1 Mode A/C
only, 2 Mode S; fault; altitude reporting; ADS-B out). The RF side is not on the A429
bus: after each step ``core.frames`` holds the squitters of that step (each with its own
time) for the node to publish on ``/rf/<unit>``; :meth:`XpdrCore.interrogate` answers
an interrogation heard from a ground station or another aircraft.
"""
from __future__ import annotations

from dataclasses import replace

from avionics_bus.a429 import Status
from avionics_bus.formats import squawk_fields
from avionics_bus.runner import Out

from .modes import check_address, check_squawk
from .transponder import AircraftData, CrewSettings, Frame, Mode, Transponder

FAILURE_KINDS = {
    "total": "transponder failure: no replies, no squitters; status word fault, code word failure warning",
    "no_altitude": "altitude encoding lost: Mode C framing pulses only, no altitude in Mode S and ADS-B",
    "adsb_out": "ADS-B out lost: no extended squitters (Mode A/C/S replies and DF11 go on)",
    "mode_s": "Mode S lost: Mode A/C replies only, no Mode S replies, no squitters",
}
FAILURE_PARAMS: dict = {}   # no kind takes parameters (but for=)

# The project's aircraft address: in the block ICAO gives Singapore (768000-76FFFF,
# Annex 10 Vol III Part I ch. 9 appendix; block bounds from memory, unconfirmed);
# chosen here, not a real aircraft's.
DEFAULT_ADDRESS = 0x76CAFE


class XpdrCore:
    def __init__(self, unit_name: str, address: int = DEFAULT_ADDRESS, crew: CrewSettings | None = None,
                 seed: int = 0, **transponder_options):
        self.unit_name = unit_name
        number = int(unit_name.rsplit("_", 1)[-1]) if unit_name.rsplit("_", 1)[-1].isdigit() else 1
        self.transponder = Transponder(check_address(address), unit=number if number in (1, 2) else 1,
                                       seed=seed, **transponder_options)
        self.crew = crew or CrewSettings()
        self.frames: list[Frame] = []
        self.t = 0.0
        self.alt_source_2 = False
        self.code_changes: list[tuple[float, str]] = []   # (time, code) the crew will set

    # -------------------------------------------------------- crew and failures
    def set_crew(self, **changes) -> None:
        """A control-panel change (``squawk='7700'``, ``mode='ALT OFF'``, ``callsign=...``)."""
        self.crew = replace(self.crew, **changes)

    def press_ident(self, t_s: float | None = None) -> None:
        self.crew = replace(self.crew, ident_pressed_at_s=self.t if t_s is None else t_s)

    def apply_failure(self, f) -> None:
        self.transponder.fail(f.kind)

    def clear_failure(self, f) -> None:
        self.transponder.clear(f.kind)

    # -------------------------------------------------------- step
    def read(self, inputs) -> AircraftData:
        air, nav = inputs["air_data"], inputs["inertial"]
        fms = inputs["guidance"] if "guidance" in inputs else None
        alt = air["pressure_altitude"]
        sources = air.sources
        self.alt_source_2 = alt.ok and len(sources) > 1 and alt.source == sources[1]
        on_ground = None
        if "gear" in inputs:
            gear = inputs["gear"].value("gear_status")
            on_ground = None if gear is None else bool(gear.get("weight_on_wheels"))
        return AircraftData(
            pressure_altitude_m=alt.value if alt.ok else None,
            latitude_rad=nav.value("present_position_latitude"),
            longitude_rad=nav.value("present_position_longitude"),
            ground_speed_m_s=nav.value("ground_speed"),
            true_track_rad=nav.value("track_angle_true"),
            vertical_rate_m_s=nav.value("inertial_vertical_velocity"),
            on_ground=on_ground,
            vertical_rate_source="baro",
            roll_rad=_optional(nav, "roll_angle"),
            magnetic_heading_rad=_optional(nav, "magnetic_heading"),
            true_airspeed_m_s=_optional(air, "true_airspeed"),
            indicated_airspeed_m_s=_optional(air, "computed_airspeed"),
            mach=_optional(air, "mach"),
            baro_vertical_rate_m_s=_optional(air, "altitude_rate"),
            baro_setting_pa=_optional(air, "baro_correction"),
            fms_altitude_m=None if fms is None else _optional(fms, "target_altitude"))

    def step(self, inputs, dt: float):
        self.t = inputs.time_s
        while self.code_changes and self.code_changes[0][0] <= self.t:
            self.set_crew(squawk=self.code_changes.pop(0)[1])
        self.frames = self.transponder.step(self.read(inputs), self.crew, self.t)
        return self.outputs()

    def radio_frames(self) -> list[tuple[float, bytes]]:
        """(transmission time s, frame bytes) of the frames sent in the last step (for
        /rf/<unit>): squitters go out at their own times, within the step's 200 ms."""
        return [(f.t_s, f.data) for f in self.frames]

    def interrogate(self, interrogation) -> Frame | None:
        return self.transponder.reply(interrogation)

    def outputs(self) -> dict:
        x = self.transponder
        st = x.status()
        code = {**squawk_fields(self.crew.squawk),
                "altitude_reporting_off": int(self.crew.mode is Mode.ALT_OFF),
                "ident": int(x.spi(self.t)),
                "alt_source_2": int(self.alt_source_2),
                "hijack": int(self.crew.squawk == "7500")}
        mode = 2 if x.mode_s_active else 1 if x.powered_on else 0
        status = {"mode": mode, "fault": int(st["fault"]), "altitude_reporting": int(st["altitude_reporting"]),
                  "adsb_out": int(st["adsb_out"])}
        if "total" in x.faults:
            return {"beacon_code": Out(None, Status.FAILURE_WARNING), "xpdr_status": status}
        return {"beacon_code": code, "xpdr_status": status}

    def status(self) -> dict:
        return self.transponder.status()


def _optional(port, label: str):
    """A label the wiring may not give this port yet: None when it is not wired."""
    try:
        return port.value(label)
    except KeyError:
        return None


def parse_squawks(text: str) -> tuple[str, list[tuple[float, str]]]:
    """``"2000,7700@15m"`` -> ("2000", [(900.0, "7700")]): the code set at the gate and the
    crew's later changes. Raises ValueError naming a bad code or time."""
    from avionics_bus.failures import FaultSpecError, parse_duration

    first, changes = "2000", []
    for part in filter(None, (p.strip() for p in str(text or "").split(","))):
        code, at, when = part.partition("@")
        check_squawk(code)
        if not at:
            first = code
            continue
        try:
            changes.append((parse_duration(when), code))
        except FaultSpecError as exc:
            raise ValueError(f"squawk change {part!r}: {exc}") from None
    return first, sorted(changes)


def make_core(unit_name: str, params) -> XpdrCore:
    """The transponder ``unit_name`` of the flight in ``params``: address, Mode A code
    (and the crew's later code changes) and call sign from ``xpdr_address``,
    ``xpdr_squawk`` (``"2000,7700@15m"``), ``xpdr_callsign``; the unit the crew selected
    (``xpdr_selected``) transmits, the other stays in standby."""
    address = int(getattr(params, "xpdr_address", 0) or DEFAULT_ADDRESS)
    first, changes = parse_squawks(getattr(params, "xpdr_squawk", "") or "2000")
    crew = CrewSettings(squawk=first, callsign=str(getattr(params, "xpdr_callsign", "") or ""),
                        selected_unit=int(getattr(params, "xpdr_selected", 1) or 1))
    seed = int(getattr(params, "seed", 0)) * 7919 + sum(map(ord, unit_name))
    core = XpdrCore(unit_name, address, crew, seed=seed)
    core.code_changes = changes
    return core
