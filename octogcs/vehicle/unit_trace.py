"""Each unit's thrust and tilt over the last seconds: what a pilot watches during a profile."""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

__all__ = ["UnitTrace", "UnitTraceRecorder", "unit_thrusts_n"]

TRACE_WINDOW_S = 10.0
TRACE_PERIOD_S = 0.1  # one sample per period, whatever the control rate (250 Hz here)


@dataclass(frozen=True)
class UnitTrace:
    """Per unit, oldest first, one sample per `period_s`: the peak thrust of the period (the
    limit is crossed by peaks) and the last tilt."""

    period_s: float = TRACE_PERIOD_S
    thrust_n: tuple[tuple[float, ...], ...] = ()
    tilt_rad: tuple[tuple[float, ...], ...] = ()


def unit_thrusts_n(motor_thrust_n: Sequence[float]) -> tuple[float, ...]:
    """Unit thrusts T_i from the rotor thrusts (unit-major: rotors 2i and 2i+1 make unit i)."""
    return tuple(a + b for a, b in zip(motor_thrust_n[0::2], motor_thrust_n[1::2], strict=True))


class UnitTraceRecorder:
    """Folds control steps into a `UnitTrace`; not thread-safe (the model holds its lock)."""

    def __init__(self, window_s: float = TRACE_WINDOW_S, period_s: float = TRACE_PERIOD_S):
        self.period_s = period_s
        self._samples = round(window_s / period_s)
        self._thrust: list[deque[float]] = []  # one per unit, from the first step on
        self._tilt: list[deque[float]] = []
        self._period_end_s = -math.inf

    def add(self, now_s: float, thrust_n: Sequence[float], tilt_rad: Sequence[float]) -> None:
        """One control step's unit thrusts and tilts at `now_s` (monotonic seconds)."""
        if not self._thrust:
            self._thrust = [deque(maxlen=self._samples) for _ in thrust_n]
            self._tilt = [deque(maxlen=self._samples) for _ in thrust_n]
        if now_s >= self._period_end_s:
            self._period_end_s = now_s + self.period_s
            for unit, (thrust, tilt) in enumerate(zip(thrust_n, tilt_rad, strict=True)):
                self._thrust[unit].append(thrust)
                self._tilt[unit].append(tilt)
            return
        for unit, (thrust, tilt) in enumerate(zip(thrust_n, tilt_rad, strict=True)):
            self._thrust[unit][-1] = max(self._thrust[unit][-1], thrust)
            self._tilt[unit][-1] = tilt

    def snapshot(self) -> UnitTrace:
        """The trace so far (empty before the first step)."""
        return UnitTrace(
            self.period_s,
            tuple(tuple(values) for values in self._thrust),
            tuple(tuple(values) for values in self._tilt),
        )
