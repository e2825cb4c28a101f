"""Unit tilt filter: each α̂_i from its unit IMU's rate, pulled toward its late tilt reading."""

from __future__ import annotations

import math

from ..rotation import Vec

__all__ = ["UnitTiltFilter"]


class UnitTiltFilter:
    """α̂ += Δt (ω_iy − a_i·ω̂) + (Δt/τ)(α_meas − α̂⁻¹): a complementary filter per unit.

    The tilt reading is one control step late, so it is compared with the estimate one step
    ago (α̂⁻¹), not the present one; the rate term carries the estimate over that step.
    """

    def __init__(self, arm_axis: Vec, tau_s: float) -> None:
        self._arm = [(ax, ay, az) for ax, ay, az in arm_axis.tolist()]
        self.tau_s = tau_s
        self.reset()

    def reset(self) -> None:
        """Unset: the next good tilt reading starts each estimate."""
        count = len(self._arm)
        self.tilt_rad: list[float] = [math.nan] * count
        self.rate_rps: list[float] = [0.0] * count
        self._started = False

    def update(
        self, tilt_meas: list[float], rate_meas: list[float], body_rate: list[float], dt_s: float
    ) -> bool:
        """One step; a non-finite reading of a unit is skipped. True if every reading was good."""
        wx, wy, wz = body_rate
        if self._started and math.isfinite(sum(tilt_meas) + sum(rate_meas)):
            gain = min(dt_s / self.tau_s, 1.0)
            self.rate_rps = rate_meas
            self.tilt_rad = [
                previous + dt_s * (rate - (ax * wx + ay * wy + az * wz)) + gain * (meas - previous)
                for previous, rate, meas, (ax, ay, az) in zip(
                    self.tilt_rad, rate_meas, tilt_meas, self._arm, strict=True
                )
            ]
            return True
        return self._update_with_gaps(tilt_meas, rate_meas, (wx, wy, wz), dt_s)

    def _update_with_gaps(
        self,
        tilt_meas: list[float],
        rate_meas: list[float],
        body_rate: tuple[float, float, float],
        dt_s: float,
    ) -> bool:
        """The same per unit, skipping non-finite readings, and starting units not yet started."""
        gain = min(dt_s / self.tau_s, 1.0)
        wx, wy, wz = body_rate
        good = True
        tilts, rates = self.tilt_rad, list(self.rate_rps)
        for i, (ax, ay, az) in enumerate(self._arm):
            if math.isfinite(rate_meas[i]):
                rates[i] = rate_meas[i]
            else:
                good = False
            measured, previous = tilt_meas[i], tilts[i]
            if math.isnan(previous):
                tilts[i] = measured if math.isfinite(measured) else previous
            else:
                tilts[i] = previous + dt_s * (rates[i] - (ax * wx + ay * wy + az * wz))
                if math.isfinite(measured):
                    tilts[i] += gain * (measured - previous)
            good = good and math.isfinite(measured)
        self.rate_rps = rates
        self._started = not any(math.isnan(t) for t in tilts)
        return good
