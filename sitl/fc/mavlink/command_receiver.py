"""COMMAND_LONG, COMMAND_INT and SET_MODE as they come in: each run through `handle_command`,
ACKed (but SET_MODE, which has no ACK), a refusal said, any reply sent on the link that asked."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from ...link import mavlink
from ..commander.commander import Commander
from .commands import handle_command
from .links import Origin
from .telemetry import Telemetry

__all__ = ["CommandReceiver"]

M = mavlink


class CommandReceiver:
    """Turns command messages into `handle_command` calls; `say` sends a STATUSTEXT and `ack`
    a COMMAND_ACK on every GCS link."""

    def __init__(
        self,
        commander: Commander,
        telemetry: Telemetry,
        say: Callable[[int, str], None],
        ack: Callable[[int, int], None],
    ) -> None:
        self.cmd = commander
        self.tel = telemetry
        self.say = say
        self.ack = ack

    def handlers(self) -> dict[int, Callable[[Any, float, Origin], None]]:
        """The message ids this answers, with their handlers."""
        return {
            M.MAVLINK_MSG_ID_COMMAND_LONG: self._command_long,
            M.MAVLINK_MSG_ID_COMMAND_INT: self._command_int,
            M.MAVLINK_MSG_ID_SET_MODE: self._set_mode,
        }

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
