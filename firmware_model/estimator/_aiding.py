"""Measurement models and gates: baro height, magnetic heading, delayed GPS position/velocity.

Each innovation z − h(nominal) is formed when its sample arrives and fused at the next EKF step
(≤ EKF2_PREDICT_US later): the error state barely moves in between, the nominal state may.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..rotation import Vec
from ._delay_buffer import DelayBuffer
from ._eskf import ACCEL_BIAS, ANGLE, POS, STATE_COUNT, VEL, ErrorStateFilter
from .params import EstimatorParams

__all__ = [
    "GpsInnovation",
    "GpsOutcome",
    "ScalarInnovation",
    "baro_innovation",
    "fake_position_innovations",
    "fuse_gps",
    "fuse_scalar",
    "gps_innovation",
    "heading_error",
    "heading_innovation",
]

_MIN_HORIZONTAL_FRAC = 0.1
"""Smallest horizontal share of the field for a heading: near a magnetic pole it has none."""


_BARO_ROW = np.zeros(STATE_COUNT)
_BARO_ROW[POS + 2] = -1.0  # h = −p_z
_NORTH_ROW = np.zeros(STATE_COUNT)
_NORTH_ROW[POS] = 1.0
_EAST_ROW = np.zeros(STATE_COUNT)
_EAST_ROW[POS + 1] = 1.0


@dataclass(frozen=True)
class ScalarInnovation:
    """One scalar measurement: y = z − h(nominal), its row H of δx, noise variance and gate."""

    h: Vec
    innovation: float
    noise_var: float
    gate_sd: float


def fuse_scalar(ekf: ErrorStateFilter, m: ScalarInnovation) -> float:
    """Fuse it if its test ratio y² / (gate² S) is at most 1 (y net of this step's δx so far)."""
    net = m.innovation - float(m.h @ ekf.dx)
    pht = ekf.P @ m.h
    variance = float(m.h @ pht) + m.noise_var
    ratio = net * net / (m.gate_sd * m.gate_sd * variance)
    if ratio <= 1.0:
        ekf.fuse(m.h, pht, variance, m.innovation)
    return ratio


def baro_innovation(ekf: ErrorStateFilter, height_m: float, p: EstimatorParams) -> ScalarInnovation:
    """Baro height h = −p_z."""
    return ScalarInnovation(_BARO_ROW, height_m + ekf.pos[2], p.baro_noise_m**2, p.baro_gate_sd)


def fake_position_innovations(
    ekf: ErrorStateFilter, held_ned_m: tuple[float, float], p: EstimatorParams
) -> tuple[ScalarInnovation, ScalarInnovation]:
    """Without aiding, EKF2's fake position: the horizontal position held at `held_ned_m`,
    with EKF2_NOAID_NOISE. It keeps velocity, hence tilt, from wandering; gate as GPS."""
    noise_var = p.no_aid_noise_m**2
    return (
        ScalarInnovation(_NORTH_ROW, held_ned_m[0] - ekf.pos[0], noise_var, p.gps_pos_gate_sd),
        ScalarInnovation(_EAST_ROW, held_ned_m[1] - ekf.pos[1], noise_var, p.gps_pos_gate_sd),
    )


def heading_error(
    ekf: ErrorStateFilter, field: list[float], declination_rad: float
) -> tuple[float, tuple[float, float, float]] | None:
    """Heading of the measured field in the estimated world frame minus the declination, and
    that field m_w (NED); None where the field is too steep to give a heading."""
    r = ekf.R
    mx = r[0] * field[0] + r[1] * field[1] + r[2] * field[2]
    my = r[3] * field[0] + r[4] * field[1] + r[5] * field[2]
    mz = r[6] * field[0] + r[7] * field[1] + r[8] * field[2]
    if math.hypot(mx, my) < _MIN_HORIZONTAL_FRAC * math.sqrt(mx * mx + my * my + mz * mz):
        return None
    return math.remainder(math.atan2(my, mx) - declination_rad, math.tau), (mx, my, mz)


def heading_innovation(
    ekf: ErrorStateFilter, field: list[float], p: EstimatorParams
) -> ScalarInnovation | None:
    """Magnetic heading φ of m_w = Exp(−δθ) m_e: h = [m_x m_z, m_y m_z, −m_h²] / m_h² on δθ.

    The field's heading turns against a world yaw error; through the inclination a tilt error
    turns it too, which the row says (so the tilt's uncertainty is in S). The row is of the
    expected field (EKF2_MAG_DECL, EKF2_MAG_INCL), not the measured one: a row built from the
    same noisy sample as the innovation correlates with it, and walked the tilt by 1.5° in
    `calm` (docs/estimator.md). The field noise maps to heading noise through the measured
    horizontal strength, σ_φ = σ_m / m_h.
    """
    error = heading_error(ekf, field, math.radians(p.mag_declination_deg))
    if error is None:
        return None
    innovation, (mx, my, _) = error
    horizontal2 = mx * mx + my * my
    noise_var = p.mag_noise_gauss**2 / horizontal2
    return ScalarInnovation(
        _heading_row(p.mag_declination_deg, p.mag_inclination_deg),
        innovation,
        noise_var,
        p.mag_gate_sd,
    )


@functools.lru_cache(maxsize=8)
def _heading_row(declination_deg: float, inclination_deg: float) -> Vec:
    """The heading's row H of δx: it depends on the parameters only, so it is built once
    (shared and read only, as the baro's)."""
    declination = math.radians(declination_deg)
    tilt_coupling = math.tan(math.radians(inclination_deg))  # m_z / m_h
    h = np.zeros(STATE_COUNT)
    h[ANGLE : ANGLE + 3] = (
        math.cos(declination) * tilt_coupling,
        math.sin(declination) * tilt_coupling,
        -1.0,
    )
    h.flags.writeable = False
    return h


@dataclass(frozen=True)
class GpsInnovation:
    """A fix against the buffered state of its own time, and its rows H (6×15)."""

    time_s: float
    pos: list[float]
    vel: list[float]
    innovation: Vec  # [p, v] of the fix minus the buffered nominal, NED
    H: Vec


@dataclass(frozen=True)
class GpsOutcome:
    """What one GPS fix did: test ratios and whether position and velocity were fused."""

    pos_test_ratio: float
    vel_test_ratio: float
    pos_fused: bool
    vel_fused: bool


def gps_innovation(
    ekf: ErrorStateFilter,
    buffer: DelayBuffer,
    time_s: float,
    pos: list[float],
    vel: list[float],
    delay_s: float,
) -> GpsInnovation:
    """z − [p, v](t − d) from the buffer; H(I − A d) maps the present error to t − d (first
    order): δp(t − d) = δp − d δv, δv(t − d) = δv + d [R f]× δθ + d R δb_a."""
    past = buffer.at(time_s - delay_s)
    H = np.zeros((6, STATE_COUNT))
    fx, fy, fz = ekf.force_world
    r = ekf.R
    d = delay_s
    for i in range(3):
        H[i, POS + i] = 1.0
        H[i, VEL + i] = -d
        H[3 + i, VEL + i] = 1.0
        H[3 + i, ACCEL_BIAS : ACCEL_BIAS + 3] = (d * r[3 * i], d * r[3 * i + 1], d * r[3 * i + 2])
    H[3:6, ANGLE : ANGLE + 3] = (
        (0.0, -d * fz, d * fy),
        (d * fz, 0.0, -d * fx),
        (-d * fy, d * fx, 0.0),
    )
    innovation = np.array(pos + vel) - np.array(past)
    return GpsInnovation(time_s, pos, vel, innovation, H)


def fuse_gps(ekf: ErrorStateFilter, m: GpsInnovation, p: EstimatorParams) -> GpsOutcome:
    """Gate position and velocity apart (each passes when all its axes do), then fuse the
    passing ones axis by axis."""
    H = m.H
    net = m.innovation - H @ ekf.dx
    noise_var = np.array([p.gps_pos_noise_m**2] * 3 + [p.gps_vel_noise_mps**2] * 3)
    variance = np.einsum("ij,jk,ik->i", H, ekf.P, H) + noise_var
    gates = np.array([p.gps_pos_gate_sd] * 3 + [p.gps_vel_gate_sd] * 3)
    ratios = (net * net / (gates * gates * variance)).tolist()
    pos_ratio, vel_ratio = max(ratios[:3]), max(ratios[3:])
    pos_fused, vel_fused = pos_ratio <= 1.0, vel_ratio <= 1.0
    raw, noise = m.innovation.tolist(), noise_var.tolist()
    for i in range(6):
        if pos_fused if i < 3 else vel_fused:
            h = H[i]
            pht = ekf.P @ h
            ekf.fuse(h, pht, float(h @ pht) + noise[i], raw[i])
    return GpsOutcome(pos_ratio, vel_ratio, pos_fused, vel_fused)
