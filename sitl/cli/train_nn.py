"""`octo train-nn`: dataset, Levenberg–Marquardt training and validation of the MN network."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from firmware_model import default_vehicle_path

from ..nn.dataset import TARGETS
from ..vehicle_file import load_vehicle
from ._args import CliError, add_cluster, add_seed, add_vehicle, add_world, positive_int

__all__ = ["add_train_nn"]


def add_train_nn(sub: Any) -> None:
    """`octo train-nn [--target T] [--flights N] … [--default]`."""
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
        type=positive_int,
        default=40,
        metavar="N",
        help="simulated trapezoid flights (default 40)",
    )
    parser.add_argument(
        "--envelope",
        type=positive_int,
        default=12000,
        metavar="N",
        help="wrenches sampled from the reachable envelope (default 12000)",
    )
    parser.add_argument(
        "--epochs",
        type=positive_int,
        default=500,
        metavar="N",
        help="most LM epochs (default 500)",
    )
    add_seed(parser)
    parser.add_argument(
        "--jobs",
        type=positive_int,
        metavar="N",
        help="worker processes for the data (default: the machine's cores)",
    )
    add_cluster(parser)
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
    add_vehicle(parser)
    add_world(parser)
    parser.set_defaults(handler=_cmd_train_nn)


def _cmd_train_nn(args: argparse.Namespace) -> int:
    from ..nn.command import TrainOptions, train_nn  # torch loads only for this command

    vehicle_path = args.vehicle or str(default_vehicle_path())
    load_vehicle(vehicle_path)  # a bad file fails here, in one line, before any work
    if args.default and Path(vehicle_path).resolve() != default_vehicle_path().resolve():
        raise CliError("--default trains the shipped weights: it needs the shipped vehicle")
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
            cluster=args.cluster,
            cluster_timeout_s=args.cluster_timeout,
            write_default=args.default,
            world=args.world,
        )
    )
    print(json.dumps(report, indent=2))
    return 0
