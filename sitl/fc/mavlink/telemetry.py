"""What the FC streams: one builder per message id (when each goes out: `streams`).

Every builder is a method that picks the records its message reports (the commander's
`ControlSnapshot` of the last sensor frame, its arming and mode state, `FcStatus`, the
battery) and hands them to a pure function of the `*_streams` modules, which builds the
message. Integer fields are clamped (`_fields`), so a diverged or hostile state never makes a
message unpackable; SYS_STATUS carries the drop counters `drops` describes.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ...link import Outgoing, mavlink
from ..commander.battery import FcBattery
from ..commander.commander import Commander
from ..topics.status import FcStatus
from . import control_streams, progress_streams, sensor_streams, state_streams, status_streams
from ._fields import finite, usec
from .battery_streams import battery_status, sys_status_battery
from .drops import DropWindow
from .identity import autopilot_version
from .metadata import ComponentMetadata

__all__ = ["Telemetry"]

M = mavlink


def _warning(text: str) -> Any:
    return M.MAVLink_statustext_message(M.MAV_SEVERITY_WARNING, text.encode(), 0, 0)


class Telemetry:
    """Builds the FC's outgoing messages, each from the state of the last sensor frame."""

    def __init__(
        self, commander: Commander, status: FcStatus, system_id: int, battery: FcBattery
    ) -> None:
        self.cmd = commander
        self.status = status
        self.system_id = system_id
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
            M.MAVLINK_MSG_ID_AUTOPILOT_VERSION: self.autopilot_version,
            M.MAVLINK_MSG_ID_COMPONENT_METADATA: self.component_metadata,
            M.MAVLINK_MSG_ID_OCTO_CONTROL_STEP: self.control_step,
            M.MAVLINK_MSG_ID_VFR_HUD: self.vfr_hud,
            M.MAVLINK_MSG_ID_ALTITUDE: self.altitude,
            M.MAVLINK_MSG_ID_ODOMETRY: self.odometry,
            M.MAVLINK_MSG_ID_GPS_GLOBAL_ORIGIN: self.gps_global_origin,
            M.MAVLINK_MSG_ID_HIGHRES_IMU: self.highres_imu,
            M.MAVLINK_MSG_ID_SCALED_PRESSURE: self.scaled_pressure,
            M.MAVLINK_MSG_ID_SYSTEM_TIME: self.system_time,
            M.MAVLINK_MSG_ID_CURRENT_MODE: self.current_mode,
            M.MAVLINK_MSG_ID_MISSION_CURRENT: self.mission_current,
            M.MAVLINK_MSG_ID_BATTERY_STATUS: self.battery_status,
        }

    def drop_summary(self, wall_now: float) -> Any | None:
        """STATUSTEXT summing up the drops of the last window, when one has ended with drops."""
        summary = self.drops.tick(wall_now, self.status.dropped, self.status.received)
        return None if summary is None else _warning(summary)

    @property
    def _time_boot_ms(self) -> int:
        return int(self.cmd.snapshot.time_s * 1000.0) & 0xFFFFFFFF

    @property
    def _time_us(self) -> int:
        return usec(self.cmd.snapshot.time_s)

    def _global(self) -> tuple[float, float, float] | None:
        """Latitude, longitude and AMSL altitude of the estimate (None: no home, not finite)."""
        est, home = self.cmd.snapshot.estimate, self.cmd.home()
        if est is None or home is None:  # the commander keeps only finite estimates
            return None
        where = home.origin.to_global(*(float(v) for v in est.pos_ned_m))
        return where if finite(where) else None

    # -- state and health ------------------------------------------------------------------
    def heartbeat(self) -> Any:
        """HEARTBEAT of the commander's mode, arming and failsafe."""
        cmd = self.cmd
        return status_streams.heartbeat(cmd.mode, cmd.armed, cmd.failsafe)

    def sys_status(self) -> Any:
        """SYS_STATUS: sensors, pre-arm, battery and drops."""
        cmd = self.cmd
        battery = sys_status_battery(self.battery.estimate, self.battery.warning)
        armable = cmd.prearm_failure() is None or cmd.armed
        return status_streams.sys_status(
            self.status, battery, armable, cmd.armed, self.drops.rate_cpct
        )

    def extended_sys_state(self) -> Any:
        """EXTENDED_SYS_STATE: the landed state."""
        cmd = self.cmd
        return status_streams.extended_sys_state(cmd.mode, cmd.armed, cmd.landed)

    def current_mode(self) -> Any:
        """CURRENT_MODE: the mode flown and the one the user last asked for."""
        return progress_streams.current_mode(self.cmd.report_mode())

    def mission_current(self) -> Any:
        """MISSION_CURRENT: where the mission stands."""
        return progress_streams.mission_current(self.cmd.mission_progress())

    def estimator_status(self) -> Any | None:
        """ESTIMATOR_STATUS, while flying on the FC's own estimator."""
        est = self.status.estimator
        return None if est is None else status_streams.estimator_status(est, self._time_us)

    def battery_status(self) -> Any | None:
        """BATTERY_STATUS of the FC's battery estimate."""
        return battery_status(self.battery.estimate, self.battery.warning)

    def autopilot_version(self) -> Any:
        """AUTOPILOT_VERSION of this system."""
        return autopilot_version(self.system_id)

    def component_metadata(self) -> Any:
        """COMPONENT_METADATA: where the metadata files are."""
        return self.metadata.message(self._time_boot_ms)

    def system_time(self) -> Any:
        """SYSTEM_TIME."""
        return state_streams.system_time(self._time_boot_ms)

    # -- the estimate and its frame ------------------------------------------------------------
    def attitude(self) -> Any | None:
        """ATTITUDE of the estimate."""
        est = self.cmd.snapshot.estimate
        return None if est is None else state_streams.attitude(est, self._time_boot_ms)

    def attitude_quaternion(self) -> Any | None:
        """ATTITUDE_QUATERNION of the estimate."""
        est = self.cmd.snapshot.estimate
        return None if est is None else state_streams.attitude_quaternion(est, self._time_boot_ms)

    def local_position(self) -> Any | None:
        """LOCAL_POSITION_NED of the estimate."""
        est = self.cmd.snapshot.estimate
        return None if est is None else state_streams.local_position(est, self._time_boot_ms)

    def global_position(self) -> Any | None:
        """GLOBAL_POSITION_INT, once the estimate has a place on the globe."""
        where, est, home = self._global(), self.cmd.snapshot.estimate, self.cmd.home()
        if where is None or est is None or home is None:
            return None
        home_down_m = home.ned_m[2]
        return state_streams.global_position(est, where, home_down_m, self._time_boot_ms)

    def home_position(self) -> Any | None:
        """HOME_POSITION: where the run's home was found."""
        home = self.cmd.home()
        if home is None:
            return None
        return state_streams.home_position(home.origin, home.ned_m, self._time_us)

    def vfr_hud(self) -> Any | None:
        """VFR_HUD, once the estimate has a place on the globe (its altitude is AMSL)."""
        snap, where = self.cmd.snapshot, self._global()
        if snap.estimate is None or where is None:
            return None
        return state_streams.vfr_hud(snap.estimate, where[2], control_streams.thrust_share(snap))

    def altitude(self) -> Any | None:
        """ALTITUDE, once home is known."""
        est, home = self.cmd.snapshot.estimate, self.cmd.home()
        if est is None or home is None or self._global() is None:
            return None
        return state_streams.altitude(est, self._time_us, home.origin, home.ned_m[2])

    def odometry(self) -> Any | None:
        """ODOMETRY of the estimate."""
        est = self.cmd.snapshot.estimate
        return None if est is None else state_streams.odometry(est, self._time_us)

    def gps_global_origin(self) -> Any | None:
        """GPS_GLOBAL_ORIGIN, once the local frame has its geodetic origin (with home)."""
        home = self.cmd.home()
        return None if home is None else state_streams.gps_global_origin(home.origin, self._time_us)

    # -- the raw sensors ----------------------------------------------------------------------
    def gps_raw(self) -> Any | None:
        """GPS_RAW_INT: the receiver's last fix as the simulator sent it (HIL_GPS)."""
        gps = self.status.gps
        return None if gps is None else sensor_streams.gps_raw_int(gps)

    def highres_imu(self) -> Any | None:
        """HIGHRES_IMU: the last IMU sample (HIL_SENSOR)."""
        sensor = self.status.sensor
        return None if sensor is None else sensor_streams.highres_imu(sensor)

    def scaled_pressure(self) -> Any | None:
        """SCALED_PRESSURE: the last barometer sample (HIL_SENSOR with the baro fields)."""
        baro = self.status.baro
        return None if baro is None else sensor_streams.scaled_pressure(baro, self._time_boot_ms)

    # -- the control step ---------------------------------------------------------------------
    def attitude_target(self) -> Any | None:
        """ATTITUDE_TARGET of the last control step."""
        return control_streams.attitude_target(self.cmd.snapshot, self._time_boot_ms)

    def position_target(self) -> Any | None:
        """POSITION_TARGET_LOCAL_NED of the last control step."""
        return control_streams.position_target(self.cmd.snapshot, self._time_boot_ms)

    def actuator_output_status(self) -> Any:
        """ACTUATOR_OUTPUT_STATUS: the throttles sent."""
        return control_streams.actuator_output_status(self.cmd.snapshot)

    def control_step(self) -> Any | None:
        """OCTO_CONTROL_STEP: estimate, setpoint, u_d, allocation and units of this step."""
        built = self.control_step_args()
        return None if built is None else built[0](*built[1])

    def control_step_args(self) -> Outgoing | None:
        """`control_step`'s class and arguments, for the step stream to encode."""
        return control_streams.control_step_args(self.cmd.snapshot, self.status.motor_thrust_n)
