"""What the FC's sensors deliver at one control step: the estimator's only input.

The simulator's sensor model builds these in-process; the FC decodes them from HIL_SENSOR,
HIL_GPS and OCTO_UNIT_SENSOR. Positions are in the local NED frame of the home point.
"""

from __future__ import annotations

from dataclasses import dataclass

from .rotation import Vec

__all__ = ["BaroSample", "GpsSample", "ImuSample", "MagSample", "SensorFrame", "UnitSample"]


@dataclass(frozen=True)
class ImuSample:
    """Body IMU: specific force (a − g, FRD) and angular rate, as measured."""

    accel_body_mps2: Vec
    gyro_body_rps: Vec


@dataclass(frozen=True)
class MagSample:
    """Magnetometer: the field in body axes."""

    field_body_gauss: Vec


@dataclass(frozen=True)
class BaroSample:
    """Barometric height above the home point: ISA pressure altitude minus the home's."""

    height_m: float


@dataclass(frozen=True)
class GpsSample:
    """One GNSS fix as the receiver reports it: already `EKF2_GPS_DELAY`-old when it arrives."""

    pos_ned_m: Vec
    vel_ned_mps: Vec
    fix_type: int  # 3: 3D fix; below 3 the fix is not used


@dataclass(frozen=True)
class UnitSample:
    """Each unit sub-controller's IMU: its tilt about the arm and its inertial rate about it."""

    tilt_rad: Vec  # α_i, relative to the body
    rate_rps: Vec  # ω_iy = a_i·ω + α̇_i


@dataclass(frozen=True)
class SensorFrame:
    """Everything measured at one control step; a sensor without a new sample is None."""

    time_s: float
    imu: ImuSample
    units: UnitSample
    mag: MagSample | None = None
    baro: BaroSample | None = None
    gps: GpsSample | None = None
