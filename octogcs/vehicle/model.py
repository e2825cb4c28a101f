"""VehicleModel: one listener on the link that keeps the latest state and short histories."""

from __future__ import annotations

import math
import threading
import time
from collections import deque
from collections.abc import Callable
from dataclasses import replace
from typing import Any

from ..dialect import mavlink
from ._rotation import quat_to_euler, wrap_pi
from .enums import enum_label
from .modes import mode_name
from .params import ParamEncoding, ParamValue, decode_param
from .state import (
    AllocationState,
    AttitudeState,
    GlobalPosition,
    LogLine,
    PositionState,
    ProfileProgress,
    StatusState,
    VehicleSnapshot,
)
from .unit_trace import UnitTraceRecorder, unit_thrusts_n

__all__ = ["FALLBACK_HOLD_S", "KGF_N", "MAV_RESULT_CANCELLED", "PROFILE_COMMAND", "VehicleModel"]

KGF_N = 9.80665
PROFILE_COMMAND = mavlink.MAV_CMD_USER_1
"""The FC's trapezoid-profile command (see docs/gcs.md)."""
FALLBACK_HOLD_S = 0.5
"""How long the allocator shows FALLBACK after the last step that fell back: readable at 10 Hz."""

_HISTORY = 120
_LOG_LINES = 200
_HISTORY_KEYS = ("roll", "pitch", "yaw", "roll_err", "pitch_err", "yaw_err", "x", "y", "z")
_ATTITUDE_IGNORE = mavlink.ATTITUDE_TARGET_TYPEMASK_ATTITUDE_IGNORE
MAV_RESULT_CANCELLED = 6  # common.xml's value; this pymavlink's common.xml predates it
_RESULTS = {
    mavlink.MAV_RESULT_ACCEPTED: "accepted",
    mavlink.MAV_RESULT_IN_PROGRESS: "in_progress",
    mavlink.MAV_RESULT_DENIED: "denied",
    MAV_RESULT_CANCELLED: "cancelled",
}


class VehicleModel:
    """Feed it every message (`on_message`); read it from any thread with `snapshot()`."""

    def __init__(self, clock: Callable[[], float] = time.monotonic) -> None:
        self._clock = clock
        self._lock = threading.Lock()
        self.status = StatusState()
        self.attitude = AttitudeState()
        self.position = PositionState()
        self.global_position: GlobalPosition | None = None
        self.allocation = AllocationState()
        self.profile = ProfileProgress()
        self.params: dict[str, ParamValue] = {}
        self.param_count: int | None = None
        self._log: deque[LogLine] = deque(maxlen=_LOG_LINES)
        self._history = {key: deque[float](maxlen=_HISTORY) for key in _HISTORY_KEYS}
        self._units = UnitTraceRecorder()
        self._target: tuple[int, int] | None = None
        self._last_fallback_s: float | None = None
        self._handlers: dict[int, Callable[[Any], None]] = {
            mavlink.MAVLINK_MSG_ID_HEARTBEAT: self._heartbeat,
            mavlink.MAVLINK_MSG_ID_SYS_STATUS: self._sys_status,
            mavlink.MAVLINK_MSG_ID_EXTENDED_SYS_STATE: self._extended_sys_state,
            mavlink.MAVLINK_MSG_ID_ATTITUDE: self._attitude,
            mavlink.MAVLINK_MSG_ID_ATTITUDE_TARGET: self._attitude_target,
            mavlink.MAVLINK_MSG_ID_LOCAL_POSITION_NED: self._local_position,
            mavlink.MAVLINK_MSG_ID_POSITION_TARGET_LOCAL_NED: self._position_target,
            mavlink.MAVLINK_MSG_ID_GLOBAL_POSITION_INT: self._global_position,
            mavlink.MAVLINK_MSG_ID_ACTUATOR_OUTPUT_STATUS: self._actuator_output,
            mavlink.MAVLINK_MSG_ID_OCTO_CONTROL_STEP: self._control_step,
            mavlink.MAVLINK_MSG_ID_STATUSTEXT: self._statustext,
            mavlink.MAVLINK_MSG_ID_COMMAND_ACK: self._command_ack,
            mavlink.MAVLINK_MSG_ID_PARAM_VALUE: self._param_value,
        }

    @property
    def param_encoding(self) -> ParamEncoding:
        """Byte-wise for PX4-style autopilots, C cast for ArduPilot."""
        if self.status.autopilot == mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA:
            return ParamEncoding.C_CAST
        return ParamEncoding.BYTEWISE

    @property
    def motor_limit_n(self) -> float | None:
        """The per-motor thrust cap, from the FC parameter MOT_CAP_KGF when known."""
        cap = self.params.get("MOT_CAP_KGF")
        return None if cap is None else cap.value * KGF_N

    def on_message(self, msg: Any, _time_ns: int = 0) -> None:
        """Update from one message (a Link listener)."""
        handler = self._handlers.get(msg.get_msgId())
        if handler is None:
            return
        if msg.get_msgId() != mavlink.MAVLINK_MSG_ID_HEARTBEAT and not self._from_target(msg):
            return
        with self._lock:
            handler(msg)

    def snapshot(self) -> VehicleSnapshot:
        """A consistent copy of the state."""
        with self._lock:
            return VehicleSnapshot(
                status=self.status,
                attitude=self.attitude,
                position=self.position,
                global_position=self.global_position,
                allocation=self.allocation,
                profile=self.profile,
                motor_limit_n=self.motor_limit_n,
                log=tuple(self._log),
                history={key: tuple(values) for key, values in self._history.items()},
                unit_trace=self._units.snapshot(),
            )

    def log_lines_since(self, time_s: float) -> list[LogLine]:
        """STATUSTEXT lines received at or after `time_s` (the model's clock)."""
        with self._lock:
            return [line for line in self._log if line.time_s >= time_s]

    def now(self) -> float:
        """The model's clock (monotonic seconds)."""
        return self._clock()

    # -- handlers (called with the lock held) ----------------------------------------------
    def _from_target(self, msg: Any) -> bool:
        return self._target is None or msg.get_srcSystem() == self._target[0]

    def _heartbeat(self, msg: Any) -> None:
        if msg.type == mavlink.MAV_TYPE_GCS or msg.autopilot == mavlink.MAV_AUTOPILOT_INVALID:
            return
        if self._target is None:
            self._target = (msg.get_srcSystem(), msg.get_srcComponent())
        if (msg.get_srcSystem(), msg.get_srcComponent()) != self._target:
            return
        self.status = replace(
            self.status,
            system_id=msg.get_srcSystem(),
            mode=mode_name(msg.custom_mode),
            armed=bool(msg.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED),
            system_status=enum_label("MAV_STATE", msg.system_status),
            autopilot=msg.autopilot,
        )

    def _sys_status(self, msg: Any) -> None:
        prearm = mavlink.MAV_SYS_STATUS_PREARM_CHECK
        ok = bool(msg.onboard_control_sensors_health & prearm)
        known = bool(msg.onboard_control_sensors_present & prearm)
        volts = msg.voltage_battery / 1000.0 if msg.voltage_battery != 0xFFFF else None
        self.status = replace(self.status, prearm_ok=ok if known else None, battery_v=volts)

    def _extended_sys_state(self, msg: Any) -> None:
        landed = enum_label("MAV_LANDED_STATE", msg.landed_state)
        self.status = replace(self.status, landed=landed)

    def _attitude(self, msg: Any) -> None:
        att = replace(self.attitude, roll_rad=msg.roll, pitch_rad=msg.pitch, yaw_rad=msg.yaw)
        self.attitude = att
        for axis, value, sp in (
            ("roll", att.roll_rad, att.roll_sp_rad),
            ("pitch", att.pitch_rad, att.pitch_sp_rad),
            ("yaw", att.yaw_rad, att.yaw_sp_rad),
        ):
            self._history[axis].append(math.degrees(value))
            error = 0.0 if sp is None else math.degrees(wrap_pi(sp - value))
            self._history[f"{axis}_err"].append(error)

    def _attitude_target(self, msg: Any) -> None:
        if msg.type_mask & _ATTITUDE_IGNORE:
            return
        roll, pitch, yaw = quat_to_euler(msg.q)
        self.attitude = replace(self.attitude, roll_sp_rad=roll, pitch_sp_rad=pitch, yaw_sp_rad=yaw)

    def _local_position(self, msg: Any) -> None:
        pos = (msg.x, msg.y, msg.z)
        self.position = replace(self.position, pos_ned_m=pos, vel_ned_mps=(msg.vx, msg.vy, msg.vz))
        for key, value in zip(("x", "y", "z"), pos, strict=True):
            self._history[key].append(value)

    def _position_target(self, msg: Any) -> None:
        self.position = replace(self.position, pos_sp_ned_m=(msg.x, msg.y, msg.z))

    def _global_position(self, msg: Any) -> None:
        self.global_position = GlobalPosition(
            msg.lat / 1e7, msg.lon / 1e7, msg.alt / 1000.0, msg.relative_alt / 1000.0
        )

    def _actuator_output(self, msg: Any) -> None:
        count = bin(msg.active).count("1") if msg.active else 8
        self.allocation = replace(self.allocation, throttle=tuple(msg.actuator[:count]))

    def _control_step(self, msg: Any) -> None:
        limit = self.motor_limit_n
        saturated = tuple(bool(msg.motor_saturated >> motor & 1) for motor in range(8))
        if limit is not None:
            saturated = tuple(
                flag or thrust >= limit * 0.999
                for flag, thrust in zip(saturated, msg.motor_thrust, strict=True)
            )
        phase = msg.profile_phase
        now = self._clock()
        if msg.flags & mavlink.OCTO_ALLOCATION_FALLBACK:
            self._last_fallback_s = now
        recent = self._last_fallback_s is not None and now - self._last_fallback_s < FALLBACK_HOLD_S
        self._units.add(now, unit_thrusts_n(msg.motor_thrust), msg.tilt)
        self.allocation = replace(
            self.allocation,
            allocator=enum_label("OCTO_ALLOCATOR", msg.allocator),
            alloc_time_us=msg.alloc_time,
            motor_thrust_n=tuple(msg.motor_thrust),
            motor_saturated=saturated,
            tilt_sp_rad=tuple(msg.tilt_sp),
            tilt_rad=tuple(msg.tilt),
            flags=msg.flags,
            fallback_active=recent,
            profile_phase=None
            if phase == mavlink.OCTO_PROFILE_NONE
            else enum_label("OCTO_PROFILE_PHASE", phase, "OCTO_PROFILE_"),
        )

    def _statustext(self, msg: Any) -> None:
        self._log.append(LogLine(self._clock(), msg.severity, msg.text))

    def _command_ack(self, msg: Any) -> None:
        if msg.command != PROFILE_COMMAND:
            return
        result = _RESULTS.get(msg.result, "failed")
        progress = msg.progress if msg.result == mavlink.MAV_RESULT_IN_PROGRESS else 100
        if msg.result != mavlink.MAV_RESULT_ACCEPTED and result != "in_progress":
            progress = self.profile.progress_pct
        self.profile = ProfileProgress(progress_pct=min(int(progress), 100), result=result)

    def _param_value(self, msg: Any) -> None:
        value = decode_param(msg.param_value, msg.param_type, self.param_encoding)
        self.params[msg.param_id] = ParamValue(msg.param_id, value, msg.param_type, msg.param_index)
        self.param_count = msg.param_count
        if msg.param_id == "CA_METHOD":
            name = enum_label("OCTO_ALLOCATOR", int(value))
            self.allocation = replace(self.allocation, allocator=name)
