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

    def reset(self) -> None:
        """Forget the trust region too."""
        super().reset()
        self.trust_n = self.trust_max_n

    def lp(self, p: Vec, point: Linearisation, unit_limit_n: float) -> tuple[Vec, Vec, Vec, Vec]:
        """The LP as (c, A, b, x0) over x = [Z1, Z2, t, elastic], with a feasible start x0."""
        d = point.d
        # Linearised unit thrust: T_i(Z) = d_iᵀp_i + (B_iᵀd_i)ᵀ Z.
        base = np.einsum("ij,ij->i", d, p.reshape(-1, 2))
        slope = np.einsum("kji,kj->ki", self.blocks, d)
        minus_one, zero = -np.ones((4, 1)), np.zeros((4, 1))
        rows: list[Vec] = []
        rhs: list[Vec] = []
        if self.bounds_change:
            change = base - point.thrust_n
            rows += [np.hstack([slope, minus_one, zero]), np.hstack([-slope, minus_one, zero])]
            rhs += [-change, change]
            rows.append(np.hstack([slope, zero, minus_one]))  # T_i ≤ T_max, elastic
            rhs.append(unit_limit_n - base)
        else:
            rows.append(np.hstack([slope, minus_one, zero]))  # T_i ≤ t
            rhs.append(-base)
        rows.append(np.hstack([-slope, zero, minus_one]))  # T_i ≥ T_min, elastic
        rhs.append(base - self.min_thrust_n)
        limit = np.full(2, self.nullspace_limit_n)
        Z_prev = np.clip(self.Z, -limit, limit)
        on_z = np.hstack([np.eye(2), np.zeros((2, 2))])
        rows += [on_z, -on_z, on_z, -on_z]  # |Z| ≤ Z_max, |Z − Z_prev| ≤ r
        rhs += [limit, limit, Z_prev + self.trust_n, self.trust_n - Z_prev]
        rows.append(np.array([[0.0, 0.0, 0.0, -1.0]]))  # elastic ≥ 0
        rhs.append(np.zeros(1))
        A, b = np.vstack(rows), np.concatenate(rhs)
        x0 = np.array([Z_prev[0], Z_prev[1], 0.0, 0.0])
        t_rows = A[:, 2] < 0.0
        x0[2] = max(0.0, float((A @ x0 - b)[t_rows].max())) + 1.0
        x0[3] = max(0.0, float((A @ x0 - b).max())) + 1.0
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
