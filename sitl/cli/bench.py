"""`octo bench sitl|physics|alloc|estimator|recorder`: the simulator's, the physics cores',
the allocators', the estimator's and the recorder's speed."""

from __future__ import annotations

import argparse
import json
from typing import Any

from firmware_model import ALLOCATORS

from ..bench.alloc import bench_alloc, format_alloc_table, record
from ..bench.estimator import bench_estimator, format_estimator, record_flight
from ..bench.lockstep import DEFAULT_ROUNDS, bench_sitl, format_bench
from ..bench.physics import bench_physics, format_physics, record_throttles
from ..bench.recorder import bench_live, bench_recorder
from ..vehicle_file import load_vehicle
from ._args import add_vehicle, add_world, positive, positive_int
from .sweep import add_bench_sweep

__all__ = ["add_bench"]


def add_bench(sub: Any) -> None:
    """`octo bench BENCH`."""
    bench = sub.add_parser("bench", help="benchmarks", description="Benchmarks.")
    bench_sub = bench.add_subparsers(dest="bench", required=True, metavar="BENCH")
    _add_sitl(bench_sub)
    _add_physics(bench_sub)
    _add_alloc(bench_sub)
    _add_estimator(bench_sub)
    _add_recorder(bench_sub)
    add_bench_sweep(bench_sub)


def _add_sitl(bench_sub: Any) -> None:
    parser = bench_sub.add_parser(
        "sitl",
        help="real-time factor of pitch45: MAVLink lockstep vs in-process, both physics cores",
        description="Fly pitch45 in-process and through the MAVLink processes, each with the "
        "compiled and the reference physics core; compare speed, with the FC's stage times.",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument(
        "--allocator", default="mn", choices=sorted(ALLOCATORS), help="allocator (default mn)"
    )
    add_world(parser, default="outdoor")
    parser.add_argument(
        "--rounds",
        type=positive_int,
        default=DEFAULT_ROUNDS,
        metavar="N",
        help=f"alternated runs of each; the fastest counts (default {DEFAULT_ROUNDS})",
    )
    parser.set_defaults(handler=_cmd_sitl)


def _add_interleaved(bench_sub: Any, name: str, help: str, description: str) -> Any:
    """A bench that records one flight and times on it round by round: `--json`, `--rounds`
    and `--vehicle`."""
    parser = bench_sub.add_parser(name, help=help, description=description)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument(
        "--rounds",
        type=positive_int,
        default=3,
        metavar="N",
        help="interleaved timing rounds (default 3)",
    )
    add_vehicle(parser)
    return parser


def _add_alloc(bench_sub: Any) -> None:
    parser = _add_interleaved(
        bench_sub,
        "alloc",
        "per-call allocator time and quality on recorded pitch45 wrenches (Table 1)",
        "Record the allocator calls of one pitch45 flight, then time every allocator on them in "
        "one run; ratios to FD beside the paper's, and peak thrust vs MMX.",
    )
    parser.set_defaults(handler=_cmd_alloc)


def _add_physics(bench_sub: Any) -> None:
    parser = _add_interleaved(
        bench_sub,
        "physics",
        "the physics side's time per frame: compiled core against the reference, in one run",
        "Record the throttles of one pitch45 flight (MN), then replay them through the "
        "plain-Python reference and the numba-compiled core, interleaved; a frame is the truth, "
        "the sensors' measurement and four RK4 steps. Target: compiled >= 20x faster.",
    )
    add_world(parser, default="outdoor")
    parser.set_defaults(handler=_cmd_physics)


def _add_estimator(bench_sub: Any) -> None:
    parser = _add_interleaved(
        bench_sub,
        "estimator",
        "the FC's estimator per control step against FD allocator calls, in one run",
        "Record the sensor frames and allocator calls of one hover in a world with sensors, "
        "then time the estimator on every frame and FD on every call, interleaved; "
        "the estimator may cost at most five FD calls per control step.",
    )
    add_world(parser, default="outdoor")
    parser.set_defaults(handler=_cmd_estimator)


def _add_recorder(bench_sub: Any) -> None:
    parser = bench_sub.add_parser(
        "recorder",
        help="messages per second the octogcs MCAP recorder writes",
        description=(
            "Feed N seconds of the FC's full-rate stream to the recorder, flat out. With "
            "--live, also fly pitch45 through `octo physics` + `octo fc` at --speed max, "
            "recorded by `octogcs profile`."
        ),
    )
    parser.add_argument(
        "--seconds",
        type=positive_int,
        default=60,
        metavar="N",
        help="seconds of stream to write (default 60)",
    )
    parser.add_argument(
        "--live",
        type=positive,
        metavar="S",
        help="also fly the sim for up to S s: its stream rate, what was written, link drops",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(handler=_cmd_recorder)


def _cmd_sitl(args: argparse.Namespace) -> int:
    report = bench_sitl(args.allocator, rounds=args.rounds, world=args.world)
    print(json.dumps(report) if args.json else format_bench(report))
    return 0


def _cmd_alloc(args: argparse.Namespace) -> int:
    vehicle = load_vehicle(args.vehicle)
    result = bench_alloc(vehicle, record(vehicle), args.rounds)
    print(json.dumps(result) if args.json else format_alloc_table(result))
    return 0


def _cmd_physics(args: argparse.Namespace) -> int:
    vehicle = load_vehicle(args.vehicle)
    result = bench_physics(vehicle, args.world, record_throttles(vehicle, args.world), args.rounds)
    print(json.dumps(result) if args.json else format_physics(result))
    return 0


def _cmd_estimator(args: argparse.Namespace) -> int:
    vehicle = load_vehicle(args.vehicle)
    frames, calls = record_flight(vehicle, args.world)
    result = bench_estimator(vehicle, args.world, frames, calls, args.rounds)
    print(json.dumps(result) if args.json else format_estimator(result))
    return 0


def _cmd_recorder(args: argparse.Namespace) -> int:
    """The synthetic numbers; with --live, the live run's too, under the key `live`."""
    synthetic = bench_recorder(args.seconds)
    live = None if args.live is None else bench_live(args.live)
    if args.json:
        print(json.dumps(synthetic if live is None else {**synthetic, "live": live}))
        return 0
    print(_rows(synthetic))
    if live is not None:
        print(f"live\n{_rows(live, indent='  ')}")
    return 0


def _rows(values: dict[str, float], indent: str = "") -> str:
    width = 28 - len(indent)
    return "\n".join(f"{indent}{key:<{width}}{value:,.1f}" for key, value in values.items())
