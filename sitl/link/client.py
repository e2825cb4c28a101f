"""A minimal blocking MAVLink client on one UDP port: what scripts and tests talk to the FC with.

With a signing key it signs what it sends and accepts only frames signed with that key.
"""

from __future__ import annotations

import socket
import struct
import sys
import time
from collections import deque
from collections.abc import Callable, Iterator
from typing import Any

from octogcs.dialect import EVERY_STEP_US, STEP_STREAMS

from .codec import Codec, mavlink

__all__ = ["MavClient", "expect", "is_control_step"]

M = mavlink
_POSITION_ONLY = 0b100111111000  # SET_POSITION_TARGET_LOCAL_NED type_mask: x, y, z and yaw used
_RCVBUF_BYTES = 8 << 20  # OCTO_CONTROL_STEP arrives at thousands per second in lockstep
# The kernel's arrival time of each datagram (<asm-generic/socket.h>; Python has no name for it).
_SO_TIMESTAMPNS = 35 if sys.platform == "linux" else None
_TIMESPEC = struct.Struct("@ll")


def _stamp_s(value: bytes) -> float:
    """An SO_TIMESTAMPNS control message's time (s, wall clock)."""
    seconds, nanoseconds = _TIMESPEC.unpack(value[: _TIMESPEC.size])
    return seconds + nanoseconds * 1e-9


class MavClient:
    """Binds a UDP port the FC streams to (`--udp-out`), and answers to wherever it heard from."""

    def __init__(
        self,
        system_id: int = 255,
        component_id: int = M.MAV_COMP_ID_MISSIONPLANNER,
        signing_key: bytes | None = None,
    ):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, _RCVBUF_BYTES)
        self.sock.bind(("127.0.0.1", 0))
        self.port: int = self.sock.getsockname()[1]
        if _SO_TIMESTAMPNS is not None:
            self.sock.setsockopt(socket.SOL_SOCKET, _SO_TIMESTAMPNS, 1)
            self._await_arrival_stamps()
        self.codec = Codec(
            system_id,
            component_id,
            fast=(M.MAVLINK_MSG_ID_OCTO_CONTROL_STEP,),
            signing_key=signing_key,
        )
        self.vehicle: tuple[str, int] | None = None
        self.statustext: list[str] = []
        self._backlog: deque[Any] = deque()  # parsed, not yet yielded (one datagram, many)

    def _await_arrival_stamps(self, timeout_s: float = 2.0) -> None:
        """Wait until the kernel stamps datagrams on arrival: the first socket to ask switches
        stamping on in deferred work, and until it runs datagrams are stamped when read."""
        deadline = time.monotonic() + timeout_s
        self.sock.settimeout(timeout_s)
        try:
            while time.monotonic() < deadline:
                self.sock.sendto(b"", ("127.0.0.1", self.port))
                time.sleep(0.002)
                _, ancillary, _, _ = self.sock.recvmsg(1, socket.CMSG_SPACE(16))
                read_s = time.time()
                if any(_stamp_s(value) < read_s - 0.001 for _, _, value in ancillary):
                    return
        except TimeoutError:
            pass  # no stamps at all: drain() times datagrams as it reads them
        finally:
            self.sock.settimeout(None)

    def close(self) -> None:
        """Close the socket and save the signing timestamp."""
        self.sock.close()
        if self.codec.timestamps is not None:
            self.codec.timestamps.close()

    def send(self, msg: Any) -> bytes:
        """Send to the vehicle (once it has been heard); returns the frame as sent."""
        data = self.codec.pack(msg)
        self.send_frame(data)
        return data

    def send_frame(self, data: bytes) -> None:
        """Send bytes as they are (a replayed or forged frame, in tests)."""
        if self.vehicle is None:
            raise RuntimeError("the vehicle has not been heard yet")
        self.sock.sendto(data, self.vehicle)

    def send_command(self, command: int, *params: float) -> None:
        """COMMAND_LONG to system 1 / component 1, the unnamed params 0."""
        values = [*params, *([0.0] * (7 - len(params)))]
        self.send(M.MAVLink_command_long_message(1, 1, command, 0, *values))

    def send_position_target(self, pos_ned_m: tuple[float, float, float]) -> None:
        """SET_POSITION_TARGET_LOCAL_NED for system 1 / component 1: hold this point, yaw 0."""
        x, y, z = pos_ned_m
        self.send(
            M.MAVLink_set_position_target_local_ned_message(
                0, 1, 1, M.MAV_FRAME_LOCAL_NED, _POSITION_ONLY, x, y, z, 0, 0, 0, 0, 0, 0, 0.0, 0
            )
        )

    def messages(self, timeout_s: float) -> Iterator[Any]:
        """Yield incoming messages until `timeout_s` of wall time has passed."""
        deadline = time.monotonic() + timeout_s
        while True:
            while self._backlog:
                yield self._backlog.popleft()
            remaining = deadline - time.monotonic()
            if remaining <= 0.0:
                return
            self.sock.settimeout(remaining)
            try:
                data, sender = self.sock.recvfrom(65536)
            except TimeoutError:
                return
            for msg in self.decode(data):
                if msg.get_srcComponent() == M.MAV_COMP_ID_AUTOPILOT1:
                    self.vehicle = sender
                self._backlog.append(msg)

    def drain(self, timeout_s: float = 0.0) -> list[tuple[float, bytes]]:
        """Every datagram waiting (waiting up to `timeout_s` for one), undecoded, with the
        kernel's arrival time (s, wall clock): a fast stream read at leisure, timed exactly."""
        datagrams: list[tuple[float, bytes]] = []
        self.sock.settimeout(timeout_s)
        try:
            while True:
                data, ancillary, _, _ = self.sock.recvmsg(65536, socket.CMSG_SPACE(16))
                arrival_s = time.time()  # where the kernel gives no timestamp
                for level, kind, value in ancillary:
                    if level == socket.SOL_SOCKET and kind == _SO_TIMESTAMPNS:
                        arrival_s = _stamp_s(value)
                datagrams.append((arrival_s, data))
                self.sock.settimeout(0.0)
        except (TimeoutError, BlockingIOError):
            return datagrams
        finally:
            self.sock.settimeout(None)  # sends block again, as everywhere else

    def decode(self, data: bytes) -> list[Any]:
        """The messages of one datagram (STATUSTEXTs are also kept in `statustext`)."""
        msgs = self.codec.parse(data, datagram=True)
        for msg in msgs:
            if msg.get_msgId() == M.MAVLINK_MSG_ID_STATUSTEXT:
                self.statustext.append(msg.text)
        return msgs

    def wait(
        self,
        match: Callable[[Any], bool],
        timeout_s: float,
        what: str,
        keep: Callable[[Any], bool] | None = None,
    ) -> Any:
        """The first message `match` accepts; TimeoutError naming `what` otherwise.

        Messages `keep` accepts on the way are kept for the next reader instead of skipped.
        """
        kept: list[Any] = []
        try:
            for msg in self.messages(timeout_s):
                if match(msg):
                    return msg
                if keep is not None and keep(msg):
                    kept.append(msg)
        finally:
            self._backlog.extendleft(reversed(kept))
        raise TimeoutError(f"no {what} within {timeout_s:g} s")

    def wait_heartbeat(self, timeout_s: float = 10.0) -> Any:
        """The vehicle's HEARTBEAT."""
        return self.wait(
            lambda m: (
                m.get_msgId() == M.MAVLINK_MSG_ID_HEARTBEAT
                and m.get_srcComponent() == M.MAV_COMP_ID_AUTOPILOT1
            ),
            timeout_s,
            "heartbeat",
        )

    def command(
        self,
        command: int,
        *params: float,
        timeout_s: float = 3.0,
        keep: Callable[[Any], bool] | None = None,
    ) -> Any:
        """COMMAND_LONG to system 1 / component 1; returns its first COMMAND_ACK."""
        self.send_command(command, *params)
        return self.wait(
            lambda m: m.get_msgId() == M.MAVLINK_MSG_ID_COMMAND_ACK and m.command == command,
            timeout_s,
            f"COMMAND_ACK for {command}",
            keep,
        )

    def stream(self, msg_id: int, interval_us: float) -> None:
        """SET_MESSAGE_INTERVAL on this client's link (−1 off, 0 default); RuntimeError
        unless accepted."""
        expect(self.command(M.MAV_CMD_SET_MESSAGE_INTERVAL, msg_id, interval_us))

    def stream_steps(self) -> None:
        """OCTO_CONTROL_STEP and OCTO_GROUND_TRUTH at every control step on this link (off
        on every link until asked for)."""
        for msg_id in STEP_STREAMS:
            self.stream(msg_id, EVERY_STEP_US)

    def set_param(self, name: str, value: float, param_type: int, timeout_s: float = 3.0) -> Any:
        """PARAM_SET; returns the echoed PARAM_VALUE."""
        self.send(M.MAVLink_param_set_message(1, 1, name.encode(), value, param_type))
        return self.wait(
            lambda m: (
                m.get_msgId() == M.MAVLINK_MSG_ID_PARAM_VALUE
                and m.param_id.split("\x00")[0] == name
            ),
            timeout_s,
            f"PARAM_VALUE {name}",
        )


def is_control_step(msg: Any) -> bool:
    """Whether `msg` is an OCTO_CONTROL_STEP (a `wait` or `keep` predicate)."""
    return bool(msg.get_msgId() == M.MAVLINK_MSG_ID_OCTO_CONTROL_STEP)


def expect(ack: Any, result: int = M.MAV_RESULT_ACCEPTED) -> None:
    """A COMMAND_ACK must carry `result`; RuntimeError naming the command otherwise."""
    if ack.result != result:
        raise RuntimeError(f"command {ack.command} answered {ack.result}")
