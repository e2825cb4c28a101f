"""The CoG offset of a vehicle's geometry: zero unless a file sets it, and then every joint
r_i (eq. 6) moves by −offset, so a hover needs more thrust on the units nearer the CoG."""

from __future__ import annotations

import numpy as np
import pytest

from firmware_model import Effectiveness, VehicleFileError, default_vehicle_path, parse_vehicle


def _with_geometry_line(line: str) -> bytes:
    text = default_vehicle_path().read_text()
    return text.replace("[geometry]\n", f"[geometry]\n{line}\n", 1).encode()


def test_a_file_without_a_cog_offset_puts_the_cog_at_the_joints_centre(vehicle):
    assert vehicle.geometry.cog_offset_m == (0.0, 0.0, 0.0)


def test_a_cog_offset_moves_every_joint_and_shifts_the_hover_thrust():
    moved = parse_vehicle(_with_geometry_line("cog_offset_m = [0.02, 0.0, 0.0]"), "moved.toml")
    nominal = parse_vehicle(default_vehicle_path().read_bytes(), "nominal.toml")
    eff, eff0 = (Effectiveness.from_geometry(v.geometry) for v in (moved, nominal))
    np.testing.assert_allclose(eff.joint_pos_m - eff0.joint_pos_m, [[-0.02, 0.0, 0.0]] * 4)
    hover = np.array([0.0, 0.0, -nominal.body.mass_kg * nominal.body.gravity_mps2, 0, 0, 0])
    thrust = np.hypot(*(eff.W_pinv @ hover).reshape(4, 2).T)
    # the CoG moved forward, toward the unit with the largest x: that unit carries more
    forward, aft = int(np.argmax(eff0.joint_pos_m[:, 0])), int(np.argmin(eff0.joint_pos_m[:, 0]))
    assert thrust[forward] > thrust[aft]


def test_a_cog_offset_must_be_three_numbers():
    with pytest.raises(VehicleFileError, match="cog_offset_m must be a list of 3 numbers"):
        parse_vehicle(_with_geometry_line("cog_offset_m = [0.02, 0.0]"), "bad.toml")
