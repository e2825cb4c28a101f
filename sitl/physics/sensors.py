"""The simulator's messages to the FC, built from the truth: PX4's HIL set plus OCTO_UNIT_STATE."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from firmware_model.rotation import quat_to_rot

from ..geo import GeoOrigin
from ..link import mavlink
from .model import PhysicsTruth

__all__ = ["HIL_SENSOR_FIELDS", "SensorModel"]

# PX4 accepts a group only with all its bits: accel, gyro, mag, baro (abs, alt, temperature).
HIL_SENSOR_FIELDS = 0b111 | 0b111 << 3 | 0b111 << 6 | 1 << 9 | 1 << 11 | 1 << 12
_MAG_NED_GAUSS = np.array([0.216, 0.015, 0.428])  # Earth's field near the default home
_SEA_LEVEL_HPA = 1013.25
_SEA_LEVEL_C = 15.0
_LAPSE_C_PER_M = 0.0065
_CM = 100.0


def _pressure_hpa(alt_m: float) -> float:
    """ISA troposphere pressure at an altitude AMSL."""
    return _SEA_LEVEL_HPA * (1.0 - 2.25577e-5 * alt_m) ** 5.25588


def _int16(value: float) -> int:
    return max(-32767, min(32767, round(value)))


class SensorModel:
    """Noise-free sensors; the accelerometer differentiates the true velocity between frames."""

    def __init__(self, origin: GeoOrigin, gravity_mps2: float) -> None:
        self.origin = origin
        self.gravity = np.array([0.0, 0.0, gravity_mps2])
        self._last: tuple[float, np.ndarray] | None = None

    def specific_force_body(self, truth: PhysicsTruth) -> np.ndarray:
        """What an accelerometer reads: R^T (a − g), FRD; at rest (0, 0, −g)."""
        if self._last is None or truth.time_s <= self._last[0]:
            accel = np.zeros(3)
        else:
            accel = (truth.vel_ned_mps - self._last[1]) / (truth.time_s - self._last[0])
        self._last = (truth.time_s, truth.vel_ned_mps)
        force: np.ndarray = quat_to_rot(truth.q_wb).T @ (accel - self.gravity)
        return force

    def frame(self, truth: PhysicsTruth, with_gps: bool) -> list[Any]:
        """The messages of one sensor frame; HIL_SENSOR id 0 goes last, as it drives the clock."""
        time_us = round(truth.time_s * 1e6)
        R = quat_to_rot(truth.q_wb)
        accel = self.specific_force_body(truth)
        gyro = truth.rates_body_rps
        mag = R.T @ _MAG_NED_GAUSS
        north, east, down = (float(v) for v in truth.pos_ned_m)
        lat, lon, alt = self.origin.to_global(north, east, down)
        vn, ve, vd = (float(v) for v in truth.vel_ned_mps)
        q = [float(v) for v in truth.q_wb]
        msgs: list[Any] = [
            mavlink.MAVLink_hil_state_quaternion_message(
                time_us,
                q,
                float(gyro[0]),
                float(gyro[1]),
                float(gyro[2]),
                round(lat * 1e7),
                round(lon * 1e7),
                round(alt * 1000.0),
                _int16(vn * _CM),
                _int16(ve * _CM),
                _int16(vd * _CM),
                0,
                min(65535, round(math.hypot(vn, ve) * _CM)),
                *(_int16(a / self.gravity[2] * 1000.0) for a in accel),
            ),
            mavlink.MAVLink_octo_unit_state_message(
                time_us,
                truth.tilt_rad.tolist(),
                truth.tilt_rate_rps.tolist(),
                truth.unit_rate_rps.tolist(),
                truth.motor_thrust_n.tolist(),
                truth.pos_ned_m.tolist(),
                truth.vel_ned_mps.tolist(),
            ),
        ]
        if with_gps:
            ground_speed = math.hypot(vn, ve)
            course = math.degrees(math.atan2(ve, vn)) % 360.0
            msgs.append(
                mavlink.MAVLink_hil_gps_message(
                    time_us,
                    3,  # 3D fix
                    round(lat * 1e7),
                    round(lon * 1e7),
                    round(alt * 1000.0),
                    100,  # HDOP × 100
                    100,  # VDOP × 100
                    min(65535, round(ground_speed * _CM)),
                    _int16(vn * _CM),
                    _int16(ve * _CM),
                    _int16(vd * _CM),
                    round(course * 100.0) % 36000 if ground_speed > 0.1 else 65535,
                    12,
                    0,
                    0,
                )
            )
        msgs.append(
            mavlink.MAVLink_hil_sensor_message(
                time_us,
                *(float(v) for v in accel),
                *(float(v) for v in gyro),
                *(float(v) for v in mag),
                _pressure_hpa(alt),
                0.0,
                alt,
                _SEA_LEVEL_C - _LAPSE_C_PER_M * alt,
                HIL_SENSOR_FIELDS,
                0,
            )
        )
        return msgs
