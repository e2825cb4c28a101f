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
        self._arm = [tuple(a) for a in arm_axis.tolist()]
        self.tau_s = tau_s
        self.reset()

    def reset(self) -> None:
        """Unset: the next good tilt reading starts each estimate."""
        count = len(self._arm)
        self.tilt_rad: list[float] = [math.nan] * count
        self.rate_rps: list[float] = [0.0] * count

    def update(
        self, tilt_meas: list[float], rate_meas: list[float], body_rate: list[float], dt_s: float
    ) -> bool:
        """One step; a non-finite reading of a unit is skipped. True if every reading was good."""
        gain = min(dt_s / self.tau_s, 1.0)
        wx, wy, wz = body_rate
        good = True
        tilts, rates = self.tilt_rad, self.rate_rps
        for i, (ax, ay, az) in enumerate(self._arm):
            rate = rate_meas[i]
            if math.isfinite(rate):
                rates[i] = rate
            else:
                good = False
            measured = tilt_meas[i]
            previous = tilts[i]
            if math.isnan(previous):
                if math.isfinite(measured):
                    tilts[i] = measured
                else:
                    good = False
                continue
            tilt = previous + dt_s * (rates[i] - (ax * wx + ay * wy + az * wz))
            if math.isfinite(measured):
                tilt += gain * (measured - previous)
            else:
                good = False
            tilts[i] = tilt
        return good
