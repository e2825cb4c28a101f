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


def solve_lp(c: Vec, A: Vec, b: Vec, x0: Vec, max_iter: int = 80, tol: float = 1e-9) -> LpResult:
    """Primal active set (the method the paper cites for its LP): every iterate stays feasible.

    Move along −c projected onto the working set's nullspace to the first blocking constraint
    and add it; at a point where −c lies in the span of the working normals, drop a constraint
    with a negative multiplier, or stop when none is (KKT: c + A_Wᵀλ = 0, λ ≥ 0). Degenerate
    problems can make that cycle; then the bounds are perturbed by distinct tiny amounts (which
    breaks the ties), solved again, and the final working set is solved exactly against the
    original bounds — accepted if that vertex is feasible and its multipliers are ≥ 0.
    """
    x, _, optimal, iterations = _active_set(c, A, b, x0, max_iter, tol)
    if optimal:
        return LpResult(x, True, iterations)
    scale = max(1.0, float(np.abs(b).max()))
    spread = (np.arange(1, len(b) + 1) * 0.6180339887) % 1.0 + 0.5
    _, pert_working, pert_optimal, more = _active_set(
        c, A, b + 1e-7 * scale * spread, x0, max_iter, tol
    )
    iterations += more
    if pert_optimal and len(pert_working) == A.shape[1]:
        Aw = A[pert_working]
        try:
            vertex = np.asarray(np.linalg.solve(Aw, b[pert_working]), dtype=np.float64)
            multipliers = np.linalg.solve(Aw.T, -c)
        except np.linalg.LinAlgError:
            return LpResult(x, False, iterations)
        c_scale = max(float(np.abs(c).max()), 1.0)
        if np.all(A @ vertex <= b + tol * scale) and np.all(multipliers >= -tol * c_scale):
            return LpResult(vertex, True, iterations)
    return LpResult(x, False, iterations)


def _active_set(
    c: Vec, A: Vec, b: Vec, x0: Vec, max_iter: int, tol: float
) -> tuple[Vec, list[int], bool, int]:
    x = np.array(x0, dtype=float)
    row_norm = np.linalg.norm(A, axis=1)
    working: list[int] = []
    c_scale = max(float(np.abs(c).max()), 1.0)
    for iteration in range(1, max_iter + 1):
        if working:
            Aw = A[working]
            try:
                y = np.linalg.solve(Aw @ Aw.T, Aw @ c)
            except np.linalg.LinAlgError:
                return x, working, False, iteration
            direction = Aw.T @ y - c
        else:
            y = np.zeros(0)
            direction = -c
        size = float(np.abs(direction).max())
        if size <= tol * c_scale:
            multipliers = -y
            worst = int(np.argmin(multipliers)) if working else -1
            if not working or multipliers[worst] >= -tol * c_scale:
                return x, working, True, iteration
            working.pop(worst)
            continue
        rate = A @ direction
        rate[working] = 0.0
        blocking = np.flatnonzero(rate > tol * size * np.maximum(row_norm, 1e-12))
        if blocking.size == 0:
            return x, working, False, iteration  # unbounded: cannot happen with a box on x
        steps = np.maximum((b - A @ x)[blocking], 0.0) / rate[blocking]
        order = np.argsort(steps, kind="stable")
        x = x + float(steps[order[0]]) * direction
        for row in blocking[order].tolist():
            if _independent(A, working, row, row_norm):
                working.append(row)
                break
    return x, working, False, max_iter


def _independent(A: Vec, working: list[int], row: int, row_norm: Vec) -> bool:
    """Whether A[row] adds a direction to the working rows' span."""
    if not working:
        return bool(row_norm[row] > 0.0)
    Aw = A[working]
    coefficients, *_ = np.linalg.lstsq(Aw.T, A[row], rcond=None)
    residual = A[row] - Aw.T @ coefficients
    return bool(np.linalg.norm(residual) > 1e-9 * row_norm[row])
