"""Where the FC's flight logic reports: STATUSTEXT and the ACKs of long-running commands."""

from __future__ import annotations

from typing import Protocol

from ...link import mavlink

__all__ = ["SEV_CRITICAL", "SEV_EMERGENCY", "SEV_INFO", "SEV_WARNING", "Reporter"]

SEV_INFO = mavlink.MAV_SEVERITY_INFO
SEV_WARNING = mavlink.MAV_SEVERITY_WARNING
SEV_CRITICAL = mavlink.MAV_SEVERITY_CRITICAL
SEV_EMERGENCY = mavlink.MAV_SEVERITY_EMERGENCY


class Reporter(Protocol):
    """Where the commander's messages go (STATUSTEXT and long-running command ACKs)."""

    def say(self, severity: int, text: str) -> None:
        """Send a STATUSTEXT."""

    def ack(self, command: int, result: int, progress: int = 0) -> None:
        """Send a COMMAND_ACK (IN_PROGRESS with progress, or the final result)."""
