"""Offboard setpoints and sticks as they come in: SET_POSITION_TARGET_LOCAL_NED,
SET_ATTITUDE_TARGET and MANUAL_CONTROL, checked and handed to the commander; unusable ones are
dropped and counted."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from ...link import mavlink
from ..commander.commander import Commander
from .links import Origin

__all__ = ["SetpointInput"]

M = mavlink
_POSITION_IGNORED = 0b111  # x, y, z ignore bits of SET_POSITION_TARGET_LOCAL_NED
_YAW_IGNORED = 1 << 10
_MAX_TARGET_M = 10_000.0  # no offboard position target is farther from home than this


class SetpointInput:
    """Answers the setpoint and stick messages of one FC (`system_id`); `drop` counts a message
    dropped for its content (with why)."""

    def __init__(
        self, commander: Commander, system_id: int, drop: Callable[[Any, float, str], None]
    ) -> None:
        self.cmd = commander
        self.system_id = system_id
        self._drop = drop

    def handlers(self) -> dict[int, Callable[[Any, float, Origin], None]]:
        """The message ids this answers, with their handlers."""
        return {
            M.MAVLINK_MSG_ID_MANUAL_CONTROL: self._manual_control,
            M.MAVLINK_MSG_ID_SET_ATTITUDE_TARGET: self._attitude_target,
            M.MAVLINK_MSG_ID_SET_POSITION_TARGET_LOCAL_NED: self._position_target,
        }

    def _manual_control(self, msg: Any, wall: float, origin: Origin) -> None:
        """MANUAL_CONTROL for this vehicle (a joystick, QGC's virtual one, MAVSDK)."""
        if msg.target not in (0, self.system_id):
            return
        self.cmd.manual_control(msg.x, msg.y, msg.z, msg.r, wall)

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
