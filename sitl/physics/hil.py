"""The simulator's messages to the FC: the truth (HIL_STATE_QUATERNION, OCTO_UNIT_STATE) and
the measurements (OCTO_UNIT_SENSOR, HIL_GPS, HIL_SENSOR), as PX4's HIL set plus our dialect."""

from __future__ import annotations

import math
from typing import Any

from firmware_model.sensing import GpsSample, SensorFrame

from ..geo import GeoOrigin, isa_pressure_hpa
from ..link import mavlink
from .battery import PackReading
from .model import PhysicsTruth

__all__ = ["HIL_SENSOR_FIELDS", "HilEncoder", "Outgoing", "battery_status"]

Outgoing = tuple[type, tuple[Any, ...]]
"""A message to send, as its class and constructor arguments (`Codec.encode` takes them)."""

# PX4 accepts a group only with all its bits: accel, gyro, mag, baro (abs, alt, temperature).
_IMU_FIELDS = 0b111 | 0b111 << 3
_MAG_FIELDS = 0b111 << 6
_BARO_FIELDS = 1 << 9 | 1 << 11 | 1 << 12
HIL_SENSOR_FIELDS = _IMU_FIELDS | _MAG_FIELDS | _BARO_FIELDS
_SEA_LEVEL_C = 15.0
_LAPSE_C_PER_M = 0.0065
_CM = 100.0


_UINT16_MAX = 65535
_INT16_MAX = 32767
_VOLTAGE_CELLS = 10  # BATTERY_STATUS.voltages


def battery_status(reading: PackReading) -> Outgoing:
    """BATTERY_STATUS as a power module measures it: the pack voltage in cell 0 (cells not
    measured: UINT16_MAX), the current; charge, consumption and time left unknown (−1)."""
    millivolts = min(_UINT16_MAX - 1, round(reading.voltage_v * 1000.0))
    return (
        mavlink.MAVLink_battery_status_message,
        (
            0,
            mavlink.MAV_BATTERY_FUNCTION_ALL,
            mavlink.MAV_BATTERY_TYPE_LIPO,
            _INT16_MAX,  # temperature unknown
            [millivolts] + [_UINT16_MAX] * (_VOLTAGE_CELLS - 1),
            _int16(reading.current_a * _CM),
            -1,
            -1,
            -1,
        ),
    )


def _int16(value: float) -> int:
    return max(-32767, min(32767, round(value)))


class HilEncoder:
    """Builds one frame's messages; HIL_SENSOR id 0 goes last, as it drives the FC's clock.

    The messages are not built: on the lockstep's hot path a pymavlink object costs twice its
    encoding."""

    def __init__(self, origin: GeoOrigin, gravity_mps2: float, with_truth: bool = True) -> None:
        self.origin = origin
        self.gravity_mps2 = gravity_mps2
        self.with_truth = with_truth  # False: the FC gets only what it measures

    def messages(self, truth: PhysicsTruth, measured: SensorFrame) -> list[Outgoing]:
        """The truth messages (unless withheld), then the measured ones of the same frame."""
        time_us = round(truth.time_s * 1e6)
        north, east, down = truth.pos_ned_m.tolist()
        lat, lon, alt = self.origin.to_global(north, east, down)
        vel = truth.vel_ned_mps.tolist()
        vn, ve, vd = vel
        milli_g = 1000.0 / self.gravity_mps2
        truth_msgs: list[Outgoing] = [
            (
                mavlink.MAVLink_hil_state_quaternion_message,
                (
                    time_us,
                    truth.q_wb.tolist(),
                    *truth.rates_body_rps.tolist(),
                    round(lat * 1e7),
                    round(lon * 1e7),
                    round(alt * 1000.0),
                    _int16(vn * _CM),
                    _int16(ve * _CM),
                    _int16(vd * _CM),
                    0,
                    min(65535, round(math.hypot(vn, ve) * _CM)),
                    *(_int16(a * milli_g) for a in truth.specific_force_body_mps2.tolist()),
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
                    truth.wind_ned_mps.tolist(),
                ),
            ),
        ]
        msgs = truth_msgs if self.with_truth else []
        msgs.append(
            (
                mavlink.MAVLink_octo_unit_sensor_message,
                (time_us, measured.units.tilt_rad.tolist(), measured.units.rate_rps.tolist()),
            )
        )
        if measured.gps is not None:
            msgs.append((mavlink.MAVLink_hil_gps_message, self._gps(time_us, measured.gps)))
        msgs.append((mavlink.MAVLink_hil_sensor_message, self._sensor(time_us, measured)))
        return msgs

    def _gps(self, time_us: int, gps: GpsSample) -> tuple[Any, ...]:
        lat, lon, alt = self.origin.to_global(*gps.pos_ned_m.tolist())
        vn, ve, vd = gps.vel_ned_mps.tolist()
        ground_speed = math.hypot(vn, ve)
        course = math.degrees(math.atan2(ve, vn)) % 360.0
        return (
            time_us,
            gps.fix_type,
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

    def _sensor(self, time_us: int, measured: SensorFrame) -> tuple[Any, ...]:
        fields = _IMU_FIELDS
        mag = [0.0, 0.0, 0.0]
        if measured.mag is not None:
            fields |= _MAG_FIELDS
            mag = measured.mag.field_body_gauss.tolist()
        pressure_alt = self.origin.alt_m
        if measured.baro is not None:
            fields |= _BARO_FIELDS
            pressure_alt += measured.baro.height_m
        return (
            time_us,
            *measured.imu.accel_body_mps2.tolist(),
            *measured.imu.gyro_body_rps.tolist(),
            *mag,
            isa_pressure_hpa(pressure_alt),
            0.0,
            pressure_alt,
            _SEA_LEVEL_C - _LAPSE_C_PER_M * pressure_alt,
            fields,
            0,
        )
