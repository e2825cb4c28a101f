"""Vector PID with a clamped integrator and derivative on the measurement."""

from __future__ import annotations

import numpy as np

from .rotation import Vec


class VectorPID:
    """u = Kp e + clamp(∫ Ki e dt) − Kd d(measurement)/dt, element-wise."""

    def __init__(self, kp: Vec, ki: Vec, kd: Vec, integral_limit: float) -> None:
        self.kp, self.ki, self.kd = kp, ki, kd
        self.integral_limit = integral_limit
        self.integral = np.zeros_like(kp)
        self._last_measurement: Vec | None = None

    def update(self, error: Vec, measurement: Vec, dt_s: float) -> Vec:
        """One step; the integrator holds its value at the clamp (anti-windup)."""
        # minimum(maximum()) is np.clip without its per-call overhead.
        self.integral = np.minimum(
            np.maximum(self.integral + self.ki * error * dt_s, -self.integral_limit),
            self.integral_limit,
        )
        if self._last_measurement is None:
            derivative = np.zeros_like(measurement)
        else:
            derivative = (measurement - self._last_measurement) / dt_s
        self._last_measurement = measurement.copy()
        output: Vec = self.kp * error + self.integral - self.kd * derivative
        return output

    def reset(self) -> None:
        """Zero the integrator and forget the last measurement."""
        self.integral = np.zeros_like(self.kp)
        self._last_measurement = None
