"""The estimates the commander flies on: the last finite one, and the non-finite ones in a row
held over (a lost sample: the motors hold, the controller never sees it)."""

from __future__ import annotations

from firmware_model import VehicleEstimate

from ..topics.reporter import SEV_INFO, SEV_WARNING, Reporter

__all__ = ["EstimateGate"]


class EstimateGate:
    """Keeps the last finite estimate; says when non-finite ones start and when they end."""

    def __init__(self, report: Reporter) -> None:
        self.report = report
        self.last: VehicleEstimate | None = None
        self._bad = 0  # non-finite estimates in a row

    def accept(self, est: VehicleEstimate) -> bool:
        """Keep a finite estimate (True); count a non-finite one (False)."""
        if not est.finite:
            self._bad += 1
            if self._bad == 1:
                self.report.say(SEV_WARNING, "Simulator state not finite: holding the motors")
            return False
        if self._bad:
            self.report.say(SEV_INFO, f"Simulator state finite again after {self._bad} samples")
            self._bad = 0
        self.last = est
        return True
