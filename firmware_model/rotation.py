"""Rotation helpers on SO(3): hat/vee maps, quaternions [w, x, y, z], Euler ZYX, Rodrigues."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "Vec",
    "euler_to_rot",
    "hat",
    "quat_to_rot",
    "rodrigues_align",
    "rot_to_euler",
    "rot_to_quat",
    "rot_y",
    "rows_to_euler",
    "vee",
]

Vec = NDArray[np.float64]


def hat(v: Vec) -> Vec:
    """Skew-symmetric matrix v^ with v^ w = v x w (the paper's ∧ operator)."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def vee(m: Vec) -> Vec:
    """Inverse of hat (the paper's ∨ operator), read from the skew part's lower triangle."""
    return np.array([m[2, 1], m[0, 2], m[1, 0]])


def quat_to_rot(q: Vec) -> Vec:
    """Rotation matrix R_wb of the unit quaternion q = [w, x, y, z] (body to world)."""
    w, x, y, z = q.tolist()  # plain floats: the same arithmetic, without numpy scalars' cost
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def rot_to_quat(R: Vec) -> Vec:
    """Unit quaternion [w, x, y, z] with w >= 0 of a rotation matrix (Shepperd's method)."""
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = R.tolist()  # floats: numpy scalars cost
    trace = r00 + r11 + r22
    if trace > 0.0:
        s = 2.0 * math.sqrt(1.0 + trace)
        q = (0.25 * s, (r21 - r12) / s, (r02 - r20) / s, (r10 - r01) / s)
    elif r00 > r11 and r00 > r22:
        s = 2.0 * math.sqrt(1.0 + r00 - r11 - r22)
        q = ((r21 - r12) / s, 0.25 * s, (r01 + r10) / s, (r02 + r20) / s)
    elif r11 > r22:
        s = 2.0 * math.sqrt(1.0 + r11 - r00 - r22)
        q = ((r02 - r20) / s, (r01 + r10) / s, 0.25 * s, (r12 + r21) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + r22 - r00 - r11)
        q = ((r10 - r01) / s, (r02 + r20) / s, (r12 + r21) / s, 0.25 * s)
    scale = (1.0 if q[0] >= 0.0 else -1.0) / math.sqrt(sum(v * v for v in q))
    return np.array([v * scale for v in q])


def euler_to_rot(roll_rad: float, pitch_rad: float, yaw_rad: float) -> Vec:
    """R_wb from aerospace ZYX Euler angles (yaw, then pitch, then roll)."""
    cr, sr = math.cos(roll_rad), math.sin(roll_rad)
    cp, sp = math.cos(pitch_rad), math.sin(pitch_rad)
    cy, sy = math.cos(yaw_rad), math.sin(yaw_rad)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def rot_to_euler(R: Vec) -> Vec:
    """Aerospace ZYX Euler angles [roll, pitch, yaw] of R_wb, in radians."""
    return np.array(rows_to_euler(R.tolist()))


def rows_to_euler(R: Sequence[Sequence[float]]) -> tuple[float, float, float]:
    """`rot_to_euler` of R_wb given as rows of plain floats, for per-step callers."""
    pitch = math.asin(max(-1.0, min(1.0, -R[2][0])))
    roll = math.atan2(R[2][1], R[2][2])
    yaw = math.atan2(R[1][0], R[0][0])
    return roll, pitch, yaw


def rot_y(angle_rad: float) -> Vec:
    """Right-handed rotation about the y axis (a unit's tilt about its arm, frame F_i^a → F_i)."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rodrigues_align(direction: Vec) -> Vec:
    """Rotation taking e_z onto the unit vector `direction` (eq. 13: I + a^ + a^2 (1 - c) / b^2).

    a = e_z x direction, b = |a|, c = e_z . direction. When direction is ±e_z the axis is
    undefined: +e_z gives I, −e_z a half turn about y (the unit's hinge axis).
    """
    a = np.array([-direction[1], direction[0], 0.0])
    b2 = a[0] * a[0] + a[1] * a[1]
    c = float(direction[2])
    if b2 < 1e-18:
        return np.eye(3) if c > 0.0 else np.diag([-1.0, 1.0, -1.0])
    a_hat = hat(a)
    rotation: Vec = np.eye(3) + a_hat + a_hat @ a_hat * ((1.0 - c) / b2)
    return rotation
