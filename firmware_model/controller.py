"""Nominal controller (§3): cascaded PID (eq. 10) and feedback linearisation (eq. 8) → u_d."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._pid import VectorPID
from .rotation import Vec, vee
from .state import Setpoint, VehicleEstimate
from .vehicle import Vehicle

__all__ = ["NominalController", "WrenchCommand"]


@dataclass(frozen=True)
class WrenchCommand:
    """The controller's output: u_d = [F_B; M_B] and the virtual inputs behind it."""

    u_d: Vec  # body force (N) and moment (N·m), eq. 8
    u_P: Vec  # commanded acceleration, world NED
    u_A: Vec  # commanded angular acceleration, body
    att_error: Vec  # e_R = ½ (R_dᵀR − RᵀR_d)^∨
    rates_d: Vec  # ω_d = −K_R e_R (eq. 10) + k_ff RᵀR_d Ω_d, body


class NominalController:
    """Position P → velocity PID → u_P; SO(3) attitude P → rate PID → u_A; then eq. 8.

    With `rate_ff_gain` k_ff > 0 the setpoint's own rate Ω_d (R_d's, in its frame) is added to
    ω_d as RᵀR_d Ω_d: a pure P attitude loop otherwise lags a ramp by Ω_d / K_R."""

    def __init__(self, vehicle: Vehicle, rate_ff_gain: float = 0.0) -> None:
        pos, att = vehicle.gains.position, vehicle.gains.attitude
        self.rate_ff_gain = rate_ff_gain
        self.mass_kg = vehicle.body.mass_kg
        self.J = np.diag(vehicle.body.inertia_kgm2)
        self.gravity = np.array([0.0, 0.0, vehicle.body.gravity_mps2])
        self.pos_kp = np.array(pos.pos_kp)
        self.att_kp = np.array(att.att_kp)
        self.velocity_pid = VectorPID(
            np.array(pos.vel_kp), np.array(pos.vel_ki), np.array(pos.vel_kd), pos.vel_i_limit_mps2
        )
        self.rate_pid = VectorPID(
            np.array(att.rate_kp),
            np.array(att.rate_ki),
            np.array(att.rate_kd),
            att.rate_i_limit_rps2,
        )

    def update(self, est: VehicleEstimate, sp: Setpoint, dt_s: float) -> WrenchCommand:
        """One control step of eqs. 8 and 10."""
        R = est.R_wb
        vel_d = self.pos_kp * (sp.pos_ned_m - est.pos_ned_m)
        u_P = self.velocity_pid.update(vel_d - est.vel_ned_mps, est.vel_ned_mps, dt_s)
        att_error = 0.5 * vee(sp.R_wb.T @ R - R.T @ sp.R_wb)
        rates_d = -self.att_kp * att_error
        if self.rate_ff_gain != 0.0:  # skipped at 0: eq. 10 as printed, bit for bit
            rates_d = rates_d + self.rate_ff_gain * (R.T @ (sp.R_wb @ sp.rates_d_rps))
        omega = est.rates_body_rps
        u_A = self.rate_pid.update(rates_d - omega, omega, dt_s)
        force_b = self.mass_kg * R.T @ (u_P - self.gravity)
        p, q, r = omega.tolist()
        hx, hy, hz = (self.J @ omega).tolist()
        # ω × Jω written out: np.cross costs more than the rest of this method.
        gyroscopic = np.array([q * hz - r * hy, r * hx - p * hz, p * hy - q * hx])
        moment_b = gyroscopic + self.J @ u_A
        return WrenchCommand(np.concatenate([force_b, moment_b]), u_P, u_A, att_error, rates_d)

    def reset(self) -> None:
        """Zero the integrators."""
        self.velocity_pid.reset()
        self.rate_pid.reset()
