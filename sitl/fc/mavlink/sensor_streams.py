"""Streams of the raw sensor data the FC received: GPS_RAW_INT from HIL_GPS, HIGHRES_IMU and
SCALED_PRESSURE from HIL_SENSOR, as PX4's simulator driver and streams pass them on.

HIL_GPS carries no accuracies; PX4's simulator driver reads its eph/epv as accuracies in cm
(and its DOPs from the same fields), so h_acc and v_acc here are those, in mm. Its velocity
accuracy is PX4's fixed simulated 0.25 m/s (`s_variance_m_s`).
"""

from __future__ import annotations

import math
from typing import Any

from ...link import mavlink
from ._fields import INT16, UINT16, clamped

__all__ = ["BARO_FIELDS", "gps_raw_int", "highres_imu", "scaled_pressure"]

M = mavlink
BARO_FIELDS = 1 << 9 | 1 << 11 | 1 << 12  # HIL_SENSOR fields_updated: PX4's baro group
_GPS_VEL_ACC_MM_S = 250  # PX4's simulated GPS velocity accuracy (0.25 m/s)
_CM_TO_MM = 10
_MIN_COURSE_SPEED_CM_S = 10  # below this the course is noise: reported unknown (UINT16_MAX)
_UNKNOWN_DOP = UINT16


def _accuracy_mm(dop_or_cm: int) -> int:
    """A HIL_GPS eph/epv (cm, as PX4 reads it) in mm; 0 (unknown) when HIL_GPS says unknown."""
    return 0 if dop_or_cm == _UNKNOWN_DOP else min(0xFFFFFFFF, dop_or_cm * _CM_TO_MM)


def gps_raw_int(gps: Any) -> Any:
    """GPS_RAW_INT of the receiver's last fix (HIL_GPS): position, ground speed and course
    (from the fix's NED velocity when the simulator left them unknown), DOPs, accuracies."""
    speed_cm_s = gps.vel
    if speed_cm_s == UINT16:
        speed_cm_s = min(UINT16 - 1, round(math.hypot(gps.vn, gps.ve)))
    cog = gps.cog
    if cog == UINT16 and speed_cm_s >= _MIN_COURSE_SPEED_CM_S:
        cog = round(math.degrees(math.atan2(gps.ve, gps.vn)) % 360.0 * 100.0) % 36000
    return M.MAVLink_gps_raw_int_message(
        gps.time_usec,
        gps.fix_type,
        gps.lat,
        gps.lon,
        gps.alt,
        gps.eph,
        gps.epv,
        speed_cm_s,
        cog,
        gps.satellites_visible,
        gps.alt,  # alt_ellipsoid: the simulated world has no geoid separation
        _accuracy_mm(gps.eph),
        _accuracy_mm(gps.epv),
        _GPS_VEL_ACC_MM_S,
        0,  # no heading from the receiver
        0,
    )


def highres_imu(sensor: Any) -> Any:
    """HIGHRES_IMU of the last HIL_SENSOR: body accel (m/s²), gyro (rad/s), mag (gauss),
    pressures (hPa), pressure altitude (m), temperature (°C), which fields are fresh."""
    return M.MAVLink_highres_imu_message(
        sensor.time_usec,
        sensor.xacc,
        sensor.yacc,
        sensor.zacc,
        sensor.xgyro,
        sensor.ygyro,
        sensor.zgyro,
        sensor.xmag,
        sensor.ymag,
        sensor.zmag,
        sensor.abs_pressure,
        sensor.diff_pressure,
        sensor.pressure_alt,
        sensor.temperature,
        sensor.fields_updated & 0xFFFF,  # HIL_SENSOR's bit 31 (reset) has no place here
        0,
    )


def scaled_pressure(baro: Any, time_boot_ms: int) -> Any:
    """SCALED_PRESSURE of the last HIL_SENSOR that carried the barometer; no airspeed sensor,
    so no differential pressure (0) and its temperature unknown (0)."""
    temperature = baro.temperature * 100.0
    return M.MAVLink_scaled_pressure_message(
        time_boot_ms,
        baro.abs_pressure,
        0.0,
        clamped(temperature, INT16) if math.isfinite(temperature) else 0,
        0,
    )
