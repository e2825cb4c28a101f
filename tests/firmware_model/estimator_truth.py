"""Synthetic truth for the estimator tests: a gently swaying hover and what its sensors read.

Kinematics are closed-form (sinusoids), so specific force, rates and every delayed sample are
exact before the seeded noise and biases are added. Independent of `sitl`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from firmware_model.sensing import (
    BaroSample,
    GpsSample,
    ImuSample,
    MagSample,
    SensorFrame,
    UnitSample,
)

from .hand_geometry import arm_axis

GRAVITY_MPS2 = 9.80665
EARTH_FIELD_NED_GAUSS = np.array([0.216, 0.015, 0.428])
RATE_HZ = 250.0
# The PX4 Gazebo iris IMU (docs: realistic-world.md), discretised at 250 Hz: σ_d·√f.
GYRO_NOISE_RPS = 1.87e-4 * math.sqrt(RATE_HZ)
ACCEL_NOISE_MPS2 = 1.86e-3 * math.sqrt(RATE_HZ)
ARM_AXES = np.array([arm_axis(i) for i in range(1, 5)])

_POS_AMP_M = np.array([0.5, 0.4, 0.2])
_POS_RAD_S = 2.0 * math.pi / np.array([8.0, 11.0, 7.0])
_POS_PHASE = np.array([0.0, 1.0, 2.0])
_HOVER_NED_M = np.array([0.0, 0.0, -2.0])
_EULER_AMP_RAD = np.array([0.08, 0.06, 0.3])
_EULER_RAD_S = 2.0 * math.pi * np.array([0.3, 0.23, 0.05])
_EULER_PHASE = np.array([0.0, 0.5, 1.0])
_EULER_MEAN_RAD = np.array([0.0, 0.0, 0.5])
_TILT_AMP_RAD = 0.35
_TILT_RAD_S = 2.0 * math.pi * 0.4


@dataclass(frozen=True)
class Scenario:
    """One synthetic flight: duration, sensor noise and biases, and the faults to inject."""

    duration_s: float = 30.0
    seed: int = 0
    gyro_bias_rps: tuple[float, float, float] = (0.0, 0.0, 0.0)
    accel_bias_mps2: tuple[float, float, float] = (0.03, -0.02, 0.05)
    gyro_noise_rps: float = GYRO_NOISE_RPS
    accel_noise_mps2: float = ACCEL_NOISE_MPS2
    gps_hz: float = 5.0
    gps_delay_s: float = 0.110
    gps_pos_noise_m: float = 0.02  # RTK-grade
    gps_vel_noise_mps: float = 0.05
    baro_hz: float = 50.0
    baro_noise_m: float = 0.1
    mag_hz: float = 50.0
    mag_noise_gauss: float = 4e-4 * math.sqrt(100.0)
    tilt_noise_rad: float = math.radians(0.5)
    tilt_bias_rad: tuple[float, ...] = tuple(math.radians(b) for b in (0.5, -0.5, 0.4, -0.3))
    unit_rate_noise_rps: float = GYRO_NOISE_RPS
    gps_outage_s: tuple[float, float] | None = None  # no GpsSample in [start, end)
    gps_offset_from_s: float | None = None  # from this time on, GPS reads gps_offset_m off
    gps_offset_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    gps_outlier_at_s: tuple[float, ...] = ()  # single fixes gps_offset_m off
    corrupt: dict[int, str] = field(default_factory=dict)  # step → fault (see `_corrupt`)


@dataclass(frozen=True)
class Truth:
    """The true state at each frame's time, and the raw unit tilt readings."""

    time_s: np.ndarray
    pos_ned_m: np.ndarray
    vel_ned_mps: np.ndarray
    R_wb: np.ndarray  # n×3×3
    rates_body_rps: np.ndarray  # at the middle of the step ending at each frame
    unit_tilt_rad: np.ndarray
    unit_tilt_meas_rad: np.ndarray


def position(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """p, v, a (NED) at times t (n,), each n×3."""
    phase = np.outer(t, _POS_RAD_S) + _POS_PHASE
    p = _HOVER_NED_M + _POS_AMP_M * np.sin(phase)
    v = _POS_AMP_M * _POS_RAD_S * np.cos(phase)
    a = -_POS_AMP_M * _POS_RAD_S**2 * np.sin(phase)
    return p, v, a


def attitude(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """R_wb (n×3×3, ZYX Euler) and the body rates ω (n×3) at times t."""
    phase = np.outer(t, _EULER_RAD_S) + _EULER_PHASE
    roll, pitch, yaw = (_EULER_MEAN_RAD + _EULER_AMP_RAD * np.sin(phase)).T
    droll, dpitch, dyaw = (_EULER_AMP_RAD * _EULER_RAD_S * np.cos(phase)).T
    cr, sr, cp, sp, cy, sy = (np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch),
                              np.cos(yaw), np.sin(yaw))  # fmt: skip
    R = np.empty((len(t), 3, 3))
    R[:, 0] = np.stack([cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr], axis=1)
    R[:, 1] = np.stack([sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr], axis=1)
    R[:, 2] = np.stack([-sp, cp * sr, cp * cr], axis=1)
    rates = np.stack(
        [
            droll - dyaw * sp,
            dpitch * cr + dyaw * sr * cp,
            -dpitch * sr + dyaw * cr * cp,
        ],
        axis=1,
    )
    return R, rates


def unit_tilt(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each unit's tilt α_i and its rate α̇_i (n×4)."""
    phase = np.outer(t, np.full(4, _TILT_RAD_S)) + np.arange(4)
    return _TILT_AMP_RAD * np.sin(phase), _TILT_AMP_RAD * _TILT_RAD_S * np.cos(phase)


def _every(hz: float) -> int:
    return round(RATE_HZ / hz)


def generate(s: Scenario) -> tuple[list[SensorFrame], Truth]:
    """The frames an FC would receive over the scenario, and the truth to score them against."""
    rng = np.random.default_rng(s.seed)
    dt = 1.0 / RATE_HZ
    n = round(s.duration_s * RATE_HZ)
    t = np.arange(n) * dt
    mid = t - 0.5 * dt  # an IMU sample stands for the step that ends at its frame
    pos, vel, _ = position(t)
    _, _, acc_mid = position(mid)
    R, _ = attitude(t)
    R_mid, rates_mid = attitude(mid)
    specific_force = np.einsum("nji,nj->ni", R_mid, acc_mid - [0.0, 0.0, GRAVITY_MPS2])
    accel = specific_force + s.accel_bias_mps2 + rng.normal(0.0, s.accel_noise_mps2, (n, 3))
    gyro = rates_mid + s.gyro_bias_rps + rng.normal(0.0, s.gyro_noise_rps, (n, 3))
    mag = np.einsum("nji,j->ni", R, EARTH_FIELD_NED_GAUSS)
    mag += rng.normal(0.0, s.mag_noise_gauss, (n, 3))
    baro = -pos[:, 2] + rng.normal(0.0, s.baro_noise_m, n)
    gps_pos, gps_vel, _ = position(t - s.gps_delay_s)
    gps_pos = gps_pos + rng.normal(0.0, s.gps_pos_noise_m, (n, 3))
    gps_vel = gps_vel + rng.normal(0.0, s.gps_vel_noise_mps, (n, 3))
    tilt, tilt_rate = unit_tilt(t)
    tilt_late, _ = unit_tilt(t - dt)
    tilt_meas = tilt_late + np.array(s.tilt_bias_rad) + rng.normal(0.0, s.tilt_noise_rad, (n, 4))
    _, rates_now = attitude(t)
    unit_rate = rates_now @ ARM_AXES.T + tilt_rate
    unit_rate += rng.normal(0.0, s.unit_rate_noise_rps, (n, 4))
    frames = []
    offset = np.array(s.gps_offset_m)
    outliers = {round(x * RATE_HZ) for x in s.gps_outlier_at_s}
    for k in range(n):
        gps = None
        if k % _every(s.gps_hz) == 0 and not (
            s.gps_outage_s is not None and s.gps_outage_s[0] <= t[k] < s.gps_outage_s[1]
        ):
            shifted = (s.gps_offset_from_s is not None and t[k] >= s.gps_offset_from_s) or (
                k in outliers
            )
            gps = GpsSample(gps_pos[k] + offset if shifted else gps_pos[k], gps_vel[k], 3)
        frame = SensorFrame(
            time_s=float(t[k]),
            imu=ImuSample(accel[k], gyro[k]),
            units=UnitSample(tilt_meas[k], unit_rate[k]),
            mag=MagSample(mag[k]) if k % _every(s.mag_hz) == 0 else None,
            baro=BaroSample(float(baro[k])) if k % _every(s.baro_hz) == 0 else None,
            gps=gps,
        )
        if k in s.corrupt:
            frame = _corrupt(frame, s.corrupt[k])
        frames.append(frame)
    return frames, Truth(t, pos, vel, R, rates_mid, tilt, tilt_meas)


def _corrupt(frame: SensorFrame, fault: str) -> SensorFrame:
    """One named fault in one frame."""
    nan3 = np.full(3, np.nan)
    imu = frame.imu
    if fault == "accel_nan":
        return replace(frame, imu=ImuSample(nan3, imu.gyro_body_rps))
    if fault == "gyro_inf":
        return replace(frame, imu=ImuSample(imu.accel_body_mps2, np.array([0.0, np.inf, 0.0])))
    if fault == "accel_absurd":
        return replace(frame, imu=ImuSample(np.array([0.0, 0.0, -200.0]), imu.gyro_body_rps))
    if fault == "gyro_absurd":
        return replace(frame, imu=ImuSample(imu.accel_body_mps2, np.array([50.0, 0.0, 0.0])))
    if fault == "mag_missing":
        return replace(frame, mag=None)
    if fault == "mag_nan":
        return replace(frame, mag=MagSample(nan3))
    if fault == "baro_inf":
        return replace(frame, baro=BaroSample(math.inf))
    if fault == "gps_nan":
        return replace(frame, gps=GpsSample(nan3, nan3, 3))
    if fault == "unit_nan":
        return replace(frame, units=UnitSample(np.full(4, np.nan), frame.units.rate_rps))
    raise ValueError(f"unknown fault {fault!r}")
