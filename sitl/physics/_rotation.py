"""NED → body rotation in plain floats, for the derivative and the sensors' hot paths."""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["to_body"]


def to_body(q: Sequence[float], v: Sequence[float]) -> list[float]:
    """R(q)^T v for q = [w, x, y, z] body → NED: a NED vector in body axes."""
    w, x, y, z = q
    vx, vy, vz = v
    return [
        (1 - 2 * (y * y + z * z)) * vx + 2 * (x * y + w * z) * vy + 2 * (x * z - w * y) * vz,
        2 * (x * y - w * z) * vx + (1 - 2 * (x * x + z * z)) * vy + 2 * (y * z + w * x) * vz,
        2 * (x * z + w * y) * vx + 2 * (y * z - w * x) * vy + (1 - 2 * (x * x + y * y)) * vz,
    ]
