"""What the FC parses and sends on the simulator link: the frame's messages it decodes fast,
its HIL_ACTUATOR_CONTROLS reply (shared with the bench's lockstep floor), and the injected
failures it forwards."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from firmware_model import ROTOR_COUNT

from ...link import Codec, mavlink
from ..topics.failures import FailureOrder

__all__ = ["SIM_MESSAGES", "actuator_reply", "failure_command"]

M = mavlink
SIM_MESSAGES = (
    M.MAVLINK_MSG_ID_HIL_SENSOR,
    M.MAVLINK_MSG_ID_HIL_STATE_QUATERNION,
    M.MAVLINK_MSG_ID_OCTO_UNIT_STATE,
    M.MAVLINK_MSG_ID_OCTO_UNIT_SENSOR,
    M.MAVLINK_MSG_ID_HIL_GPS,
)
"""A lockstep frame's messages, decoded into plain records (link/_fast.py)."""
_LOCKSTEP = 1  # HIL_ACTUATOR_CONTROLS.flags: lockstep
_UNUSED_SLOTS = [0.0] * (16 - ROTOR_COUNT)  # HIL_ACTUATOR_CONTROLS.controls has 16


def actuator_reply(codec: Codec, time_us: int, throttle: Sequence[float], armed: bool) -> bytes:
    """The reply to the frame at `time_us`: the eight throttles, armed or not, lockstep."""
    mode = M.MAV_MODE_FLAG_SAFETY_ARMED if armed else 0
    return codec.encode(
        M.MAVLink_hil_actuator_controls_message,
        (time_us, [*throttle, *_UNUSED_SLOTS], mode, _LOCKSTEP),
    )


def failure_command(order: FailureOrder) -> Any:
    """MAV_CMD_INJECT_FAILURE for the simulator: the unit, off or OK, and which of it."""
    kind = M.FAILURE_TYPE_OFF if order.failed else M.FAILURE_TYPE_OK
    return M.MAVLink_command_long_message(
        0, 0, M.MAV_CMD_INJECT_FAILURE, 0, order.unit, kind, order.instance, 0, 0, 0, 0
    )
