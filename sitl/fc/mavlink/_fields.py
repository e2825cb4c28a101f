"""Values fitted into MAVLink fields, so a diverged or hostile state still packs."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["FLOAT32_MAX", "INT16", "INT32", "UINT16", "clamped", "f32", "finite", "usec"]

UINT16 = 0xFFFF
INT16 = 0x7FFF
INT32 = 0x7FFFFFFF
_UINT64 = 0xFFFFFFFFFFFFFFFF
FLOAT32_MAX = float(np.finfo(np.float32).max)


def clamped(value: float, limit: int) -> int:
    """A finite value rounded into a signed integer field of ±limit."""
    return max(-limit, min(limit, round(value)))


def f32(value: float) -> float:
    """A value a float field can carry: clipped to float32's range (NaN stays NaN)."""
    return max(-FLOAT32_MAX, min(FLOAT32_MAX, value)) if math.isfinite(value) else value


def usec(time_s: float) -> int:
    """Microseconds for a uint64 field."""
    return max(0, min(_UINT64, round(time_s * 1e6)))


def finite(*values: Any) -> bool:
    """Whether every element of every array (or number) is finite."""
    return bool(np.all(np.isfinite(np.concatenate([np.ravel(v) for v in values]))))
