"""The estimator's health as a frozen snapshot, for the FC to report (e.g. ESTIMATOR_STATUS)."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["EstimatorStatus"]


@dataclass(frozen=True)
class EstimatorStatus:
    """Alignment, GPS aiding, and per sensor: samples rejected as faulty, gated, last test ratio.

    A test ratio is innovation² / (gate² · S), the largest over a measurement's axes: above 1 the
    measurement was gated. NaN until the measurement was first tested.
    """

    aligned: bool  # roll, pitch and yaw initialised
    gps_fusion_age_s: float  # since the last GPS fusion or reset; inf before the first
    dead_reckoning: bool  # GPS aided once, but not within EKF2_DRK_T
    gps_reset_count: int  # position and velocity reset to GPS after EKF2_GPS_RST_T gated
    pos_horiz_accuracy_m: float  # √(P_xx + P_yy), as EKF2's eph
    pos_vert_accuracy_m: float  # √P_zz, as EKF2's epv
    att_accuracy_rad: tuple[float, float, float]  # √diag P_δθ: 1σ of rotation about N, E, D
    imu_rejected_count: int
    unit_rejected_count: int
    mag_rejected_count: int
    baro_rejected_count: int
    gps_rejected_count: int
    mag_gated_count: int
    baro_gated_count: int
    gps_pos_gated_count: int
    gps_vel_gated_count: int
    mag_test_ratio: float
    baro_test_ratio: float
    gps_pos_test_ratio: float
    gps_vel_test_ratio: float
