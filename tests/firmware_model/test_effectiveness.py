import dataclasses
import math

import numpy as np
import pytest

from firmware_model import KGF_N, Effectiveness, unit_thrust_and_tilt
from firmware_model.effectiveness import nullspace_basis
from firmware_model.rotation import euler_to_rot

from .hand_geometry import arm_axis, body_wrench, unit_force_n

rng = np.random.default_rng(11)


def _unit_forces(F):
    """Each unit's f_i^B from [Fs_i, Fc_i], by hand (hand_geometry), not through E."""
    forces = [unit_force_n(i + 1, F[2 * i], F[2 * i + 1]) for i in range(4)]
    for i, f in enumerate(forces):
        assert abs(f @ arm_axis(i + 1)) < 1e-12  # thrust stays perpendicular to the arm
    return forces


def _direct_wrench(geometry, F):
    """Σ f_i and Σ r_i × f_i, built from eq. 6's r_i and the unit's thrust direction."""
    return body_wrench(geometry, _unit_forces(F))


def _static_hover_wrench(vehicle, roll_deg, pitch_deg):
    """u_d that holds the vehicle still at an attitude: F_B = −m Rᵀg, M_B = 0."""
    R = euler_to_rot(math.radians(roll_deg), math.radians(pitch_deg), 0.0)
    g = np.array([0.0, 0.0, vehicle.body.gravity_mps2])
    return np.concatenate([-vehicle.body.mass_kg * R.T @ g, np.zeros(3)])


def test_joint_positions_follow_eq_6(eff, vehicle):
    L, h = vehicle.geometry.arm_length_m, vehicle.geometry.joint_height_m
    np.testing.assert_allclose(
        eff.joint_pos_m, [[0, L, h], [-L, 0, h], [0, -L, h], [L, 0, h]], atol=1e-15
    )


def test_W_reproduces_the_wrench_of_random_unit_forces(eff, vehicle):
    for _ in range(100):
        F = rng.standard_normal(8) * 20.0
        np.testing.assert_allclose(eff.W @ F, _direct_wrench(vehicle.geometry, F), atol=1e-12)


def test_W_is_Q_times_E_and_W_pinv_is_its_right_inverse(eff, vehicle):
    assert eff.Q.shape == (6, 12) and eff.E.shape == (12, 8) and eff.W.shape == (6, 8)
    np.testing.assert_allclose(eff.W, eff.Q @ eff.E)
    for _ in range(20):
        # Q maps stacked unit forces to [Σ f_i; Σ r_i × f_i] (eq. 11), E maps [Fs_i, Fc_i]
        # to f_i = Fs_i s_i − Fc_i e_z (eq. 12): both against the airframe by hand.
        forces = list(rng.standard_normal((4, 3)) * 20.0)
        np.testing.assert_allclose(
            eff.Q @ np.concatenate(forces), body_wrench(vehicle.geometry, forces), atol=1e-12
        )
        F = rng.standard_normal(8) * 20.0
        np.testing.assert_allclose(eff.E @ F, np.concatenate(_unit_forces(F)), atol=1e-12)
    np.testing.assert_allclose(eff.W @ eff.W_pinv, np.eye(6), atol=1e-12)
    # …and it is the Moore–Penrose inverse (LAPACK's SVD), not just any right inverse.
    np.testing.assert_allclose(eff.W_pinv, np.linalg.pinv(eff.W), rtol=0, atol=1e-12)


def test_nullspace_basis_is_orthonormal_and_annihilated_by_W(eff):
    assert eff.N_W.shape == (8, 2)
    np.testing.assert_allclose(eff.W @ eff.N_W, np.zeros((6, 2)), atol=1e-14)
    np.testing.assert_allclose(eff.N_W.T @ eff.N_W, np.eye(2), atol=1e-14)
    np.testing.assert_allclose(eff.W_pinv.T @ eff.N_W, np.zeros((6, 2)), atol=1e-14)


def test_nullspace_blocks_are_scaled_orthogonal_for_the_plus_cross(eff):
    """Each unit's 2×2 block B_i has B_iᵀB_i = c²I, so ‖F_i‖ = c‖Z − q_i‖ (docs/vehicle.md)."""
    for i in range(4):
        block = eff.N_W[2 * i : 2 * i + 2]
        np.testing.assert_allclose(block.T @ block, 0.25 * np.eye(2), atol=1e-14)


def test_fd_at_45deg_pitch_reference_geometry(vehicle):
    """DESIGN.md's check (L = 0.35 m, h = 0.05 m): ≈0.395 mg on units 1, 3 at ≈63° tilt."""
    geometry = dataclasses.replace(vehicle.geometry, arm_length_m=0.35, joint_height_m=0.05)
    eff = Effectiveness.from_geometry(geometry)
    thrust, tilt = unit_thrust_and_tilt(eff.W_pinv @ _static_hover_wrench(vehicle, 0, 45))
    mg = vehicle.body.mass_kg * vehicle.body.gravity_mps2
    np.testing.assert_allclose(thrust[[0, 2]] / mg, 0.395, atol=5e-4)
    np.testing.assert_allclose(np.degrees(np.abs(tilt[[0, 2]])), 63.4, atol=0.1)
    assert thrust[1] < thrust[0] and thrust[3] < thrust[0]


def test_default_vehicle_fd_saturates_at_45deg_pitch_not_at_20(vehicle, eff):
    """docs/vehicle.md §2: FD's static demand on units 1 and 3 crosses 2 × 1.7 kgf near 42°."""
    unit_limit_kgf = 2 * 1.7

    def peak_kgf(pitch_deg):
        thrust, _ = unit_thrust_and_tilt(eff.W_pinv @ _static_hover_wrench(vehicle, 0, pitch_deg))
        assert np.argmax(thrust) in (0, 2)
        return thrust.max() / KGF_N

    assert peak_kgf(45) == pytest.approx(3.479, abs=2e-3)
    assert peak_kgf(45) > unit_limit_kgf
    assert peak_kgf(20) < 0.8 * unit_limit_kgf


def test_default_vehicle_fd_loads_units_2_and_4_at_35deg_roll_beyond_the_cap(vehicle, eff):
    thrust, tilt = unit_thrust_and_tilt(eff.W_pinv @ _static_hover_wrench(vehicle, 35, 0))
    assert thrust[1] / KGF_N == pytest.approx(3.101, abs=2e-3)
    assert thrust[1] / KGF_N > 2 * 1.4 and thrust[3] / KGF_N > 2 * 1.4
    assert max(thrust[0], thrust[2]) < thrust[1]
    np.testing.assert_allclose(np.degrees(np.abs(tilt[[1, 3]])), 54.5, atol=0.1)


def test_nullspace_basis_is_fixed_by_the_nullspace_alone(eff):
    """Any W with the same nullspace (T W, T invertible) gives the same N_W to rounding."""
    for _ in range(5):
        T = rng.standard_normal((6, 6)) + 4.0 * np.eye(6)
        W = T @ eff.W
        np.testing.assert_allclose(
            nullspace_basis(W, W.T @ np.linalg.inv(W @ W.T)), eff.N_W, rtol=0, atol=1e-12
        )


def test_nullspace_basis_is_the_one_nearest_unit_1s_axes(eff):
    """Independently: from SVD bases in any rotation or reflection, the orthogonal Procrustes
    map onto G = [e_Fs1, e_Fc1] lands on N_W, whose unit-1 block is c·I for the + cross."""
    _, _, vt = np.linalg.svd(eff.W)
    G = np.eye(8)[:, :2]
    for Q in (np.eye(2), np.array([[0.6, -0.8], [0.8, 0.6]]), np.array([[0.0, 1.0], [1.0, 0.0]])):
        basis = vt[6:].T @ Q
        u, _, v_t = np.linalg.svd(basis.T @ G)
        np.testing.assert_allclose(basis @ u @ v_t, eff.N_W, rtol=0, atol=1e-12)
    np.testing.assert_allclose(eff.N_W[:2], 0.5 * np.eye(2), atol=1e-15)
