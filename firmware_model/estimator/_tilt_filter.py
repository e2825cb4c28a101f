"""Unit tilt filter: each α̂_i from its unit IMU's rate, pulled toward its late tilt reading."""

from __future__ import annotations

import math

from ..rotation import Vec

__all__ = ["UnitTiltFilter"]


class UnitTiltFilter:
    """α̂ += Δt·α̇ + (Δt/τ)(α_meas − α̂⁻¹), α̇ = ω_iy − a_i·ω̂: a complementary filter per unit.

    The tilt reading is one control step late, so it is compared with the estimate one step
    ago (α̂⁻¹), not the present one; the rate term carries the estimate over that step
    (trapezoidal: the rates are point samples at each end of the step).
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
        self._tilt_rate_rps: list[float] = [0.0] * count  # α̇_i at the last step
        self._started = False

    def update(
        self, tilt_meas: list[float], rate_meas: list[float], body_rate: list[float], dt_s: float
    ) -> bool:
        """One step; a non-finite reading of a unit is skipped. True if every reading was good."""
        wx, wy, wz = body_rate
        if not (self._started and math.isfinite(sum(tilt_meas) + sum(rate_meas))):
            return self._update_with_gaps(tilt_meas, rate_meas, (wx, wy, wz), dt_s)
        gain = min(dt_s / self.tau_s, 1.0)
        half_dt = 0.5 * dt_s
        tilt_rate = [
            rate - (ax * wx + ay * wy + az * wz)
            for rate, (ax, ay, az) in zip(rate_meas, self._arm, strict=True)
        ]
        self.tilt_rad = [
            previous + half_dt * (now + before) + gain * (meas - previous)
            for previous, now, before, meas in zip(
                self.tilt_rad, tilt_rate, self._tilt_rate_rps, tilt_meas, strict=True
            )
        ]
        self._tilt_rate_rps = tilt_rate
        self.rate_rps = rate_meas
        return True

    def _update_with_gaps(
        self,
        tilt_meas: list[float],
        rate_meas: list[float],
        body_rate: tuple[float, float, float],
        dt_s: float,
    ) -> bool:
        """The same per unit, holding a non-finite rate, skipping a non-finite tilt, and starting
        units not yet started."""
        gain = min(dt_s / self.tau_s, 1.0)
        wx, wy, wz = body_rate
        good = all(math.isfinite(x) for x in tilt_meas + rate_meas)
        tilts, rates, tilt_rates = list(self.tilt_rad), list(self.rate_rps), self._tilt_rate_rps
        for i, (ax, ay, az) in enumerate(self._arm):
            if math.isfinite(rate_meas[i]):
                rates[i] = rate_meas[i]
            tilt_rate = rates[i] - (ax * wx + ay * wy + az * wz)
            measured, previous = tilt_meas[i], tilts[i]
            if math.isnan(previous):
                tilts[i] = measured if math.isfinite(measured) else previous
                tilt_rates[i] = tilt_rate
                continue
            tilts[i] = previous + 0.5 * dt_s * (tilt_rate + tilt_rates[i])
            tilt_rates[i] = tilt_rate
            if math.isfinite(measured):
                tilts[i] += gain * (measured - previous)
        self.tilt_rad, self.rate_rps = tilts, rates
        self._started = not any(math.isnan(t) for t in tilts)
        return good
