"""Link facts the FC process keeps for telemetry: simulator freshness, the raw GPS fix
and sensor samples, the estimator's health, message counts."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from firmware_model import ROTOR_COUNT, EstimatorStatus

__all__ = ["FcStatus"]


@dataclass
class FcStatus:
    """Link facts telemetry reports besides the commander's state."""

    sim_fresh: bool = False
    dropped: int = 0  # every message dropped on any link (the FC process sums it)
    rejected: int = 0  # of those, well-framed GCS messages dropped for their content
    received: int = 0  # messages decoded on the GCS links
    motor_thrust_n: np.ndarray = field(default_factory=lambda: np.zeros(ROTOR_COUNT))  # measured
    gps: Any = None  # the last HIL_GPS: the receiver's raw fix
    sensor: Any = None  # the last HIL_SENSOR id 0: IMU, mag, baro as measured
    baro: Any = None  # the last HIL_SENSOR id 0 that carried the barometer
    estimator: EstimatorStatus | None = None  # None: not flying on the FC's own estimator
