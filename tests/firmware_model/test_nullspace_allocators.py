"""NS and MM: their slow-rate schedule, their optimisation problems, and where they settle."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import linprog

from firmware_model import AllocationFlags, AllocationInput, make_allocator
from firmware_model.allocators._lp_active_set import solve_lp
from firmware_model.allocators._slow_nullspace import Linearisation
from firmware_model.rotation import euler_to_rot

rng = np.random.default_rng(3)


def _still_wrench(vehicle, roll_deg, pitch_deg):
    R = euler_to_rot(math.radians(roll_deg), math.radians(pitch_deg), 0.0)
    g = np.array([0.0, 0.0, vehicle.body.gravity_mps2])
    return np.concatenate([-vehicle.body.mass_kg * R.T @ g, np.zeros(3)])


def _input(vehicle, time_s=0.0):
    return AllocationInput(time_s, np.zeros(4), np.full(4, 21.6), 2 * vehicle.motor_limit_n)


def _settle(allocator, vehicle, u_d, seconds=4.0):
    dt = 1.0 / vehicle.rates.control_hz
    result = None
    for k in range(round(seconds / dt)):
        result = allocator.allocate(u_d, _input(vehicle, k * dt))
    return result


def test_mm_lp_satisfies_every_constraint_it_claims(vehicle, eff):
    mm = make_allocator("mm", eff, vehicle)
    limit = 2 * vehicle.motor_limit_n
    for _ in range(200):
        tilt = rng.uniform(-1.4, 1.4, 4)
        thrust = rng.uniform(5.0, 33.0, 4)
        mm.Z = rng.uniform(-20, 20, 2)
        mm.trust_n = rng.uniform(0.05, 3.0)
        point = Linearisation(tilt, thrust)
        p = eff.W_pinv @ (_still_wrench(vehicle, *rng.uniform(-40, 40, 2)) + rng.normal(0, 3, 6))
        c, A, b, x0 = mm.lp(p, point, limit)
        assert np.all(A @ x0 <= b + 1e-12), "the start must be feasible"
        result = solve_lp(c, A, b, x0)
        reference = linprog(c, A_ub=A, b_ub=b, bounds=[(None, None)] * 4, method="highs")
        assert result.optimal
        assert c @ result.x == pytest.approx(reference.fun, rel=1e-9, abs=1e-9)
        Z, t, elastic = result.x[:2], result.x[2], result.x[3]
        # T_i linearised at α0: ∂T/∂(Fs, Fc) = (sin α0, cos α0), written out, not point.d.
        direction = np.column_stack([np.sin(tilt), np.cos(tilt)])
        linear_thrust = np.einsum("ij,ij->i", direction, (p + eff.N_W @ Z).reshape(4, 2))
        assert t == pytest.approx(linear_thrust.max(), abs=1e-9)  # t is the max thrust
        assert np.all(linear_thrust >= mm.min_thrust_n - elastic - 1e-9)
        assert np.all(np.abs(Z) <= mm.nullspace_limit_n + 1e-9)
        assert np.all(np.abs(Z - mm.Z) <= mm.trust_n + 1e-9)
        assert elastic >= -1e-9


@pytest.mark.parametrize("name", ["ns", "mm"])
def test_z_changes_only_at_the_slow_rate(vehicle, eff, name):
    allocator = make_allocator(name, eff, vehicle)
    u_d = _still_wrench(vehicle, 0, 30)
    dt = 1.0 / vehicle.rates.control_hz
    per_solve = round(vehicle.rates.control_hz / vehicle.allocation.slow_rate_hz)
    zs = [allocator.allocate(u_d, _input(vehicle, k * dt)).Z.copy() for k in range(4 * per_solve)]
    changes = [k for k in range(1, len(zs)) if not np.array_equal(zs[k], zs[k - 1])]
    assert changes and all(k % per_solve == 0 for k in changes)


def test_mm_settles_on_the_exact_min_max(vehicle, eff):
    for roll, pitch in [(0, 30), (0, 45), (35, 0), (20, -25)]:
        u_d = _still_wrench(vehicle, roll, pitch)
        exact = make_allocator("mmx", eff, vehicle).allocate(u_d, _input(vehicle))
        settled = _settle(make_allocator("mm", eff, vehicle), vehicle, u_d)
        assert settled.thrust_n.max() == pytest.approx(exact.thrust_n.max(), rel=2e-3)


def test_ns_presses_units_1_and_3_against_its_limit_at_45deg(vehicle, eff):
    u_d = _still_wrench(vehicle, 0, 45)
    settled = _settle(make_allocator("ns", eff, vehicle), vehicle, u_d)
    ns_limit = (1 - vehicle.allocation.ns_thrust_margin_frac) * 2 * vehicle.motor_limit_n
    np.testing.assert_allclose(settled.thrust_n[[0, 2]], ns_limit, rtol=2e-3)
    assert max(settled.thrust_n[[1, 3]]) < 0.7 * ns_limit
    np.testing.assert_allclose(eff.W @ settled.F, u_d, atol=1e-9)


def test_ns_settles_on_fd_when_no_limit_binds(vehicle, eff):
    u_d = _still_wrench(vehicle, 0, 20)
    settled = _settle(make_allocator("ns", eff, vehicle), vehicle, u_d, seconds=20.0)
    fd = make_allocator("fd", eff, vehicle).allocate(u_d, _input(vehicle))
    np.testing.assert_allclose(settled.thrust_n, fd.thrust_n, rtol=1e-3)


def test_printed_objective_does_not_balance(vehicle, eff):
    """'mmdt' minimises max |ΔT| from where it is: it stays near FD's uneven split."""
    u_d = _still_wrench(vehicle, 0, 30)
    printed = _settle(make_allocator("mmdt", eff, vehicle), vehicle, u_d)
    exact = make_allocator("mmx", eff, vehicle).allocate(u_d, _input(vehicle))
    assert printed.thrust_n.max() > 1.05 * exact.thrust_n.max()


@pytest.mark.parametrize("name", ["ns", "mm", "mmx", "mmdt"])
def test_degenerate_and_hostile_inputs_never_give_nan(vehicle, eff, name):
    allocator = make_allocator(name, eff, vehicle)
    for u_d in (
        np.zeros(6),
        np.full(6, np.nan),
        np.array([0, 0, -1e6, 0, 0, 0]),
        np.array([1e4, -1e4, 0, 50, -50, 10]),
    ):
        result = _settle(allocator, vehicle, u_d, seconds=0.1)
        assert np.all(np.isfinite(result.F)) and np.all(np.isfinite(result.tilt_rad))
    assert result.flags != AllocationFlags.NONE or name == "mmx"


@pytest.mark.parametrize("name", ["fd", "ns", "mm", "mmdt", "mmx", "mn"])
def test_hostile_wrench_sequences_never_raise_or_give_nan(vehicle, eff, name):
    """Zero, tiny, huge and random wrenches with random states, in one long sequence (a
    degenerate LP here once raised 'Singular matrix' in flight)."""
    allocator = make_allocator(name, eff, vehicle)
    mg = vehicle.body.mass_kg * vehicle.body.gravity_mps2
    stream = np.random.default_rng(0)
    for k in range(3000):
        mode = k % 5
        u_d = [
            np.zeros(6),
            np.array([0, 0, -mg * stream.uniform(0, 3), 0, 0, 0]),
            stream.normal(0, 300, 6),
            np.array([0, 0, stream.uniform(-1, 1) * 1e-3, 0, 0, 0]),
            np.array(
                [*stream.normal(0, 50, 2), stream.uniform(-200, 50), *stream.normal(0, 20, 3)]
            ),
        ][mode]
        inp = AllocationInput(
            0.02 * k,
            stream.uniform(-4, 4, 4),
            np.abs(stream.normal(0, 20, 4)) * stream.integers(0, 2),
            2 * vehicle.motor_limit_n,
        )
        result = allocator.allocate(u_d, inp)
        assert np.all(np.isfinite(result.F)) and np.all(np.isfinite(result.tilt_rad))


def test_lp_solver_survives_degenerate_problems():
    """Integer-valued constraint rows with many ties at the start used to make it cycle."""
    stream = np.random.default_rng(1)
    for k in range(600):
        n, m = 4, int(stream.integers(6, 20))
        A = stream.standard_normal((m, n))
        if k % 2:
            A = np.round(A)
        A = np.vstack([A, np.eye(n), -np.eye(n)])
        x0 = stream.standard_normal(n)
        b = A @ x0 + np.abs(stream.standard_normal(len(A))) * (stream.random(len(A)) < 0.5)
        b[-2 * n :] = np.abs(b[-2 * n :]) + 5
        c = stream.standard_normal(n)
        result = solve_lp(c, A, b, x0)
        reference = linprog(c, A_ub=A, b_ub=b, bounds=[(None, None)] * n, method="highs")
        assert result.optimal
        assert c @ result.x == pytest.approx(reference.fun, abs=1e-7)
        assert np.all(A @ result.x <= b + 1e-6)
