"""What every `octo` command shares: the one-line parser, argument types and common flags.

A flag's value is checked by its `type=` as it is parsed, so a bad one is refused in one line
before any work; a check that needs two flags raises CliError from the command.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from typing import NoReturn, TypeVar

from firmware_model import ALLOCATORS
from octogcs.link import load_signing_key

from ..errors import SitlError
from ..fc.control.allocators import default_allocator
from ..link import Endpoint, check_exposure, parse_endpoint
from ..physics.core import PHYSICS_CORES
from ..physics.sensors import GpsOutage
from ..physics.world import WORLD_NAMES, World, WorldFileError, load_world
from ..sweep.executors import CONNECT_TIMEOUT_S

__all__ = [
    "CliError",
    "OctoParser",
    "add_allow_remote",
    "add_flight_options",
    "add_link_options",
    "add_param",
    "add_physics_core",
    "add_seed",
    "add_speed",
    "add_vehicle",
    "add_world",
    "address",
    "finite",
    "gps_outage",
    "links",
    "ned",
    "non_negative",
    "param_assignment",
    "positive",
    "positive_int",
    "signing_key",
    "speed",
    "speed_factor",
    "url",
]

_DEFAULT_GCS_OUT = ("127.0.0.1:14550", "127.0.0.1:14540")

_N = TypeVar("_N", int, float)


class CliError(SitlError):
    """A request the flags make that cannot be served (two flags that exclude each other)."""

    exit_code = 2


class OctoParser(argparse.ArgumentParser):
    """Usage errors as one line and exit code 2, as every other `octo` error."""

    def error(self, message: str) -> NoReturn:
        print(f"octo: error: {message} (see {self.prog} --help)", file=sys.stderr)
        raise SystemExit(2)


def _number(
    convert: Callable[[str], _N], accept: Callable[[_N], bool], wanted: str
) -> Callable[[str], _N]:
    """An argparse type: a finite number `accept` takes, else "must be {wanted}, got …"."""

    def parse(text: str) -> _N:
        try:
            value: _N | None = convert(text)
        except ValueError:
            value = None
        if value is None or not math.isfinite(value) or not accept(value):
            raise argparse.ArgumentTypeError(f"must be {wanted}, got {text!r}")
        return value

    return parse


finite = _number(float, lambda _: True, "a finite number")
positive = _number(float, lambda value: value > 0.0, "a number > 0")  # a time, rate or thrust
non_negative = _number(float, lambda value: value >= 0.0, "a finite number >= 0")  # a spread
positive_int = _number(int, lambda value: value >= 1, "a whole number >= 1")  # a count
# Seeds feed numpy's generators, which take no negative ones.
_seed = _number(int, lambda value: value >= 0, "a whole number >= 0")
_speed_number = _number(float, lambda value: value > 0.0, "a number > 0 or 'max'")


def speed_factor(text: str) -> float:
    """Sim time per wall time of a `--speed` value: a number > 0, or `max` (infinite)."""
    return math.inf if text == "max" else _speed_number(text)


def speed(text: str) -> str:
    """A `--speed` value, kept as typed (it is passed on to child processes and printed)."""
    speed_factor(text)
    return text


def ned(text: str) -> tuple[float, float, float]:
    """Three finite numbers N,E,D (metres, local NED)."""
    try:
        north, east, down = (finite(value) for value in text.split(","))
    except (ValueError, argparse.ArgumentTypeError):
        message = f"must be three numbers N,E,D in metres, got {text!r}"
        raise argparse.ArgumentTypeError(message) from None
    return north, east, down


def gps_outage(text: str) -> GpsOutage:
    """START,LENGTH in seconds of flight: START ≥ 0, LENGTH > 0."""
    try:
        start_s, length_s = (finite(value) for value in text.split(","))
    except (ValueError, argparse.ArgumentTypeError):
        start_s = length_s = math.nan
    if not (start_s >= 0.0 and length_s > 0.0):
        message = f"must be START,LENGTH in seconds (START >= 0, LENGTH > 0), got {text!r}"
        raise argparse.ArgumentTypeError(message)
    return GpsOutage(start_s, length_s)


def url(kind: str) -> Callable[[str], Endpoint]:
    """The type of a flag taking a `kind:HOST:PORT` URL."""

    def parse(text: str) -> Endpoint:
        try:
            return parse_endpoint(text, (kind,))
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    return parse


def address(kind: str) -> Callable[[str], Endpoint]:
    """The type of a flag taking `HOST:PORT`, read as a `kind` endpoint."""
    parse_url = url(kind)
    return lambda text: parse_url(f"{kind}:{text}")


def add_cluster(parser: argparse.ArgumentParser) -> None:
    """`--cluster tcp://HOST:PORT`: run the campaign's tasks on a Dask scheduler, tried for
    `--cluster-timeout` seconds before giving up."""
    parser.add_argument(
        "--cluster",
        metavar="tcp://HOST:PORT",
        help="a Dask scheduler to run the tasks on (needs octogcs[cluster]; default: local)",
    )
    parser.add_argument(
        "--cluster-timeout",
        metavar="S",
        type=positive,
        default=CONNECT_TIMEOUT_S,
        help=f"how long to try reaching the scheduler (default: {CONNECT_TIMEOUT_S:g} s)",
    )


def add_vehicle(parser: argparse.ArgumentParser) -> None:
    """`--vehicle FILE`: the vehicle TOML, the shipped one by default."""
    parser.add_argument("--vehicle", metavar="FILE", help="vehicle TOML (default: shipped)")


def param_assignment(text: str) -> tuple[str, float]:
    """A `--param NAME=VALUE` value: a parameter name and a finite number."""
    name, sep, value = text.partition("=")
    try:
        number = finite(value)
    except argparse.ArgumentTypeError:
        number = None
    if not sep or not name or number is None:
        raise argparse.ArgumentTypeError(f"must be NAME=VALUE with a number, got {text!r}")
    return name.strip().upper(), number


def add_param(parser: argparse.ArgumentParser, help: str) -> None:
    """`--param NAME=VALUE`, repeatable, into `args.param` as (name, value) pairs."""
    parser.add_argument(
        "--param",
        type=param_assignment,
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help=help,
    )


def world(text: str) -> World:
    """A `--world NAME|FILE` value, loaded as it is parsed (a bad file: one line)."""
    try:
        return load_world(text)
    except WorldFileError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def add_world(parser: argparse.ArgumentParser, default: str = "ideal") -> None:
    """`--world NAME|FILE`: sensors, wind and actuators the vehicle flies in."""
    parser.add_argument(
        "--world",
        type=world,
        default=default,
        metavar="NAME|FILE",
        help=f"world: one of {', '.join(WORLD_NAMES)}, or a world TOML (default {default})",
    )


def add_physics_core(parser: argparse.ArgumentParser) -> None:
    """`--physics-core compiled|reference`: who integrates the physics (the same floats)."""
    parser.add_argument(
        "--physics-core",
        choices=PHYSICS_CORES,
        default=PHYSICS_CORES[0],
        help="the numba-compiled physics or the plain-Python reference it is tested equal to "
        "(default compiled; without numba the reference runs)",
    )


def add_seed(parser: argparse.ArgumentParser, help: str = "seed (default 0)") -> None:
    """`--seed N`, 0 by default."""
    parser.add_argument("--seed", type=_seed, default=0, metavar="N", help=help)


def add_speed(parser: argparse.ArgumentParser, default: str = "1") -> None:
    """`--speed N|max`: read its factor with `speed_factor(args.speed)`."""
    parser.add_argument(
        "--speed",
        type=speed,
        default=default,
        metavar="N|max",
        help=f"sim time per wall time: any N > 0, or max (default {default})",
    )


def add_flight_options(parser: argparse.ArgumentParser, allocator: str | None = "fd") -> None:
    """`--allocator`, `--seed` and `--vehicle` of a flight; `allocator` None leaves the choice
    to the FC (its CA_METHOD default)."""
    shown = allocator or f"the FC's, {default_allocator()}"
    parser.add_argument(
        "--allocator",
        default=allocator,
        choices=sorted(ALLOCATORS),
        help=f"allocation method (default: {shown})",
    )
    add_seed(parser, help="seed of the rotor spread and initial offset (default 0)")
    add_vehicle(parser)


def add_allow_remote(parser: argparse.ArgumentParser) -> None:
    """`--allow-remote`: addresses beyond loopback are refused without it (`check_exposure`)."""
    parser.add_argument(
        "--allow-remote",
        action="store_true",
        help="allow addresses beyond 127.0.0.1: other machines can then command the vehicle",
    )


def add_link_options(parser: argparse.ArgumentParser) -> None:
    """The FC's ground-station links: read them with `links(args)` and `signing_key(args)`."""
    parser.add_argument(
        "--udp-out",
        type=address("udpout"),
        action="append",
        metavar="HOST:PORT",
        help="stream to this UDP address (repeatable; without --udp-out/--udp-in: "
        f"{_DEFAULT_GCS_OUT[0]} and {_DEFAULT_GCS_OUT[1]})",
    )
    parser.add_argument(
        "--udp-in",
        type=address("udpin"),
        action="append",
        metavar="HOST:PORT",
        help="also listen on this UDP address and answer whoever sends (repeatable)",
    )
    parser.add_argument(
        "--signing-key-file",
        metavar="FILE",
        help="sign the GCS links with this MAVLink 2 key (64 hex digits, or a passphrase "
        "hashed with SHA-256 as MAVProxy does) and refuse what is not signed with it",
    )
    add_allow_remote(parser)


def links(args: argparse.Namespace) -> tuple[tuple[Endpoint, ...], tuple[Endpoint, ...]]:
    """The streams and listening addresses of `add_link_options`, each checked for exposure."""
    outputs = tuple(args.udp_out or ())
    inputs = tuple(args.udp_in or ())
    if not outputs and not inputs:
        outputs = tuple(address("udpout")(text) for text in _DEFAULT_GCS_OUT)
    for flag, endpoints in (("--udp-out", outputs), ("--udp-in", inputs)):
        for endpoint in endpoints:
            check_exposure(endpoint, flag, args.allow_remote)
    return outputs, inputs


def signing_key(args: argparse.Namespace) -> bytes | None:
    """The key of --signing-key-file (SigningKeyError, a ValueError, in one line if bad)."""
    return None if args.signing_key_file is None else load_signing_key(args.signing_key_file)
