"""`octo paper`: §6 over seeds in each world (in-process, on a process pool), or with
`--mavlink` the one-seed report through the whole system."""

from __future__ import annotations

import argparse
from functools import partial
from pathlib import Path
from typing import Any

from firmware_model import ALLOCATORS

from ..physics.world import World
from ..sweep.executors import campaign_executor
from ..vehicle_file import load_vehicle
from ._args import add_cluster, add_seed, add_vehicle, positive_int, world

__all__ = ["add_paper"]

_DEFAULT_WORLDS = "ideal,outdoor"
_DEFAULT_ALLOCATORS = "fd,ns,mm,mmx,mn"  # every allocator a §6 claim names
_DEFAULT_FC_ALLOCATORS = "fd,mn"


def worlds(text: str) -> list[World]:
    """A `--world` value: one world NAME|FILE or a comma list of them."""
    return [world(part.strip()) for part in text.split(",")]


def allocators(text: str) -> tuple[str, ...]:
    """A comma list of allocator names (empty: none), each one the FC knows."""
    names = tuple(part.strip().lower() for part in text.split(",") if part.strip())
    unknown = [name for name in names if name not in ALLOCATORS]
    if unknown:
        known = ", ".join(ALLOCATORS)
        raise argparse.ArgumentTypeError(f"unknown allocator {unknown[0]!r}; available: {known}")
    return tuple(dict.fromkeys(names))


def table2_allocators(text: str) -> tuple[str, ...]:
    """A `--roll35-allocators` value: allocators that include Table 2's FD and MN."""
    names = allocators(text)
    if not {"fd", "mn"} <= set(names):
        raise argparse.ArgumentTypeError(f"must include fd and mn (Table 2), got {text!r}")
    return names


def add_paper(sub: Any) -> None:
    """`octo paper [--seeds N] [--world W]… [--workers K] [--allocators L] [--fc-allocators L]
    [--mavlink [--seed N] [--roll35-allocators L]] [--out DIR] [--vehicle FILE]`."""
    parser = sub.add_parser(
        "paper",
        help="judge the paper's section 6 over seeded flights per world; write report.md/json",
        description=(
            "Fly pitch45 (every allocator) and roll35 (FD and MN, Table 2) in-process over N "
            "seeds in each world on a process pool, under the paper's control as printed and "
            "under the FC defaults; judge each claim of section 6 as a rate with a Wilson 95 %% "
            "interval, give Table 2 as mean ± std beside the paper's flight, draw FD beside MN "
            "from the median seed, and write report.json and report.md."
        ),
    )
    parser.add_argument(
        "--seeds", type=positive_int, default=20, metavar="N", help="seeds 0…N-1 (default 20)"
    )
    parser.add_argument(
        "--world",
        type=worlds,
        action="append",
        metavar="NAME|FILE[,…]",
        help=f"a world, repeatable or a comma list (default {_DEFAULT_WORLDS})",
    )
    parser.add_argument(
        "--workers",
        type=positive_int,
        metavar="K",
        help="processes of the pool (default: the machine's CPU count)",
    )
    add_cluster(parser)
    parser.add_argument(
        "--allocators",
        type=allocators,
        default=_DEFAULT_ALLOCATORS,
        metavar="LIST",
        help=f"flown under the paper's control (default {_DEFAULT_ALLOCATORS})",
    )
    parser.add_argument(
        "--fc-allocators",
        type=allocators,
        default=_DEFAULT_FC_ALLOCATORS,
        metavar="LIST",
        help=f"flown under the FC defaults too, '' for none (default {_DEFAULT_FC_ALLOCATORS})",
    )
    parser.add_argument(
        "--mavlink",
        action="store_true",
        help="instead: fly every allocator once (--seed) through the physics and FC processes "
        "in each world, with Table 1 and motor failure, into DIR/mavlink-WORLD/report.md",
    )
    parser.add_argument(
        "--out",
        default="logs/paper",
        metavar="DIR",
        help="where report.md, report.json and figures go (default logs/paper)",
    )
    parser.add_argument(
        "--roll35-allocators",
        type=table2_allocators,
        default=_DEFAULT_ALLOCATORS,
        metavar="LIST",
        help="with --mavlink: roll35's allocators; Table 2 and section 6.2 judge fd and mn, "
        f"which it must hold (default {_DEFAULT_ALLOCATORS})",
    )
    add_seed(parser, help="seed of the --mavlink flights (default 0)")
    add_vehicle(parser)
    parser.set_defaults(handler=_cmd_paper)


def _cmd_paper(args: argparse.Namespace) -> int:
    from ..runs.paper import run_paper
    from ..runs.paper_seeds import SeedPlan, run_paper_seeds

    chosen = args.world or [worlds(_DEFAULT_WORLDS)]
    flown = tuple({w.name: w for group in chosen for w in group}.values())
    vehicle = load_vehicle(args.vehicle)
    out = Path(args.out)
    say = partial(print, flush=True)
    if args.mavlink:
        for each in flown:
            path = run_paper(
                vehicle, out / f"mavlink-{each.name}", args.seed, each, say, args.roll35_allocators
            )
            say(f"octo paper: wrote {path}")
        return 0
    plan = SeedPlan(flown, args.seeds, args.allocators, args.fc_allocators)
    with campaign_executor(
        args.cluster, args.workers, cluster_timeout_s=args.cluster_timeout
    ) as executor:
        report = run_paper_seeds(plan, vehicle, out, executor, say)
    say(f"octo paper: wrote {report} and {report.with_suffix('.json')}")
    return 0
