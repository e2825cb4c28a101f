"""`--foxglove [HOST:]PORT`: where the live view listens, loopback unless told otherwise."""

from __future__ import annotations

from ..errors import OctoGcsError
from ..link.exposure import is_loopback

__all__ = ["DEFAULT_HOST", "DEFAULT_PORT", "LiveAddressError", "check_live_host", "parse_address"]

DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 8765  # Foxglove's default WebSocket port


class LiveAddressError(OctoGcsError, ValueError):
    """A `--foxglove` address that cannot be served, saying why."""

    exit_code = 2  # a usage error


def parse_address(text: str) -> tuple[str, int]:
    """`PORT`, `HOST:PORT` or `[IPv6]:PORT` as (host, port); port 0 takes any free port."""
    host, colon, port_text = text.rpartition(":")
    host = host.removeprefix("[").removesuffix("]") if colon else DEFAULT_HOST
    try:
        port = int(port_text)
    except ValueError:
        raise LiveAddressError(f"{text!r} is not [HOST:]PORT") from None
    if not 0 <= port <= 65535 or not host:
        raise LiveAddressError(f"{text!r} is not [HOST:]PORT with a port in 0..65535")
    return host, port


def check_live_host(host: str, allow_remote: bool) -> None:
    """Refuse a host beyond loopback unless `allow_remote`: the view shows the whole flight."""
    if not allow_remote and not is_loopback(host):
        raise LiveAddressError(
            f"--foxglove {host} is reachable from other machines: add --allow-remote to allow it"
        )
