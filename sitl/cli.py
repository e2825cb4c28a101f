"""`octo`: run scenarios and the simulator from the command line."""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from dataclasses import replace
from typing import Any

from firmware_model import ALLOCATORS, VehicleFileError, load_vehicle

from . import inprocess
from .live import LiveView
from .scenarios import SCENARIOS, Scenario, get_scenario

__all__ = ["main"]


class CliError(Exception):
    """A user error the CLI reports as one line."""


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of `octo`; returns the process exit code."""
    parser = _parser()
    args = parser.parse_args(argv)
    try:
        return int(args.handler(args))
    except (CliError, VehicleFileError, ValueError) as exc:
        print(f"octo: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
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
        help="fly a named scenario in one process, as fast as the CPU allows",
        description="Fly a named scenario (physics + FC + allocator in one process).",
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
    scenario.add_argument("--json", action="store_true", help="print one JSON object")
    scenario.set_defaults(handler=_cmd_scenario)

    sim = sub.add_parser(
        "sim",
        help="watch a flight live (in-process until the MAVLink SITL lands)",
        description=(
            "Fly a scenario in one process, paced to wall time, printing the vehicle's state. "
            "The MAVLink processes and the ground station arrive with their own issues; until "
            "then this is the in-process simulator."
        ),
    )
    sim.add_argument(
        "--scenario",
        default="pitch45",
        choices=sorted(SCENARIOS),
        help="scenario to fly (default: pitch45, where FD fails as in the paper)",
    )
    _add_flight_options(sim)
    sim.add_argument(
        "--speed",
        default="1",
        metavar="N|max",
        help="sim time per wall time: 1 (default), any N > 0, or max",
    )
    sim.set_defaults(handler=_cmd_sim)
    return parser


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
    if args.seed < 0:
        raise CliError(f"--seed must be >= 0, got {args.seed}")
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
    result = inprocess.run(scenario, load_vehicle(args.vehicle), args.allocator, args.seed)
    if args.json:
        print(json.dumps(result))
    else:
        print(_summary(result))
    return 0


def _cmd_sim(args: argparse.Namespace) -> int:
    scenario = _scenario_from_args(args)
    speed = _parse_speed(args.speed)
    vehicle = load_vehicle(args.vehicle)
    print(
        f"octo sim: in-process {scenario.name} with {args.allocator} "
        f"({scenario.description}); speed {args.speed}. "
        "The MAVLink SITL and the TUI come with the MAVLink and ground-station issues.",
        flush=True,
    )
    result = inprocess.run(
        scenario, vehicle, args.allocator, args.seed, LiveView(sys.stdout, speed)
    )
    print(_summary(result))
    return 0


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
