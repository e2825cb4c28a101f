"""Contents of the streams a QGC or MAVSDK user expects of PX4: VFR_HUD, GPS_RAW_INT with speed,
course and accuracies, ALTITUDE, ODOMETRY, HIGHRES_IMU, SCALED_PRESSURE, GPS_GLOBAL_ORIGIN,
SYSTEM_TIME, MISSION_CURRENT; each requestable."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sitl.fc.mavlink.sensor_streams import gps_raw_int
from sitl.fc.mavlink.streams import LinkStreams
from sitl.fc.topics.home import HomePosition
from sitl.geo import DEFAULT_HOME
from sitl.link import mavlink

from ..fuzz.harness import InProcessFc, level_estimate

M = mavlink
_YAW_90 = np.array([math.cos(math.pi / 4), 0.0, 0.0, math.sin(math.pi / 4)])


@pytest.fixture
def fc(vehicle):
    fc = InProcessFc(vehicle)
    estimate = level_estimate(
        pos_ned_m=np.array([1.0, 2.0, -3.0]), vel_ned_mps=np.array([3.0, 4.0, -1.0]), q_wb=_YAW_90
    )
    fc.fc.commander.on_estimate(fc.fc.commander.snapshot.time_s, estimate)
    return fc


def _build(fc: InProcessFc, msg_id: int):
    return fc.fc.telemetry.builders[msg_id]()


def test_vfr_hud_has_ground_speed_heading_climb_and_altitude_amsl(fc):
    hud = _build(fc, M.MAVLINK_MSG_ID_VFR_HUD)
    assert hud.groundspeed == pytest.approx(5.0)
    assert hud.airspeed == pytest.approx(5.0)  # no airspeed sensor, no wind estimate
    assert hud.heading == 90
    assert hud.climb == pytest.approx(1.0)
    assert hud.alt == pytest.approx(DEFAULT_HOME.alt_m + 3.0)
    assert hud.throttle == 0  # disarmed: no output


def test_altitude_is_amsl_local_and_above_home(fc):
    fc.fc.commander.home_found(HomePosition(DEFAULT_HOME, (0.0, 0.0, -0.5)))
    alt = _build(fc, M.MAVLINK_MSG_ID_ALTITUDE)
    assert alt.altitude_amsl == pytest.approx(DEFAULT_HOME.alt_m + 3.0)
    assert alt.altitude_local == pytest.approx(3.0)
    assert alt.altitude_relative == pytest.approx(2.5)
    assert math.isnan(alt.bottom_clearance)


def test_odometry_has_the_body_velocity_and_unknown_covariances(fc):
    odom = _build(fc, M.MAVLINK_MSG_ID_ODOMETRY)
    assert (odom.frame_id, odom.child_frame_id) == (M.MAV_FRAME_LOCAL_NED, M.MAV_FRAME_BODY_FRD)
    assert (odom.x, odom.y, odom.z) == pytest.approx((1.0, 2.0, -3.0))
    assert (odom.vx, odom.vy, odom.vz) == pytest.approx((4.0, -3.0, -1.0))  # yawed 90°
    assert math.isnan(odom.pose_covariance[0])


def _hil_gps(vel: int, cog: int):
    return M.MAVLink_hil_gps_message(
        10_000_000, 3, 473_977_420, 85_455_940, 488_000, 120, 180, vel, 300, 400, 0, cog, 12, 0, 0
    )


def test_gps_raw_int_carries_speed_course_and_accuracies():
    raw = gps_raw_int(_hil_gps(500, 5313))
    assert (raw.vel, raw.cog, raw.eph, raw.epv) == (500, 5313, 120, 180)
    assert (raw.h_acc, raw.v_acc, raw.vel_acc) == (1200, 1800, 250)
    assert raw.alt_ellipsoid == raw.alt == 488_000
    unknown = gps_raw_int(_hil_gps(0xFFFF, 0xFFFF))  # left unknown: from the NED velocity
    assert unknown.vel == 500 and unknown.cog == pytest.approx(5313, abs=1)


def _hil_sensor(fields: int):
    return M.MAVLink_hil_sensor_message(
        1_000_000, 0.1, 0.2, -9.8, 0.01, 0.02, 0.03, 0.2, 0.0, 0.4, 950.0, 0.0, 540.0, 11.5, fields
    )


def test_highres_imu_and_scaled_pressure_are_the_last_samples(fc):
    fc.fc.status.sensor = fc.fc.status.baro = _hil_sensor(0b1_1010_0011_1111_1111 | 1 << 31)
    imu = _build(fc, M.MAVLINK_MSG_ID_HIGHRES_IMU)
    assert (imu.xacc, imu.zacc, imu.zgyro, imu.abs_pressure) == pytest.approx(
        (0.1, -9.8, 0.03, 950.0)
    )
    assert imu.fields_updated == 0b1010_0011_1111_1111 & 0xFFFF
    baro = _build(fc, M.MAVLINK_MSG_ID_SCALED_PRESSURE)
    assert baro.press_abs == pytest.approx(950.0) and baro.temperature == 1150


def test_gps_global_origin_is_the_local_frames_origin(fc):
    origin = _build(fc, M.MAVLINK_MSG_ID_GPS_GLOBAL_ORIGIN)
    assert origin.latitude == round(DEFAULT_HOME.lat_deg * 1e7)
    assert origin.altitude == round(DEFAULT_HOME.alt_m * 1000)
    fc.fc.commander.simulator_connected(keep_home=False)  # a new run: home not found yet
    assert _build(fc, M.MAVLINK_MSG_ID_GPS_GLOBAL_ORIGIN) is None


def test_mission_current_says_there_is_no_mission(fc):
    current = _build(fc, M.MAVLINK_MSG_ID_MISSION_CURRENT)
    assert (current.seq, current.total, current.mission_state) == (0, 0, M.MISSION_STATE_NO_MISSION)


def test_system_time_has_unix_and_boot_time(fc):
    now = _build(fc, M.MAVLINK_MSG_ID_SYSTEM_TIME)
    assert now.time_unix_usec > 1_600_000_000 * 10**6


@pytest.mark.parametrize(
    ("msg_id", "hz"),
    [
        (M.MAVLINK_MSG_ID_VFR_HUD, 4.0),
        (M.MAVLINK_MSG_ID_ALTITUDE, 1.0),
        (M.MAVLINK_MSG_ID_SCALED_PRESSURE, 1.0),
        (M.MAVLINK_MSG_ID_MISSION_CURRENT, 1.0),
        (M.MAVLINK_MSG_ID_CURRENT_MODE, 0.5),
    ],
)
def test_new_streams_run_at_px4_normal_mode_rates(msg_id, hz):
    assert LinkStreams().interval_us(msg_id) == round(1e6 / hz)


@pytest.mark.parametrize(
    "msg_id",
    [
        M.MAVLINK_MSG_ID_VFR_HUD,
        M.MAVLINK_MSG_ID_ALTITUDE,
        M.MAVLINK_MSG_ID_ODOMETRY,
        M.MAVLINK_MSG_ID_GPS_GLOBAL_ORIGIN,
        M.MAVLINK_MSG_ID_SYSTEM_TIME,
        M.MAVLINK_MSG_ID_MISSION_CURRENT,
    ],
)
def test_each_new_stream_is_requestable_and_streamable(fc, msg_id):
    sent = fc.handle(
        M.MAVLink_command_long_message(1, 1, M.MAV_CMD_REQUEST_MESSAGE, 0, msg_id, *[0] * 6)
    )
    assert [m.get_msgId() for m in sent if m.get_msgId() == msg_id] == [msg_id]
    assert LinkStreams.streamable(msg_id)
