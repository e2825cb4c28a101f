"""One frame's truth and measurements as one flat array (layout.py), and the objects in it.

The lockstep's encoder reads the array; the in-process run and the tests ask for the objects
(PhysicsTruth, SensorFrame), whose fields are views into the array: nothing is copied twice.
"""

from __future__ import annotations

import numpy as np

from firmware_model import UNIT_COUNT
from firmware_model.sensing import (
    BaroSample,
    GpsSample,
    ImuSample,
    MagSample,
    SensorFrame,
    UnitSample,
)

from . import layout
from .model import PhysicsTruth

__all__ = ["FrameValues", "measured_from", "write_measured", "write_truth"]


class FrameValues:
    """One frame's values; a new array each frame, so what a consumer keeps stays as it was."""

    def __init__(self, values: np.ndarray) -> None:
        if values.shape != (layout.SIZE,):
            raise ValueError(f"a frame's values are {layout.SIZE} floats, got {values.shape}")
        self.values = values

    def truth(self) -> PhysicsTruth:
        """The true state the frame measured."""
        return PhysicsTruth.from_values(self.values)

    def measured(self) -> SensorFrame:
        """What the sensors delivered in the frame."""
        return measured_from(self.values)


def _part(values: np.ndarray, start: int, length: int) -> np.ndarray:
    return values[start : start + length]


def measured_from(values: np.ndarray) -> SensorFrame:
    """The measured part of a frame's values as the FC's SensorFrame (GNSS None without a fix)."""
    fix = int(values[layout.GPS_FIX])
    gps = None
    if fix:
        gps = GpsSample(_part(values, layout.GPS_POS, 3), _part(values, layout.GPS_VEL, 3), fix)
    return SensorFrame(
        time_s=float(values[layout.TIME]),
        imu=ImuSample(
            accel_body_mps2=_part(values, layout.ACCEL, 3),
            gyro_body_rps=_part(values, layout.GYRO, 3),
        ),
        units=UnitSample(
            tilt_rad=_part(values, layout.TILT, UNIT_COUNT),
            rate_rps=_part(values, layout.UNIT_GYRO, UNIT_COUNT),
        ),
        mag=MagSample(field_body_gauss=_part(values, layout.MAG, 3)),
        baro=BaroSample(height_m=float(values[layout.BARO])),
        gps=gps,
    )


def write_measured(values: np.ndarray, frame: SensorFrame) -> None:
    """A SensorFrame (every sensor present but GNSS) into the measured part of `values`."""
    if frame.mag is None or frame.baro is None:
        raise ValueError("a frame's values carry the magnetometer and the barometer every frame")
    values[layout.ACCEL : layout.ACCEL + 3] = frame.imu.accel_body_mps2
    values[layout.GYRO : layout.GYRO + 3] = frame.imu.gyro_body_rps
    values[layout.TILT : layout.TILT + UNIT_COUNT] = frame.units.tilt_rad
    values[layout.UNIT_GYRO : layout.UNIT_GYRO + UNIT_COUNT] = frame.units.rate_rps
    values[layout.MAG : layout.MAG + 3] = frame.mag.field_body_gauss
    values[layout.BARO] = frame.baro.height_m
    if frame.gps is None:
        values[layout.GPS_POS : layout.GPS_VEL + 3] = np.nan
        values[layout.GPS_FIX] = 0.0
    else:
        values[layout.GPS_POS : layout.GPS_POS + 3] = frame.gps.pos_ned_m
        values[layout.GPS_VEL : layout.GPS_VEL + 3] = frame.gps.vel_ned_mps
        values[layout.GPS_FIX] = frame.gps.fix_type


def write_truth(values: np.ndarray, truth: PhysicsTruth) -> None:
    """A truth into the truth part of `values`, for its measurement; the rotor speeds, which
    a PhysicsTruth does not hold, are NaN."""
    values[: layout.TRUTH_SIZE] = np.nan
    state = layout.STATE
    values[layout.TIME] = truth.time_s
    values[state : state + 3] = truth.pos_ned_m
    values[state + 3 : state + 6] = truth.vel_ned_mps
    values[state + 6 : state + 10] = truth.q_wb
    values[state + 10 : state + 13] = truth.rates_body_rps
    values[state + 13 : state + 13 + UNIT_COUNT] = truth.tilt_rad
    values[state + 13 + UNIT_COUNT : state + 13 + 2 * UNIT_COUNT] = truth.tilt_rate_rps
    values[layout.MOTOR_THRUST : layout.UNIT_RATE] = np.concatenate(
        (truth.motor_thrust_n, truth.unit_thrust_n, truth.specific_force_body_mps2)
    )
    values[layout.UNIT_RATE : layout.UNIT_RATE + UNIT_COUNT] = truth.unit_rate_rps
    values[layout.WIND : layout.WIND + 3] = truth.wind_ned_mps
