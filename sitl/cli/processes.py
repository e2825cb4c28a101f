"""`octo sim`, `octo physics`, `octo fc`: the simulator's processes, alone or launched together."""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path
from typing import Any

from firmware_model import ALLOCATORS

from ..fc import FcConfig, FlightController
from ..fc.control.allocators import ALLOCATOR_IDS, default_allocator
from ..fc.estimation.params import EKF_TYPES
from ..link import Endpoint, check_exposure
from ..physics.process import PhysicsConfig, PhysicsServer
from ..physics.world import World
from ..processes.launcher import SitlProcesses
from ..vehicle_file import load_vehicle
from ._args import (
    CliError,
    add_allow_remote,
    add_flight_options,
    add_link_options,
    add_param,
    add_physics_core,
    add_seed,
    add_speed,
    add_vehicle,
    add_world,
    gps_outage,
    links,
    ned,
    non_negative,
    positive,
    positive_int,
    signing_key,
    speed_factor,
    url,
)

__all__ = ["add_processes"]

_DEFAULT_SIM_PORT = 4560
_DEFAULT_SIM_LISTEN = f"tcpin:127.0.0.1:{_DEFAULT_SIM_PORT}"
_DEFAULT_SIM_CONNECT = f"tcp:127.0.0.1:{_DEFAULT_SIM_PORT}"


def add_processes(sub: Any) -> None:
    """`octo sim`, `octo physics` and `octo fc`, in that order."""
    _add_sim(sub)
    _add_physics(sub)
    _add_fc(sub)


def _add_sim(sub: Any) -> None:
    parser = sub.add_parser(
        "sim",
        help="start the physics and FC processes (a vehicle ground stations can fly)",
        description=(
            "Start `octo physics` and `octo fc` on loopback and open the octogcs TUI on them "
            "(their output goes to logs/sitl.log). With --headless, print where to connect "
            "QGroundControl, MAVProxy or MAVSDK instead."
        ),
    )
    parser.add_argument(
        "--headless", action="store_true", help="no TUI: print where to connect and run"
    )
    parser.add_argument(
        "--duration", type=positive, metavar="S", help="stop after S seconds of wall time"
    )
    parser.add_argument(
        "--sim-port",
        type=int,
        default=_DEFAULT_SIM_PORT,
        metavar="PORT",
        help=f"physics TCP port (default {_DEFAULT_SIM_PORT}; 0 picks a free one)",
    )
    add_flight_options(parser, allocator=None)
    add_world(parser)
    add_speed(parser)
    add_link_options(parser)
    parser.set_defaults(handler=_cmd_sim)


def _add_physics(sub: Any) -> None:
    parser = sub.add_parser(
        "physics",
        help="the simulator process: listens for the FC (PX4 simulator API, lockstep)",
        description="Run the physics process; the FC connects to it (as PX4 does).",
    )
    parser.add_argument(
        "--listen",
        type=url("tcpin"),
        default=_DEFAULT_SIM_LISTEN,
        metavar="tcpin:HOST:PORT",
        help=f"where to listen (default {_DEFAULT_SIM_LISTEN}; port 0 picks a free one)",
    )
    add_seed(parser, help="seed of the rotor spread, sensor noise and wind")
    add_vehicle(parser)
    add_world(parser)
    add_physics_core(parser)
    add_speed(parser, default="max")
    parser.add_argument(
        "--airborne",
        action="store_true",
        help="start in trimmed hover at --start (held there until the FC arms)",
    )
    parser.add_argument(
        "--start", type=ned, default="0,0,0", metavar="N,E,D", help="start position, local NED m"
    )
    parser.add_argument(
        "--pos-sigma",
        type=non_negative,
        default=0.0,
        metavar="M",
        help="seeded start offset, 1-sigma",
    )
    parser.add_argument(
        "--att-sigma",
        type=non_negative,
        default=0.0,
        metavar="DEG",
        help="seeded start attitude offset per axis, 1-sigma",
    )
    parser.add_argument(
        "--gps-outage",
        type=gps_outage,
        metavar="START,LENGTH",
        help="no GNSS fix from START for LENGTH seconds after the FC first arms",
    )
    parser.add_argument(
        "--no-truth",
        action="store_true",
        help="withhold HIL_STATE_QUATERNION and OCTO_UNIT_STATE: the FC gets only its sensors",
    )
    parser.add_argument(
        "--sensor-hz",
        type=positive,
        metavar="HZ",
        help="HIL_SENSOR rate (default: control rate)",
    )
    parser.add_argument(
        "--reply-timeout",
        type=positive,
        default=1.0,
        metavar="S",
        help="resend a frame after S s",
    )
    parser.add_argument(
        "--runs",
        type=positive_int,
        metavar="N",
        help="exit after N FC connections (default: never)",
    )
    add_allow_remote(parser)
    parser.set_defaults(handler=_cmd_physics)


def _add_fc(sub: Any) -> None:
    parser = sub.add_parser(
        "fc",
        help="the flight-controller process: connects to physics, serves ground stations",
        description="Run the FC process (system 1, component 1, MAVLink 2).",
    )
    parser.add_argument(
        "--sim",
        type=url("tcp"),
        default=_DEFAULT_SIM_CONNECT,
        metavar="tcp:HOST:PORT",
        help=f"simulator to connect to (default {_DEFAULT_SIM_CONNECT})",
    )
    parser.add_argument(
        "--allocator",
        choices=sorted(set(ALLOCATORS) & set(ALLOCATOR_IDS)),
        help=f"initial CA_METHOD (default: {default_allocator()}, the best one built)",
    )
    parser.add_argument(
        "--estimator",
        choices=sorted(EKF_TYPES),
        help="initial EKF_TYPE: ekf (the FC's own, on its sensors; the default) or truth "
        "(the simulator's state, for the ideal world and debugging)",
    )
    add_param(
        parser,
        "an initial parameter value, as a startup script's `param set` (repeatable)",
    )
    add_vehicle(parser)
    parser.add_argument(
        "--duration", type=positive, metavar="S", help="exit after S seconds of wall time"
    )
    add_link_options(parser)
    parser.set_defaults(handler=_cmd_fc)


def _cmd_sim(args: argparse.Namespace) -> int:
    outputs, inputs = links(args)
    load_vehicle(args.vehicle)  # a bad file fails here, in one line, not in a child
    key = signing_key(args)  # likewise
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
        return _sim_with_tui(physics_args, fc_args, args.sim_port, outputs, key, args.world)
    processes = SitlProcesses(physics_args, fc_args, sim_port=args.sim_port, world=args.world)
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
    key: bytes | None,
    world: World,
) -> int:
    """The processes with their stderr in logs/sitl.log, and the TUI on the FC's first stream.

    The TUI's port is bound first: when it is busy, nothing else starts."""
    from octogcs.link import GCS_COMPONENT_ID, GCS_SYSTEM_ID
    from octogcs.session import GcsSession
    from octogcs.tui import run_session

    if not outputs:
        raise CliError("the TUI needs a --udp-out stream to listen on")
    tui_url = f"udpin:{outputs[0].host}:{outputs[0].port}"
    session = GcsSession(tui_url, GCS_SYSTEM_ID, GCS_COMPONENT_ID, key).start()
    try:
        processes = SitlProcesses(
            physics_args, fc_args, log_dir=Path("logs"), sim_port=sim_port, world=world
        )
        with processes:
            return run_session(session, on_hang_up=processes.stop)
    finally:
        session.stop()


def _wait(processes: SitlProcesses, duration_s: float | None) -> None:
    end = None if duration_s is None else time.monotonic() + duration_s
    while end is None or time.monotonic() < end:
        processes.check()
        time.sleep(0.2)


def _cmd_physics(args: argparse.Namespace) -> int:
    check_exposure(args.listen, "--listen", args.allow_remote)
    config = PhysicsConfig(
        vehicle=load_vehicle(args.vehicle),
        listen=args.listen,
        seed=args.seed,
        speed=speed_factor(args.speed),
        start_pos_ned_m=args.start,
        airborne=args.airborne,
        pos_sigma_m=args.pos_sigma,
        att_sigma_rad=math.radians(args.att_sigma),
        sensor_hz=args.sensor_hz,
        reply_timeout_s=args.reply_timeout,
        runs=args.runs,
        world=args.world,
        truth_to_fc=not args.no_truth,
        gps_outage=args.gps_outage,
        physics_core=args.physics_core,
    )
    PhysicsServer(config, sys.stderr).serve()
    return 0


def _cmd_fc(args: argparse.Namespace) -> int:
    outputs, inputs = links(args)
    config = FcConfig(
        vehicle=load_vehicle(args.vehicle),
        sim=args.sim,
        outputs=outputs,
        inputs=inputs,
        allocator=args.allocator,
        estimator=args.estimator,
        params=tuple(args.param),
        signing_key=signing_key(args),
    )
    FlightController(config, sys.stderr).run(args.duration)
    return 0
