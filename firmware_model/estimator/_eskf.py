"""The 15-state error-state Kalman filter: nominal state, covariance, prediction, scalar fusion.

Error state δx = [δp, δv, δθ, δb_g, δb_a] (NED, NED, world-frame rotation, body, body), as in
PX4 EKF2: the true attitude is Exp(δθ) ⊗ q, so a heading error is δθ_z alone (docs/estimator.md).
"""

from __future__ import annotations

import math

import numpy as np

from ..rotation import Vec
from .params import EstimatorParams

__all__ = ["ACCEL_BIAS", "ANGLE", "GYRO_BIAS", "POS", "STATE_COUNT", "VEL", "ErrorStateFilter"]

STATE_COUNT = 15
POS, VEL, ANGLE, GYRO_BIAS, ACCEL_BIAS = 0, 3, 6, 9, 12  # first index of each error block

Floats3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]
Rotation = tuple[float, float, float, float, float, float, float, float, float]


def rotation_of(q: Quat) -> Rotation:
    """R_wb of the unit quaternion [w, x, y, z], row-major, in plain floats."""
    w, x, y, z = q
    return (
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - w * z),
        2.0 * (x * z + w * y),
        2.0 * (x * y + w * z),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - w * x),
        2.0 * (x * z - w * y),
        2.0 * (y * z + w * x),
        1.0 - 2.0 * (x * x + y * y),
    )


def quat_multiply(a: Quat, b: Quat) -> Quat:
    """Hamilton product a ⊗ b, normalised (the filter's quaternions stay unit)."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    w = aw * bw - ax * bx - ay * by - az * bz
    x = aw * bx + ax * bw + ay * bz - az * by
    y = aw * by - ax * bz + ay * bw + az * bx
    z = aw * bz + ax * by - ay * bx + az * bw
    n = 1.0 / math.sqrt(w * w + x * x + y * y + z * z)
    return (w * n, x * n, y * n, z * n)


def quat_exp(rx: float, ry: float, rz: float) -> Quat:
    """Exp of a rotation vector: the unit quaternion turning by |r| about r."""
    angle = math.sqrt(rx * rx + ry * ry + rz * rz)
    if angle < 1e-12:
        return (1.0, 0.5 * rx, 0.5 * ry, 0.5 * rz)
    s = math.sin(0.5 * angle) / angle
    return (math.cos(0.5 * angle), rx * s, ry * s, rz * s)


def _block_indices(row: int, col: int) -> list[int]:
    return [(row + i) * STATE_COUNT + col + j for i in range(3) for j in range(3)]


class ErrorStateFilter:
    """Nominal p, v, q, b_g, b_a in plain floats; the 15×15 covariance P of δx in numpy."""

    def __init__(self, params: EstimatorParams, gravity_mps2: float) -> None:
        self.gravity_mps2 = gravity_mps2
        # PX4 EKF2's discrete process noise: (noise·Δt)² per step, for the IMU and the biases.
        self._noise_rate = np.array(
            [0.0] * 3
            + [params.accel_noise_mps2**2] * 3
            + [params.gyro_noise_rps**2] * 3
            + [params.gyro_bias_noise_rps2**2] * 3
            + [params.accel_bias_noise_mps3**2] * 3
        )
        self._noise_dt_s = -1.0
        self._noise = np.zeros(STATE_COUNT)
        self._diagonal = np.arange(STATE_COUNT) * (STATE_COUNT + 1)
        # F = I + A·Δt is the identity but for δp←δv and three 3×3 blocks set at each step.
        self._F = np.eye(STATE_COUNT)
        self._F_blocks = np.array(
            _block_indices(VEL, ANGLE)
            + _block_indices(VEL, ACCEL_BIAS)
            + _block_indices(ANGLE, GYRO_BIAS)
        )
        self._F_pos_vel = np.array([i * (STATE_COUNT + 1) + VEL for i in range(3)])
        self.P = np.zeros((STATE_COUNT, STATE_COUNT))
        self.dx = np.zeros(STATE_COUNT)
        self.set_nominal((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))

    def set_nominal(self, pos: Floats3, vel: Floats3, q: Quat) -> None:
        """Nominal state at pos, vel, q with zero biases (the covariance is set apart)."""
        self.pos: list[float] = list(pos)
        self.vel: list[float] = list(vel)
        self.q: Quat = q
        self.gyro_bias: list[float] = [0.0, 0.0, 0.0]
        self.accel_bias: list[float] = [0.0, 0.0, 0.0]
        self.R: Rotation = rotation_of(q)
        self.force_world: Floats3 = (0.0, 0.0, -self.gravity_mps2)
        self._force_sum = [0.0, 0.0, 0.0]
        self._pending_dt_s = 0.0
        self.dx[:] = 0.0

    def predict_nominal(self, gyro: list[float], accel: list[float], dt_s: float) -> None:
        """Integrate the nominal state over one IMU sample (every control step, plain floats)."""
        bgx, bgy, bgz = self.gyro_bias
        bax, bay, baz = self.accel_bias
        fx, fy, fz = accel[0] - bax, accel[1] - bay, accel[2] - baz
        r00, r01, r02, r10, r11, r12, r20, r21, r22 = self.R
        awx = r00 * fx + r01 * fy + r02 * fz
        awy = r10 * fx + r11 * fy + r12 * fz
        awz = r20 * fx + r21 * fy + r22 * fz
        self.force_world = (awx, awy, awz)
        ax, ay, az = awx, awy, awz + self.gravity_mps2
        p, v = self.pos, self.vel
        half_dt2 = 0.5 * dt_s * dt_s
        p[0] += v[0] * dt_s + ax * half_dt2
        p[1] += v[1] * dt_s + ay * half_dt2
        p[2] += v[2] * dt_s + az * half_dt2
        v[0] += ax * dt_s
        v[1] += ay * dt_s
        v[2] += az * dt_s
        # q ⊗ Exp(ω Δt), written out: this runs every control step.
        rx, ry, rz = (gyro[0] - bgx) * dt_s, (gyro[1] - bgy) * dt_s, (gyro[2] - bgz) * dt_s
        angle = math.sqrt(rx * rx + ry * ry + rz * rz)
        if angle < 1e-12:
            dw, k = 1.0, 0.5
        else:
            dw, k = math.cos(0.5 * angle), math.sin(0.5 * angle) / angle
        dx, dy, dz = rx * k, ry * k, rz * k
        w, x, y, z = self.q
        qw = w * dw - x * dx - y * dy - z * dz
        qx = w * dx + x * dw + y * dz - z * dy
        qy = w * dy - x * dz + y * dw + z * dx
        qz = w * dz + x * dy - y * dx + z * dw
        n = 1.0 / math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
        self.q = q = (qw * n, qx * n, qy * n, qz * n)
        self.R = rotation_of(q)
        s = self._force_sum
        s[0] += awx * dt_s
        s[1] += awy * dt_s
        s[2] += awz * dt_s
        self._pending_dt_s += dt_s

    def predict_covariance(self) -> None:
        """P = F P Fᵀ + Q over the steps since the last call, with their mean specific force.

        Run at the EKF rate, not every step (as EKF2, EKF2_PREDICT_US): first order in Δt.
        """
        dt_s = self._pending_dt_s
        if dt_s <= 0.0:
            return
        s = self._force_sum
        fx, fy, fz = s[0] / dt_s, s[1] / dt_s, s[2] / dt_s
        self._force_sum = [0.0, 0.0, 0.0]
        self._pending_dt_s = 0.0
        r00, r01, r02, r10, r11, r12, r20, r21, r22 = self.R
        # Error dynamics (global δθ): δv̇ = −[R f]× δθ − R δb_a, δθ̇ = −R δb_g, δṗ = δv.
        m = -dt_s
        self._F.flat[self._F_blocks] = (
            0.0, -m * fz, m * fy, m * fz, 0.0, -m * fx, -m * fy, m * fx, 0.0,
            m * r00, m * r01, m * r02, m * r10, m * r11, m * r12, m * r20, m * r21, m * r22,
            m * r00, m * r01, m * r02, m * r10, m * r11, m * r12, m * r20, m * r21, m * r22,
        )  # fmt: skip
        if dt_s != self._noise_dt_s:
            self._F.flat[self._F_pos_vel] = dt_s
            self._noise = self._noise_rate * (dt_s * dt_s)
            self._noise_dt_s = dt_s
        F = self._F
        P = F @ self.P @ F.T
        P.flat[self._diagonal] += self._noise
        self.P = P

    def fuse(self, h: Vec, pht: Vec, variance: float, innovation: float) -> None:
        """Sequential scalar update given P hᵀ and S: δx += K(y − h δx), P −= K S Kᵀ
        (symmetrised in `inject`), K = P hᵀ / S."""
        gain = pht * (1.0 / variance)
        self.dx += gain * (innovation - float(h @ self.dx))
        self.P -= np.multiply.outer(gain, pht)

    def inject(self) -> None:
        """Move δx into the nominal state and zero it; symmetrise P after the updates."""
        d = self.dx.tolist()
        p, v, bg, ba = self.pos, self.vel, self.gyro_bias, self.accel_bias
        for i in range(3):
            p[i] += d[POS + i]
            v[i] += d[VEL + i]
            bg[i] += d[GYRO_BIAS + i]
            ba[i] += d[ACCEL_BIAS + i]
        self.rotate_world(d[ANGLE], d[ANGLE + 1], d[ANGLE + 2])
        self.dx[:] = 0.0
        P = self.P
        self.P = 0.5 * (P + P.T)

    def rotate_world(self, rx: float, ry: float, rz: float) -> None:
        """q ← Exp(r) ⊗ q: turn the attitude by a world-frame rotation vector."""
        self.q = quat_multiply(quat_exp(rx, ry, rz), self.q)
        self.R = rotation_of(self.q)

    def reset_block(self, start: int, variance: float) -> None:
        """Forget one 3-state block's correlations and give it an independent variance."""
        self.P[start : start + 3, :] = 0.0
        self.P[:, start : start + 3] = 0.0
        for i in range(start, start + 3):
            self.P[i, i] = variance
