"""Scores of one flight, accumulated at the control rate: the `--json` keys of `octo scenario`."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from firmware_model import KGF_N, ROTOR_COUNT, UNIT_COUNT, AllocationFlags, ProfilePhase, Vehicle
from firmware_model.rotation import Vec, quat_to_rot, rot_to_euler

from .scenarios import Scenario
from .step import StepSample, TruthSample

__all__ = ["DIVERGED_ATT_DEG", "DIVERGED_POS_M", "FlightMetrics", "lost_control"]

DIVERGED_POS_M = 1.0
DIVERGED_ATT_DEG = 30.0
_LOST_POS_M = 10.0
_LOST_ATT_DEG = 90.0


def lost_control(pos_err_m: float, att_err_deg: float) -> bool:
    """A run ends here: the vehicle is this far from its position or attitude setpoint."""
    return pos_err_m > _LOST_POS_M or att_err_deg > _LOST_ATT_DEG


def _wrap_deg(angle_deg: Vec) -> Vec:
    wrapped: Vec = (angle_deg + 180.0) % 360.0 - 180.0
    return wrapped


class FlightMetrics:
    """Accumulates the true errors, the estimate's errors, thrusts, tilts, saturation and
    allocator timing over a flight."""

    def __init__(self, scenario: Scenario, vehicle: Vehicle, world: str) -> None:
        """`vehicle` as flown (the scenario's motor cap applied), in the world named `world`."""
        self.scenario = scenario
        self.vehicle = vehicle
        self.world = world
        self.motor_limit_n = vehicle.motor_limit_n
        self.dt_s = 1.0 / vehicle.rates.control_hz
        self.score_from_s = scenario.score_from_s
        self.hold_phase_only = scenario.profile is not None  # else the whole flight is a hold
        self.pos_sq = np.zeros(3)
        self.pos_max = np.zeros(3)
        self.att_sq = np.zeros(3)
        self.att_max = np.zeros(3)
        self.est_att_sq = np.zeros(3)
        self.est_pos_sq = np.zeros(3)
        self.est_tilt_sq = np.zeros(UNIT_COUNT)
        self.samples = 0
        self.max_unit_thrust_n = np.zeros(UNIT_COUNT)
        self.max_motor_thrust_n = np.zeros(ROTOR_COUNT)
        self.motor_saturated_s = np.zeros(ROTOR_COUNT)
        self.motor_first_saturated_at_s: list[float | None] = [None] * ROTOR_COUNT
        self.max_tilt_rad = np.zeros(UNIT_COUNT)
        self.hold_thrust_sum_n = np.zeros(UNIT_COUNT)
        self.hold_samples = 0
        self.alloc_us: list[float] = []
        self.fallback_steps = 0  # control steps MN's guard (or a unit out) sent to its fallback
        self.diverged_at_s: float | None = None
        self.end_reason = "completed"
        self.last_time_s = 0.0

    def add(self, time_s: float, sample: StepSample, truth: TruthSample) -> bool:
        """Record one control step, `time_s` into the flight (a FC's clock starts at its boot,
        not at the flight): the true state's errors to the FC's setpoint, and the FC's
        estimate's errors to the truth; returns False once the vehicle is lost."""
        self.last_time_s = time_s
        self.alloc_us.append(sample.alloc_time_us)
        if sample.flags & AllocationFlags.FALLBACK:
            self.fallback_steps += 1
        if not (sample.finite and np.all(np.isfinite(truth.pos_ned_m))):
            self._diverge(time_s)
            self.end_reason = "non-finite state"
            return False
        R, R_sp = quat_to_rot(truth.q_wb), sample.R_sp_wb
        euler = rot_to_euler(R)
        pos_err = truth.pos_ned_m - sample.pos_sp_ned_m
        att_err_deg = _wrap_deg(np.degrees(euler - rot_to_euler(R_sp)))
        cos_angle = (np.trace(R_sp.T @ R) - 1.0) / 2.0
        att_err_total_deg = math.degrees(math.acos(max(-1.0, min(1.0, cos_angle))))
        pos_err_norm = float(np.linalg.norm(pos_err))
        if pos_err_norm > DIVERGED_POS_M or att_err_total_deg > DIVERGED_ATT_DEG:
            self._diverge(time_s)
        if time_s >= self.score_from_s:
            self.samples += 1
            self.pos_sq += pos_err**2
            self.pos_max = np.maximum(self.pos_max, np.abs(pos_err))
            self.att_sq += att_err_deg**2
            self.att_max = np.maximum(self.att_max, np.abs(att_err_deg))
            est_euler = rot_to_euler(quat_to_rot(sample.q_wb))
            self.est_att_sq += _wrap_deg(np.degrees(est_euler - euler)) ** 2
            self.est_pos_sq += (sample.pos_ned_m - truth.pos_ned_m) ** 2
            self.est_tilt_sq += np.degrees(sample.tilt_rad - truth.tilt_rad) ** 2
            unit_thrust_n = sample.unit_thrust_n
            self.max_unit_thrust_n = np.maximum(self.max_unit_thrust_n, unit_thrust_n)
            self.max_motor_thrust_n = np.maximum(self.max_motor_thrust_n, sample.motor_thrust_n)
            self.max_tilt_rad = np.maximum(self.max_tilt_rad, np.abs(truth.tilt_rad))
            self.motor_saturated_s += self.dt_s * sample.motor_saturated
            for motor in np.flatnonzero(sample.motor_saturated):
                if self.motor_first_saturated_at_s[motor] is None:
                    self.motor_first_saturated_at_s[motor] = time_s
            if not self.hold_phase_only or sample.profile_phase is ProfilePhase.HOLD:
                self.hold_thrust_sum_n += unit_thrust_n
                self.hold_samples += 1
        if lost_control(pos_err_norm, att_err_total_deg):
            self.end_reason = "lost control"
            return False
        return True

    def report(
        self,
        allocator: str,
        seed: int,
        wall_time_s: float,
        dead_reckoning_s: float | None = None,
        est_att_sigma_rad: tuple[float, float, float] | None = None,
    ) -> dict[str, Any]:
        """The whole `octo scenario --json` object: what was flown, then `result()`; MN's
        fallbacks (over the whole flight, null for the other allocators) after the scores, then
        how long the estimator dead-reckoned and its own attitude 1σ at the end (null where
        they are not known)."""
        is_mn = allocator == "mn"
        vehicle = self.vehicle
        return {
            "scenario": self.scenario.name,
            "world": self.world,
            "allocator": allocator,
            "seed": seed,
            "sim_time_s": round(self.last_time_s + self.dt_s, 4),
            "wall_time_s": round(wall_time_s, 3),
            **self.result(),
            "mn_fallback_steps": self.fallback_steps if is_mn else None,
            "mn_fallback_s": round(self.fallback_steps * self.dt_s, 3) if is_mn else None,
            "dead_reckoning_s": _round(dead_reckoning_s),
            "est_att_sigma_ned_deg": (
                None if est_att_sigma_rad is None else _list(np.degrees(est_att_sigma_rad), 3)
            ),
            "vehicle": vehicle.source,
            "vehicle_sha256": vehicle.sha256,
            "motor_cap_kgf": round(vehicle.motor_limit_n / KGF_N, 4),
        }

    def _diverge(self, time_s: float) -> None:
        if self.diverged_at_s is None:
            self.diverged_at_s = time_s

    def result(self) -> dict[str, Any]:
        """The scores, in the units and key names `octo scenario --json` documents."""
        n = max(self.samples, 1)
        alloc = np.array(self.alloc_us) if self.alloc_us else np.zeros(1)
        hold = self.hold_thrust_sum_n / self.hold_samples if self.hold_samples else None
        return {
            "diverged": self.diverged_at_s is not None,
            "diverged_at_s": _round(self.diverged_at_s),
            "end_reason": self.end_reason,
            "pos_rmse_m": _list(np.sqrt(self.pos_sq / n), 5),
            "pos_max_err_m": _list(self.pos_max, 4),
            "att_rmse_deg": _list(np.sqrt(self.att_sq / n), 4),
            "att_max_err_deg": _list(self.att_max, 4),
            "est_att_rmse_deg": _list(np.sqrt(self.est_att_sq / n), 4),
            "est_pos_rmse_m": _list(np.sqrt(self.est_pos_sq / n), 5),
            "est_tilt_rmse_deg": _list(np.sqrt(self.est_tilt_sq / n), 4),
            "max_unit_thrust_kgf": _list(self.max_unit_thrust_n / KGF_N, 4),
            "hold_unit_thrust_kgf": None if hold is None else _list(hold / KGF_N, 4),
            "max_motor_thrust_kgf": _list(self.max_motor_thrust_n / KGF_N, 4),
            "motor_limit_kgf": round(self.motor_limit_n / KGF_N, 4),
            "motor_saturated_s": _list(self.motor_saturated_s, 3),
            "motor_first_saturated_at_s": [_round(t) for t in self.motor_first_saturated_at_s],
            "max_tilt_deg": _list(np.degrees(self.max_tilt_rad), 2),
            "alloc_us": {
                "mean": round(float(alloc.mean()), 2),
                "p99": round(float(np.percentile(alloc, 99)), 2),
            },
        }


def _list(values: Vec, digits: int) -> list[float]:
    return [round(float(v), digits) for v in values]


def _round(value: float | None) -> float | None:
    return None if value is None else round(value, 3)
