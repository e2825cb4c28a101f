"""Nullspace allocation (NS, §4.2): Z from the QP (31)–(33) at the slow rate, F = W⁺u_d + N_W Z.

Substituting the equality (33) for the slack s leaves a QP in y = [Δα, ΔT, Z] with only box
constraints (32): min ΔXᵀUΔX + sᵀVs + ZᵀHZ, s = p + N_W Z − G0 − G_α Δα − G_T ΔT.
"""

from __future__ import annotations

import math

import numpy as np

from ..effectiveness import UNIT_COUNT, Effectiveness
from ..rotation import Vec
from ..vehicle import Vehicle
from ._box_qp import solve_box_qp
from ._slow_nullspace import Linearisation, SlowNullspaceAllocator
from .base import AllocationFlags, AllocationInput

__all__ = ["NullspaceQP"]


class NullspaceQP(SlowNullspaceAllocator):
    """The paper's nullspace method: tilt and thrust changes both cost, limits are hard."""

    name = "ns"
    description = "nullspace QP on tilt and thrust changes, at the slow rate (§4.2)"

    def __init__(self, effectiveness: Effectiveness, vehicle: Vehicle) -> None:
        super().__init__(effectiveness, vehicle)
        params = vehicle.allocation
        self.tilt_limit_rad = math.radians(params.ns_tilt_limit_deg)
        self.thrust_margin = 1.0 - params.ns_thrust_margin_frac
        self.weights = np.concatenate(
            [
                np.full(UNIT_COUNT, params.ns_tilt_weight),
                np.full(UNIT_COUNT, params.ns_thrust_weight),
                np.full(2, params.ns_nullspace_weight),
            ]
        )
        self.slack_weight = params.ns_slack_weight

    def _solve_nullspace(
        self, p: Vec, point: Linearisation, inp: AllocationInput
    ) -> tuple[Vec, AllocationFlags]:
        n = 2 * UNIT_COUNT
        M = np.zeros((n, n + 2))
        for i in range(UNIT_COUNT):
            M[2 * i : 2 * i + 2, i] = -point.thrust_n[i] * point.e[i]  # −G_α
            M[2 * i : 2 * i + 2, UNIT_COUNT + i] = -point.d[i]  # −G_T
        M[:, n:] = self.eff.N_W
        residual0 = point.G0 - p  # s = M y − residual0
        H = 2.0 * (np.diag(self.weights) + self.slack_weight * M.T @ M)
        f = -2.0 * self.slack_weight * M.T @ residual0
        thrust_max = self.thrust_margin * inp.unit_limit_n
        lo = np.concatenate(
            [
                -self.tilt_limit_rad - point.tilt_rad,
                self.min_thrust_n - point.thrust_n,
                np.full(2, -self.nullspace_limit_n),
            ]
        )
        hi = np.concatenate(
            [
                self.tilt_limit_rad - point.tilt_rad,
                thrust_max - point.thrust_n,
                np.full(2, self.nullspace_limit_n),
            ]
        )
        y0 = np.concatenate([np.zeros(n), self.Z])
        result = solve_box_qp(H, f, lo, hi, y0)
        flags = AllocationFlags.NONE if result.optimal else AllocationFlags.NOT_CONVERGED
        return result.y[n:], flags
