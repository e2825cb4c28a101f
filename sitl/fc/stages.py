"""Where the FC's time goes per armed frame, by stage, for the bench's end-of-run line.

Laps of one perf_counter each: a stage's time is from the previous lap to its own, so the
stages tile the frame without a second clock read, and nothing is allocated per frame.
"""

from __future__ import annotations

from time import perf_counter

from firmware_model import CoreStage

__all__ = ["DECODE", "ENCODE", "ESTIMATOR", "STAGE_NAMES", "TELEMETRY", "StageTimes"]

# FlightCore's own stages keep their numbers: the core's lap hook needs no translation.
DECODE, ESTIMATOR, ENCODE, TELEMETRY = range(len(CoreStage), len(CoreStage) + 4)
_REPORT_ORDER = (
    DECODE,
    ESTIMATOR,
    CoreStage.CONTROLLER,
    CoreStage.ALLOCATOR,
    CoreStage.MIXER,
    ENCODE,
    TELEMETRY,
)
STAGE_NAMES = ("decode", "estimator", "controller", "allocator", "mixer", "encode", "telemetry")
"""In the order of the report line (the order a frame runs them)."""


class StageTimes:
    """Seconds per stage summed over the frames counted (those of an armed vehicle)."""

    def __init__(self) -> None:
        self._sums_s = [0.0] * (len(CoreStage) + 4)
        self._last_s = 0.0
        self.counting = False
        self.frames = 0

    def reset(self) -> None:
        """A new run: nothing counted yet."""
        self._sums_s = [0.0] * len(self._sums_s)
        self.counting = False
        self.frames = 0

    def start(self) -> None:
        """Time from now on belongs to the next lap's stage."""
        self._last_s = perf_counter()

    def lap(self, stage: int) -> None:
        """The stage `stage` ends now (counted only while `counting`)."""
        now = perf_counter()
        if self.counting:
            self._sums_s[stage] += now - self._last_s
        self._last_s = now

    def report(self) -> str | None:
        """The end-of-run line's text, µs per counted frame (None: no frame counted)."""
        if not self.frames:
            return None
        scale = 1e6 / self.frames
        return "stages per armed frame (us): " + ", ".join(
            f"{name} {self._sums_s[stage] * scale:.0f}"
            for name, stage in zip(STAGE_NAMES, _REPORT_ORDER, strict=True)
        )
