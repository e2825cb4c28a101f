"""Measurement models and gates: baro height, magnetic heading, delayed GPS position/velocity."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._delay_buffer import DelayBuffer
from ._eskf import ACCEL_BIAS, ANGLE, POS, STATE_COUNT, VEL, ErrorStateFilter
from .params import EstimatorParams

__all__ = ["GpsOutcome", "fuse_baro", "fuse_gps", "fuse_heading", "magnetic_heading_error"]


def _row(entries: dict[int, float]) -> np.ndarray:
    h = np.zeros(STATE_COUNT)
    for index, value in entries.items():
        h[index] = value
    return h


_BARO_ROW = _row({POS + 2: -1.0})  # h = −p_z
_HEADING_ROW = _row({ANGLE + 2: -1.0})  # the field's heading turns against a yaw error δθ_z
_MIN_HORIZONTAL_FRAC = 0.1
"""Smallest horizontal share of the field for a heading: near a magnetic pole it has none."""


def _wrap(angle_rad: float) -> float:
    return math.remainder(angle_rad, math.tau)


def _gate_and_fuse(
    ekf: ErrorStateFilter, h: np.ndarray, innovation: float, noise_var: float, gate_sd: float
) -> float:
    """Fuse one scalar if its test ratio y² / (gate² S) is at most 1; return the ratio.

    `innovation` is z − h(nominal); the gate sees it net of this batch's pending δx.
    """
    net = innovation - float(h @ ekf.dx)
    ratio = net * net / (gate_sd * gate_sd * ekf.innovation_variance(h, noise_var))
    if ratio <= 1.0:
        ekf.fuse(h, innovation, noise_var)
    return ratio


def fuse_baro(ekf: ErrorStateFilter, height_m: float, params: EstimatorParams) -> float:
    """Gate and fuse a baro height; returns its test ratio (fused when ≤ 1)."""
    return _gate_and_fuse(
        ekf, _BARO_ROW, height_m + ekf.pos[2], params.baro_noise_m**2, params.baro_gate_sd
    )


def magnetic_heading_error(
    ekf: ErrorStateFilter, field: list[float], declination_rad: float
) -> tuple[float, float] | None:
    """Heading of the measured field in the estimated world frame minus the declination, and
    the field's horizontal strength; None where the field is too steep to give a heading."""
    r = ekf.R
    mx = r[0] * field[0] + r[1] * field[1] + r[2] * field[2]
    my = r[3] * field[0] + r[4] * field[1] + r[5] * field[2]
    horizontal = math.hypot(mx, my)
    if horizontal < _MIN_HORIZONTAL_FRAC * math.sqrt(field[0] ** 2 + field[1] ** 2 + field[2] ** 2):
        return None
    return _wrap(math.atan2(my, mx) - declination_rad), horizontal


def fuse_heading(ekf: ErrorStateFilter, field: list[float], params: EstimatorParams) -> float:
    """Gate and fuse the magnetic heading (yaw only: the tilt comes from gravity and GPS).

    The field noise maps to heading noise through the horizontal strength: σ_ψ = σ_m / |m_h|.
    Returns the test ratio (NaN when the field gives no heading).
    """
    error = magnetic_heading_error(ekf, field, math.radians(params.mag_declination_deg))
    if error is None:
        return math.nan
    innovation, horizontal = error
    noise_var = (params.mag_noise_gauss / horizontal) ** 2
    return _gate_and_fuse(ekf, _HEADING_ROW, innovation, noise_var, params.mag_gate_sd)


@dataclass(frozen=True)
class GpsOutcome:
    """What one GPS fix did: test ratios and whether position and velocity were fused."""

    pos_test_ratio: float
    vel_test_ratio: float
    pos_fused: bool
    vel_fused: bool


def _gps_rows(ekf: ErrorStateFilter, delay_s: float) -> np.ndarray:
    """H of [p, v] at t − d in terms of the present error: H(I − A d), first order in d.

    δp(t − d) = δp − d δv;  δv(t − d) = δv + d [R f]× δθ + d R δb_a.
    """
    H = np.zeros((6, STATE_COUNT))
    fx, fy, fz = ekf.force_world
    r = ekf.R
    d = delay_s
    for i in range(3):
        H[i, POS + i] = 1.0
        H[i, VEL + i] = -d
        H[3 + i, VEL + i] = 1.0
        H[3 + i, ACCEL_BIAS : ACCEL_BIAS + 3] = (d * r[3 * i], d * r[3 * i + 1], d * r[3 * i + 2])
    H[3:6, ANGLE : ANGLE + 3] = d * np.array([[0.0, -fz, fy], [fz, 0.0, -fx], [-fy, fx, 0.0]])
    return H


def fuse_gps(
    ekf: ErrorStateFilter,
    buffer: DelayBuffer,
    time_s: float,
    pos: list[float],
    vel: list[float],
    params: EstimatorParams,
) -> GpsOutcome:
    """Compare a fix with the buffered state of its time; gate position and velocity apart
    (each passes when all its axes do) and fuse the passing ones, axis by axis."""
    delay_s = params.gps_delay_s
    past = buffer.at(time_s - delay_s)
    H = _gps_rows(ekf, delay_s)
    innovation = np.array(pos + vel) - np.array(past)
    net = innovation - H @ ekf.dx
    noise_var = np.array([params.gps_pos_noise_m**2] * 3 + [params.gps_vel_noise_mps**2] * 3)
    variance = np.einsum("ij,jk,ik->i", H, ekf.P, H) + noise_var
    gates = np.array([params.gps_pos_gate_sd] * 3 + [params.gps_vel_gate_sd] * 3)
    ratios = (net * net / (gates * gates * variance)).tolist()
    pos_ratio, vel_ratio = max(ratios[:3]), max(ratios[3:])
    pos_fused, vel_fused = pos_ratio <= 1.0, vel_ratio <= 1.0
    raw = innovation.tolist()
    for i in range(6):
        if pos_fused if i < 3 else vel_fused:
            ekf.fuse(H[i], raw[i], float(noise_var[i]))
    return GpsOutcome(pos_ratio, vel_ratio, pos_fused, vel_fused)
