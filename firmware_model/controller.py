"""Nominal controller (§3): cascaded PID (eq. 10) and feedback linearisation (eq. 8) → u_d."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._pid import VectorPID
from .rotation import Vec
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
        self._inertia = tuple(float(v) for v in vehicle.body.inertia_kgm2)
        self._gravity_mps2 = float(vehicle.body.gravity_mps2)
        self._pos_kp = tuple(float(v) for v in pos.pos_kp)
        self._att_kp = tuple(float(v) for v in att.att_kp)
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
        """One control step of eqs. 8 and 10, on plain floats: numpy's per-call cost on 3×3
        matrices was most of this method's time (the products are written out instead)."""
        (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = est.R_wb.tolist()
        (s00, s01, s02), (s10, s11, s12), (s20, s21, s22) = sp.R_wb.tolist()
        kx, ky, kz = self._pos_kp
        px, py, pz = est.pos_ned_m.tolist()
        qx, qy, qz = sp.pos_ned_m.tolist()
        vel = est.vel_ned_mps.tolist()
        vx, vy, vz = vel
        vel_error = [kx * (qx - px) - vx, ky * (qy - py) - vy, kz * (qz - pz) - vz]
        ax, ay, az = u_P = self.velocity_pid.update_floats(vel_error, vel, dt_s)
        # e_R = ½ (R_dᵀR − RᵀR_d)^∨ = ½ (A − Aᵀ)^∨ with A = R_dᵀR: three entries of A and Aᵀ.
        a21 = s02 * r01 + s12 * r11 + s22 * r21
        a12 = s01 * r02 + s11 * r12 + s21 * r22
        a02 = s00 * r02 + s10 * r12 + s20 * r22
        a20 = s02 * r00 + s12 * r10 + s22 * r20
        a10 = s01 * r00 + s11 * r10 + s21 * r20
        a01 = s00 * r01 + s10 * r11 + s20 * r21
        ex, ey, ez = 0.5 * (a21 - a12), 0.5 * (a02 - a20), 0.5 * (a10 - a01)
        gx, gy, gz = self._att_kp
        dx, dy, dz = -gx * ex, -gy * ey, -gz * ez
        if self.rate_ff_gain != 0.0:  # skipped at 0: eq. 10 as printed, bit for bit
            k = self.rate_ff_gain
            wx, wy, wz = sp.rates_d_rps.tolist()
            tx = s00 * wx + s01 * wy + s02 * wz  # R_d Ω_d, world
            ty = s10 * wx + s11 * wy + s12 * wz
            tz = s20 * wx + s21 * wy + s22 * wz
            dx += k * (r00 * tx + r10 * ty + r20 * tz)  # Rᵀ R_d Ω_d, body
            dy += k * (r01 * tx + r11 * ty + r21 * tz)
            dz += k * (r02 * tx + r12 * ty + r22 * tz)
        omega = est.rates_body_rps.tolist()
        p, q, r = omega
        u_A = self.rate_pid.update_floats([dx - p, dy - q, dz - r], omega, dt_s)
        m = self.mass_kg
        fx, fy, fz = ax, ay, az - self._gravity_mps2
        jx, jy, jz = self._inertia
        hx, hy, hz = jx * p, jy * q, jz * r  # Jω, J diagonal
        out = np.array(
            [
                (m * r00) * fx + (m * r10) * fy + (m * r20) * fz,  # m Rᵀ (u_P − g)
                (m * r01) * fx + (m * r11) * fy + (m * r21) * fz,
                (m * r02) * fx + (m * r12) * fy + (m * r22) * fz,
                (q * hz - r * hy) + jx * u_A[0],  # ω × Jω + J u_A
                (r * hx - p * hz) + jy * u_A[1],
                (p * hy - q * hx) + jz * u_A[2],
                *u_P,
                *u_A,
                ex,
                ey,
                ez,
                dx,
                dy,
                dz,
            ]
        )
        return WrenchCommand(out[0:6], out[6:9], out[9:12], out[12:15], out[15:18])

    def reset(self) -> None:
        """Zero the integrators."""
        self.velocity_pid.reset()
        self.rate_pid.reset()
