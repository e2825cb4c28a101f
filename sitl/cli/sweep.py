"""`octo sweep SPEC.toml`: a Monte Carlo campaign of flights on a process pool or a Dask
cluster; `octo sweep report DIR`: its rates, envelope and distributions."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from ..sweep.executors import campaign_executor
from ..sweep.spec import load_spec, spec_path
from ._args import add_cluster, positive_int

__all__ = ["add_bench_sweep", "add_sweep"]

_REPORT = "report"


def add_sweep(sub: Any) -> None:
    """`octo sweep SPEC [--out DIR] [--cluster URL] [--workers N] [--resume]` and
    `octo sweep report DIR`."""
    parser = sub.add_parser(
        "sweep",
        help="Monte Carlo campaign of flights from a spec (or `report DIR`)",
        description=(
            "Fly every task of a sweep spec (a shipped name: envelope, robustness, margin, "
            "bench; or a TOML path) on a local process pool or a Dask cluster, one Parquet row "
            "per task in DIR. "
            "`octo sweep report DIR` writes DIR/report.md and its PNGs."
        ),
    )
    parser.add_argument("spec", metavar="SPEC", help="spec name or file, or `report`")
    parser.add_argument("dir", nargs="?", metavar="DIR", help="with `report`: the results")
    parser.add_argument("--out", type=Path, metavar="DIR", help="results (default sweep-SPEC)")
    add_cluster(parser)
    parser.add_argument(
        "--workers", type=positive_int, metavar="N", help="local processes (default: all cores)"
    )
    parser.add_argument("--resume", action="store_true", help="fly only what DIR lacks")
    parser.set_defaults(handler=_cmd_sweep)


def add_bench_sweep(bench_sub: Any) -> None:
    """`octo bench sweep [--json]`."""
    parser = bench_sub.add_parser(
        "sweep",
        help="a fixed sweep on one local worker, then two: the speed-up, in one run",
        description="Fly the shipped bench spec on 1 then 2 local workers; compare wall times.",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument(
        "--rounds", type=positive_int, default=2, metavar="N", help="alternated rounds (default 2)"
    )
    parser.set_defaults(handler=_cmd_bench_sweep)


def _cmd_bench_sweep(args: argparse.Namespace) -> int:
    from ..sweep.bench import bench_sweep, format_sweep_bench

    result = bench_sweep(args.rounds)
    print(json.dumps(result) if args.json else format_sweep_bench(result))
    return 0


def _cmd_sweep(args: argparse.Namespace) -> int:
    if args.spec == _REPORT:
        return _cmd_report(args)
    if args.dir is not None:
        raise ValueError(f"unexpected argument {args.dir!r} (results go to --out DIR)")
    from ..sweep.runner import run_sweep

    spec = load_spec(args.spec)
    out_dir = args.out or Path(f"sweep-{spec_path(args.spec).stem}")
    with campaign_executor(
        args.cluster, args.workers, cluster_timeout_s=args.cluster_timeout
    ) as executor:
        outcome = run_sweep(spec, out_dir, executor, resume=args.resume)
    print(
        f"octo sweep: {outcome.flown} flown ({outcome.errors} failed to run), "
        f"{outcome.skipped} already in {out_dir}, {outcome.total} in the spec",
        file=sys.stderr,
    )
    return 1 if outcome.errors else 0


def _cmd_report(args: argparse.Namespace) -> int:
    if args.dir is None:
        raise ValueError("usage: octo sweep report DIR")
    if args.out or args.cluster or args.workers or args.resume:
        raise ValueError("`octo sweep report DIR` takes no other option: it writes into DIR")
    from ..sweep.report import write_report

    print(write_report(Path(args.dir)))
    return 0
