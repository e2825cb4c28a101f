"""A small dense active-set solver for box-constrained QPs: min ½yᵀHy + fᵀy, lo ≤ y ≤ hi."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..rotation import Vec

__all__ = ["BoxQpResult", "solve_box_qp"]


@dataclass(frozen=True)
class BoxQpResult:
    """The last feasible iterate and whether it met the KKT conditions."""

    y: Vec
    optimal: bool
    iterations: int


def solve_box_qp(
    H: Vec, f: Vec, lo: Vec, hi: Vec, y0: Vec, max_iter: int = 40, tol: float = 1e-10
) -> BoxQpResult:
    """Primal active set for a positive-definite H: free variables solve the reduced system,
    a step stops at the first bound it meets, and a bound whose multiplier has the wrong sign
    is released.
    """
    n = f.size
    y = np.clip(y0, lo, hi)
    at_lo = y <= lo
    at_hi = y >= hi
    for iteration in range(1, max_iter + 1):
        free = ~(at_lo | at_hi)
        target = y.copy()
        if free.any():
            fixed = ~free
            rhs = -f[free] - H[np.ix_(free, fixed)] @ y[fixed]
            target[free] = np.linalg.solve(H[np.ix_(free, free)], rhs)
        step = target - y
        ratio = np.ones(n)
        up, down = step > tol, step < -tol
        ratio[up] = (hi[up] - y[up]) / step[up]
        ratio[down] = (lo[down] - y[down]) / step[down]
        length = float(min(1.0, ratio.min()))
        y = y + length * step
        if length < 1.0:
            hit = int(np.argmin(ratio))
            if step[hit] > 0:
                y[hit], at_hi[hit] = hi[hit], True
            else:
                y[hit], at_lo[hit] = lo[hit], True
            continue
        gradient = H @ y + f
        wrong = np.where(at_lo, -gradient, 0.0) + np.where(at_hi, gradient, 0.0)
        worst = int(np.argmax(wrong))
        if wrong[worst] <= tol * max(1.0, float(np.abs(f).max())):
            return BoxQpResult(y, True, iteration)
        at_lo[worst] = at_hi[worst] = False
    return BoxQpResult(y, False, max_iter)
