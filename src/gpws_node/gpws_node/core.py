"""The GPWS on the bus: reads the wiring's ``gpws`` ports, steps :class:`logic.Gpws`,
returns the ``gpws_discrete`` (270), ``gpws_alerts`` (300) and ``gpws_status`` (271) words.

Ports (``wiring.yaml``, unit ``gpws``): ``radio_altitude`` (RA 164: no computed data =
above its range, a failure or silence = RA failed), ``air_data`` (CAS, baro-corrected
altitude, altitude rate), ``inertial`` (roll, inertial vertical speed, position, ground
speed, true track), ``ils`` (glideslope deviation; the localizer too once the wiring
gives it), ``flaps`` (flap lever: ``landing_configuration``), ``gear`` (all three down
and locked). Optional ports the logic uses when the wiring gives them (none
wired today): ``autoflight`` (FCC 306 ``autopilot_engaged``), ``minimums``
(a decision height label), ``switches`` (flap override, G/S inhibit, terrain override,
self-test); until then the decision height is the flight's (default 200 ft, CAT I).

Word contents: 270 per-mode alert conditions (``pull_up`` = Mode 1 or Mode 2 PULL UP,
``terrain`` = Mode 2 TERRAIN (TERRAIN), ``too_low_terrain`` = Mode 4A/B/C or TCF,
``terrain_pull_up`` = the look-ahead warning); 300 the look-ahead caution, bank angle,
the altitude callout or MINIMUMS sounding (code 1 2500, 2 1000, 3 500, 4 100, 5 MINIMUMS,
6 50, 7 40, 8 30, 9 20, 10 10) and the two lamps; 271 the fault (GPWS INOP) and
terrain-database discretes. During the self-test the 270 word goes with the functional
test SSM (no receiver mistakes the test for alerts) and 300 carries the lamp test.
"""
from __future__ import annotations

import math

from avionics_bus.a429 import Status
from avionics_bus.runner import Out

from .envelopes import FT, Envelopes, load_envelopes
from .logic import Gpws, GpwsInputs, GpwsOutputs
from .runways import RunwayInfo

FAILURE_KINDS = {
    "total": "computer failure: 270/300 failure warning, GPWS INOP in 271",
    "terrain_db": "terrain database lost: no look-ahead, terrain_database_valid 0 in 271",
    "ra_input": "the radio altitude input rejected (as if every RA failed): GPWS INOP",
}
FAILURE_PARAMS: dict = {}   # no kind takes parameters (but for=)
CALLOUT_CODES = {2500: 1, 1000: 2, 500: 3, 100: 4, "minimums": 5, 50: 6, 40: 7, 30: 8, 20: 9, 10: 10}
DEFAULT_DECISION_HEIGHT_FT = 200.0  # [PROJ] CAT I minimums until the bus carries the crew's selection
LABELS = ("gpws_discrete", "gpws_alerts", "gpws_status")


def _value(port, label: str):
    """A label's value, or None when it is invalid or the port does not read it."""
    try:
        return port.value(label)
    except KeyError:
        return None


class GpwsCore:
    def __init__(self, unit_name: str, envelopes: Envelopes | None = None, runways=(), terrain=None,
                 decision_height_m: float | None = DEFAULT_DECISION_HEIGHT_FT * FT):
        self.unit_name = unit_name
        self.gpws = Gpws(envelopes or load_envelopes(), runways, terrain)
        self.decision_height_m = decision_height_m
        self.failures: dict[str, object] = {}
        self.last: GpwsOutputs | None = None

    # -------------------------------------------------------- failures
    def apply_failure(self, f) -> None:
        if f.kind not in FAILURE_KINDS:
            raise ValueError(f"gpws: unknown failure {f.kind!r}; known: {', '.join(FAILURE_KINDS)}")
        self.failures[f.kind] = f
        self._sync_failures()

    def clear_failure(self, f) -> None:
        self.failures.pop(f.kind, None)
        self._sync_failures()

    def _sync_failures(self) -> None:
        self.gpws.computer_failed = "total" in self.failures
        self.gpws.terrain_failed = "terrain_db" in self.failures
        self.gpws.ra_input_failed = "ra_input" in self.failures

    # -------------------------------------------------------- step
    def read_inputs(self, inputs) -> GpwsInputs:
        ra = inputs["radio_altitude"]["radio_height"]
        adc, irs, ils = inputs["air_data"], inputs["inertial"], inputs["ils"]
        flaps = inputs["flaps"].value("flap_lever") or {}
        gear = inputs["gear"].value("gear_status")
        gear_down = None if gear is None else bool(gear.get("nose_down_locked") and gear.get("left_down_locked")
                                                   and gear.get("right_down_locked"))
        ap = dh = None
        switches = {}
        if "autoflight" in inputs:
            fma = _value(inputs["autoflight"], "fma")
            ap = None if fma is None else bool(fma.get("autopilot_engaged"))
        dh = _value(inputs["minimums"], "decision_height") if "minimums" in inputs else self.decision_height_m
        if "switches" in inputs:
            switches = _value(inputs["switches"], "gpws_switches") or {}
        return GpwsInputs(
            radio_altitude_m=ra.value if ra.status is Status.NORMAL else None,
            radio_altitude_failed=ra.status not in (Status.NORMAL, Status.NO_COMPUTED_DATA),
            baro_altitude_m=adc.value("baro_corrected_altitude"), baro_altitude_rate_m_s=adc.value("altitude_rate"),
            cas_m_s=adc.value("computed_airspeed"), inertial_vertical_speed_m_s=irs.value("inertial_vertical_velocity"),
            roll_rad=irs.value("roll_angle"), lat_rad=irs.value("present_position_latitude"),
            lon_rad=irs.value("present_position_longitude"), ground_speed_m_s=irs.value("ground_speed"),
            track_rad=irs.value("track_angle_true"), glideslope_ddm=ils.value("glideslope_deviation"),
            localizer_ddm=_value(ils, "localizer_deviation"),
            flaps_landing=None if not flaps else bool(flaps.get("landing_configuration")), gear_down=gear_down,
            autopilot_engaged=ap, decision_height_m=dh,
            flap_override=bool(switches.get("flap_override")), glideslope_cancel=bool(switches.get("glideslope_inhibit")),
            terrain_inhibit=bool(switches.get("terrain_override")), self_test=bool(switches.get("self_test")))

    def step(self, inputs, dt: float):
        out = self.last = self.gpws.step(self.read_inputs(inputs), inputs.time_s)
        return self.words(out)

    def words(self, out: GpwsOutputs) -> dict:
        status = {"fault": int(out.fault or out.fault_lamp), "terrain_database_valid": int(out.terrain_database_valid)}
        if "total" in self.failures:
            return {"gpws_discrete": Out(None, Status.FAILURE_WARNING), "gpws_alerts": Out(None, Status.FAILURE_WARNING),
                    "gpws_status": status}
        a = out.alerts
        discrete = {
            "sink_rate": int("mode1_sink_rate" in a),
            "pull_up": int("mode1_pull_up" in a or "mode2_pull_up" in a),
            "terrain": int("mode2_preface" in a or "mode2_terrain" in a),
            "dont_sink": int("mode3_dont_sink" in a),
            "too_low_gear": int("mode4_too_low_gear" in a),
            "too_low_flaps": int("mode4_too_low_flaps" in a),
            "too_low_terrain": int(bool(a & {"mode4_too_low_terrain", "mode4c_too_low_terrain", "tcf_too_low_terrain"})),
            "glideslope": int("mode5_soft" in a or "mode5_hard" in a),
            "minimums": int("minimums" in a),
            "terrain_pull_up": int("lookahead_warning" in a),
        }
        code = CALLOUT_CODES.get("minimums" if out.aural_alert == "minimums" else out.callout_ft, 0)
        alerts = {"caution_terrain": int("lookahead_caution" in a), "bank_angle": int("bank_angle" in a),
                  "windshear": 0, "callout": code, "warning_lamp": int(out.warning_lamp),
                  "caution_lamp": int(out.caution_lamp)}
        if out.self_test:
            return {"gpws_discrete": Out(discrete, Status.FUNCTIONAL_TEST), "gpws_alerts": alerts, "gpws_status": status}
        if not out.booted:
            return {"gpws_discrete": None, "gpws_alerts": None, "gpws_status": status}
        return {"gpws_discrete": discrete, "gpws_alerts": alerts, "gpws_status": status}

    def status(self) -> dict:
        o = self.last
        return {"aural": (o.aural or "") if o else "", "airborne": bool(o and o.airborne),
                "takeoff_mode": bool(o and o.takeoff_mode), "failures": ",".join(sorted(self.failures))}


# ---------------------------------------------------------------- the flight's databases
def runways_of(airport) -> list[RunwayInfo]:
    """Every runway of a navdata airport, as the GPWS runway database holds it."""
    out = []
    for r in airport.runways:
        length = r.length_m or r.length_estimate_m or 3000.0  # the plant's default length
        out.append(RunwayInfo(math.radians(r.threshold_lat_deg), math.radians(r.threshold_lon_deg),
                              math.radians(r.heading_true_deg), float(length), float(r.elevation_m),
                              name=f"{r.airport} {r.ident}"))
    return out


def flight_terrain(route, seed: int, spec=None):
    """The terrain the plant flies over: its synthetic relief, flat at the route's two runways
    (the airports as ``flight_model.core.Plant`` gives them), plus a scenario's features."""
    from avionics_common import terrain

    dep, arr = route.departure_runway, route.arrival_runway
    airports = [(math.radians(r.threshold_lat_deg), math.radians(r.threshold_lon_deg), r.elevation_m) for r in (dep, arr)]
    return terrain.flight_terrain(airports, seed, spec)


def terrain_spec(value):
    """The scenario's terrain features from the flight parameter (see
    :func:`avionics_common.terrain.spec_from_parameter`)."""
    from avionics_common.terrain import spec_from_parameter

    return spec_from_parameter(value)


def make_core(unit_name: str, params) -> GpwsCore:
    """The GPWS for the flight in ``params``: runways of both airports of the route, the
    plant's terrain, the flight's decision height (``decision_height_ft`` if given)."""
    from navdata import parse_route

    route = parse_route(params.route)
    runways = runways_of(route.departure) + runways_of(route.arrival)
    terrain = flight_terrain(route, int(params.seed), terrain_spec(getattr(params, "terrain", None)))
    dh_ft = getattr(params, "decision_height_ft", None)
    dh = (DEFAULT_DECISION_HEIGHT_FT if dh_ft is None else float(dh_ft)) * FT
    core = GpwsCore(unit_name, load_envelopes(), runways, terrain, dh if dh > 0 else None)
    core.gpws.powered_since(-core.gpws.env.boot_time_s)   # the flight starts with the aircraft powered
    return core


# ---------------------------------------------------------------- benchmark
