"""min over Z of max_i ‖p_i + B_i Z‖ for any 2×2 blocks B_i: a 3-variable SOCP, by log barrier."""

from __future__ import annotations

import math

import numpy as np

from ..rotation import Vec

__all__ = ["SocpResult", "solve_minmax_socp"]

_GROWTH = 12.0
_MAX_NEWTON = 60


class SocpResult:
    """Z, the optimal max-norm t, and whether the barrier reached its tolerance."""

    __slots__ = ("Z", "converged", "t")

    def __init__(self, Z: Vec, t: float, converged: bool) -> None:
        self.Z, self.t, self.converged = Z, t, converged


def solve_minmax_socp(
    p: Vec, blocks: Vec, z0: Vec, rel_tol: float = 1e-10, max_outer: int = 20
) -> SocpResult:
    """Minimise t subject to ‖p_i + B_i Z‖ ≤ t (p: k×2, blocks: k×2×2) from the start z0.

    Barrier −Σ log(t² − ‖a_i‖²) (parameter 2 per cone), Newton with a feasible backtracking
    line search, the weight on t grown until the duality gap 2k/s is below rel_tol · t.
    """
    k = p.shape[0]
    z = np.array(z0, dtype=float)
    t = max(float(np.max(np.linalg.norm(p + blocks @ z, axis=1))), 1e-9) * 1.5 + 1e-6
    x = np.array([z[0], z[1], t])
    scale = 2.0 * k / max(t, 1e-9)
    converged = False
    for _ in range(max_outer):
        x = _centre(p, blocks, x, scale)
        if 2.0 * k / scale <= rel_tol * max(x[2], 1e-12):
            converged = True
            break
        scale *= _GROWTH
    return SocpResult(x[:2].copy(), float(x[2]), converged)


def _centre(p: Vec, blocks: Vec, x: Vec, scale: float) -> Vec:
    for _ in range(_MAX_NEWTON):
        grad, hess = _derivatives(p, blocks, x, scale)
        step = -np.linalg.solve(hess, grad)
        decrement = -float(grad @ step)
        if decrement < 1e-14:
            break
        value = _objective(p, blocks, x, scale)
        length = 1.0
        while length > 1e-12:
            trial = x + length * step
            trial_value = _objective(p, blocks, trial, scale)
            if trial_value <= value - 0.25 * length * decrement:
                x = trial
                break
            length *= 0.5
        else:
            break
    return x


def _objective(p: Vec, blocks: Vec, x: Vec, scale: float) -> float:
    a = p + blocks @ x[:2]
    slack = x[2] ** 2 - np.einsum("ij,ij->i", a, a)
    if x[2] <= 0.0 or np.any(slack <= 0.0):
        return math.inf
    return float(scale * x[2] - np.sum(np.log(slack)))


def _derivatives(p: Vec, blocks: Vec, x: Vec, scale: float) -> tuple[Vec, Vec]:
    a = p + blocks @ x[:2]
    t = x[2]
    slack = t * t - np.einsum("ij,ij->i", a, a)
    grad = np.array([0.0, 0.0, scale])
    hess = np.zeros((3, 3))
    for i in range(p.shape[0]):
        d_slack = np.concatenate([-2.0 * blocks[i].T @ a[i], [2.0 * t]])
        dd_slack = np.zeros((3, 3))
        dd_slack[:2, :2] = -2.0 * blocks[i].T @ blocks[i]
        dd_slack[2, 2] = 2.0
        grad -= d_slack / slack[i]
        hess += np.outer(d_slack, d_slack) / slack[i] ** 2 - dd_slack / slack[i]
    return grad, hess
