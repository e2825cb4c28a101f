"""One frame's values as one flat float array: the truth, then the measurements of it.

Both cores fill it (sensors.SensorModel.sample), the compiled one in a single kernel call; the
lockstep's encoder reads it with one `tolist()`. Offsets are plain ints, so the kernels compile
them in as constants.
"""

from __future__ import annotations

from firmware_model import ROTOR_COUNT, UNIT_COUNT

__all__ = [
    "ACCEL",
    "BARO",
    "GPS_3D_FIX",
    "GPS_FIX",
    "GPS_POS",
    "GPS_VEL",
    "GYRO",
    "MAG",
    "MEASURED",
    "MOTOR_THRUST",
    "SIZE",
    "SPECIFIC_FORCE",
    "STATE",
    "STATE_SIZE",
    "STREAM_AXES",
    "STREAM_START",
    "TILT",
    "TIME",
    "TRUTH_SIZE",
    "UNIT_GYRO",
    "UNIT_RATE",
    "UNIT_THRUST",
    "WIND",
]

STATE_SIZE = 13 + 2 * UNIT_COUNT + ROTOR_COUNT
"""p(3) v(3) q(4) ω(3) α(units) α̇(units) Ω(rotors): OctoPhysics.state."""

# The truth (what PhysicsTruth holds), from offset 0.
TIME = 0
STATE = 1
MOTOR_THRUST = STATE + STATE_SIZE  # k_T Ω², eight
UNIT_THRUST = MOTOR_THRUST + ROTOR_COUNT  # T_i = t_i1 + t_i2
SPECIFIC_FORCE = UNIT_THRUST + UNIT_COUNT  # body axes, what an ideal accelerometer reads
UNIT_RATE = SPECIFIC_FORCE + 3  # a_i·ω + α̇_i
WIND = UNIT_RATE + UNIT_COUNT  # NED, held over the last frame
TRUTH_SIZE = WIND + 3

# The measurements, one noise stream each, in this order (each stream's axes contiguous).
MEASURED = TRUTH_SIZE
STREAM_AXES = (3, 3, UNIT_COUNT, UNIT_COUNT, 3, 1, 3, 3)
"""accel, gyro, unit tilt, unit gyro, mag, baro, GNSS position, GNSS velocity."""
STREAM_START = tuple(sum(STREAM_AXES[:s]) for s in range(len(STREAM_AXES)))
"""Each stream's first axis, counted from MEASURED (and in the kernel's per-axis tables)."""
ACCEL, GYRO, TILT, UNIT_GYRO, MAG, BARO, GPS_POS, GPS_VEL = (
    MEASURED + start for start in STREAM_START
)
GPS_FIX = MEASURED + sum(STREAM_AXES)  # the fix type, 0 in a frame without a GNSS sample
GPS_3D_FIX = 3
SIZE = GPS_FIX + 1
