"""The batch `octo` commands: `octo bench alloc|recorder`, `octo train-nn`, `octo paper`."""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
from typing import Any

from firmware_model import default_vehicle_path

from ..bench.alloc import bench_alloc, format_alloc_table, record
from ..nn.dataset import TARGETS
from ..vehicle_file import load_vehicle

__all__ = ["add_bench_alloc", "add_bench_recorder", "add_paper", "add_train_nn", "check_seed"]


def add_bench_alloc(bench_sub: Any) -> None:
    """`octo bench alloc [--json] [--rounds N]`."""
    parser = bench_sub.add_parser(
        "alloc",
        help="per-call allocator time and quality on recorded pitch45 wrenches (Table 1)",
        description=(
            "Record the allocator calls of one pitch45 flight, then time every allocator on "
            "them in one run; ratios to FD beside the paper's, and peak thrust vs MMX."
        ),
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument(
        "--rounds",
        type=_positive_int,
        default=3,
        metavar="N",
        help="interleaved timing rounds (default 3)",
    )
    parser.add_argument("--vehicle", metavar="FILE", help="vehicle TOML (default: shipped)")
    parser.set_defaults(handler=_cmd_bench_alloc)


def add_bench_recorder(bench_sub: Any) -> None:
    """`octo bench recorder [--json] [--seconds N]`: octogcs's MCAP writer, flat out."""
    parser = bench_sub.add_parser(
        "recorder",
        help="messages per second the octogcs MCAP recorder writes",
        description="Feed N seconds of the FC's full-rate stream to the recorder, flat out.",
    )
    parser.add_argument(
        "--seconds",
        type=_positive_int,
        default=60,
        metavar="N",
        help="seconds of stream to write (default 60)",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(handler=_cmd_bench_recorder)


def _cmd_bench_recorder(args: argparse.Namespace) -> int:
    from sitl.bench.recorder import bench_recorder

    result = bench_recorder(args.seconds)
    if args.json:
        print(json.dumps(result))
    else:
        print("\n".join(f"{key:<28}{value:,.1f}" for key, value in result.items()))
    return 0


def add_train_nn(sub: Any) -> None:
    """`octo train-nn …`: dataset, Levenberg–Marquardt training and validation of MN."""
    parser = sub.add_parser(
        "train-nn",
        help="generate data and train the MN allocator's network by Levenberg-Marquardt",
        description=(
            "Generate (u_d, Z*) pairs from simulated flights and the reachable wrench envelope, "
            "train the 6-20-10-2 MLP by Levenberg-Marquardt, validate it against MMX, and "
            "write mn_weights.json, validation.json and dataset.npz."
        ),
    )
    parser.add_argument(
        "--target",
        choices=TARGETS,
        default="mmx",
        help="Z* from the exact min-max (default) or the paper's MM LP",
    )
    parser.add_argument(
        "--flights",
        type=_positive_int,
        default=40,
        metavar="N",
        help="simulated trapezoid flights (default 40)",
    )
    parser.add_argument(
        "--envelope",
        type=_positive_int,
        default=12000,
        metavar="N",
        help="wrenches sampled from the reachable envelope (default 12000)",
    )
    parser.add_argument(
        "--epochs",
        type=_positive_int,
        default=500,
        metavar="N",
        help="most LM epochs (default 500)",
    )
    parser.add_argument("--seed", type=int, default=0, metavar="N", help="seed (default 0)")
    parser.add_argument(
        "--jobs",
        type=_positive_int,
        default=os.cpu_count() or 1,
        metavar="N",
        help="worker processes for the data (default: the machine's cores)",
    )
    parser.add_argument(
        "--out",
        default="logs/mn",
        metavar="DIR",
        help="where to write weights, report and dataset (default logs/mn)",
    )
    parser.add_argument(
        "--default",
        action="store_true",
        help="also rewrite the shipped default weights in firmware_model",
    )
    parser.add_argument("--vehicle", metavar="FILE", help="vehicle TOML (default: shipped)")
    parser.set_defaults(handler=_cmd_train_nn)


def add_paper(sub: Any) -> None:
    """`octo paper [--out DIR] [--seed N]`: §6 of the paper, through the whole system."""
    parser = sub.add_parser(
        "paper",
        help="fly both paper scenarios with every allocator, record, analyse, write report.md",
        description=(
            "Fly pitch45 and roll35 with fd, ns, mm, mmx and mn through the physics and FC "
            "processes, flown and recorded by octogcs; analyse the logs and write report.md "
            "with Tables 1 and 2 beside the paper's and each claim of section 6 checked."
        ),
    )
    parser.add_argument(
        "--out",
        default="logs/paper",
        metavar="DIR",
        help="where logs, figures and report.md go (default logs/paper)",
    )
    parser.add_argument("--seed", type=int, default=0, metavar="N", help="seed (default 0)")
    parser.add_argument("--vehicle", metavar="FILE", help="vehicle TOML (default: shipped)")
    parser.set_defaults(handler=_cmd_paper)


def _cmd_paper(args: argparse.Namespace) -> int:
    from ..runs.paper import run_paper

    check_seed(args.seed)
    report = run_paper(load_vehicle(args.vehicle), Path(args.out), args.seed)
    print(f"octo paper: wrote {report}")
    return 0


def check_seed(seed: int) -> None:
    """Seeds feed numpy's generators, which take only non-negative integers."""
    if seed < 0:
        raise ValueError(f"--seed must be >= 0, got {seed}")


def _positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a whole number >= 1, got {text}")
    return value


def _cmd_bench_alloc(args: argparse.Namespace) -> int:
    vehicle = load_vehicle(args.vehicle)
    result = bench_alloc(vehicle, record(vehicle), args.rounds)
    print(json.dumps(result) if args.json else format_alloc_table(result))
    return 0


def _cmd_train_nn(args: argparse.Namespace) -> int:
    from ..nn.command import TrainOptions, train_nn  # torch loads only for this command

    check_seed(args.seed)
    vehicle_path = args.vehicle or str(default_vehicle_path())
    load_vehicle(vehicle_path)  # a bad file fails here, in one line, before any work
    if args.default and Path(vehicle_path).resolve() != default_vehicle_path().resolve():
        raise ValueError("--default trains the shipped weights: it needs the shipped vehicle")
    report = train_nn(
        TrainOptions(
            vehicle_path=vehicle_path,
            out_dir=Path(args.out),
            target=args.target,
            flights=args.flights,
            envelope=args.envelope,
            epochs=args.epochs,
            seed=args.seed,
            jobs=args.jobs,
            write_default=args.default,
        )
    )
    print(json.dumps(report, indent=2))
    return 0
