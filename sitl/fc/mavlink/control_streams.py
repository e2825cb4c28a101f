"""Streams of the FC's control step, each from the frame's `ControlSnapshot`: ATTITUDE_TARGET,
POSITION_TARGET_LOCAL_NED, ACTUATOR_OUTPUT_STATUS and the dialect's OCTO_CONTROL_STEP."""

from __future__ import annotations

from typing import Any

import numpy as np

from firmware_model import ROTOR_COUNT
from firmware_model.rotation import rot_to_euler, rot_to_quat

from ...link import Outgoing, mavlink
from ..topics.snapshot import ControlSnapshot
from ._fields import FLOAT32_MAX, usec

__all__ = [
    "actuator_output_status",
    "attitude_target",
    "control_step_args",
    "position_target",
    "thrust_share",
]

M = mavlink
_OUTPUT_SLOTS = 32  # ACTUATOR_OUTPUT_STATUS.actuator


def _array_slices(cls: Any, names: tuple[str, ...]) -> tuple[tuple[int, int], ...]:
    """Where each of a message's array fields `names` lies in their values laid end to end."""
    lengths = dict(zip(cls.ordered_fieldnames, cls.array_lengths, strict=True))
    ends = np.cumsum([lengths[name] for name in names]).tolist()
    return tuple(zip([0, *ends[:-1]], ends, strict=True))


_CONTROL_STEP_FIELDS = _array_slices(
    M.MAVLink_octo_control_step_message,
    (
        "q",
        "pos_ned",
        "q_sp",
        "pos_sp_ned",
        "u_d",
        "z",
        "thrust_sp",
        "tilt_sp",
        "tilt",
        "motor_thrust",
    ),
)
"""OCTO_CONTROL_STEP's arrays in the order the FC lays their values out (one tolist a step)."""


def thrust_share(snap: ControlSnapshot) -> float:
    """Collective thrust as a share of the eight motors' limit (0 with no output)."""
    if snap.output is None:
        return 0.0
    return float(np.sum(snap.output.allocation.thrust_n)) / (ROTOR_COUNT * snap.motor_limit_n)


def attitude_target(snap: ControlSnapshot, time_boot_ms: int) -> Any | None:
    """ATTITUDE_TARGET: the attitude setpoint; thrust is the collective share of the limit."""
    sp, out = snap.setpoint, snap.output
    if sp is None or out is None:
        return None
    return M.MAVLink_attitude_target_message(
        time_boot_ms,
        M.ATTITUDE_TARGET_TYPEMASK_BODY_ROLL_RATE_IGNORE
        | M.ATTITUDE_TARGET_TYPEMASK_BODY_PITCH_RATE_IGNORE
        | M.ATTITUDE_TARGET_TYPEMASK_BODY_YAW_RATE_IGNORE,
        [float(v) for v in rot_to_quat(sp.R_wb)],
        0.0,
        0.0,
        0.0,
        min(1.0, thrust_share(snap)),
    )


def position_target(snap: ControlSnapshot, time_boot_ms: int) -> Any | None:
    """POSITION_TARGET_LOCAL_NED: the position setpoint (velocity and acceleration unused)."""
    sp = snap.setpoint
    if sp is None:
        return None
    ignore = 0b110111111000  # only x, y, z and yaw are set
    return M.MAVLink_position_target_local_ned_message(
        time_boot_ms,
        M.MAV_FRAME_LOCAL_NED,
        ignore,
        *(float(v) for v in sp.pos_ned_m),
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        float(rot_to_euler(sp.R_wb)[2]),
        0.0,
    )


def actuator_output_status(snap: ControlSnapshot) -> Any:
    """ACTUATOR_OUTPUT_STATUS: the eight motor throttles (0..1), unit-major."""
    throttle = [float(v) for v in snap.throttle] + [0.0] * (_OUTPUT_SLOTS - ROTOR_COUNT)
    return M.MAVLink_actuator_output_status_message(usec(snap.time_s), 0xFF, throttle)


def control_step_args(snap: ControlSnapshot, motor_thrust_n: np.ndarray) -> Outgoing | None:
    """OCTO_CONTROL_STEP's class and arguments (estimate, setpoint, u_d, allocation and units of
    the step, and the measured motor thrusts): the step stream encodes them without building
    the message (a pymavlink object and its `pack` cost more than the fields)."""
    est, sp, out = snap.estimate, snap.setpoint, snap.output
    if est is None or sp is None or out is None:
        return None
    alloc = out.allocation
    saturated = 0
    for motor, flag in enumerate(out.motors.saturated.tolist()):
        if flag:
            saturated |= 1 << motor
    flat = np.concatenate(
        (
            est.q_wb,
            est.pos_ned_m,
            rot_to_quat(sp.R_wb),
            sp.pos_ned_m,
            out.wrench.u_d,
            alloc.Z,
            alloc.thrust_n,
            alloc.tilt_rad,
            est.unit_tilt_rad,
            motor_thrust_n,
        )
    )
    if not (flat.max() <= FLOAT32_MAX and flat.min() >= -FLOAT32_MAX):
        # A diverged or hostile state (or a NaN): clip what float32 cannot carry (clip
        # keeps NaN).
        flat = np.clip(flat, -FLOAT32_MAX, FLOAT32_MAX)
    values = flat.tolist()
    assert len(values) == _CONTROL_STEP_FIELDS[-1][1]  # each array as long as its field
    return M.MAVLink_octo_control_step_message, (
        usec(snap.time_s),
        *(values[start:end] for start, end in _CONTROL_STEP_FIELDS),
        out.alloc_time_us,
        int(alloc.flags),
        saturated,
        snap.allocator_id,
        snap.profile_phase,
    )
