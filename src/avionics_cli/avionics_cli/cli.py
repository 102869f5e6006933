"""The ``./avionics`` command line."""
from __future__ import annotations

import argparse
import sys

DEMO_ROUTE = "WSSS/02C WMKK/32L"


def _speed(text: str) -> float:
    if text.lower() == "max":
        return 0.0
    try:
        v = float(text.rstrip("xX"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a speed-up factor (e.g. 1, 10, max)") from None
    if not v > 0:
        raise argparse.ArgumentTypeError(f"speed {text!r} must be positive (or max)")
    return v


def _nonneg_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if v < 0:
        raise argparse.ArgumentTypeError(f"{text!r} must not be negative")
    return v


def _nonneg_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not v >= 0.0 or v == float("inf"):
        raise argparse.ArgumentTypeError(f"{text!r} must be a finite number, not negative")
    return v


def _perf_factor(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a factor (e.g. 1.03)") from None
    if not 0.8 <= v <= 1.25:
        raise argparse.ArgumentTypeError(f"factor {text!r} must be within 0.8..1.25")
    return v


def _domain_id(text: str) -> int:
    from avionics_ros.domain import MAX_DOMAIN_ID

    v = _nonneg_int(text)
    if v > MAX_DOMAIN_ID:
        raise argparse.ArgumentTypeError(f"ROS domain {v} is outside 0-{MAX_DOMAIN_ID}")
    return v


def _duration(text: str) -> float:
    from avionics_bus.failures import FaultSpecError, parse_duration

    if text.strip().startswith("-"):
        raise argparse.ArgumentTypeError(f"{text!r} must not be negative")
    try:
        return parse_duration(text)
    except FaultSpecError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="avionics", description=(
        "An airliner's avionics as a ROS 2 node graph: fly a flight, draw the graph, "
        "listen to a bus, measure."))
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    fly = sub.add_parser("fly", help="fly a flight (default: the demo flight, B744 WSSS to WMKK)",
                         description="Fly a flight on the ROS graph (one process per LRU) or in fast time.")
    fly.add_argument("--aircraft", default="b744", help="aircraft type (a data file in ros2_ws/aircraft; default b744)")
    fly.add_argument("--route", default=DEMO_ROUTE, help=f"route, ICAO style (default {DEMO_ROUTE!r})")
    fly.add_argument("--speed", type=_speed, default=10.0, help="speed-up factor, or 'max' (default 10)")
    fly.add_argument("--seed", type=_nonneg_int, default=1, help="random seed of sensor errors and noise (default 1)")
    fly.add_argument("--engine", choices=["ros", "fasttime"], default="ros",
                     help="ros: the ROS graph (default); fasttime: every core in one process, no ROS")
    fly.add_argument("--single-process", action="store_true",
                     help="ROS engine: every node in one process (EventsExecutor) instead of one per LRU")
    fly.add_argument("--containers", choices=["sides"],
                     help="ROS engine: every LRU its own node, in component containers: 'sides' = four "
                          "processes (the plant; left, centre, right units with the recorder in the centre)")
    fly.add_argument("--record", metavar="PATH", help="record the flight to this MCAP file")
    fly.add_argument("--overwrite", action="store_true", help="replace the --record file if it exists")
    fly.add_argument("--summary-json", metavar="PATH", help="write the flight summary as JSON")
    fly.add_argument("--fault", action="append", default=[], metavar="SPEC",
                     help="inject a failure, UNIT:KIND@TIME[:KEY=VALUE,...] "
                          "(e.g. fcc_c:hardover@1200s:axis=pitch); repeatable; `./avionics faults` lists "
                          "every unit's kinds and parameters")
    fly.add_argument("--jettison", default="", metavar="FTR_KG@TIME",
                     help="jettison fuel to this fuel to remain from TIME (747-400), e.g. 60000@40m; "
                          "fuel faults: fuel:leak@900s:tank=main_2,rate=60 (kg/min), fuel:pump, fuel:valve, fuel:probe")
    fly.add_argument("--ci", type=_nonneg_float, default=80.0, metavar="KG_PER_MIN",
                     help="cost index for the FMC (kg/min, default 80)")
    fly.add_argument("--fl", type=_nonneg_float, default=0.0, metavar="LEVEL",
                     help="cruise flight level, e.g. 350 (default: chosen for the route)")
    fly.add_argument("--zfw", type=_nonneg_float, default=0.0, metavar="KG",
                     help="zero fuel weight (default: OEW + 60 %% of the maximum payload)")
    fly.add_argument("--fuel", type=_nonneg_float, default=0.0, metavar="KG",
                     help="fuel on board at departure (default: the FMC's plan, trip + reserves)")
    fly.add_argument("--allow-fuel-shortage", action="store_true",
                     help="fly a --fuel below the FMC's trip + reserves (refused otherwise)")
    from fmc_node.predict_cli import isa_dev_arg, wind_arg

    weather = fly.add_argument_group("weather and airframe (the world as it is) and what the FMC is told")
    weather.add_argument("--wind", type=wind_arg, metavar="DIR/SPEED",
                         help="the true wind at every level: degrees true it blows FROM / knots, e.g. 270/50")
    weather.add_argument("--isa-dev", type=isa_dev_arg, default=0.0, metavar="K",
                         help="the true temperature deviation from ISA, K (default 0)")
    weather.add_argument("--forecast-wind", type=wind_arg, metavar="DIR/SPEED",
                         help="the wind entered on the FMC (default: none entered)")
    weather.add_argument("--forecast-isa-dev", type=isa_dev_arg, default=0.0, metavar="K",
                         help="the temperature deviation entered on the FMC (default 0)")
    weather.add_argument("--drag-factor", type=_perf_factor, default=1.0, metavar="F",
                         help="this airframe's drag against the book, e.g. 1.03 (default 1)")
    weather.add_argument("--fuel-flow-factor", type=_perf_factor, default=1.0, metavar="F",
                         help="these engines' fuel flow against the book (default 1)")
    weather.add_argument("--fmc-drag-factor", type=_perf_factor, default=1.0, metavar="F",
                         help="the FMC's PERF FACTOR for drag (what the crew entered; default 1)")
    weather.add_argument("--fmc-fuel-flow-factor", type=_perf_factor, default=1.0, metavar="F",
                         help="the FMC's PERF FACTOR for fuel flow (default 1)")
    fly.add_argument("--irs-start", choices=["aligned", "align"], default="aligned",
                     help="aligned: the IRSs start navigating (default); align: they align at the gate "
                          "(about 5 min at WSSS) and the flight waits for them")
    fly.add_argument("--duration", type=_duration, default=0.0, metavar="TIME",
                     help="stop after this much simulated time (e.g. 600s, 20m); default: the whole flight")
    fly.add_argument("--domain-id", type=_domain_id, help="ROS_DOMAIN_ID 0-232 (default: a free one of its own)")
    fly.add_argument("--quiet", action="store_true", help="no live status line")
    fly.add_argument("--view", action="store_true", help="also serve the teaching view (prints its URL)")
    crew = fly.add_argument_group("crew settings")
    crew.add_argument("--squawk", action="append", default=[], metavar="CODE[@TIME]",
                      help="transponder code (four octal digits, default 2000); CODE@TIME sets it during the "
                           "flight, e.g. --squawk 7700@15m; repeatable")
    crew.add_argument("--callsign", default="", metavar="ID",
                      help="flight identification for the transponder (up to 8 of A-Z, 0-9, space)")
    crew.add_argument("--decision-height", type=_nonneg_float, default=200.0, metavar="FT",
                      help="radio minimums for the GPWS MINIMUMS callout (default 200; 0: none)")
    crew.add_argument("--terrain", default="", metavar="YAML",
                      help="terrain features to add (a YAML file or text, e.g. "
                           "'{peak: {lat_deg: 2.2, lon_deg: 102.4, height_m: 1200, radius_m: 4000}}')")
    fly.add_argument("--start-time", metavar="UTC", default="",
                     help="the flight's date and time, ISO 8601 (e.g. 2026-12-18T08:30:00Z; default now): "
                          "the recording's time stamps")
    fly.add_argument("--keep-logs", action="store_true",
                     help="keep the run's log directory after a good flight (a failed one keeps it anyway)")

    from fmc_node import predict_cli

    pred = sub.add_parser("predict", help="predict a flight (FMC performance): flight log, fuel, reserves",
                          description=predict_cli.DESCRIPTION)
    predict_cli.add_arguments(pred)

    graph = sub.add_parser("graph", help="print (or draw) the nodes, buses and who reads which label",
                           description="The wiring table as text, DOT, Mermaid, or a picture.")
    graph.add_argument("--format", choices=["text", "dot", "mermaid"], default="text")
    graph.add_argument("--output", "-o", metavar="FILE",
                       help="write to FILE; .png, .svg or .pdf draws a picture")

    view = sub.add_parser("view", help="the teaching view in a browser: architecture, bus health, cockpit",
                          description="The architecture with each bus coloured by its health, a unit's labels "
                                      "and ports, fault injection, PFD/ND/EICAS/CDU from bus words: of the "
                                      "running flight, or of a recording (FILE) with a time slider. Prints one "
                                      "URL (127.0.0.1).")
    view.add_argument("file", nargs="?", help="a recording to replay (default: the running flight)")
    view.add_argument("--domain-id", type=_domain_id, help="ROS_DOMAIN_ID of the flight (default: the running one)")
    view.add_argument("--port", type=_nonneg_int, default=0, help="TCP port on 127.0.0.1 (default: a free one)")
    view.add_argument("--speed", type=_speed, default=1.0, help="replay: simulated seconds per second (default 1)")

    bus = sub.add_parser("bus", help="bus tools", description="Bus tools.")
    bus_sub = bus.add_subparsers(dest="bus_command", required=True, metavar="ACTION")
    echo = bus_sub.add_parser("echo", help="decoded labels of a live bus",
                              description="Print every frame of a live bus with its labels decoded.")
    echo.add_argument("topic", help="a bus (irs_l or /a429/irs_l) or a channel (/sensors/imu_l)")
    echo.add_argument("--count", type=_nonneg_int, default=0, help="stop after this many frames")
    echo.add_argument("--domain-id", type=_domain_id,
                      help="ROS_DOMAIN_ID of the flight to listen to (default: the running flight's, if one runs)")

    faults = sub.add_parser("faults", help="every unit's failure kinds and their parameters",
                            description="The failure kinds each unit takes (--fault UNIT:KIND@TIME[:KEY=VALUE,...]), "
                                        "their level (process, bus, unit) and parameters.")
    faults.add_argument("unit", nargs="?", help="one unit only (e.g. fcc_c)")
    faults.add_argument("--json", action="store_true", help="as JSON")

    from . import recordings_cli

    recordings_cli.add_subcommands(sub)

    scen = sub.add_parser("scenario", help="fault scenarios: fly YAML files and check what must happen",
                          description="Fault scenarios (ros2_ws/scenarios/*.yaml): a flight, its faults and the "
                                      "expected annunciations, flown in fast time and checked.")
    scen_sub = scen.add_subparsers(dest="scenario_command", required=True, metavar="ACTION")
    for name, text in (("run", "fly each scenario and check its expectations"),
                       ("check", "only load and check the files (syntax, units, faults, expectations)")):
        sp = scen_sub.add_parser(name, help=text, description=text)
        sp.add_argument("files", nargs="+", help="scenario files or directories")
        if name == "run":
            sp.add_argument("--junit", metavar="PATH", help="also write the results as JUnit XML")
            sp.add_argument("--workers", type=_nonneg_int, default=1, help="local processes (default 1)")
            sp.add_argument("--dask", metavar="ADDRESS", help="run on a Dask cluster, e.g. tcp://host:8786")

    atc = sub.add_parser("atc", help="what a controller sees: an ADS-B ground station's tracks",
                         description="An ADS-B ground station outside the aircraft: the transponders' frames "
                                     "(/rf/<unit>) decoded with pyModeS into tracks, live or from a recording "
                                     "(then compared with the recorded truth).")
    atc.add_argument("file", nargs="?", help="a recording (default: listen to the running flight)")
    atc.add_argument("--domain-id", type=_domain_id, help="ROS_DOMAIN_ID of the flight (default: the running one)")
    atc.add_argument("--site", metavar="LAT,LON", help="the station's position, degrees (default: the departure)")
    atc.add_argument("--route", default=DEMO_ROUTE, help="the flight's route (for the default site when live)")
    atc.add_argument("--json", action="store_true", help="tracks and the comparison as JSON")

    bench = sub.add_parser("bench", help="print the benchmark figures and write bench-results.json",
                           description="Run the benchmarks; print figures; write bench-results.json.")
    bench.add_argument("--output", default="bench-results.json", help="where to write the figures")
    bench.add_argument("--quick", action="store_true", help="smaller workloads (for a smoke test)")
    bench.add_argument("--profile", metavar="DIR", nargs="?", const="bench-profile",
                       help="instead of the figures: profile the demo flight (fast time, fast time with the "
                            "recorder, the ROS graph in one process) and print the time per layer; keeps the "
                            "cProfile files in DIR (default bench-profile)")
    bench.add_argument("--profile-seconds", type=_duration, default=300.0, metavar="TIME",
                       help="simulated seconds per profiled run (default 300)")
    return p


def _negative_values_joined(parser: argparse.ArgumentParser, argv: list[str]) -> list[str]:
    """``--duration -5m`` as ``--duration=-5m``: argparse reads a value starting with '-' as
    an option, and then complains of a missing argument instead of the bad value."""
    takes_value = set()
    for action in parser._actions:  # noqa: SLF001  (argparse keeps its actions private)
        if isinstance(action, argparse._SubParsersAction):  # noqa: SLF001
            for sub in action.choices.values():
                for a in sub._actions:  # noqa: SLF001
                    if a.option_strings and a.nargs is None and a.const is None:
                        takes_value.update(a.option_strings)
    out, i = [], 0
    while i < len(argv):
        tok = argv[i]
        if tok in takes_value and i + 1 < len(argv) and argv[i + 1][:2].startswith("-") and \
                len(argv[i + 1]) > 1 and (argv[i + 1][1].isdigit() or argv[i + 1][1] == "."):
            out.append(f"{tok}={argv[i + 1]}")
            i += 2
            continue
        out.append(tok)
        i += 1
    return out


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(_negative_values_joined(parser, list(sys.argv[1:] if argv is None else argv)))
    try:
        from . import recordings_cli

        if args.command in recordings_cli.COMMANDS:
            return recordings_cli.run(args)
        if args.command == "fly":
            from .flight import FlyOptions, run_fly

            opts = FlyOptions(aircraft=args.aircraft, route=args.route, speed=args.speed, seed=args.seed,
                              engine=args.engine, single_process=args.single_process, containers=args.containers or "",
                              record=args.record,
                              overwrite=args.overwrite,
                              summary_json=args.summary_json, faults=args.fault, duration_s=args.duration,
                              domain_id=args.domain_id, quiet=args.quiet, irs_start=args.irs_start,
                              cost_index=args.ci, cruise_fl=args.fl, zfw_kg=args.zfw, fuel_kg=args.fuel,
                              allow_fuel_shortage=args.allow_fuel_shortage, wind=args.wind, isa_dev_k=args.isa_dev,
                              forecast_wind=args.forecast_wind, forecast_isa_dev_k=args.forecast_isa_dev,
                              drag_factor=args.drag_factor, fuel_flow_factor=args.fuel_flow_factor,
                              fmc_drag_factor=args.fmc_drag_factor, fmc_fuel_flow_factor=args.fmc_fuel_flow_factor,
                              start_time_utc=args.start_time, keep_logs=args.keep_logs, squawks=args.squawk,
                              callsign=args.callsign, decision_height_ft=args.decision_height, terrain=args.terrain,
                              view=args.view,
                              jettison=args.jettison)
            return run_fly(opts)
        if args.command == "predict":
            from fmc_node import predict_cli

            return predict_cli.run(args)
        if args.command == "graph":
            return run_graph(args)
        if args.command == "view":
            from . import view_cli

            return view_cli.run(args)
        if args.command == "bus":
            from .bus_echo import echo

            return echo(args.topic, args.count, domain_id=args.domain_id)
        if args.command == "scenario":
            from . import scenarios

            return scenarios.run(args)
        if args.command == "atc":
            from . import atc_cli

            return atc_cli.run(args)
        if args.command == "faults":
            from . import faults_cli

            return faults_cli.run(args)
        if args.command == "bench":
            from .bench import run_bench

            if args.profile:
                from .profiling import run_profile

                return run_profile(args.profile, args.profile_seconds)
            return run_bench(args.output, quick=args.quick)
    except KeyboardInterrupt:
        return 130
    except (ValueError, RuntimeError, FileNotFoundError, OSError) as exc:
        print(f"avionics {args.command}: error: {exc}", file=sys.stderr)
        return 2
    return 0


def run_graph(args) -> int:
    from avionics_bus.config import load_wiring

    from . import graph

    wiring = load_wiring()
    out = args.output
    kind = graph.output_kind(out, args.format) if out else args.format
    if kind == "picture":
        graph.picture(wiring, out)
        print(f"wrote {out}")
        return 0
    text = {"text": graph.text, "dot": graph.dot, "mermaid": graph.mermaid}[kind](wiring)
    if out:
        with open(out, "w") as fh:
            fh.write(text)
        print(f"wrote {out}")
    else:
        sys.stdout.write(text)
    return 0
