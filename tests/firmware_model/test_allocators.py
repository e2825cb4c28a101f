import numpy as np
import pytest

from firmware_model import (
    ALLOCATORS,
    AllocationFlags,
    AllocationInput,
    make_allocator,
)

from .hand_geometry import body_wrench, tilted_thrust_n

rng = np.random.default_rng(5)


def _input(vehicle, tilt=None):
    return AllocationInput(
        time_s=0.0,
        tilt_rad=np.zeros(4) if tilt is None else tilt,
        thrust_n=np.full(4, 20.0),
        unit_limit_n=2 * vehicle.motor_limit_n,
    )


def _hover_wrench(vehicle):
    return np.array([0.0, 0.0, -vehicle.body.mass_kg * vehicle.body.gravity_mps2, 0, 0, 0])


@pytest.mark.parametrize("name", sorted(ALLOCATORS))
def test_every_allocator_reproduces_a_feasible_wrench(name, vehicle, eff):
    allocator = make_allocator(name, eff, vehicle)
    for _ in range(50):
        u_d = _hover_wrench(vehicle) + rng.standard_normal(6) * [10, 10, 10, 1, 1, 1]
        result = allocator.allocate(u_d, _input(vehicle))
        np.testing.assert_allclose(eff.W @ result.F, u_d, atol=1e-9)
        # T_i and α_i checked by trigonometry and by the airframe itself, not by the
        # unit_thrust_and_tilt the allocator uses: T ≥ 0, α ∈ [−π, π], (T sin α, T cos α) =
        # (Fs, Fc), and the four units' thrusts tilted by α_i give u_d back as Σ f_i, Σ r_i × f_i.
        thrust, tilt = result.thrust_n, result.tilt_rad
        assert np.all(thrust >= 0.0) and np.all(np.abs(tilt) <= np.pi)
        np.testing.assert_allclose(thrust * np.sin(tilt), result.F[0::2], atol=1e-9)
        np.testing.assert_allclose(thrust * np.cos(tilt), result.F[1::2], atol=1e-9)
        forces = [tilted_thrust_n(i + 1, thrust[i], tilt[i]) for i in range(4)]
        np.testing.assert_allclose(body_wrench(vehicle.geometry, forces), u_d, atol=1e-9)


def test_fd_is_the_pseudo_inverse_with_no_nullspace_term(vehicle, eff):
    u_d = _hover_wrench(vehicle) + [5, -3, 0, 0.2, 0, -0.1]
    result = make_allocator("fd", eff, vehicle).allocate(u_d, _input(vehicle))
    # The least-norm solution of W F = u_d by LAPACK's SVD (gelsd), not Wᵀ(WWᵀ)⁻¹.
    least_norm, *_ = np.linalg.lstsq(eff.W, u_d, rcond=None)
    np.testing.assert_allclose(result.F, least_norm, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(result.Z, [0.0, 0.0])
    assert result.flags == AllocationFlags.NONE


def test_fd_hover_shares_weight_equally_with_zero_tilt(vehicle, eff):
    result = make_allocator("fd", eff, vehicle).allocate(_hover_wrench(vehicle), _input(vehicle))
    mg = vehicle.body.mass_kg * vehicle.body.gravity_mps2
    np.testing.assert_allclose(result.thrust_n, mg / 4)
    np.testing.assert_allclose(result.tilt_rad, 0.0, atol=1e-15)


def test_zero_thrust_unit_keeps_its_measured_tilt(vehicle, eff):
    measured = np.array([0.1, -0.2, 0.3, -0.4])
    result = make_allocator("fd", eff, vehicle).allocate(np.zeros(6), _input(vehicle, measured))
    assert result.flags & AllocationFlags.DEGENERATE
    np.testing.assert_array_equal(result.tilt_rad, measured)


def test_non_finite_wrench_is_flagged_and_never_returns_nan(vehicle, eff):
    allocator = make_allocator("fd", eff, vehicle)
    good = _hover_wrench(vehicle)
    allocator.allocate(good, _input(vehicle))
    result = allocator.allocate(np.array([np.nan, 0, np.inf, 0, 0, 0]), _input(vehicle))
    assert result.flags & AllocationFlags.INVALID_INPUT
    assert np.all(np.isfinite(result.F))
    np.testing.assert_allclose(eff.W @ result.F, good, atol=1e-9)


def test_over_limit_unit_is_flagged(vehicle, eff):
    heavy = 3 * _hover_wrench(vehicle)
    result = make_allocator("fd", eff, vehicle).allocate(heavy, _input(vehicle))
    assert result.flags & AllocationFlags.UNIT_SATURATED


def test_unknown_allocator_lists_the_known_ones(vehicle, eff):
    with pytest.raises(ValueError, match="available: fd"):
        make_allocator("magic", eff, vehicle)
