"""Vector PID with a clamped integrator and derivative on the measurement."""

from __future__ import annotations

import numpy as np

from .rotation import Vec


class VectorPID:
    """u = Kp e + clamp(∫ Ki e dt) − Kd d(measurement)/dt, element-wise.

    The arithmetic runs on plain floats: with three or four elements, numpy's per-call cost
    was most of the controller's time.
    """

    def __init__(self, kp: Vec, ki: Vec, kd: Vec, integral_limit: float) -> None:
        self.kp, self.ki, self.kd = kp, ki, kd
        self._gains = list(zip(kp.tolist(), ki.tolist(), kd.tolist(), strict=True))
        self.integral_limit = integral_limit
        self._integral = [0.0] * len(self._gains)
        self._last_measurement: list[float] | None = None

    @property
    def integral(self) -> Vec:
        """The integrator's state, ∫ Ki e dt after the clamp."""
        return np.array(self._integral)

    def update(self, error: Vec, measurement: Vec, dt_s: float) -> Vec:
        """One step; the integrator holds its value at the clamp (anti-windup)."""
        return np.array(self.update_floats(error.tolist(), measurement.tolist(), dt_s))

    def update_floats(
        self, error: list[float], measurement: list[float], dt_s: float
    ) -> list[float]:
        """`update` on plain floats, for callers that keep their vectors as lists."""
        limit = self.integral_limit
        last = measurement if self._last_measurement is None else self._last_measurement
        output, integral = [], []
        for (kp, ki, kd), e, i, m, m_last in zip(
            self._gains, error, self._integral, measurement, last, strict=True
        ):
            i = min(max(i + ki * e * dt_s, -limit), limit)
            integral.append(i)
            output.append(kp * e + i - kd * ((m - m_last) / dt_s))
        self._integral = integral
        self._last_measurement = measurement
        return output

    def reset(self) -> None:
        """Zero the integrator and forget the last measurement."""
        self._integral = [0.0] * len(self._gains)
        self._last_measurement = None
