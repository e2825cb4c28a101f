"""`octo`: the parser of every command, and the one place errors become a line and a status."""

from __future__ import annotations

import sys
from collections.abc import Sequence

from firmware_model import FirmwareModelError
from octogcs.host import follow_parent, interrupt_on_stop_signals

from ..errors import SitlError
from ._args import OctoParser
from .bench import add_bench
from .paper import add_paper
from .processes import add_processes
from .scenario import add_scenario
from .sweep import add_sweep
from .train_nn import add_train_nn

__all__ = ["main"]

_SERVERS = ("physics", "fc", "sim")  # Ctrl-C is how these stop


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of `octo`; returns the process exit code."""
    follow_parent()
    args = _parser().parse_args(argv)
    interrupt_on_stop_signals()  # children are stopped on the way out, as for Ctrl-C
    try:
        return int(args.handler(args))
    except SitlError as exc:  # ours; a child's own line keeps the child's status
        print(f"octo: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except (FirmwareModelError, ValueError) as exc:  # a vehicle file, key, endpoint, busy port
        print(f"octo: error: {exc}", file=sys.stderr)
        return 2
    except (RuntimeError, TimeoutError) as exc:
        print(f"octo: error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        if args.command in _SERVERS:
            return 0
        print("octo: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


def _parser() -> OctoParser:
    parser = OctoParser(
        prog="octo",
        description="SITL simulator of a passive-hinge tilt-rotor octocopter (Li et al. 2025).",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    add_scenario(sub)
    add_processes(sub)
    add_bench(sub)
    add_train_nn(sub)
    add_paper(sub)
    add_sweep(sub)
    return parser
