"""The trapezoid attitude profile of MAV_CMD_USER_1: queued or started, timed, reported."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from firmware_model import ProfilePhase, TrapezoidProfile

from ...link import mavlink
from ..topics.reporter import SEV_INFO, SEV_WARNING, Reporter

__all__ = ["ProfileRun"]

_PROFILE_CMD = mavlink.MAV_CMD_USER_1


@dataclass
class _Run:
    """One profile: queued until started, then timed in flight time."""

    profile: TrapezoidProfile
    delay_s: float
    started: bool = False
    phase: ProfilePhase | None = None
    progress_pct: int = -1


class ProfileRun:
    """At most one profile; its phases go out as STATUSTEXT, its progress in 10 % steps as
    IN_PROGRESS ACKs of MAV_CMD_USER_1, and its end as the final ACK."""

    def __init__(self, report: Reporter) -> None:
        self.report = report
        self._run: _Run | None = None

    def queue(self, profile: TrapezoidProfile, delay_s: float, flight_s: float | None) -> None:
        """Start `profile` `delay_s` after flight time `flight_s`, or with None queue it for the
        first armed step; a profile already running is aborted, replaced."""
        self.end(mavlink.MAV_RESULT_FAILED, "replaced")
        self._run = _Run(profile, delay_s)
        if flight_s is None:
            self.report.say(SEV_INFO, f"Profile queued: starts {delay_s:g} s after arming")
        else:
            self.start(flight_s)

    def start(self, flight_s: float) -> None:
        """Start a queued profile its delay after flight time `flight_s`."""
        run = self._run
        if run is None or run.started:
            return
        p = run.profile
        run.profile = TrapezoidProfile(
            p.axis, p.amplitude_rad, p.ramp_up_s, p.hold_s, p.ramp_down_s, flight_s + run.delay_s
        )
        run.started = True

    @property
    def running(self) -> bool:
        """A profile is queued or under way."""
        return self._run is not None

    def target(self, flight_s: float, yaw_rad: float) -> tuple[np.ndarray, np.ndarray] | None:
        """R_wb and its rate Ω_d (R_d's frame) the running profile asks for at `flight_s`
        (None: no profile running)."""
        run = self._run
        if run is None or not run.started:
            return None
        return run.profile.attitude(flight_s, yaw_rad), run.profile.body_rates(flight_s)

    def track(self, flight_s: float) -> None:
        """After a control step: say a new phase, ACK progress, end the profile when done."""
        run = self._run
        if run is None or not run.started:
            return
        p = run.profile
        phase = p.phase(flight_s)
        span = max(p.end_s - p.start_s, 1e-9)
        pct = int(max(0.0, min(1.0, (flight_s - p.start_s) / span)) * 100.0) // 10 * 10
        if phase is not run.phase:
            run.phase = phase
            self.report.say(SEV_INFO, f"Profile {p.axis}: {phase.name.lower().replace('_', ' ')}")
        if phase is ProfilePhase.DONE:
            self.end(mavlink.MAV_RESULT_ACCEPTED, None)
        elif pct != run.progress_pct:
            run.progress_pct = pct
            self.report.ack(_PROFILE_CMD, mavlink.MAV_RESULT_IN_PROGRESS, pct)

    def end(self, result: int, why: str | None) -> None:
        """End the profile (if any) with the final ACK; `why` it was aborted, if it was."""
        if self._run is None:
            return
        self._run = None
        if why is not None:
            self.report.say(SEV_WARNING, f"Profile aborted: {why}")
        self.report.ack(_PROFILE_CMD, result, 100 if result == mavlink.MAV_RESULT_ACCEPTED else 0)

    def phase_id(self, flight_s: float) -> int:
        """OCTO_PROFILE_PHASE of the running profile at `flight_s` (255: none)."""
        run = self._run
        if run is None or not run.started:
            return mavlink.OCTO_PROFILE_NONE
        return int(run.profile.phase(flight_s))
