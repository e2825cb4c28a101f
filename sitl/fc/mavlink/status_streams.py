"""Streams of the FC's state and health: HEARTBEAT, SYS_STATUS, EXTENDED_SYS_STATE and
ESTIMATOR_STATUS, each from the records it reports."""

from __future__ import annotations

import math
from typing import Any

from firmware_model import EstimatorStatus

from ...link import mavlink
from ..topics.modes import FlightMode
from ..topics.status import FcStatus
from ._fields import UINT16
from .battery_streams import SysStatusBattery
from .modes import base_mode_flags

__all__ = ["estimator_status", "extended_sys_state", "heartbeat", "sys_status"]

M = mavlink
_SENSORS = (
    M.MAV_SYS_STATUS_SENSOR_3D_GYRO
    | M.MAV_SYS_STATUS_SENSOR_3D_ACCEL
    | M.MAV_SYS_STATUS_SENSOR_3D_MAG
    | M.MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE
    | M.MAV_SYS_STATUS_SENSOR_GPS
    | M.MAV_SYS_STATUS_AHRS
)
_CONTROL = (
    M.MAV_SYS_STATUS_SENSOR_ANGULAR_RATE_CONTROL
    | M.MAV_SYS_STATUS_SENSOR_ATTITUDE_STABILIZATION
    | M.MAV_SYS_STATUS_SENSOR_YAW_POSITION
    | M.MAV_SYS_STATUS_SENSOR_Z_ALTITUDE_CONTROL
    | M.MAV_SYS_STATUS_SENSOR_XY_POSITION_CONTROL
    | M.MAV_SYS_STATUS_SENSOR_MOTOR_OUTPUTS
)
_PREARM = M.MAV_SYS_STATUS_PREARM_CHECK


def heartbeat(mode: FlightMode, armed: bool, failsafe: str | None) -> Any:
    """HEARTBEAT as PX4 sends it (MAV_AUTOPILOT_PX4; see docs/mavlink.md)."""
    if failsafe is not None:
        state = M.MAV_STATE_CRITICAL
    elif armed:
        state = M.MAV_STATE_ACTIVE
    else:
        state = M.MAV_STATE_STANDBY
    return M.MAVLink_heartbeat_message(
        M.MAV_TYPE_OCTOROTOR,
        M.MAV_AUTOPILOT_PX4,
        base_mode_flags(mode, armed),
        mode.custom_mode,
        state,
        3,
    )


def sys_status(
    status: FcStatus, battery: SysStatusBattery, armable: bool, armed: bool, drop_cpct: int
) -> Any:
    """Sensors, the pre-arm bit MAVSDK's is_armable reads (`armable`: the checks pass, or
    armed), the battery and the drop counters (`drop_cpct`: the window's drop rate)."""
    present = _SENSORS | _CONTROL | _PREARM | battery.present
    health = _CONTROL | battery.healthy
    if status.sim_fresh:
        health |= _SENSORS
    if armable:
        health |= _PREARM
    enabled = present if armed else _SENSORS | _PREARM | battery.present
    return M.MAVLink_sys_status_message(
        present,
        enabled,
        health,
        0,
        battery.voltage_mv,
        battery.current_ca,
        battery.remaining_pct,
        drop_cpct,
        min(status.dropped, UINT16),
        min(status.rejected, UINT16),
        0,
        0,
        0,
    )


def extended_sys_state(mode: FlightMode, armed: bool, landed: bool) -> Any:
    """Landed state, from the mode and the landed flag."""
    if not armed or (landed and mode is not FlightMode.TAKEOFF):
        state = M.MAV_LANDED_STATE_ON_GROUND
    elif mode is FlightMode.TAKEOFF:
        state = M.MAV_LANDED_STATE_TAKEOFF
    elif mode is FlightMode.LAND:
        state = M.MAV_LANDED_STATE_LANDING
    else:
        state = M.MAV_LANDED_STATE_IN_AIR
    return M.MAVLink_extended_sys_state_message(M.MAV_VTOL_STATE_UNDEFINED, state)


def _known(value: float) -> float:
    """A test ratio or accuracy; NaN (not yet tested) goes out as 0."""
    return value if math.isfinite(value) else 0.0


def estimator_status(est: EstimatorStatus, time_us: int) -> Any:
    """ESTIMATOR_STATUS as PX4's EKF2 sends it: what the estimate is good for, and the
    innovation test ratios (above 1: the measurement was gated)."""
    flags = 0
    if est.aligned:
        flags |= M.ESTIMATOR_ATTITUDE | M.ESTIMATOR_VELOCITY_HORIZ | M.ESTIMATOR_VELOCITY_VERT
        flags |= M.ESTIMATOR_POS_VERT_ABS
        if est.gps_fusion_age_s < math.inf:
            flags |= M.ESTIMATOR_POS_HORIZ_REL | M.ESTIMATOR_POS_HORIZ_ABS
    if est.dead_reckoning:
        flags |= M.ESTIMATOR_PRED_POS_HORIZ_REL | M.ESTIMATOR_PRED_POS_HORIZ_ABS
    if est.gps_pos_test_ratio > 1.0:
        flags |= M.ESTIMATOR_GPS_GLITCH
    return M.MAVLink_estimator_status_message(
        time_us,
        flags,
        _known(est.gps_vel_test_ratio),
        _known(est.gps_pos_test_ratio),
        _known(est.baro_test_ratio),
        _known(est.mag_test_ratio),
        0.0,
        0.0,
        _known(est.pos_horiz_accuracy_m),
        _known(est.pos_vert_accuracy_m),
    )
