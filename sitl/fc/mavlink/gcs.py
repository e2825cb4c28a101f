"""Messages from ground stations and offboard APIs: parameters, commands, missions, setpoints.

Hostile input never stops the FC: a message for another system is ignored, one with unusable
content is dropped and counted (FcStatus.rejected), a request is refused with a reason. Notes
about dropped messages are rate-limited (one per kind per NOTE_S); telemetry's periodic drop
summary covers the rest, so a flood of bad messages is never answered by a flood of text.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from ...link import mavlink
from ..commander.commander import Commander
from ..params import ParamStore
from .commands import handle_command
from .ftp import FtpServer
from .links import Origin
from .mission_transfer import MissionTransfer
from .param_protocol import ParamProtocol
from .telemetry import Telemetry

__all__ = ["GcsHandler"]

M = mavlink
_FTP_PAYLOAD_BYTES = 251
_POSITION_IGNORED = 0b111  # x, y, z ignore bits of SET_POSITION_TARGET_LOCAL_NED
_YAW_IGNORED = 1 << 10
_STATUSTEXT_BYTES = 50
NOTE_S = 10.0  # at most one STATUSTEXT per kind of dropped message in this much wall time
_MAX_TARGET_M = 10_000.0  # no offboard position target is farther from home than this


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
            M.MAVLINK_MSG_ID_COMMAND_LONG: self._command_long,
            M.MAVLINK_MSG_ID_COMMAND_INT: self._command_int,
            M.MAVLINK_MSG_ID_SET_MODE: self._set_mode,
            M.MAVLINK_MSG_ID_MANUAL_CONTROL: self._manual_control,
            M.MAVLINK_MSG_ID_TIMESYNC: self._timesync,
            M.MAVLINK_MSG_ID_PING: self._ping,
            M.MAVLINK_MSG_ID_SET_ATTITUDE_TARGET: self._attitude_target,
            M.MAVLINK_MSG_ID_SET_POSITION_TARGET_LOCAL_NED: self._position_target,
            M.MAVLINK_MSG_ID_FILE_TRANSFER_PROTOCOL: self._ftp,
            **ParamProtocol(commander, params, self.say, self._drop, self._broadcast).handlers(),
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

    # -- commands -----------------------------------------------------------------------
    def _command_long(self, msg: Any, wall: float, origin: Origin) -> None:
        params = [
            msg.param1,
            msg.param2,
            msg.param3,
            msg.param4,
            msg.param5,
            msg.param6,
            msg.param7,
        ]
        self._command(msg.command, params, wall, origin)

    def _command_int(self, msg: Any, wall: float, origin: Origin) -> None:
        params = [msg.param1, msg.param2, msg.param3, msg.param4, msg.x, msg.y, msg.z]
        self._command(msg.command, [float(p) for p in params], wall, origin, msg.frame)

    def _command(
        self,
        command: int,
        params: list[float],
        wall: float,
        origin: Origin,
        frame: int | None = None,
    ) -> None:
        result = handle_command(self.cmd, command, params, wall, self.tel, origin.streams, frame)
        self.ack(command, result.result)
        if result.reason is not None:
            self.say(M.MAV_SEVERITY_WARNING, result.reason)
        for reply in result.reply:
            origin.send(reply)

    def _set_mode(self, msg: Any, wall: float, origin: Origin) -> None:
        """SET_MODE as PX4's receiver takes it: the DO_SET_MODE it stands for, decoded there;
        SET_MODE has no ACK, so a refusal is only said. Its custom mode is always read."""
        main, sub = (msg.custom_mode >> 16) & 0xFF, (msg.custom_mode >> 24) & 0xFF
        base = msg.base_mode | M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
        params = [float(base), float(main), float(sub), *[math.nan] * 4]
        result = handle_command(
            self.cmd, M.MAV_CMD_DO_SET_MODE, params, wall, self.tel, origin.streams
        )
        if result.reason is not None:
            self.say(M.MAV_SEVERITY_WARNING, f"Mode change refused: {result.reason}")

    def _manual_control(self, msg: Any, wall: float, origin: Origin) -> None:
        """MANUAL_CONTROL for this vehicle (a joystick, QGC's virtual one, MAVSDK)."""
        if msg.target not in (0, self.system_id):
            return
        self.cmd.manual_control(msg.x, msg.y, msg.z, msg.r, wall)

    # -- offboard setpoints ------------------------------------------------------------------
    def _attitude_target(self, msg: Any, wall: float, origin: Origin) -> None:
        q = np.array(msg.q, dtype=float)
        if not np.all(np.isfinite(q)) or not 0.5 <= np.linalg.norm(q) <= 2.0:
            self._drop(msg, wall, "attitude quaternion not finite or far from unit length")
            return
        self.cmd.offboard_attitude(q, wall)

    def _position_target(self, msg: Any, wall: float, origin: Origin) -> None:
        if msg.coordinate_frame != M.MAV_FRAME_LOCAL_NED or msg.type_mask & _POSITION_IGNORED:
            self._drop(msg, wall, "position targets: LOCAL_NED x, y, z only")
            return
        pos = np.array([msg.x, msg.y, msg.z], dtype=float)
        if not np.all(np.isfinite(pos)) or np.max(np.abs(pos)) > _MAX_TARGET_M:
            self._drop(msg, wall, f"position not finite or beyond {_MAX_TARGET_M:g} m")
            return
        yaw = None if msg.type_mask & _YAW_IGNORED or not math.isfinite(msg.yaw) else msg.yaw
        self.cmd.offboard_position(pos, yaw, wall)
