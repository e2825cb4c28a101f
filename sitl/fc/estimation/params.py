"""The estimator's parameters: EKF_TYPE, the EKF2 readiness time, and every EKF2-style
parameter of firmware_model's estimator (the estimator is rebuilt when they change)."""

from __future__ import annotations

from firmware_model import EstimatorParams
from firmware_model.estimator.params import ESTIMATOR_PARAMETERS

from ..params import INT32, REAL32, ParamSpec

__all__ = ["EKF_TYPES", "GPS_REQUIRED_S", "estimator_specs"]

EKF_TYPES: dict[str, int] = {"ekf": 1, "truth": 10}
"""EKF_TYPE values: the FC's own estimator, or the simulator's truth (10, as ArduPilot's
AHRS_EKF_TYPE for SITL)."""
GPS_REQUIRED_S = 10.0
"""EKF2_REQ_GPS_H's default: unbroken GPS aiding before home and arming (PX4's default)."""


def estimator_specs() -> list[ParamSpec]:
    """EKF_TYPE, the EKF2 readiness time, and every EKF2-style parameter of the estimator."""
    defaults = EstimatorParams()
    return [
        ParamSpec(
            "EKF_TYPE",
            INT32,
            EKF_TYPES["ekf"],
            min(EKF_TYPES.values()),
            max(EKF_TYPES.values()),
            "",
            "state estimate: " + ", ".join(f"{v} {n}" for n, v in EKF_TYPES.items()),
        ),
        ParamSpec(
            "EKF2_REQ_GPS_H",
            REAL32,
            GPS_REQUIRED_S,
            0.1,
            100.0,
            "s",
            "GPS must have been fused this long, unbroken, before home is set and arming allowed",
        ),
        *(
            ParamSpec(
                name,
                REAL32,
                float(getattr(defaults, spec.field)),
                spec.min_value,
                spec.max_value,
                "",
                spec.description,
            )
            for name, spec in ESTIMATOR_PARAMETERS.items()
        ),
    ]
