"""Rigid body with four passively hinged units and eight lagged rotors, integrated by RK4.

The equations, frames and simplifications are written out in docs/physics.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from firmware_model import UNIT_COUNT, Effectiveness, Vehicle
from firmware_model.rotation import Vec, quat_to_rot

__all__ = ["STATE_SIZE", "OctoPhysics", "PhysicsTruth"]

ROTOR_COUNT = 2 * UNIT_COUNT
# State layout: p(3) v(3) q(4) ω(3) α(4) α̇(4) Ω(8)
_P, _V, _Q, _W, _A, _AD, _OM = (
    slice(0, 3),
    slice(3, 6),
    slice(6, 10),
    slice(10, 13),
    slice(13, 17),
    slice(17, 21),
    slice(21, 29),
)
STATE_SIZE = 29
_E_Z = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class PhysicsTruth:
    """The simulated vehicle's true state, as the sensors and the metrics see it."""

    time_s: float
    pos_ned_m: Vec
    vel_ned_mps: Vec
    q_wb: Vec
    rates_body_rps: Vec
    tilt_rad: Vec  # α_i
    tilt_rate_rps: Vec  # α̇_i, relative to the body
    unit_rate_rps: Vec  # each unit's inertial rate about its arm: a_i·ω + α̇_i
    motor_thrust_n: Vec  # eight rotor thrusts
    unit_thrust_n: Vec  # T_i = t_i1 + t_i2

    @property
    def finite(self) -> bool:
        """False once the integration has blown up."""
        return bool(np.all(np.isfinite(self.pos_ned_m)) and np.all(np.isfinite(self.q_wb)))


class OctoPhysics:
    """6-DoF body + four 1-DoF hinged units + eight first-order rotors; fixed-step RK4."""

    def __init__(self, vehicle: Vehicle, seed: int = 0) -> None:
        body, rotor, unit = vehicle.body, vehicle.rotor, vehicle.unit
        eff = Effectiveness.from_geometry(vehicle.geometry)
        rng = np.random.default_rng(seed)
        spread = 1.0 + rotor.spread_frac * rng.standard_normal((2, ROTOR_COUNT))
        self.dt_s = 1.0 / vehicle.rates.physics_hz
        self.mass_kg = body.mass_kg
        self.gravity_mps2 = body.gravity_mps2
        self.k_thrust = rotor.thrust_coefficient_n_s2 * spread[0]
        self.k_drag_signed = rotor.drag_coefficient_nm_s2 * spread[1] * np.array(rotor.spin)
        self.max_speed_rps = rotor.max_speed_rps
        self.rotor_time_constant_s = rotor.time_constant_s
        self.lever_m = vehicle.geometry.lever_half_length_m
        self.hinge_inertia = unit.hinge_inertia_kgm2
        self.hinge_friction = unit.hinge_friction_nms
        self.arm = eff.arm_axis
        self.lateral = eff.lateral_axis
        self.r_cross_s = np.cross(eff.joint_pos_m, eff.lateral_axis)  # r_i × s_i
        self.r_cross_z = np.cross(eff.joint_pos_m, _E_Z)  # r_i × e_z
        self.J = np.diag(body.inertia_kgm2)
        # The body alone, without the units' inertia about their own hinges.
        J_body = self.J - self.hinge_inertia * self.arm.T @ self.arm
        if np.any(np.linalg.eigvalsh(J_body) <= 0.0):
            raise ValueError("inertia must exceed the units' hinge inertia about every axis")
        self.J_body_inv = np.linalg.inv(J_body)
        self.initial_perturbation = rng.standard_normal(6)
        self.time_s = 0.0
        self.state = np.zeros(STATE_SIZE)

    def reset_hover(
        self, pos_ned_m: Vec, pos_sigma_m: float = 0.0, att_sigma_rad: float = 0.0
    ) -> None:
        """Start in trimmed hover at a position, displaced by the seed's perturbation."""
        offset = self.initial_perturbation
        self.time_s = 0.0
        self.state = np.zeros(STATE_SIZE)
        self.state[_P] = np.asarray(pos_ned_m, dtype=float) + pos_sigma_m * offset[:3]
        half = 0.5 * att_sigma_rad * offset[3:]
        q = np.array([1.0, half[0], half[1], half[2]])
        self.state[_Q] = q / np.linalg.norm(q)
        hover_thrust_n = self.mass_kg * self.gravity_mps2 / ROTOR_COUNT
        self.state[_OM] = np.sqrt(hover_thrust_n / self.k_thrust)

    def hover_throttle(self) -> Vec:
        """The throttles that hold the trimmed hover of `reset_hover`."""
        throttle: Vec = self.state[_OM] / self.max_speed_rps
        return throttle

    def step(self, throttle: Vec) -> None:
        """Advance one physics period with the throttles held (zero-order hold)."""
        u = np.clip(np.nan_to_num(np.asarray(throttle, dtype=float)), 0.0, 1.0)
        x, dt = self.state, self.dt_s
        k1 = self._derivative(x, u)
        k2 = self._derivative(x + 0.5 * dt * k1, u)
        k3 = self._derivative(x + 0.5 * dt * k2, u)
        k4 = self._derivative(x + dt * k3, u)
        x = x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        norm = math.sqrt(float(x[_Q] @ x[_Q]))
        if norm > 0.0:
            x[_Q] /= norm
        self.state = x
        self.time_s += dt

    def truth(self) -> PhysicsTruth:
        """The current true state."""
        x = self.state
        motor_thrust = self.k_thrust * x[_OM] ** 2
        return PhysicsTruth(
            time_s=self.time_s,
            pos_ned_m=x[_P].copy(),
            vel_ned_mps=x[_V].copy(),
            q_wb=x[_Q].copy(),
            rates_body_rps=x[_W].copy(),
            tilt_rad=x[_A].copy(),
            tilt_rate_rps=x[_AD].copy(),
            unit_rate_rps=self.arm @ x[_W] + x[_AD],
            motor_thrust_n=motor_thrust,
            unit_thrust_n=motor_thrust[0::2] + motor_thrust[1::2],
        )

    def _derivative(self, x: Vec, throttle: Vec) -> Vec:
        q, omega = x[_Q], x[_W]
        tilt, tilt_rate, speed = x[_A], x[_AD], x[_OM]
        sin_a, cos_a = np.sin(tilt), np.cos(tilt)
        thrust = self.k_thrust * speed * speed
        drag = self.k_drag_signed * speed * speed
        unit_thrust = thrust[0::2] + thrust[1::2]
        unit_drag = drag[0::2] + drag[1::2]
        # Unit thrust direction d_i = sin α_i s_i − cos α_i e_z (body frame).
        lateral_thrust, vertical_thrust = unit_thrust * sin_a, unit_thrust * cos_a
        force_b = lateral_thrust @ self.lateral - vertical_thrust.sum() * _E_Z
        moment_b = (
            lateral_thrust @ self.r_cross_s
            - vertical_thrust @ self.r_cross_z
            + (unit_drag * sin_a) @ self.lateral
            - (unit_drag * cos_a).sum() * _E_Z
        )
        friction = self.hinge_friction * tilt_rate
        hinge_torque = self.lever_m * (thrust[0::2] - thrust[1::2]) - friction
        momentum = self.J @ omega + self.hinge_inertia * (tilt_rate @ self.arm)
        omega_dot = self.J_body_inv @ (
            moment_b + friction @ self.arm - np.cross(omega, momentum)
        )
        tilt_acc = hinge_torque / self.hinge_inertia - self.arm @ omega_dot
        w, qx, qy, qz = q
        ox, oy, oz = omega
        q_dot = 0.5 * np.array(
            [
                -qx * ox - qy * oy - qz * oz,
                w * ox + qy * oz - qz * oy,
                w * oy - qx * oz + qz * ox,
                w * oz + qx * oy - qy * ox,
            ]
        )
        dx = np.empty(STATE_SIZE)
        dx[_P] = x[_V]
        dx[_V] = quat_to_rot(q) @ force_b / self.mass_kg + self.gravity_mps2 * _E_Z
        dx[_Q] = q_dot
        dx[_W] = omega_dot
        dx[_A] = tilt_rate
        dx[_AD] = tilt_acc
        dx[_OM] = (throttle * self.max_speed_rps - speed) / self.rotor_time_constant_s
        return dx
