"""Unit sub-controllers (eqs. 13–18): unit attitude, tilt-rate PID, rotor split, throttle."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ._pid import VectorPID
from .effectiveness import UNIT_COUNT, Effectiveness
from .rotation import Vec, rodrigues_align, rot_y, vee
from .vehicle import Vehicle

__all__ = ["MotorCommands", "UnitControllers"]


@dataclass(frozen=True)
class MotorCommands:
    """Eight rotor commands, unit-major (unit 1's rotors first)."""

    thrust_n: Vec  # after clipping to [0, limit]
    throttle: Vec  # 0..1, through the inverse thrust curve
    saturated: NDArray[np.bool_]  # the demanded thrust reached the limit
    unit_torque_nm: Vec  # τ_iy of eq. 16, before clipping


class UnitControllers:
    """The four sub-controllers: each tilts its unit to f_i^B and splits T_i over two rotors."""

    def __init__(self, vehicle: Vehicle, effectiveness: Effectiveness) -> None:
        gains = vehicle.gains.unit
        self.eff = effectiveness
        self.lever_m = vehicle.geometry.lever_half_length_m
        self.att_kp = gains.att_kp
        self.max_design_thrust_n = vehicle.rotor.max_thrust_n
        self.motor_limit_n = vehicle.motor_limit_n
        ones = np.ones(UNIT_COUNT)
        self.rate_pid = VectorPID(
            gains.rate_kp * ones, gains.rate_ki * ones, gains.rate_kd * ones, gains.rate_i_limit_nm
        )

    def desired_tilt(self, f_body: Vec, tilt_rad: Vec) -> list[Vec]:
        """R_i^a for each unit (eqs. 2 and 13); a unit with no thrust keeps its tilt."""
        rotations = []
        for i in range(UNIT_COUNT):
            f_joint = self.eff.joint_rot[i].T @ f_body[i]
            norm = float(np.linalg.norm(f_joint))
            if norm < 1e-9:
                rotations.append(rot_y(float(tilt_rad[i])))
            else:
                # The unit's thrust points along −z_i, so its z axis goes to −f̄.
                rotations.append(rodrigues_align(-f_joint / norm))
        return rotations

    def update(
        self,
        f_body: Vec,
        R_wb: Vec,
        rates_body_rps: Vec,
        tilt_rad: Vec,
        unit_rate_rps: Vec,
        dt_s: float,
    ) -> MotorCommands:
        """Eqs. 14–18 for all four units, given each unit's desired thrust vector f_i^B."""
        desired = self.desired_tilt(f_body, tilt_rad)
        rate_d = np.empty(UNIT_COUNT)
        for i in range(UNIT_COUNT):
            R_frame = R_wb @ self.eff.joint_rot[i]
            R_des = R_frame @ desired[i]  # eq. 14
            R_meas = R_frame @ rot_y(float(tilt_rad[i]))
            error = 0.5 * vee(R_des.T @ R_meas - R_meas.T @ R_des)
            # Eq. 15, plus the body's own rate about the arm as feed-forward: the desired
            # unit attitude is carried by the body, so it turns with it.
            rate_d[i] = -self.att_kp * error[1] + self.eff.arm_axis[i] @ rates_body_rps
        torque = self.rate_pid.update(rate_d - unit_rate_rps, unit_rate_rps, dt_s)  # eq. 16
        unit_thrust = np.linalg.norm(f_body, axis=1)
        split = torque / self.lever_m
        demanded = np.empty(2 * UNIT_COUNT)
        demanded[0::2] = 0.5 * (unit_thrust + split)  # eq. 17
        demanded[1::2] = 0.5 * (unit_thrust - split)
        thrust = np.clip(demanded, 0.0, self.motor_limit_n)
        throttle = np.sqrt(thrust / self.max_design_thrust_n)  # eq. 18: t = t_max · throttle²
        return MotorCommands(
            thrust_n=thrust,
            throttle=throttle,
            saturated=demanded >= self.motor_limit_n,
            unit_torque_nm=torque,
        )

    def reset(self) -> None:
        """Zero the tilt-rate integrators."""
        self.rate_pid.reset()
