"""``./avionics fly``: one flight on the ROS graph (one process per LRU, or one process)
or in fast time, with a live status line and a summary at the end."""
from __future__ import annotations

import json
import os
import shutil
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from avionics_bus.config import load_wiring
from avionics_bus.failures import FaultSpecError, check_faults, parse_fault

from . import registry
from .launcher import ProcessLauncher, child_env, make_run_dir, read_summary, side_containers

VERSION = "0.1.0"


class FlightError(RuntimeError):
    """A flight that cannot start or did not finish; the message says why."""


@dataclass
class FlyOptions:
    aircraft: str = "b744"
    route: str = "WSSS/02C WMKK/32L"
    speed: float = 10.0          # 0 = as fast as possible
    seed: int = 1
    engine: str = "ros"          # ros or fasttime
    single_process: bool = False
    containers: str = ""         # "sides": component containers (launcher.side_containers)
    record: str | None = None
    overwrite: bool = False      # replace an existing recording
    summary_json: str | None = None
    faults: list[str] = field(default_factory=list)
    duration_s: float = 0.0      # 0 = the whole flight
    domain_id: int | None = None
    quiet: bool = False
    irs_start: str = "aligned"
    cost_index: float = 80.0     # FMC INIT, kg/min
    cruise_fl: float = 0.0       # cruise flight level (0: chosen for the route)
    zfw_kg: float = 0.0          # 0: OEW + 60 % of the maximum payload
    fuel_kg: float = 0.0         # 0: the FMC's plan (trip + reserves)
    allow_fuel_shortage: bool = False   # fly a fuel load below the FMC's trip + reserves
    wind: tuple | None = None           # the true wind (from deg, kt)
    isa_dev_k: float = 0.0              # the true temperature deviation
    forecast_wind: tuple | None = None  # what the crew enters on the FMC
    forecast_isa_dev_k: float = 0.0
    drag_factor: float = 1.0            # the airframe's truth against the book
    fuel_flow_factor: float = 1.0
    fmc_drag_factor: float = 1.0        # the FMC's PERF FACTOR entries
    fmc_fuel_flow_factor: float = 1.0
    ready_timeout_s: float = 60.0
    absence_timeout_s: float = 2.0
    keep_logs: bool = False             # keep the run's log directory after a good flight
    squawks: list = field(default_factory=list)   # "2000", "7700@15m": the transponder code and changes
    callsign: str = ""
    decision_height_ft: float = 200.0
    terrain: str = ""                   # terrain features (YAML text or file)
    qnh_hpa: float = 1013.25            # the true sea-level pressure
    altimeter_setting_hpa: float = 0.0  # the crew's baro setting (0: the QNH)
    start_time_utc: str = ""            # the flight's date and time (default: now)
    view: bool = False                  # also serve the teaching view (./avionics view)
    jettison: str = ""                  # "FTR_KG@TIME": jettison to this fuel to remain (747-400)


def check_record_path(path: str, overwrite: bool = False) -> Path:
    """Refuses a recording path that cannot be written, before anything starts: the file
    is created (and removed again) where it will go, so the reason is the system's own."""
    if not path or not path.strip():
        raise FlightError("--record needs a file name (e.g. bag_recordings/flight.mcap)")
    p = Path(path)
    if p.is_dir():
        raise FlightError(f"--record {path}: is a directory; give a file name such as {p / 'flight.mcap'}")
    if p.suffix != ".mcap":
        raise FlightError(f"--record {path}: the name must end in .mcap")
    if p.exists() and not overwrite:
        raise FlightError(f"--record {path}: the file exists; choose another name or add --overwrite")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise FlightError(f"--record {path}: directory {parent} does not exist")
    probe = parent / f".{p.name}.avionics-check-{os.getpid()}"
    try:
        with open(probe, "xb") as fh:
            fh.write(b"\0" * 4096)
    except OSError as exc:
        raise FlightError(f"--record {path}: cannot write in {parent}: {exc.strerror or exc}") from None
    finally:
        try:
            probe.unlink()
        except OSError:
            pass
    if p.exists() and not os.access(p, os.W_OK):
        raise FlightError(f"--record {path}: not writable")
    return p.resolve()


def check_fault_specs(specs, wiring, engine: str = "ros", aircraft: str | None = None) -> list:
    """``--fault`` specs parsed and checked (also a fault typed into ``./avionics view``);
    with ``aircraft``, fuel-system faults are checked against that type's tanks, pumps and
    valves. ``fuel:KIND@...`` names the fuel system (the box the plant hosts, fsib_1)."""
    from .scenarios import fuel_alias

    plant = wiring.plant
    faults = []
    try:
        for spec in specs:
            faults.append(parse_fault(fuel_alias(spec)))
        check_faults(faults, registry.failure_kinds(wiring), registry.failure_params(wiring))
    except FaultSpecError as exc:
        raise FlightError(str(exc)) from None
    check_fuel = getattr(registry.core_module(plant), "check_fuel_faults", None)
    if check_fuel is not None and aircraft:
        try:
            check_fuel(aircraft, faults)
        except ValueError as exc:
            raise FlightError(str(exc)) from None
    for f in faults:
        if f.level == "process" and (f.unit == plant.name or wiring.units[f.unit].equipment.hosted_by):
            raise FlightError(f"fault {f.spec()}: {f.unit} is not a process of its own "
                              f"(the plant hosts it); use a unit-level kind")
        if f.level == "process" and engine == "fasttime":
            raise FlightError(f"fault {f.spec()}: process faults need the ROS engine")
    return faults


def check_jettison(opts: FlyOptions) -> None:
    """``--jettison FTR_KG@TIME``: the crew's selector on both FCMCs (the master obeys it),
    added to the flight's faults as the FCMCs' jettison events."""
    if not opts.jettison:
        return
    ftr_text, _, when = opts.jettison.partition("@")
    try:
        ftr = float(ftr_text)
    except ValueError:
        raise FlightError(f"--jettison {opts.jettison}: the fuel to remain {ftr_text!r} is not a number") from None
    from avionics_common.aircraft import load_aircraft

    lay = load_aircraft(opts.aircraft).fuel_layout
    if lay is None or not any(v.kind == "nozzle" for v in lay.valves):
        raise FlightError(f"--jettison: the {opts.aircraft} has no fuel jettison system")
    if ftr < 0:
        raise FlightError(f"--jettison {opts.jettison}: the fuel to remain must not be negative")
    opts.faults = list(opts.faults) + [f"{u}:jettison@{when or '0s'}:ftr_kg={ftr_text}" for u in ("fcmc_1", "fcmc_2")]


def prepare(opts: FlyOptions):
    """Everything checked before a process starts: faults, aircraft, route, paths."""
    if opts.containers and (opts.single_process or opts.engine == "fasttime"):
        raise FlightError(f"--containers {opts.containers} is a way to run the ROS graph: not with "
                          + ("--single-process" if opts.single_process else "--engine fasttime"))
    wiring = load_wiring()
    plant = wiring.plant
    if not registry.is_built(plant):
        raise FlightError(f"the plant ({plant.equipment.package}) is not built; run `make setup`")
    check_jettison(opts)
    faults = check_fault_specs(opts.faults, wiring, opts.engine, opts.aircraft)
    plant_core = registry.core_module(plant)
    check = getattr(plant_core, "check_flight", None)
    if check is not None:
        try:
            check(opts.aircraft, opts.route, opts.cruise_fl * 100.0, opts.zfw_kg, opts.fuel_kg)
        except ValueError as exc:
            raise FlightError(str(exc)) from None
    check_crew_settings(opts)
    record = str(check_record_path(opts.record, opts.overwrite)) if opts.record is not None else ""
    if not opts.start_time_utc:
        opts.start_time_utc = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    from avionics_ros.params import parse_start_time

    try:
        parse_start_time(opts.start_time_utc)
    except ValueError as exc:
        raise FlightError(f"--start-time: {exc}") from None
    plan(opts)
    return wiring, faults, record


def check_crew_settings(opts: FlyOptions) -> None:
    """The transponder code(s), call sign and terrain features, refused before the flight."""
    from xpdr_node.core import parse_squawks
    from xpdr_node.modes import check_callsign

    try:
        parse_squawks(",".join(opts.squawks))
    except ValueError as exc:
        raise FlightError(f"--squawk: {exc}") from None
    try:
        check_callsign(opts.callsign)
    except ValueError as exc:
        raise FlightError(f"--callsign: {exc}") from None
    if opts.terrain:
        from avionics_common.terrain import TerrainError, spec_from_parameter, terrain_from_spec

        try:
            terrain_from_spec(spec_from_parameter(opts.terrain), base=None)
        except (TerrainError, ValueError, OSError) as exc:
            raise FlightError(f"--terrain: {exc}") from None


def plan(opts: FlyOptions) -> None:
    """The dispatcher's loading from the FMC's prediction: ZFW, cruise level and fuel not
    given are planned; a loading the FMC says cannot make it is refused (FlightError)."""
    from avionics_bus.units import KT
    from fmc_node.planning import LoadingError, plan_loading
    from navdata import RouteError, UnknownIdentError, parse_route, with_runways

    try:  # ATC's runways for the actual wind, written into the route: every unit flies the same
        wind = (opts.wind[0], opts.wind[1] * KT) if opts.wind else None
        opts.route = with_runways(opts.route, parse_route(opts.route, wind=wind))
    except (RouteError, UnknownIdentError) as exc:
        raise FlightError(f"route {opts.route!r}: {exc}") from None
    try:
        loaded = plan_loading(params_of(opts), allow_fuel_shortage=opts.allow_fuel_shortage)
    except LoadingError as exc:
        hint = "" if opts.allow_fuel_shortage or "below the FMC" not in str(exc) else \
            " (add --allow-fuel-shortage to fly it anyway)"
        raise FlightError(f"loading refused: {exc}{hint}") from None
    opts.zfw_kg, opts.fuel_kg, opts.cruise_fl = loaded.zfw_kg, loaded.fuel_kg, loaded.cruise_altitude_ft / 100.0


def loading(opts: FlyOptions) -> dict:
    """The loading, the FMC's entries and the world's truth, as flight parameters."""
    wind = opts.wind or (0.0, 0.0)
    forecast = opts.forecast_wind or (0.0, 0.0)
    return {"cost_index": float(opts.cost_index), "cruise_altitude_ft": float(opts.cruise_fl) * 100.0,
            "zfw_kg": float(opts.zfw_kg), "fuel_kg": float(opts.fuel_kg),
            "wind_from_deg": float(wind[0]), "wind_speed_kt": float(wind[1]), "isa_deviation_k": float(opts.isa_dev_k),
            "forecast_wind_from_deg": float(forecast[0]), "forecast_wind_speed_kt": float(forecast[1]),
            "forecast_isa_deviation_k": float(opts.forecast_isa_dev_k),
            "drag_factor": float(opts.drag_factor), "fuel_flow_factor": float(opts.fuel_flow_factor),
            "fmc_drag_factor": float(opts.fmc_drag_factor), "fmc_fuel_flow_factor": float(opts.fmc_fuel_flow_factor)}


def params_of(opts: FlyOptions, **more):
    from avionics_ros.params import FlightParams

    start = {"start_time_utc": opts.start_time_utc} if opts.start_time_utc else {}
    crew = {"xpdr_squawk": ",".join(opts.squawks) or "2000", "xpdr_callsign": opts.callsign,
            "decision_height_ft": float(opts.decision_height_ft), "terrain": opts.terrain,
            "qnh_hpa": float(opts.qnh_hpa), "altimeter_setting_hpa": float(opts.altimeter_setting_hpa)}
    return FlightParams(aircraft=opts.aircraft, route=opts.route, seed=opts.seed, irs_start=opts.irs_start,
                        **loading(opts), faults=list(opts.faults) or [""], max_sim_time_s=opts.duration_s,
                        **start, **crew, **more)


def flight_params(opts: FlyOptions, running: list[str], record: str, summary_path: str):
    return params_of(opts, running_units=running or [""], speed=opts.speed,
                   absence_timeout_s=opts.absence_timeout_s, ready_timeout_s=opts.ready_timeout_s,
                   recorder_window_frames=25 if record else 0, record_path=record, record_overwrite=opts.overwrite,
                   summary_path=summary_path, software_version=VERSION)


class StatusLine:
    """The live one-line status: in place on a terminal, a line a minute otherwise."""

    def __init__(self, quiet: bool, out=sys.stderr):
        self.quiet = quiet
        self.out = out
        self.tty = out.isatty()
        self.last_t = -1e9
        self.width = 0

    def show(self, status: dict) -> None:
        if self.quiet:
            return
        t = status.get("time_s", 0.0)
        line = format_status(status)
        if self.tty:
            pad = max(0, self.width - len(line))
            self.out.write("\r" + line + " " * pad)
            self.width = len(line)
            self.out.flush()
        elif t - self.last_t >= 60.0:
            self.out.write(line + "\n")
            self.out.flush()
            self.last_t = t

    def end(self) -> None:
        if self.tty and self.width and not self.quiet:
            self.out.write("\n")
            self.width = 0

    def note(self, text: str) -> None:
        """An event line (a fault fired), printed above the status line."""
        if self.quiet:
            return
        if self.tty and self.width:
            self.out.write("\r" + " " * self.width + "\r")
            self.width = 0
        self.out.write(text + "\n")
        self.out.flush()


def clock_text(t_s: float) -> str:
    t = int(t_s)
    return f"{t // 3600:d}:{t % 3600 // 60:02d}:{t % 60:02d}"


class FaultLog:
    """The injected faults and what became of them: each start and end as it happens (on
    the status line) and, at the end, one entry per requested fault for the summary."""

    def __init__(self, requested, status_line: StatusLine | None = None):
        self.requested = list(requested)
        self.status_line = status_line
        self.events: list[dict] = []

    def add(self, event: dict) -> None:
        self.events.append(event)
        if self.status_line is not None:
            what = "fired" if event["event"] == "start" else "ended"
            self.status_line.note(f"{clock_text(event['time_s'])}  FAULT {what}: {event['spec']}")

    def report(self) -> list[dict]:
        out = []
        for f in self.requested:
            spec = f.spec()
            start = next((e["time_s"] for e in self.events if e["spec"] == spec and e["event"] == "start"), None)
            end = next((e["time_s"] for e in self.events if e["spec"] == spec and e["event"] == "end"), None)
            out.append({"spec": spec, "unit": f.unit, "kind": f.kind, "level": f.level,
                        "start_s": start, "end_s": end, "fired": start is not None})
        return out


def fma_text(fields: dict) -> str:
    """The FCC's flight mode annunciation (306 word) as text, by the FCC's own mode names."""
    try:
        from fcc_node.modes import fma_text as text
    except ImportError:
        return "FMA " + ",".join(f"{k}={v}" for k, v in fields.items())
    return text(fields)


def format_status(s: dict) -> str:
    t = int(s.get("time_s", 0))
    parts = [f"{t // 3600:d}:{t % 3600 // 60:02d}:{t % 60:02d}", f"{s.get('phase', '?'):<9}",
             f"ALT {s.get('altitude_ft', 0):>6.0f} ft", f"CAS {s.get('cas_kt', 0):>4.0f} kt",
             f"M{s.get('mach', 0):.3f}", f"V/S {s.get('vertical_speed_fpm', 0):>+6.0f}",
             f"FUEL {s.get('fuel_kg', 0):>7.0f} kg"]
    if s.get("modes"):
        parts.append(s["modes"])
    elif s.get("fma"):
        parts.append(fma_text(s["fma"]))
    if s.get("alerts"):
        parts.append("ALERT " + ",".join(s["alerts"]))
    if s.get("speedup"):
        parts.append(f"x{s['speedup']:.1f}")
    return "  ".join(parts)


def run_fly(opts: FlyOptions, out=sys.stdout) -> int:
    """Flies; 0 when the flight ended (or flew the --duration asked for), 1 when not."""
    wiring, faults, record = prepare(opts)
    if opts.view and opts.engine == "fasttime":
        raise FlightError("--view needs the ROS engine (the view listens to the graph's buses)")
    if opts.engine == "fasttime":
        from .fasttime import run_fasttime

        summary = run_fasttime(opts, wiring, faults, record, StatusLine(opts.quiet))
    else:
        summary = run_ros(opts, wiring, faults, record)
    print_summary(summary, out)
    if opts.summary_json:
        with open(opts.summary_json, "w") as fh:
            json.dump(summary, fh, indent=2, allow_nan=False)
    flown = summary.get("completed") or (summary.get("stopped_by") == "--duration" and not summary.get("error"))
    return 0 if flown else 1


def run_ros(opts: FlyOptions, wiring, faults, record: str) -> dict:
    from avionics_ros.domain import allocate_domain_id

    domain = opts.domain_id if opts.domain_id is not None else allocate_domain_id(
        purpose=f"flight {opts.aircraft} {opts.route}")
    prune_run_dirs()
    run_dir = make_run_dir()
    summary_path = str(run_dir / "summary.json")
    units = [u for u in registry.built_processes(wiring) if u.role != "recorder" or record]
    running = [u.name for u in units]
    params = flight_params(opts, running, record, summary_path)
    params_file = str(run_dir / "params.yaml")
    from avionics_ros.params import to_params_file

    to_params_file(params, params_file)
    status = StatusLine(opts.quiet)
    fault_log = FaultLog(faults, status)
    process_faults = [f for f in faults if f.level == "process"]
    if not opts.quiet:
        print(f"flight: {opts.aircraft} {opts.route}, seed {opts.seed}, speed "
              f"{'max' if opts.speed == 0 else f'{opts.speed:g}x'}, ROS domain {domain}, "
              f"{_processes_text(opts, wiring, units)}; logs in {run_dir}",
              file=sys.stderr)
        missing = [u.name for u in registry.not_built(wiring)]
        if missing:
            print(f"flight: not built yet (their buses stay silent): {', '.join(missing)}", file=sys.stderr)
    os.environ["ROS_DOMAIN_ID"] = str(domain)
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    view = None
    if opts.view:
        from .view_cli import ViewProcess

        view = ViewProcess(domain)
        print(f"view: {view.url}", flush=True)
    try:
        if opts.single_process:
            summary = _single_process(wiring, units, params, params_file, status, fault_log)
        else:
            containers = side_containers(wiring, units) if opts.containers == "sides" else None
            summary = _multi_process(wiring, units, params_file, run_dir, process_faults, status, domain, fault_log,
                                     containers)
    finally:
        if view is not None:
            view.stop()
    status.end()
    summary.setdefault("completed", False)
    summary["engine"] = ("ros-single-process" if opts.single_process
                         else f"ros-containers-{opts.containers}" if opts.containers else "ros")
    summary["faults"] = fault_log.report()
    if record:
        summary["recording"] = record
    if summary.get("completed") or summary.get("stopped_by") == "--duration":
        if not opts.keep_logs:
            shutil.rmtree(run_dir, ignore_errors=True)
        else:
            summary["log_dir"] = str(run_dir)
    else:
        summary["log_dir"] = str(run_dir)   # kept: the flight did not end as it should
    return summary


RUN_DIR_KEEP = 5            # failed flights' log directories kept (newest)
RUN_DIR_MAX_AGE_S = 86400   # and none older than a day


def prune_run_dirs(keep: int = RUN_DIR_KEEP) -> None:
    """Old ``avionics-run-*`` log directories go: all but the newest ``keep``, and any older
    than a day (a flight that ends normally removes its own)."""
    import tempfile

    dirs = sorted(Path(tempfile.gettempdir()).glob("avionics-run-*"), key=lambda p: p.stat().st_mtime, reverse=True)
    now = time.time()
    for i, d in enumerate(dirs):
        try:
            age = now - d.stat().st_mtime
        except OSError:
            continue
        if i >= keep and age > 600 or age > RUN_DIR_MAX_AGE_S:   # never one of the last 10 min (running)
            shutil.rmtree(d, ignore_errors=True)


class _Monitor:
    """The launcher's own ROS node: simulated time, the plant's status, the fault events."""

    def __init__(self, status_line: StatusLine, fault_log: FaultLog):
        import rclpy
        from rosgraph_msgs.msg import Clock
        from std_msgs.msg import String

        from avionics_ros.messages import CLOCK_QOS, CLOCK_TOPIC, FAULT_REQUEST_TOPIC, FAULT_TOPIC, STATUS_TOPIC

        self.node = rclpy.create_node("avionics_launcher")
        self.time_s = 0.0
        self.status = {}
        self.status_line = status_line
        self.fault_log = fault_log
        self.node.create_subscription(Clock, CLOCK_TOPIC, self._on_clock, CLOCK_QOS)
        self.node.create_subscription(String, STATUS_TOPIC, self._on_status, 10)
        self.node.create_subscription(String, FAULT_TOPIC, self._on_fault, 100)
        self._fault_pub = self.node.create_publisher(String, FAULT_TOPIC, 100)
        self._String = String
        # process faults requested during the flight (./avionics view): the launcher acts on them
        self.process_requests: list = []
        self.node.create_subscription(String, FAULT_REQUEST_TOPIC, self._on_fault_request, 10)

    def _on_fault_request(self, msg) -> None:
        try:
            f = parse_fault(msg.data)
        except FaultSpecError:
            return
        if f.level == "process":
            self.process_requests.append(f)

    def _on_clock(self, msg) -> None:
        self.time_s = msg.clock.sec + msg.clock.nanosec * 1e-9

    def _on_status(self, msg) -> None:
        try:
            self.status = json.loads(msg.data)
        except ValueError:
            return
        self.status_line.show(self.status)

    def _on_fault(self, msg) -> None:
        try:
            event = json.loads(msg.data)
        except ValueError:
            return
        if event.get("level") != "process":   # the launcher's own are logged when it acts
            self.fault_log.add(event)

    def publish_fault(self, event: dict) -> None:
        """A process fault the launcher carried out: logged and sent (the recorder records it)."""
        self.fault_log.add(event)
        self._fault_pub.publish(self._String(data=json.dumps(event)))


def _raise_interrupt(signum, frame):
    raise KeyboardInterrupt


def _processes_text(opts, wiring, units) -> str:
    if opts.single_process:
        return "one process"
    if opts.containers:
        groups = side_containers(wiring, units)
        return f"{len(groups)} containers ({'; '.join(f'{k}: {len(v)}' for k, v in groups.items())})"
    return f"{len(units)} processes"


def _multi_process(wiring, units, params_file, run_dir, process_faults, status, domain, fault_log,
                   containers=None):
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    # the launcher handles SIGINT and SIGTERM itself (stop every child in order), not rclpy
    rclpy.init(args=[], signal_handler_options=SignalHandlerOptions.NO)
    previous_term = signal.signal(signal.SIGTERM, _raise_interrupt)
    monitor = _Monitor(status, fault_log)
    launcher = ProcessLauncher(wiring, units, params_file, child_env(domain), run_dir, process_faults,
                               log=status.note, on_event=monitor.publish_fault, containers=containers)
    interrupted = False
    plant = wiring.plant.name
    try:
        launcher.start_all()
        while True:
            rclpy.spin_once(monitor.node, timeout_sec=0.02)
            if monitor.process_requests:
                launcher.faults.pending.extend(monitor.process_requests)
                monitor.process_requests.clear()
            launcher.act(monitor.time_s)
            for c in launcher.unexpected_exits():
                if c.unit.name == plant:
                    break
                status.note(f"launcher: {c.unit.name} exited unexpectedly (code {c.proc.returncode}); "
                            f"last log lines:\n{launcher.tail_log(c.unit.name)}")
            if not launcher.children[plant].alive():
                break
    except KeyboardInterrupt:
        interrupted = True
        print("\nlauncher: interrupted; stopping every unit", file=sys.stderr)
    finally:
        launcher.stop_all()
        signal.signal(signal.SIGTERM, previous_term)
        monitor.node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    summary = read_summary(str(run_dir / "summary.json")) or {}
    code = launcher.children[plant].proc.returncode if launcher.children[plant].proc else None
    if not summary:
        summary = {"completed": False,
                   "error": f"the plant ended without a summary (exit code {code}); log:\n"
                            + launcher.tail_log(plant)}
    if interrupted:
        summary["completed"] = False
        summary["interrupted"] = True
    recorder = wiring.recorder
    if recorder and recorder.name in launcher.children:
        rc = launcher.children[recorder.name].proc.returncode
        if rc not in (0, None):
            summary["recorder_error"] = f"recorder exit code {rc}:\n" + launcher.tail_log(recorder.name)
    return summary


def _single_process(wiring, units, params, params_file, status, fault_log):
    """Every node in this process, one EventsExecutor (``--single-process``)."""
    import importlib

    import rclpy

    from avionics_ros.spin import spin

    rclpy.init(args=["--ros-args", "--params-file", params_file])
    monitor = _Monitor(status, fault_log)
    nodes = []
    try:
        nodes = [importlib.import_module(f"{u.equipment.package}.node").make_node(u.name) for u in units]
        plant_node = nodes[[u.name for u in units].index(wiring.plant.name)]
        from .profiling import profiled

        profiled(lambda: spin([monitor.node, *nodes], until=lambda: plant_node.done))
    finally:
        for n in nodes:
            n.destroy_node()
        monitor.node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return read_summary(params.summary_path) or {"completed": False, "error": "no summary written"}


def _alert_text(a) -> str:
    """An alert of the summary: a dict (text, level, time, phase, end: the EICAS message's
    time on the page) or, from older summaries, text."""
    if isinstance(a, str):
        return a
    when = clock_text(a["time_s"]) if a.get("time_s") is not None else ""
    until = f"until {clock_text(a['end_s'])}" if a.get("end_s") is not None else ""
    tags = ", ".join(x for x in (a.get("level"), a.get("phase"), until, "normal" if a.get("normal") else "") if x)
    return f"{when}  {a.get('text', '?')}" + (f"  ({tags})" if tags else "")


def print_summary(summary: dict, out=sys.stdout) -> None:
    """The flight's summary as a report: phases, totals, touchdown, loading, alerts, faults."""
    def line(key: str, value: str) -> None:
        print(f"  {key:<22}{value}", file=out)

    if summary.get("error"):
        print(f"flight did not complete: {summary['error']}", file=out)
    phases = summary.get("phases") or []
    if phases:
        print(f"{'phase':<12}{'time':>9}{'distance':>13}{'fuel':>11}", file=out)
        for p in phases:
            t = int(p.get("time_s", 0))
            print(f"{p['phase']:<12}{t // 60:>6d}:{t % 60:02d}{p.get('distance_nm', 0):>10.1f} nm"
                  f"{p.get('fuel_kg', 0):>8.0f} kg", file=out)
    print("flight", file=out)
    if "completed" in summary:
        how = "ended at the stop" if summary["completed"] else (
            f"stopped by --duration at {clock_text(summary['stopped_at_s'])}" if summary.get("stopped_by")
            else "did not end" + (" (interrupted)" if summary.get("interrupted") else ""))
        if summary.get("ended") and summary["ended"] not in ("landed and stopped", "not finished"):
            how = f"{summary['ended']}; {how}" if summary.get("stopped_by") else summary["ended"]
        line("outcome", how)
    if "total_time_s" in summary:
        line("time", clock_text(summary["total_time_s"]))
    if "distance_nm" in summary:
        line("distance", f"{summary['distance_nm']:.1f} nm")
    if "trip_fuel_kg" in summary:
        line("fuel used", f"{summary['trip_fuel_kg']:,.0f} kg")
    fuel = summary.get("fuel") or {}
    for f in fuel.get("flameouts") or []:
        line("flameout", f"engine {f['engine']} at {f['at']} ({f['tank']} feed dry)")
    for key, what in (("leaked_kg", "fuel leaked"), ("jettisoned_kg", "fuel jettisoned")):
        if fuel.get(key):
            line(what, f"{fuel[key]:,.0f} kg")
    for interval in summary.get("flown_by") or []:
        line("flown by", f"{interval['by']} {clock_text(interval['from_s'])}-{clock_text(interval['to_s'])}")
    td = summary.get("touchdown")
    if td:
        print("touchdown", file=out)
        line("runway", str(td.get("runway") or "off the runway"))
        for key, label, unit, fmt in (("distance_past_threshold_m", "past the threshold", "m", ".0f"),
                                      ("lateral_offset_m", "from the centreline", "m", "+.2f"),
                                      ("sink_rate_ft_s", "sink rate", "ft/s", ".2f"),
                                      ("cas_kt", "speed", "kt CAS", ".1f"),
                                      ("fuel_used_kg", "fuel used to here", "kg", ",.0f")):
            v = td.get(key)
            line(label, "-" if v is None else f"{v:{fmt}} {unit}")
    load = summary.get("loading")
    if load:
        print("loading", file=out)
        line("cruise level", f"FL{load.get('cruise_altitude_ft', 0) / 100:03.0f}")
        line("cost index", f"{load.get('cost_index', 0):g} kg/min")
        line("zero fuel weight", f"{load.get('zfw_kg', 0):,.0f} kg")
        line("fuel", f"{load.get('fuel_kg', 0):,.0f} kg")
    alerts = summary.get("alerts")
    if alerts is not None:
        print(f"alerts ({len(alerts)})" if alerts else "alerts: none", file=out)
        for a in alerts:
            print(f"  {_alert_text(a)}", file=out)
    faults = summary.get("faults") or []
    if faults:
        print("faults", file=out)
        for f in faults:
            when = ("at " + clock_text(f["start_s"])) if f.get("fired") else "did not fire"
            end = f", ended {clock_text(f['end_s'])}" if f.get("end_s") is not None else ""
            print(f"  {f['spec']:<40}{when}{end}", file=out)
    tail = []
    if summary.get("engine"):
        tail.append(f"engine {summary['engine']}")
    if summary.get("speedup"):
        tail.append(f"x{summary['speedup']:g} real time")
    if summary.get("recording"):
        tail.append(f"recording {summary['recording']}")
    if summary.get("log_dir"):
        tail.append(f"logs in {summary['log_dir']}")
    if tail:
        print("; ".join(tail), file=out)
