"""Streams of the FC's estimate and its frame: ATTITUDE, ATTITUDE_QUATERNION,
LOCAL_POSITION_NED, GLOBAL_POSITION_INT, HOME_POSITION, VFR_HUD, ALTITUDE, ODOMETRY,
GPS_GLOBAL_ORIGIN, and the plain fact SYSTEM_TIME."""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from firmware_model import VehicleEstimate
from firmware_model.rotation import rot_to_euler

from ...geo import GeoOrigin
from ...link import mavlink
from ._fields import INT16, INT32, clamped, f32, finite

__all__ = [
    "altitude",
    "attitude",
    "attitude_quaternion",
    "global_position",
    "gps_global_origin",
    "heading_deg",
    "home_position",
    "local_position",
    "odometry",
    "system_time",
    "vfr_hud",
]

M = mavlink
_UNKNOWN = math.nan  # ALTITUDE's terrain and clearance: no terrain data, no distance sensor
_COVARIANCE_UNKNOWN = [math.nan] + [0.0] * 20  # ODOMETRY: NaN first means "unknown"


def heading_deg(est: VehicleEstimate) -> float:
    """Yaw of the estimate in [0, 360) degrees (0 when it is not finite)."""
    yaw = float(rot_to_euler(est.R_wb)[2])
    return math.degrees(yaw) % 360.0 if math.isfinite(yaw) else 0.0


def attitude(est: VehicleEstimate, time_boot_ms: int) -> Any:
    """ATTITUDE (Euler ZYX)."""
    roll, pitch, yaw = (float(v) for v in rot_to_euler(est.R_wb))
    p, q, r = (float(v) for v in est.rates_body_rps)
    return M.MAVLink_attitude_message(time_boot_ms, roll, pitch, yaw, p, q, r)


def attitude_quaternion(est: VehicleEstimate, time_boot_ms: int) -> Any:
    """ATTITUDE_QUATERNION."""
    w, x, y, z = (float(v) for v in est.q_wb)
    p, q, r = (float(v) for v in est.rates_body_rps)
    return M.MAVLink_attitude_quaternion_message(time_boot_ms, w, x, y, z, p, q, r, [0.0] * 4)


def local_position(est: VehicleEstimate, time_boot_ms: int) -> Any:
    """LOCAL_POSITION_NED."""
    return M.MAVLink_local_position_ned_message(
        time_boot_ms,
        *(float(v) for v in est.pos_ned_m),
        *(float(v) for v in est.vel_ned_mps),
    )


def global_position(
    est: VehicleEstimate, where: tuple[float, float, float], home_down_m: float, time_boot_ms: int
) -> Any:
    """GLOBAL_POSITION_INT at `where` (latitude, longitude, AMSL altitude); the relative
    altitude is above home (`home_down_m` in the local frame)."""
    lat, lon, alt = where
    vn, ve, vd = (float(v) for v in est.vel_ned_mps)
    relative_alt_m = home_down_m - float(est.pos_ned_m[2])
    return M.MAVLink_global_position_int_message(
        time_boot_ms,
        clamped(lat * 1e7, INT32),
        clamped(lon * 1e7, INT32),
        clamped(alt * 1000.0, INT32),
        clamped(relative_alt_m * 1000.0, INT32) if math.isfinite(relative_alt_m) else 0,
        clamped(vn * 100.0, INT16),
        clamped(ve * 100.0, INT16),
        clamped(vd * 100.0, INT16),
        round(heading_deg(est) * 100.0) % 36000,
    )


def home_position(
    home: GeoOrigin, home_local_m: tuple[float, float, float], time_us: int
) -> Any | None:
    """HOME_POSITION of home at `home_local_m` in the frame whose origin is `home` (None when
    it has no finite place on the globe)."""
    x, y, z = home_local_m
    where = home.to_global(x, y, z)
    if not finite(where, home_local_m):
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
        time_us,
    )


def vfr_hud(est: VehicleEstimate, alt_amsl_m: float, throttle_share: float) -> Any:
    """VFR_HUD: ground speed, airspeed (= ground speed: this FC has no airspeed sensor and no
    wind estimate), heading, collective throttle (% of the motor limit), altitude AMSL, climb."""
    vn, ve, vd = (float(v) for v in est.vel_ned_mps)
    ground_speed = math.hypot(vn, ve)
    throttle_pct = round(100.0 * min(1.0, max(0.0, throttle_share)))
    speed = f32(ground_speed)
    heading = round(heading_deg(est)) % 360
    return M.MAVLink_vfr_hud_message(speed, speed, heading, throttle_pct, f32(alt_amsl_m), f32(-vd))


def altitude(est: VehicleEstimate, time_us: int, home: GeoOrigin, home_down_m: float) -> Any:
    """ALTITUDE from the estimate: AMSL (also the monotonic one: the FC never resets it),
    local (up from the local origin), relative (above home); terrain and clearance unknown."""
    down_m = float(est.pos_ned_m[2])
    amsl_m = f32(home.alt_m - down_m)
    return M.MAVLink_altitude_message(
        time_us, amsl_m, amsl_m, f32(-down_m), f32(home_down_m - down_m), _UNKNOWN, _UNKNOWN
    )


def odometry(est: VehicleEstimate, time_us: int) -> Any:
    """ODOMETRY: pose in local NED, velocity and rates in body FRD (its child frame), as
    PX4's autopilot estimate; covariances unknown."""
    x, y, z = (f32(float(v)) for v in est.pos_ned_m)
    vx, vy, vz = (f32(float(v)) for v in est.R_wb.T @ est.vel_ned_mps)
    p, q, r = (f32(float(v)) for v in est.rates_body_rps)
    return M.MAVLink_odometry_message(
        time_us,
        M.MAV_FRAME_LOCAL_NED,
        M.MAV_FRAME_BODY_FRD,
        x,
        y,
        z,
        [f32(float(v)) for v in est.q_wb],
        vx,
        vy,
        vz,
        p,
        q,
        r,
        _COVARIANCE_UNKNOWN,
        _COVARIANCE_UNKNOWN,
        0,
        M.MAV_ESTIMATOR_TYPE_AUTOPILOT,
        0,  # quality unknown
    )


def gps_global_origin(origin: GeoOrigin, time_us: int) -> Any | None:
    """GPS_GLOBAL_ORIGIN: the geodetic point of the local frame's (0, 0, 0)."""
    where = (origin.lat_deg, origin.lon_deg, origin.alt_m)
    if not finite(np.array(where)):
        return None
    return M.MAVLink_gps_global_origin_message(
        clamped(origin.lat_deg * 1e7, INT32),
        clamped(origin.lon_deg * 1e7, INT32),
        clamped(origin.alt_m * 1000.0, INT32),
        time_us,
    )


def system_time(time_boot_ms: int) -> Any:
    """SYSTEM_TIME: the host's Unix time (the simulated GPS gives none) and sim time."""
    return M.MAVLink_system_time_message(time.time_ns() // 1000, time_boot_ms)
