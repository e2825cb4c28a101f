"""The simulator's messages to the FC: the truth (HIL_STATE_QUATERNION, OCTO_UNIT_STATE) and
the measurements (OCTO_UNIT_SENSOR, HIL_GPS, HIL_SENSOR), as PX4's HIL set plus our dialect.

`HilEncoder.encode` frames them; under the compiled core in one numba call (_compiled_hil):
framed in Python they took most of the physics' turnaround, which the FC waits for.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from firmware_model import ROTOR_COUNT, UNIT_COUNT

from ..geo import GeoOrigin, isa_pressure_hpa, isa_temperature_c
from ..link import Outgoing, Sender, mavlink
from . import layout
from .battery import PackReading
from .core import compiled_hil_kernels, resolve_core
from .frame import FrameValues

__all__ = [
    "CM_PER_M",
    "GPS_DOP_CENTI",
    "GPS_SATELLITES",
    "HIL_SENSOR_FIELDS",
    "INT16_MAX",
    "UINT16_MAX",
    "HilEncoder",
    "battery_status",
]


# PX4 accepts a group only with all its bits: accel, gyro, mag, baro (abs, alt, temperature).
_IMU_FIELDS = 0b111 | 0b111 << 3
_MAG_FIELDS = 0b111 << 6
_BARO_FIELDS = 1 << 9 | 1 << 11 | 1 << 12
HIL_SENSOR_FIELDS = _IMU_FIELDS | _MAG_FIELDS | _BARO_FIELDS
CM_PER_M = 100.0
GPS_DOP_CENTI = 100  # HDOP and VDOP 1.0, × 100
GPS_SATELLITES = 12


UINT16_MAX = 65535
INT16_MAX = 32767  # the int16 fields' clip, ±; as a temperature: unknown
_VOLTAGE_CELLS = 10  # BATTERY_STATUS.voltages


def battery_status(reading: PackReading) -> Outgoing:
    """BATTERY_STATUS as a power module measures it: the pack voltage in cell 0 (cells not
    measured: UINT16_MAX), the current; charge, consumption and time left unknown (−1)."""
    millivolts = min(UINT16_MAX - 1, round(reading.voltage_v * 1000.0))
    return (
        mavlink.MAVLink_battery_status_message,
        (
            0,
            mavlink.MAV_BATTERY_FUNCTION_ALL,
            mavlink.MAV_BATTERY_TYPE_LIPO,
            INT16_MAX,  # temperature unknown
            [millivolts] + [UINT16_MAX] * (_VOLTAGE_CELLS - 1),
            _int16(reading.current_a * CM_PER_M),
            -1,
            -1,
            -1,
        ),
    )


def _int16(value: float) -> int:
    return max(-INT16_MAX, min(INT16_MAX, round(value)))


def _ground_speed(vn: float, ve: float) -> float:
    """√(vn² + ve²), as the kernel computes it (CPython's and numba's math.hypot differ in the
    last bit for 0.6 % of velocities)."""
    return math.sqrt(vn * vn + ve * ve)


class HilEncoder:
    """Builds one frame's messages; HIL_SENSOR id 0 goes last, as it drives the FC's clock.

    The messages are not built: on the lockstep's hot path a pymavlink object costs twice its
    encoding. `core` (None: compiled when numba imports) chooses how `encode` frames them."""

    def __init__(
        self,
        origin: GeoOrigin,
        gravity_mps2: float,
        with_truth: bool = True,
        core: str | None = None,
    ) -> None:
        self.origin = origin
        self.gravity_mps2 = gravity_mps2
        self.with_truth = with_truth  # False: the FC gets only what it measures
        self._kernels = compiled_hil_kernels() if resolve_core(core) == "compiled" else None
        if self._kernels is not None:
            self._tables = self._kernels.tables()
            self._out = np.zeros(self._kernels.BUFFER_BYTES, dtype=np.uint8)
            self._constants = self._kernels.frame_constants(
                origin.lat_deg,
                origin.lon_deg,
                origin.alt_m,
                origin.east_m_per_rad,
                1000.0 / gravity_mps2,
                HIL_SENSOR_FIELDS,
                with_truth,
            )

    def encode(self, frame: FrameValues, sender: Sender, inserted: Outgoing | None = None) -> bytes:
        """The frame's messages framed by `sender`, `inserted` (if any) just before HIL_SENSOR:
        the bytes of `messages` encoded one by one, in one kernel call when compiled."""
        kernels = self._kernels
        if kernels is None or sender.signing:
            return self._encode_each(frame, sender, inserted)
        seq = sender.sequence
        system_id, component_id = sender.ids
        end, sensor_at, count = kernels.pack_frame(
            frame.values, self._constants, *self._tables, seq, system_id, component_id,
            0 if inserted is None else 1, self._out,
        )  # fmt: skip
        if end < 0:  # a value the kernel does not frame: the reference's error, if any
            return self._encode_each(frame, sender, inserted)
        out = self._out
        if inserted is None:
            sender.sequence = seq + count
            return out[:end].tobytes()
        sender.sequence = seq + count - 2  # the number the kernel left before HIL_SENSOR's
        middle = sender.encode(*inserted)
        sender.sequence = seq + count
        return out[:sensor_at].tobytes() + middle + out[sensor_at:end].tobytes()

    def _encode_each(self, frame: FrameValues, sender: Sender, inserted: Outgoing | None) -> bytes:
        outgoing = self.messages(frame)
        if inserted is not None:
            outgoing.insert(-1, inserted)
        return b"".join(sender.encode(cls, args) for cls, args in outgoing)

    def messages(self, frame: FrameValues) -> list[Outgoing]:
        """The truth messages (unless withheld), then the measured ones of the same frame."""
        v = frame.values.tolist()  # one conversion; the fields are slices of it (layout.py)
        time_us = round(v[layout.TIME] * 1e6)
        msgs = self._truth(time_us, v) if self.with_truth else []
        msgs.append(
            (
                mavlink.MAVLink_octo_unit_sensor_message,
                (
                    time_us,
                    v[layout.TILT : layout.TILT + UNIT_COUNT],
                    v[layout.UNIT_GYRO : layout.UNIT_GYRO + UNIT_COUNT],
                ),
            )
        )
        if v[layout.GPS_FIX]:
            msgs.append((mavlink.MAVLink_hil_gps_message, self._gps(time_us, v)))
        msgs.append((mavlink.MAVLink_hil_sensor_message, self._sensor(time_us, v)))
        return msgs

    def _truth(self, time_us: int, v: list[float]) -> list[Outgoing]:
        """HIL_STATE_QUATERNION and OCTO_UNIT_STATE: the simulator's truth, for scoring."""
        state = layout.STATE
        north, east, down = v[state : state + 3]
        lat, lon, alt = self.origin.to_global(north, east, down)
        vel = v[state + 3 : state + 6]
        vn, ve, vd = vel
        milli_g = 1000.0 / self.gravity_mps2
        tilt = state + 13
        return [
            (
                mavlink.MAVLink_hil_state_quaternion_message,
                (
                    time_us,
                    v[state + 6 : state + 10],
                    *v[state + 10 : state + 13],
                    round(lat * 1e7),
                    round(lon * 1e7),
                    round(alt * 1000.0),
                    _int16(vn * CM_PER_M),
                    _int16(ve * CM_PER_M),
                    _int16(vd * CM_PER_M),
                    0,
                    min(UINT16_MAX, round(_ground_speed(vn, ve) * CM_PER_M)),
                    *(
                        _int16(a * milli_g)
                        for a in v[layout.SPECIFIC_FORCE : layout.SPECIFIC_FORCE + 3]
                    ),
                ),
            ),
            (
                mavlink.MAVLink_octo_unit_state_message,
                (
                    time_us,
                    v[tilt : tilt + UNIT_COUNT],
                    v[tilt + UNIT_COUNT : tilt + 2 * UNIT_COUNT],
                    v[layout.UNIT_RATE : layout.UNIT_RATE + UNIT_COUNT],
                    v[layout.MOTOR_THRUST : layout.MOTOR_THRUST + ROTOR_COUNT],
                    [north, east, down],
                    vel,
                    v[layout.WIND : layout.WIND + 3],
                ),
            ),
        ]

    def _gps(self, time_us: int, v: list[float]) -> tuple[Any, ...]:
        lat, lon, alt = self.origin.to_global(*v[layout.GPS_POS : layout.GPS_POS + 3])
        vn, ve, vd = v[layout.GPS_VEL : layout.GPS_VEL + 3]
        ground_speed = _ground_speed(vn, ve)
        course = math.degrees(math.atan2(ve, vn)) % 360.0
        return (
            time_us,
            int(v[layout.GPS_FIX]),
            round(lat * 1e7),
            round(lon * 1e7),
            round(alt * 1000.0),
            GPS_DOP_CENTI,
            GPS_DOP_CENTI,
            min(UINT16_MAX, round(ground_speed * CM_PER_M)),
            _int16(vn * CM_PER_M),
            _int16(ve * CM_PER_M),
            _int16(vd * CM_PER_M),
            round(course * 100.0) % 36000 if ground_speed > 0.1 else UINT16_MAX,  # unknown
            GPS_SATELLITES,
            0,
            0,
        )

    def _sensor(self, time_us: int, v: list[float]) -> tuple[Any, ...]:
        pressure_alt = self.origin.alt_m + v[layout.BARO]
        return (
            time_us,
            *v[layout.ACCEL : layout.ACCEL + 3],
            *v[layout.GYRO : layout.GYRO + 3],
            *v[layout.MAG : layout.MAG + 3],
            isa_pressure_hpa(pressure_alt),
            0.0,
            pressure_alt,
            isa_temperature_c(pressure_alt),
            HIL_SENSOR_FIELDS,
            0,
        )
