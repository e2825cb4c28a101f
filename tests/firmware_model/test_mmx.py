"""MMX against an independent conic solver (Clarabel), on both of its paths."""

from __future__ import annotations

import math

import clarabel
import numpy as np
import pytest
from scipy import sparse

from firmware_model import KGF_N, AllocationFlags, AllocationInput, make_allocator
from firmware_model.allocators._enclosing_circle import enclosing_circle
from firmware_model.allocators._minmax_socp import solve_minmax_socp
from firmware_model.rotation import euler_to_rot

rng = np.random.default_rng(2025)


def _clarabel_minmax(p, blocks):
    """Optimal t of min t s.t. (t, p_i + B_i z) ∈ SOC(3), solved by Clarabel."""
    k = p.shape[0]
    A = np.zeros((3 * k, 3))
    b = np.zeros(3 * k)
    for i in range(k):
        A[3 * i, 2] = -1.0
        A[3 * i + 1 : 3 * i + 3, :2] = -blocks[i]
        b[3 * i + 1 : 3 * i + 3] = p[i]
    # N_W's zero entries carry ≈1e-19 of rounding; as sparse non-zeros they can stall
    # Clarabel's last digits (AlmostSolved), far below the 1e-6 the tests compare.
    A[np.abs(A) < 1e-15] = 0.0
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.tol_gap_abs = settings.tol_gap_rel = settings.tol_feas = 1e-10
    solver = clarabel.DefaultSolver(
        sparse.csc_matrix((3, 3)),
        np.array([0.0, 0.0, 1.0]),
        sparse.csc_matrix(A),
        b,
        [clarabel.SecondOrderConeT(3)] * k,
        settings,
    )
    solution = solver.solve()
    # About one problem in 1500 ends AlmostSolved (the reduced tolerances) at these 1e-10
    # settings; its t still agreed with ours to 1e-9 in every case seen, and the callers'
    # 1e-6 comparison is what judges it.
    assert str(solution.status) in ("Solved", "AlmostSolved")
    return solution.x[2]


def _random_wrenches(vehicle, count):
    """Wrenches of still hovers at random attitudes up to 45°, plus small moments."""
    mg = vehicle.body.mass_kg * vehicle.body.gravity_mps2
    wrenches = []
    while len(wrenches) < count:
        roll, pitch = rng.uniform(-math.radians(45), math.radians(45), 2)
        R = euler_to_rot(roll, pitch, rng.uniform(-math.pi, math.pi))
        force = -R.T @ np.array([0.0, 0.0, mg]) + rng.normal(0, 5, 3)
        wrenches.append(np.concatenate([force, rng.normal(0, 1.0, 3)]))
    return wrenches


def _input(vehicle):
    return AllocationInput(0.0, np.zeros(4), np.full(4, 20.0), 2 * vehicle.motor_limit_n)


def test_mmx_uses_the_circle_on_the_plus_cross(vehicle, eff):
    assert make_allocator("mmx", eff, vehicle).uses_circle


@pytest.mark.parametrize("path", ["circle", "socp"])
def test_mmx_matches_clarabel_on_random_feasible_wrenches(vehicle, eff, path):
    mmx = make_allocator("mmx", eff, vehicle)
    if path == "socp":
        mmx.block_scale = None
    feasible = 0
    for u_d in _random_wrenches(vehicle, 220):
        result = mmx.allocate(u_d, _input(vehicle))
        p = (eff.W_pinv @ u_d).reshape(4, 2)
        t_ref = _clarabel_minmax(p, mmx.blocks)
        assert result.thrust_n.max() == pytest.approx(t_ref, rel=1e-6)
        np.testing.assert_allclose(eff.W @ result.F, u_d, atol=1e-9)
        if not result.flags & AllocationFlags.INFEASIBLE:
            feasible += 1
    assert feasible >= 200


def test_general_socp_matches_clarabel_on_asymmetric_blocks():
    for _ in range(200):
        blocks = rng.normal(size=(4, 2, 2))
        p = rng.normal(size=(4, 2)) * 10
        result = solve_minmax_socp(p, blocks, np.zeros(2))
        t_ref = _clarabel_minmax(p, blocks)
        assert result.converged
        assert result.t == pytest.approx(t_ref, rel=1e-6)
        achieved = np.max(np.linalg.norm(p + blocks @ result.Z, axis=1))
        assert achieved == pytest.approx(t_ref, rel=1e-6)


def test_enclosing_circle_cases():
    assert enclosing_circle([(1.0, 1.0)] * 4) == (1.0, 1.0, 0.0)
    cx, cy, r = enclosing_circle([(0, 0), (2, 0), (1, 0.1), (1, -0.1)])
    assert (cx, cy, r) == pytest.approx((1, 0, 1))
    cx, cy, r = enclosing_circle([(0, 0), (2, 0), (1, math.sqrt(3)), (1, 0.5)])
    assert r == pytest.approx(2 / math.sqrt(3))


def test_mmx_static_45deg_pitch_balances_three_units_at_88deg(vehicle, eff):
    """docs/vehicle.md §2: 3.113 kgf on three units, units 1 and 3 tilted to 88.4°."""
    R = euler_to_rot(0.0, math.radians(45), 0.0)
    u_d = np.concatenate(
        [-vehicle.body.mass_kg * R.T @ [0, 0, vehicle.body.gravity_mps2], np.zeros(3)]
    )
    result = make_allocator("mmx", eff, vehicle).allocate(u_d, _input(vehicle))
    assert result.thrust_n.max() / KGF_N == pytest.approx(3.113, abs=2e-3)
    assert np.sum(result.thrust_n > result.thrust_n.max() * (1 - 1e-9)) == 3
    np.testing.assert_allclose(np.degrees(np.abs(result.tilt_rad[[0, 2]])), 88.4, atol=0.1)


def test_mmx_flags_a_wrench_no_allocation_can_meet(vehicle, eff):
    huge = np.array([0.0, 0.0, -4 * vehicle.body.mass_kg * vehicle.body.gravity_mps2, 0, 0, 0])
    result = make_allocator("mmx", eff, vehicle).allocate(huge, _input(vehicle))
    assert result.flags & AllocationFlags.INFEASIBLE
    assert np.all(np.isfinite(result.F))
