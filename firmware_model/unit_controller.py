"""Unit sub-controllers (eqs. 13–18): unit attitude, tilt-rate PID, rotor split, throttle."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ._pid import VectorPID
from .effectiveness import UNIT_COUNT, Effectiveness
from .options import MixerPolicy
from .rotation import Vec, rodrigues_align, rot_y
from .vehicle import Vehicle

__all__ = ["MotorCommands", "UnitControllers"]


@dataclass(frozen=True)
class MotorCommands:
    """Eight rotor commands, unit-major (unit 1's rotors first)."""

    thrust_n: Vec  # after the mixer's saturation policy, within [0, limit]
    throttle: Vec  # 0..1, through the inverse thrust curve
    saturated: NDArray[np.bool_]  # the demanded thrust reached the limit
    unit_torque_nm: Vec  # τ_iy of eq. 16, before clipping


class UnitControllers:
    """The four sub-controllers: each tilts its unit to f_i^B and splits T_i over two rotors."""

    def __init__(
        self, vehicle: Vehicle, effectiveness: Effectiveness, mixer: MixerPolicy = MixerPolicy.CLIP
    ) -> None:
        gains = vehicle.gains.unit
        self.mixer = mixer
        self.eff = effectiveness
        self.lever_m = vehicle.geometry.lever_half_length_m
        self.att_kp = gains.att_kp
        self.max_design_thrust_n = vehicle.rotor.max_thrust_n
        self.motor_limit_n = vehicle.motor_limit_n
        # Plain floats for the per-unit loop of `update`: numpy's per-call cost dominates there.
        self._joint_rot = [tuple(map(tuple, R.tolist())) for R in effectiveness.joint_rot]
        self._arm = [tuple(a) for a in effectiveness.arm_axis.tolist()]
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
        return self.mix(*self.torques(f_body, rates_body_rps, tilt_rad, unit_rate_rps, dt_s))

    def torques(
        self, f_body: Vec, rates_body_rps: Vec, tilt_rad: Vec, unit_rate_rps: Vec, dt_s: float
    ) -> tuple[list[float], list[float]]:
        """Eqs. 14–16: each unit's thrust T_i = |f_i^B| and hinge torque τ_iy (plain floats)."""
        rates = rates_body_rps.tolist()
        tilts = tilt_rad.tolist()
        unit_rates = unit_rate_rps.tolist()
        rate_error: list[float] = []
        unit_thrust: list[float] = []
        for i, (fx, fy, fz) in enumerate(f_body.tolist()):
            error_y = self._tilt_error(i, fx, fy, fz, tilts[i])
            # Eq. 15, plus the body's own rate about the arm as feed-forward: the desired
            # unit attitude is carried by the body, so it turns with it.
            ax, ay, az = self._arm[i]
            rate_d = -self.att_kp * error_y + (ax * rates[0] + ay * rates[1] + az * rates[2])
            rate_error.append(rate_d - unit_rates[i])
            unit_thrust.append(math.sqrt(fx * fx + fy * fy + fz * fz))
        torque = self.rate_pid.update_floats(rate_error, unit_rates, dt_s)  # eq. 16
        return unit_thrust, torque

    def mix(self, unit_thrust_n: list[float], torque_nm: list[float]) -> MotorCommands:
        """Eqs. 17–18: two rotors per unit under the mixer's saturation policy, and throttle."""
        limit, lever, tilt_first = self.motor_limit_n, self.lever_m, self.mixer is MixerPolicy.TILT
        thrust: list[float] = []
        saturated: list[bool] = []
        for collective, torque in zip(unit_thrust_n, torque_nm, strict=True):
            difference = torque / lever
            demanded = (0.5 * (collective + difference), 0.5 * (collective - difference))
            saturated += (demanded[0] >= limit, demanded[1] >= limit)
            if tilt_first:
                demanded = _tilt_first(collective, difference, limit)
            thrust += (_clamp(demanded[0], 0.0, limit), _clamp(demanded[1], 0.0, limit))
        tmax = self.max_design_thrust_n
        throttle = [math.sqrt(t / tmax) for t in thrust]  # eq. 18: t = t_max · throttle²
        return MotorCommands(
            thrust_n=np.array(thrust),
            throttle=np.array(throttle),
            saturated=np.array(saturated),
            unit_torque_nm=np.array(torque_nm),
        )

    def _tilt_error(self, i: int, fx: float, fy: float, fz: float, tilt: float) -> float:
        """e_iy of eq. 15: ½ vee(R_desᵀR_meas − R_measᵀR_des)_y in closed form.

        With R_des = R_frame D (D from `desired_tilt`) and R_meas = R_frame R_y(α), the
        frame cancels (R_frameᵀR_frame = I), leaving A = Dᵀ R_y(α) and e_y = ½ (A₀₂ − A₂₀);
        only D's corner entries matter, and Rodrigues' formula gives them directly.
        """
        (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = self._joint_rot[i]
        jx = r00 * fx + r10 * fy + r20 * fz  # f̄ = R_jointᵀ f_i^B
        jy = r01 * fx + r11 * fy + r21 * fz
        jz = r02 * fx + r12 * fy + r22 * fz
        norm = math.sqrt(jx * jx + jy * jy + jz * jz)
        if norm < 1e-9:
            return 0.0  # a unit with no thrust keeps its tilt: D = R_y(α), no error
        if not math.isfinite(tilt):
            return math.nan  # as a NaN reading gives (math.sin(±inf) would raise instead)
        # direction = −f̄/|f̄|; rodrigues_align: a = e_z × direction, c = e_z · direction.
        a0, a1, c = jy / norm, -jx / norm, -jz / norm
        b2 = a0 * a0 + a1 * a1
        if b2 < 1e-18:
            d00 = d22 = 1.0 if c > 0.0 else -1.0
            d20 = d02 = 0.0
        else:
            k = (1.0 - c) / b2
            d00, d20, d02, d22 = 1.0 - a1 * a1 * k, -a1, a1, 1.0 - b2 * k
        sin_a, cos_a = math.sin(tilt), math.cos(tilt)
        return 0.5 * ((d00 * sin_a + d20 * cos_a) - (d02 * cos_a - d22 * sin_a))

    def reset(self) -> None:
        """Zero the tilt-rate integrators."""
        self.rate_pid.reset()


def _clamp(value: float, low: float, high: float) -> float:
    """min(max(value, low), high) as numpy's clip: NaN stays NaN (Python's max would not)."""
    value = value if value >= low or value != value else low
    return value if value <= high or value != value else high


def _tilt_first(collective_n: float, difference_n: float, cap_n: float) -> tuple[float, float]:
    """Tilt-priority saturation of one unit: keep d = t_1 − t_2, move the collective into range.

    Both rotors fit in [0, cap] iff |d| ≤ T ≤ 2 cap − |d|, so d' = clamp(d, ±cap) and
    T' = clamp(T, |d'|, 2 cap − |d'|). If even |d| > cap, one rotor runs at the cap and the
    other off (T' = cap): the most hinge torque, l·cap, the right way. The caller's final
    clip only absorbs rounding."""
    difference = _clamp(difference_n, -cap_n, cap_n)
    margin = abs(difference)
    collective = _clamp(collective_n, margin, 2.0 * cap_n - margin)
    return 0.5 * (collective + difference), 0.5 * (collective - difference)
