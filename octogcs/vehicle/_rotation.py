"""Quaternion [w, x, y, z] (body FRD to NED) to Euler ZYX angles, the MAVLink convention."""

from __future__ import annotations

import math
from collections.abc import Sequence

__all__ = ["quat_to_euler", "wrap_pi"]


def quat_to_euler(q: Sequence[float]) -> tuple[float, float, float]:
    """Roll, pitch, yaw in radians."""
    w, x, y, z = q
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return roll, pitch, yaw


def wrap_pi(angle_rad: float) -> float:
    """The angle in (-π, π]."""
    return math.atan2(math.sin(angle_rad), math.cos(angle_rad))
