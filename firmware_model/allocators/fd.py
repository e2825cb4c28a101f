"""Force decomposition (FD, §4.1): the least-squares F = W⁺u_d, blind to thrust limits."""

from __future__ import annotations

import numpy as np

from ..rotation import Vec
from .base import AllocationFlags, AllocationInput, Allocator

__all__ = ["ForceDecomposition"]


class ForceDecomposition(Allocator):
    """F = W⁺ u_d (eq. 25) with Z = 0; saturation is left to the motor clipping."""

    name = "fd"
    description = "force decomposition, F = W+ u_d (paper §4.1)"

    def _solve(self, u_d: Vec, inp: AllocationInput) -> tuple[Vec, Vec, AllocationFlags]:
        return self.eff.W_pinv @ u_d, np.zeros(2), AllocationFlags.NONE
