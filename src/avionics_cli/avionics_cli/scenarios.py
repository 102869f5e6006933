"""Fault scenarios as tests: a YAML file names a flight, its faults and what must happen.

    name: engine fire in the climb
    flight: {aircraft: b744, route: WSSS/02C WMKK/32L, seed: 1, duration: 15m}
    faults: [eec_3:fire@700s]
    expect:
      - eicas: {message: FIRE ENG 3, level: WARNING, within: 1s, after: eec_3:fire}
      - no_autopilot_disconnect: true

``tags`` (optional, lower-case words) group scenarios: ``make test`` flies the ones tagged
``quick`` (tests/test_scenarios.py) and checks every other file loads. Process faults
(``kill``, ``freeze``, ``restart``) are refused: the fast-time runner has no processes
(``silent`` is the bus-level way to lose a unit).

``./avionics scenario run FILE...`` flies each in fast time and checks every expectation
from what the avionics sent (the EICAS page lines, the GPWS words, the FCCs' monitor and
mode words: decoded from the bus as a display would) and from the plant's truth
(altitude, track, touchdown). Each expectation passes or fails with its reason.

Expectations (times: 90, 90s, 20m, 1h20m; ``after`` is a time or a fault of the file):
- ``eicas: {message, level, within, after}``: the message shows on the EICAS page (at
  that level) within ``within`` of ``after`` (default: any time);
- ``no_eicas: {level}`` (or a list of levels): no message of those levels shows (e.g.
  ``[WARNING, CAUTION]`` for a nominal flight; the crew's own autopilot disconnect after
  the roll-out is not counted); ``ignore: [texts]`` excepts some;
- ``gpws: {aural, within, after}`` / ``no_gpws: true`` (callouts excepted);
- ``isolated: {unit, within, after}`` / ``not_isolated: [units]``: the FCC monitor;
- ``autopilot_disconnect: {within, after}`` / ``no_autopilot_disconnect: true`` (the
  crew's normal disconnect after the roll-out is not one);
- ``touchdown: {runway, past_threshold_m: [lo, hi], centreline_m, sink_ft_s}``;
- ``max_altitude_ft: N``; ``max_track_excursion_nm: N`` (from the route's legs);
- ``completed: true|false``; ``flown_by_crew: false`` (no crew take-over).

Flight keys beyond the loading: ``qnh`` (hPa, the true sea-level pressure) and
``altimeter_setting`` (hPa, what the crew set on the ADCs; a wrong setting makes every
baro-corrected altitude, the one the FCCs fly, wrong by about 27 ft per hPa); ``terrain``
(features the plant, its radio altimeters and the GPWS all see).
"""
from __future__ import annotations

import math
import re
import time
from dataclasses import dataclass, field
from pathlib import Path

import yaml

EXPECTATION_KINDS = ("eicas", "no_eicas", "gpws", "no_gpws", "isolated", "not_isolated", "autopilot_disconnect",
                     "no_autopilot_disconnect", "touchdown", "max_altitude_ft", "max_track_excursion_nm",
                     "completed", "flown_by_crew")
FLIGHT_KEYS = {"aircraft", "route", "seed", "duration", "cruise_fl", "zfw_kg", "fuel_kg", "cost_index",
               "allow_fuel_shortage", "wind", "isa_dev", "forecast_wind", "forecast_isa_dev", "drag_factor",
               "fuel_flow_factor", "fmc_drag_factor", "fmc_fuel_flow_factor", "squawk", "callsign",
               "decision_height", "terrain", "irs_start", "qnh", "altimeter_setting"}
GPWS_AURALS = {"sink_rate": "SINK RATE", "pull_up": "PULL UP", "terrain": "TERRAIN TERRAIN", "dont_sink": "DON'T SINK",
               "too_low_gear": "TOO LOW GEAR", "too_low_flaps": "TOO LOW FLAPS", "too_low_terrain": "TOO LOW TERRAIN",
               "glideslope": "GLIDESLOPE", "terrain_pull_up": "TERRAIN TERRAIN PULL UP",
               "caution_terrain": "CAUTION TERRAIN", "bank_angle": "BANK ANGLE"}


class ScenarioError(ValueError):
    """A scenario file that cannot be run; the message is ``file:line: reason``."""


class _LineLoader(yaml.SafeLoader):
    pass


def _mapping(loader, node):
    loader.flatten_mapping(node)
    out = _Marked(loader.construct_pairs(node, deep=True))
    out.line = node.start_mark.line + 1
    out.key_lines = {k.value: k.start_mark.line + 1 for k, _ in node.value if hasattr(k, "value")}
    return out


class _Marked(dict):
    line = 0
    key_lines: dict = {}


_LineLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _mapping)


@dataclass
class Expectation:
    kind: str
    args: object
    line: int

    def describe(self) -> str:
        return f"{self.kind}: {self.args}"


@dataclass
class Scenario:
    path: str
    name: str
    flight: dict
    faults: list[str]
    expect: list[Expectation]
    description: str = ""
    tags: tuple[str, ...] = ()

    @property
    def label(self) -> str:
        return f"{Path(self.path).name}: {self.name}"


def _time(text, where: str) -> float:
    from avionics_bus.failures import FaultSpecError, parse_duration

    try:
        return parse_duration(str(text))
    except FaultSpecError as exc:
        raise ScenarioError(f"{where}: {exc}") from None


def fuel_alias(spec: str) -> str:
    """``fuel:KIND@...`` names the fuel system (the box the plant hosts, ``fsib_1``)."""
    return "fsib_1:" + spec.strip()[5:] if spec.strip().startswith("fuel:") else spec


def load(path: str | Path) -> Scenario:
    """Reads and checks a scenario: unknown keys, units, fault kinds, expectations and
    times are refused with the file, the line and the reason."""
    from avionics_bus.config import load_wiring
    from avionics_bus.failures import FaultSpecError, check_faults, parse_fault

    from . import registry

    path = Path(path)
    try:
        doc = yaml.load(path.read_text(), Loader=_LineLoader)
    except OSError as exc:
        raise ScenarioError(f"{path}: cannot read: {exc.strerror or exc}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        raise ScenarioError(f"{path}:{mark.line + 1 if mark else 1}: not valid YAML: "
                            f"{getattr(exc, 'problem', exc)}") from None
    if not isinstance(doc, dict):
        raise ScenarioError(f"{path}:1: a scenario is a mapping (name, flight, faults, expect)")

    def at(d, key=None) -> str:
        line = d.key_lines.get(key, d.line) if isinstance(d, _Marked) else 1
        return f"{path}:{line}"

    unknown = set(doc) - {"name", "description", "tags", "flight", "faults", "expect"}
    if unknown:
        k = sorted(unknown)[0]
        raise ScenarioError(f"{at(doc, k)}: unknown key {k!r} (keys: name, description, tags, flight, faults, expect)")
    tags = doc.get("tags") or []
    if not isinstance(tags, list) or not all(isinstance(t, str) and re.fullmatch(r"[a-z][a-z0-9_-]*", t) for t in tags):
        raise ScenarioError(f"{at(doc, 'tags')}: tags is a list of lower-case words, e.g. [quick, gpws]")
    flight = doc.get("flight") or {}
    if not isinstance(flight, dict):
        raise ScenarioError(f"{at(doc, 'flight')}: flight must be a mapping")
    for k in flight:
        if k not in FLIGHT_KEYS:
            raise ScenarioError(f"{at(flight, k)}: unknown flight key {k!r}; keys: {', '.join(sorted(FLIGHT_KEYS))}")
    if "duration" in flight:
        _time(flight["duration"], at(flight, "duration"))
    if flight.get("terrain"):
        from avionics_common.terrain import TerrainError, spec_from_parameter, terrain_from_spec

        try:
            terrain_from_spec(spec_from_parameter(_plain(flight["terrain"])), source="terrain")
        except TerrainError as exc:
            raise ScenarioError(f"{at(flight, 'terrain')}: {exc}") from None
    wiring = load_wiring()
    faults = [fuel_alias(str(f)) for f in (doc.get("faults") or [])]
    parsed = []
    for i, spec in enumerate(faults):
        where = f"{path}:{(doc.key_lines.get('faults', 0) + 1 + i) if isinstance(doc, _Marked) else 1}"
        try:
            parsed.append(parse_fault(spec))
        except FaultSpecError as exc:
            raise ScenarioError(f"{where}: {exc}") from None
    try:
        check_faults(parsed, registry.failure_kinds(wiring), registry.failure_params(wiring))
    except FaultSpecError as exc:
        raise ScenarioError(f"{at(doc, 'faults')}: {exc}") from None
    for i, f in enumerate(parsed):
        if f.level == "process":  # the fast-time engine has no processes to kill or stop
            line = doc.key_lines.get("faults", 0) + 1 + i if isinstance(doc, _Marked) else 1
            raise ScenarioError(f"{path}:{line}: {f.kind} is a process fault, which the fast-time runner cannot "
                                f"enact; use {f.unit}:silent@... (the bus goes silent) instead")
    expect = []
    for item in doc.get("expect") or []:
        if not isinstance(item, dict) or len(item) != 1:
            raise ScenarioError(f"{at(doc, 'expect')}: each expectation is one 'kind: arguments' pair")
        (kind, args), = item.items()
        if kind not in EXPECTATION_KINDS:
            raise ScenarioError(f"{at(item, kind)}: unknown expectation {kind!r}; kinds: {', '.join(EXPECTATION_KINDS)}")
        e = Expectation(kind, args, item.line)
        _check_args(e, f"{path}:{item.line}", parsed)
        expect.append(e)
    return Scenario(str(path), str(doc.get("name") or path.stem), _plain(flight), faults, expect,
                    str(doc.get("description") or ""), tuple(tags))


def _plain(x):
    """The loader's line-marked mappings as plain dicts (they go to YAML and to workers)."""
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_plain(v) for v in x]
    return x


def _check_args(e: Expectation, where: str, faults) -> None:
    a = e.args
    if e.kind in ("eicas", "gpws", "isolated", "autopilot_disconnect"):
        if not isinstance(a, dict):
            raise ScenarioError(f"{where}: {e.kind} takes a mapping")
        need = {"eicas": "message", "gpws": "aural", "isolated": "unit"}.get(e.kind)
        if need and need not in a:
            raise ScenarioError(f"{where}: {e.kind} needs {need}")
        for k in ("within",):
            if k in a:
                _time(a[k], where)
        if "after" in a:
            after = str(a["after"])
            if re.match(r"^[a-z][a-z0-9_]*:[a-z_]+", after):
                if not any(f"{f.unit}:{f.kind}" == after.split("@")[0] for f in faults):
                    raise ScenarioError(f"{where}: after {after!r} names no fault of this scenario")
            else:
                _time(after, where)
        if e.kind == "eicas" and a.get("level") not in (None, "WARNING", "CAUTION", "ADVISORY", "MEMO", "STATUS"):
            raise ScenarioError(f"{where}: level {a['level']!r} is not WARNING, CAUTION, ADVISORY, MEMO or STATUS")
        if e.kind == "gpws" and str(a["aural"]).upper() not in GPWS_AURALS.values():
            raise ScenarioError(f"{where}: GPWS aural {a['aural']!r} is not one of {', '.join(GPWS_AURALS.values())}")
    elif e.kind in ("max_altitude_ft", "max_track_excursion_nm"):
        if isinstance(a, bool) or not isinstance(a, (int, float)):
            raise ScenarioError(f"{where}: {e.kind} takes a number")
    elif e.kind == "touchdown" and not isinstance(a, dict):
        raise ScenarioError(f"{where}: touchdown takes a mapping (runway, past_threshold_m, centreline_m, sink_ft_s)")


# ---------------------------------------------------------------- what the avionics said
@dataclass
class Observations:
    eicas: list[tuple[float, str, str]] = field(default_factory=list)      # (first shown, text, level)
    gpws: list[tuple[float, str]] = field(default_factory=list)           # (onset, aural)
    isolated: dict[str, float] = field(default_factory=dict)              # unit -> first isolation
    ap_disconnects: list[float] = field(default_factory=list)             # warning onsets
    max_altitude_m: float = -math.inf
    max_excursion_m: float = 0.0


class Observer:
    """A tap on the fast-time engine: decodes the words a display or a recorder would."""

    LEVELS = {1: "WARNING", 2: "CAUTION", 3: "ADVISORY", 4: "MEMO"}

    def __init__(self, wiring):
        from eicas_node.alert_table import load_table

        self.wiring = wiring
        self.obs = Observations()
        self.table = load_table()
        labels = wiring.labels
        self.lines = {labels.get("eicas", f"eicas_line_{i}").label: labels.get("eicas", f"eicas_line_{i}")
                      for i in range(1, 12)}
        self.gpws_specs = {labels.get("gpws", n).label: labels.get("gpws", n) for n in ("gpws_discrete", "gpws_alerts")}
        self.fcc_status = labels.get("fcc", "fcc_status")
        self.fma = labels.get("fcc", "fma")
        self._shown: set[str] = set()
        self._gpws_on: set[str] = set()
        self._ap_warning = False
        self.t = 0.0

    def __call__(self, msg) -> None:
        if msg.is_channel:
            return
        src = msg.source
        if src == "eicas":
            self._eicas(msg)
        elif src == "gpws":
            self._gpws(msg)
        elif src.startswith("fcc_"):
            self._fcc(msg)

    def _time(self, msg) -> float:
        return msg.frame * self.wiring.base_frame_ns / 1e9

    def _decode(self, spec, word):
        value, status = spec.decode(word)
        return value if status == 0 else None

    def _eicas(self, msg) -> None:
        from avionics_bus.a429 import label_of

        for w in msg.payload:
            spec = self.lines.get(label_of(w))
            if spec is None:
                continue
            f = self._decode(spec, w)
            if not f or not f.get("message"):
                continue
            m = self.table.by_number.get(f["message"])
            if m is not None and m.id not in self._shown:
                self._shown.add(m.id)
                self.obs.eicas.append((self._time(msg), m.text, m.level))

    def _gpws(self, msg) -> None:
        from avionics_bus.a429 import label_of

        on = set()
        for w in msg.payload:
            spec = self.gpws_specs.get(label_of(w))
            if spec is None:
                continue
            f = self._decode(spec, w) or {}
            on |= {GPWS_AURALS[k] for k, v in f.items() if v and k in GPWS_AURALS}
        for aural in sorted(on - self._gpws_on):
            self.obs.gpws.append((self._time(msg), aural))
        self._gpws_on = on

    def _fcc(self, msg) -> None:
        from avionics_bus.a429 import label_of

        for w in msg.payload:
            lab = label_of(w)
            if lab == self.fcc_status.label:
                f = self._decode(self.fcc_status, w) or {}
                for side in "lcr":
                    if f.get(f"isolated_{side}") and f"fcc_{side}" not in self.obs.isolated:
                        self.obs.isolated[f"fcc_{side}"] = self._time(msg)
            elif lab == self.fma.label:
                f = self._decode(self.fma, w) or {}
                warn = bool(f.get("autopilot_disconnect_warning"))
                if warn and not self._ap_warning:
                    self.obs.ap_disconnects.append(self._time(msg))
                self._ap_warning = warn

    def sample_truth(self, plant, legs) -> None:
        """Every simulated second: altitude and the distance from the route's legs."""
        s = plant.state
        self.obs.max_altitude_m = max(self.obs.max_altitude_m, s.h_m)
        if not s.on_ground and legs:
            from avionics_common.geodesy import cross_track_m, distance_m

            d = min(abs(cross_track_m(s.lat_rad, s.lon_rad, a[0], a[1], crs))
                    if distance_m(a[0], a[1], s.lat_rad, s.lon_rad) <= length + 5000.0 else math.inf
                    for a, crs, length in legs)
            if d < math.inf:
                self.obs.max_excursion_m = max(self.obs.max_excursion_m, d)


# ---------------------------------------------------------------- flying one
@dataclass
class Result:
    scenario: str
    name: str
    passed: bool
    checks: list[tuple[bool, str, str]]       # (passed, expectation, reason)
    summary: dict
    seconds: float
    error: str = ""


def _options(sc: Scenario):
    from .flight import FlyOptions

    f = sc.flight

    def wind(v):
        from fmc_node.predict_cli import wind_arg

        return wind_arg(str(v)) if v else None
    opts = FlyOptions(aircraft=str(f.get("aircraft", "b744")), route=str(f.get("route", "WSSS/02C WMKK/32L")),
                      seed=int(f.get("seed", 1)), engine="fasttime", quiet=True, faults=list(sc.faults),
                      duration_s=_time(f["duration"], sc.path) if "duration" in f else 0.0,
                      cruise_fl=float(f.get("cruise_fl", 0.0)), zfw_kg=float(f.get("zfw_kg", 0.0)),
                      fuel_kg=float(f.get("fuel_kg", 0.0)), cost_index=float(f.get("cost_index", 80.0)),
                      allow_fuel_shortage=bool(f.get("allow_fuel_shortage", False)), wind=wind(f.get("wind")),
                      isa_dev_k=float(f.get("isa_dev", 0.0)), forecast_wind=wind(f.get("forecast_wind")),
                      forecast_isa_dev_k=float(f.get("forecast_isa_dev", 0.0)),
                      drag_factor=float(f.get("drag_factor", 1.0)), fuel_flow_factor=float(f.get("fuel_flow_factor", 1.0)),
                      fmc_drag_factor=float(f.get("fmc_drag_factor", 1.0)),
                      fmc_fuel_flow_factor=float(f.get("fmc_fuel_flow_factor", 1.0)),
                      squawks=[str(x) for x in (f.get("squawk") or [])] if isinstance(f.get("squawk"), list)
                      else ([str(f["squawk"])] if f.get("squawk") else []),
                      callsign=str(f.get("callsign", "")), decision_height_ft=float(f.get("decision_height", 200.0)),
                      terrain=f["terrain"] if isinstance(f.get("terrain"), str) else
                      (yaml.safe_dump(f["terrain"]) if f.get("terrain") else ""),
                      irs_start=str(f.get("irs_start", "aligned")), qnh_hpa=float(f.get("qnh", 1013.25)),
                      altimeter_setting_hpa=float(f.get("altimeter_setting", 0.0)))
    return opts


def run_scenario(path: str) -> Result:
    """Flies one scenario file in fast time and checks its expectations (picklable: the
    process pool and Dask workers call it with the file's path)."""
    from avionics_bus.failures import parse_fault
    from navdata import parse_route

    from .fasttime import build_engine
    from .flight import FlightError, prepare

    t0 = time.monotonic()
    try:
        sc = load(path)
        opts = _options(sc)
        wiring, faults, _ = prepare(opts)
    except (ScenarioError, FlightError, ValueError) as exc:
        return Result(str(path), Path(path).stem, False, [], {}, 0.0, error=str(exc))
    observer = Observer(wiring)
    engine, plant = build_engine(opts, wiring, faults, taps=[observer])
    legs = _legs(parse_route(opts.route))
    end = round(opts.duration_s * 1e9 / wiring.base_frame_ns) if opts.duration_s > 0 else None
    per_s = round(1e9 / wiring.base_frame_ns)
    while not getattr(plant, "finished", False) and (end is None or engine.frame < end):
        engine.step_frame()
        if engine.frame % per_s == 0:
            observer.sample_truth(plant, legs)
        if engine.frame > 6 * 3600 * per_s:
            break
    summary = plant.summary()
    summary["stopped_by"] = "--duration" if end is not None and not plant.finished else None
    fault_times = {f"{f.unit}:{f.kind}": f.start_s for f in (parse_fault(s) for s in sc.faults)}
    checks = [evaluate(e, observer.obs, summary, fault_times) for e in sc.expect]
    return Result(sc.path, sc.name, all(c[0] for c in checks), checks, summary, time.monotonic() - t0)


def _legs(route):
    from avionics_common.geodesy import bearing_rad, distance_m

    out = []
    pts = [(math.radians(p.lat_deg), math.radians(p.lon_deg)) for p in route.points]
    for a, b in zip(pts, pts[1:]):
        out.append((a, bearing_rad(*a, *b), distance_m(*a, *b)))
    return out


def _window(args: dict, fault_times: dict) -> tuple[float, float]:
    after = args.get("after")
    if after is None:
        t0 = 0.0
    elif str(after).split("@")[0] in fault_times:
        t0 = fault_times[str(after).split("@")[0]]
    else:
        t0 = _time(after, "after")
    within = _time(args["within"], "within") if "within" in args else math.inf
    return t0, t0 + within


def _clock(t: float) -> str:
    t = int(t)
    return f"{t // 3600}:{t % 3600 // 60:02d}:{t % 60:02d}"


def evaluate(e: Expectation, obs: Observations, summary: dict, fault_times: dict) -> tuple[bool, str, str]:
    """(passed, the expectation, why)."""
    a, what = e.args, e.describe()
    if e.kind == "eicas":
        t0, t1 = _window(a, fault_times)
        text, level = str(a["message"]).upper(), a.get("level")
        hits = [(t, lv) for t, tx, lv in obs.eicas if tx.upper() == text]
        ok = [(t, lv) for t, lv in hits if t0 <= t <= t1 + 1e-6 and (level is None or lv == level)]
        if ok:
            return True, what, f"{text} ({ok[0][1]}) at {_clock(ok[0][0])}, {ok[0][0] - t0:.1f} s after {a.get('after', 0)}"
        if hits:
            return False, what, f"{text} came up at {_clock(hits[0][0])} as {hits[0][1]}, not in the window"
        return False, what, f"{text} never came up (seen: {', '.join(sorted({tx for _, tx, _ in obs.eicas})) or 'none'})"
    if e.kind == "no_eicas":
        wanted = a.get("level") if isinstance(a, dict) else a
        levels = set(wanted if isinstance(wanted, list) else [wanted])
        ignore = {str(x).upper() for x in (a.get("ignore", []) if isinstance(a, dict) else [])}
        bad = [(t, tx, lv) for t, tx, lv in obs.eicas if lv in levels and tx.upper() not in ignore
               and not (tx.upper() == ">AUTOPILOT DISC" and _normal_disconnect(t, summary))]
        return (not bad, what, "none came up" if not bad else
                "; ".join(f"{tx} ({lv}) at {_clock(t)}" for t, tx, lv in bad[:5]))
    if e.kind == "gpws":
        t0, t1 = _window(a, fault_times)
        aural = str(a["aural"]).upper()
        hits = [t for t, x in obs.gpws if x == aural]
        ok = [t for t in hits if t0 <= t <= t1 + 1e-6]
        if ok:
            return True, what, f"{aural} at {_clock(ok[0])}"
        return False, what, (f"{aural} at {_clock(hits[0])}, not in the window" if hits else
                             f"{aural} never sounded (heard: {', '.join(sorted({x for _, x in obs.gpws})) or 'none'})")
    if e.kind == "no_gpws":
        return (not obs.gpws, what, "nothing sounded" if not obs.gpws else
                "; ".join(f"{x} at {_clock(t)}" for t, x in obs.gpws[:5]))
    if e.kind == "isolated":
        t0, t1 = _window(a, fault_times)
        t = obs.isolated.get(a["unit"])
        if t is not None and t0 <= t <= t1 + 1e-6:
            return True, what, f"{a['unit']} isolated at {_clock(t)}, {t - t0:.2f} s after"
        return False, what, (f"{a['unit']} isolated at {_clock(t)}, not in the window" if t is not None
                             else f"{a['unit']} was not isolated")
    if e.kind == "not_isolated":
        units = a if isinstance(a, list) else [a]
        bad = [u for u in units if u in obs.isolated]
        return (not bad, what, "none isolated" if not bad else
                ", ".join(f"{u} at {_clock(obs.isolated[u])}" for u in bad))
    if e.kind in ("autopilot_disconnect", "no_autopilot_disconnect"):
        failure = [t for t in obs.ap_disconnects if not _normal_disconnect(t, summary)]
        if e.kind == "no_autopilot_disconnect":
            return (not failure, what, "none (but the crew's after the roll-out)" if not failure else
                    f"at {', '.join(_clock(t) for t in failure)}")
        t0, t1 = _window(a, fault_times)
        ok = [t for t in failure if t0 <= t <= t1 + 1e-6]
        return (bool(ok), what, f"at {_clock(ok[0])}" if ok else
                f"none in the window (at: {', '.join(_clock(t) for t in failure) or 'never'})")
    if e.kind == "touchdown":
        td = summary.get("touchdown")
        if not td:
            return False, what, "no touchdown"
        problems = []
        if "runway" in a and td.get("runway") != a["runway"]:
            problems.append(f"on {td.get('runway') or 'no runway'}")
        lo, hi = a.get("past_threshold_m", [-math.inf, math.inf])
        d = td.get("distance_past_threshold_m")
        if d is None or not lo <= d <= hi:
            problems.append(f"{d} m past the threshold")
        if "centreline_m" in a and (td.get("lateral_offset_m") is None or abs(td["lateral_offset_m"]) > a["centreline_m"]):
            problems.append(f"{td.get('lateral_offset_m')} m off the centreline")
        if "sink_ft_s" in a and (td.get("sink_rate_ft_s") is None or td["sink_rate_ft_s"] > a["sink_ft_s"]):
            problems.append(f"sink {td.get('sink_rate_ft_s')} ft/s")
        return (not problems, what, "; ".join(problems) if problems else
                f"{td['runway']} {d:.0f} m past, {td['lateral_offset_m']:+.2f} m, {td['sink_rate_ft_s']:.2f} ft/s")
    if e.kind == "max_altitude_ft":
        h = obs.max_altitude_m / 0.3048
        return h <= a, what, f"highest {h:,.0f} ft"
    if e.kind == "max_track_excursion_nm":
        x = obs.max_excursion_m / 1852.0
        return x <= a, what, f"furthest {x:.2f} nm from the route"
    if e.kind == "completed":
        done = bool(summary.get("completed"))
        return done == bool(a), what, "the flight ended at the stop" if done else "the flight did not end"
    if e.kind == "flown_by_crew":
        crew = [i for i in summary.get("flown_by") or [] if i.get("by") == "crew"]
        return (bool(crew) == bool(a), what, "the crew flew" if crew else "the FCCs flew throughout")
    return False, what, "unknown expectation"


def _normal_disconnect(t: float, summary: dict) -> bool:
    """The crew's own disconnect after the roll-out (not a failure's)."""
    phases = summary.get("phases") or []
    rollout = 0.0
    for p in phases:
        if p["phase"] == "rollout":
            return t >= rollout
        rollout += p["time_s"]
    return False


# ---------------------------------------------------------------- many
def run_many(paths: list[str], workers: int = 1, dask_address: str | None = None) -> list[Result]:
    """Scenarios on a local process pool (``workers``) or a Dask cluster, in file order."""
    if dask_address:
        from distributed import Client

        client = Client(dask_address)
        try:
            futures = client.map(run_scenario, paths, pure=False)
            return client.gather(futures)
        finally:
            client.close()
    if workers <= 1 or len(paths) == 1:
        return [run_scenario(p) for p in paths]
    import multiprocessing

    with multiprocessing.get_context("spawn").Pool(workers) as pool:
        return pool.map(run_scenario, paths, chunksize=1)


def junit_xml(results: list[Result]) -> str:
    """The results as JUnit XML: one testcase per scenario, a failure per failed expectation."""
    from xml.etree import ElementTree as ET

    suite = ET.Element("testsuite", name="avionics scenarios", tests=str(len(results)),
                       failures=str(sum(1 for r in results if not r.passed and not r.error)),
                       errors=str(sum(1 for r in results if r.error)),
                       time=f"{sum(r.seconds for r in results):.2f}")
    for r in results:
        case = ET.SubElement(suite, "testcase", classname=Path(r.scenario).stem, name=r.name, time=f"{r.seconds:.2f}")
        if r.error:
            ET.SubElement(case, "error", message=r.error).text = r.error
            continue
        failed = [c for c in r.checks if not c[0]]
        if failed:
            text = "\n".join(f"{w}: {why}" for _, w, why in failed)
            ET.SubElement(case, "failure", message=f"{len(failed)} expectation(s) not met").text = text
        ET.SubElement(case, "system-out").text = "\n".join(f"{'PASS' if ok else 'FAIL'} {w}: {why}"
                                                           for ok, w, why in r.checks)
    return ET.tostring(ET.ElementTree(suite).getroot(), encoding="unicode")


def scenario_files(args_files: list[str]) -> list[str]:
    """Files and directories (every *.yaml in them) -> scenario files, sorted."""
    out = []
    for a in args_files:
        p = Path(a)
        if p.is_dir():
            out += sorted(str(x) for x in p.glob("*.yaml"))
        else:
            out.append(str(p))
    return out


def run(args, out=None) -> int:
    import sys

    out = out or sys.stdout
    paths = scenario_files(args.files)
    if not paths:
        print("avionics scenario: error: no scenario files", file=sys.stderr)
        return 2
    if args.scenario_command == "check":
        bad = 0
        for p in paths:
            try:
                sc = load(p)
                print(f"ok   {p}: {sc.name} ({len(sc.faults)} faults, {len(sc.expect)} expectations)", file=out)
            except ScenarioError as exc:
                bad += 1
                print(f"bad  {exc}", file=out)
        return 2 if bad else 0
    t0 = time.monotonic()
    results = run_many(paths, args.workers, args.dask)
    for r in results:
        mark = "PASS" if r.passed else ("ERROR" if r.error else "FAIL")
        print(f"{mark:<5} {r.scenario}: {r.name} ({r.seconds:.0f} s)", file=out)
        if r.error:
            print(f"      {r.error}", file=out)
        for ok, w, why in r.checks:
            print(f"      {'ok  ' if ok else 'FAIL'} {w}: {why}", file=out)
    n_pass = sum(r.passed for r in results)
    print(f"{n_pass}/{len(results)} scenarios passed in {time.monotonic() - t0:.0f} s", file=out)
    if args.junit:
        Path(args.junit).write_text(junit_xml(results))
        print(f"wrote {args.junit}", file=out)
    if any(r.error for r in results):
        return 2
    return 0 if n_pass == len(results) else 1


# ---------------------------------------------------------------- benchmark
def bench_scenarios(quick: bool = False) -> list[dict]:
    """Scenarios per hour of wall time, flown by this machine's cores: the library's quick
    scenarios (in quick mode two 30 s flights) on one process and on a pool of two, and
    the campaign's speed-up with the second worker."""
    import tempfile

    from avionics_bus.config import workspace_dir

    library = workspace_dir() / "scenarios"
    with tempfile.TemporaryDirectory() as d:
        if quick:
            paths = []
            for seed in (1, 2):
                p = Path(d) / f"bench_{seed}.yaml"
                p.write_text(f"name: bench {seed}\nflight: {{seed: {seed}, duration: 30s}}\nexpect:\n"
                             "  - completed: false\n")
                paths.append(str(p))
        else:
            paths = [str(p) for p in sorted(library.glob("*.yaml")) if "quick" in load(p).tags]
        figures = {}
        for workers in (1, 2):
            t0 = time.perf_counter()
            results = run_many(paths, workers=workers)
            wall = time.perf_counter() - t0
            if any(r.error for r in results):
                raise RuntimeError("; ".join(r.error for r in results if r.error))
            figures[workers] = len(paths) / wall * 3600.0
    return [
        {"name": "scenarios_per_hour_one_worker", "value": round(figures[1], 1), "unit": "scenarios/h",
         "higher_is_better": True},
        {"name": "scenarios_per_hour_two_workers", "value": round(figures[2], 1), "unit": "scenarios/h",
         "higher_is_better": True},
        {"name": "scenario_campaign_speedup_two_workers", "value": round(figures[2] / figures[1], 2), "unit": "x",
         "higher_is_better": True},
    ]
