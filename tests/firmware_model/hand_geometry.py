"""The airframe written out by hand from docs/physics.md, an oracle independent of
`firmware_model.effectiveness` (no W, Q, E, hat or unit_thrust_and_tilt in here)."""

from __future__ import annotations

import math

import numpy as np

from firmware_model.vehicle import GeometryParams

E_Z = np.array([0.0, 0.0, 1.0])


def arm_axis(unit: int) -> np.ndarray:
    """a_i = [cos(πi/2), sin(πi/2), 0] for unit i = 1..4."""
    theta = math.pi / 2 * unit
    return np.array([math.cos(theta), math.sin(theta), 0.0])


def joint_position_m(geometry: GeometryParams, unit: int) -> np.ndarray:
    """r_i = L a_i + h e_z (eq. 6)."""
    return geometry.arm_length_m * arm_axis(unit) + geometry.joint_height_m * E_Z


def unit_force_n(unit: int, fs_n: float, fc_n: float) -> np.ndarray:
    """f_i^B = Fs_i s_i − Fc_i e_z with s_i = e_z × a_i."""
    return fs_n * np.cross(E_Z, arm_axis(unit)) - fc_n * E_Z


def tilted_thrust_n(unit: int, thrust_n: float, tilt_rad: float) -> np.ndarray:
    """f_i^B = T_i d_i, d_i = sin α_i s_i − cos α_i e_z: unit i's thrust tilted by α_i."""
    return unit_force_n(unit, thrust_n * math.sin(tilt_rad), thrust_n * math.cos(tilt_rad))


def body_wrench(geometry: GeometryParams, unit_forces_n: list[np.ndarray]) -> np.ndarray:
    """[Σ f_i; Σ r_i × f_i] of the four units' forces, units 1..4 in order."""
    force, moment = np.zeros(3), np.zeros(3)
    for unit, f in enumerate(unit_forces_n, start=1):
        force += f
        moment += np.cross(joint_position_m(geometry, unit), f)
    return np.concatenate([force, moment])
