"""What the FC knows of the vehicle (its estimate) and what it is asked to hold (its setpoint)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .rotation import Vec, quat_to_rot

__all__ = ["Setpoint", "VehicleEstimate"]


@dataclass(frozen=True)
class VehicleEstimate:
    """Body and unit state as the FC's estimator and unit sub-controllers report it."""

    pos_ned_m: Vec
    vel_ned_mps: Vec
    q_wb: Vec  # [w, x, y, z], body FRD → world NED
    rates_body_rps: Vec  # body-frame angular velocity ω
    unit_tilt_rad: Vec  # α_i, from each unit's IMU
    unit_rate_rps: Vec  # ω_iy: each unit IMU's inertial rate about its arm

    @property
    def finite(self) -> bool:
        """Every number is finite (one sum: a NaN or ±inf anywhere makes it non-finite)."""
        total = 0.0
        for values in (
            self.pos_ned_m,
            self.vel_ned_mps,
            self.q_wb,
            self.rates_body_rps,
            self.unit_tilt_rad,
            self.unit_rate_rps,
        ):
            total += sum(values.tolist())
        return math.isfinite(total)

    @cached_property
    def R_wb(self) -> Vec:
        """Attitude as a rotation matrix (computed once: the controller and units both ask)."""
        return quat_to_rot(self.q_wb)


@dataclass(frozen=True)
class Setpoint:
    """Desired position P_d and attitude R_d (eq. 10); attitude and position are decoupled.

    `rates_d_rps` is Ω_d, R_d's own angular rate in R_d's frame (Ṙ_d = R_d [Ω_d]×): what a
    profile commands, fed forward when the controller's rate feed-forward is on."""

    pos_ned_m: Vec
    R_wb: Vec
    rates_d_rps: Vec = field(default_factory=lambda: np.zeros(3))

    @classmethod
    def level(cls, pos_ned_m: Vec) -> Setpoint:
        """Hold a position with the body level and heading north."""
        return cls(pos_ned_m=np.asarray(pos_ned_m, dtype=float), R_wb=np.eye(3))
