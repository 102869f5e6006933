"""The flight's parameters, declared once from a dataclass on every node.

The launcher writes them to a ROS parameters file (``--params-file``) shared by all
nodes; each node reads its own ``unit`` parameter. Values are validated when set.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from rcl_interfaces.msg import SetParametersResult

from avionics_bus.failures import FaultSpecError, parse_fault


@dataclass
class FlightParams:
    unit: str = ""                      # which box this node is (its wiring name)
    aircraft: str = "b744"
    route: str = "WSSS/02C WMKK/32L"
    seed: int = 1
    cost_index: float = 80.0            # FMC INIT: cost index (kg/min)
    cruise_altitude_ft: float = 0.0     # FMC INIT: cruise level (0: chosen for the route)
    zfw_kg: float = 0.0                 # FMC INIT: zero fuel weight (0: OEW + 60 % of max payload)
    fuel_kg: float = 0.0                # fuel on board at departure (0: planned for the route)
    irs_start: str = "aligned"          # "align": IRSs align at the gate, the flight waits for NAV
    # the world as it is (the plant's truth)
    isa_deviation_k: float = 0.0        # weather: temperature deviation from ISA
    qnh_hpa: float = 1013.25            # weather: sea-level pressure (and the altimeter setting)
    wind_from_deg: float = 0.0          # weather: a constant wind, direction it blows from (true)
    wind_speed_kt: float = 0.0
    drag_factor: float = 1.0            # this airframe's drag against the book
    fuel_flow_factor: float = 1.0       # these engines' fuel flow against the book
    # what the FMC is told (FMC INIT / PERF FACTOR / forecast pages)
    forecast_isa_deviation_k: float = 0.0
    forecast_wind_from_deg: float = 0.0
    forecast_wind_speed_kt: float = 0.0
    fmc_drag_factor: float = 1.0
    fmc_fuel_flow_factor: float = 1.0
    faults: list[str] = field(default_factory=lambda: [""])   # ROS needs a typed non-empty default
    running_units: list[str] = field(default_factory=lambda: [""])
    speed: float = 1.0                  # speed-up factor; 0 runs as fast as the graph allows
    max_sim_time_s: float = 0.0         # 0: until the flight ends
    absence_timeout_s: float = 2.0      # wall time to wait for a silent unit before going on
    ready_timeout_s: float = 60.0       # wall time to wait for the graph before giving up
    recorder_window_frames: int = 0     # >0: the plant waits for the recorder within this many frames
    lag_window_frames: int = 10         # units the plant does not read may lag it by this many frames
    record_path: str = ""               # the recorder's MCAP file ("" = no recording)
    record_overwrite: bool = False      # replace an existing file
    summary_path: str = ""              # where the plant writes the flight summary (JSON)
    start_time_utc: str = "2026-01-01T00:00:00Z"  # the flight's date and time (recording log times)
    # crew settings
    decision_height_ft: float = 200.0   # radio minimums (GPWS MINIMUMS callout); 0: none
    altimeter_setting_hpa: float = 0.0  # the baro setting on the ADCs (0: the QNH; another value is a wrong setting)
    terrain: str = ""                   # terrain features a scenario adds: YAML text or a file
    xpdr_squawk: str = "2000"           # Mode A code (four octal digits)
    xpdr_callsign: str = ""             # flight identification (up to 8 of A-Z, 0-9, space)
    xpdr_address: int = 0               # 24-bit ICAO address (0: the project's default)
    xpdr_selected: int = 1              # the transponder the crew selected (the other in standby)
    software_version: str = ""          # goes into the recording's metadata

    def fault_list(self) -> list[str]:
        return [f for f in self.faults if f]

    def running(self) -> list[str]:
        return [u for u in self.running_units if u]


def validate(p: FlightParams) -> str | None:
    """None when valid, else the reason."""
    if p.seed < 0:
        return f"seed {p.seed} is negative"
    if p.speed < 0:
        return f"speed {p.speed} is negative"
    if p.irs_start not in ("align", "aligned"):
        return f"irs_start {p.irs_start!r} is not 'align' or 'aligned'"
    if p.cost_index < 0 or p.cost_index > 9999:
        return f"cost_index {p.cost_index} is outside 0-9999"
    if p.cruise_altitude_ft < 0 or p.zfw_kg < 0 or p.fuel_kg < 0:
        return "cruise_altitude_ft, zfw_kg and fuel_kg must not be negative"
    if not 870.0 <= p.qnh_hpa <= 1085.0:
        return f"qnh_hpa {p.qnh_hpa} is outside 870-1085 hPa"
    for name in ("isa_deviation_k", "forecast_isa_deviation_k"):
        if not -60.0 <= getattr(p, name) <= 60.0:
            return f"{name} {getattr(p, name)} is outside +-60 K"
    for name in ("wind_speed_kt", "forecast_wind_speed_kt"):
        if not 0.0 <= getattr(p, name) <= 300.0:
            return f"{name} {getattr(p, name)} is outside 0-300 kt"
    for name in ("wind_from_deg", "forecast_wind_from_deg"):
        if not 0.0 <= getattr(p, name) <= 360.0:
            return f"{name} {getattr(p, name)} is outside 0-360 deg"
    for name in ("drag_factor", "fuel_flow_factor", "fmc_drag_factor", "fmc_fuel_flow_factor"):
        if not 0.8 <= getattr(p, name) <= 1.25:
            return f"{name} {getattr(p, name)} is outside 0.8-1.25"
    if p.max_sim_time_s < 0:
        return f"max_sim_time_s {p.max_sim_time_s} is negative"
    if not 0 <= p.lag_window_frames <= 40:
        return f"lag_window_frames {p.lag_window_frames} is outside 0-40 (the bus queues hold 64 frames)"
    if p.absence_timeout_s <= 0 or p.ready_timeout_s <= 0:
        return "timeouts must be positive"
    try:
        start_time_ns(p)
    except ValueError as exc:
        return str(exc)
    if not 0.0 <= p.decision_height_ft <= 2500.0:
        return f"decision_height_ft {p.decision_height_ft} is outside 0-2500 ft"
    if p.altimeter_setting_hpa and not 870.0 <= p.altimeter_setting_hpa <= 1085.0:
        return f"altimeter_setting_hpa {p.altimeter_setting_hpa} is outside 870-1085 hPa (0: the QNH)"
    if p.xpdr_selected not in (1, 2):
        return f"xpdr_selected {p.xpdr_selected} must be 1 or 2"
    for spec in p.fault_list():
        try:
            parse_fault(spec)
        except FaultSpecError as exc:
            return str(exc)
    return None


def declare(node) -> FlightParams:
    """Declares every field as a ROS parameter, validates, returns the values."""
    defaults = FlightParams()
    for f in dataclasses.fields(FlightParams):
        node.declare_parameter(f.name, getattr(defaults, f.name))
    values = FlightParams(**{f.name: node.get_parameter(f.name).value
                             for f in dataclasses.fields(FlightParams)})
    problem = validate(values)
    if problem:
        raise ValueError(f"{node.get_name()}: bad parameter: {problem}")

    def on_set(params):
        trial = dataclasses.replace(values, **{p.name: p.value for p in params
                                               if p.name in values.__dataclass_fields__})
        reason = validate(trial)
        return SetParametersResult(successful=reason is None, reason=reason or "")

    node.add_on_set_parameters_callback(on_set)
    return values


def to_params_file(p: FlightParams, path: str) -> None:
    """Writes the ROS parameters file every node of the flight reads."""
    import yaml

    body = {f.name: getattr(p, f.name) for f in dataclasses.fields(FlightParams) if f.name != "unit"}
    for k in ("faults", "running_units"):
        body[k] = [x for x in body[k] if x] or [""]
    with open(path, "w") as fh:
        yaml.safe_dump({"/**": {"ros__parameters": body}}, fh, sort_keys=False)


def parse_start_time(text: str) -> int:
    """ns since the epoch of an ISO 8601 UTC time (``2026-12-18T08:30:00Z``; a time
    without a zone is UTC). Raises ValueError naming the text."""
    import datetime as dt

    t = text.strip()
    try:
        when = dt.datetime.fromisoformat(t[:-1] + "+00:00" if t.endswith("Z") else t)
    except ValueError:
        raise ValueError(f"start time {text!r} is not an ISO 8601 date and time (e.g. 2026-12-18T08:30:00Z)") from None
    if when.tzinfo is None:
        when = when.replace(tzinfo=dt.timezone.utc)
    return int(when.timestamp()) * 1_000_000_000 + when.microsecond * 1000


def start_time_ns(p: FlightParams) -> int:
    return parse_start_time(p.start_time_utc)
