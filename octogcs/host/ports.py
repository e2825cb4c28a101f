"""A busy port as one line that names it and, where /proc tells, the process holding it."""

from __future__ import annotations

import contextlib
import os
from pathlib import Path

from ..errors import OctoGcsError

__all__ = ["PortInUseError", "port_in_use", "port_owner"]

_PROC = Path("/proc")
_TABLES = {"tcp": ("tcp", "tcp6"), "udp": ("udp", "udp6")}
_COMMAND_CHARS = 60  # of the owner's command line in the message


class PortInUseError(OctoGcsError, ValueError):
    """A port another socket holds; the message says which and, when known, whose."""

    exit_code = 2  # the user asks for another port, as after a usage error


def port_in_use(protocol: str, host: str, port: int) -> PortInUseError:
    """The error for `protocol` ("tcp" or "udp") `host`:`port` being taken (EADDRINUSE)."""
    owner = port_owner(protocol, port)
    whose = "" if owner is None else f" by {owner}"
    return PortInUseError(f"{protocol.upper()} port {port} on {host} is in use{whose}")


def port_owner(protocol: str, port: int) -> str | None:
    """ "pid N (command line)" of a process with a socket bound to `port`, or None when the OS
    does not say (no /proc, or the socket belongs to a process we may not inspect)."""
    inodes = _socket_inodes(protocol, port)
    if not inodes:
        return None
    for pid_dir in _PROC.iterdir():
        if not pid_dir.name.isdigit():
            continue
        with contextlib.suppress(OSError):
            for fd in (pid_dir / "fd").iterdir():
                if os.readlink(fd) in inodes:
                    return f"pid {pid_dir.name} ({_command(pid_dir)})"
    return None


def _socket_inodes(protocol: str, port: int) -> set[str]:
    """`socket:[INODE]` links of the sockets bound to local `port` (/proc/net/tcp and kin)."""
    found: set[str] = set()
    for table in _TABLES[protocol]:
        try:
            rows = (_PROC / "net" / table).read_text().splitlines()[1:]
        except OSError:
            continue
        for row in rows:
            fields = row.split()
            local_port = int(fields[1].rsplit(":", 1)[1], 16)
            if local_port == port and fields[9] != "0":
                found.add(f"socket:[{fields[9]}]")
    return found


def _command(pid_dir: Path) -> str:
    try:
        argv = (pid_dir / "cmdline").read_bytes().rstrip(b"\0").split(b"\0")
    except OSError:
        return "?"
    words = [Path(argv[0].decode(errors="replace")).name]
    words += [arg.decode(errors="replace") for arg in argv[1:]]
    text = " ".join(" ".join(words).split())  # one line, whatever the arguments hold
    return text if len(text) <= _COMMAND_CHARS else text[: _COMMAND_CHARS - 1] + "…"
