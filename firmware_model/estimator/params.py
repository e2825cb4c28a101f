"""Estimator parameters: EKF2 names and defaults, their fields, ranges and descriptions."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from ..errors import FirmwareModelError

__all__ = ["ESTIMATOR_PARAMETERS", "EstimatorParameterError", "EstimatorParams", "ParamSpec"]

_DEFAULT_DECLINATION_DEG = math.degrees(math.atan2(0.015, 0.216))
"""Declination of the field [0.216, 0.015, 0.428] G (NED) at PX4 SITL's default home, ≈ 3.97°."""
_DEFAULT_INCLINATION_DEG = math.degrees(math.atan2(0.428, math.hypot(0.216, 0.015)))
"""Inclination of the same field, ≈ 63.2° (down positive)."""


class EstimatorParameterError(FirmwareModelError, ValueError):
    """An unknown estimator parameter name, or a value outside its range."""


@dataclass(frozen=True)
class EstimatorParams:
    """Noise, gates, delays and timeouts of the estimator; fields in the EKF2 parameter's unit."""

    gyro_noise_rps: float = 0.015  # EKF2_GYR_NOISE
    accel_noise_mps2: float = 0.35  # EKF2_ACC_NOISE
    gyro_bias_noise_rps2: float = 1.0e-3  # EKF2_GYR_B_NOISE
    accel_bias_noise_mps3: float = 3.0e-3  # EKF2_ACC_B_NOISE
    gps_pos_noise_m: float = 0.5  # EKF2_GPS_P_NOISE
    gps_vel_noise_mps: float = 0.3  # EKF2_GPS_V_NOISE
    baro_noise_m: float = 3.5  # EKF2_BARO_NOISE
    mag_noise_gauss: float = 0.05  # EKF2_MAG_NOISE
    mag_declination_deg: float = _DEFAULT_DECLINATION_DEG  # EKF2_MAG_DECL
    mag_inclination_deg: float = _DEFAULT_INCLINATION_DEG  # EKF2_MAG_INCL (ours)
    gps_delay_ms: float = 110.0  # EKF2_GPS_DELAY
    predict_period_us: float = 10000.0  # EKF2_PREDICT_US
    gps_pos_gate_sd: float = 5.0  # EKF2_GPS_P_GATE
    gps_vel_gate_sd: float = 5.0  # EKF2_GPS_V_GATE
    baro_gate_sd: float = 5.0  # EKF2_BARO_GATE
    mag_gate_sd: float = 3.0  # EKF2_MAG_GATE
    angle_init_rad: float = 0.1  # EKF2_ANGERR_INIT
    gyro_bias_init_rps: float = 0.1  # EKF2_GBIAS_INIT
    accel_bias_init_mps2: float = 0.2  # EKF2_ABIAS_INIT
    gps_reset_timeout_s: float = 1.0  # EKF2_GPS_RST_T (ours)
    dead_reckoning_timeout_s: float = 0.5  # EKF2_DRK_T (ours)
    no_aid_timeout_us: float = 5.0e6  # EKF2_NOAID_TOUT
    no_aid_noise_m: float = 10.0  # EKF2_NOAID_NOISE
    tilt_tau_s: float = 0.2  # EKF2_TILT_TAU (ours)

    def __post_init__(self) -> None:
        for name, spec in ESTIMATOR_PARAMETERS.items():
            value = getattr(self, spec.field)
            if not spec.min_value <= value <= spec.max_value:
                raise EstimatorParameterError(
                    f"{name} = {value} is outside [{spec.min_value}, {spec.max_value}]"
                )

    def with_values(self, values: dict[str, float]) -> EstimatorParams:
        """A copy with some parameters set by their EKF2 names (checked against their ranges)."""
        changes: dict[str, float] = {}
        for name, value in values.items():
            spec = ESTIMATOR_PARAMETERS.get(name)
            if spec is None:
                raise EstimatorParameterError(f"unknown estimator parameter {name!r}")
            changes[spec.field] = float(value)
        return dataclasses.replace(self, **changes)

    @property
    def gps_delay_s(self) -> float:
        """EKF2_GPS_DELAY in seconds."""
        return self.gps_delay_ms * 1.0e-3


@dataclass(frozen=True)
class ParamSpec:
    """One EKF2-style parameter: the EstimatorParams field it sets, its range and meaning."""

    field: str
    min_value: float
    max_value: float
    description: str


ESTIMATOR_PARAMETERS: dict[str, ParamSpec] = {
    "EKF2_GYR_NOISE": ParamSpec(
        "gyro_noise_rps", 1e-4, 0.1, "Rate gyro noise for covariance prediction (rad/s)"
    ),
    "EKF2_ACC_NOISE": ParamSpec(
        "accel_noise_mps2", 0.01, 1.0, "Accelerometer noise for covariance prediction (m/s^2)"
    ),
    "EKF2_GYR_B_NOISE": ParamSpec(
        "gyro_bias_noise_rps2", 0.0, 0.01, "Process noise for gyro bias prediction (rad/s^2)"
    ),
    "EKF2_ACC_B_NOISE": ParamSpec(
        "accel_bias_noise_mps3", 0.0, 0.01, "Process noise for accel bias prediction (m/s^3)"
    ),
    "EKF2_GPS_P_NOISE": ParamSpec(
        "gps_pos_noise_m", 0.01, 10.0, "GPS position measurement noise (m); RTK: 0.01-0.02"
    ),
    "EKF2_GPS_V_NOISE": ParamSpec(
        "gps_vel_noise_mps", 0.01, 5.0, "GPS velocity measurement noise (m/s); RTK: 0.05"
    ),
    "EKF2_BARO_NOISE": ParamSpec(
        "baro_noise_m", 0.01, 15.0, "Barometric height measurement noise (m)"
    ),
    "EKF2_MAG_NOISE": ParamSpec(
        "mag_noise_gauss", 0.001, 1.0, "Magnetometer measurement noise (gauss)"
    ),
    "EKF2_MAG_DECL": ParamSpec(
        "mag_declination_deg", -180.0, 180.0, "Magnetic declination, east of true north (deg)"
    ),
    "EKF2_MAG_INCL": ParamSpec(
        "mag_inclination_deg",
        -89.0,
        89.0,
        "Magnetic inclination, down positive (deg); EKF2 takes it from its world magnetic model",
    ),
    "EKF2_GPS_DELAY": ParamSpec(
        "gps_delay_ms", 0.0, 300.0, "GPS measurement delay relative to IMU measurements (ms)"
    ),
    "EKF2_PREDICT_US": ParamSpec(
        "predict_period_us",
        1000.0,
        20000.0,
        "EKF prediction period (us): covariance prediction and fusion at about this period",
    ),
    "EKF2_GPS_P_GATE": ParamSpec(
        "gps_pos_gate_sd", 1.0, 10.0, "Gate size for GPS position fusion (SD)"
    ),
    "EKF2_GPS_V_GATE": ParamSpec(
        "gps_vel_gate_sd", 1.0, 10.0, "Gate size for GPS velocity fusion (SD)"
    ),
    "EKF2_BARO_GATE": ParamSpec("baro_gate_sd", 1.0, 10.0, "Gate size for barometric height (SD)"),
    "EKF2_MAG_GATE": ParamSpec("mag_gate_sd", 1.0, 10.0, "Gate size for magnetic heading (SD)"),
    "EKF2_ANGERR_INIT": ParamSpec(
        "angle_init_rad", 0.0, 1.0, "Initial attitude uncertainty, one SD per axis (rad)"
    ),
    "EKF2_GBIAS_INIT": ParamSpec(
        "gyro_bias_init_rps", 0.0, 0.2, "Initial gyro bias uncertainty, one SD (rad/s)"
    ),
    "EKF2_ABIAS_INIT": ParamSpec(
        "accel_bias_init_mps2", 0.0, 0.5, "Initial accel bias uncertainty, one SD (m/s^2)"
    ),
    "EKF2_GPS_RST_T": ParamSpec(
        "gps_reset_timeout_s",
        0.1,
        10.0,
        "Time GPS position stays outside its gate before position and velocity reset to it (s)",
    ),
    "EKF2_DRK_T": ParamSpec(
        "dead_reckoning_timeout_s",
        0.1,
        10.0,
        "Time without GPS fusion after which the estimate is reported dead reckoning (s)",
    ),
    "EKF2_NOAID_TOUT": ParamSpec(
        "no_aid_timeout_us",
        5.0e5,
        1.0e7,
        "Time without GPS fusion after which a fixed position is fused to hold the tilt (us)",
    ),
    "EKF2_NOAID_NOISE": ParamSpec(
        "no_aid_noise_m", 0.5, 50.0, "Noise of the fixed position fused without aiding (m)"
    ),
    "EKF2_TILT_TAU": ParamSpec(
        "tilt_tau_s", 0.01, 5.0, "Time constant pulling each unit's tilt toward its sensor (s)"
    ),
}
"""Each EKF2-style name → its field, range and description: the FC exposes these over MAVLink.
Ranges and descriptions follow PX4's src/modules/ekf2/*.yaml; "(ours)" fields are not PX4's."""
