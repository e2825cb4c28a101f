"""The simulator's messages to the FC, built from the truth: PX4's HIL set plus OCTO_UNIT_STATE."""

from __future__ import annotations

import math
from typing import Any

from ..geo import GeoOrigin
from ..link import mavlink
from .model import PhysicsTruth

__all__ = ["HIL_SENSOR_FIELDS", "Outgoing", "SensorModel"]

Outgoing = tuple[type, tuple[Any, ...]]
"""A message to send, as its class and constructor arguments (`Codec.encode` takes them)."""

# PX4 accepts a group only with all its bits: accel, gyro, mag, baro (abs, alt, temperature).
HIL_SENSOR_FIELDS = 0b111 | 0b111 << 3 | 0b111 << 6 | 1 << 9 | 1 << 11 | 1 << 12
_MAG_NED_GAUSS = [0.216, 0.015, 0.428]  # Earth's field near the default home, gauss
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
        self.gravity_mps2 = gravity_mps2
        self._last: tuple[float, list[float]] | None = None

    def _specific_force_ned(self, time_s: float, vel: list[float]) -> list[float]:
        """a − g in NED, a from the velocity change since the last frame (0 at the first)."""
        last = self._last
        self._last = (time_s, vel)
        if last is None or time_s <= last[0]:
            return [0.0, 0.0, -self.gravity_mps2]
        dt = time_s - last[0]
        return [
            (vel[0] - last[1][0]) / dt,
            (vel[1] - last[1][1]) / dt,
            (vel[2] - last[1][2]) / dt - self.gravity_mps2,
        ]

    def frame(self, truth: PhysicsTruth, with_gps: bool) -> list[Outgoing]:
        """The messages of one sensor frame; HIL_SENSOR id 0 goes last, as it drives the clock.

        The messages are not built: on the lockstep's hot path a pymavlink object costs
        twice its encoding."""
        time_us = round(truth.time_s * 1e6)
        q = truth.q_wb.tolist()
        gyro = truth.rates_body_rps.tolist()
        vel = truth.vel_ned_mps.tolist()
        accel = _to_body(q, self._specific_force_ned(truth.time_s, vel))  # R^T (a − g), FRD
        mag = _to_body(q, _MAG_NED_GAUSS)
        north, east, down = truth.pos_ned_m.tolist()
        lat, lon, alt = self.origin.to_global(north, east, down)
        vn, ve, vd = vel
        msgs: list[Outgoing] = [
            (
                mavlink.MAVLink_hil_state_quaternion_message,
                (
                    time_us,
                    q,
                    *gyro,
                    round(lat * 1e7),
                    round(lon * 1e7),
                    round(alt * 1000.0),
                    _int16(vn * _CM),
                    _int16(ve * _CM),
                    _int16(vd * _CM),
                    0,
                    min(65535, round(math.hypot(vn, ve) * _CM)),
                    *(_int16(a / self.gravity_mps2 * 1000.0) for a in accel),
                ),
            ),
            (
                mavlink.MAVLink_octo_unit_state_message,
                (
                    time_us,
                    truth.tilt_rad.tolist(),
                    truth.tilt_rate_rps.tolist(),
                    truth.unit_rate_rps.tolist(),
                    truth.motor_thrust_n.tolist(),
                    [north, east, down],
                    vel,
                ),
            ),
        ]
        if with_gps:
            ground_speed = math.hypot(vn, ve)
            course = math.degrees(math.atan2(ve, vn)) % 360.0
            gps = (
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
            msgs.append((mavlink.MAVLink_hil_gps_message, gps))
        sensor = (
            time_us,
            *accel,
            *gyro,
            *mag,
            _pressure_hpa(alt),
            0.0,
            alt,
            _SEA_LEVEL_C - _LAPSE_C_PER_M * alt,
            HIL_SENSOR_FIELDS,
            0,
        )
        msgs.append((mavlink.MAVLink_hil_sensor_message, sensor))
        return msgs


def _to_body(q: list[float], v: list[float]) -> list[float]:
    """R(q)^T v for q = [w, x, y, z] body → NED: a NED vector in body axes (plain floats)."""
    w, x, y, z = q
    vx, vy, vz = v
    return [
        (1 - 2 * (y * y + z * z)) * vx + 2 * (x * y + w * z) * vy + 2 * (x * z - w * y) * vz,
        2 * (x * y - w * z) * vx + (1 - 2 * (x * x + z * z)) * vy + 2 * (y * z + w * x) * vz,
        2 * (x * z + w * y) * vx + 2 * (y * z - w * x) * vy + (1 - 2 * (x * x + y * y)) * vz,
    ]
