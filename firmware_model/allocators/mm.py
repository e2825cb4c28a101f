"""Min–max LP (MM, §5.1): the LP (43)–(45), solved by active set at the slow rate.

Eliminating Δα, ΔT and s (taken as 0) from the equality (45) leaves three variables (Z, t):
ΔT_i = d_iᵀ(p_i + B_i Z) − T0_i and Δα_i = e_iᵀ(p_i + B_i Z − G0_i) / T0_i. The printed
objective (37) is max_i |ΔT_i|; §5's text asks to "minimise the maximum thrust". We read it
as the text says — t ≥ T0_i + ΔT_i, the linearised unit thrust — because only that balances
the units; `MinMaxChangeLP` ("mmdt") keeps the printed objective for comparison
(docs/allocation.md). A trust region on Z (our addition) keeps each step where the
linearisation holds; an elastic variable keeps the LP feasible whatever the state.
"""

from __future__ import annotations

import numpy as np

from ..effectiveness import Effectiveness
from ..rotation import Vec
from ..vehicle import Vehicle
from ._lp_active_set import solve_lp
from ._slow_nullspace import Linearisation, SlowNullspaceAllocator
from .base import AllocationFlags, AllocationInput

__all__ = ["MinMaxChangeLP", "MinMaxLP"]

_ELASTIC_COST = 1e3
"""Cost per newton of violating T_min or T_max: feasibility first, then the objective."""


class MinMaxLP(SlowNullspaceAllocator):
    """min t s.t. linearised T_i ≤ t, T_min ≤ T_i, |Z| ≤ Z_max, |Z − Z_prev| ≤ r."""

    name = "mm"
    description = "min-max LP of linearised unit thrust, active set at the slow rate (§5.1)"
    bounds_change = False  # the objective bounds the thrust itself, not its change

    def __init__(self, effectiveness: Effectiveness, vehicle: Vehicle) -> None:
        super().__init__(effectiveness, vehicle)
        params = vehicle.allocation
        self.trust_max_n = params.mm_trust_region_max_n
        self.trust_min_n = params.mm_trust_region_min_n
        self.trust_n = self.trust_max_n
        self._A, self._slope_rows = self._template()

    def reset(self) -> None:
        """Forget the trust region too."""
        super().reset()
        self.trust_n = self.trust_max_n

    def _template(self) -> tuple[Vec, list[tuple[int, float]]]:
        """The LP's constant rows, and where (row offset, sign) the unit thrust slopes go.

        Rows over x = [Z1, Z2, t, elastic], in blocks of four units:
        mm:   T_i ≤ t;            T_i ≥ T_min (elastic);
        mmdt: ΔT_i ≤ t; −ΔT_i ≤ t; T_i ≤ T_max (elastic); T_i ≥ T_min (elastic);
        then |Z| ≤ Z_max, |Z − Z_prev| ≤ r and elastic ≥ 0.
        """
        thrust_blocks: list[tuple[int, int]] = (  # (sign of the slope, column of the −1)
            [(1, 2), (-1, 2), (1, 3), (-1, 3)] if self.bounds_change else [(1, 2), (-1, 3)]
        )
        A = np.zeros((4 * len(thrust_blocks) + 9, 4))
        slope_rows = []
        for k, (sign, column) in enumerate(thrust_blocks):
            A[4 * k : 4 * k + 4, column] = -1.0
            slope_rows.append((4 * k, float(sign)))
        z_rows = 4 * len(thrust_blocks)
        for j, z_sign in enumerate((1.0, -1.0, 1.0, -1.0)):
            A[z_rows + 2 * j, 0] = A[z_rows + 2 * j + 1, 1] = z_sign
        A[-1, 3] = -1.0
        return A, slope_rows

    def lp(self, p: Vec, point: Linearisation, unit_limit_n: float) -> tuple[Vec, Vec, Vec, Vec]:
        """The LP as (c, A, b, x0) over x = [Z1, Z2, t, elastic], with a feasible start x0."""
        # Linearised unit thrust: T_i(Z) = d_iᵀp_i + (B_iᵀd_i)ᵀ Z.
        base = np.einsum("ij,ij->i", point.d, p.reshape(-1, 2))
        slope = np.einsum("kji,kj->ki", self.blocks, point.d)
        A = self._A.copy()
        for row, sign in self._slope_rows:
            A[row : row + 4, :2] = sign * slope
        if self.bounds_change:
            change = base - point.thrust_n
            thrust_rhs = [-change, change, unit_limit_n - base, base - self.min_thrust_n]
        else:
            thrust_rhs = [-base, base - self.min_thrust_n]
        limit = np.full(2, self.nullspace_limit_n)
        Z_prev = np.clip(self.Z, -limit, limit)
        b = np.concatenate(
            [*thrust_rhs, limit, limit, Z_prev + self.trust_n, self.trust_n - Z_prev, [0.0]]
        )
        x0 = np.array([Z_prev[0], Z_prev[1], 0.0, 0.0])
        t_rows = A[:, 2] < 0.0
        x0[2] = max(0.0, float((A @ x0 - b)[t_rows].max()))
        x0[3] = max(0.0, float((A @ x0 - b).max()))
        return np.array([0.0, 0.0, 1.0, _ELASTIC_COST]), A, b, x0

    def _solve_nullspace(
        self, p: Vec, point: Linearisation, inp: AllocationInput
    ) -> tuple[Vec, AllocationFlags]:
        result = solve_lp(*self.lp(p, point, inp.unit_limit_n))
        Z = result.x[:2]
        flags = AllocationFlags.NONE
        if not result.optimal:
            flags |= AllocationFlags.NOT_CONVERGED
        if result.x[3] > 1e-6:
            flags |= AllocationFlags.INFEASIBLE
        step = float(np.abs(Z - self.Z).max())
        self.trust_n = min(self.trust_max_n, max(self.trust_min_n, 2.0 * step))
        return Z, flags


class MinMaxChangeLP(MinMaxLP):
    """The printed objective (37): min max_i |ΔT_i|, with T_min ≤ T_i ≤ T_max (elastic)."""

    name = "mmdt"
    description = "min-max LP with the printed objective max|dT_i| (eq. 37 read literally)"
    bounds_change = True
