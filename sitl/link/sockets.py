"""Thin socket wrappers: a TCP MAVLink stream (the HIL link) and a UDP link with peers (GCS)."""

from __future__ import annotations

import contextlib
import errno
import socket
from typing import Any

from octogcs.host import port_in_use

from .codec import Codec
from .endpoint import Endpoint

__all__ = ["TcpStream", "UdpLink", "connect_tcp", "listen_tcp"]

_RECV_BYTES = 65536
_DATAGRAM_BYTES = 1200  # below any loopback or Ethernet MTU
_DATAGRAMS_PER_CALL = 32  # then back to select(): the lockstep link waits meanwhile


def listen_tcp(endpoint: Endpoint) -> socket.socket:
    """A listening TCP socket (the simulator side of PX4's API)."""
    server = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        server.bind(endpoint.address)
    except OSError as exc:
        server.close()
        raise _bind_error("tcp", endpoint, exc) from None
    server.listen(1)
    return server


def _bind_error(protocol: str, endpoint: Endpoint, exc: OSError) -> ValueError:
    """One line for the CLI: a busy port names its holder (octogcs.host), the rest the OS."""
    if exc.errno == errno.EADDRINUSE:
        return port_in_use(protocol, endpoint.host, endpoint.port)
    return ValueError(
        f"cannot bind {protocol.upper()} {endpoint.host}:{endpoint.port}: {exc.strerror}"
    )


def connect_tcp(endpoint: Endpoint, timeout_s: float) -> socket.socket | None:
    """One connection attempt; None when nobody listens yet."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    sock.settimeout(timeout_s)
    try:
        sock.connect(endpoint.address)
    except OSError:
        sock.close()
        return None
    sock.settimeout(None)
    return sock


class TcpStream:
    """A connected TCP socket carrying MAVLink; `closed` once the peer has gone."""

    def __init__(self, sock: socket.socket, codec: Codec) -> None:
        sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.sock = sock
        self.codec = codec
        self.closed = False

    def fileno(self) -> int:
        """For select(); a closed stream must be dropped, not selected on (its fd is gone)."""
        if self.closed:
            raise ValueError("TcpStream is closed: drop it and connect a new one")
        return self.sock.fileno()

    def send(self, data: bytes) -> None:
        """Write whole frames; a broken connection marks the stream closed."""
        if self.closed:
            return
        try:
            self.sock.sendall(data)
        except OSError:
            self.close()

    def receive(self) -> list[Any]:
        """Read what is there (call when readable) and decode it; EOF or an error closes."""
        if self.closed:
            return []
        try:
            data = self.sock.recv(_RECV_BYTES)
        except OSError:
            data = b""
        if not data:
            self.close()
            return []
        return self.codec.parse(data)

    def close(self) -> None:
        """Close once."""
        if not self.closed:
            self.closed = True
            self.sock.close()


class UdpLink:
    """One UDP socket: sends to its configured peer and to everyone who has sent to it."""

    def __init__(self, bind: Endpoint, peer: Endpoint | None, codec: Codec) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            self.sock.bind(bind.address)
        except OSError as exc:
            self.sock.close()
            raise _bind_error("udp", bind, exc) from None
        self.sock.setblocking(False)
        self.codec = codec
        self.peers: list[tuple[str, int]] = [] if peer is None else [peer.address]
        self.name = str(peer) if peer is not None else f"udpin:{bind.host}:{bind.port}"
        self._queued: list[bytes] = []
        self._queued_bytes = 0

    def fileno(self) -> int:
        """For select()."""
        return self.sock.fileno()

    def queue(self, data: bytes) -> None:
        """Add frames to the next datagram (sent by `flush`, or now when it is full)."""
        if self._queued_bytes + len(data) > _DATAGRAM_BYTES:
            self.flush()
        self._queued.append(data)
        self._queued_bytes += len(data)

    def flush(self) -> None:
        """Send the queued frames as one datagram to every peer, as PX4 does on UDP.

        A peer with no listener is not an error (its ICMP reply is ignored).
        """
        if not self._queued:
            return
        data = b"".join(self._queued)
        self._queued.clear()
        self._queued_bytes = 0
        for peer in self.peers:
            with contextlib.suppress(OSError):
                self.sock.sendto(data, peer)

    def receive(self) -> list[Any]:
        """Decode what is queued, at most `_DATAGRAMS_PER_CALL` datagrams, so that a flood on
        this port cannot keep the caller from its other sockets (the lockstep link); remember
        senders of accepted messages as peers.

        A sender of only garbage, or (with signing) of only rejected frames, gets nothing back:
        the FC must not stream telemetry to whoever puts a forged source address on a datagram.
        """
        msgs: list[Any] = []
        for _ in range(_DATAGRAMS_PER_CALL):
            try:
                data, sender = self.sock.recvfrom(_RECV_BYTES)
            except BlockingIOError:
                break
            except OSError:
                continue  # ICMP port-unreachable from an earlier send: not our data
            accepted = self.codec.parse(data, datagram=True)
            if accepted and sender not in self.peers:
                self.peers.append(sender)
            msgs.extend(accepted)
        return msgs

    def close(self) -> None:
        """Close the socket."""
        self.sock.close()
