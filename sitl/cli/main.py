"""`octo`: run scenarios and the simulator from the command line."""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from firmware_model import ALLOCATORS, VehicleFileError
from octogcs.host import follow_parent, interrupt_on_stop_signals
from octogcs.link import load_signing_key

from ..bench.lockstep import DEFAULT_ROUNDS, bench_sitl, format_bench
from ..fc import FcConfig, FlightController
from ..fc.params import ALLOCATOR_IDS, default_allocator
from ..link import Endpoint, check_exposure, parse_endpoint
from ..physics.process import PhysicsConfig, PhysicsServer
from ..processes.launcher import SitlProcessError, SitlProcesses
from ..runs import inprocess
from ..runs.live import LiveView
from ..runs.lockstep import run_mavlink
from ..runs.scenarios import SCENARIOS, Scenario, get_scenario
from ..vehicle_file import load_vehicle
from .offline import add_bench_alloc, add_bench_recorder, add_paper, add_train_nn, check_seed

__all__ = ["DEFAULT_GCS_OUT", "DEFAULT_SIM_PORT", "main"]

DEFAULT_SIM_PORT = 4560
DEFAULT_SIM_LISTEN = f"tcpin:127.0.0.1:{DEFAULT_SIM_PORT}"
DEFAULT_SIM_CONNECT = f"tcp:127.0.0.1:{DEFAULT_SIM_PORT}"
DEFAULT_GCS_OUT = ("127.0.0.1:14550", "127.0.0.1:14540")


class CliError(Exception):
    """A user error the CLI reports as one line."""


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of `octo`; returns the process exit code."""
    follow_parent()
    parser = _parser()
    args = parser.parse_args(argv)
    interrupt_on_stop_signals()  # children are stopped on the way out, as for Ctrl-C
    try:
        return int(args.handler(args))
    except SitlProcessError as exc:  # a child's own error line, e.g. its port in use
        print(f"octo: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except (CliError, VehicleFileError, ValueError) as exc:
        print(f"octo: error: {exc}", file=sys.stderr)
        return 2
    except (RuntimeError, TimeoutError) as exc:
        print(f"octo: error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        if args.command in ("physics", "fc", "sim"):
            return 0  # the normal way to stop a server
        print("octo: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="octo",
        description="SITL simulator of a passive-hinge tilt-rotor octocopter (Li et al. 2025).",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    scenario = sub.add_parser(
        "scenario",
        help="fly a named scenario, in one process or through the MAVLink processes",
        description=(
            "Fly a named scenario: physics + FC + allocator in one process, as fast as the CPU "
            "allows, or with --mavlink through `octo physics` and `octo fc` in lockstep."
        ),
    )
    scenario.add_argument(
        "name", choices=sorted(SCENARIOS), metavar="NAME", help=f"one of: {', '.join(SCENARIOS)}"
    )
    _add_flight_options(scenario)
    scenario.add_argument(
        "--amplitude",
        type=float,
        metavar="DEG",
        help="profile amplitude in degrees (replaces the scenario's)",
    )
    scenario.add_argument(
        "--motor-limit",
        type=float,
        metavar="KGF",
        help="per-motor thrust cap in kgf (replaces the scenario's)",
    )
    scenario.add_argument(
        "--mavlink",
        action="store_true",
        help="fly it through the physics and FC processes over MAVLink (lockstep)",
    )
    scenario.add_argument(
        "--log",
        metavar="FILE.mcap",
        help="with --mavlink: let `octogcs profile` fly it and record this MCAP log",
    )
    scenario.add_argument(
        "--live",
        action="store_true",
        help="in one process, paced by --speed, printing the state twice a second",
    )
    _add_speed(scenario)
    scenario.add_argument("--json", action="store_true", help="print one JSON object")
    scenario.set_defaults(handler=_cmd_scenario)

    sim = sub.add_parser(
        "sim",
        help="start the physics and FC processes (a vehicle ground stations can fly)",
        description=(
            "Start `octo physics` and `octo fc` on loopback and open the octogcs TUI on them "
            "(their output goes to logs/sitl.log). With --headless, print where to connect "
            "QGroundControl, MAVProxy or MAVSDK instead."
        ),
    )
    sim.add_argument(
        "--headless", action="store_true", help="no TUI: print where to connect and run"
    )
    sim.add_argument(
        "--duration", type=float, metavar="S", help="stop after S seconds of wall time"
    )
    sim.add_argument(
        "--sim-port",
        type=int,
        default=DEFAULT_SIM_PORT,
        metavar="PORT",
        help=f"physics TCP port (default {DEFAULT_SIM_PORT}; 0 picks a free one)",
    )
    _add_flight_options(sim)
    sim.set_defaults(allocator=None)  # the FC's own default (CA_METHOD)
    _add_speed(sim)
    _add_link_options(sim)
    sim.set_defaults(handler=_cmd_sim)

    physics = sub.add_parser(
        "physics",
        help="the simulator process: listens for the FC (PX4 simulator API, lockstep)",
        description="Run the physics process; the FC connects to it (as PX4 does).",
    )
    physics.add_argument(
        "--listen",
        default=DEFAULT_SIM_LISTEN,
        metavar="tcpin:HOST:PORT",
        help=f"where to listen (default {DEFAULT_SIM_LISTEN}; port 0 picks a free one)",
    )
    physics.add_argument("--seed", type=int, default=0, metavar="N", help="rotor spread seed")
    physics.add_argument("--vehicle", metavar="FILE", help="vehicle TOML (default: shipped)")
    _add_speed(physics, default="max")
    physics.add_argument(
        "--airborne",
        action="store_true",
        help="start in trimmed hover at --start (held there until the FC arms)",
    )
    physics.add_argument(
        "--start", default="0,0,0", metavar="N,E,D", help="start position, local NED m"
    )
    physics.add_argument(
        "--pos-sigma", type=float, default=0.0, metavar="M", help="seeded start offset, 1-sigma"
    )
    physics.add_argument(
        "--att-sigma",
        type=float,
        default=0.0,
        metavar="DEG",
        help="seeded start attitude offset per axis, 1-sigma",
    )
    physics.add_argument(
        "--sensor-hz", type=float, metavar="HZ", help="HIL_SENSOR rate (default: control rate)"
    )
    physics.add_argument(
        "--reply-timeout", type=float, default=1.0, metavar="S", help="resend a frame after S s"
    )
    physics.add_argument(
        "--runs", type=int, metavar="N", help="exit after N FC connections (default: never)"
    )
    _add_allow_remote(physics)
    physics.set_defaults(handler=_cmd_physics)

    fc = sub.add_parser(
        "fc",
        help="the flight-controller process: connects to physics, serves ground stations",
        description="Run the FC process (system 1, component 1, MAVLink 2).",
    )
    fc.add_argument(
        "--sim",
        default=DEFAULT_SIM_CONNECT,
        metavar="tcp:HOST:PORT",
        help=f"simulator to connect to (default {DEFAULT_SIM_CONNECT})",
    )
    fc.add_argument(
        "--allocator",
        choices=sorted(set(ALLOCATORS) & set(ALLOCATOR_IDS)),
        help=f"initial CA_METHOD (default: {default_allocator()}, the best one built)",
    )
    fc.add_argument("--vehicle", metavar="FILE", help="vehicle TOML (default: shipped)")
    fc.add_argument("--duration", type=float, metavar="S", help="exit after S seconds of wall time")
    _add_link_options(fc)
    fc.set_defaults(handler=_cmd_fc)

    bench = sub.add_parser("bench", help="benchmarks", description="Benchmarks.")
    bench_sub = bench.add_subparsers(dest="bench", required=True, metavar="BENCH")
    bench_sitl = bench_sub.add_parser(
        "sitl",
        help="real-time factor of pitch45: MAVLink lockstep vs in-process, in one run",
        description="Fly pitch45 in-process and through the MAVLink processes; compare speed.",
    )
    bench_sitl.add_argument("--json", action="store_true", help="print one JSON object")
    bench_sitl.add_argument(
        "--allocator", default="fd", choices=sorted(ALLOCATORS), help="allocator (default fd)"
    )
    bench_sitl.add_argument(
        "--rounds",
        type=int,
        default=DEFAULT_ROUNDS,
        metavar="N",
        help=f"alternated runs of each; the fastest counts (default {DEFAULT_ROUNDS})",
    )
    bench_sitl.set_defaults(handler=_cmd_bench_sitl)
    add_bench_alloc(bench_sub)
    add_bench_recorder(bench_sub)
    add_train_nn(sub)
    add_paper(sub)
    return parser


def _add_speed(parser: argparse.ArgumentParser, default: str = "1") -> None:
    parser.add_argument(
        "--speed",
        default=default,
        metavar="N|max",
        help=f"sim time per wall time: any N > 0, or max (default {default})",
    )


def _add_allow_remote(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--allow-remote",
        action="store_true",
        help="allow addresses beyond 127.0.0.1: other machines can then command the vehicle",
    )


def _add_link_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--udp-out",
        action="append",
        metavar="HOST:PORT",
        help="stream to this UDP address (repeatable; without --udp-out/--udp-in: "
        f"{DEFAULT_GCS_OUT[0]} and {DEFAULT_GCS_OUT[1]})",
    )
    parser.add_argument(
        "--udp-in",
        action="append",
        metavar="HOST:PORT",
        help="also listen on this UDP address and answer whoever sends (repeatable)",
    )
    parser.add_argument(
        "--signing-key-file",
        metavar="FILE",
        help="sign the GCS links with this MAVLink 2 key (64 hex digits, or a passphrase "
        "hashed with SHA-256 as MAVProxy does) and refuse what is not signed with it",
    )
    _add_allow_remote(parser)


def _add_flight_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--allocator",
        default="fd",
        choices=sorted(ALLOCATORS),
        help="allocation method (default: fd)",
    )
    parser.add_argument(
        "--seed",
        type=int,
        default=0,
        metavar="N",
        help="seed of the rotor spread and initial offset (default 0)",
    )
    parser.add_argument("--vehicle", metavar="FILE", help="vehicle TOML (default: shipped)")


def _scenario_from_args(args: argparse.Namespace) -> Scenario:
    check_seed(args.seed)
    scenario = get_scenario(args.name if hasattr(args, "name") else args.scenario)
    amplitude = getattr(args, "amplitude", None)
    if amplitude is not None:
        if not math.isfinite(amplitude):
            raise CliError("--amplitude must be a finite number of degrees")
        scenario = scenario.with_amplitude(amplitude)
    motor_limit = getattr(args, "motor_limit", None)
    if motor_limit is not None:
        if not math.isfinite(motor_limit) or motor_limit <= 0.0:
            raise CliError(f"--motor-limit must be a positive number of kgf, got {motor_limit}")
        scenario = replace(scenario, motor_cap_kgf=motor_limit)
    return scenario


def _cmd_scenario(args: argparse.Namespace) -> int:
    scenario = _scenario_from_args(args)
    if args.live:
        if args.mavlink or args.json:
            raise CliError("--live flies in one process and prints as it goes: no --mavlink/--json")
        return _watch_in_process(args, scenario)
    vehicle = load_vehicle(args.vehicle)
    if args.log is not None and not args.mavlink:
        raise CliError("--log records what the ground station sees: it needs --mavlink")
    if args.mavlink:
        log_file = None if args.log is None else Path(args.log)
        result = run_mavlink(scenario, vehicle, args.allocator, args.seed, log_file=log_file)
    else:
        result = inprocess.run(scenario, vehicle, args.allocator, args.seed)
    if args.json:
        print(json.dumps(result))
    else:
        print(_summary(result))
    return 0


def _cmd_sim(args: argparse.Namespace) -> int:
    _parse_speed(args.speed)
    _check_duration(args.duration)
    outputs, inputs = _links(args)
    load_vehicle(args.vehicle)  # a bad file fails here, in one line, not in a child
    key = _signing_key(args)  # likewise
    vehicle_args = ["--vehicle", args.vehicle] if args.vehicle else []
    physics_args = [*vehicle_args, "--seed", str(args.seed), "--speed", args.speed]
    fc_args = [*vehicle_args] + (["--allocator", args.allocator] if args.allocator else [])
    for endpoint in outputs:
        fc_args += ["--udp-out", f"{endpoint.host}:{endpoint.port}"]
    for endpoint in inputs:
        fc_args += ["--udp-in", f"{endpoint.host}:{endpoint.port}"]
    if key is not None:
        fc_args += ["--signing-key-file", args.signing_key_file]  # the path, never the key
    if args.allow_remote:
        fc_args.append("--allow-remote")
    if not args.headless:
        return _sim_with_tui(physics_args, fc_args, args.sim_port, outputs, key)
    processes = SitlProcesses(physics_args, fc_args, sim_port=args.sim_port)
    with processes:
        streams = ", ".join(f"udp {e.host}:{e.port}" for e in outputs) or "none"
        listens = "".join(f"; listening on udp {e.host}:{e.port}" for e in inputs)
        signing = "; MAVLink signing on" if key is not None else ""
        print(
            f"octo sim: physics on tcp 127.0.0.1:{processes.sim_port}, FC system 1 "
            f"streaming to {streams}{listens}{signing}.\n"
            f"  QGroundControl: UDP 14550 (its default).  MAVProxy: mavproxy.py "
            f"--master=udpin:127.0.0.1:14550.  MAVSDK: udpin://127.0.0.1:14540\n"
            f"  Ctrl-C stops both.",
            flush=True,
        )
        _wait(processes, args.duration)
    return 0


def _sim_with_tui(
    physics_args: list[str],
    fc_args: list[str],
    sim_port: int,
    outputs: tuple[Endpoint, ...],
    signing_key: bytes | None,
) -> int:
    """The processes with their stderr in logs/sitl.log, and the TUI on the FC's first stream.

    The TUI's port is bound first: when it is busy, nothing else starts."""
    from octogcs.link import GCS_COMPONENT_ID, GCS_SYSTEM_ID
    from octogcs.session import GcsSession
    from octogcs.tui import run_session

    if not outputs:
        raise CliError("the TUI needs a --udp-out stream to listen on")
    url = f"udpin:{outputs[0].host}:{outputs[0].port}"
    session = GcsSession(url, GCS_SYSTEM_ID, GCS_COMPONENT_ID, signing_key).start()
    try:
        processes = SitlProcesses(physics_args, fc_args, log_dir=Path("logs"), sim_port=sim_port)
        with processes:
            return run_session(session, on_hang_up=processes.stop)
    finally:
        session.stop()


def _watch_in_process(args: argparse.Namespace, scenario: Scenario) -> int:
    vehicle = load_vehicle(args.vehicle)
    print(
        f"octo scenario: in-process {scenario.name} with {args.allocator} "
        f"({scenario.description}); speed {args.speed}.",
        flush=True,
    )
    observer = LiveView(sys.stdout, _parse_speed(args.speed))
    result = inprocess.run(scenario, vehicle, args.allocator, args.seed, observer)
    print(_summary(result))
    return 0


def _wait(processes: SitlProcesses, duration_s: float | None) -> None:
    end = None if duration_s is None else time.monotonic() + duration_s
    while end is None or time.monotonic() < end:
        processes.check()
        time.sleep(0.2)


def _cmd_physics(args: argparse.Namespace) -> int:
    check_seed(args.seed)
    _positive("--reply-timeout", args.reply_timeout)
    if args.runs is not None and args.runs < 1:
        raise CliError(f"--runs must be >= 1, got {args.runs}")
    for flag, value in (("--pos-sigma", args.pos_sigma), ("--att-sigma", args.att_sigma)):
        if not math.isfinite(value) or value < 0.0:
            raise CliError(f"{flag} must be a finite number >= 0, got {value}")
    if args.sensor_hz is not None:
        _positive("--sensor-hz", args.sensor_hz)
    listen = parse_endpoint(args.listen, ("tcpin",))
    check_exposure(listen, "--listen", args.allow_remote)
    config = PhysicsConfig(
        vehicle=load_vehicle(args.vehicle),
        listen=listen,
        seed=args.seed,
        speed=_parse_speed(args.speed),
        start_pos_ned_m=_parse_ned(args.start),
        airborne=args.airborne,
        pos_sigma_m=args.pos_sigma,
        att_sigma_rad=math.radians(args.att_sigma),
        sensor_hz=args.sensor_hz,
        reply_timeout_s=args.reply_timeout,
        runs=args.runs,
    )
    PhysicsServer(config, sys.stderr).serve()
    return 0


def _cmd_fc(args: argparse.Namespace) -> int:
    _check_duration(args.duration)
    outputs, inputs = _links(args)
    config = FcConfig(
        vehicle=load_vehicle(args.vehicle),
        sim=parse_endpoint(args.sim, ("tcp",)),
        outputs=outputs,
        inputs=inputs,
        allocator=args.allocator,
        signing_key=_signing_key(args),
    )
    FlightController(config, sys.stderr).run(args.duration)
    return 0


def _cmd_bench_sitl(args: argparse.Namespace) -> int:
    report = bench_sitl(args.allocator, rounds=args.rounds)
    print(json.dumps(report) if args.json else format_bench(report))
    return 0


def _links(args: argparse.Namespace) -> tuple[tuple[Endpoint, ...], tuple[Endpoint, ...]]:
    outs = args.udp_out if args.udp_out or args.udp_in else list(DEFAULT_GCS_OUT)
    outputs = tuple(parse_endpoint(f"udpout:{text}", ("udpout",)) for text in outs or [])
    inputs = tuple(parse_endpoint(f"udpin:{text}", ("udpin",)) for text in args.udp_in or [])
    for flag, endpoints in (("--udp-out", outputs), ("--udp-in", inputs)):
        for endpoint in endpoints:
            check_exposure(endpoint, flag, args.allow_remote)
    return outputs, inputs


def _signing_key(args: argparse.Namespace) -> bytes | None:
    """The key of --signing-key-file (SigningKeyError, a ValueError, in one line if bad)."""
    return None if args.signing_key_file is None else load_signing_key(args.signing_key_file)


def _parse_ned(text: str) -> tuple[float, float, float]:
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        values = ()
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise CliError(f"--start must be three numbers N,E,D in metres, got {text!r}")
    return values[0], values[1], values[2]


def _positive(flag: str, value: float) -> None:
    if not math.isfinite(value) or value <= 0.0:
        raise CliError(f"{flag} must be a number > 0, got {value}")


def _check_duration(duration_s: float | None) -> None:
    if duration_s is not None:
        _positive("--duration", duration_s)


def _parse_speed(text: str) -> float:
    if text == "max":
        return math.inf
    try:
        speed = float(text)
    except ValueError:
        raise CliError(f"--speed must be a number > 0 or 'max', got {text!r}") from None
    if not math.isfinite(speed) or speed <= 0.0:
        raise CliError(f"--speed must be a number > 0 or 'max', got {text!r}")
    return speed


def _summary(result: dict[str, Any]) -> str:
    status = (
        f"DIVERGED at {result['diverged_at_s']} s ({result['end_reason']})"
        if result["diverged"]
        else "held"
    )
    limit = result["motor_limit_kgf"]

    def row(label: str, values: Sequence[float] | None, unit: str) -> str:
        shown = "-" if values is None else "  ".join(f"{v:7.3f}" for v in values)
        return f"  {label:<24}{shown}  {unit}"

    lines = [
        f"{result['scenario']} / {result['allocator']} / seed {result['seed']}: {status}; "
        f"{result['sim_time_s']} s simulated in {result['wall_time_s']} s",
        row("position RMSE x y z", result["pos_rmse_m"], "m"),
        row("attitude RMSE r p y", result["att_rmse_deg"], "deg"),
        row("attitude max err r p y", result["att_max_err_deg"], "deg"),
        row(
            "max unit thrust 1-4", result["max_unit_thrust_kgf"], f"kgf (unit limit {2 * limit:g})"
        ),
        row("hold unit thrust 1-4", result["hold_unit_thrust_kgf"], "kgf"),
        row("max tilt 1-4", result["max_tilt_deg"], "deg"),
        row("motor saturated 1-8", result["motor_saturated_s"], f"s at {limit} kgf"),
        f"  {'allocator time':<24}mean {result['alloc_us']['mean']} us, "
        f"p99 {result['alloc_us']['p99']} us",
    ]
    return "\n".join(lines)
