"""`octogcs`: the TUI by default; headless `profile`, `record`, `params`, `analyze`, `recover`,
`export`; `--foxglove` serves the flight live to Foxglove.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from pathlib import Path

from .analysis.report import FORMATS
from .errors import OctoGcsError
from .host import follow_parent, interrupt_on_stop_signals
from .link import GCS_COMPONENT_ID, GCS_SYSTEM_ID, load_signing_key
from .link.exposure import check_listen_url
from .live import DEFAULT_HOST, DEFAULT_PORT, LiveAddressError, live_view, parse_address
from .services import PRESETS
from .services.actions import ALLOCATORS
from .services.profile import AXES, PRESET_MOTOR_CAP_KGF
from .session import DEFAULT_URL, GcsSession

__all__ = ["main"]

_EXPECTED = (TimeoutError, OSError, ValueError)  # besides OctoGcsError: the OS, plain checks


class _Parser(argparse.ArgumentParser):
    """Usage errors as one line and exit code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        print(f"octogcs: error: {message} (see octogcs --help)", file=sys.stderr)
        raise SystemExit(2)


def _finite(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return value


def _positive(text: str) -> float:
    value = _finite(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"{text!r} must be > 0")
    return value


def _live_address(text: str) -> str:
    try:
        parse_address(text)
    except LiveAddressError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return text


def _live_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--foxglove",
        type=_live_address,
        nargs="?",
        const=f"{DEFAULT_HOST}:{DEFAULT_PORT}",
        metavar="[HOST:]PORT",
        help=f"serve the flight live to Foxglove (WebSocket; default {DEFAULT_HOST}:{DEFAULT_PORT};"
        " needs octogcs[foxglove])",
    )


def _link_options(parser: argparse.ArgumentParser, timeout: float) -> None:
    parser.add_argument(
        "--connect", default=DEFAULT_URL, metavar="URL", help=f"pymavlink URL ({DEFAULT_URL})"
    )
    parser.add_argument(
        "--sysid", type=int, default=GCS_SYSTEM_ID, metavar="N", help="our MAVLink system id"
    )
    parser.add_argument(
        "--timeout",
        type=_positive,
        default=timeout,
        metavar="S",
        help=f"give up after S seconds of wall time (default {timeout:g})",
    )
    parser.add_argument(
        "--signing-key-file",
        type=Path,
        metavar="FILE",
        help="MAVLink 2 signing key: 64 hex digits, or a passphrase (SHA-256, as MAVProxy)",
    )
    parser.add_argument(
        "--allow-remote",
        action="store_true",
        help="let --connect listen beyond 127.0.0.1 (other machines can then reach it)",
    )


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="octogcs",
        description="Ground station for the tilt-rotor octocopter: TUI and headless commands.",
    )
    _link_options(parser, timeout=30.0)
    parser.add_argument("--record", type=Path, metavar="FILE.mcap", help="record from the start")
    _live_option(parser)
    sub = parser.add_subparsers(dest="command", parser_class=_Parser)

    profile = sub.add_parser("profile", help="fly a trapezoid attitude profile and exit")
    profile.add_argument("--preset", choices=sorted(PRESETS), help="the paper's scenarios")
    profile.add_argument("--axis", choices=AXES)
    profile.add_argument("--amplitude", type=_finite, metavar="DEG")
    profile.add_argument("--ramp", type=_finite, metavar="S", help="ramp-up time")
    profile.add_argument("--hold", type=_finite, metavar="S")
    profile.add_argument("--ramp-down", type=_finite, metavar="S")
    profile.add_argument(
        "--allocator", type=str.upper, choices=ALLOCATORS, help="set CA_METHOD first"
    )
    profile.add_argument(
        "--motor-cap",
        type=_positive,
        metavar="KGF",
        help="set MOT_CAP_KGF first (with --preset: the scenario's, 1.7 or 1.4 kgf)",
    )
    profile.add_argument("--record", type=Path, metavar="FILE.mcap")
    profile.add_argument(
        "--then", choices=("land", "hold"), default="land", help="after the profile"
    )
    profile.add_argument(
        "--settle", type=_finite, default=0.0, metavar="S", help="hold S s before --then"
    )
    profile.add_argument(
        "--start-delay", type=_finite, default=0.0, metavar="S", help="profile starts S s later"
    )
    profile.add_argument(
        "--offboard",
        metavar="N,E,D",
        help="for a vehicle started airborne: hold this local NED position in OFFBOARD, "
        "queue the profile, then arm",
    )
    _link_options(profile, timeout=180.0)
    _live_option(profile)

    record = sub.add_parser("record", help="record the vehicle to an MCAP file")
    record.add_argument("file", type=Path, metavar="FILE.mcap")
    record.add_argument("--duration", type=_positive, metavar="S", help="stop after S seconds")
    record.add_argument(
        "--tlog", type=Path, metavar="FILE.tlog", help="also write a MAVLink telemetry log"
    )
    _link_options(record, timeout=30.0)
    _live_option(record)

    params = sub.add_parser("params", help="list, get, set, save or load parameters")
    actions = params.add_subparsers(dest="action", required=True, parser_class=_Parser)
    for name, help_text, operands in (
        ("list", "print every parameter", ()),
        ("get", "print one parameter", ("name",)),
        ("set", "set one parameter (checked against the echo)", ("name", "value")),
        ("save", "write every parameter to a file (QGC format)", ("file",)),
        ("load", "set the parameters a file lists", ("file",)),
    ):
        action = actions.add_parser(name, help=help_text)
        for operand in operands:
            action.add_argument(operand)
        _link_options(action, timeout=30.0)

    analyze = sub.add_parser("analyze", help="the paper's tables for recorded flights")
    analyze.add_argument("logs", nargs="+", metavar="LOG.mcap")
    analyze.add_argument("--format", choices=FORMATS, default="table")
    analyze.add_argument("--plot", metavar="DIR", help="write PNG figures (needs matplotlib)")

    fix = sub.add_parser("recover", help="rewrite an unfinished MCAP file into a valid one")
    fix.add_argument("source", type=Path, metavar="BROKEN.mcap")
    fix.add_argument("-o", "--output", type=Path, required=True, metavar="FIXED.mcap")

    export = sub.add_parser("export", help="write an MCAP log's MAVLink as a tlog")
    export.add_argument("log", type=Path, metavar="LOG.mcap")
    export.add_argument("--tlog", type=Path, required=True, metavar="FILE.tlog")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of `octogcs`; returns the exit code."""
    follow_parent()
    args = _parser().parse_args(argv)
    command_line = ["octogcs", *(sys.argv[1:] if argv is None else argv)]
    try:
        if args.command == "analyze":
            from .analysis.command import analyze

            return analyze(args.logs, args.format, args.plot)
        if args.command == "recover":
            from .headless import run_recover

            run_recover(args.source, args.output)
            return 0
        if args.command == "export":
            from .headless import run_export

            run_export(args.log, args.tlog)
            return 0
        check_listen_url(args.connect, args.allow_remote)
        key = None if args.signing_key_file is None else load_signing_key(args.signing_key_file)
        with live_view(getattr(args, "foxglove", None), args.allow_remote) as live:
            if args.command is None:
                from .tui import run_tui

                attach = None if live is None else live.attach
                return run_tui(args.connect, args.sysid, args.record, key, on_session=attach)
            interrupt_on_stop_signals()  # recordings are finished as on Ctrl-C
            with GcsSession(args.connect, args.sysid, GCS_COMPONENT_ID, key) as session:
                if live is not None:
                    live.attach(session)
                return _run_headless(args, session, command_line)
    except KeyboardInterrupt:
        print("octogcs: interrupted", file=sys.stderr)
        return 130
    except OctoGcsError as exc:
        print(f"octogcs: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except _EXPECTED as exc:
        print(f"octogcs: error: {exc}", file=sys.stderr)
        return 1


def _run_headless(args: argparse.Namespace, session: GcsSession, command_line: list[str]) -> int:
    from . import headless

    if args.command == "profile":
        spec = headless.spec_from(
            args.preset,
            args.axis,
            args.amplitude,
            args.ramp,
            args.hold,
            args.ramp_down,
            args.start_delay,
        )
        hold = None if args.offboard is None else headless.parse_ned(args.offboard)
        cap = args.motor_cap
        if cap is None and args.preset is not None:
            cap = PRESET_MOTOR_CAP_KGF[args.preset]
        headless.run_profile(
            session,
            spec,
            allocator=args.allocator,
            record=args.record,
            then=args.then,
            settle_s=args.settle,
            timeout_s=args.timeout,
            command_line=command_line,
            offboard_hold_ned_m=hold,
            motor_cap_kgf=cap,
        )
    elif args.command == "record":
        headless.run_record(
            session, args.file, args.duration, args.timeout, command_line, tlog=args.tlog
        )
    elif args.command == "params":
        operands = [getattr(args, key) for key in ("name", "value", "file") if hasattr(args, key)]
        headless.run_params(session, args.action, operands, args.timeout)
    return 0
