"""The paper's Table 1 and 2 columns, and the thrust figures of §6, for one recorded flight."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from .series import FlightSeries, Track

__all__ = ["HOLD_PHASE", "PROFILE_PHASES", "LogScores", "score_log"]

KGF_N = 9.80665
PROFILE_PHASES = (1, 2, 3)  # OCTO_PROFILE_RAMP_UP, _HOLD, _RAMP_DOWN
HOLD_PHASE = 2
_DIVERGED_POS_M, _DIVERGED_ATT_DEG = 1.0, 30.0


@dataclass(frozen=True)
class LogScores:
    """What `octogcs analyze` reports for one log (the `--format json` keys)."""

    file: str
    allocator: str
    scenario: str
    scored_on: str  # "truth" when the log has OCTO_GROUND_TRUTH, else "estimate"
    window_s: float
    diverged: bool
    diverged_at_s: float | None  # s after the profile start when "diverged" first held
    pos_rmse_m: list[float]
    att_rmse_deg: list[float]
    att_max_err_deg: list[float]
    max_unit_thrust_kgf: list[float]
    mean_unit_thrust_kgf: list[float]
    motor_saturated_s: list[float]
    motor_first_saturated_at_s: list[float | None]  # s after the profile start
    balance_hold: float | None
    max_tilt_deg: list[float]
    alloc_us: dict[str, float]
    fallback_steps: int  # control steps of the whole log whose allocator fell back
    fallback_share: float  # … as a share of all its control steps
    dropped_messages: int | None
    est_att_rmse_deg: list[float] | None  # estimate against truth, roll pitch yaw; None: no truth
    est_pos_rmse_m: list[float] | None
    est_tilt_rmse_deg: list[float] | None

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-able values."""
        return asdict(self)


def score_log(series: FlightSeries) -> LogScores:
    """Errors over the profile (ramp up, hold, ramp down), or the whole log without one, of
    the true state when the log has it (else of the FC's estimate), and the estimate's errors.

    "Diverged" is `octo scenario`'s definition — position error over 1 m or a total attitude
    error over 30° — from the profile's start to the end of the log (the settling included).
    """
    flown = series.truth if series.truth is not None else series.estimate
    in_profile = np.isin(series.profile_phase, PROFILE_PHASES)
    window = in_profile if in_profile.any() else np.ones_like(in_profile)
    since_start = np.cumsum(in_profile) > 0 if in_profile.any() else np.ones_like(in_profile)
    hold = series.profile_phase == HOLD_PHASE
    dt = float(np.median(np.diff(series.time_s))) if len(series.time_s) > 1 else 0.0
    pos_err = (flown.pos_ned_m - series.pos_sp_ned_m)[window]
    att_err = np.degrees(_wrap(flown.att_rpy_rad - series.att_sp_rpy_rad))[window]
    unit = series.motor_thrust_n[:, 0::2] + series.motor_thrust_n[:, 1::2]
    balance = None
    if hold.any():
        held = unit[hold]
        balance = round(float(np.mean(held.max(axis=1) / held.mean(axis=1))), 4)
    off_course = since_start & (
        (np.linalg.norm(flown.pos_ned_m - series.pos_sp_ned_m, axis=1) > _DIVERGED_POS_M)
        | (flown.att_error_angle_deg > _DIVERGED_ATT_DEG)
    )
    diverged = bool(off_course.any())
    # Times from the profile's start: the log's own clock starts wherever the vehicle was armed.
    t0 = float(series.time_s[np.argmax(since_start)])
    diverged_at = round(float(series.time_s[np.argmax(off_course)]) - t0, 3) if diverged else None
    first_saturated: list[float | None] = []
    for motor in range(series.motor_saturated.shape[1]):
        hits = np.flatnonzero(series.motor_saturated[:, motor] & window)
        first_saturated.append(round(float(series.time_s[hits[0]]) - t0, 3) if hits.size else None)
    return LogScores(
        file=series.file,
        allocator=series.allocator,
        scenario=series.scenario,
        scored_on="estimate" if series.truth is None else "truth",
        window_s=round(float(window.sum()) * dt, 3),
        diverged=diverged,
        diverged_at_s=diverged_at,
        pos_rmse_m=_rounded(np.sqrt(np.mean(pos_err**2, axis=0)), 5),
        att_rmse_deg=_rounded(np.sqrt(np.mean(att_err**2, axis=0)), 4),
        att_max_err_deg=_rounded(np.max(np.abs(att_err), axis=0), 4),
        max_unit_thrust_kgf=_rounded(unit[window].max(axis=0) / KGF_N, 4),
        mean_unit_thrust_kgf=_rounded(unit[window].mean(axis=0) / KGF_N, 4),
        motor_saturated_s=_rounded(series.motor_saturated[window].sum(axis=0) * dt, 3),
        motor_first_saturated_at_s=first_saturated,
        balance_hold=balance,
        max_tilt_deg=_rounded(np.degrees(np.abs(flown.tilt_rad[window]).max(axis=0)), 2),
        alloc_us={
            "mean": round(float(series.alloc_time_us.mean()), 2),
            "p99": round(float(np.percentile(series.alloc_time_us, 99)), 2),
        },
        fallback_steps=int(series.fallback.sum()),
        fallback_share=round(float(series.fallback.mean()), 4),
        dropped_messages=series.dropped_messages,
        **_estimation_errors(series.estimate, series.truth, window),
    )


def _estimation_errors(
    estimate: Track, truth: Track | None, window: np.ndarray
) -> dict[str, list[float] | None]:
    """RMSE of the FC's estimate against the truth over the window (None without truth)."""
    if truth is None:
        return {"est_att_rmse_deg": None, "est_pos_rmse_m": None, "est_tilt_rmse_deg": None}

    def rmse(error: np.ndarray) -> np.ndarray:
        return np.asarray(np.sqrt(np.mean(error[window] ** 2, axis=0)))

    att = np.degrees(_wrap(estimate.att_rpy_rad - truth.att_rpy_rad))
    return {
        "est_att_rmse_deg": _rounded(rmse(att), 4),
        "est_pos_rmse_m": _rounded(rmse(estimate.pos_ned_m - truth.pos_ned_m), 5),
        "est_tilt_rmse_deg": _rounded(rmse(np.degrees(estimate.tilt_rad - truth.tilt_rad)), 4),
    }


def _wrap(angle_rad: np.ndarray) -> np.ndarray:
    wrapped: np.ndarray = (angle_rad + math.pi) % (2 * math.pi) - math.pi
    return wrapped


def _rounded(values: np.ndarray, digits: int) -> list[float]:
    return [round(float(v), digits) for v in values]
