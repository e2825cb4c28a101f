"""Trapezoidal attitude profile: ramp up, hold, ramp down on one axis; a pure function of time."""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np

from .rotation import Vec, euler_to_rot

__all__ = ["AXES", "ProfilePhase", "TrapezoidProfile"]

AXES = ("roll", "pitch", "yaw")
_MAX_TILT_AMPLITUDE_RAD = math.radians(90.0)


class ProfilePhase(enum.IntEnum):
    """Where in the profile a time falls (the value is what the FC reports)."""

    BEFORE = 0
    RAMP_UP = 1
    HOLD = 2
    RAMP_DOWN = 3
    DONE = 4


@dataclass(frozen=True)
class TrapezoidProfile:
    """Angle on `axis`: 0 until start, linear to amplitude, held, linear back to 0."""

    axis: str
    amplitude_rad: float
    ramp_up_s: float
    hold_s: float
    ramp_down_s: float
    start_s: float = 0.0

    def __post_init__(self) -> None:
        if self.axis not in AXES:
            raise ValueError(f"profile axis must be one of {', '.join(AXES)}, got {self.axis!r}")
        durations = {
            "ramp_up_s": self.ramp_up_s,
            "hold_s": self.hold_s,
            "ramp_down_s": self.ramp_down_s,
            "start_s": self.start_s,
        }
        for name, value in durations.items():
            if not math.isfinite(value) or value < 0.0:
                raise ValueError(f"profile {name} must be a finite duration >= 0, got {value}")
        if not math.isfinite(self.amplitude_rad):
            raise ValueError("profile amplitude must be finite")
        if self.axis != "yaw" and abs(self.amplitude_rad) > _MAX_TILT_AMPLITUDE_RAD:
            raise ValueError(
                f"{self.axis} amplitude {math.degrees(self.amplitude_rad):.1f}° exceeds ±90°"
            )

    @property
    def end_s(self) -> float:
        """Time at which the profile is back at zero."""
        return self.start_s + self.ramp_up_s + self.hold_s + self.ramp_down_s

    @property
    def hold_window_s(self) -> tuple[float, float]:
        """Start and end of the hold phase."""
        begin = self.start_s + self.ramp_up_s
        return begin, begin + self.hold_s

    def phase(self, time_s: float) -> ProfilePhase:
        """The phase at `time_s`; each corner belongs to the phase it starts."""
        hold_begin, hold_end = self.hold_window_s
        if time_s < self.start_s:
            return ProfilePhase.BEFORE
        if time_s < hold_begin:
            return ProfilePhase.RAMP_UP
        if time_s < hold_end:
            return ProfilePhase.HOLD
        if time_s < self.end_s:
            return ProfilePhase.RAMP_DOWN
        return ProfilePhase.DONE

    def angle_rad(self, time_s: float) -> float:
        """The commanded angle at `time_s`."""
        hold_begin, hold_end = self.hold_window_s
        if time_s <= self.start_s or time_s >= self.end_s:
            return 0.0
        if time_s < hold_begin:
            return self.amplitude_rad * (time_s - self.start_s) / self.ramp_up_s
        if time_s <= hold_end:
            return self.amplitude_rad
        return self.amplitude_rad * (self.end_s - time_s) / self.ramp_down_s

    def angle_rate_rps(self, time_s: float) -> float:
        """d/dt of `angle_rad`; at a corner, the rate of the phase the corner starts."""
        phase = self.phase(time_s)
        if phase is ProfilePhase.RAMP_UP:
            return self.amplitude_rad / self.ramp_up_s
        if phase is ProfilePhase.RAMP_DOWN:
            return -self.amplitude_rad / self.ramp_down_s
        return 0.0

    def body_rates(self, time_s: float) -> Vec:
        """Ω_d of `attitude` in R_d's frame: with the other two Euler angles zero below the
        heading (ZYX), the Euler rate maps to the body rate about the profile's own axis."""
        rates = np.zeros(3)
        rates[AXES.index(self.axis)] = self.angle_rate_rps(time_s)
        return rates

    def attitude(self, time_s: float, yaw_rad: float = 0.0) -> Vec:
        """R_d: the profile angle on its axis, about the given heading (ZYX Euler)."""
        angles = [0.0, 0.0, float(yaw_rad)]  # plain floats: the same sum as numpy's
        angles[AXES.index(self.axis)] += self.angle_rad(time_s)
        return euler_to_rot(angles[0], angles[1], angles[2])
