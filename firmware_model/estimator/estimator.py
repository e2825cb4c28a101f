"""The FC's state estimator: alignment, fault rejection, fusion schedule, GPS resets, output."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..effectiveness import Effectiveness
from ..rotation import Vec, euler_to_rot, rot_to_quat
from ..sensing import SensorFrame
from ..state import VehicleEstimate
from ..vehicle import Vehicle
from ._aiding import (
    GpsInnovation,
    ScalarInnovation,
    baro_innovation,
    fake_position_innovations,
    fuse_gps,
    fuse_scalar,
    gps_innovation,
    heading_error,
    heading_innovation,
)
from ._checks import baro_ok, gps_ok, imu_ok, mag_ok
from ._delay_buffer import DelayBuffer
from ._eskf import ANGLE, POS, VEL, ErrorStateFilter
from ._tilt_filter import UnitTiltFilter
from .params import EstimatorParams
from .status import EstimatorStatus

__all__ = ["Estimator"]

_UNAIDED_POS_STD_M = 10.0
"""Position uncertainty before the first GPS fix (the first fix then resets position)."""
_UNAIDED_VEL_STD_MPS = 2.0
"""Velocity uncertainty before the first GPS fix."""
_MAX_STEP_S = 0.1
"""Longest prediction step: a longer gap between frames is a pause, not motion to integrate."""


@dataclass
class _Tally:
    """Running counts and last test ratios behind `EstimatorStatus`."""

    imu_rejected: int = 0
    unit_rejected: int = 0
    mag_rejected: int = 0
    baro_rejected: int = 0
    gps_rejected: int = 0
    mag_gated: int = 0
    baro_gated: int = 0
    gps_pos_gated: int = 0
    gps_vel_gated: int = 0
    gps_resets: int = 0
    mag_ratio: float = math.nan
    baro_ratio: float = math.nan
    gps_pos_ratio: float = math.nan
    gps_vel_ratio: float = math.nan


class Estimator:
    """Body state by a 15-state error-state EKF, unit tilts by a complementary filter.

    Call `update` once per control step with that step's `SensorFrame`.
    """

    def __init__(self, params: EstimatorParams, vehicle: Vehicle) -> None:
        self._params = params  # read once: new parameters take a new Estimator
        self._nominal_dt_s = 1.0 / vehicle.rates.control_hz
        self._ekf = ErrorStateFilter(params, vehicle.body.gravity_mps2)
        # EKF steps every n-th control step, n nearest EKF2_PREDICT_US (at least 1).
        self._ekf_every = max(
            1, math.floor(params.predict_period_us * 1e-6 / self._nominal_dt_s + 0.5)
        )
        self._buffer = DelayBuffer(
            params.gps_delay_s + 2.0 * self._nominal_dt_s, self._nominal_dt_s
        )
        arm_axis = Effectiveness.from_geometry(vehicle.geometry).arm_axis
        self._tilt = UnitTiltFilter(arm_axis, params.tilt_tau_s)
        self.reset()

    def reset(self, q_wb: Vec | None = None, attitude_std_rad: float | None = None) -> None:
        """Start over. Without q_wb the next frames align from the accelerometer and the
        magnetometer; with it the attitude starts there (for tests: a known wrong attitude),
        with `attitude_std_rad` (default EKF2_ANGERR_INIT) of uncertainty per axis."""
        self._tally = _Tally()
        self._status: EstimatorStatus | None = None  # built when asked, until the next frame
        self._time_s: float | None = None
        self._imu: tuple[list[float], list[float]] | None = None
        self._rates = [0.0, 0.0, 0.0]
        self._tilt_aligned = self._yaw_aligned = self._gps_started = False
        self._last_gps_fusion_s = -math.inf
        self._gps_gated_since_s: float | None = None
        self._held_pos: tuple[float, float] | None = None  # fake position, while unaided
        self._buffer.clear()
        self._steps_to_ekf = self._ekf_every
        self._baro: ScalarInnovation | None = None
        self._heading: ScalarInnovation | None = None
        self._gps: GpsInnovation | None = None
        self._tilt.reset()
        self._ekf.set_nominal((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))
        self._ekf.P[:] = 0.0
        if q_wb is not None:
            w, x, y, z = (float(c) for c in q_wb / np.linalg.norm(q_wb))
            self._start((w, x, y, z), attitude_std_rad)
            self._yaw_aligned = True

    @property
    def params(self) -> EstimatorParams:
        """The parameters this estimator was built with."""
        return self._params

    @property
    def aligned(self) -> bool:
        """Roll, pitch and yaw are initialised."""
        return self._tilt_aligned and self._yaw_aligned

    @property
    def gps_fusion_age_s(self) -> float:
        """Seconds since GPS was last fused (inf before the first fix)."""
        if self._time_s is None:
            return math.inf
        return self._time_s - self._last_gps_fusion_s

    @property
    def gyro_bias_rps(self) -> Vec:
        """The estimated gyro bias b̂_g (body FRD)."""
        return np.array(self._ekf.gyro_bias)

    @property
    def accel_bias_mps2(self) -> Vec:
        """The estimated accelerometer bias b̂_a (body FRD)."""
        return np.array(self._ekf.accel_bias)

    @property
    def status(self) -> EstimatorStatus:
        """A snapshot of the estimator's health (built once a frame: the FC asks often)."""
        if self._status is None:
            self._status = self._build_status()
        return self._status

    def _build_status(self) -> EstimatorStatus:
        t, P = self._tally, self._ekf.P
        age = self.gps_fusion_age_s
        return EstimatorStatus(
            aligned=self.aligned,
            gps_fusion_age_s=age,
            dead_reckoning=self._gps_started and age > self._params.dead_reckoning_timeout_s,
            gps_reset_count=t.gps_resets,
            pos_horiz_accuracy_m=math.sqrt(float(P[POS, POS] + P[POS + 1, POS + 1])),
            pos_vert_accuracy_m=math.sqrt(float(P[POS + 2, POS + 2])),
            att_accuracy_rad=(
                math.sqrt(float(P[ANGLE, ANGLE])),
                math.sqrt(float(P[ANGLE + 1, ANGLE + 1])),
                math.sqrt(float(P[ANGLE + 2, ANGLE + 2])),
            ),
            imu_rejected_count=t.imu_rejected,
            unit_rejected_count=t.unit_rejected,
            mag_rejected_count=t.mag_rejected,
            baro_rejected_count=t.baro_rejected,
            gps_rejected_count=t.gps_rejected,
            mag_gated_count=t.mag_gated,
            baro_gated_count=t.baro_gated,
            gps_pos_gated_count=t.gps_pos_gated,
            gps_vel_gated_count=t.gps_vel_gated,
            mag_test_ratio=t.mag_ratio,
            baro_test_ratio=t.baro_ratio,
            gps_pos_test_ratio=t.gps_pos_ratio,
            gps_vel_test_ratio=t.gps_vel_ratio,
        )

    def update(self, frame: SensorFrame) -> VehicleEstimate:
        """Predict over the step from the IMU, fuse what else arrived, and report the estimate."""
        self._status = None
        dt_s = self._step(frame.time_s)
        accel = frame.imu.accel_body_mps2.tolist()
        gyro = frame.imu.gyro_body_rps.tolist()
        if imu_ok(accel, gyro):
            self._imu = (accel, gyro)
        else:
            self._tally.imu_rejected += 1
        ekf = self._ekf
        if self._imu is not None:
            accel, gyro = self._imu
            if not self._tilt_aligned:
                self._start(_level_quat(accel), None)
            elif dt_s > 0.0:
                ekf.predict_nominal(gyro, accel, dt_s)
            self._buffer.push(frame.time_s, ekf.pos, ekf.vel)
            if frame.baro is not None or frame.mag is not None or frame.gps is not None:
                self._receive(frame)
            self._steps_to_ekf -= 1
            if self._steps_to_ekf <= 0:
                self._steps_to_ekf = self._ekf_every
                self._ekf_step()
            bias = ekf.gyro_bias
            self._rates = [gyro[0] - bias[0], gyro[1] - bias[1], gyro[2] - bias[2]]
        units = frame.units
        good = self._tilt.update(
            units.tilt_rad.tolist(), units.rate_rps.tolist(), self._rates, dt_s
        )
        if not good:
            self._tally.unit_rejected += 1
        out = np.array(
            ekf.pos
            + ekf.vel
            + list(ekf.q)
            + self._rates
            + self._tilt.tilt_rad
            + self._tilt.rate_rps
        )
        return VehicleEstimate(
            pos_ned_m=out[0:3],
            vel_ned_mps=out[3:6],
            q_wb=out[6:10],
            rates_body_rps=out[10:13],
            unit_tilt_rad=out[13:17],
            unit_rate_rps=out[17:21],
        )

    def _step(self, time_s: float) -> float:
        """Seconds since the last frame (the nominal step for the first), at most _MAX_STEP_S."""
        last, self._time_s = self._time_s, time_s
        if last is None:
            return self._nominal_dt_s
        return min(max(time_s - last, 0.0), _MAX_STEP_S)

    def _start(self, q: tuple[float, float, float, float], attitude_std_rad: float | None) -> None:
        """Initial nominal state at attitude q, at rest at home, and its covariance."""
        p = self._params
        angle_std = p.angle_init_rad if attitude_std_rad is None else attitude_std_rad
        ekf = self._ekf
        ekf.set_nominal((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), q)
        std = (
            [_UNAIDED_POS_STD_M] * 3
            + [_UNAIDED_VEL_STD_MPS] * 3
            + [angle_std] * 3
            + [p.gyro_bias_init_rps] * 3
            + [p.accel_bias_init_mps2] * 3
        )
        ekf.P = np.diag(np.square(std))
        self._tilt_aligned = True

    def _receive(self, frame: SensorFrame) -> None:
        """Check this frame's baro, magnetometer and GPS samples and form their innovations."""
        ekf, tally, p = self._ekf, self._tally, self._params
        if frame.baro is not None:
            if baro_ok(frame.baro.height_m):
                self._baro = baro_innovation(ekf, frame.baro.height_m, p)
            else:
                tally.baro_rejected += 1
        if frame.mag is not None:
            field = frame.mag.field_body_gauss.tolist()
            if not mag_ok(field):
                tally.mag_rejected += 1
            elif not self._yaw_aligned:
                self._align_yaw(field)
            else:
                self._heading = heading_innovation(ekf, field, p)
        # As EKF2, no GPS aiding before the heading is known: with a wrong heading the fixes'
        # horizontal motion would be read as tilt and accelerometer bias.
        if frame.gps is not None and frame.gps.fix_type >= 3 and self._yaw_aligned:
            pos, vel = frame.gps.pos_ned_m.tolist(), frame.gps.vel_ned_mps.tolist()
            if not gps_ok(pos, vel):
                tally.gps_rejected += 1
            elif not self._gps_started:
                self._gps_started = True
                self._reset_to_gps(frame.time_s, pos, vel)
            else:
                self._gps = gps_innovation(ekf, self._buffer, frame.time_s, pos, vel, p.gps_delay_s)

    def _ekf_step(self) -> None:
        """Propagate the covariance, fuse what arrived since the last EKF step, inject."""
        ekf, tally = self._ekf, self._tally
        ekf.predict_covariance()
        fused = False
        if self._baro is not None:
            tally.baro_ratio = fuse_scalar(ekf, self._baro)
            tally.baro_gated += tally.baro_ratio > 1.0
            self._baro, fused = None, True
        if self._heading is not None:
            tally.mag_ratio = fuse_scalar(ekf, self._heading)
            tally.mag_gated += tally.mag_ratio > 1.0
            self._heading, fused = None, True
        fused = self._fuse_fake_position() or fused
        reset = False
        if self._gps is not None:
            reset = self._fuse_gps(self._gps)
            fused = True
        if fused:
            self._buffer.shift(ekf.dx[POS : VEL + 3].tolist())
            ekf.inject()
        if reset and self._gps is not None:
            self._reset_to_gps(self._gps.time_s, self._gps.pos, self._gps.vel)
        self._gps = None

    def _fuse_fake_position(self) -> bool:
        """Hold the horizontal position while nothing aids it (before the first fix, or GPS
        lost beyond EKF2_NOAID_TOUT), as EKF2; True if fused."""
        unaided = not self._gps_started or (
            self._time_s is not None
            and self._time_s - self._last_gps_fusion_s > self._params.no_aid_timeout_us * 1e-6
        )
        if not unaided:
            self._held_pos = None
            return False
        ekf = self._ekf
        if self._held_pos is None:
            self._held_pos = (ekf.pos[0], ekf.pos[1])
        for m in fake_position_innovations(ekf, self._held_pos, self._params):
            fuse_scalar(ekf, m)
        return True

    def _fuse_gps(self, m: GpsInnovation) -> bool:
        """Fuse a fix; True if position has stayed gated beyond EKF2_GPS_RST_T (reset to it)."""
        tally = self._tally
        outcome = fuse_gps(self._ekf, m, self._params)
        tally.gps_pos_ratio, tally.gps_vel_ratio = outcome.pos_test_ratio, outcome.vel_test_ratio
        tally.gps_vel_gated += not outcome.vel_fused
        if outcome.pos_fused or outcome.vel_fused:
            self._last_gps_fusion_s = m.time_s
        if outcome.pos_fused:
            self._gps_gated_since_s = None
            return False
        tally.gps_pos_gated += 1
        if self._gps_gated_since_s is None:
            self._gps_gated_since_s = m.time_s
        elif m.time_s - self._gps_gated_since_s > self._params.gps_reset_timeout_s:
            tally.gps_resets += 1
            return True
        return False

    def _reset_to_gps(self, time_s: float, pos: list[float], vel: list[float]) -> None:
        """Move position and velocity onto a fix (as EKF2 does), carried forward by the delay."""
        ekf, p = self._ekf, self._params
        past = self._buffer.at(time_s - p.gps_delay_s)
        shift = [z - x for z, x in zip(pos + vel, past, strict=True)]
        for i in range(3):
            ekf.pos[i] += shift[i]
            ekf.vel[i] += shift[3 + i]
        self._buffer.shift(shift)
        ekf.reset_block(POS, p.gps_pos_noise_m**2)
        ekf.reset_block(VEL, p.gps_vel_noise_mps**2)
        self._last_gps_fusion_s = time_s
        self._gps_gated_since_s = None

    def _align_yaw(self, field: list[float]) -> None:
        """Turn the heading onto the magnetometer's, keeping roll and pitch (a yaw reset)."""
        ekf = self._ekf
        error = heading_error(ekf, field, math.radians(self._params.mag_declination_deg))
        if error is None:
            return
        ekf.rotate_world(0.0, 0.0, -error[0])
        ekf.P[ANGLE + 2, :] = 0.0
        ekf.P[:, ANGLE + 2] = 0.0
        ekf.P[ANGLE + 2, ANGLE + 2] = self._params.angle_init_rad**2
        self._yaw_aligned = True


def _level_quat(accel: list[float]) -> tuple[float, float, float, float]:
    """Roll and pitch from gravity in one accelerometer sample (at rest it reads −g·R^T e_z)."""
    fx, fy, fz = accel
    roll = math.atan2(-fy, -fz)
    pitch = math.atan2(fx, math.hypot(fy, fz))
    w, x, y, z = rot_to_quat(euler_to_rot(roll, pitch, 0.0)).tolist()
    return (w, x, y, z)
