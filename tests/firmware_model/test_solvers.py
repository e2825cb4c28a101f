"""The hand-written active-set solvers against SciPy on random problems."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import linprog, minimize

from firmware_model.allocators._box_qp import solve_box_qp
from firmware_model.allocators._lp_active_set import solve_lp

rng = np.random.default_rng(99)


@pytest.mark.parametrize("trial", range(100))
def test_active_set_lp_matches_highs(trial):
    n, m = 4, 16
    A = rng.normal(size=(m, n))
    x0 = rng.normal(size=n)
    b = A @ x0 + rng.uniform(0.1, 2.0, m)  # x0 strictly feasible
    A = np.vstack([A, np.eye(n), -np.eye(n)])  # a box keeps it bounded
    b = np.concatenate([b, x0 + 5.0, 5.0 - x0])
    c = rng.normal(size=n)
    result = solve_lp(c, A, b, x0)
    reference = linprog(c, A_ub=A, b_ub=b, bounds=[(None, None)] * n, method="highs")
    assert result.optimal
    assert np.all(A @ result.x <= b + 1e-9)
    assert c @ result.x == pytest.approx(reference.fun, abs=1e-8)


@pytest.mark.parametrize("trial", range(100))
def test_box_qp_matches_scipy(trial):
    n = 10
    G = rng.normal(size=(n, n))
    H = G @ G.T + 0.1 * np.eye(n)
    f = rng.normal(size=n) * 5
    lo, hi = -rng.uniform(0.1, 1.0, n), rng.uniform(0.1, 1.0, n)
    result = solve_box_qp(H, f, lo, hi, np.zeros(n))
    reference = minimize(
        lambda y: 0.5 * y @ H @ y + f @ y,
        np.zeros(n),
        jac=lambda y: H @ y + f,
        bounds=list(zip(lo, hi, strict=True)),
        method="L-BFGS-B",
        options={"ftol": 1e-15, "gtol": 1e-12, "maxiter": 10000},
    )
    assert result.optimal
    assert np.all(result.y >= lo) and np.all(result.y <= hi)
    value = 0.5 * result.y @ H @ result.y + f @ result.y
    assert value <= reference.fun + 1e-9
