"""What the FC streams: one builder per message id (when each goes out: `streams`).

Builders read the commander's `ControlSnapshot` of the last sensor frame, its arming and mode
state, and `FcStatus`; SYS_STATUS carries the drop counters `drops` describes. Integer fields
are clamped (`_fields`), so a diverged or hostile state never makes a message unpackable.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from firmware_model import ROTOR_COUNT
from firmware_model.rotation import rot_to_euler, rot_to_quat

from ...link import Outgoing, mavlink
from ..commander.battery import FcBattery
from ..commander.commander import Commander
from ..topics.status import FcStatus
from ._fields import FLOAT32_MAX, INT16, INT32, UINT16, clamped, finite, usec
from .battery_streams import battery_status, sys_status_battery
from .drops import DropWindow
from .identity import autopilot_version
from .metadata import ComponentMetadata
from .modes import base_mode_flags
from .sensor_streams import gps_raw_int, highres_imu, scaled_pressure
from .state_streams import (
    altitude,
    gps_global_origin,
    heading_deg,
    odometry,
    system_time,
    vfr_hud,
)

__all__ = ["Telemetry"]

M = mavlink
_OUTPUT_SLOTS = 32  # ACTUATOR_OUTPUT_STATUS.actuator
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


def _warning(text: str) -> Any:
    return M.MAVLink_statustext_message(M.MAV_SEVERITY_WARNING, text.encode(), 0, 0)


class Telemetry:
    """Builds the FC's outgoing messages, each from the state of the last sensor frame."""

    def __init__(
        self, commander: Commander, status: FcStatus, system_id: int, battery: FcBattery
    ) -> None:
        self.cmd = commander
        self.status = status
        self.battery = battery
        self.drops = DropWindow()
        self.metadata = ComponentMetadata(commander.param_specs())
        self.builders: dict[int, Callable[[], Any | None]] = {
            M.MAVLINK_MSG_ID_HEARTBEAT: self.heartbeat,
            M.MAVLINK_MSG_ID_SYS_STATUS: self.sys_status,
            M.MAVLINK_MSG_ID_EXTENDED_SYS_STATE: self.extended_sys_state,
            M.MAVLINK_MSG_ID_ATTITUDE: self.attitude,
            M.MAVLINK_MSG_ID_ATTITUDE_QUATERNION: self.attitude_quaternion,
            M.MAVLINK_MSG_ID_ATTITUDE_TARGET: self.attitude_target,
            M.MAVLINK_MSG_ID_LOCAL_POSITION_NED: self.local_position,
            M.MAVLINK_MSG_ID_POSITION_TARGET_LOCAL_NED: self.position_target,
            M.MAVLINK_MSG_ID_GLOBAL_POSITION_INT: self.global_position,
            M.MAVLINK_MSG_ID_GPS_RAW_INT: self.gps_raw,
            M.MAVLINK_MSG_ID_ESTIMATOR_STATUS: self.estimator_status,
            M.MAVLINK_MSG_ID_HOME_POSITION: self.home_position,
            M.MAVLINK_MSG_ID_ACTUATOR_OUTPUT_STATUS: self.actuator_output_status,
            M.MAVLINK_MSG_ID_AUTOPILOT_VERSION: lambda: autopilot_version(system_id),
            M.MAVLINK_MSG_ID_COMPONENT_METADATA: lambda: self.metadata.message(self._time_boot_ms),
            M.MAVLINK_MSG_ID_OCTO_CONTROL_STEP: self.control_step,
            M.MAVLINK_MSG_ID_VFR_HUD: self.vfr_hud,
            M.MAVLINK_MSG_ID_ALTITUDE: self.altitude,
            M.MAVLINK_MSG_ID_ODOMETRY: self.odometry,
            M.MAVLINK_MSG_ID_GPS_GLOBAL_ORIGIN: self.gps_global_origin,
            M.MAVLINK_MSG_ID_HIGHRES_IMU: self.highres_imu,
            M.MAVLINK_MSG_ID_SCALED_PRESSURE: self.scaled_pressure,
            M.MAVLINK_MSG_ID_SYSTEM_TIME: lambda: system_time(self._time_boot_ms),
            M.MAVLINK_MSG_ID_CURRENT_MODE: self.cmd.current_mode,
            M.MAVLINK_MSG_ID_MISSION_CURRENT: self.cmd.mission_current,
            M.MAVLINK_MSG_ID_BATTERY_STATUS: lambda: battery_status(
                battery.estimate, battery.warning
            ),
        }

    def drop_summary(self, wall_now: float) -> Any | None:
        """STATUSTEXT summing up the drops of the last window, when one has ended with drops."""
        summary = self.drops.tick(wall_now, self.status.dropped, self.status.received)
        return None if summary is None else _warning(summary)

    # -- builders --------------------------------------------------------------------------
    @property
    def _time_boot_ms(self) -> int:
        return int(self.cmd.snapshot.time_s * 1000.0) & 0xFFFFFFFF

    def heartbeat(self) -> Any:
        """HEARTBEAT as PX4 sends it (MAV_AUTOPILOT_PX4; see docs/mavlink.md)."""
        cmd = self.cmd
        if cmd.failsafe is not None:
            state = M.MAV_STATE_CRITICAL
        elif cmd.armed:
            state = M.MAV_STATE_ACTIVE
        else:
            state = M.MAV_STATE_STANDBY
        return M.MAVLink_heartbeat_message(
            M.MAV_TYPE_OCTOROTOR,
            M.MAV_AUTOPILOT_PX4,
            base_mode_flags(cmd.mode, cmd.armed),
            cmd.mode.custom_mode,
            state,
            3,
        )

    def sys_status(self) -> Any:
        """Sensors, the pre-arm bit MAVSDK's is_armable reads, and the drop counters."""
        battery = sys_status_battery(self.battery.estimate, self.battery.warning)
        present = _SENSORS | _CONTROL | _PREARM | battery.present
        health = _CONTROL | battery.healthy
        if self.status.sim_fresh:
            health |= _SENSORS
        if self.cmd.prearm_failure() is None or self.cmd.armed:
            health |= _PREARM
        enabled = present if self.cmd.armed else _SENSORS | _PREARM | battery.present
        status = self.status
        return M.MAVLink_sys_status_message(
            present,
            enabled,
            health,
            0,
            battery.voltage_mv,
            battery.current_ca,
            battery.remaining_pct,
            self.drops.rate_cpct,
            min(status.dropped, UINT16),
            min(status.rejected, UINT16),
            0,
            0,
            0,
        )

    def extended_sys_state(self) -> Any:
        """Landed state, from the commander's mode and landed flag."""
        cmd = self.cmd
        if not cmd.armed or (cmd.landed and cmd.mode.name != "TAKEOFF"):
            landed = M.MAV_LANDED_STATE_ON_GROUND
        elif cmd.mode.name == "TAKEOFF":
            landed = M.MAV_LANDED_STATE_TAKEOFF
        elif cmd.mode.name == "LAND":
            landed = M.MAV_LANDED_STATE_LANDING
        else:
            landed = M.MAV_LANDED_STATE_IN_AIR
        return M.MAVLink_extended_sys_state_message(M.MAV_VTOL_STATE_UNDEFINED, landed)

    def attitude(self) -> Any | None:
        """ATTITUDE (Euler ZYX)."""
        est = self.cmd.snapshot.estimate
        if est is None:
            return None
        roll, pitch, yaw = (float(v) for v in rot_to_euler(est.R_wb))
        p, q, r = (float(v) for v in est.rates_body_rps)
        return M.MAVLink_attitude_message(self._time_boot_ms, roll, pitch, yaw, p, q, r)

    def attitude_quaternion(self) -> Any | None:
        """ATTITUDE_QUATERNION."""
        est = self.cmd.snapshot.estimate
        if est is None:
            return None
        w, x, y, z = (float(v) for v in est.q_wb)
        p, q, r = (float(v) for v in est.rates_body_rps)
        return M.MAVLink_attitude_quaternion_message(
            self._time_boot_ms, w, x, y, z, p, q, r, [0.0] * 4
        )

    def _thrust_share(self) -> float:
        """Collective thrust as a share of the eight motors' limit (0 with no output)."""
        snap = self.cmd.snapshot
        if snap.output is None:
            return 0.0
        return float(np.sum(snap.output.allocation.thrust_n)) / (ROTOR_COUNT * snap.motor_limit_n)

    def attitude_target(self) -> Any | None:
        """ATTITUDE_TARGET: the attitude setpoint; thrust is the collective share of the limit."""
        snap = self.cmd.snapshot
        sp, out = snap.setpoint, snap.output
        if sp is None or out is None:
            return None
        thrust = self._thrust_share()
        return M.MAVLink_attitude_target_message(
            self._time_boot_ms,
            M.ATTITUDE_TARGET_TYPEMASK_BODY_ROLL_RATE_IGNORE
            | M.ATTITUDE_TARGET_TYPEMASK_BODY_PITCH_RATE_IGNORE
            | M.ATTITUDE_TARGET_TYPEMASK_BODY_YAW_RATE_IGNORE,
            [float(v) for v in rot_to_quat(sp.R_wb)],
            0.0,
            0.0,
            0.0,
            min(1.0, thrust),
        )

    def local_position(self) -> Any | None:
        """LOCAL_POSITION_NED."""
        est = self.cmd.snapshot.estimate
        if est is None:
            return None
        return M.MAVLink_local_position_ned_message(
            self._time_boot_ms,
            *(float(v) for v in est.pos_ned_m),
            *(float(v) for v in est.vel_ned_mps),
        )

    def position_target(self) -> Any | None:
        """POSITION_TARGET_LOCAL_NED: the position setpoint (velocity and acceleration unused)."""
        sp = self.cmd.snapshot.setpoint
        if sp is None:
            return None
        ignore = 0b110111111000  # only x, y, z and yaw are set
        return M.MAVLink_position_target_local_ned_message(
            self._time_boot_ms,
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

    def _global(self) -> tuple[float, float, float] | None:
        est, home = self.cmd.snapshot.estimate, self.status.home
        if est is None or home is None:  # the commander keeps only finite estimates
            return None
        where = home.to_global(*(float(v) for v in est.pos_ned_m))
        return where if finite(where) else None

    def global_position(self) -> Any | None:
        """GLOBAL_POSITION_INT; relative altitude is above home."""
        where = self._global()
        est = self.cmd.snapshot.estimate
        if where is None or est is None:
            return None
        lat, lon, alt = where
        vn, ve, vd = (float(v) for v in est.vel_ned_mps)
        heading = heading_deg(est)
        relative_alt_m = self.status.home_local_m[2] - float(est.pos_ned_m[2])
        return M.MAVLink_global_position_int_message(
            self._time_boot_ms,
            clamped(lat * 1e7, INT32),
            clamped(lon * 1e7, INT32),
            clamped(alt * 1000.0, INT32),
            clamped(relative_alt_m * 1000.0, INT32) if math.isfinite(relative_alt_m) else 0,
            clamped(vn * 100.0, INT16),
            clamped(ve * 100.0, INT16),
            clamped(vd * 100.0, INT16),
            round(heading * 100.0) % 36000,
        )

    def gps_raw(self) -> Any | None:
        """GPS_RAW_INT: the receiver's last fix as the simulator sent it (HIL_GPS)."""
        gps = self.status.gps
        return None if gps is None else gps_raw_int(gps)

    def highres_imu(self) -> Any | None:
        """HIGHRES_IMU: the last IMU sample (HIL_SENSOR)."""
        sensor = self.status.sensor
        return None if sensor is None else highres_imu(sensor)

    def scaled_pressure(self) -> Any | None:
        """SCALED_PRESSURE: the last barometer sample (HIL_SENSOR with the baro fields)."""
        baro = self.status.baro
        return None if baro is None else scaled_pressure(baro, self._time_boot_ms)

    def vfr_hud(self) -> Any | None:
        """VFR_HUD, once the estimate has a place on the globe (its altitude is AMSL)."""
        est, where = self.cmd.snapshot.estimate, self._global()
        if est is None or where is None:
            return None
        return vfr_hud(est, where[2], self._thrust_share())

    def altitude(self) -> Any | None:
        """ALTITUDE, once home is known."""
        est, home = self.cmd.snapshot.estimate, self.status.home
        if est is None or home is None or self._global() is None:
            return None
        return altitude(est, usec(self.cmd.snapshot.time_s), home, self.status.home_local_m[2])

    def odometry(self) -> Any | None:
        """ODOMETRY of the estimate."""
        est = self.cmd.snapshot.estimate
        return None if est is None else odometry(est, usec(self.cmd.snapshot.time_s))

    def gps_global_origin(self) -> Any | None:
        """GPS_GLOBAL_ORIGIN, once the local frame has its geodetic origin (with home)."""
        home = self.status.home
        return None if home is None else gps_global_origin(home, usec(self.cmd.snapshot.time_s))

    def estimator_status(self) -> Any | None:
        """ESTIMATOR_STATUS as PX4's EKF2 sends it: what the estimate is good for, and the
        innovation test ratios (above 1: the measurement was gated)."""
        est = self.status.estimator
        if est is None:
            return None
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

        def known(value: float) -> float:  # NaN (not yet tested) goes out as 0
            return value if math.isfinite(value) else 0.0

        return M.MAVLink_estimator_status_message(
            usec(self.cmd.snapshot.time_s),
            flags,
            known(est.gps_vel_test_ratio),
            known(est.gps_pos_test_ratio),
            known(est.baro_test_ratio),
            known(est.mag_test_ratio),
            0.0,
            0.0,
            known(est.pos_horiz_accuracy_m),
            known(est.pos_vert_accuracy_m),
        )

    def home_position(self) -> Any | None:
        """HOME_POSITION: where the run's first GPS fix was."""
        home = self.status.home
        if home is None:
            return None
        x, y, z = self.status.home_local_m
        where = home.to_global(x, y, z)
        if not finite(where, self.status.home_local_m):
            return None
        lat, lon, alt = where
        return M.MAVLink_home_position_message(
            clamped(lat * 1e7, INT32),
            clamped(lon * 1e7, INT32),
            clamped(alt * 1000.0, INT32),
            x,
            y,
            z,
            [1.0, 0.0, 0.0, 0.0],
            0.0,
            0.0,
            0.0,
            usec(self.cmd.snapshot.time_s),
        )

    def actuator_output_status(self) -> Any:
        """ACTUATOR_OUTPUT_STATUS: the eight motor throttles (0..1), unit-major."""
        snap = self.cmd.snapshot
        throttle = [float(v) for v in snap.throttle] + [0.0] * (_OUTPUT_SLOTS - ROTOR_COUNT)
        return M.MAVLink_actuator_output_status_message(usec(snap.time_s), 0xFF, throttle)

    def control_step(self) -> Any | None:
        """OCTO_CONTROL_STEP: estimate, setpoint, u_d, allocation and units of this step."""
        built = self.control_step_args()
        return None if built is None else built[0](*built[1])

    def control_step_args(self) -> Outgoing | None:
        """`control_step`'s class and arguments: the step stream encodes them without building
        the message (a pymavlink object and its `pack` cost more than the fields)."""
        snap = self.cmd.snapshot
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
                self.status.motor_thrust_n,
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
