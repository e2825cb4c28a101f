"""Messages from ground stations and offboard APIs, each handed to the part that answers it
(parameters, commands, missions, offboard setpoints and sticks); the link's own (HEARTBEAT,
PING, TIMESYNC, FTP) answered here, with STATUSTEXT and COMMAND_ACK for all of them.

Hostile input never stops the FC: a message for another system is ignored, one with unusable
content is dropped and counted (FcStatus.rejected), a request is refused with a reason. Notes
about dropped messages are rate-limited (one per kind per NOTE_S); telemetry's periodic drop
summary covers the rest, so a flood of bad messages is never answered by a flood of text.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from ...link import mavlink
from ..commander.commander import Commander
from ..params import ParamStore
from .command_receiver import CommandReceiver
from .ftp import FtpServer
from .links import Origin
from .mission_transfer import MissionTransfer
from .param_protocol import ParamProtocol
from .setpoint_input import SetpointInput
from .telemetry import Telemetry

__all__ = ["GcsHandler"]

M = mavlink
_FTP_PAYLOAD_BYTES = 251
_STATUSTEXT_BYTES = 50
NOTE_S = 10.0  # at most one STATUSTEXT per kind of dropped message in this much wall time


class GcsHandler:
    """Answers one GCS message at a time, on the link it came on (`Origin`); `send` broadcasts
    on every GCS link (STATUSTEXT, COMMAND_ACK and a changed parameter's value, as PX4 does)."""

    def __init__(
        self,
        commander: Commander,
        params: ParamStore,
        telemetry: Telemetry,
        send: Callable[[Any], None],
        system_id: int,
    ) -> None:
        self.cmd = commander
        self.params = params
        self.tel = telemetry
        self.send = send
        self.system_id = system_id
        self.last_heard_wall: float | None = None
        self._text_id = 0
        self._noted_wall: dict[str, float] = {}
        self.ftp = FtpServer(telemetry.metadata.files)
        self.dispatch: dict[int, Callable[[Any, float, Origin], None]] = {
            M.MAVLINK_MSG_ID_HEARTBEAT: self._heartbeat,
            M.MAVLINK_MSG_ID_TIMESYNC: self._timesync,
            M.MAVLINK_MSG_ID_PING: self._ping,
            M.MAVLINK_MSG_ID_FILE_TRANSFER_PROTOCOL: self._ftp,
            **ParamProtocol(commander, params, self.say, self._drop, self._broadcast).handlers(),
            **CommandReceiver(commander, telemetry, self.say, self.ack).handlers(),
            **SetpointInput(commander, system_id, self._drop).handlers(),
            **MissionTransfer(commander, self.say, self._drop).handlers(),
        }

    @property
    def rejected(self) -> int:
        """Well-framed messages dropped for their content, since start."""
        return self.tel.status.rejected

    def handle(self, msg: Any, wall: float, origin: Origin) -> None:
        """Handle one message addressed to us (or broadcast) that came on `origin`; others are
        ignored, unanswered."""
        self.tel.status.received += 1
        target = getattr(msg, "target_system", 0)
        if target not in (0, self.system_id):
            return
        msg_id = msg.get_msgId()
        if msg_id == M.MAVLINK_MSG_ID_UNKNOWN:
            # An id outside the dialect: its CRC cannot even be checked, so it is noise to us.
            self._drop(msg, wall, "message id not in this FC's dialect")
            return
        handler = self.dispatch.get(msg_id)
        if handler is None:
            return
        try:
            handler(msg, wall, origin)
        except (ValueError, TypeError, OverflowError, IndexError, UnicodeError) as exc:
            # A well-framed message with unusable content: dropped and counted, never fatal.
            self._drop(msg, wall, str(exc))

    def _drop(self, msg: Any, wall: float, why: str) -> None:
        """Count a message dropped for its content; say why, once per kind per NOTE_S."""
        self.tel.status.rejected += 1
        kind = "UNKNOWN" if msg.get_msgId() == M.MAVLINK_MSG_ID_UNKNOWN else msg.get_type()
        last = self._noted_wall.get(kind)
        if last is None or wall - last >= NOTE_S:
            self._noted_wall[kind] = wall
            self.say(M.MAV_SEVERITY_WARNING, f"Dropped bad {kind}: {why}")

    def say(self, severity: int, text: str) -> None:
        """STATUSTEXT; longer than 50 bytes, in MAVLink 2 chunks sharing one id."""
        data = text.encode()
        if len(data) <= _STATUSTEXT_BYTES:
            self.send(M.MAVLink_statustext_message(severity, data, 0, 0))
            return
        self._text_id = self._text_id % 65535 + 1
        chunks = [data[i : i + _STATUSTEXT_BYTES] for i in range(0, len(data), _STATUSTEXT_BYTES)]
        for seq, chunk in enumerate(chunks):
            self.send(M.MAVLink_statustext_message(severity, chunk, self._text_id, seq))

    def _broadcast(self, msg: Any) -> None:
        """On every GCS link, through `send` as it is now (a harness may replace it)."""
        self.send(msg)

    def ack(self, command: int, result: int, progress: int = 0) -> None:
        """COMMAND_ACK."""
        self.send(M.MAVLink_command_ack_message(command, result, progress, 0, 0, 0))

    # -- link --------------------------------------------------------------------------
    def _heartbeat(self, msg: Any, wall: float, origin: Origin) -> None:
        if msg.type == M.MAV_TYPE_GCS:
            self.last_heard_wall = wall

    def _ping(self, msg: Any, wall: float, origin: Origin) -> None:
        """A PING request (target 0/0) is answered as PX4 does: same time and seq, addressed
        to the sender; a PING addressed to us would be a reply, and we send no requests."""
        if msg.target_system == 0 and msg.target_component == 0:
            origin.send(
                M.MAVLink_ping_message(
                    msg.time_usec, msg.seq, msg.get_srcSystem(), msg.get_srcComponent()
                )
            )

    def _timesync(self, msg: Any, wall: float, origin: Origin) -> None:
        if msg.tc1 == 0:
            origin.send(M.MAVLink_timesync_message(time.monotonic_ns(), msg.ts1))

    def _ftp(self, msg: Any, wall: float, origin: Origin) -> None:
        """MAVLink FTP, read-only: the component metadata files (sitl/fc/ftp.py)."""
        for reply in self.ftp.handle(bytes(msg.payload)):
            payload = list(reply.ljust(_FTP_PAYLOAD_BYTES, b"\0"))
            origin.send(
                M.MAVLink_file_transfer_protocol_message(
                    0, msg.get_srcSystem(), msg.get_srcComponent(), payload
                )
            )
