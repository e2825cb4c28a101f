"""A small dense primal active-set LP solver: min cᵀx s.t. A x ≤ b, from a feasible start."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..rotation import Vec

__all__ = ["LpResult", "solve_lp"]


@dataclass(frozen=True)
class LpResult:
    """The last feasible iterate, and whether it satisfies the optimality conditions."""

    x: Vec
    optimal: bool
    iterations: int


def solve_lp(c: Vec, A: Vec, b: Vec, x0: Vec, max_iter: int = 60, tol: float = 1e-9) -> LpResult:
    """Primal active set (the method the paper cites for its LP): every iterate stays feasible.

    Move along −c projected onto the working set's nullspace to the first blocking constraint
    and add it; at a point where −c lies in the span of the working normals, drop the constraint
    with the most negative multiplier, or stop when none is negative (KKT: c + A_Wᵀλ = 0, λ ≥ 0).
    """
    x = np.array(x0, dtype=float)
    working: list[int] = []
    c_scale = max(float(np.abs(c).max()), 1.0)
    for iteration in range(1, max_iter + 1):
        if working:
            Aw = A[working]
            y = np.linalg.solve(Aw @ Aw.T, Aw @ c)
            direction = Aw.T @ y - c
        else:
            y = np.zeros(0)
            direction = -c
        if float(np.abs(direction).max()) <= tol * c_scale:
            multipliers = -y
            worst = int(np.argmin(multipliers)) if working else -1
            if not working or multipliers[worst] >= -tol * c_scale:
                return LpResult(x, True, iteration)
            working.pop(worst)
            continue
        rate = A @ direction
        slack = b - A @ x
        rate[working] = 0.0
        blocking = np.flatnonzero(rate > tol * float(np.abs(direction).max()))
        if blocking.size == 0:
            return LpResult(x, False, iteration)  # unbounded: cannot happen with a box on x
        steps = np.maximum(slack[blocking], 0.0) / rate[blocking]
        pick = int(np.argmin(steps))
        x = x + steps[pick] * direction
        working.append(int(blocking[pick]))
    return LpResult(x, False, max_iter)
