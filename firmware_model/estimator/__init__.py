"""The FC's state estimator: a 15-state error-state EKF (EKF2-style) and a unit tilt filter."""

from .estimator import Estimator
from .params import ESTIMATOR_PARAMETERS, EstimatorParameterError, EstimatorParams, ParamSpec
from .status import EstimatorStatus

__all__ = [
    "ESTIMATOR_PARAMETERS",
    "Estimator",
    "EstimatorParameterError",
    "EstimatorParams",
    "EstimatorStatus",
    "ParamSpec",
]
