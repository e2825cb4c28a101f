"""`octo paper`: §6 of the paper through the whole system, written up as report.md."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ..vehicle_file import load_vehicle
from ._args import add_seed, add_vehicle, add_world

__all__ = ["add_paper"]


def add_paper(sub: Any) -> None:
    """`octo paper [--out DIR] [--seed N] [--vehicle FILE]`."""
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
    add_seed(parser)
    add_vehicle(parser)
    add_world(parser)
    parser.set_defaults(handler=_cmd_paper)


def _cmd_paper(args: argparse.Namespace) -> int:
    from ..runs.paper import run_paper

    report = run_paper(load_vehicle(args.vehicle), Path(args.out), args.seed, world=args.world)
    print(f"octo paper: wrote {report}")
    return 0
