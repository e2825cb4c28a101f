"""The FC's clocks: sim time, when the next control step is due, flight time since arming."""

from __future__ import annotations

__all__ = ["FlightClock"]


class FlightClock:
    """Sim time of the last sensor frame, the control schedule and the flight's start."""

    def __init__(self) -> None:
        self.time_s = 0.0
        self.arm_time_s = 0.0
        self._next_control_s = 0.0
        self._start_pending = False

    def tick(self, time_s: float) -> None:
        """A sensor frame at `time_s`."""
        self.time_s = time_s

    def control_due(self, rate_hz: float) -> bool:
        """Whether a control step at `rate_hz` is due at this frame (then the next is booked)."""
        if self.time_s + 1e-9 < self._next_control_s:
            return False
        self._next_control_s = self.time_s + 1.0 / rate_hz - 1e-7
        return True

    def arm(self) -> None:
        """Armed now: control is due at once, the flight starts at the first armed step."""
        self.arm_time_s = self.time_s
        self._start_pending = True
        self._next_control_s = 0.0

    def start_flight(self) -> bool:
        """At an armed step: True the first time after arming, when flight time starts at 0
        (as an in-process run starts)."""
        if not self._start_pending:
            return False
        self._start_pending = False
        self.arm_time_s = self.time_s
        return True

    def restart(self) -> None:
        """A new simulator run: control is due at its first frame."""
        self._next_control_s = 0.0

    def flight_s(self) -> float:
        """Flight time, exact to the microsecond of the sim clock, whatever the arming time
        (a raw float difference rounds differently for different offsets and would move a
        profile corner by a control step from one run to the next)."""
        return round((self.time_s - self.arm_time_s) * 1e6) / 1e6
