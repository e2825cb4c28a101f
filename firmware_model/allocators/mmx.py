"""Exact min–max (MMX, this project): minimise the largest unit thrust over the nullspace, exactly.

minimise over Z  max_i ‖F_i(W⁺u_d + N_W Z)‖₂ — the convex problem the paper's LP linearises.
When every 2×2 block B_i of N_W is c times an orthogonal matrix (the symmetric "+" cross), then
‖p_i + B_i Z‖ = c ‖Z − q_i‖ with q_i = −B_iᵀp_i / c², and the optimum is the centre of the
smallest circle enclosing the four q_i: exact, tens of flops. Other geometries take a small SOCP.
"""

from __future__ import annotations

import numpy as np

from ..effectiveness import UNIT_COUNT, Effectiveness
from ..rotation import Vec
from ..vehicle import Vehicle
from ._enclosing_circle import enclosing_circle
from ._minmax_socp import solve_minmax_socp
from .base import AllocationFlags, AllocationInput, Allocator

__all__ = ["ExactMinMax"]

_ORTHOGONAL_TOL = 1e-9


class ExactMinMax(Allocator):
    """Z* = argmin max_i ‖F_i‖ every control step; no linearisation, no warm-start drift."""

    name = "mmx"
    description = "exact min-max of unit thrust over the nullspace (smallest enclosing circle)"

    def __init__(self, effectiveness: Effectiveness, vehicle: Vehicle) -> None:
        super().__init__(effectiveness, vehicle)
        self.blocks = effectiveness.unit_blocks
        self.block_scale = _common_orthogonal_scale(self.blocks)
        self.uses_circle = self.block_scale is not None

    def _solve(self, u_d: Vec, inp: AllocationInput) -> tuple[Vec, Vec, AllocationFlags]:
        p = self.eff.W_pinv @ u_d
        flags = AllocationFlags.NONE
        if self.block_scale is not None:
            Z, peak = self._circle(p, self.block_scale)
        else:
            result = solve_minmax_socp(p.reshape(UNIT_COUNT, 2), self.blocks, np.zeros(2))
            Z, peak = result.Z, result.t
            if not result.converged:
                flags |= AllocationFlags.NOT_CONVERGED
        if peak > inp.unit_limit_n:
            flags |= AllocationFlags.INFEASIBLE
        return p + self.eff.N_W @ Z, Z, flags

    def _circle(self, p: Vec, scale: float) -> tuple[Vec, float]:
        inv = 1.0 / (scale * scale)
        points = []
        for i in range(UNIT_COUNT):
            (b00, b01), (b10, b11) = self.blocks[i].tolist()
            ps, pc = float(p[2 * i]), float(p[2 * i + 1])
            points.append((-(b00 * ps + b10 * pc) * inv, -(b01 * ps + b11 * pc) * inv))
        cx, cy, radius = enclosing_circle(points)
        return np.array([cx, cy]), scale * radius


def _common_orthogonal_scale(blocks: Vec) -> float | None:
    """c if every block satisfies B_iᵀB_i = c² I with one c, else None."""
    grams = np.einsum("kji,kjl->kil", blocks, blocks)
    c2 = float(grams[0, 0, 0])
    if c2 <= 0.0 or not np.allclose(grams, c2 * np.eye(2), rtol=0.0, atol=_ORTHOGONAL_TOL):
        return None
    return float(np.sqrt(c2))
