"""`octo scenario NAME`: fly a named scenario in one process or through the MAVLink processes."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from firmware_model import ControlOptions

from ..fc.control.params import control_from, control_params
from ..runs import inprocess
from ..runs.live import LiveView
from ..runs.lockstep import run_mavlink
from ..runs.scenarios import SCENARIOS, Scenario, get_scenario
from ..vehicle_file import load_vehicle
from ._args import (
    CliError,
    add_flight_options,
    add_param,
    add_physics_core,
    add_speed,
    add_world,
    finite,
    positive,
    speed_factor,
)

__all__ = ["add_scenario"]


def add_scenario(sub: Any) -> None:
    """`octo scenario NAME [--mavlink [--log FILE]] [--live] …`."""
    parser = sub.add_parser(
        "scenario",
        help="fly a named scenario, in one process or through the MAVLink processes",
        description=(
            "Fly a named scenario: physics + FC + allocator in one process, as fast as the CPU "
            "allows, or with --mavlink through `octo physics` and `octo fc` in lockstep."
        ),
    )
    parser.add_argument(
        "name", choices=sorted(SCENARIOS), metavar="NAME", help=f"one of: {', '.join(SCENARIOS)}"
    )
    add_flight_options(parser)
    add_world(parser)
    add_physics_core(parser)
    parser.add_argument(
        "--amplitude",
        type=finite,
        metavar="DEG",
        help="profile amplitude in degrees (replaces the scenario's)",
    )
    parser.add_argument(
        "--motor-limit",
        type=positive,
        metavar="KGF",
        help="per-motor thrust cap in kgf (replaces the scenario's)",
    )
    add_param(
        parser,
        "a control choice of the FC (repeatable): AC_RATE_FF (0..1, 0 = eq. 10 as printed) "
        "or UC_MIX_SAT (0 clip, as the paper; 1 tilt priority); default: the FC's, 1 and 1",
    )
    parser.add_argument(
        "--mavlink",
        action="store_true",
        help="fly it through the physics and FC processes over MAVLink (lockstep)",
    )
    parser.add_argument(
        "--log",
        metavar="FILE.mcap",
        help="with --mavlink: let `octogcs profile` fly it and record this MCAP log",
    )
    parser.add_argument(
        "--live",
        action="store_true",
        help="in one process, paced by --speed, printing the state twice a second",
    )
    add_speed(parser)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(handler=_cmd_scenario)


def _scenario_from_args(args: argparse.Namespace) -> Scenario:
    scenario = get_scenario(args.name)
    if args.amplitude is not None:
        scenario = scenario.with_amplitude(args.amplitude)
    if args.motor_limit is not None:
        scenario = replace(scenario, motor_cap_kgf=args.motor_limit)
    return scenario


def _control_from_args(args: argparse.Namespace) -> ControlOptions:
    """The control options the --param flags choose, each checked as the FC checks it."""
    store = control_params()
    for name, value in args.param:
        reason = store.assign(name, value)
        if reason is not None:
            known = ", ".join(spec.name for spec in store.specs)
            raise CliError(f"--param {name}={value:g}: {reason} (octo scenario takes {known})")
    return control_from(store)


def _cmd_scenario(args: argparse.Namespace) -> int:
    scenario = _scenario_from_args(args)
    control = _control_from_args(args)
    if args.live:
        if args.mavlink or args.json:
            raise CliError("--live flies in one process and prints as it goes: no --mavlink/--json")
        return _watch_in_process(args, scenario, control)
    vehicle = load_vehicle(args.vehicle)
    if args.log is not None and not args.mavlink:
        raise CliError("--log records what the ground station sees: it needs --mavlink")
    if args.mavlink:
        log_file = None if args.log is None else Path(args.log)
        result = run_mavlink(
            scenario,
            vehicle,
            args.allocator,
            args.seed,
            log_file=log_file,
            world=args.world,
            params=args.param,
            physics_core=args.physics_core,
        )
    else:
        result = inprocess.run(
            scenario,
            vehicle,
            args.allocator,
            args.seed,
            world=args.world,
            control=control,
            physics_core=args.physics_core,
        )
    if args.json:
        print(json.dumps(result))
    else:
        print(_summary(result))
    return 0


def _watch_in_process(args: argparse.Namespace, scenario: Scenario, control: ControlOptions) -> int:
    vehicle = load_vehicle(args.vehicle)
    print(
        f"octo scenario: in-process {scenario.name} with {args.allocator} in the "
        f"{args.world.name} world ({scenario.description}); speed {args.speed}.",
        flush=True,
    )
    observer = LiveView(sys.stdout, speed_factor(args.speed))
    result = inprocess.run(
        scenario,
        vehicle,
        args.allocator,
        args.seed,
        observer,
        args.world,
        control=control,
        physics_core=args.physics_core,
    )
    print(_summary(result))
    return 0


def _summary(result: dict[str, Any]) -> str:
    """The result of a run as a table a person reads."""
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
        f"{result['scenario']} / {result['allocator']} / seed {result['seed']} / world "
        f"{result['world']}: {status}; "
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
        row("estimate att RMSE r p y", result["est_att_rmse_deg"], "deg (against the truth)"),
        row("estimate pos RMSE x y z", result["est_pos_rmse_m"], "m"),
        row("estimate tilt RMSE 1-4", result["est_tilt_rmse_deg"], "deg"),
    ]
    return "\n".join(lines)
