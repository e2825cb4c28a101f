"""Plausibility of raw samples: what no working sensor can report is rejected before fusion."""

from __future__ import annotations

import math

__all__ = ["baro_ok", "gps_ok", "imu_ok", "mag_ok"]

ACCEL_LIMIT_MPS2 = 16.0 * 9.80665
"""Largest plausible specific force: a ±16 g accelerometer's full scale."""
GYRO_LIMIT_RPS = 35.0
"""Largest plausible body rate: a ±2000 °/s gyro's full scale."""
MAG_RANGE_GAUSS = (0.05, 4.0)
"""Field strengths a working magnetometer on Earth reports (the field is 0.25–0.65 G)."""
BARO_LIMIT_M = 1.0e4
"""Largest plausible barometric height above home."""
GPS_LIMIT_M = 1.0e6
"""Largest plausible local position: beyond it the fix is garbage, not a jump for the gate."""


def _norm2(v: list[float]) -> float:
    return v[0] * v[0] + v[1] * v[1] + v[2] * v[2]


def imu_ok(accel: list[float], gyro: list[float]) -> bool:
    """Finite and within the sensors' full scale (a NaN fails every comparison)."""
    return _norm2(accel) <= ACCEL_LIMIT_MPS2**2 and _norm2(gyro) <= GYRO_LIMIT_RPS**2


def mag_ok(field: list[float]) -> bool:
    """Finite, with an Earth-like strength."""
    low, high = MAG_RANGE_GAUSS
    return low * low <= _norm2(field) <= high * high


def baro_ok(height_m: float) -> bool:
    """Finite and within a plausible height."""
    return abs(height_m) <= BARO_LIMIT_M


def gps_ok(pos: list[float], vel: list[float]) -> bool:
    """Finite and plausible; a large but plausible jump is left to the innovation gate."""
    return _norm2(pos) <= GPS_LIMIT_M**2 and math.isfinite(_norm2(vel))
