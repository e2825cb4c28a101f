"""Geometry and control effectiveness: r_i (eq. 6), Q, E, Q̄ (eqs. 11–12), W, W⁺, N_W (eqs. 24–26).

Conventions (docs/physics.md): body FRD; unit i's arm points along a_i = [cos(πi/2), sin(πi/2), 0];
its static joint frame F_i^a has y along the arm, z along z_B and x = y × z; the unit tilts by α_i
right-handed about its arm, so its thrust direction in the body is d_i = sin α_i s_i − cos α_i e_z
with s_i = e_z × a_i. Then f_i^B = Fs_i s_i − Fc_i e_z with Fs_i = T_i sin α_i, Fc_i = T_i cos α_i.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .rotation import Vec, hat
from .vehicle import GeometryParams

__all__ = [
    "ROTOR_COUNT",
    "UNIT_COUNT",
    "Effectiveness",
    "nullspace_basis",
    "peak_unit_thrust_n",
    "unit_thrust_and_tilt",
]

UNIT_COUNT = 4
ROTOR_COUNT = 2 * UNIT_COUNT  # two rotors on each unit's lever
_E_Z = np.array([0.0, 0.0, 1.0])
_MIN_ANCHOR_GRAM = 1e-6
"""Smallest det(GᵀPG) (of at most 1) for which unit 1's forces pin the nullspace basis down."""


@dataclass(frozen=True)
class Effectiveness:
    """Constant allocation matrices of one geometry, computed once."""

    joint_pos_m: Vec  # 4×3, r_i of eq. 6 in the body frame
    arm_axis: Vec  # 4×3, a_i: unit arm (hinge) axis in the body frame
    lateral_axis: Vec  # 4×3, s_i = e_z × a_i: direction of Fs_i
    joint_rot: Vec  # 4×3×3, R_i^Ba: static joint frame F_i^a → body
    Q: Vec  # 6×12, eq. 11
    E: Vec  # 12×8, the dimensionality reduction of eq. 12
    W: Vec  # 6×8, Q̄ = Q E (eqs. 12 and 24)
    W_pinv: Vec  # 8×6, W⁺ = Wᵀ(WWᵀ)⁻¹ (eq. 25)
    N_W: Vec  # 8×2, orthonormal basis of null(W), unit 1 block SPD: `nullspace_basis` (eq. 26)

    @classmethod
    def from_geometry(cls, geometry: GeometryParams) -> Effectiveness:
        """Build every matrix from L, h and the CoG offset."""
        L, h = geometry.arm_length_m, geometry.joint_height_m
        angles = [math.pi / 2.0 * i for i in range(1, UNIT_COUNT + 1)]
        arm = np.array([[math.cos(a), math.sin(a), 0.0] for a in angles])
        arm[np.abs(arm) < 1e-15] = 0.0
        joint_pos = L * arm + h * _E_Z - np.array(geometry.cog_offset_m)
        lateral = np.cross(_E_Z, arm)
        joint_rot = np.stack([np.column_stack([np.cross(a, _E_Z), a, _E_Z]) for a in arm])
        Q = np.zeros((6, 3 * UNIT_COUNT))
        E = np.zeros((3 * UNIT_COUNT, 2 * UNIT_COUNT))
        for i in range(UNIT_COUNT):
            Q[:3, 3 * i : 3 * i + 3] = np.eye(3)
            Q[3:, 3 * i : 3 * i + 3] = hat(joint_pos[i])
            E[3 * i : 3 * i + 3, 2 * i] = lateral[i]
            E[3 * i : 3 * i + 3, 2 * i + 1] = -_E_Z
        W = Q @ E
        gram = W @ W.T
        eigen = np.linalg.eigvalsh(gram)
        if eigen[0] < 1e-18 * eigen[-1]:
            raise ValueError("the geometry's effectiveness matrix W is rank deficient")
        W_pinv = W.T @ np.linalg.inv(gram)
        N_W = nullspace_basis(W, W_pinv)
        return cls(joint_pos, arm, lateral, joint_rot, Q, E, W, W_pinv, N_W)

    @property
    def unit_blocks(self) -> Vec:
        """4×2×2: each unit's rows of N_W, how Z moves that unit's [Fs_i, Fc_i]."""
        blocks: Vec = self.N_W.reshape(UNIT_COUNT, 2, 2)
        return blocks

    def wrench(self, F: Vec) -> Vec:
        """u_d = W F: body force and moment of the stacked [Fs_i, Fc_i] (eq. 24)."""
        return self.W @ F

    def unit_force_body(self, F: Vec) -> Vec:
        """4×3 unit thrust vectors f_i^B = E F, reshaped per unit (eq. 12)."""
        return (self.E @ F).reshape(UNIT_COUNT, 3)


def nullspace_basis(W: Vec, W_pinv: Vec) -> Vec:
    """N_W = P G (GᵀPG)^(-1/2), P = I − W⁺W, G = unit 1's [Fs_1, Fc_1] axes (eq. 26).

    null(W) is 2-D, so any rotation or reflection of an orthonormal basis is one too, and an SVD
    returns whichever its LAPACK build and CPU kernel happen to produce. A network trained on Z
    is tied to its basis, so the basis is fixed by a rule: P is unique (W⁺ = Wᵀ(WWᵀ)⁻¹ is), and
    this is the orthonormal basis of range(P) nearest G, the one whose unit-1 block is symmetric
    positive definite (for the "+" cross c·I: Z moves unit 1's Fs_1 and Fc_1 by c·Z).
    """
    P = np.eye(W.shape[1]) - W_pinv @ W
    anchor = P[:, 0:2]  # P G, with G = the first two columns of the identity
    (a, b), (_, d) = anchor[0:2].tolist()  # GᵀPG, symmetric positive semi-definite
    det = a * d - b * b
    if det < _MIN_ANCHOR_GRAM:
        raise ValueError("the nullspace of W barely moves unit 1: N_W's convention needs it to")
    # (GᵀPG)^(-1/2) in closed form: √A = (A + √det·I) / √(tr A + 2√det) for a 2×2 SPD A.
    root_det = math.sqrt(det)
    scale = math.sqrt(a + d + 2.0 * root_det)
    s00, s01, s11 = (a + root_det) / scale, b / scale, (d + root_det) / scale
    s_det = s00 * s11 - s01 * s01
    inv_root = np.array([[s11, -s01], [-s01, s00]]) / s_det
    basis: Vec = anchor @ inv_root
    return basis


def unit_thrust_and_tilt(F: Vec) -> tuple[Vec, Vec]:
    """T_i = hypot(Fs_i, Fc_i) and α_i = atan2(Fs_i, Fc_i) (eq. 25)."""
    fs, fc = F[0::2], F[1::2]
    return np.hypot(fs, fc), np.arctan2(fs, fc)


def peak_unit_thrust_n(F: Vec) -> Vec:
    """The largest unit thrust T_i = |(Fs_i, Fc_i)| of F (8,) or of each row of F (n×8): the
    quantity the min–max allocators minimise."""
    peaks: Vec = np.max(np.hypot(F[..., 0::2], F[..., 1::2]), axis=-1)
    return peaks
