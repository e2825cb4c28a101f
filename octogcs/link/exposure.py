"""Which addresses reach beyond this machine: listening wider than loopback is opt-in.

A MAVLink port anyone can reach lets anyone arm the vehicle and change its parameters (unless
it signs), so the ground station and the SITL processes bind 127.0.0.1 unless told otherwise.
"""

from __future__ import annotations

import ipaddress

__all__ = ["check_listen_url", "is_loopback", "listen_address"]

_LISTENING = {"udpin": "udp", "udp": "udp", "tcpin": "tcp"}  # URL kinds that bind, protocol


def is_loopback(host: str) -> bool:
    """Whether `host` names this machine's loopback (127.0.0.0/8, ::1 or localhost)."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False  # another host name: it may resolve to any interface


def listen_address(url: str) -> tuple[str, str, str] | None:
    """(protocol, host, port) a pymavlink URL binds ("udp", "127.0.0.1", "14550"), or None
    for a URL that only connects out."""
    kind, _, rest = url.partition(":")
    host, _, port = rest.rpartition(":")
    protocol = _LISTENING.get(kind)
    return None if protocol is None else (protocol, host, port)


def check_listen_url(url: str, allow_remote: bool) -> None:
    """Refuse a pymavlink URL that listens beyond loopback unless `allow_remote`."""
    address = listen_address(url)
    host = "" if address is None else address[1]
    if address is not None and not allow_remote and not is_loopback(host):
        raise ValueError(
            f"{url} listens on {host or 'every interface'}, reachable from other machines: "
            "add --allow-remote to allow it (README, Security: use a signing key)"
        )
