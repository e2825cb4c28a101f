import math

import numpy as np
import pytest

from firmware_model.rotation import (
    euler_to_rot,
    hat,
    quat_to_rot,
    rodrigues_align,
    rot_to_euler,
    rot_to_quat,
    rot_y,
    vee,
)

rng = np.random.default_rng(7)


def test_hat_is_the_cross_product_and_vee_inverts_it():
    for _ in range(20):
        a, b = rng.standard_normal(3), rng.standard_normal(3)
        np.testing.assert_allclose(hat(a) @ b, np.cross(a, b), atol=1e-15)
        np.testing.assert_allclose(vee(hat(a)), a)


def test_quaternion_and_euler_round_trips():
    for _ in range(20):
        roll, yaw = rng.uniform(-3, 3, 2)
        pitch = rng.uniform(-1.5, 1.5)
        R = euler_to_rot(roll, pitch, yaw)
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
        np.testing.assert_allclose(rot_to_euler(R), [roll, pitch, yaw], atol=1e-9)
        np.testing.assert_allclose(quat_to_rot(rot_to_quat(R)), R, atol=1e-12)


def test_positive_pitch_raises_the_nose_in_ned():
    nose_world = euler_to_rot(0.0, math.radians(30), 0.0) @ np.array([1.0, 0.0, 0.0])
    assert nose_world[2] < 0.0  # NED: up is −z


@pytest.mark.parametrize("angle_deg", [-170, -90, -45, -1, 0, 1, 30, 89, 135])
def test_rodrigues_of_a_direction_in_the_xz_plane_is_a_turn_about_y(angle_deg):
    angle = math.radians(angle_deg)
    direction = rot_y(angle) @ np.array([0.0, 0.0, 1.0])
    np.testing.assert_allclose(rodrigues_align(direction), rot_y(angle), atol=1e-12)


def test_rodrigues_maps_e_z_onto_any_direction():
    for _ in range(20):
        d = rng.standard_normal(3)
        d /= np.linalg.norm(d)
        R = rodrigues_align(d)
        np.testing.assert_allclose(R @ [0.0, 0.0, 1.0], d, atol=1e-12)
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(rodrigues_align(np.array([0.0, 0.0, -1.0])) @ [0, 0, 1], [0, 0, -1])
