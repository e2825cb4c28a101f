"""Scores of one flight, accumulated at the control rate: the `--json` keys of `octo scenario`."""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

import numpy as np

from firmware_model import KGF_N, ROTOR_COUNT, UNIT_COUNT, AllocationFlags, ProfilePhase, Vehicle
from firmware_model.rotation import Vec, quat_to_rot, rows_to_euler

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


def _wrap_deg(angle_deg: float) -> float:
    return (angle_deg + 180.0) % 360.0 - 180.0


def _add_squares(sums: list[float], values: list[float]) -> None:
    for i, value in enumerate(values):
        sums[i] += value * value


def _raise_max(maxima: list[float], values: Iterable[float]) -> None:
    """Element-wise maximum in place, NaN-sticky as numpy's."""
    for i, value in enumerate(values):
        if value > maxima[i] or value != value:
            maxima[i] = value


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
        # Plain floats, one list per score: numpy's per-call cost on 3 and 4 elements was most
        # of the in-process run's scoring time. Sums and maxima are taken element by element.
        self.pos_sq = [0.0] * 3
        self.pos_max = [0.0] * 3
        self.att_sq = [0.0] * 3
        self.att_max = [0.0] * 3
        self.est_att_sq = [0.0] * 3
        self.est_pos_sq = [0.0] * 3
        self.est_tilt_sq = [0.0] * UNIT_COUNT
        self.samples = 0
        self.max_unit_thrust_n = [0.0] * UNIT_COUNT
        self.max_motor_thrust_n = [0.0] * ROTOR_COUNT
        self.motor_saturated_s = [0.0] * ROTOR_COUNT
        self.motor_first_saturated_at_s: list[float | None] = [None] * ROTOR_COUNT
        self.max_tilt_rad = [0.0] * UNIT_COUNT
        self.hold_thrust_sum_n = [0.0] * UNIT_COUNT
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
        true_pos = truth.pos_ned_m.tolist()
        if not (sample.finite and all(map(math.isfinite, true_pos))):
            self._diverge(time_s)
            self.end_reason = "non-finite state"
            return False
        R = quat_to_rot(truth.q_wb).tolist()
        R_sp = sample.R_sp_wb.tolist()
        euler = rows_to_euler(R)
        pos_err = [p - q for p, q in zip(true_pos, sample.pos_sp_ned_m.tolist(), strict=True)]
        att_err_deg = [
            _wrap_deg(math.degrees(a - b)) for a, b in zip(euler, rows_to_euler(R_sp), strict=True)
        ]
        trace = sum(R_sp[i][j] * R[i][j] for i in range(3) for j in range(3))  # tr(R_dᵀR)
        cos_angle = (trace - 1.0) / 2.0
        att_err_total_deg = math.degrees(math.acos(max(-1.0, min(1.0, cos_angle))))
        pos_err_norm = math.sqrt(sum(e * e for e in pos_err))
        if pos_err_norm > DIVERGED_POS_M or att_err_total_deg > DIVERGED_ATT_DEG:
            self._diverge(time_s)
        if time_s >= self.score_from_s:
            self._score(time_s, sample, truth, true_pos, pos_err, att_err_deg, euler)
        if lost_control(pos_err_norm, att_err_total_deg):
            self.end_reason = "lost control"
            return False
        return True

    def _score(
        self,
        time_s: float,
        sample: StepSample,
        truth: TruthSample,
        true_pos: list[float],
        pos_err: list[float],
        att_err_deg: list[float],
        euler: tuple[float, float, float],
    ) -> None:
        """Add one step past `score_from_s` to the sums and maxima."""
        self.samples += 1
        _add_squares(self.pos_sq, pos_err)
        _raise_max(self.pos_max, map(abs, pos_err))
        _add_squares(self.att_sq, att_err_deg)
        _raise_max(self.att_max, map(abs, att_err_deg))
        est_euler = rows_to_euler(quat_to_rot(sample.q_wb).tolist())
        _add_squares(
            self.est_att_sq,
            [_wrap_deg(math.degrees(e - t)) for e, t in zip(est_euler, euler, strict=True)],
        )
        _add_squares(
            self.est_pos_sq,
            [e - t for e, t in zip(sample.pos_ned_m.tolist(), true_pos, strict=True)],
        )
        true_tilt = truth.tilt_rad.tolist()
        _add_squares(
            self.est_tilt_sq,
            [math.degrees(e - t) for e, t in zip(sample.tilt_rad.tolist(), true_tilt, strict=True)],
        )
        motor = sample.motor_thrust_n.tolist()
        unit_thrust_n = [motor[i] + motor[i + 1] for i in range(0, ROTOR_COUNT, 2)]
        _raise_max(self.max_unit_thrust_n, unit_thrust_n)
        _raise_max(self.max_motor_thrust_n, motor)
        _raise_max(self.max_tilt_rad, map(abs, true_tilt))
        for m, saturated in enumerate(sample.motor_saturated.tolist()):
            if saturated:
                self.motor_saturated_s[m] += self.dt_s
                if self.motor_first_saturated_at_s[m] is None:
                    self.motor_first_saturated_at_s[m] = time_s
        if not self.hold_phase_only or sample.profile_phase is ProfilePhase.HOLD:
            sums = self.hold_thrust_sum_n
            for i, thrust in enumerate(unit_thrust_n):
                sums[i] += thrust
            self.hold_samples += 1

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
        hold = np.array(self.hold_thrust_sum_n) / self.hold_samples if self.hold_samples else None

        def rms(sums: list[float]) -> Vec:
            return np.sqrt(np.array(sums) / n)

        return {
            "diverged": self.diverged_at_s is not None,
            "diverged_at_s": _round(self.diverged_at_s),
            "end_reason": self.end_reason,
            "pos_rmse_m": _list(rms(self.pos_sq), 5),
            "pos_max_err_m": _list(self.pos_max, 4),
            "att_rmse_deg": _list(rms(self.att_sq), 4),
            "att_max_err_deg": _list(self.att_max, 4),
            "est_att_rmse_deg": _list(rms(self.est_att_sq), 4),
            "est_pos_rmse_m": _list(rms(self.est_pos_sq), 5),
            "est_tilt_rmse_deg": _list(rms(self.est_tilt_sq), 4),
            "max_unit_thrust_kgf": _list(np.array(self.max_unit_thrust_n) / KGF_N, 4),
            "hold_unit_thrust_kgf": None if hold is None else _list(hold / KGF_N, 4),
            "max_motor_thrust_kgf": _list(np.array(self.max_motor_thrust_n) / KGF_N, 4),
            "motor_limit_kgf": round(self.motor_limit_n / KGF_N, 4),
            "motor_saturated_s": _list(self.motor_saturated_s, 3),
            "motor_first_saturated_at_s": [_round(t) for t in self.motor_first_saturated_at_s],
            "max_tilt_deg": _list(np.degrees(self.max_tilt_rad), 2),
            "alloc_us": {
                "mean": round(float(alloc.mean()), 2),
                "p99": round(float(np.percentile(alloc, 99)), 2),
            },
        }


def _list(values: Iterable[float], digits: int) -> list[float]:
    return [round(float(v), digits) for v in values]


def _round(value: float | None) -> float | None:
    return None if value is None else round(value, 3)
