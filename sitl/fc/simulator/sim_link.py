"""What the FC parses and sends on the simulator link: the frame's messages it decodes fast,
and its HIL_ACTUATOR_CONTROLS reply (shared with the bench's lockstep floor)."""

from __future__ import annotations

from collections.abc import Sequence

from firmware_model import ROTOR_COUNT

from ...link import Codec, mavlink

__all__ = ["SIM_MESSAGES", "actuator_reply"]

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
